//! Numeric fields bounded by the validation's own ranges, which say so when they change what was typed (out of range, not a whole number, not a number) instead of clamping silently.

use std::cell::RefCell;
use std::ops::RangeInclusive;

use egui::emath::Numeric;

/// The last adjustment a field made to what was typed this frame, in words naming the field.
#[derive(Debug, Default)]
pub struct FieldNotes(RefCell<Option<String>>);

impl FieldNotes {
    /// A new, empty note.
    pub fn new() -> Self {
        Self::default()
    }

    fn set(&self, note: String) {
        *self.0.borrow_mut() = Some(note);
    }

    /// The note, if a field adjusted what was typed.
    pub fn take(&self) -> Option<String> {
        self.0.borrow_mut().take()
    }
}

/// A number as the notes print it: integers without decimals.
fn number(v: f64, integral: bool) -> String {
    if integral {
        format!("{v:.0}")
    } else {
        format!("{v}")
    }
}

/// What egui's own parser reads: whitespace ignored, the minus sign `−` as `-`.
fn parse_number(text: &str) -> Option<f64> {
    let cleaned: String = text
        .chars()
        .filter(|c| !c.is_whitespace())
        .map(|c| if c == '−' { '-' } else { c })
        .collect();
    cleaned.parse().ok().filter(|v: &f64| !v.is_nan())
}

/// What a field makes of typed text: the value it takes (`None`: the text is ignored) and a note
/// when that is not what was typed.
pub fn interpret<Num: Numeric>(
    text: &str,
    range: &RangeInclusive<Num>,
    current: Num,
    what: &str,
) -> (Option<f64>, Option<String>) {
    let (lo, hi) = (range.start().to_f64(), range.end().to_f64());
    let int = Num::INTEGRAL;
    let Some(v) = parse_number(text) else {
        return (
            None,
            Some(format!(
                "{what}: '{}' is not a number; it stays {}",
                text.trim(),
                number(current.to_f64(), int)
            )),
        );
    };
    let (kept, why) = if v < lo {
        (lo, format!("below the least allowed, {}", number(lo, int)))
    } else if v > hi {
        (hi, format!("above the most allowed, {}", number(hi, int)))
    } else if int && v.fract() != 0.0 {
        (v.round(), "not a whole number".to_owned())
    } else {
        return (Some(v), None);
    };
    (
        Some(kept),
        Some(format!(
            "{what}: {} is {why}; set to {}",
            number(v, false),
            number(kept, int)
        )),
    )
}

/// A drag value over `range` (which must be the validation's bounds) whose typed text is
/// checked when the edit ends; adjustments are written to `notes`, naming the field `what`.
pub fn bounded<'a, Num: Numeric>(
    value: &'a mut Num,
    range: RangeInclusive<Num>,
    what: &'a str,
    notes: &'a FieldNotes,
) -> egui::DragValue<'a> {
    let current = *value;
    let parser_range = range.clone();
    egui::DragValue::new(value)
        .range(range)
        .update_while_editing(false)
        .custom_parser(move |text| {
            let (v, note) = interpret(text, &parser_range, current, what);
            if let Some(n) = note {
                notes.set(n);
            }
            v
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typed_values_outside_the_bounds_are_set_to_the_nearest_bound_and_said_so() {
        let (v, note) = interpret("-5", &(4usize..=10_000), 8, "population");
        assert_eq!(v, Some(4.0));
        assert_eq!(
            note.as_deref(),
            Some("population: -5 is below the least allowed, 4; set to 4")
        );
        let (v, note) = interpret("5", &(0.0..=1.0), 0.7, "crossover");
        assert_eq!(v, Some(1.0));
        assert!(note.is_some_and(|n| n.contains("above the most allowed, 1")));
        let (v, note) = interpret("abc", &(1usize..=10), 3, "runs");
        assert_eq!(v, None);
        assert_eq!(
            note.as_deref(),
            Some("runs: 'abc' is not a number; it stays 3")
        );
        let (v, note) = interpret("2.5", &(1usize..=10), 3, "runs");
        assert_eq!(v, Some(3.0));
        assert!(note.is_some_and(|n| n.contains("not a whole number")));
        assert_eq!(
            interpret(" 7 ", &(1usize..=10), 3, "runs"),
            (Some(7.0), None)
        );
        assert_eq!(interpret("−1", &(-2.0..=0.0), 0.0, "x"), (Some(-1.0), None));
    }
}
