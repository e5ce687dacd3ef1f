//! Controller files: one front controller per JSON file — its genome and its provenance — loadable for replay and as a starting point.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::controller_file::{CONTROLLER_FORMAT, ControllerFile, Provenance};
use crate::experiment::records::FrontController;
use crate::model::evo::Genome;
use crate::output::files::WriteError;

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
        provenance: Provenance {
            controller: c.key,
            generation: c.generation,
            run_seed: c.run_seed,
            score: c.score,
            origin: c.origin.clone(),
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
pub fn save_controller(path: &Path, c: &FrontController) -> Result<(), WriteError> {
    let text = controller_json(c).map_err(|e| WriteError {
        path: path.to_owned(),
        source: std::io::Error::other(e),
    })?;
    crate::output::files::write_atomically(path, text.as_bytes())
}

/// Reads and checks a controller file: format, finite weights, a genome that decodes, a
/// provenance whose hidden-neuron count is the network's. The one way controllers are loaded.
///
/// # Errors
/// A [`ControllerFileError`] naming the file.
pub fn load_controller(path: &Path) -> Result<FrontController, ControllerFileError> {
    let text = crate::model::input::read_input(path).map_err(|source| ControllerFileError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse_controller(&text, path)
}

/// [`load_controller`] on text already read (today's format or format 1); `path` names it in
/// errors.
///
/// # Errors
/// A [`ControllerFileError`] naming the file.
pub fn parse_controller(text: &str, path: &Path) -> Result<FrontController, ControllerFileError> {
    let invalid = |problem: String| ControllerFileError::Invalid {
        path: path.to_owned(),
        problem,
    };
    #[derive(Deserialize)]
    struct Tag {
        format: String,
    }
    let tag: Tag = serde_json::from_str(text).map_err(|e| invalid(e.to_string()))?;
    let file: ControllerFile = match tag.format.as_str() {
        CONTROLLER_FORMAT => serde_json::from_str(text).map_err(|e| invalid(e.to_string()))?,
        super::legacy::CONTROLLER_FORMAT_V1 => {
            super::legacy::controller_v1(text).map_err(|e| invalid(e.to_string()))?
        }
        other => {
            return Err(invalid(format!(
                "format is '{other}', expected '{CONTROLLER_FORMAT}' (or '{}')",
                super::legacy::CONTROLLER_FORMAT_V1
            )));
        }
    };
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
    if !p.score.f1.is_finite() {
        return Err(invalid(
            "provenance.score.f1 is not a finite number".to_owned(),
        ));
    }
    if let Some(n) = p.score.novelty
        && !(n.is_finite() && n >= 0.0)
    {
        return Err(invalid(
            "provenance.score.novelty must be a finite number ≥ 0".to_owned(),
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
        p.controller,
        p.generation,
        p.run_seed,
        p.score,
        Genome {
            reals: file.weights,
            bits: file.hidden_on,
        },
        file.network,
        p.origin,
    )
    .map_err(|e| invalid(e.to_string()))?;
    let active = controller.network.active_hidden();
    if active != p.score.hidden_neurons {
        return Err(invalid(format!(
            "provenance.score.hidden_neurons is {}, but the network has {active} hidden neurons switched on",
            p.score.hidden_neurons
        )));
    }
    controller.validation = p.validation;
    Ok(controller)
}
