//! What a generation and a run produced, typed from the engine's positional reports: the record every consumer of the event stream reads (the GUI, the Rerun logger, the results writer), a history row, a run's end state.

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::archive::ArchiveSnapshot;
use super::records::{
    ControllerKey, FrontController, HomingArtifact, Objectives, Origin, RecordError, Score,
};
use crate::model::brain::NetworkKind;
use crate::model::evo::archive::QdMetrics;
use crate::model::evo::{FrontMember, GenerationReport, IndividualSummary};

/// A member of the population as a generation's record carries it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PopulationMember {
    /// Its id within the run.
    pub id: u64,
    /// The generation it was born in.
    pub born: usize,
    /// Its score.
    pub score: Score,
}

/// What one generation of one run produced, typed: the event the GUI, the Rerun logger and the
/// results writer consume.
#[derive(Clone, Debug)]
pub struct GenerationRecord {
    /// The run, 0-based.
    pub run: usize,
    /// 0 for the initial population, then 1, 2, …
    pub generation: usize,
    /// Evaluations so far in this run.
    pub evaluations: u64,
    /// Evaluations this generation cost.
    pub evaluations_this_generation: u64,
    /// Children kept this generation: PDE's that dominated their main parent, a QD
    /// algorithm's that entered the archive (NSGA-II: 0).
    pub children_dominating_parent: u64,
    /// The whole population after this generation.
    pub population: Vec<PopulationMember>,
    /// Its non-dominated members, in increasing id order.
    pub front: Vec<FrontController>,
    /// The front's hypervolume on (F1, F2) against the reference point.
    pub hypervolume: f64,
    /// The generated training mazes this generation was evaluated in (beside the named
    /// ones), when the experiment generates some.
    pub sample: Option<Arc<Vec<crate::experiment::mazes::NamedMaze>>>,
    /// A quality-diversity algorithm's archive (its elites are the population).
    pub archive: Option<Arc<ArchiveSnapshot>>,
}

/// The run a generation belongs to, as [`GenerationRecord::from_report`] needs it.
#[derive(Clone, Debug)]
pub struct RunContext {
    /// The run, 0-based.
    pub run: usize,
    /// Its seed.
    pub seed: u64,
    /// The algorithm and mazes.
    pub origin: Origin,
    /// The objectives, in the engine's order.
    pub objectives: Objectives,
    /// The kind of network the genomes encode.
    pub kind: NetworkKind,
}

impl GenerationRecord {
    /// Types an engine report.
    ///
    /// # Errors
    /// A [`RecordError`] naming the individual.
    pub fn from_report(
        run: &RunContext,
        report: &GenerationReport<HomingArtifact>,
    ) -> Result<Self, RecordError> {
        let score = |id: u64, values: &[f64]| {
            run.objectives
                .score(values)
                .map_err(|source| RecordError::Score { id, source })
        };
        let population: Vec<PopulationMember> = report
            .population
            .iter()
            .map(|i: &IndividualSummary| {
                Ok(PopulationMember {
                    id: i.id,
                    born: i.born,
                    score: score(i.id, &i.objectives)?,
                })
            })
            .collect::<Result<_, RecordError>>()?;
        let front = report
            .front
            .iter()
            .map(|m: &FrontMember<HomingArtifact>| {
                let mut c = FrontController::new(
                    ControllerKey {
                        run: run.run,
                        id: m.id,
                    },
                    report.generation,
                    run.seed,
                    score(m.id, &m.objectives)?,
                    m.genome.clone(),
                    run.kind,
                    run.origin.clone(),
                )
                .map_err(|source| RecordError::Genome { id: m.id, source })?;
                c.episodes = m.artifact.clone();
                Ok(c)
            })
            .collect::<Result<_, RecordError>>()?;
        let archive = report.archive.as_ref().map(|a| {
            Arc::new(ArchiveSnapshot {
                run: run.run,
                run_seed: run.seed,
                generation: report.generation,
                origin: run.origin.clone(),
                kind: run.kind,
                ids: population.iter().map(|m| m.id).collect(),
                scores: population.iter().map(|m| m.score).collect(),
                report: a.clone(),
            })
        });
        Ok(Self {
            run: run.run,
            generation: report.generation,
            evaluations: report.evaluations,
            evaluations_this_generation: report.evaluations_this_generation,
            children_dominating_parent: report.children_dominating_parent,
            population,
            front,
            hypervolume: report.hypervolume,
            sample: None,
            archive,
        })
    }

    /// The best F1 on the front (−∞ for an empty front).
    pub fn best_f1(&self) -> f64 {
        best_f1(&self.front)
    }

    /// This generation as a row of the history.
    pub fn history_row(&self) -> HistoryRow {
        let mut front: Vec<FrontPoint> = self
            .front
            .iter()
            .map(|c| FrontPoint {
                hidden_neurons: c.score.hidden_neurons,
                f1: c.score.f1,
            })
            .collect();
        front.sort_by(|a, b| {
            a.hidden_neurons
                .cmp(&b.hidden_neurons)
                .then(a.f1.total_cmp(&b.f1))
        });
        HistoryRow {
            run: self.run,
            generation: self.generation,
            evaluations: self.evaluations,
            evaluations_this_generation: self.evaluations_this_generation,
            children_dominating_parent: self.children_dominating_parent,
            best_f1: self.best_f1(),
            front_size: self.front.len(),
            hypervolume: self.hypervolume,
            front,
            qd: self.archive.as_ref().map(|a| a.metrics()),
        }
    }
}

/// The best F1 of some controllers (−∞ for none).
pub fn best_f1(front: &[FrontController]) -> f64 {
    front
        .iter()
        .map(|c| c.score.f1)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// A point of a front in a history row.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrontPoint {
    /// F2.
    pub hidden_neurons: usize,
    /// F1.
    pub f1: f64,
}

/// One run's generation as `history.csv` and the GUI's history plots have it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HistoryRow {
    /// The run, 0-based.
    pub run: usize,
    /// The generation.
    pub generation: usize,
    /// Evaluations so far in the run.
    pub evaluations: u64,
    /// Evaluations this generation.
    pub evaluations_this_generation: u64,
    /// PDE children that dominated their main parent.
    pub children_dominating_parent: u64,
    /// The front's best F1.
    pub best_f1: f64,
    /// The front's size.
    pub front_size: usize,
    /// The front's hypervolume.
    pub hypervolume: f64,
    /// The front, by hidden neurons then F1.
    pub front: Vec<FrontPoint>,
    /// A quality-diversity run's archive metrics.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub qd: Option<QdMetrics>,
}

/// One run's end state.
#[derive(Clone, Debug)]
pub struct RunRecord {
    /// The run, 0-based.
    pub run: usize,
    /// Its seed.
    pub seed: u64,
    /// Evaluations it cost (PDE's rejected children included).
    pub evaluations: u64,
    /// Generations completed after the initial population.
    pub generations: usize,
    /// Its final front.
    pub front: Vec<FrontController>,
    /// Episodes its validation cost (`evolution.validation`; 0 without).
    pub validation_episodes: u64,
    /// A quality-diversity run's final archive (`None` too when it was read back from files:
    /// then [`Self::qd`] still holds its metrics).
    pub archive: Option<Arc<ArchiveSnapshot>>,
    /// A quality-diversity run's final archive metrics.
    pub qd: Option<QdMetrics>,
}
