//! SVG drawing for the figures and the contact sheets: a small document builder, linear axes, the one drawing of a maze (floor, walls, obstacles, emitter and its range, the robot's start), and rasterising to PNG with a bundled font.

use std::fmt::Write as _;
use std::path::Path;

use crate::model::maze::Maze;
use crate::model::robot::KheperaGeometry;

/// PNG pixels per SVG unit: figures are rasterised at twice their drawn size.
const PNG_SCALE: u32 = 2;

/// A figure being drawn: an SVG document in pixels.
pub(crate) struct Svg {
    body: String,
    width: f64,
    height: f64,
}

impl Svg {
    pub(crate) fn new(width: f64, height: f64) -> Self {
        let mut body = String::new();
        let _ = write!(
            body,
            r#"<rect width="{width}" height="{height}" fill="white"/>"#
        );
        Self {
            body,
            width,
            height,
        }
    }
    pub(crate) fn line(&mut self, pts: &[(f64, f64)], color: &str, width: f64, dash: bool) {
        if pts.len() < 2 {
            return;
        }
        let d: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
        let dash = if dash {
            r#" stroke-dasharray="6,4""#
        } else {
            ""
        };
        let _ = write!(
            self.body,
            r#"<polyline points="{}" fill="none" stroke="{color}" stroke-width="{width}"{dash}/>"#,
            d.join(" ")
        );
    }
    pub(crate) fn circle(&mut self, x: f64, y: f64, r: f64, fill: &str, stroke: &str) {
        let _ = write!(
            self.body,
            r#"<circle cx="{x:.1}" cy="{y:.1}" r="{r}" fill="{fill}" stroke="{stroke}"/>"#
        );
    }
    pub(crate) fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, fill: &str) {
        let _ = write!(
            self.body,
            r#"<rect x="{x:.1}" y="{y:.1}" width="{w:.1}" height="{h:.1}" fill="{fill}"/>"#
        );
    }
    pub(crate) fn polygon(&mut self, pts: &[(f64, f64)], fill: &str) {
        let d: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
        let _ = write!(
            self.body,
            r#"<polygon points="{}" fill="{fill}"/>"#,
            d.join(" ")
        );
    }
    pub(crate) fn text(&mut self, x: f64, y: f64, s: &str, size: f64, anchor: &str) {
        let s = s.replace('&', "&amp;").replace('<', "&lt;");
        let _ = write!(
            self.body,
            r#"<text x="{x:.1}" y="{y:.1}" font-family="sans-serif" font-size="{size}" text-anchor="{anchor}">{s}</text>"#
        );
    }
    /// Appends raw SVG markup (an element the helpers above do not draw).
    pub(crate) fn raw(&mut self, markup: &str) {
        self.body.push_str(markup);
    }
    pub(crate) fn finish(self) -> String {
        format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">{b}</svg>"#,
            w = self.width,
            h = self.height,
            b = self.body
        ) + "\n"
    }
}

/// A plot area with linear axes.
#[derive(Clone, Copy)]
pub(crate) struct Axes {
    pub(crate) x0: f64,
    pub(crate) y0: f64,
    pub(crate) w: f64,
    pub(crate) h: f64,
    pub(crate) x_range: (f64, f64),
    pub(crate) y_range: (f64, f64),
}

impl Axes {
    /// Axes of the same width and height and the same x range, `dy` lower on the page, over
    /// `y_range` (the lower plot of a stacked pair).
    pub(crate) fn below(&self, dy: f64, y_range: (f64, f64)) -> Self {
        Self {
            y0: self.y0 + dy,
            y_range,
            ..*self
        }
    }

    pub(crate) fn map(&self, x: f64, y: f64) -> (f64, f64) {
        (
            self.x0 + (x - self.x_range.0) / (self.x_range.1 - self.x_range.0) * self.w,
            self.y0 + self.h - (y - self.y_range.0) / (self.y_range.1 - self.y_range.0) * self.h,
        )
    }
    pub(crate) fn draw(
        &self,
        svg: &mut Svg,
        x_label: &str,
        y_label: &str,
        x_ticks: &[f64],
        y_ticks: &[f64],
    ) {
        svg.line(
            &[
                (self.x0, self.y0),
                (self.x0, self.y0 + self.h),
                (self.x0 + self.w, self.y0 + self.h),
            ],
            "black",
            1.0,
            false,
        );
        for &t in x_ticks {
            let (x, y) = self.map(t, self.y_range.0);
            svg.line(&[(x, y), (x, y + 5.0)], "black", 1.0, false);
            svg.text(x, y + 18.0, &format!("{t}"), 12.0, "middle");
        }
        for &t in y_ticks {
            let (x, y) = self.map(self.x_range.0, t);
            svg.line(&[(x - 5.0, y), (x, y)], "black", 1.0, false);
            svg.line(&[(x, y), (x + self.w, y)], "#e6e6e6", 1.0, false);
            svg.text(x - 8.0, y + 4.0, &format!("{t}"), 12.0, "end");
        }
        svg.text(
            self.x0 + self.w / 2.0,
            self.y0 + self.h + 40.0,
            x_label,
            14.0,
            "middle",
        );
        let (x, y) = (self.x0 - 50.0, self.y0 + self.h / 2.0);
        svg.raw(&format!(
            r#"<text x="{x:.1}" y="{y:.1}" font-family="sans-serif" font-size="14" text-anchor="middle" transform="rotate(-90 {x:.1} {y:.1})">{y_label}</text>"#
        ));
    }
}

/// A round top for an axis reaching `max` and about `n` ticks up to it.
pub(crate) fn nice_ticks(max: f64, n: usize) -> (f64, Vec<f64>) {
    let raw = (max / n as f64).max(1e-9);
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let top = (max / step).ceil() * step;
    let ticks = (0..=((top / step).round() as usize))
        .map(|k| k as f64 * step)
        .collect();
    (top, ticks)
}

/// Rasterises an SVG to PNG bytes at twice its size, with egui's bundled sans-serif font, so
/// figures look the same on every machine (no system fonts needed).
///
/// # Errors
/// A malformed SVG.
pub fn svg_to_png_bytes(svg: &str) -> anyhow::Result<Vec<u8>> {
    use resvg::{tiny_skia, usvg};
    let mut db = usvg::fontdb::Database::new();
    db.load_font_data(epaint_default_fonts::UBUNTU_LIGHT.to_vec());
    let family = db
        .faces()
        .next()
        .and_then(|f| f.families.first().map(|(n, _)| n.clone()))
        .unwrap_or_else(|| "Ubuntu".to_owned());
    db.set_sans_serif_family(family.clone());
    let options = usvg::Options {
        font_family: family,
        fontdb: std::sync::Arc::new(db),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &options)?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width() * PNG_SCALE, size.height() * PNG_SCALE)
        .ok_or_else(|| anyhow::anyhow!("empty figure"))?;
    let scale = PNG_SCALE as f32;
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| anyhow::anyhow!("cannot encode the PNG: {e}"))
}

/// [`svg_to_png_bytes`] written to `path` (atomically).
///
/// # Errors
/// A malformed SVG or an unwritable file.
pub fn svg_to_png(svg: &str, path: &Path) -> anyhow::Result<()> {
    crate::output::files::write_atomically(path, &svg_to_png_bytes(svg)?)?;
    Ok(())
}

/// The colours of a maze drawing.
pub(crate) mod maze_palette {
    /// The floor.
    pub const FLOOR: &str = "#f6f4ee";
    /// The outer walls.
    pub const WALL: &str = "#444444";
    /// Obstacles.
    pub const OBSTACLE: &str = "#96694a";
    /// The emitter and its range.
    pub const EMITTER: &str = "#d72d2d";
    /// The robot at its start.
    pub const ROBOT: &str = "#2850c8";
}

/// Draws a maze with `screen_from_maze` (maze metres to SVG pixels, `px_per_m` pixels a
/// metre): the floor, the emitter's range, the obstacles, the outer walls, and the robot at
/// its start with its heading. `clip_id` names a clip path that keeps the range inside the
/// walls.
pub(crate) fn draw_maze(
    svg: &mut Svg,
    maze: &Maze,
    screen_from_maze: &dyn Fn([f64; 2]) -> (f64, f64),
    px_per_m: f64,
    clip_id: &str,
) {
    let radius_m = KheperaGeometry::default().body_radius_m;
    draw_maze_for(svg, maze, screen_from_maze, px_per_m, clip_id, radius_m);
}

/// [`draw_maze`] with the robot at its start drawn `body_radius_m` in radius (Kheperax's
/// robot is not the Khepera's size).
pub(crate) fn draw_maze_for(
    svg: &mut Svg,
    maze: &Maze,
    screen_from_maze: &dyn Fn([f64; 2]) -> (f64, f64),
    px_per_m: f64,
    clip_id: &str,
    body_radius_m: f64,
) {
    use maze_palette::{EMITTER, FLOOR, OBSTACLE, ROBOT, WALL};
    let (w_m, h_m) = (maze.arena.width_m, maze.arena.height_m);
    let (x0, y0) = screen_from_maze([0.0, h_m]);
    let (w, h) = (w_m * px_per_m, h_m * px_per_m);
    svg.raw(&format!(
        r#"<defs><clipPath id="{clip_id}"><rect x="{x0:.2}" y="{y0:.2}" width="{w:.2}" height="{h:.2}"/></clipPath></defs>"#
    ));
    svg.rect(x0, y0, w, h, FLOOR);
    let (ex, ey) = screen_from_maze(maze.emitter.position_m);
    svg.raw(&format!(
        r#"<circle cx="{ex:.2}" cy="{ey:.2}" r="{:.2}" fill="{EMITTER}" fill-opacity="0.12" stroke="{EMITTER}" clip-path="url(#{clip_id})"/>"#,
        maze.emitter.range_m * px_per_m
    ));
    for o in &maze.obstacles {
        let pts: Vec<(f64, f64)> = o.corners_m().iter().map(|c| screen_from_maze(*c)).collect();
        svg.polygon(&pts, OBSTACLE);
    }
    for w in &maze.walls {
        svg.line(
            &[screen_from_maze(w.from_m), screen_from_maze(w.to_m)],
            WALL,
            2.0,
            false,
        );
    }
    svg.line(
        &[
            screen_from_maze([0.0, 0.0]),
            screen_from_maze([w_m, 0.0]),
            screen_from_maze([w_m, h_m]),
            screen_from_maze([0.0, h_m]),
            screen_from_maze([0.0, 0.0]),
        ],
        WALL,
        3.0,
        false,
    );
    svg.circle(ex, ey, 3.0, EMITTER, "none");
    let start = maze.robot_start;
    let body_px = body_radius_m * px_per_m;
    let (cx, cy) = screen_from_maze(start.position_m);
    let (sin, cos) = start.heading_deg.to_radians().sin_cos();
    // The heading drawn as a line of two body radii from the centre.
    let tip = (cx + 2.0 * body_px * cos, cy - 2.0 * body_px * sin);
    svg.circle(cx, cy, body_px, ROBOT, "black");
    svg.line(&[(cx, cy), tip], "black", 1.8, false);
}
