//! One frame of an episode as RGB pixels — the maze as the figures draw it, the path so far, the robot (the Khepera, or Kheperax's smaller one) and its heading — for the Python package's Gymnasium environments (`render_mode="rgb_array"`).

use crate::model::maze::Maze;
use crate::model::sim::Pose2;
use crate::output::svg::{Svg, draw_maze_for};

/// An RGB image, row-major from the top-left, 3 bytes a pixel.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RgbFrame {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// The pixels.
    pub rgb: Vec<u8>,
}

/// Draws `maze` `width_px` pixels wide (the height follows the arena's shape), the path's
/// poses as a line, and a robot of `body_radius_m` at `pose` (and at the maze's start):
/// [`crate::model::robot::KheperaGeometry`]'s radius for the homing task,
/// [`crate::model::kheperax::world::ROBOT_RADIUS`] for Kheperax's.
///
/// # Errors
/// An image of no pixels or one that cannot be drawn.
pub fn episode_frame(
    maze: &Maze,
    pose: Pose2,
    path: &[Pose2],
    width_px: u32,
    body_radius_m: f64,
) -> anyhow::Result<RgbFrame> {
    let (w_m, h_m) = (maze.arena.width_m, maze.arena.height_m);
    let px_per_m = f64::from(width_px.max(16)) / w_m;
    let (w, h) = (w_m * px_per_m, (h_m * px_per_m).round().max(1.0));
    let map = move |p: [f64; 2]| (p[0] * px_per_m, (h_m - p[1]) * px_per_m);
    let mut svg = Svg::new(w, h);
    draw_maze_for(&mut svg, maze, &map, px_per_m, "arena", body_radius_m);
    let points: Vec<(f64, f64)> = path.iter().map(|p| map([p.x_m, p.y_m])).collect();
    svg.line(&points, "#d04020", 1.5, false);
    let (cx, cy) = map([pose.x_m, pose.y_m]);
    let r = body_radius_m * px_per_m;
    let (sin, cos) = pose.heading_rad.sin_cos();
    svg.circle(cx, cy, r, "#f0a020", "black");
    svg.line(
        &[(cx, cy), (cx + 1.6 * r * cos, cy - 1.6 * r * sin)],
        "black",
        2.0,
        false,
    );
    let tree = resvg::usvg::Tree::from_str(&svg.finish(), &resvg::usvg::Options::default())?;
    let size = tree.size().to_int_size();
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| anyhow::anyhow!("an empty frame"))?;
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::identity(),
        &mut pixmap.as_mut(),
    );
    let rgb = pixmap
        .pixels()
        .iter()
        .flat_map(|p| {
            let c = p.demultiply();
            [c.red(), c.green(), c.blue()]
        })
        .collect();
    Ok(RgbFrame {
        width: size.width(),
        height: size.height(),
        rgb,
    })
}
