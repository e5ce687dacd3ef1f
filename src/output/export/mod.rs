//! Exporting a controller's network for a robot: dependency-free C (`c`) or an ONNX model (`onnx`, written by `protobuf`), both from the decoded parameters in [`NetworkParams`].
//!
//! Every network kind is exported: the paper's feed-forward one, the Elman and CTRNN
//! recurrent ones, with or without direct input → output links. Only the switched-on hidden
//! neurons are kept (a switched-off neuron's output is exactly 0 and takes no part, so leaving
//! it out changes no bit: `model::ann`'s `Network::forward_full` explains why), so the
//! exported network and its state have `hidden.len()` neurons.

pub mod c;
pub mod onnx;
pub mod params;
pub mod protobuf;

use std::path::{Path, PathBuf};

use crate::experiment::records::FrontController;
pub use params::{HiddenNeuron, LayoutError, NetworkParams, RobotNotes, describe, io_notes};

/// What a controller is exported to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportFormat {
    /// One C99 source and its header: no heap, no dependency but `<math.h>`'s `exp`.
    C,
    /// An ONNX model (opset 17, double precision), the recurrent state an explicit input and
    /// output.
    Onnx,
}

/// A controller exported: the files written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Exported {
    /// The files, in the order written.
    pub files: Vec<PathBuf>,
}

/// Why a controller could not be exported.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// Its genome does not fit.
    #[error(transparent)]
    Layout(#[from] LayoutError),
    /// A controller of Kheperax's task: its policy drives Kheperax's simulated robot (five
    /// inputs, float32), not the Khepera these formats describe.
    #[error(
        "cannot export a {} controller: it drives Kheperax's simulated robot, not the Khepera the C and ONNX exports describe",
        crate::model::brain::NetworkKind::KheperaxMlp.name()
    )]
    KheperaxPolicy,
    /// A name that is not a C identifier.
    #[error(
        "export name '{0}' is not a C identifier (letters, digits and _, not starting with a digit)"
    )]
    Name(String),
    /// A file that could not be written.
    #[error(transparent)]
    Write(#[from] crate::output::files::WriteError),
}

/// A C identifier from a file stem (`run0-id42` → `run0_id42`; a leading digit gets `c_`).
pub fn identifier_from(stem: &str) -> String {
    let mut s: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert_str(0, "c_");
    }
    s
}

fn is_identifier(s: &str) -> bool {
    !s.is_empty()
        && !s.starts_with(|c: char| c.is_ascii_digit())
        && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// The files exporting as `name` into `dir` writes, in the order written: `name.h` and
/// `name.c`, or `name.onnx` (what a front-end checks before it writes over a user's files).
pub fn export_paths(format: ExportFormat, dir: &Path, name: &str) -> Vec<PathBuf> {
    match format {
        ExportFormat::C => vec![dir.join(format!("{name}.h")), dir.join(format!("{name}.c"))],
        ExportFormat::Onnx => vec![dir.join(format!("{name}.onnx"))],
    }
}

/// The parameters `controller` is exported with as `name`, or why it cannot be: a name that
/// is not a C identifier, a Kheperax policy, a genome that does not fit. Nothing is written.
///
/// # Errors
/// As [`export_controller`], but for the files.
pub fn exportable(controller: &FrontController, name: &str) -> Result<NetworkParams, ExportError> {
    if !is_identifier(name) {
        return Err(ExportError::Name(name.to_owned()));
    }
    if controller.network.kind().is_kheperax() {
        return Err(ExportError::KheperaxPolicy);
    }
    Ok(NetworkParams::of(controller)?)
}

/// Exports `controller` as `name` into `dir` (created if needed): `name.c` and `name.h`, or
/// `name.onnx`. `source` names where it came from in the files' comments.
///
/// # Errors
/// A genome that does not fit, a Kheperax policy, a bad name, or a file that cannot be
/// written.
pub fn export_controller(
    controller: &FrontController,
    format: ExportFormat,
    dir: &Path,
    name: &str,
    source: &str,
) -> Result<Exported, ExportError> {
    let params = exportable(controller, name)?;
    let notes = RobotNotes::default();
    std::fs::create_dir_all(dir).map_err(|source| crate::output::files::WriteError {
        path: dir.to_owned(),
        source,
    })?;
    let about = format!("{} ({}), from {source}", controller.key, describe(&params));
    let contents: Vec<Vec<u8>> = match format {
        ExportFormat::C => {
            let (h, c) = c::c_sources(&params, name, &about, &notes);
            vec![h.into_bytes(), c.into_bytes()]
        }
        ExportFormat::Onnx => vec![onnx::onnx_model(&params, name, &about, &notes)],
    };
    let files: Vec<(PathBuf, Vec<u8>)> = export_paths(format, dir, name)
        .into_iter()
        .zip(contents)
        .collect();
    for (path, bytes) in &files {
        crate::output::files::write_atomically(path, bytes)?;
    }
    Ok(Exported {
        files: files.into_iter().map(|(p, _)| p).collect(),
    })
}
