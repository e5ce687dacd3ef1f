//! The evolution tab's file work: the experiment's TOML loaded and saved, a results folder or a controller file loaded into the view, a folder's front loaded as the reference.

use std::path::PathBuf;

use crate::experiment::config::{ConfigSource, Experiment, ExperimentConfig};
use crate::output::controllers::load_controller;
use crate::output::results::load_results;

use crate::frontend::gui::command::{Command, Confirmation};
use crate::frontend::gui::command::{EvaluateCommand, ReplayCommand};
use crate::frontend::gui::files::{LoadedToml, TomlSave, plan_toml_save};
use crate::frontend::gui::trajectories::TrajectorySource;
use crate::frontend::gui::view::ReferenceFront;
use crate::frontend::gui::view::{ExperimentView, ViewOrigin};

use super::{EvolutionContext, EvolutionController};
use crate::frontend::gui::command::EvolutionCommand;

impl EvolutionController {
    /// Loads the settings from the TOML file named, checked as headless mode checks it.
    /// Settings edited and saved to no file are replaced only when the user says (`discard`).
    pub(super) fn load_config(
        &mut self,
        cx: &mut EvolutionContext<'_>,
        discard: bool,
    ) -> Result<Vec<Command>, String> {
        let p = PathBuf::from(&cx.settings.config_path);
        let cfg = ExperimentConfig::load_file(&p).map_err(|e| e.to_string())?;
        // The same checks as headless mode: values, then the mazes it names.
        Experiment::from_config(cfg.clone(), ConfigSource::File(p.clone()))
            .map_err(|e| e.to_string())?;
        if !discard && cfg != cx.settings.config && self.settings_unsaved(cx.settings) {
            return Ok(vec![Command::Ask(Box::new(Confirmation {
                title: "Replace the settings?",
                question: super::SETTINGS_EDITED.to_owned(),
                verb: "Load anyway",
                command: Command::Evolution(EvolutionCommand::LoadConfig { discard: true }),
            }))]);
        }
        cx.settings.config = cfg.clone();
        self.config_baseline = Some(cfg);
        self.config_file = LoadedToml::read(&p);
        *cx.error = None;
        self.status = format!("Loaded {}", file_name(&p));
        self.config_note = Some(format!("Loaded {}", p.display()));
        Ok(Vec::new())
    }

    /// Saves the settings to the TOML file named: the file the window loaded as an edit of
    /// its own text (comments kept), a new file plain; a bundled file, or one the window did
    /// not load, only when the user says so (`overwrite`), else it asks.
    pub(super) fn save_config(
        &mut self,
        cx: &mut EvolutionContext<'_>,
        overwrite: bool,
    ) -> Result<Vec<Command>, String> {
        let p = PathBuf::from(&cx.settings.config_path);
        let (text, how) = match plan_toml_save(
            &p,
            self.config_file.as_ref(),
            &cx.settings.config,
            overwrite,
        )? {
            TomlSave::Ask(question) => {
                return Ok(vec![Command::Ask(Box::new(Confirmation {
                    title: "Overwrite the file?",
                    question,
                    verb: "Overwrite",
                    command: Command::Evolution(EvolutionCommand::SaveConfig { overwrite: true }),
                }))]);
            }
            TomlSave::Edit(text) => (text, " (its comments kept)"),
            TomlSave::New(text) if p.exists() => (text, " (written anew: its comments dropped)"),
            TomlSave::New(text) => (text, ""),
        };
        crate::output::files::write_atomically(&p, text.as_bytes()).map_err(|e| e.to_string())?;
        self.config_file = LoadedToml::read(&p);
        self.config_baseline = Some(cx.settings.config.clone());
        self.status = format!("Saved {}", file_name(&p));
        self.config_note = Some(format!("Saved {}{how}", p.display()));
        Ok(Vec::new())
    }

    /// Loads a results folder's global front as the reference drawn beside the view's.
    pub(super) fn load_reference(&mut self, cx: &mut EvolutionContext<'_>) -> Result<(), String> {
        let p = PathBuf::from(&cx.settings.load_path);
        let loaded = load_results(&p).map_err(|e| e.to_string())?;
        let front = ExperimentView::from_loaded(&loaded, &p).global_front();
        self.reference = Some(ReferenceFront {
            // The folder's name: two experiments of one name (paper beside paper) apart.
            label: format!("{} ({})", file_name(&p), loaded.summary.algorithm),
            front,
        });
        self.status = format!("Reference front from {}", p.display());
        *cx.error = None;
        report_problems(cx.error, &loaded.problems);
        Ok(())
    }

    /// Loads a results folder (replacing the view) or a controller file (joining it).
    pub(super) fn load(&mut self, cx: &mut EvolutionContext<'_>) -> Result<Vec<Command>, String> {
        let settings = &mut *cx.settings;
        let p = PathBuf::from(&settings.load_path);
        if p.is_dir() {
            let loaded = load_results(&p).map_err(|e| e.to_string())?;
            self.stop_worker();
            // The experiment shown before is discarded (asked, when it was not saved).
            self.discard_home();
            self.progress = None;
            settings.config = loaded.summary.config.clone();
            self.config_baseline = Some(settings.config.clone());
            // Its settings are no longer the file named before: Save TOML writes them beside
            // the folder, never over another experiment's file.
            let folder: PathBuf = p.components().collect();
            settings.config_path = format!("{}.toml", folder.display());
            self.config_file = None;
            self.config_note = Some(format!(
                "The settings of {}; Save TOML writes them to {}",
                folder.display(),
                settings.config_path
            ));
            self.live_config = None;
            self.replace_view(ExperimentView::from_loaded(&loaded, &p));
            self.preview.refresh(&settings.config);
            self.evolution_maze = self.preview.maze.clone();
            let controllers: usize = loaded.fronts.iter().map(|(_, f)| f.len()).sum();
            self.status = format!(
                "Loaded {} runs ({controllers} controllers) from {}; replaying their trajectories…",
                loaded.summary.runs.len(),
                p.display()
            );
            *cx.error = None;
            report_problems(cx.error, &loaded.problems);
            Ok(vec![
                // The evaluate tab starts from the folder's own test, as `rf-homing evaluate`
                // on the folder does.
                Command::Evaluate(EvaluateCommand::DefaultsFrom(Box::new(
                    loaded.summary.config.clone(),
                ))),
                Command::Evolution(EvolutionCommand::ReplayTrajectories(Box::new(
                    TrajectorySource::Folder {
                        dir: p,
                        config: Box::new(loaded.summary.config),
                    },
                ))),
            ])
        } else {
            if !p.exists() {
                return Err(format!(
                    "nothing at '{}': name a results folder (an experiment run or saved \
                     there) or a controller file",
                    p.display()
                ));
            }
            let c = load_controller(&p).map_err(|e| e.to_string())?;
            if self.view.origin == ViewOrigin::Empty {
                self.view.origin = ViewOrigin::Loaded;
            }
            self.view
                .runs
                .entry(c.key.run)
                .or_default()
                .loaded_front
                .push(c.clone());
            self.view.touch();
            self.selected = Some(c);
            self.status = format!("Loaded controller {}", p.display());
            *cx.error = None;
            Ok(vec![
                Command::Replay(ReplayCommand::Selected),
                Command::Evolution(EvolutionCommand::ReplayTrajectories(Box::new(
                    TrajectorySource::Config(Box::new(settings.config.clone())),
                ))),
            ])
        }
    }
}

/// A path's file name, for the status line (the whole path where there is room for it).
fn file_name(p: &std::path::Path) -> String {
    p.file_name().map_or_else(
        || p.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// Shows what could not be loaded from a results folder (every file named).
fn report_problems(error: &mut Option<String>, problems: &[impl ToString]) {
    if !problems.is_empty() {
        let problems: Vec<String> = problems.iter().map(ToString::to_string).collect();
        *error = Some(format!(
            "{} could not be loaded: {}",
            if problems.len() == 1 {
                "1 file".to_owned()
            } else {
                format!("{} files", problems.len())
            },
            problems.join("; ")
        ));
    }
}
