//! A run's training mazes: the named ones and, with `evolution.generated`, K generated ones drawn afresh every k generations from the run's own seeded stream (domain randomisation).

use std::sync::Arc;

use super::config::{Experiment, MazeFamilies};
use super::mazes::NamedMaze;
use super::task::{HomingTask, homing_task_in};
use crate::model::maze::generate::{GenerateError, generate};
use crate::model::rng::derive_seed;

/// The seed path's first element for a run's generated training mazes (distinct from the
/// engine's paths, which start with a generation number).
pub const GENERATED_MAZES_PATH: u64 = 0x6d61_7a65_735f_6765; // "mazes_ge"

/// A generated sample of training mazes.
pub type Sample = Arc<Vec<NamedMaze>>;

/// Where a run's training mazes come from.
pub struct TrainingMazes<'a> {
    experiment: &'a Experiment,
    /// The task of the named mazes alone (every run's, when nothing is generated).
    named: Arc<HomingTask>,
}

impl<'a> TrainingMazes<'a> {
    /// The training mazes of an experiment.
    pub fn new(experiment: &'a Experiment) -> Self {
        Self {
            experiment,
            named: Arc::new(homing_task_in(
                experiment,
                experiment.evolution_mazes.clone(),
            )),
        }
    }

    /// Whether some are generated (the task then changes with the epoch).
    pub fn generated(&self) -> bool {
        self.experiment.config.evolution.generated.is_some()
    }

    /// The sample a generation is evaluated on: generation g belongs to epoch
    /// g / `resample_every` (always 0 when nothing is generated).
    pub fn epoch(&self, generation: usize) -> usize {
        self.experiment
            .config
            .evolution
            .generated
            .as_ref()
            .map_or(0, |g| generation / g.resample_every.max(1))
    }

    /// The generated mazes of a run's epoch, named `gen-e<epoch>-<k>`, each from its own seed
    /// derived from the run's seed, the epoch and its place (empty when nothing is generated).
    ///
    /// # Errors
    /// A spec no draw can meet.
    pub fn sample(&self, run_seed: u64, epoch: usize) -> Result<Vec<NamedMaze>, GenerateError> {
        let Some(g) = &self.experiment.config.evolution.generated else {
            return Ok(Vec::new());
        };
        g.specs()
            .enumerate()
            .map(|(k, spec)| {
                let spec = self.experiment.config.generator_spec(spec);
                let seed = derive_seed(run_seed, &[GENERATED_MAZES_PATH, epoch as u64, k as u64]);
                generate(&spec, seed).map(|m| NamedMaze {
                    stem: format!("gen-e{epoch}-{k}"),
                    maze: Arc::new(m.maze),
                })
            })
            .collect()
    }

    /// The task of a run's epoch: the named mazes, then the epoch's generated ones; and the
    /// generated sample, when there is one.
    ///
    /// # Errors
    /// A spec no draw can meet.
    pub fn task(
        &self,
        run_seed: u64,
        epoch: usize,
    ) -> Result<(Arc<HomingTask>, Option<Sample>), GenerateError> {
        if !self.generated() {
            return Ok((self.named.clone(), None));
        }
        let sample = self.sample(run_seed, epoch)?;
        let mut mazes = self.experiment.evolution_mazes.clone();
        mazes.extend(sample.iter().cloned());
        Ok((
            Arc::new(homing_task_in(self.experiment, mazes)),
            Some(Arc::new(sample)),
        ))
    }

    /// Episodes per evaluation (the configuration's count, which its bound is checked with).
    pub fn episodes_per_evaluation(&self) -> u64 {
        self.experiment.config.episodes_per_evaluation()
    }

    /// The task of the named mazes alone (its robot model and objectives are every epoch's).
    pub fn named_task(&self) -> &Arc<HomingTask> {
        &self.named
    }
}
