//! The plots' keys, drawn outside the plots (never over their data): marks and names on wrapped rows, the runs' colours; and their axes' common rules: the width every y axis keeps, and grid steps of 1, 2 and 5 times a power of ten, so that an axis is numbered at least twice whatever its range.

use egui::Color32;

use crate::frontend::gui::view::ExperimentView;
use crate::output::style::run_color;

/// The plots' y axes are at least this wide, points: room for five digits, so that a plot
/// keeps its place as its values grow.
pub(super) const Y_AXIS_MIN_W: f32 = 60.0;

/// The smallest of 1, 2 and 5 times a power of ten that is at least `v` (> 0).
fn nice_at_least(v: f64) -> f64 {
    let power = 10f64.powf(v.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * power)
        .find(|s| *s >= v * (1.0 - 1e-9))
        .unwrap_or(10.0 * power)
}

/// A plot axis's three grid steps, each a multiple of the one before (so that the labels of
/// two steps never fall between each other): from the finest of 1, 2 or 5 × 10ⁿ at least 18
/// points apart and no finer than `least` (1 for counts: no
/// fractional generation), then 1 → 5 → 10, 2 → 10 → 20, 5 → 10 → 50 of it. egui_plot's own
/// steps go by tens only, so an axis whose range spans slightly more than ten of its finest
/// labelled steps was numbered once (a hypervolume from 0 to 9,000 showed only "0").
pub fn nice_steps(input: &egui_plot::GridInput, least: f64) -> [f64; 3] {
    // Lines at least 18 points apart: a line of text apart, so that egui_plot numbers the
    // finest step (it skips labels closer than their height) and a plot a few lines high
    // still shows two numbers.
    steps_points_apart(input, least, 18.0)
}

/// egui_plot's finest grid spacing, points (`Plot::grid_spacing`'s default least): the
/// distance [`egui_plot::GridInput::base_step_size`] stands for.
const PLOT_MIN_GRID_SPACING_PT: f64 = 8.0;

/// About how wide one digit of the axes' numbers is, points (egui's body font).
const AXIS_DIGIT_W_PT: f64 = 7.0;

/// An x axis's grid steps: as [`nice_steps`], with the finest step at least as wide as the
/// axis's widest number and a digit's gap. egui_plot drops a number wider than its step, so
/// a narrow plot of 1,600 evaluations numbered 200 to 1000 and left 1200–1600 bare.
pub fn nice_x_steps(input: &egui_plot::GridInput, least: f64) -> [f64; 3] {
    let widest = input.bounds.0.abs().max(input.bounds.1.abs());
    let digits = if widest >= 1.0 {
        widest.log10().floor() + 1.0
    } else {
        1.0
    };
    steps_points_apart(input, least, (digits + 1.0) * AXIS_DIGIT_W_PT)
}

/// [`nice_steps`] with the finest step at least `points` apart (and no finer than `least`).
fn steps_points_apart(input: &egui_plot::GridInput, least: f64, points: f64) -> [f64; 3] {
    let base = (input.base_step_size * points / PLOT_MIN_GRID_SPACING_PT).max(least);
    if !(base.is_finite() && base > 0.0) {
        return [1.0, 5.0, 10.0];
    }
    let fine = nice_at_least(base);
    let power = 10f64.powf(fine.log10().floor());
    let (medium, large) = match (fine / power).round() as u32 {
        1 => (5.0, 10.0),
        2 => (10.0, 20.0),
        _ => (10.0, 50.0),
    };
    [fine, medium * power, large * power]
}

/// An axis number with as many decimals as its grid step needs: egui_plot's own rounds
/// `−log₁₀ step`, so a step of 0.05 got one decimal and −0.05 and −0.10 both read "−0.1" (a
/// Kheperax fitness axis repeated its labels).
pub fn tick_label(mark: egui_plot::GridMark, _range: &std::ops::RangeInclusive<f64>) -> String {
    let decimals = (-mark.step_size.log10() - 1e-9).ceil().max(0.0) as usize;
    egui::emath::format_with_decimals_in_range(mark.value, decimals..=decimals)
}

/// A grid spacer of [`nice_steps`].
pub fn nice_grid(least: f64) -> impl Fn(egui_plot::GridInput) -> Vec<egui_plot::GridMark> {
    egui_plot::uniform_grid_spacer(move |input| nice_steps(&input, least))
}

/// A grid spacer of [`nice_x_steps`].
pub fn nice_x_grid(least: f64) -> impl Fn(egui_plot::GridInput) -> Vec<egui_plot::GridMark> {
    egui_plot::uniform_grid_spacer(move |input| nice_x_steps(&input, least))
}

/// How many runs' colours a key's dots show at most.
const KEY_RUN_DOTS: usize = 3;

/// The colours of the first [`KEY_RUN_DOTS`] runs (fewer when the experiment has fewer).
pub(super) fn key_run_colors(view: &ExperimentView, alpha: u8) -> [Option<Color32>; KEY_RUN_DOTS] {
    let runs = view
        .plan
        .map_or(view.runs.len(), |p| p.runs.max(view.runs.len()));
    std::array::from_fn(|i| {
        (i < runs.max(1)).then(|| {
            let [r, g, b] = run_color(i);
            Color32::from_rgba_unmultiplied(r, g, b, alpha)
        })
    })
}

/// A mark of the Pareto plot's key.
#[derive(Clone, Copy)]
pub(super) enum KeyMark {
    /// Filled dots of this radius side by side, one in each colour given (the first runs'
    /// colours: each run's points are drawn in its own).
    Dots(f32, [Option<Color32>; KEY_RUN_DOTS]),
    /// A filled square: a run's colour.
    Swatch,
    /// A hollow diamond.
    Diamond,
    /// A hollow square.
    Square,
    /// A hollow circle.
    Ring,
}

/// A key of marks and names on wrapped rows; a mark and its name wrap together.
pub(super) fn key_ui(ui: &mut egui::Ui, entries: &[(KeyMark, Color32, String)]) {
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 6.0;
        for (mark, color, name) in entries {
            let galley = egui::WidgetText::from(egui::RichText::new(name).small()).into_galley(
                ui,
                Some(egui::TextWrapMode::Extend),
                f32::INFINITY,
                egui::TextStyle::Small,
            );
            // Known before it is placed, the entry's size lets the row wrap before it.
            let mark_w = mark_width(*mark);
            let size = egui::vec2(mark_w + 3.0 + galley.size().x, MARK.max(galley.size().y));
            let (rect, response) = ui.allocate_exact_size(size, egui::Sense::hover());
            response.widget_info(|| {
                egui::WidgetInfo::labeled(egui::accesskit::Role::Label, true, name)
            });
            let c = egui::pos2(rect.left() + mark_w / 2.0, rect.center().y);
            paint_mark(ui.painter(), *mark, *color, c);
            ui.painter().galley(
                egui::pos2(
                    rect.left() + mark_w + 3.0,
                    rect.center().y - galley.size().y / 2.0,
                ),
                galley,
                ui.visuals().text_color(),
            );
        }
    });
}

/// A key mark's height, and the width of every mark but a row of dots.
const MARK: f32 = 14.0;

/// The distance between the centres of a key's dots, in their radii.
const DOT_SPACING_RADII: f32 = 2.4;

fn mark_width(mark: KeyMark) -> f32 {
    match mark {
        KeyMark::Dots(radius, colors) => {
            let n = colors.iter().flatten().count().max(1) as f32;
            MARK.max(2.0 * radius + (n - 1.0) * DOT_SPACING_RADII * radius)
        }
        _ => MARK,
    }
}

/// Paints `mark` centred on `c`; `color` is the mark's, unless the mark carries its own.
fn paint_mark(p: &egui::Painter, mark: KeyMark, color: Color32, c: egui::Pos2) {
    let stroke = egui::Stroke::new(1.5, color);
    match mark {
        KeyMark::Dots(radius, colors) => {
            let shown: Vec<Color32> = colors.iter().flatten().copied().collect();
            let step = DOT_SPACING_RADII * radius;
            let first = c.x - step * (shown.len().max(1) - 1) as f32 / 2.0;
            for (i, dot) in shown.iter().enumerate() {
                p.circle_filled(egui::pos2(first + step * i as f32, c.y), radius, *dot);
            }
        }
        KeyMark::Swatch => {
            p.rect_filled(
                egui::Rect::from_center_size(c, egui::vec2(10.0, 10.0)),
                2.0,
                color,
            );
        }
        KeyMark::Diamond => {
            let d = 5.5;
            p.add(egui::Shape::closed_line(
                vec![
                    c + egui::vec2(0.0, -d),
                    c + egui::vec2(d, 0.0),
                    c + egui::vec2(0.0, d),
                    c + egui::vec2(-d, 0.0),
                ],
                stroke,
            ));
        }
        KeyMark::Square => {
            p.rect_stroke(
                egui::Rect::from_center_size(c, egui::vec2(9.0, 9.0)),
                0.0,
                stroke,
                egui::StrokeKind::Middle,
            );
        }
        KeyMark::Ring => {
            p.circle_stroke(c, 5.5, stroke);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_have_the_decimals_their_step_needs_and_never_repeat() {
        let label =
            |value, step_size| tick_label(egui_plot::GridMark { value, step_size }, &(0.0..=1.0));
        // egui_plot's own gave "-0.1" for both.
        assert_eq!(label(-0.05, 0.05), "-0.05");
        assert_eq!(label(-0.1, 0.05), "-0.10");
        assert_eq!(label(1.5, 0.5), "1.5");
        assert_eq!(label(0.02, 0.02), "0.02");
        assert_eq!(label(0.3, 0.1), "0.3");
        assert_eq!(label(25.0, 5.0), "25");
        assert_eq!(label(2000.0, 1000.0), "2000");
    }

    #[test]
    fn an_x_axis_finest_step_is_as_wide_as_its_widest_number() {
        // 1,600 evaluations over 200 points: 8 evaluations a point.
        let input = |hi: f64| egui_plot::GridInput {
            bounds: (0.0, hi),
            base_step_size: hi / 200.0 * PLOT_MIN_GRID_SPACING_PT,
        };
        let [fine, ..] = nice_steps(&input(1600.0), 1.0);
        let [x_fine, ..] = nice_x_steps(&input(1600.0), 1.0);
        // A line of text apart: 18 points = 144 evaluations, so a step of 200 (25 points),
        // narrower than "1200"'s four digits.
        assert_eq!(fine, 200.0);
        let points = |step: f64| step / 8.0;
        assert!(points(x_fine) >= 5.0 * AXIS_DIGIT_W_PT, "{x_fine}");
        assert_eq!(x_fine, 500.0);
        // More digits, wider steps; counts never step by less than one.
        let [x_fine_1e6, ..] = nice_x_steps(&input(1_000_000.0), 1.0);
        assert!(x_fine_1e6 / 5000.0 >= 8.0 * AXIS_DIGIT_W_PT, "{x_fine_1e6}");
        let [small, ..] = nice_x_steps(&input(3.0), 1.0);
        assert_eq!(small, 1.0);
    }
}
