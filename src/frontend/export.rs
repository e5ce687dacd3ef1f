//! The `export` subcommand: a controller file's network as C (a `.c` and a `.h`) or ONNX, for a robot.

use std::path::PathBuf;

use crate::frontend::console::Exit;
use crate::output::controllers::load_controller;
use crate::output::export::{ExportFormat, export_controller, identifier_from};

/// `rf-homing export`.
#[derive(clap::Args, Debug, Clone)]
pub struct ExportArgs {
    /// The controller file.
    #[arg(value_name = "CONTROLLER.json")]
    pub controller: PathBuf,
    /// What to export to.
    #[arg(long, value_enum)]
    pub to: ExportFormat,
    /// The folder the files go to (created if needed).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// The exported name: the files' stem and the C functions' prefix (default: the
    /// controller file's stem as a C identifier, `run0-id42` → `run0_id42`).
    #[arg(long)]
    pub name: Option<String>,
}

/// Runs the subcommand.
pub fn run(args: &ExportArgs) -> Exit {
    let controller = match load_controller(&args.controller) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return Exit::BadInput;
        }
    };
    let name = args.name.clone().unwrap_or_else(|| {
        identifier_from(
            &args
                .controller
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
        )
    });
    let source = args.controller.display().to_string();
    match export_controller(&controller, args.to, &args.out, &name, &source) {
        Ok(exported) => {
            for f in exported.files {
                println!("wrote {}", f.display());
            }
            Exit::Done
        }
        Err(crate::output::export::ExportError::Write(e)) => {
            eprintln!("error: {e}");
            Exit::Failed
        }
        Err(e) => {
            eprintln!("error: {e}");
            Exit::BadInput
        }
    }
}
