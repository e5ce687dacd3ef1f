//! How a quality-diversity archive cuts the descriptor space `[0, 1]^d` into cells: a regular grid (the first dimension fastest, as QDax's centroids are laid out) or a centroidal Voronoi tessellation (CVT, Vassiliades et al. 2018) of centroids placed by k-means on uniform samples from a fixed seed.

use serde::{Deserialize, Serialize};

use crate::model::bounds::check_count;
use crate::model::rng::{derive_seed, rng_from_seed};
use rand::RngExt;

/// The bounds of the tessellation settings.
pub mod bounds {
    use std::ops::RangeInclusive;
    /// Bins along one dimension of a grid.
    pub const GRID_BINS: RangeInclusive<usize> = 1..=1_000;
    /// Cells in all.
    pub const CELLS: RangeInclusive<usize> = 1..=250_000;
    /// CVT centroids.
    pub const CVT_CENTROIDS: RangeInclusive<usize> = 2..=100_000;
    /// CVT samples k-means places the centroids on.
    pub const CVT_SAMPLES: RangeInclusive<usize> = 2..=1_000_000;
    /// The work of placing CVT centroids (samples × centroids × iterations).
    pub const CVT_WORK: f64 = 5e10;
}

/// Lloyd iterations that place the CVT centroids.
pub const CVT_ITERATIONS: usize = 20;

/// The seed path of the CVT samples (the same tessellation for every run and experiment of a
/// setting, so that archives compare cell for cell).
const CVT_PATH: u64 = 0x6376_745f_7361_6d70; // "cvt_samp"

/// How the descriptor space is cut.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TessellationSpec {
    /// A regular grid of `bins[k]` cells along dimension `k`.
    Grid {
        /// Bins per dimension (Kheperax's example: 50 × 50).
        bins: Vec<usize>,
    },
    /// A centroidal Voronoi tessellation: the cell of a descriptor is its nearest centroid.
    Cvt {
        /// Centroids (cells).
        centroids: usize,
        /// Uniform samples the centroids are placed on.
        samples: usize,
        /// The seed of the samples.
        #[serde(default)]
        seed: u64,
    },
}

impl Default for TessellationSpec {
    fn default() -> Self {
        Self::Grid { bins: vec![50, 50] }
    }
}

impl TessellationSpec {
    /// Every problem with the spec for descriptors of `dims` dimensions, in words naming `key`.
    pub fn problems(&self, key: &str, dims: usize) -> Vec<String> {
        let mut out = Vec::new();
        match self {
            Self::Grid { bins } => {
                if bins.len() != dims {
                    out.push(format!(
                        "{key}.bins has {} dimensions, the descriptor {dims}",
                        bins.len()
                    ));
                }
                if let Some(b) = bins.iter().find(|&&b| !bounds::GRID_BINS.contains(&b)) {
                    out.push(format!(
                        "{key}.bins must each be from {} to {}, got {b}",
                        bounds::GRID_BINS.start(),
                        bounds::GRID_BINS.end()
                    ));
                }
                let cells = bins.iter().fold(1_f64, |c, &b| c * b as f64);
                if cells > *bounds::CELLS.end() as f64 {
                    out.push(format!(
                        "{key}.bins make {cells:.0} cells, at most {}",
                        bounds::CELLS.end()
                    ));
                }
            }
            Self::Cvt {
                centroids, samples, ..
            } => {
                check_count(
                    &mut out,
                    &format!("{key}.centroids"),
                    *centroids,
                    bounds::CVT_CENTROIDS,
                );
                if !bounds::CVT_SAMPLES.contains(samples) || samples < centroids {
                    out.push(format!(
                        "{key}.samples must be from the centroids ({centroids}) to {}, got {samples}",
                        bounds::CVT_SAMPLES.end()
                    ));
                }
                let work = *samples as f64 * *centroids as f64 * CVT_ITERATIONS as f64;
                if work > bounds::CVT_WORK {
                    out.push(format!(
                        "{key}: placing {centroids} centroids on {samples} samples would take some {:.0} s of one core; fewer samples or centroids",
                        work / 1e9
                    ));
                }
            }
        }
        if dims == 0 {
            out.push(format!("{key}: the descriptor has no dimensions"));
        }
        out
    }
}

/// A tessellation ready to place descriptors.
#[derive(Clone, Debug, PartialEq)]
pub enum Tessellation {
    /// A regular grid.
    Grid {
        /// Bins per dimension.
        bins: Vec<usize>,
    },
    /// CVT centroids.
    Cvt {
        /// The centroids, each of the descriptor's dimensions.
        centroids: Vec<Vec<f64>>,
    },
}

impl Tessellation {
    /// The tessellation of a spec for descriptors of `dims` dimensions (a CVT's centroids
    /// placed now: the same spec gives the same centroids).
    pub fn new(spec: &TessellationSpec, dims: usize) -> Self {
        match spec {
            TessellationSpec::Grid { bins } => Self::Grid { bins: bins.clone() },
            TessellationSpec::Cvt {
                centroids,
                samples,
                seed,
            } => Self::Cvt {
                centroids: cvt_centroids(*centroids, *samples, dims, *seed),
            },
        }
    }

    /// Cells in all.
    pub fn cells(&self) -> usize {
        match self {
            Self::Grid { bins } => bins.iter().product(),
            Self::Cvt { centroids } => centroids.len(),
        }
    }

    /// The cell of a descriptor: on a grid, its bin along each dimension (a descriptor
    /// outside `[0, 1]` in the border bin), the first dimension fastest; in a CVT, the nearest
    /// centroid (ties to the lower index).
    pub fn cell(&self, descriptor: &[f64]) -> usize {
        match self {
            Self::Grid { bins } => {
                let mut cell = 0;
                let mut stride = 1;
                for (k, &b) in bins.iter().enumerate() {
                    let x = descriptor.get(k).copied().unwrap_or(0.0);
                    let bin = if x.is_finite() {
                        ((x * b as f64).floor().max(0.0) as usize).min(b - 1)
                    } else {
                        0
                    };
                    cell += bin * stride;
                    stride *= b;
                }
                cell
            }
            Self::Cvt { centroids } => nearest(centroids, descriptor),
        }
    }

    /// A cell's centre: the middle of its bins, or its centroid.
    pub fn centre(&self, cell: usize) -> Vec<f64> {
        match self {
            Self::Grid { bins } => {
                let mut rest = cell;
                bins.iter()
                    .map(|&b| {
                        let bin = rest % b;
                        rest /= b;
                        (bin as f64 + 0.5) / b as f64
                    })
                    .collect()
            }
            Self::Cvt { centroids } => centroids.get(cell).cloned().unwrap_or_default(),
        }
    }
}

fn distance2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// The index of the nearest centroid (ties to the lower index).
fn nearest(centroids: &[Vec<f64>], p: &[f64]) -> usize {
    let mut best = (0, f64::INFINITY);
    for (k, c) in centroids.iter().enumerate() {
        let d = distance2(c, p);
        if d < best.1 {
            best = (k, d);
        }
    }
    best.0
}

/// `k` centroids placed by Lloyd's k-means on `samples` uniform points of `[0, 1]^dims` drawn
/// from `seed`, started from the first `k` samples, [`CVT_ITERATIONS`] iterations.
fn cvt_centroids(k: usize, samples: usize, dims: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = rng_from_seed(derive_seed(seed, &[CVT_PATH]));
    let points: Vec<Vec<f64>> = (0..samples.max(k))
        .map(|_| (0..dims).map(|_| rng.random_range(0.0..1.0)).collect())
        .collect();
    let mut centroids: Vec<Vec<f64>> = points[..k].to_vec();
    for _ in 0..CVT_ITERATIONS {
        let mut sums = vec![vec![0.0; dims]; k];
        let mut counts = vec![0usize; k];
        for p in &points {
            let c = nearest(&centroids, p);
            counts[c] += 1;
            for (s, x) in sums[c].iter_mut().zip(p) {
                *s += x;
            }
        }
        for ((c, s), &n) in centroids.iter_mut().zip(sums).zip(&counts) {
            if n > 0 {
                *c = s.into_iter().map(|v| v / n as f64).collect();
            }
        }
    }
    centroids
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grid_places_descriptors_as_qdax_lays_out_its_centroids() {
        let g = Tessellation::new(&TessellationSpec::default(), 2);
        assert_eq!(g.cells(), 2500);
        // Kheperax's start (0.15, 0.15) is cell 50·7 + 7.
        assert_eq!(g.cell(&[0.15, 0.15]), 357);
        assert_eq!(g.cell(&[0.999, 0.0]), 49, "x varies fastest");
        assert_eq!(
            g.cell(&[-0.007, 1.002]),
            49 * 50,
            "outside: the border cell"
        );
        assert_eq!(g.centre(357), vec![0.15, 0.15]);
    }

    #[test]
    fn cvt_centroids_are_the_same_for_the_same_seed_and_cover_the_space() {
        let spec = TessellationSpec::Cvt {
            centroids: 16,
            samples: 2000,
            seed: 4,
        };
        let a = Tessellation::new(&spec, 2);
        assert_eq!(a, Tessellation::new(&spec, 2));
        let Tessellation::Cvt { centroids } = &a else {
            panic!("a CVT")
        };
        // Each quarter of the square holds about a quarter of the centroids.
        let lower_left = centroids
            .iter()
            .filter(|c| c[0] < 0.5 && c[1] < 0.5)
            .count();
        assert!((2..=6).contains(&lower_left), "{centroids:?}");
        assert_eq!(a.cell(&centroids[5]), 5);
        assert!(spec.problems("map_elites.archive", 2).is_empty());
        assert!(!spec.problems("map_elites.archive", 0).is_empty());
    }
}
