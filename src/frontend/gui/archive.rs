//! A quality-diversity archive's picture: each cell of a two-dimensional descriptor's grid or CVT coloured by its value (MAP-Elites: its best fitness; MOME: its front's hypervolume) into one texture, made again only when another generation's archive is shown, and the cell under a point of the descriptor plane.

use std::sync::Arc;

use egui::{Color32, ColorImage, TextureHandle, TextureOptions};

use crate::experiment::archive::ArchiveSnapshot;
use crate::model::evo::qd::Tessellation;
use crate::output::style::value_color;

/// The texels along each side of a CVT's picture (fewer for a CVT of many cells: each texel
/// looks for its nearest centroid, at most [`CVT_PICTURE_WORK`] distances in all).
pub const CVT_PICTURE_SIDE: usize = 256;
/// The most texel-to-centroid distances a CVT's picture may take.
pub const CVT_PICTURE_WORK: usize = 50_000_000;
/// The fewest texels along a CVT picture's side.
const CVT_PICTURE_MIN_SIDE: usize = 32;

/// The opacity of a filled cell drawn over a maze (the walls show through).
pub const OVER_MAZE_ALPHA: u8 = 215;

/// The range of an archive's cell values, lowest to highest (`None`: no cell is filled).
pub fn value_range(archive: &ArchiveSnapshot) -> Option<(f64, f64)> {
    archive
        .report
        .cell_values
        .iter()
        .flatten()
        .filter(|v| v.is_finite())
        .fold(None, |r, &v| match r {
            None => Some((v, v)),
            Some((lo, hi)) => Some((f64::min(lo, v), f64::max(hi, v))),
        })
}

/// Where `v` lies in `range`, from 0 to 1 (1 when the range is a single value).
pub fn fraction_of(range: (f64, f64), v: f64) -> f64 {
    let (lo, hi) = range;
    if hi > lo {
        ((v - lo) / (hi - lo)).clamp(0.0, 1.0)
    } else {
        1.0
    }
}

/// The colour of a cell of value `v` in an archive whose values span `range`.
pub fn cell_color(range: (f64, f64), v: f64, alpha: u8) -> Color32 {
    let [r, g, b] = value_color(fraction_of(range, v));
    Color32::from_rgba_unmultiplied(r, g, b, alpha)
}

/// How an archive's descriptor space is cut, from what it reported: its grid's bins, or its
/// CVT's centroids (each cell's centre).
pub fn tessellation_of(archive: &ArchiveSnapshot) -> Tessellation {
    match &archive.report.grid_bins {
        Some(bins) => Tessellation::Grid { bins: bins.clone() },
        None => Tessellation::Cvt {
            centroids: archive.report.centres.to_vec(),
        },
    }
}

/// The cell at a point `d` of a two-dimensional descriptor plane, `None` outside `[0, 1]²` or
/// beyond the archive's cells.
pub fn cell_at(tessellation: &Tessellation, cells: usize, d: [f64; 2]) -> Option<usize> {
    if !(0.0..=1.0).contains(&d[0]) || !(0.0..=1.0).contains(&d[1]) {
        return None;
    }
    let cell = tessellation.cell(&d);
    (cell < cells).then_some(cell)
}

/// The picture of a two-dimensional archive: one texel per grid cell, or a CVT's cells
/// rasterised, the first row the top (the descriptor's second coordinate highest); empty
/// cells transparent.
pub fn picture(archive: &ArchiveSnapshot, cell_map: &CellMap, alpha: u8) -> ColorImage {
    let values = &archive.report.cell_values;
    let range = value_range(archive).unwrap_or((0.0, 1.0));
    let pixels: Vec<Color32> = cell_map
        .cells
        .iter()
        .map(|c| match c.and_then(|c| values.get(c).copied().flatten()) {
            Some(v) if v.is_finite() => cell_color(range, v, alpha),
            _ => Color32::TRANSPARENT,
        })
        .collect();
    ColorImage::new(cell_map.size, pixels)
}

/// Which cell each texel of an archive's picture shows, rows from the top.
#[derive(Clone, Debug, PartialEq)]
pub struct CellMap {
    /// Texels across and down.
    pub size: [usize; 2],
    /// Each texel's cell (`None`: none there).
    pub cells: Vec<Option<usize>>,
}

impl CellMap {
    /// The map of a two-dimensional tessellation of `cells` cells: a grid's cells texel for
    /// texel, a CVT's nearest centroid at each texel's centre.
    pub fn new(tessellation: &Tessellation, cells: usize) -> Self {
        let (w, h) = match tessellation {
            Tessellation::Grid { bins } => (
                bins.first().copied().unwrap_or(1).max(1),
                bins.get(1).copied().unwrap_or(1).max(1),
            ),
            Tessellation::Cvt { centroids } => {
                let most = (CVT_PICTURE_WORK / centroids.len().max(1)) as f64;
                let side = (most.sqrt() as usize).clamp(CVT_PICTURE_MIN_SIDE, CVT_PICTURE_SIDE);
                (side, side)
            }
        };
        let cells = (0..h)
            .flat_map(|row| (0..w).map(move |col| (row, col)))
            .map(|(row, col)| {
                let d = [
                    (col as f64 + 0.5) / w as f64,
                    1.0 - (row as f64 + 0.5) / h as f64,
                ];
                cell_at(tessellation, cells, d)
            })
            .collect();
        Self {
            size: [w, h],
            cells,
        }
    }
}

/// An archive's picture as a texture, made again only when another archive is shown.
#[derive(Default)]
pub struct ArchiveLayer {
    texture: Option<TextureHandle>,
    /// The archive (its address) and opacity the texture shows.
    shown: Option<(usize, u8)>,
    /// The cell map and the tessellation it was made of (a run's cells never move: it is
    /// made once per run).
    map: Option<(Tessellation, Arc<CellMap>)>,
    /// How many times the picture was made (the rest of the frames reused it).
    pub rasterised: u64,
}

impl std::fmt::Debug for ArchiveLayer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ArchiveLayer")
            .field("shown", &self.shown)
            .field("rasterised", &self.rasterised)
            .finish_non_exhaustive()
    }
}

impl ArchiveLayer {
    /// The texture of `archive`'s picture (two-dimensional descriptors only), made now if
    /// another archive was shown last.
    pub fn texture(
        &mut self,
        ctx: &egui::Context,
        archive: &Arc<ArchiveSnapshot>,
        alpha: u8,
    ) -> Option<&TextureHandle> {
        let key = (Arc::as_ptr(archive) as usize, alpha);
        if self.shown != Some(key) || self.texture.is_none() {
            let tessellation = tessellation_of(archive);
            let cells = archive.report.cell_values.len();
            let map = match &self.map {
                Some((t, m)) if *t == tessellation && m.cells.len() == m.size[0] * m.size[1] => {
                    m.clone()
                }
                _ => {
                    let m = Arc::new(CellMap::new(&tessellation, cells));
                    self.map = Some((tessellation, m.clone()));
                    m
                }
            };
            let image = picture(archive, &map, alpha);
            match &mut self.texture {
                Some(t) => t.set(image, TextureOptions::NEAREST),
                None => {
                    self.texture =
                        Some(ctx.load_texture("archive-cells", image, TextureOptions::NEAREST));
                }
            }
            self.shown = Some(key);
            self.rasterised += 1;
        }
        self.texture.as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grids_picture_has_a_texel_per_cell_the_top_row_first() {
        let t = Tessellation::Grid { bins: vec![3, 2] };
        let map = CellMap::new(&t, 6);
        assert_eq!(map.size, [3, 2]);
        // The bottom row (second coordinate lowest) holds cells 0, 1, 2.
        assert_eq!(
            map.cells,
            [Some(3), Some(4), Some(5), Some(0), Some(1), Some(2)]
        );
        assert_eq!(cell_at(&t, 6, [0.99, 0.99]), Some(5));
        assert_eq!(cell_at(&t, 6, [1.2, 0.5]), None);
    }

    #[test]
    fn a_cvts_picture_shows_each_texels_nearest_centroid() {
        let t = Tessellation::Cvt {
            centroids: vec![vec![0.25, 0.5], vec![0.75, 0.5]],
        };
        let map = CellMap::new(&t, 2);
        assert_eq!(map.size, [CVT_PICTURE_SIDE, CVT_PICTURE_SIDE]);
        assert_eq!(map.cells[0], Some(0));
        assert_eq!(map.cells[CVT_PICTURE_SIDE - 1], Some(1));
    }

    #[test]
    fn colours_run_from_the_lowest_value_to_the_highest() {
        assert_eq!(fraction_of((-1.0, 0.0), -1.0), 0.0);
        assert_eq!(fraction_of((-1.0, 0.0), 0.0), 1.0);
        assert_eq!(fraction_of((2.0, 2.0), 2.0), 1.0);
        assert_ne!(
            cell_color((0.0, 1.0), 0.0, 255),
            cell_color((0.0, 1.0), 1.0, 255)
        );
    }
}
