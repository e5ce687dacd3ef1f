//! The paper's facts that reports compare with: its five environments (their stems, its names for them, its Table 3) and its global front (Table 2) — the one copy every report, figure and view reads.

/// One of the paper's five environments, with its row of Table 3 (success of the front's
/// controllers over 3 fresh-noise trials each, and their mean time to reach the emitter).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Environment {
    /// The bundled maze's stem (`mazes/<stem>.json`).
    pub stem: &'static str,
    /// The paper's name for it.
    pub name: &'static str,
    /// Table 3: successful trials, %.
    pub success_pct: f64,
    /// Table 3: mean time to reach the emitter's range over the successful trials, s.
    pub mean_time_secs: f64,
}

/// The paper's five environments in its order: the arena it evolves in (its "Original"),
/// then the four unseen mazes of the robustness tests.
pub const ENVIRONMENTS: [Environment; 5] = [
    Environment {
        stem: "arena",
        name: "Original",
        success_pct: 67.78,
        mean_time_secs: 11.668,
    },
    Environment {
        stem: "o-maze",
        name: "Maze O",
        success_pct: 45.67,
        mean_time_secs: 28.781,
    },
    Environment {
        stem: "t-maze",
        name: "Maze T",
        success_pct: 40.33,
        mean_time_secs: 30.544,
    },
    Environment {
        stem: "8-maze",
        name: "Maze 8",
        success_pct: 18.67,
        mean_time_secs: 55.67,
    },
    Environment {
        stem: "s-maze",
        name: "Maze -S-",
        success_pct: 9.79,
        mean_time_secs: 58.73,
    },
];

/// A point of the paper's global front (its Table 2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrontPoint {
    /// F1, the homing fitness.
    pub f1: f64,
    /// F2, the switched-on hidden neurons.
    pub hidden_neurons: usize,
}

/// The paper's global front (Table 2), by hidden neurons.
pub const GLOBAL_FRONT: [FrontPoint; 4] = [
    FrontPoint {
        f1: 109.9,
        hidden_neurons: 1,
    },
    FrontPoint {
        f1: 195.15,
        hidden_neurons: 2,
    },
    FrontPoint {
        f1: 304.16,
        hidden_neurons: 4,
    },
    FrontPoint {
        f1: 388.95,
        hidden_neurons: 10,
    },
];

/// The paper's environment of a maze stem, if it is one.
pub fn environment(stem: &str) -> Option<&'static Environment> {
    ENVIRONMENTS.iter().find(|e| e.stem == stem)
}

/// A maze's name in reports: the paper's for its environments, the stem for any other.
pub fn display_name(stem: &str) -> &str {
    environment(stem).map_or(stem, |e| e.name)
}

/// Whether any of these mazes is one of the paper's environments, so that a robustness table
/// of them sits beside its Table 3.
pub fn beside_table3<'a>(stems: impl IntoIterator<Item = &'a str>) -> bool {
    stems.into_iter().any(|s| environment(s).is_some())
}

/// A robustness table's title, naming the paper's Table 3 when it sits beside it.
pub fn robustness_title(beside_table3: bool) -> &'static str {
    if beside_table3 {
        "Robustness (the paper's Table 3)"
    } else {
        "Robustness"
    }
}

/// The paper's F1 at a front size, if its Table 2 has one.
pub fn front_f1(hidden_neurons: usize) -> Option<f64> {
    GLOBAL_FRONT
        .iter()
        .find(|p| p.hidden_neurons == hidden_neurons)
        .map(|p| p.f1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_rows_are_found_by_stem() {
        assert_eq!(display_name("s-maze"), "Maze -S-");
        assert_eq!(display_name("val-3"), "val-3");
        assert_eq!(environment("8-maze").map(|e| e.success_pct), Some(18.67));
        assert_eq!(front_f1(4), Some(304.16));
        assert_eq!(front_f1(3), None);
    }
}
