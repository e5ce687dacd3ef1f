//! The selected controller exported from the window to C or ONNX, as `rf-homing export` exports a controller file: into the folder named, under the name of its controller file (`run0-id42` → `run0_id42`), never over a user's files unasked; a Kheperax policy refused with the library's reason.

use std::path::{Path, PathBuf};

use crate::frontend::gui::command::{Command, Confirmation, EvolutionCommand};
use crate::frontend::gui::settings::Settings;
use crate::output::export::{
    ExportFormat, export_controller, export_paths, exportable, identifier_from,
};
use crate::output::summary::controller_file;

use super::EvolutionController;

/// Why nothing is exported without a selection.
pub const NO_SELECTION_TO_EXPORT: &str =
    "no controller selected: pick one in the Pareto plot, the front's list or the archive first";

/// Why nothing is exported without a folder.
pub const NO_EXPORT_FOLDER: &str = "type the folder to export to first";

/// What the export row says under its buttons: what the last export wrote, or why it failed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExportNote {
    /// The words.
    pub text: String,
    /// Whether it says why nothing was written.
    pub failed: bool,
}

impl EvolutionController {
    /// Exports the selected controller to `settings.export_path`; files of its name there are
    /// written over only with `overwrite` (else the user is asked first).
    ///
    /// # Errors
    /// Nothing selected, no folder, a controller that cannot be exported (a Kheperax policy:
    /// the library's reason), or a file that cannot be written, in words.
    pub(super) fn export(
        &mut self,
        settings: &Settings,
        format: ExportFormat,
        overwrite: bool,
    ) -> Result<Vec<Command>, String> {
        let c = self
            .selected
            .as_ref()
            .ok_or_else(|| NO_SELECTION_TO_EXPORT.to_owned())?;
        let folder = settings.export_path.trim();
        if folder.is_empty() {
            return Err(NO_EXPORT_FOLDER.to_owned());
        }
        let dir = Path::new(folder);
        let stem = controller_file(c.key);
        let name = identifier_from(
            &Path::new(&stem)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
        );
        exportable(c, &name).map_err(|e| e.to_string())?;
        let there: Vec<PathBuf> = export_paths(format, dir, &name)
            .into_iter()
            .filter(|p| p.exists())
            .collect();
        if !there.is_empty() && !overwrite {
            let names: Vec<String> = there.iter().map(|p| p.display().to_string()).collect();
            return Ok(vec![Command::Ask(Box::new(Confirmation {
                title: "Overwrite the files?",
                question: format!(
                    "{} already {}. Exporting {} writes over {}.",
                    names.join(" and "),
                    if names.len() == 1 { "exists" } else { "exist" },
                    c.key,
                    if names.len() == 1 { "it" } else { "them" }
                ),
                verb: "Overwrite",
                command: Command::Evolution(EvolutionCommand::Export {
                    format,
                    overwrite: true,
                }),
            }))]);
        }
        let source = if self.view.source.is_empty() {
            "the rf-homing workbench".to_owned()
        } else {
            format!("the rf-homing workbench ({})", self.view.source)
        };
        let exported =
            export_controller(c, format, dir, &name, &source).map_err(|e| e.to_string())?;
        let files: Vec<String> = exported
            .files
            .iter()
            .map(|p| p.display().to_string())
            .collect();
        self.status = format!("Exported {} to {}.", c.key, files.join(" and "));
        self.export_note = Some(ExportNote {
            text: self.status.clone(),
            failed: false,
        });
        Ok(Vec::new())
    }
}
