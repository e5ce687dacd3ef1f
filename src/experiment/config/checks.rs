//! A configuration's values checked against their bounds before anything runs: every problem named by its key, and what a too-large experiment would cost.

use super::bounds;
use super::schema::{ExperimentConfig, MazeFamilies};
use crate::model::bounds::{check_count, check_real};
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
        let generated = self
            .evolution
            .generated
            .as_ref()
            .map_or(0, |g| g.total_count());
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
                "evolution.generated.resample_every",
                g.resample_every,
                1..=self.generations.max(1),
            );
            self.check_families(&mut out, "evolution.generated", g, bounds::GENERATED_MAZES);
        }
        if let Some(v) = &self.evolution.validation {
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
            self.check_families(
                &mut out,
                "evolution.validation",
                v,
                bounds::VALIDATION_MAZES,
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
            AlgorithmName::MapElites => ("map_elites.batch_size", self.map_elites.batch_size),
            AlgorithmName::Mome => ("mome.batch_size", self.mome.batch_size),
        };
        out.extend(self.task_problems());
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
        // Each key within its bound, their product may still be centuries of work.
        if out.is_empty() && self.most_episodes() > bounds::MAX_EPISODES {
            out.push(format!(
                "runs × evaluations × episodes per evaluation must be at most {:.0e} episodes{}: lower runs, generations, the population, the mazes, episodes_per_maze or the trials",
                bounds::MAX_EPISODES,
                self.cost_note()
            ));
        }
        out
    }

    /// The episodes one evaluation of an individual drives: every training maze, named and
    /// generated, `evolution.episodes_per_maze` times — the count the runs add up.
    pub fn episodes_per_evaluation(&self) -> u64 {
        let generated = self
            .evolution
            .generated
            .as_ref()
            .map_or(0, |g| g.total_count());
        ((self.evolution.mazes.len() + generated) * self.evolution.episodes_per_maze.max(1)) as u64
    }

    /// The problems of the mazes generated in families under `table`: the first family's
    /// (`count`, `spec`), each further one's (`families[i].count`, `families[i].spec`), and
    /// their total, each count within `range`. A spec is checked as it will be used: with the
    /// episode's time limit, when set.
    fn check_families(
        &self,
        out: &mut Vec<String>,
        table: &str,
        mazes: &impl MazeFamilies,
        range: std::ops::RangeInclusive<usize>,
    ) {
        let more = mazes.more().iter().enumerate();
        let families = std::iter::once((table.to_owned(), mazes.first()))
            .chain(more.map(|(i, f)| (format!("{table}.families[{i}]"), *f)));
        for (key, f) in families {
            check_count(out, &format!("{key}.count"), f.count, range.clone());
            out.extend(
                self.generator_spec(f.spec)
                    .problems()
                    .into_iter()
                    .map(|p| format!("{key}.spec: {p}")),
            );
        }
        if !mazes.more().is_empty() {
            check_count(
                out,
                &format!("{table} (count and the families' counts together)"),
                mazes.total_count(),
                range,
            );
        }
    }

    /// The episodes validating one candidate costs (`evolution.validation`): its generated
    /// mazes and, with `with_training_mazes`, the named ones, `episodes_per_maze` times each.
    pub fn validation_episodes_per_candidate(&self) -> u64 {
        self.evolution.validation.as_ref().map_or(0, |v| {
            let named = if v.with_training_mazes {
                self.evolution.mazes.len()
            } else {
                0
            };
            ((v.total_count() + named) * v.episodes_per_maze.max(1)) as u64
        })
    }

    /// The most episodes the experiment can take, counted as its runs count them: each run's
    /// evaluations at their most (the initial population; every generation's children, PDE
    /// trying `max_child_attempts` per slot; the population again at each new sample of
    /// generated mazes) × [`ExperimentConfig::episodes_per_evaluation`], its validation (the
    /// last population and every hall-of-fame front, at most a population each), and the
    /// robustness trials of a front as large as the population. A real number: the product
    /// of keys within their bounds overflows an integer.
    pub fn most_episodes(&self) -> f64 {
        let population = self.algorithm_config().population() as f64;
        let generations = self.generations as f64;
        let children = self.algorithm_config().evaluations_per_generation();
        // A QD archive holds at most a front per cell: the candidates validation drives.
        let kept = self.qd_params().map_or(population, |q| {
            let cells = match &q.archive {
                crate::model::evo::qd::TessellationSpec::Grid { bins } => {
                    bins.iter().map(|&b| b as f64).product::<f64>()
                }
                crate::model::evo::qd::TessellationSpec::Cvt { centroids, .. } => *centroids as f64,
            };
            if self.algorithm == AlgorithmName::Mome {
                cells * q.max_front as f64
            } else {
                cells
            }
        });
        let resamples = self
            .evolution
            .generated
            .as_ref()
            .map_or(0.0, |g| (self.generations / g.resample_every.max(1)) as f64);
        let evaluations = population + generations * children + resamples * kept;
        let candidates = self.evolution.validation.as_ref().map_or(0.0, |v| {
            let fronts = match v.hall_of_fame_every {
                0 => 0.0,
                k => (self.generations / k) as f64,
            };
            kept * (1.0 + fronts)
        });
        let trials = if self.robustness.enabled {
            kept * self.robustness.mazes.len() as f64 * self.robustness.trials as f64
        } else {
            0.0
        };
        self.runs as f64
            * (evaluations * self.episodes_per_evaluation() as f64
                + candidates * self.validation_episodes_per_candidate() as f64
                + trials)
    }

    /// What the experiment would cost, as a note for messages about sizes beyond their bounds.
    fn cost_note(&self) -> String {
        let episodes = self.most_episodes();
        // 60 s episodes cost about 2 ms of one core on this project's machine (BENCHMARKS.md).
        let core_years = episodes * SECS_PER_EPISODE / (365.25 * 24.0 * 3600.0);
        format!(
            " (it would simulate about {episodes:.1e} episodes, some {core_years:.1e} core-years)"
        )
    }
}

/// One core's time for a 60-s episode, seconds (BENCHMARKS.md: about 2 ms).
const SECS_PER_EPISODE: f64 = 2e-3;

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
