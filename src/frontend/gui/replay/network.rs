//! The replay's drawing of a Khepera controller's network: its inputs, its switched-on hidden neurons, its outputs, each link coloured by its weight, a recurrent network's memory links as loops and arcs, direct input-to-output links as curves under the hidden column.

use egui::{Color32, Pos2, Stroke, pos2, vec2};

use crate::model::ann::{MAX_HIDDEN, NUM_INPUTS, NUM_OUTPUTS};
use crate::model::brain::Brain;
use crate::model::recurrent::HiddenState;

/// The least width of a network drawing, pixels (egui's points).
const NETWORK_MIN_WIDTH_PX: f32 = 160.0;

/// The homing network's drawing: its height's bounds, pixels, and the room left and right
/// for the names of its nine inputs and two outputs.
const HOMING_NETWORK_HEIGHT_PX: std::ops::RangeInclusive<f32> = 230.0..=480.0;
const HOMING_NETWORK_SIDE_PX: f32 = 34.0;

/// A network drawing's height as a share of its width (before `height_px` bounds it).
const NETWORK_HEIGHT_PER_WIDTH: f32 = 0.75;

/// Room for a network drawing, as wide as the column and a little less high (it grows with
/// the window, its height within `height_px`): its painter, its rect, and the rect less
/// `side_margin_px` on the left and right (where the inputs' and outputs' names go).
pub(super) fn network_area(
    ui: &mut egui::Ui,
    height_px: std::ops::RangeInclusive<f32>,
    side_margin_px: f32,
) -> (egui::Painter, egui::Rect, egui::Rect) {
    let w = ui.available_width().max(NETWORK_MIN_WIDTH_PX);
    let h = (w * NETWORK_HEIGHT_PER_WIDTH).clamp(*height_px.start(), *height_px.end());
    let (rect, _) = ui.allocate_exact_size(vec2(w, h), egui::Sense::hover());
    (
        ui.painter_at(rect),
        rect,
        rect.shrink2(vec2(side_margin_px, 0.0)),
    )
}

/// The network with its active hidden neurons and one step's activations (`inputs`,
/// `hidden`, `outputs`).
pub fn network_ui(
    ui: &mut egui::Ui,
    net: &Brain,
    inputs: [f64; NUM_INPUTS],
    hidden: HiddenState,
    outputs: [f64; NUM_OUTPUTS],
) {
    // Room for the input and output names outside their nodes.
    let (painter, rect, inner) = network_area(ui, HOMING_NETWORK_HEIGHT_PX, HOMING_NETWORK_SIDE_PX);
    let col = |k: f32| inner.left() + inner.width() * k;
    // Direct links pass in a band of their own under the columns.
    let band = if net.has_direct_links() {
        DIRECT_LOWEST_INSET_PX + DIRECT_NEST_PX * NUM_INPUTS as f32
    } else {
        0.0
    };
    let node = |x: f32, i: usize, n: usize| -> Pos2 {
        pos2(
            x,
            rect.top() + 12.0 + (rect.height() - 24.0 - band) * (i as f32 + 0.5) / n as f32,
        )
    };
    let (xi, xh, xo) = (col(0.0), col(0.5), col(1.0));
    for h in (0..MAX_HIDDEN).filter(|&h| net.is_active(h)) {
        for i in 0..NUM_INPUTS {
            painter.line_segment(
                [node(xi, i, NUM_INPUTS), node(xh, h, MAX_HIDDEN)],
                weight_stroke(net.weight_in(h, i)),
            );
        }
        for o in 0..NUM_OUTPUTS {
            painter.line_segment(
                [node(xh, h, MAX_HIDDEN), node(xo, o, NUM_OUTPUTS)],
                weight_stroke(net.weight_out(o, h)),
            );
        }
    }
    let recurrent_links = recurrent_links_ui(&painter, net, |h| node(xh, h, MAX_HIDDEN));
    // Direct input → output links: curves sagging under the hidden column.
    let mut direct_links = 0;
    for i in 0..NUM_INPUTS {
        for o in 0..NUM_OUTPUTS {
            let Some(w) = net.weight_direct(o, i).filter(|&w| w != 0.0) else {
                continue;
            };
            let (a, b) = (node(xi, i, NUM_INPUTS), node(xo, o, NUM_OUTPUTS));
            // Each input's curves pass at their own depth (the lowest input's lowest),
            // inside the bottom edge where the painter clips. A quadratic curve from a to
            // b with control c has its extreme at (ab − c²)/(a + b − 2c): for a lowest
            // point L, c = L + √((L − a)(L − b)).
            let lowest = rect.bottom()
                - DIRECT_LOWEST_INSET_PX
                - DIRECT_NEST_PX * (NUM_INPUTS - 1 - i) as f32;
            let reach = ((lowest - a.y).max(0.0) * (lowest - b.y).max(0.0)).sqrt();
            let control = pos2(xh, lowest + reach);
            painter.add(egui::epaint::QuadraticBezierShape::from_points_stroke(
                [a, control, b],
                false,
                Color32::TRANSPARENT,
                weight_stroke(w),
            ));
            direct_links += 1;
        }
    }
    let shade = |v: f64| Color32::from_gray((40.0 + 200.0 * v.clamp(0.0, 1.0)) as u8);
    let names = ["ds0", "ds1", "ds2", "ds3", "ds4", "ds5", "ds6", "ds7", "RF"];
    for (i, name) in names.iter().enumerate() {
        let p = node(xi, i, NUM_INPUTS);
        painter.circle(p, 6.0, shade(inputs[i]), Stroke::new(1.0, Color32::BLACK));
        painter.text(
            p - vec2(10.0, 0.0),
            egui::Align2::RIGHT_CENTER,
            *name,
            egui::FontId::proportional(10.0),
            ui.visuals().text_color(),
        );
    }
    for h in 0..MAX_HIDDEN {
        let p = node(xh, h, MAX_HIDDEN);
        if net.is_active(h) {
            painter.circle(p, 5.0, shade(hidden[h]), Stroke::new(1.0, Color32::BLACK));
        } else {
            painter.circle_stroke(p, 4.0, Stroke::new(1.0, Color32::from_gray(170)));
        }
    }
    for (o, name) in ["left", "right"].iter().enumerate() {
        let p = node(xo, o, NUM_OUTPUTS);
        painter.circle(p, 7.0, shade(outputs[o]), Stroke::new(1.0, Color32::BLACK));
        painter.text(
            p + vec2(10.0, 0.0),
            egui::Align2::LEFT_CENTER,
            *name,
            egui::FontId::proportional(10.0),
            ui.visuals().text_color(),
        );
    }
    let memory = match recurrent_links {
        Some(n) => format!(
            "; {} recurrent links (last step's hidden state), drawn as arcs right of the hidden column",
            n
        ),
        None => String::new(),
    };
    let memory = if net.has_direct_links() {
        format!(
            "{memory}; {direct_links} direct input-to-output links, drawn as curves under the hidden column"
        )
    } else {
        memory
    };
    // A CTRNN's time constants, top to bottom.
    let times: Vec<String> = (0..MAX_HIDDEN)
        .filter(|&h| net.is_active(h))
        .filter_map(|h| net.time_constant_steps(h))
        .map(|t| format!("{t:.1}"))
        .collect();
    let memory = if times.is_empty() {
        memory
    } else {
        format!(
            "{memory}; time constants, top to bottom: {} control steps",
            times.join(", ")
        )
    };
    ui.add(
        egui::Label::new(format!(
            "{} network: {} of {MAX_HIDDEN} hidden neurons switched on (hollow: off); blue +, red − weights{memory}",
            net.kind().name(),
            net.active_hidden(),
        ))
        .wrap(),
    );
}

/// A recurrent network's links between its switched-on hidden neurons (the non-zero
/// weights): a loop for a neuron's own, an arc bulging right (wider the further apart) for
/// a lateral one. Returns how many it drew, or `None` for a feed-forward network.
fn recurrent_links_ui(
    painter: &egui::Painter,
    net: &Brain,
    hidden_node: impl Fn(usize) -> Pos2,
) -> Option<usize> {
    if net.kind().is_feed_forward() {
        return None;
    }
    let active: Vec<usize> = (0..MAX_HIDDEN).filter(|&h| net.is_active(h)).collect();
    let mut drawn = 0;
    for &to in &active {
        for &from in &active {
            // A zero weight is no link (a feed-forward genome lifted into a recurrent one
            // has only those).
            let Some(w) = net.weight_recurrent(to, from).filter(|&w| w != 0.0) else {
                continue;
            };
            let stroke = weight_stroke(w);
            let (a, b) = (hidden_node(from), hidden_node(to));
            if to == from {
                painter.circle_stroke(
                    a + vec2(SELF_LOOP_OFFSET_PX, 0.0),
                    SELF_LOOP_RADIUS_PX,
                    stroke,
                );
            } else {
                let bulge = ARC_BULGE_PX + ARC_BULGE_PER_PX * (b.y - a.y).abs();
                let control = pos2(a.x + bulge, (a.y + b.y) / 2.0);
                painter.add(egui::epaint::QuadraticBezierShape::from_points_stroke(
                    [a, control, b],
                    false,
                    Color32::TRANSPARENT,
                    stroke,
                ));
            }
            drawn += 1;
        }
    }
    Some(drawn)
}

/// How far above the network's bottom edge the lowest input's direct links pass at their
/// lowest, and how much higher each input above it passes, points.
const DIRECT_LOWEST_INSET_PX: f32 = 4.0;
const DIRECT_NEST_PX: f32 = 5.0;

/// A self-connection's loop: its centre right of the neuron, and its radius, points.
const SELF_LOOP_OFFSET_PX: f32 = 9.0;
const SELF_LOOP_RADIUS_PX: f32 = 4.5;
/// A lateral link's arc bulges right of the hidden column by this much, plus a share of the
/// distance between its two neurons (so nested arcs do not overlap), points.
const ARC_BULGE_PX: f32 = 12.0;
const ARC_BULGE_PER_PX: f32 = 0.35;

/// A link's stroke: blue for a positive weight, red for a negative one, bolder the larger.
pub fn weight_stroke(w: f64) -> Stroke {
    let a = (w.abs() / 3.0).min(1.0) as f32;
    let c = if w >= 0.0 {
        Color32::from_rgba_unmultiplied(30, 120, 220, (a * 200.0) as u8)
    } else {
        Color32::from_rgba_unmultiplied(220, 60, 40, (a * 200.0) as u8)
    };
    Stroke::new(0.5 + a * 1.5, c)
}
