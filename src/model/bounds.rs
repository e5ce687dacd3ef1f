//! A setting checked against its bounds: the one wording, naming the setting's key, of every "must be from … to …" that the configuration, the settings of the algorithms and the command line report.

use std::fmt::Display;
use std::ops::RangeInclusive;

/// A probability or a rate: from 0 to 1.
pub const PROBABILITY: RangeInclusive<f64> = 0.0..=1.0;

/// A finite real of at least 0 (a spread, a distribution index; `check_real` turns away the
/// infinite end).
pub const NON_NEGATIVE: RangeInclusive<f64> = 0.0..=f64::INFINITY;

/// Adds a problem to `out` when `v` lies outside `range`.
pub fn check_count<T: PartialOrd + Display>(
    out: &mut Vec<String>,
    key: &str,
    v: T,
    range: RangeInclusive<T>,
) {
    if !range.contains(&v) {
        out.push(format!(
            "{key} must be from {} to {}, got {v}",
            range.start(),
            range.end()
        ));
    }
}

/// Adds a problem to `out` when the real `v` lies outside `range` (NaN and infinities lie
/// outside every range; a range open above, `from..=f64::INFINITY`, is worded "at least").
pub fn check_real(out: &mut Vec<String>, key: &str, v: f64, range: RangeInclusive<f64>) {
    if !(v.is_finite() && range.contains(&v)) {
        let (from, to) = (range.start(), range.end());
        out.push(if to.is_infinite() {
            format!("{key} must be a finite number of at least {from}, got {v}")
        } else {
            format!("{key} must be from {from} to {to}, got {v}")
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_of_range_values_are_named_and_in_range_ones_pass() {
        let mut out = Vec::new();
        check_count(&mut out, "runs", 3, 1..=10);
        check_real(&mut out, "sigma", 0.5, 0.0..=1.0);
        assert!(out.is_empty());
        check_count(&mut out, "runs", 11, 1..=10);
        check_real(&mut out, "sigma", f64::NAN, 0.0..=1.0);
        check_real(&mut out, "sigma", f64::INFINITY, 0.0..=f64::INFINITY);
        check_real(&mut out, "eta", -1.0, NON_NEGATIVE);
        assert_eq!(
            out,
            [
                "runs must be from 1 to 10, got 11",
                "sigma must be from 0 to 1, got NaN",
                "sigma must be a finite number of at least 0, got inf",
                "eta must be a finite number of at least 0, got -1",
            ]
        );
    }
}
