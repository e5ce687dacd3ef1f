//! The UI's own copy of an experiment's state, built from the event stream or a results folder: fronts, history, robustness, selectable controllers.

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::experiment::archive::ArchiveSnapshot;
use crate::experiment::generation::{GenerationRecord, HistoryRow, PopulationMember};
use crate::experiment::mazes::NamedMaze;
use crate::experiment::records::{ControllerKey, FrontController};
use crate::experiment::robustness::RobustnessResults;
use crate::experiment::runner::{Event, ValidatedFront};
use crate::output::results::LoadedResults;

use super::trajectories::Driven;

/// A results folder's global front, drawn beside the live one.
#[derive(Clone, Debug)]
pub struct ReferenceFront {
    /// Its legend: the experiment's name and algorithm.
    pub label: String,
    /// The front.
    pub front: Vec<FrontController>,
}

/// One run's state.
#[derive(Clone, Debug, Default)]
pub struct RunView {
    /// The latest generation's record.
    pub latest: Option<Arc<GenerationRecord>>,
    /// One row per generation seen.
    pub history: Vec<HistoryRow>,
    /// The front when loaded from disk.
    pub loaded_front: Vec<FrontController>,
    /// The final front chosen on the validation mazes, when the experiment validates.
    pub validated: Option<Arc<ValidatedFront>>,
}

impl RunView {
    /// The current front: the one chosen on the validation mazes after the last generation,
    /// else the latest generation's, or the one loaded from disk.
    pub fn front(&self) -> &[FrontController] {
        if let Some(v) = &self.validated {
            return &v.front;
        }
        self.latest
            .as_ref()
            .map_or(self.loaded_front.as_slice(), |g| g.front.as_slice())
    }

    /// The current population (empty for a front loaded from disk).
    pub fn population(&self) -> &[PopulationMember] {
        self.latest
            .as_ref()
            .map_or(&[], |g| g.population.as_slice())
    }
}

/// Where a view's data came from.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum ViewOrigin {
    /// Nothing yet (or reset).
    #[default]
    Empty,
    /// An experiment evolved in this window (kept in memory only).
    Live,
    /// A results folder or a controller file on disk.
    Loaded,
}

/// The size of the experiment a view shows: what progress counts against.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Plan {
    /// Runs.
    pub runs: usize,
    /// Generations per run after the initial population.
    pub generations: usize,
}

/// The generated training mazes of the latest generation (domain randomisation).
#[derive(Clone, Debug)]
pub struct CurrentSample {
    /// The run.
    pub run: usize,
    /// The generation evaluated in them.
    pub generation: usize,
    /// The mazes.
    pub mazes: Arc<Vec<NamedMaze>>,
}

/// Everything the panels draw.
#[derive(Clone, Debug, Default)]
pub struct ExperimentView {
    /// Per run.
    pub runs: BTreeMap<usize, RunView>,
    /// Robustness results.
    pub robustness: Option<Arc<RobustnessResults>>,
    /// Where the data came from (for the title).
    pub source: String,
    /// Live, loaded, or nothing.
    pub origin: ViewOrigin,
    /// The experiment's size, when known.
    pub plan: Option<Plan>,
    /// Generation reports seen in all runs (initial populations included).
    pub generations_seen: usize,
    /// Some of the front's trajectories were replayed here, not recorded by evolution (a
    /// results folder keeps no trajectories, nor does a hall-of-fame member chosen on
    /// validation).
    pub trajectories_replayed: bool,
    /// Controllers whose replay failed (reported once, then left without a trajectory).
    pub unreplayable: std::collections::BTreeSet<ControllerKey>,
    /// Changes whenever what the view holds changes, and differs between views: what drawings
    /// cached from it are keyed on.
    pub revision: u64,
    /// Which view this is: set when a view replaces another, so that work started for one
    /// (its trajectories, driven in the background) is never given to the next.
    pub epoch: u64,
}

impl ExperimentView {
    /// Marks the view as changed ([`ExperimentView::revision`]).
    pub fn touch(&mut self) {
        self.revision = crate::frontend::gui::raster::next_revision();
    }

    /// Applies one event.
    pub fn apply(&mut self, event: &Event) {
        self.touch();
        match event {
            Event::RunStarted { run, .. } => {
                self.runs.entry(*run).or_default();
            }
            Event::Generation(g) => {
                let r = self.runs.entry(g.run).or_default();
                r.history.push(g.history_row());
                r.latest = Some(g.clone());
                self.generations_seen += 1;
            }
            Event::Validated(v) => {
                self.runs.entry(v.run).or_default().validated = Some(v.clone());
            }
            Event::RunFinished { .. } => {}
            Event::Robustness(r) => self.robustness = Some(r.clone()),
        }
    }

    /// Generations completed after the initial populations, summed over the runs: what
    /// progress shows against [`Plan`]'s runs × generations.
    pub fn generations_done(&self) -> usize {
        self.runs
            .values()
            .map(|r| {
                r.latest.as_ref().map_or_else(
                    || r.history.iter().map(|h| h.generation).max().unwrap_or(0),
                    |g| g.generation,
                )
            })
            .sum()
    }

    /// Whether this view holds an experiment evolved here that exists nowhere else: replacing
    /// it loses it.
    pub fn holds_unsaved_result(&self) -> bool {
        self.origin == ViewOrigin::Live && self.generations_seen > 0
    }

    /// What hovering a point of the Pareto plot names: every population member and front
    /// controller at each (hidden neurons, F1) point, in run order.
    pub fn point_labels(&self) -> Vec<([f64; 2], String)> {
        let mut out = Vec::new();
        for (&run, r) in &self.runs {
            for c in r.front() {
                out.push((
                    [c.score.hidden_neurons as f64, c.score.f1],
                    format!(
                        "{} (front)\nF1 {}{:.2}, {} hidden{}",
                        c.key,
                        // A member chosen from the hall of fame was scored in the training
                        // mazes of its own generation, which may not be the last one's.
                        if c.validation.is_some() {
                            format!("as evolved in generation {}'s mazes ", c.generation)
                        } else {
                            String::new()
                        },
                        c.score.f1,
                        c.score.hidden_neurons,
                        c.validation.map_or_else(String::new, |v| format!(
                            "\nin the validation mazes: {:.0} % success, F1 {:.2}",
                            v.success_pct, v.f1
                        ))
                    ),
                ));
            }
            for m in r.population() {
                out.push((
                    [m.score.hidden_neurons as f64, m.score.f1],
                    format!(
                        "run {run} id {} (population)\nF1 {:.2}, {} hidden",
                        m.id, m.score.f1, m.score.hidden_neurons
                    ),
                ));
            }
        }
        out
    }

    /// One run's current front.
    pub fn front_of(&self, run: usize) -> &[FrontController] {
        self.runs.get(&run).map_or(&[], RunView::front)
    }

    /// The generated training mazes the latest generation seen was evaluated in (the run
    /// evolving now), with its run and generation; `None` when the experiment generates none.
    pub fn current_sample(&self) -> Option<CurrentSample> {
        self.runs.iter().rev().find_map(|(&run, r)| {
            let g = r.latest.as_ref()?;
            Some(CurrentSample {
                run,
                generation: g.generation,
                mazes: g.sample.clone()?,
            })
        })
    }

    /// Whether the controllers shown drive Kheperax's robot (their fitness is Kheperax's,
    /// not F1).
    pub fn is_kheperax(&self) -> bool {
        self.all_fronts()
            .iter()
            .any(|c| c.network.kind().is_kheperax())
    }

    /// Every run's current front, run after run.
    pub fn all_fronts(&self) -> Vec<&FrontController> {
        self.runs.values().flat_map(RunView::front).collect()
    }

    /// The global front over the runs.
    pub fn global_front(&self) -> Vec<FrontController> {
        let fronts: Vec<&[FrontController]> = self.runs.values().map(RunView::front).collect();
        crate::experiment::validation::merge(&fronts)
    }

    /// Finds a controller by run and id.
    pub fn find(&self, key: ControllerKey) -> Option<&FrontController> {
        self.front_of(key.run).iter().find(|c| c.key == key)
    }

    /// A controller by run and id: a front's, else an elite of its run's archive (decoded
    /// from the archive's genes); `Err` for an elite whose genome does not decode.
    ///
    /// # Errors
    /// The elite's genome does not decode, in words.
    pub fn controller(&self, key: ControllerKey) -> Option<Result<FrontController, String>> {
        if let Some(c) = self.find(key) {
            return Some(Ok(c.clone()));
        }
        let archive = self.archive_of(key.run)?;
        let k = archive.ids.iter().position(|&id| id == key.id)?;
        archive.controller(k).map(|r| r.map_err(|e| e.to_string()))
    }

    /// The latest archive of a run, when its algorithm keeps one (MAP-Elites, MOME).
    pub fn archive_of(&self, run: usize) -> Option<&Arc<ArchiveSnapshot>> {
        self.runs.get(&run)?.latest.as_ref()?.archive.as_ref()
    }

    /// The runs that have an archive, in run order.
    pub fn archive_runs(&self) -> Vec<usize> {
        self.runs
            .keys()
            .copied()
            .filter(|&r| self.archive_of(r).is_some())
            .collect()
    }

    /// Whether any row of the history carries QD metrics (then the history plots show them).
    pub fn has_qd_history(&self) -> bool {
        self.runs
            .values()
            .any(|r| r.history.iter().any(|h| h.qd.is_some()))
    }

    /// Points plotted so far (population and fronts).
    pub fn point_count(&self) -> usize {
        self.runs
            .values()
            .map(|r| r.population().len() + r.loaded_front.len())
            .sum()
    }

    /// Every front controller without a trajectory (loaded from a results folder, or chosen
    /// on validation from an earlier generation's front) whose replay has not failed before:
    /// what [`crate::frontend::gui::trajectories`] drives, off the UI thread.
    pub fn missing_trajectories(&self) -> Vec<FrontController> {
        self.runs
            .values()
            .flat_map(|r| {
                // A front chosen on validation holds members of earlier generations' fronts
                // (the hall of fame), which carry no episodes of their own.
                let chosen = r.validated.iter().flat_map(|v| v.front.iter());
                r.loaded_front.iter().chain(chosen)
            })
            .filter(|c| c.trajectory().is_empty() && !self.unreplayable.contains(&c.key))
            .cloned()
            .collect()
    }

    /// Gives the controllers driven off the UI thread their episodes (those still without a
    /// trajectory: the view may have moved on meanwhile). Returns how many were replayed and
    /// the problems, in words; a controller whose replay failed is not tried (nor reported)
    /// again.
    pub fn apply_trajectories(&mut self, driven: Vec<Driven>) -> (usize, Vec<String>) {
        let mut replayed = 0;
        let mut problems = Vec::new();
        for (key, outcome) in driven {
            match outcome {
                Ok(episodes) => {
                    let mut given = false;
                    for r in self.runs.values_mut() {
                        let RunView {
                            loaded_front,
                            validated,
                            ..
                        } = r;
                        let chosen = validated
                            .as_mut()
                            .filter(|v| {
                                v.front
                                    .iter()
                                    .any(|c| c.key == key && c.trajectory().is_empty())
                            })
                            .map(|v| Arc::make_mut(v).front.iter_mut())
                            .into_iter()
                            .flatten();
                        for c in loaded_front.iter_mut().chain(chosen) {
                            if c.key == key && c.trajectory().is_empty() {
                                c.episodes = episodes.clone();
                                given = true;
                            }
                        }
                    }
                    replayed += usize::from(given);
                }
                Err(problem) => {
                    // Not tried again: a validated front is replayed after each run's
                    // validation.
                    if self.unreplayable.insert(key) {
                        problems.push(problem);
                    }
                }
            }
        }
        if replayed > 0 {
            self.trajectories_replayed = true;
            self.touch();
        }
        (replayed, problems)
    }

    /// A view of a results folder from headless mode: its fronts, history and robustness.
    pub fn from_loaded(loaded: &LoadedResults, dir: &std::path::Path) -> Self {
        let mut view = Self {
            source: dir.display().to_string(),
            origin: ViewOrigin::Loaded,
            plan: Some(Plan {
                runs: loaded.summary.config.runs,
                generations: loaded.summary.config.generations,
            }),
            ..Self::default()
        };
        for (run, front) in &loaded.fronts {
            view.runs.insert(
                *run,
                RunView {
                    loaded_front: front.clone(),
                    ..RunView::default()
                },
            );
        }
        for row in &loaded.history {
            view.runs
                .entry(row.run)
                .or_default()
                .history
                .push(row.clone());
        }
        view.robustness = loaded.summary.robustness_results().map(Arc::new);
        view.touch();
        view
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::expect_used)] // a panic is how a test reports failure

    use super::*;
    use crate::experiment::config::ExperimentConfig;
    use crate::experiment::records::{ControllerKey, Origin, Score};
    use crate::model::ann::MAX_HIDDEN;
    use crate::model::brain::NetworkKind;
    use crate::model::evo::Genome;

    fn loaded(id: u64, kind: NetworkKind) -> FrontController {
        FrontController::new(
            ControllerKey { run: 0, id },
            3,
            1,
            Score {
                f1: 1.0,
                hidden_neurons: 2,
                novelty: None,
            },
            Genome {
                reals: vec![0.1; kind.num_reals()],
                bits: (0..MAX_HIDDEN).map(|h| h < 2).collect(),
            },
            kind,
            Origin::default(),
        )
        .expect("a genome of the layout")
    }

    #[test]
    fn a_controller_that_cannot_be_replayed_is_reported_once() {
        use crate::frontend::gui::trajectories::{TrajectorySource, drive};
        let mut config = ExperimentConfig::paper();
        config.episode.time_limit_secs = Some(2.0);
        let source = TrajectorySource::Config(Box::new(config));
        let mut view = ExperimentView::default();
        // A recurrent genome does not fit the paper's feed-forward task: it cannot be replayed.
        view.runs.entry(0).or_default().loaded_front = vec![
            loaded(1, NetworkKind::FeedForward),
            loaded(2, NetworkKind::Recurrent),
        ];
        let todo = view.missing_trajectories();
        assert_eq!(todo.len(), 2);
        let driven = drive(&source, &todo).expect("the paper's arena");
        let (replayed, problems) = view.apply_trajectories(driven);
        assert_eq!(replayed, 1);
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert!(problems[0].starts_with("run 0 id 2"), "{problems:?}");
        assert!(view.trajectories_replayed);
        // The next replay (after another run's validation) neither retries nor reports it.
        assert!(view.missing_trajectories().is_empty());
        let driven = drive(&source, &[loaded(2, NetworkKind::Recurrent)]).expect("the arena");
        let (replayed, problems) = view.apply_trajectories(driven);
        assert_eq!((replayed, problems.len()), (0, 0), "{problems:?}");
        // A new experiment's view starts afresh.
        assert!(ExperimentView::default().unreplayable.is_empty());
    }

    #[test]
    fn a_validated_members_hover_says_which_generations_mazes_its_f1_is_from() {
        let mut member = loaded(7, NetworkKind::FeedForward);
        member.generation = 28;
        member.validation = Some(crate::experiment::records::ValidationScore {
            success_pct: 75.0,
            f1: 300.0,
        });
        let mut view = ExperimentView::default();
        view.runs.entry(0).or_default().validated = Some(Arc::new(ValidatedFront {
            run: 0,
            generation: 100,
            mazes: 40,
            candidates: 90,
            front: vec![member],
        }));
        let labels = view.point_labels();
        let (_, text) = labels.first().expect("the member's label");
        assert!(
            text.contains("F1 as evolved in generation 28's mazes 1.00")
                && text.contains("in the validation mazes: 75 % success"),
            "{text}"
        );
    }
}
