//! The workbench's colours, shared by the figures, the Rerun recording and the GUI: one per run, one per kind of trial outcome, and a scale for values (an archive's cells).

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

/// Viridis (matplotlib's perceptually uniform scale) at eleven even stops, dark to bright.
const VIRIDIS: [[u8; 3]; 11] = [
    [68, 1, 84],
    [72, 36, 117],
    [65, 68, 135],
    [53, 95, 141],
    [42, 120, 142],
    [33, 145, 140],
    [34, 168, 132],
    [68, 191, 112],
    [122, 209, 81],
    [189, 223, 38],
    [253, 231, 37],
];

/// The colour of a value at `t` of its range (0 the lowest, 1 the highest; clamped, NaN the
/// lowest) on the viridis scale: an archive's cells by their best fitness or hypervolume.
pub fn value_color(t: f64) -> [u8; 3] {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let x = t * (VIRIDIS.len() - 1) as f64;
    let k = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - k as f64;
    let (a, b) = (VIRIDIS[k], VIRIDIS[k + 1]);
    std::array::from_fn(|i| {
        (f64::from(a[i]) + f * (f64::from(b[i]) - f64::from(a[i]))).round() as u8
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_value_scale_runs_from_dark_to_bright_and_clamps() {
        assert_eq!(value_color(0.0), VIRIDIS[0]);
        assert_eq!(value_color(1.0), VIRIDIS[10]);
        assert_eq!(value_color(-3.0), VIRIDIS[0]);
        assert_eq!(value_color(7.0), VIRIDIS[10]);
        assert_eq!(value_color(f64::NAN), VIRIDIS[0]);
        assert_eq!(value_color(0.5), VIRIDIS[5]);
        let brightness = |c: [u8; 3]| c.iter().map(|&v| u32::from(v)).sum::<u32>();
        let steps: Vec<u32> = (0..=20)
            .map(|k| brightness(value_color(f64::from(k) / 20.0)))
            .collect();
        assert!(steps.windows(2).all(|w| w[0] <= w[1]), "{steps:?}");
    }
}
