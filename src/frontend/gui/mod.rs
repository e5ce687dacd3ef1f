//! The GUI workbench (eframe on wgpu): live evolution, Pareto front, the QD archive, trajectories, replay, maze editor, evaluation — panels that collect commands, a controller per tab that runs them, worker threads on the shared session.

pub mod app;
pub mod archive;
pub mod canvas;
pub mod command;
pub mod controller;
pub mod evaluate;
pub mod fields;
pub mod files;
pub mod layout;
pub mod panels;
pub mod raster;
pub mod replay;
pub mod settings;
pub mod trajectories;
pub mod view;
pub mod worker;

use std::process::ExitCode;

pub use app::WorkbenchApp;
pub use command::Command;

use crate::session::Launch;

/// Opens the window (wgpu renderer) and runs until it is closed; `out` names the results
/// folder the next experiment is written to (`--out`).
pub fn run_native(launch: Launch, out: Option<std::path::PathBuf>) -> ExitCode {
    let options = eframe::NativeOptions {
        renderer: eframe::Renderer::Wgpu,
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_title("rf-homing workbench"),
        ..Default::default()
    };
    let result = eframe::run_native(
        "rf-homing",
        options,
        Box::new(move |cc| {
            Ok(Box::new(
                WorkbenchApp::new(launch, cc.storage).with_results_folder(out),
            ))
        }),
    );
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: cannot open the window: {e}");
            ExitCode::from(1)
        }
    }
}
