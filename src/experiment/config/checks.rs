//! A configuration's values checked against their bounds before anything runs: every problem named by its key, and what a too-large experiment would cost.

use super::bounds;
use super::schema::ExperimentConfig;
use crate::model::evo::AlgorithmName;

impl ExperimentConfig {
    /// Every out-of-range value, naming its key.
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        if let Some(p) = name_problem(&self.name) {
            out.push(p);
        }
        for (key, v, range) in [
            ("runs", self.runs, bounds::RUNS),
            ("generations", self.generations, bounds::GENERATIONS),
        ] {
            if !range.contains(&v) {
                let note = if v > *range.end() {
                    self.cost_note()
                } else {
                    String::new()
                };
                out.push(format!(
                    "{key} must be from {} to {}, got {v}{note}",
                    range.start(),
                    range.end()
                ));
            }
        }
        check_count(&mut out, "threads", self.threads, bounds::THREADS);
        check_count(
            &mut out,
            "concurrent_runs",
            self.concurrent_runs,
            bounds::CONCURRENT_RUNS,
        );
        let generated = self.evolution.generated.as_ref().map_or(0, |g| g.count);
        if self.evolution.mazes.is_empty() && generated == 0 {
            out.push(
                "evolution.mazes must name at least one maze (or ask for evolution.generated ones)"
                    .to_owned(),
            );
        } else {
            check_count(
                &mut out,
                "evolution.mazes (their number, generated ones included)",
                self.evolution.mazes.len() + generated,
                bounds::MAZES,
            );
        }
        if let Some(g) = &self.evolution.generated {
            check_count(
                &mut out,
                "evolution.generated.count",
                g.count,
                bounds::GENERATED_MAZES,
            );
            check_count(
                &mut out,
                "evolution.generated.resample_every",
                g.resample_every,
                1..=self.generations.max(1),
            );
            // Checked as it will be used: with the episode's time limit, when set.
            out.extend(
                self.generator_spec(g.spec)
                    .problems()
                    .into_iter()
                    .map(|p| format!("evolution.generated.spec: {p}")),
            );
        }
        if let Some(v) = &self.evolution.validation {
            check_count(
                &mut out,
                "evolution.validation.count",
                v.count,
                bounds::VALIDATION_MAZES,
            );
            check_count(
                &mut out,
                "evolution.validation.episodes_per_maze",
                v.episodes_per_maze,
                bounds::EPISODES_PER_MAZE,
            );
            check_count(
                &mut out,
                "evolution.validation.hall_of_fame_every",
                v.hall_of_fame_every,
                0..=self.generations,
            );
            out.extend(
                self.generator_spec(v.spec)
                    .problems()
                    .into_iter()
                    .map(|p| format!("evolution.validation.spec: {p}")),
            );
            if v.with_training_mazes && self.evolution.mazes.is_empty() {
                out.push(
                    "evolution.validation.with_training_mazes needs named evolution.mazes to validate in"
                        .to_owned(),
                );
            }
        }
        if self.robustness.enabled {
            check_count(
                &mut out,
                "robustness.mazes (their number)",
                self.robustness.mazes.len(),
                bounds::MAZES,
            );
            check_count(
                &mut out,
                "robustness.trials",
                self.robustness.trials,
                bounds::TRIALS,
            );
        }
        check_count(
            &mut out,
            "evolution.episodes_per_maze",
            self.evolution.episodes_per_maze,
            bounds::EPISODES_PER_MAZE,
        );
        check_real(
            &mut out,
            "evolution.progress_bonus",
            self.evolution.progress_bonus,
            bounds::PROGRESS_BONUS,
        );
        check_real(
            &mut out,
            "noise.wheel_slip_rel",
            self.noise.wheel_slip_rel,
            bounds::WHEEL_SLIP_REL,
        );
        if let Some(t) = self.episode.time_limit_secs {
            check_real(
                &mut out,
                "episode.time_limit_secs",
                t,
                bounds::TIME_LIMIT_SECS,
            );
        }
        check_count(
            &mut out,
            "episode.trajectory_stride_steps",
            self.episode.trajectory_stride_steps,
            bounds::TRAJECTORY_STRIDE_STEPS,
        );
        if let Some(n) = &self.novelty {
            out.extend(n.problems());
        }
        check_count(
            &mut out,
            "controller.min_hidden_neurons",
            self.controller.min_hidden_neurons,
            bounds::MIN_HIDDEN_NEURONS,
        );
        if self.controller.direct_links && !self.controller.kind.supports_direct_links() {
            out.push(format!(
                "controller.direct_links needs a recurrent network (kind = \"recurrent\" or \"ctrnn\"), not kind = \"{}\"",
                self.controller.kind.name()
            ));
        }
        let (key, population) = match self.algorithm {
            AlgorithmName::Pde => ("pde.population", self.pde.population),
            AlgorithmName::Nsga2 => ("nsga2.population", self.nsga2.population),
        };
        if population > *bounds::POPULATION.end() {
            out.push(format!(
                "{key} must be at most {}, got {population}{}",
                bounds::POPULATION.end(),
                self.cost_note()
            ));
        } else {
            out.extend(self.algorithm_config().problems());
        }
        if self.algorithm == AlgorithmName::Pde
            && self.pde.max_child_attempts > *bounds::CHILD_ATTEMPTS.end()
        {
            out.push(format!(
                "pde.max_child_attempts must be at most {}, got {}",
                bounds::CHILD_ATTEMPTS.end(),
                self.pde.max_child_attempts
            ));
        }
        out
    }

    /// What the experiment would cost, as a note for messages about sizes beyond their bounds.
    fn cost_note(&self) -> String {
        let population = self.algorithm_config().population() as f64;
        let attempts = match self.algorithm {
            AlgorithmName::Pde => f64::from(self.pde.max_child_attempts.max(1)),
            AlgorithmName::Nsga2 => 1.0,
        };
        let episodes = self.runs as f64
            * population
            * (1.0 + self.generations as f64 * attempts)
            * self.evolution.mazes.len().max(1) as f64
            * self.evolution.episodes_per_maze.max(1) as f64;
        // 60 s episodes cost about 2 ms of one core on this project's machine (BENCHMARKS.md).
        let core_years = episodes * 2e-3 / (365.25 * 24.0 * 3600.0);
        format!(
            " (it would simulate about {episodes:.1e} episodes, some {core_years:.1e} core-years)"
        )
    }
}

/// What is wrong with an experiment's name, if anything: it names its results folder
/// (`results/<name>`), so it must be a plain file name — not empty, no folder separator, not
/// `.` or `..`, no control character — or `--force` could clear a folder it does not name.
fn name_problem(name: &str) -> Option<String> {
    let problem = if name.trim().is_empty() {
        "it is empty"
    } else if name.contains(['/', '\\']) {
        "it has a folder separator (/ or \\)"
    } else if name == "." || name == ".." {
        "it names a folder itself"
    } else if name.chars().any(char::is_control) {
        "it has a control character"
    } else {
        return None;
    };
    Some(format!(
        "name must be a plain file name (it names the results folder results/<name>), got {name:?}: {problem}"
    ))
}

/// Checks a count against its bounds.
pub(super) fn check_count<T: PartialOrd + std::fmt::Display>(
    out: &mut Vec<String>,
    key: &str,
    v: T,
    range: std::ops::RangeInclusive<T>,
) {
    if !range.contains(&v) {
        out.push(format!(
            "{key} must be from {} to {}, got {v}",
            range.start(),
            range.end()
        ));
    }
}

/// Checks a real value against its bounds (NaN and infinities are out of every bound).
pub(super) fn check_real(
    out: &mut Vec<String>,
    key: &str,
    v: f64,
    range: std::ops::RangeInclusive<f64>,
) {
    if !(v.is_finite() && range.contains(&v)) {
        out.push(format!(
            "{key} must be from {} to {}, got {v}",
            range.start(),
            range.end()
        ));
    }
}
