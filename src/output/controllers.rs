//! Controller files: one front controller per JSON file — its genome and its provenance — loadable for replay and as a starting point.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::experiment::records::{ControllerKey, FrontController, Origin, Score, ValidationScore};
use crate::model::brain::NetworkKind;
use crate::model::evo::Genome;

/// The `format` tag of controller files.
pub const CONTROLLER_FORMAT: &str = "rf-homing-controller/1";

/// Where a saved controller came from, as the file holds it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ProvenanceFile {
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
    #[serde(default, skip_serializing_if = "Option::is_none")]
    init_from: Option<String>,
    /// How it did on the validation mazes that chose its run's front.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    validation: Option<ValidationScore>,
}

/// A controller file's schema.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ControllerFile {
    format: String,
    /// The kind of network (absent: the paper's feed-forward one).
    #[serde(default, skip_serializing_if = "NetworkKind::is_feed_forward")]
    network: NetworkKind,
    /// The genome ends with direct input → output links (`model::recurrent`'s module doc).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    direct_links: bool,
    provenance: ProvenanceFile,
    /// Real genes, in `model::ann`'s layout (extended by `model::recurrent`'s).
    weights: Vec<f64>,
    /// Hidden-neuron switches.
    hidden_on: Vec<bool>,
}

/// A controller file that could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ControllerFileError {
    /// Not readable.
    #[error("controller file '{path}': cannot read it: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Not a controller.
    #[error("controller file '{path}': {problem}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        problem: String,
    },
}

/// The JSON text of a controller's file.
///
/// # Errors
/// Serialisation errors (none for finite values).
pub fn controller_json(c: &FrontController) -> serde_json::Result<String> {
    let file = ControllerFile {
        format: CONTROLLER_FORMAT.to_owned(),
        network: c.network.kind(),
        direct_links: c.network.has_direct_links(),
        provenance: ProvenanceFile {
            run: c.key.run,
            generation: c.generation,
            run_seed: c.run_seed,
            id: c.key.id,
            fitness_f1: c.score.f1,
            hidden: c.score.hidden_neurons,
            algorithm: c.origin.algorithm.clone(),
            maze: c.origin.mazes.clone(),
            init_from: c.origin.init_from.clone(),
            validation: c.validation,
        },
        weights: c.genome.reals.clone(),
        hidden_on: c.genome.bits.clone(),
    };
    Ok(serde_json::to_string_pretty(&file)? + "\n")
}

/// Writes a controller's file.
///
/// # Errors
/// A write error naming the file.
pub fn save_controller(path: &Path, c: &FrontController) -> anyhow::Result<()> {
    let text = controller_json(c)?;
    crate::output::files::write_atomically(path, text.as_bytes())?;
    Ok(())
}

/// Reads and checks a controller file: format, finite weights, a genome that decodes, a
/// provenance whose hidden-neuron count is the network's. The one way controllers are loaded.
///
/// # Errors
/// A [`ControllerFileError`] naming the file.
pub fn load_controller(path: &Path) -> Result<FrontController, ControllerFileError> {
    let text = crate::model::input::read_text(path, crate::model::input::MAX_INPUT_FILE_BYTES)
        .map_err(|source| ControllerFileError::Io {
            path: path.to_owned(),
            source,
        })?;
    parse_controller(&text, path)
}

/// [`load_controller`] on text already read; `path` names it in errors.
///
/// # Errors
/// A [`ControllerFileError`] naming the file.
pub fn parse_controller(text: &str, path: &Path) -> Result<FrontController, ControllerFileError> {
    let invalid = |problem: String| ControllerFileError::Invalid {
        path: path.to_owned(),
        problem,
    };
    let file: ControllerFile = serde_json::from_str(text).map_err(|e| invalid(e.to_string()))?;
    if file.format != CONTROLLER_FORMAT {
        return Err(invalid(format!(
            "format is '{}', expected '{CONTROLLER_FORMAT}'",
            file.format
        )));
    }
    if file.weights.iter().any(|w| !w.is_finite()) {
        return Err(invalid("a weight is not a finite number".to_owned()));
    }
    if file.direct_links && !file.network.supports_direct_links() {
        return Err(invalid(format!(
            "direct_links is true, but a {} network has none",
            file.network.name()
        )));
    }
    let expected = file.network.num_reals_with(file.direct_links);
    if file.weights.len() != expected {
        return Err(invalid(format!(
            "a {} network{} needs {expected} weights, got {}",
            file.network.name(),
            if file.direct_links {
                " with direct links"
            } else {
                ""
            },
            file.weights.len()
        )));
    }
    let p = file.provenance;
    if !p.fitness_f1.is_finite() {
        return Err(invalid(
            "provenance.fitness_f1 is not a finite number".to_owned(),
        ));
    }
    if let Some(v) = p.validation
        && !(v.f1.is_finite() && (0.0..=100.0).contains(&v.success_pct))
    {
        return Err(invalid(
            "provenance.validation needs a finite f1 and a success_pct in 0–100".to_owned(),
        ));
    }
    let mut controller = FrontController::new(
        ControllerKey {
            run: p.run,
            id: p.id,
        },
        p.generation,
        p.run_seed,
        Score {
            f1: p.fitness_f1,
            hidden_neurons: p.hidden,
            novelty: None,
        },
        Genome {
            reals: file.weights,
            bits: file.hidden_on,
        },
        file.network,
        Origin {
            algorithm: p.algorithm,
            mazes: p.maze,
            init_from: p.init_from,
        },
    )
    .map_err(|e| invalid(e.to_string()))?;
    let active = controller.network.active_hidden();
    if active != p.hidden {
        return Err(invalid(format!(
            "provenance.hidden is {}, but the network has {active} hidden neurons switched on",
            p.hidden
        )));
    }
    controller.validation = p.validation;
    Ok(controller)
}
