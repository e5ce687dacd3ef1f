//! How the tabs share their space: rectangles computed from the space available alone (never from what was drawn last frame), so views keep their places between generations and hold from 800 × 600 to 4K.

use egui::{Rect, pos2, vec2};

/// Space between views, points.
pub const GAP: f32 = 8.0;

/// Below this width or height the evolution tab shows one of history, front controllers and
/// robustness at a time, under a strip that picks it.
pub const ALL_AT_ONCE_MIN: egui::Vec2 = vec2(880.0, 640.0);

/// The share of the evolution tab's height given to the maze and the Pareto plot.
const TOP_SHARE: f32 = 0.52;

/// Where the evolution tab's lower views go.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Lower {
    /// Everything at once: the history plots above the front list and the robustness table.
    AllAtOnce {
        /// The three history plots and their run key.
        history: Rect,
        /// The front's controllers.
        controllers: Rect,
        /// The robustness table.
        robustness: Rect,
    },
    /// One at a time.
    Tabbed {
        /// The strip that picks the view.
        strip: Rect,
        /// The view.
        body: Rect,
    },
}

/// The evolution tab's views.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EvolutionLayout {
    /// The front's trajectories in the maze.
    pub maze: Rect,
    /// The Pareto plot.
    pub pareto: Rect,
    /// History, front list, robustness.
    pub lower: Lower,
}

/// Height of the strip of the tabbed lower views.
const STRIP_H: f32 = 24.0;

impl EvolutionLayout {
    /// The views for the space `r`.
    pub fn new(r: Rect) -> Self {
        let top_h = (r.height() * TOP_SHARE).round();
        // The maze is square-ish: as wide as the row is high, between a third and a half of
        // the width; the Pareto plot takes the rest.
        let maze_w = top_h
            .clamp(r.width() * 0.35, r.width() * 0.5)
            .round()
            .max(0.0);
        let maze = Rect::from_min_size(r.min, vec2(maze_w, top_h));
        let pareto = Rect::from_min_max(pos2(maze.max.x + GAP, r.min.y), pos2(r.max.x, maze.max.y));
        let lower_r = Rect::from_min_max(pos2(r.min.x, maze.max.y + GAP), r.max);
        let lower = if r.width() >= ALL_AT_ONCE_MIN.x && r.height() >= ALL_AT_ONCE_MIN.y {
            let history_h = (lower_r.height() * 0.5).round();
            let history = Rect::from_min_size(lower_r.min, vec2(lower_r.width(), history_h));
            let below = Rect::from_min_max(pos2(lower_r.min.x, history.max.y + GAP), lower_r.max);
            let split = (below.min.x + below.width() * 0.45).round();
            Lower::AllAtOnce {
                history,
                controllers: Rect::from_min_max(below.min, pos2(split, below.max.y)),
                robustness: Rect::from_min_max(pos2(split + GAP, below.min.y), below.max),
            }
        } else {
            let strip = Rect::from_min_size(lower_r.min, vec2(lower_r.width(), STRIP_H));
            Lower::Tabbed {
                strip,
                body: Rect::from_min_max(pos2(lower_r.min.x, strip.max.y + GAP / 2.0), lower_r.max),
            }
        };
        Self {
            maze,
            pareto,
            lower,
        }
    }
}

/// The width of a tab's side column (the replay's sensors and network, the editor's
/// properties): a share of the width, within limits that keep its widgets whole.
pub fn side_width(available_w: f32) -> f32 {
    (available_w * 0.34)
        .clamp(240.0, 380.0)
        .min(available_w * 0.6)
}

/// How far left of its plot egui_plot draws a y axis's title, in text rows (its private
/// `AXIS_LABEL_GAP`): inside a clipped [`in_rect`] the overhang cut off the title's first
/// letter ("F1" read "I-1").
pub const PLOT_Y_TITLE_OVERHANG_ROWS: f32 = 0.25;

/// Runs `add` (which shows a plot with a y-axis title) in a child of `ui` indented by that
/// overhang, so the whole title is drawn.
pub fn room_for_y_title<R>(ui: &mut egui::Ui, add: impl FnOnce(&mut egui::Ui) -> R) -> R {
    let row_h = ui.text_style_height(&egui::TextStyle::Body);
    let mut rect = ui.available_rect_before_wrap();
    rect.min.x += (row_h * PLOT_Y_TITLE_OVERHANG_ROWS).ceil() + 1.0;
    let layout = *ui.layout();
    ui.scope_builder(egui::UiBuilder::new().max_rect(rect).layout(layout), add)
        .inner
}

/// Runs `add` in a child of `ui` that fills `rect` and draws nothing outside it.
pub fn in_rect<R>(ui: &mut egui::Ui, rect: Rect, add: impl FnOnce(&mut egui::Ui) -> R) -> R {
    let mut child = ui.new_child(
        egui::UiBuilder::new()
            .max_rect(rect)
            .layout(egui::Layout::top_down(egui::Align::Min)),
    );
    child.set_clip_rect(rect.intersect(ui.clip_rect()));
    add(&mut child)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inside(inner: Rect, outer: Rect) -> bool {
        outer.expand(0.5).contains_rect(inner)
    }

    #[test]
    fn views_tile_the_space_without_overlap_at_every_size() {
        for (w, h) in [
            (500.0, 540.0),
            (780.0, 560.0),
            (1000.0, 760.0),
            (2300.0, 1400.0),
        ] {
            let r = Rect::from_min_size(pos2(10.0, 30.0), vec2(w, h));
            let l = EvolutionLayout::new(r);
            let mut views = vec![l.maze, l.pareto];
            match l.lower {
                Lower::AllAtOnce {
                    history,
                    controllers,
                    robustness,
                } => views.extend([history, controllers, robustness]),
                Lower::Tabbed { strip, body } => views.extend([strip, body]),
            }
            for (i, a) in views.iter().enumerate() {
                assert!(inside(*a, r), "{w}×{h}: view {i} {a:?} leaves {r:?}");
                assert!(
                    a.width() > 100.0 && a.height() > 20.0,
                    "{w}×{h}: view {i} {a:?}"
                );
                for b in &views[i + 1..] {
                    assert!(
                        a.intersect(*b).area() <= 0.0,
                        "{w}×{h}: {a:?} overlaps {b:?}"
                    );
                }
            }
            assert_eq!(
                matches!(l.lower, Lower::AllAtOnce { .. }),
                w >= ALL_AT_ONCE_MIN.x && h >= ALL_AT_ONCE_MIN.y
            );
        }
    }

    #[test]
    fn side_columns_stay_usable() {
        assert_eq!(side_width(500.0), 240.0);
        assert_eq!(side_width(2300.0), 380.0);
        assert!(side_width(300.0) <= 180.0);
    }
}
