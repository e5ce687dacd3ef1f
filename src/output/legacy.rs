//! Reading what format 1 wrote — `summary.json` (`rf-homing-summary/1`) and controller files (`rf-homing-controller/1`), with flat records that spelled F1 `fitness`/`fitness_f1` and F2 `hidden` and kept no novelty — each converted into today's records as it is read.

use serde::Deserialize;

use super::controller_file::{CONTROLLER_FORMAT, ControllerFile, Provenance};
use super::summary::{FrontEntry, RunEntry, SUMMARY_FORMAT, Summary};
use crate::experiment::config::ExperimentConfig;
use crate::experiment::records::{ControllerKey, GeneratedOrigin, Origin, Score, ValidationScore};
use crate::experiment::robustness::{ControllerSummary, MazeSummary, Trial};
use crate::experiment::runner::ShardSpec;
use crate::model::brain::NetworkKind;
use crate::model::evo::AlgorithmName;
use crate::model::maze::generate::MazeKind;

/// The `format` tag of format 1's `summary.json`.
pub const SUMMARY_FORMAT_V1: &str = "rf-homing-summary/1";

/// The `format` tag of format 1's controller files.
pub const CONTROLLER_FORMAT_V1: &str = "rf-homing-controller/1";

/// A controller as format 1 named it.
fn key(run: usize, id: u64) -> ControllerKey {
    ControllerKey { run, id }
}

/// A score as format 1 wrote it (no novelty).
fn score(fitness: f64, hidden: usize) -> Score {
    Score {
        f1: fitness,
        hidden_neurons: hidden,
        novelty: None,
    }
}

#[derive(Deserialize)]
struct FrontEntryV1 {
    run: usize,
    id: u64,
    fitness: f64,
    hidden: usize,
    controller: String,
    #[serde(default)]
    validation: Option<ValidationScore>,
}

impl FrontEntryV1 {
    fn entry(self) -> FrontEntry {
        FrontEntry {
            controller: key(self.run, self.id),
            score: score(self.fitness, self.hidden),
            file: self.controller,
            validation: self.validation,
        }
    }
}

#[derive(Deserialize)]
struct RunEntryV1 {
    run: usize,
    seed: u64,
    evaluations: u64,
    generations: usize,
    front: Vec<FrontEntryV1>,
}

#[derive(Deserialize)]
struct TrialEntryV1 {
    run: usize,
    id: u64,
    hidden: usize,
    fitness: f64,
    maze: String,
    trial: usize,
    success: bool,
    time_secs: Option<f64>,
    episode_fitness: f64,
    collisions: u32,
    #[serde(default)]
    extended_time_secs: Option<f64>,
}

#[derive(Deserialize)]
struct ControllerEntryV1 {
    run: usize,
    id: u64,
    hidden: usize,
    fitness: f64,
    success_rate: f64,
    mean_time_secs: Option<f64>,
    #[serde(default)]
    extended_success_rate: f64,
}

#[derive(Deserialize)]
struct SummaryV1 {
    config: ExperimentConfig,
    algorithm: String,
    interrupted: bool,
    wall_time_secs: f64,
    episodes: u64,
    runs: Vec<RunEntryV1>,
    global_front: Vec<FrontEntryV1>,
    robustness: Vec<TrialEntryV1>,
    robustness_summary: Vec<MazeSummary>,
    robustness_per_controller: Vec<ControllerEntryV1>,
    #[serde(default)]
    failures: Vec<String>,
    #[serde(default)]
    shard: Option<ShardSpec>,
}

/// A format-1 algorithm name (files from before the name was written came from PDE, then the
/// only algorithm).
fn algorithm(name: &str) -> Result<AlgorithmName, serde_json::Error> {
    if name.is_empty() {
        return Ok(AlgorithmName::Pde);
    }
    serde_json::from_value(serde_json::Value::String(name.to_owned()))
}

/// A format-1 `summary.json` as today's [`Summary`] (its `format` is today's: it is what the
/// records now are).
///
/// # Errors
/// What serde says of the text.
pub fn summary_v1(text: &str) -> Result<Summary, serde_json::Error> {
    let v: SummaryV1 = serde_json::from_str(text)?;
    Ok(Summary {
        format: SUMMARY_FORMAT.to_owned(),
        config: v.config,
        algorithm: algorithm(&v.algorithm)?,
        interrupted: v.interrupted,
        wall_time_secs: v.wall_time_secs,
        episodes: v.episodes,
        runs: v
            .runs
            .into_iter()
            .map(|r| RunEntry {
                run: r.run,
                seed: r.seed,
                evaluations: r.evaluations,
                generations: r.generations,
                front: r.front.into_iter().map(FrontEntryV1::entry).collect(),
                qd: None,
                archive: None,
            })
            .collect(),
        global_front: v
            .global_front
            .into_iter()
            .map(FrontEntryV1::entry)
            .collect(),
        robustness: v
            .robustness
            .into_iter()
            .map(|t| Trial {
                controller: key(t.run, t.id),
                evolved: score(t.fitness, t.hidden),
                maze: t.maze,
                trial: t.trial,
                success: t.success,
                time_secs: t.time_secs,
                extended_time_secs: t.extended_time_secs,
                episode_fitness: t.episode_fitness,
                collisions: t.collisions,
                trajectory: Vec::new(),
            })
            .collect(),
        robustness_summary: v.robustness_summary,
        robustness_per_controller: v
            .robustness_per_controller
            .into_iter()
            .map(|c| ControllerSummary {
                controller: key(c.run, c.id),
                evolved: score(c.fitness, c.hidden),
                success_rate: c.success_rate,
                mean_time_secs: c.mean_time_secs,
                extended_success_rate: c.extended_success_rate,
            })
            .collect(),
        failures: v.failures,
        shard: v.shard,
        qd: None,
    })
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ProvenanceV1 {
    run: usize,
    generation: usize,
    run_seed: u64,
    id: u64,
    fitness_f1: f64,
    hidden: usize,
    #[serde(default)]
    algorithm: String,
    #[serde(default)]
    maze: String,
    #[serde(default)]
    init_from: Option<String>,
    #[serde(default)]
    validation: Option<ValidationScore>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ControllerFileV1 {
    #[allow(dead_code)] // read to be refused if missing; its value is known
    format: String,
    #[serde(default)]
    network: NetworkKind,
    #[serde(default)]
    direct_links: bool,
    provenance: ProvenanceV1,
    weights: Vec<f64>,
    hidden_on: Vec<bool>,
}

/// Format 1's origin, the evolution mazes' stems and the generated ones joined by `+`
/// (`arena+4 generated (mixed, every 8 generations)`), as today's [`Origin`].
fn origin(algorithm_name: &str, mazes: &str, init_from: Option<String>) -> Origin {
    let mut origin = Origin {
        algorithm: algorithm(algorithm_name).unwrap_or_default(),
        mazes: Vec::new(),
        generated: None,
        init_from,
    };
    for part in mazes.split('+').filter(|p| !p.is_empty()) {
        match generated_origin(part) {
            Some(g) => origin.generated = Some(g),
            None => origin.mazes.push(part.to_owned()),
        }
    }
    origin
}

/// `4 generated (mixed, every 8 generations)` as a [`GeneratedOrigin`].
fn generated_origin(part: &str) -> Option<GeneratedOrigin> {
    let (count, rest) = part.split_once(" generated (")?;
    let (kind, rest) = rest.split_once(", every ")?;
    let every = rest.strip_suffix(" generations)")?;
    Some(GeneratedOrigin {
        count: count.trim().parse().ok()?,
        kind: serde_json::from_value::<MazeKind>(serde_json::Value::String(kind.to_owned()))
            .ok()?,
        resample_every: every.trim().parse().ok()?,
    })
}

/// A format-1 controller file as today's [`ControllerFile`].
///
/// # Errors
/// What serde says of the text.
pub fn controller_v1(text: &str) -> Result<ControllerFile, serde_json::Error> {
    let v: ControllerFileV1 = serde_json::from_str(text)?;
    let p = v.provenance;
    Ok(ControllerFile {
        format: CONTROLLER_FORMAT.to_owned(),
        network: v.network,
        direct_links: v.direct_links,
        provenance: Provenance {
            controller: key(p.run, p.id),
            generation: p.generation,
            run_seed: p.run_seed,
            score: score(p.fitness_f1, p.hidden),
            origin: origin(&p.algorithm, &p.maze, p.init_from),
            validation: p.validation,
        },
        weights: v.weights,
        hidden_on: v.hidden_on,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_one_origins_become_typed_origins() {
        let o = origin(
            "nsga2",
            "arena+o-maze+4 generated (mixed, every 8 generations)",
            None,
        );
        assert_eq!(o.algorithm, AlgorithmName::Nsga2);
        assert_eq!(o.mazes, ["arena", "o-maze"]);
        assert_eq!(
            o.generated,
            Some(GeneratedOrigin {
                count: 4,
                kind: MazeKind::Mixed,
                resample_every: 8
            })
        );
        assert_eq!(origin("", "arena", None).algorithm, AlgorithmName::Pde);
    }
}
