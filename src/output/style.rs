//! The workbench's colours, shared by the figures, the Rerun recording and the GUI: one per run, and one per kind of trial outcome.

/// The run palette (matplotlib's `tab10`): run `r` is drawn in `RUN_PALETTE[r % 10]`.
pub const RUN_PALETTE: [[u8; 3]; 10] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [127, 127, 127],
    [188, 189, 34],
    [23, 190, 207],
];

/// One colour per run, easy to tell apart.
pub fn run_color(run: usize) -> [u8; 3] {
    RUN_PALETTE[run % RUN_PALETTE.len()]
}

/// A colour as `#rrggbb`, for SVG.
pub fn hex([r, g, b]: [u8; 3]) -> String {
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// The colour of a robustness trial's path by how it ended: reached within the limit, only
/// within 3× it, or not at all.
pub fn outcome_color(outcome: crate::experiment::robustness::TrialOutcome) -> [u8; 3] {
    use crate::experiment::robustness::TrialOutcome;
    match outcome {
        TrialOutcome::Success => [44, 160, 44],
        TrialOutcome::LateSuccess => [255, 159, 28],
        TrialOutcome::Failure => [214, 39, 40],
    }
}

/// Viridis (matplotlib's perceptually uniform colour map), sampled at nine evenly spaced
/// points: [`value_color`] interpolates between them.
const VIRIDIS: [[u8; 3]; 9] = [
    [68, 1, 84],
    [71, 44, 122],
    [59, 81, 139],
    [44, 113, 142],
    [33, 144, 141],
    [39, 173, 129],
    [92, 200, 99],
    [170, 220, 50],
    [253, 231, 37],
];

/// The colour of a value at `t` of its range (0: the lowest, 1: the highest; clamped, NaN as
/// 0), on viridis: what colours an archive's cells by their value, in every view of it.
pub fn value_color(t: f64) -> [u8; 3] {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let x = t * (VIRIDIS.len() - 1) as f64;
    let k = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - k as f64;
    let (a, b) = (VIRIDIS[k], VIRIDIS[k + 1]);
    std::array::from_fn(|i| {
        (f64::from(a[i]) + (f64::from(b[i]) - f64::from(a[i])) * f).round() as u8
    })
}
