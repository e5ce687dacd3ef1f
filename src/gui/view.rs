//! The UI's own copy of an experiment's state, built from the event stream (or a results folder): fronts, metrics, robustness, selectable controllers.

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::evo::Genome;
use crate::evo::pareto::merge_fronts;
use crate::evo::{IndividualSummary, Sense};
use crate::experiment::{Event, HomingReport};
use crate::results::Summary;
use crate::robustness::RobustnessResults;
use crate::sim::Pose2;

/// A controller the UI can select and replay.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerEntry {
    /// Its run.
    pub run: usize,
    /// Its id.
    pub id: u64,
    /// F1.
    pub fitness: f64,
    /// Hidden neurons.
    pub hidden: usize,
    /// Its genes.
    pub genome: Genome,
    /// Its evolution trajectory, if known.
    pub trajectory: Vec<Pose2>,
}

/// One run's state.
#[derive(Clone, Debug, Default)]
pub struct RunView {
    /// The latest generation's report.
    pub latest: Option<Arc<HomingReport>>,
    /// Per generation: (generation, best F1, hypervolume, evaluations, front size).
    pub history: Vec<(usize, f64, f64, u64, usize)>,
    /// The front when loaded from disk.
    pub loaded_front: Vec<ControllerEntry>,
    /// The population when no report is known.
    pub population: Vec<IndividualSummary>,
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
    /// Generations seen in all runs.
    pub generations_seen: usize,
}

impl ExperimentView {
    /// Applies one event.
    pub fn apply(&mut self, event: &Event) {
        match event {
            Event::RunStarted { run, .. } => {
                self.runs.entry(*run).or_default();
            }
            Event::Generation { run, report } => {
                let best = report
                    .front
                    .iter()
                    .map(|m| m.objectives[0])
                    .fold(f64::NEG_INFINITY, f64::max);
                let r = self.runs.entry(*run).or_default();
                r.history.push((
                    report.generation,
                    best,
                    report.hypervolume,
                    report.evaluations,
                    report.front.len(),
                ));
                r.population.clone_from(&report.population);
                r.latest = Some(report.clone());
                self.generations_seen += 1;
            }
            Event::RunFinished { .. } => {}
            Event::Robustness(r) => self.robustness = Some(r.clone()),
        }
    }

    /// One run's current front as selectable controllers.
    pub fn front_of(&self, run: usize) -> Vec<ControllerEntry> {
        let Some(r) = self.runs.get(&run) else {
            return Vec::new();
        };
        match &r.latest {
            Some(report) => report
                .front
                .iter()
                .map(|m| ControllerEntry {
                    run,
                    id: m.id,
                    fitness: m.objectives[0],
                    hidden: m.objectives[1] as usize,
                    genome: m.genome.clone(),
                    trajectory: m
                        .artifact
                        .episodes
                        .first()
                        .map(|e| e.trajectory.clone())
                        .unwrap_or_default(),
                })
                .collect(),
            None => r.loaded_front.clone(),
        }
    }

    /// Every run's current front.
    pub fn all_fronts(&self) -> Vec<ControllerEntry> {
        self.runs.keys().flat_map(|&r| self.front_of(r)).collect()
    }

    /// The global front over the runs.
    pub fn global_front(&self) -> Vec<ControllerEntry> {
        let all = self.all_fronts();
        let by_run: Vec<Vec<Vec<f64>>> = vec![
            all.iter()
                .map(|c| vec![c.fitness, c.hidden as f64])
                .collect(),
        ];
        merge_fronts(&by_run, &[Sense::Maximize, Sense::Minimize])
            .into_iter()
            .map(|(_, i)| all[i].clone())
            .collect()
    }

    /// Finds a controller by run and id.
    pub fn find(&self, run: usize, id: u64) -> Option<ControllerEntry> {
        self.front_of(run).into_iter().find(|c| c.id == id)
    }

    /// Points plotted so far (population and fronts).
    pub fn point_count(&self) -> usize {
        self.runs
            .values()
            .map(|r| r.population.len() + r.loaded_front.len())
            .sum()
    }

    /// A view of a results folder from headless mode.
    pub fn from_summary(summary: &Summary, dir: &std::path::Path) -> Self {
        let mut view = Self {
            source: dir.display().to_string(),
            ..Self::default()
        };
        for r in &summary.runs {
            let entries = r
                .front
                .iter()
                .filter_map(|e| {
                    let c = crate::ann::SavedController::load(&dir.join(&e.controller)).ok()?;
                    Some(ControllerEntry {
                        run: r.run,
                        id: e.id,
                        fitness: e.fitness,
                        hidden: e.hidden,
                        genome: Genome {
                            reals: c.weights,
                            bits: c.hidden_on,
                        },
                        trajectory: Vec::new(),
                    })
                })
                .collect();
            view.runs.insert(
                r.run,
                RunView {
                    loaded_front: entries,
                    ..RunView::default()
                },
            );
        }
        if !summary.robustness_summary.is_empty() {
            view.robustness = Some(Arc::new(RobustnessResults {
                trials: summary.robustness.clone(),
                per_maze: summary.robustness_summary.clone(),
                per_controller: summary.robustness_per_controller.clone(),
            }));
        }
        view
    }
}
