//! Shapes drawn on the CPU (tiny-skia) into one texture, drawn again only when what they show changes: a software renderer such as lavapipe pays for each of the thousands of thin triangles of the front's trajectories every frame, and for one textured rectangle almost nothing.

use std::hash::{Hash, Hasher};

use egui::epaint::{ColorMode, PathShape, RectShape};
use egui::{Color32, ColorImage, Pos2, Rect, Shape, StrokeKind, TextureHandle, TextureOptions};
use resvg::tiny_skia::{self, Paint, PathBuilder, Pixmap, Transform};

/// A cached picture of shapes, at the screen's resolution.
#[derive(Default)]
pub struct RasterLayer {
    texture: Option<TextureHandle>,
    key: Option<u64>,
    /// How many times the shapes were drawn (the rest of the frames reused the texture).
    pub rasterised: u64,
}

impl std::fmt::Debug for RasterLayer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RasterLayer")
            .field("key", &self.key)
            .field("rasterised", &self.rasterised)
            .finish_non_exhaustive()
    }
}

/// A hash of what a picture shows, for [`RasterLayer::paint`].
pub fn content_key(parts: impl Hash) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    parts.hash(&mut h);
    h.finish()
}

/// A number no earlier call returned (process-wide): the revision of what a cached picture
/// shows, for the views whose content has no cheap hash ([`content_key`] takes it as a part).
pub fn next_revision() -> u64 {
    static LAST: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    LAST.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1
}

impl RasterLayer {
    /// Paints the shapes `shapes` builds (in screen points) clipped to `rect`; they are built and
    /// drawn again only when `key` (what they show), `rect` or the screen's scale changed.
    pub fn paint(
        &mut self,
        ui: &egui::Ui,
        rect: Rect,
        key: u64,
        shapes: impl FnOnce() -> Vec<Shape>,
    ) {
        let ppp = ui.ctx().pixels_per_point();
        // Whole pixels, so that the texture's texels are the screen's.
        let min = (rect.min.to_vec2() * ppp).round();
        let max = (rect.max.to_vec2() * ppp).round();
        let (w, h) = ((max.x - min.x) as u32, (max.y - min.y) as u32);
        if w == 0 || h == 0 {
            return;
        }
        let rect = Rect::from_min_max((min / ppp).to_pos2(), (max / ppp).to_pos2());
        let key = content_key((key, w, h, min.x.to_bits(), min.y.to_bits(), ppp.to_bits()));
        if self.key != Some(key) || self.texture.is_none() {
            let Some(image) = rasterise(&shapes(), rect, ppp, [w, h]) else {
                return;
            };
            match &mut self.texture {
                Some(t) => t.set(image, TextureOptions::NEAREST),
                None => {
                    self.texture = Some(ui.ctx().load_texture(
                        "raster-layer",
                        image,
                        TextureOptions::NEAREST,
                    ));
                }
            }
            self.key = Some(key);
            self.rasterised += 1;
        }
        if let Some(t) = &self.texture {
            ui.painter_at(rect).image(
                t.id(),
                rect,
                Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0)),
                Color32::WHITE,
            );
        }
    }
}

/// The shapes as an image of `size` pixels covering `rect` (points), anti-aliased.
pub fn rasterise(shapes: &[Shape], rect: Rect, ppp: f32, size: [u32; 2]) -> Option<ColorImage> {
    let mut pixmap = Pixmap::new(size[0], size[1])?;
    let screen = Transform::from_row(ppp, 0.0, 0.0, ppp, -rect.min.x * ppp, -rect.min.y * ppp);
    for s in shapes {
        draw(&mut pixmap, s, screen);
    }
    Some(ColorImage::from_rgba_premultiplied(
        [size[0] as usize, size[1] as usize],
        pixmap.data(),
    ))
}

/// Strokes up to this many pixels wide are drawn as one-pixel hairlines.
pub const HAIRLINE_MAX_PX: f32 = 1.5;

fn paint_of(c: Color32) -> Option<Paint<'static>> {
    if c.a() == 0 {
        return None;
    }
    let [r, g, b, a] = c.to_srgba_unmultiplied();
    let mut paint = Paint::default();
    paint.set_color_rgba8(r, g, b, a);
    paint.anti_alias = true;
    Some(paint)
}

fn stroke_of(width: f32) -> tiny_skia::Stroke {
    tiny_skia::Stroke {
        width,
        line_cap: tiny_skia::LineCap::Round,
        line_join: tiny_skia::LineJoin::Round,
        ..tiny_skia::Stroke::default()
    }
}

fn polyline(points: &[Pos2], closed: bool) -> Option<tiny_skia::Path> {
    let (first, rest) = points.split_first()?;
    let mut pb = PathBuilder::new();
    pb.move_to(first.x, first.y);
    for p in rest {
        pb.line_to(p.x, p.y);
    }
    if closed {
        pb.close();
    }
    pb.finish()
}

fn fill_and_stroke(
    pixmap: &mut Pixmap,
    path: &tiny_skia::Path,
    fill: Color32,
    stroke: Option<(f32, Color32)>,
    t: Transform,
) {
    if let Some(paint) = paint_of(fill) {
        pixmap.fill_path(path, &paint, tiny_skia::FillRule::Winding, t, None);
    }
    if let Some((width, color)) = stroke
        && width > 0.0
        && let Some(paint) = paint_of(color)
    {
        // At most a pixel and a half wide on screen: an anti-aliased hairline, drawn several
        // times faster than a stroke outline (the front's trajectories are mostly these).
        let on_screen = width * t.get_scale().0;
        let width = if on_screen <= HAIRLINE_MAX_PX {
            0.0
        } else {
            width
        };
        pixmap.stroke_path(path, &paint, &stroke_of(width), t, None);
    }
}

/// Draws one shape; the kinds the maze views use (circles, rectangles, paths, segments, and
/// lists of them) — others are skipped.
fn draw(pixmap: &mut Pixmap, shape: &Shape, t: Transform) {
    match shape {
        Shape::Vec(shapes) => {
            for s in shapes {
                draw(pixmap, s, t);
            }
        }
        Shape::Circle(c) => {
            if let Some(path) = PathBuilder::from_circle(c.center.x, c.center.y, c.radius) {
                fill_and_stroke(
                    pixmap,
                    &path,
                    c.fill,
                    Some((c.stroke.width, c.stroke.color)),
                    t,
                );
            }
        }
        Shape::Rect(RectShape {
            rect,
            fill,
            stroke,
            stroke_kind,
            ..
        }) => {
            if let Some(r) =
                tiny_skia::Rect::from_ltrb(rect.left(), rect.top(), rect.right(), rect.bottom())
                && let Some(paint) = paint_of(*fill)
            {
                pixmap.fill_rect(r, &paint, t, None);
            }
            let outline = match stroke_kind {
                StrokeKind::Inside => rect.shrink(stroke.width / 2.0),
                StrokeKind::Middle => *rect,
                StrokeKind::Outside => rect.expand(stroke.width / 2.0),
            };
            let corners = [
                outline.left_top(),
                outline.right_top(),
                outline.right_bottom(),
                outline.left_bottom(),
            ];
            if let Some(path) = polyline(&corners, true) {
                fill_and_stroke(
                    pixmap,
                    &path,
                    Color32::TRANSPARENT,
                    Some((stroke.width, stroke.color)),
                    t,
                );
            }
        }
        Shape::Path(PathShape {
            points,
            closed,
            fill,
            stroke,
        }) => {
            if let Some(path) = polyline(points, *closed) {
                let stroke = match stroke.color {
                    ColorMode::Solid(c) => Some((stroke.width, c)),
                    ColorMode::UV(_) => None,
                };
                let fill = if *closed { *fill } else { Color32::TRANSPARENT };
                fill_and_stroke(pixmap, &path, fill, stroke, t);
            }
        }
        Shape::LineSegment { points, stroke } => {
            if let Some(path) = polyline(points, false) {
                fill_and_stroke(
                    pixmap,
                    &path,
                    Color32::TRANSPARENT,
                    Some((stroke.width, stroke.color)),
                    t,
                );
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::{Stroke, pos2, vec2};

    fn pixel(img: &ColorImage, x: usize, y: usize) -> Color32 {
        img.pixels[y * img.size[0] + x]
    }

    #[test]
    fn shapes_land_where_egui_would_draw_them() {
        let rect = Rect::from_min_size(pos2(100.0, 50.0), vec2(40.0, 20.0));
        let shapes = vec![
            Shape::rect_filled(
                Rect::from_min_size(pos2(100.0, 50.0), vec2(10.0, 10.0)),
                0.0,
                Color32::RED,
            ),
            Shape::line_segment(
                [pos2(120.0, 65.0), pos2(139.0, 65.0)],
                Stroke::new(2.0, Color32::BLUE),
            ),
        ];
        let img = rasterise(&shapes, rect, 2.0, [80, 40]).expect("an image");
        assert_eq!(pixel(&img, 5, 5), Color32::RED, "the square, scaled by 2");
        assert_eq!(
            pixel(&img, 30, 30),
            Color32::TRANSPARENT,
            "nothing drawn there"
        );
        assert_eq!(pixel(&img, 60, 30), Color32::BLUE, "the segment at y = 65");
    }
}
