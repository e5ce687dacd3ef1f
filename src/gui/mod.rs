//! The GUI workbench (eframe on wgpu): live evolution, Pareto front, trajectories, replay, maze editor.

use std::process::ExitCode;

use crate::cli::Cli;

/// Opens the window.
pub fn run_native(_cli: Cli) -> ExitCode {
    eprintln!("the GUI is not built yet; use --headless");
    ExitCode::from(2)
}
