//! The UI's own copy of an experiment's state, built from the event stream or a results folder: fronts, history, robustness, selectable controllers.

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::experiment::records::{
    ControllerKey, FrontController, GenerationRecord, HistoryRow, Objectives, PopulationMember,
};
use crate::experiment::robustness::RobustnessResults;
use crate::experiment::runner::Event;
use crate::model::evo::pareto::merge_fronts;
use crate::output::results::LoadedResults;

/// One run's state.
#[derive(Clone, Debug, Default)]
pub struct RunView {
    /// The latest generation's record.
    pub latest: Option<Arc<GenerationRecord>>,
    /// One row per generation seen.
    pub history: Vec<HistoryRow>,
    /// The front when loaded from disk.
    pub loaded_front: Vec<FrontController>,
}

impl RunView {
    /// The current front: the latest generation's, or the one loaded from disk.
    pub fn front(&self) -> &[FrontController] {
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
            Event::Generation(g) => {
                let r = self.runs.entry(g.run).or_default();
                r.history.push(g.history_row());
                r.latest = Some(g.clone());
                self.generations_seen += 1;
            }
            Event::RunFinished { .. } => {}
            Event::Robustness(r) => self.robustness = Some(r.clone()),
        }
    }

    /// One run's current front.
    pub fn front_of(&self, run: usize) -> &[FrontController] {
        self.runs.get(&run).map_or(&[], RunView::front)
    }

    /// Every run's current front, run after run.
    pub fn all_fronts(&self) -> Vec<&FrontController> {
        self.runs.values().flat_map(RunView::front).collect()
    }

    /// The global front over the runs.
    pub fn global_front(&self) -> Vec<FrontController> {
        let all = self.all_fronts();
        let objectives = Objectives::paper();
        let points: Vec<Vec<f64>> = all.iter().map(|c| objectives.values(&c.score)).collect();
        merge_fronts(&[points], &objectives.senses())
            .into_iter()
            .filter_map(|(_, i)| all.get(i).map(|c| (*c).clone()))
            .collect()
    }

    /// Finds a controller by run and id.
    pub fn find(&self, key: ControllerKey) -> Option<&FrontController> {
        self.front_of(key.run).iter().find(|c| c.key == key)
    }

    /// Points plotted so far (population and fronts).
    pub fn point_count(&self) -> usize {
        self.runs
            .values()
            .map(|r| r.population().len() + r.loaded_front.len())
            .sum()
    }

    /// A view of a results folder from headless mode: its fronts, history and robustness.
    pub fn from_loaded(loaded: &LoadedResults, dir: &std::path::Path) -> Self {
        let mut view = Self {
            source: dir.display().to_string(),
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
        view
    }
}
