//! The evaluate tab's controller: the evaluation running or last shown, the mazes and controllers it is asked for, its report saved as `rf-homing evaluate --out` saves one — no egui in it.

use std::path::PathBuf;
use std::sync::Arc;

use crate::experiment::config::{ExperimentConfig, bounds};
use crate::experiment::mazes::{NamedMaze, resolve_maze};
use crate::experiment::records::FrontController;
use crate::frontend::gui::canvas::CanvasView;
use crate::frontend::gui::command::EvaluateCommand;
use crate::frontend::gui::evaluate::{
    EvaluateTarget, EvaluationJob, EvaluationShown, describe, extra_mazes,
};
use crate::frontend::gui::raster::RasterLayer;
use crate::frontend::gui::settings::{EDITOR_MAZE, Settings};
use crate::session::evaluate::Evaluation;

use super::Wake;
use super::editor::EditorController;

/// What an evaluation is started from, lent by the app.
pub struct EvaluateInputs<'a> {
    /// The persisted settings (the tab's choices, the experiment's noise and threads).
    pub settings: &'a mut Settings,
    /// Every front controller shown.
    pub front: Vec<&'a FrontController>,
    /// The selected controller, if any.
    pub selected: Option<&'a FrontController>,
    /// Where the controllers come from, in words (the view's source).
    pub source: &'a str,
    /// The maze editor (for its maze).
    pub editor: &'a EditorController,
}

/// The evaluate tab's runtime state (not persisted).
#[derive(Default)]
pub struct EvaluationController {
    /// The evaluation running, if any.
    pub job: Option<EvaluationJob>,
    /// The last evaluation that finished.
    pub shown: Option<EvaluationShown>,
    /// The maze whose trials the tab draws (index into `shown.mazes`).
    pub maze_shown: usize,
    /// That view's pan and zoom.
    pub canvas: CanvasView,
    /// That view's maze and paths, drawn again only when they or the view change.
    pub raster: RasterLayer,
    /// The last problem (bad maze, nothing to evaluate, a failure).
    pub error: Option<String>,
    /// Where the evaluation shown was last saved.
    pub saved: Option<String>,
}

impl EvaluationController {
    /// Runs one of the tab's commands; what goes wrong is the tab's error line.
    pub fn handle(
        &mut self,
        command: EvaluateCommand,
        inputs: &mut EvaluateInputs<'_>,
        wake: &Wake,
    ) {
        match command {
            EvaluateCommand::Run => {
                if let Err(e) = self.start(inputs, wake) {
                    self.error = Some(e);
                }
            }
            EvaluateCommand::Stop => {
                if let Some(job) = &self.job {
                    job.stop();
                }
            }
            EvaluateCommand::Save => self.save(inputs.settings),
            EvaluateCommand::DefaultsFrom(config) => {
                // Another experiment: the tables shown were of the one before.
                *self = Self::default();
                defaults_from(inputs.settings, &config);
            }
        }
    }

    /// Starts the evaluation the tab asks for in the background (the one running, if any, is
    /// stopped first).
    fn start(&mut self, inputs: &EvaluateInputs<'_>, wake: &Wake) -> Result<(), String> {
        let settings = &*inputs.settings;
        let controllers: Vec<FrontController> = match settings.eval_target {
            EvaluateTarget::Front => inputs.front.iter().map(|c| (*c).clone()).collect(),
            EvaluateTarget::Selected => inputs.selected.into_iter().cloned().collect(),
        };
        if controllers.is_empty() {
            return Err(settings.eval_target.missing().to_owned());
        }
        if let Some(why) = controllers
            .iter()
            .find_map(crate::session::evaluate::protocol_refusal)
        {
            return Err(why);
        }
        let mazes = evaluation_mazes(settings, inputs.editor)?;
        let config = &settings.config;
        let trials = settings
            .eval_trials
            .clamp(*bounds::TRIALS.start(), *bounds::TRIALS.end());
        let what = describe(&controllers);
        let evaluation = Evaluation {
            controllers: controllers
                .into_iter()
                .map(|c| (c, inputs.source.to_owned()))
                .collect(),
            mazes,
            trials,
            seed: settings.eval_seed,
            noise: config.noise,
            stride_steps: config.episode.trajectory_stride_steps,
            threads: config.threads,
        };
        self.job = None; // stops and joins the one running, if any
        let wake = wake.clone();
        self.job = Some(
            EvaluationJob::start(evaluation, what, settings.eval_time_limit_secs, move || {
                wake(std::time::Duration::ZERO);
            })
            .map_err(|e| format!("cannot start the evaluation thread: {e}"))?,
        );
        self.error = None;
        Ok(())
    }

    /// Saves the evaluation shown where the tab says, as `rf-homing evaluate --out` does.
    fn save(&mut self, settings: &Settings) {
        let Some(shown) = &self.shown else {
            return;
        };
        let dir = PathBuf::from(&settings.eval_save_path);
        // What stood beside the button was about the save before.
        self.saved = None;
        if crate::output::files::holds_files(&dir) {
            self.error = Some(format!(
                "'{}' already holds files: type a new or empty folder for the report",
                dir.display()
            ));
            return;
        }
        let (evaluation, evaluated) = &*shown.evaluated;
        match evaluation.save(evaluated, &dir, crate::session::OutMode::Fresh) {
            Ok(()) => {
                self.saved = Some(format!(
                    "saved to {} (summary.json, REPORT.md, figures)",
                    dir.display()
                ));
                self.error = None;
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// Takes the evaluation's outcome once it ended; returns whether one runs (the tab then
    /// redraws a few times a second for its count of trials).
    pub fn poll(&mut self) -> bool {
        let Some(job) = &mut self.job else {
            return false;
        };
        let Some(outcome) = job.finished() else {
            return true;
        };
        self.job = None;
        match outcome {
            Ok(shown) => {
                self.shown = Some(shown);
                self.error = None;
                self.saved = None;
            }
            Err(e) => self.error = Some(e),
        }
        false
    }
}

/// Sets the tab's trials, seed, time limit and test mazes to `config`'s own test: its bundled
/// mazes ticked (the ticks stay as they are when it tests in none of them), its maze files
/// under *more mazes*.
pub fn defaults_from(settings: &mut Settings, config: &ExperimentConfig) {
    settings.eval_trials = config.robustness.trials;
    settings.eval_seed = config.seed;
    settings.eval_time_limit_secs = config.episode.time_limit_secs;
    let (bundled, files): (Vec<String>, Vec<String>) = config
        .robustness
        .mazes
        .iter()
        .cloned()
        .partition(|m| crate::experiment::bundled::maze_json(m).is_some());
    if !bundled.is_empty() {
        settings.eval_mazes = bundled;
    }
    // Its test's maze files, and none of the list typed for the experiment before.
    settings.eval_extra_mazes = files.join(", ");
}

/// The evaluate tab's mazes: the bundled ones ticked, the editor's if ticked, then the files
/// and folders typed, each with its own time limit or the tab's override.
///
/// # Errors
/// A maze that cannot be used, two of one name, too few or too many, in words.
pub fn evaluation_mazes(
    settings: &Settings,
    editor: &EditorController,
) -> Result<Vec<NamedMaze>, String> {
    let time_limit = settings.eval_time_limit_secs;
    let mut mazes = Vec::new();
    for name in &settings.eval_mazes {
        if name == EDITOR_MAZE {
            let mut maze = editor
                .valid_maze()
                .map_err(|e| format!("the editor's maze: {e}"))?;
            if let Some(t) = time_limit {
                maze.time_limit_secs = t;
            }
            mazes.push(NamedMaze {
                stem: editor.stem(),
                maze: Arc::new(maze),
            });
        } else {
            mazes.push(resolve_maze(name, None, time_limit).map_err(|e| e.to_string())?);
        }
    }
    mazes.extend(extra_mazes(&settings.eval_extra_mazes, time_limit)?);
    crate::experiment::mazes::check_distinct_stems(&mazes).map_err(|e| e.to_string())?;
    if !bounds::MAZES.contains(&mazes.len()) {
        return Err(format!(
            "{} mazes chosen: tick or name between {} and {}",
            mazes.len(),
            bounds::MAZES.start(),
            bounds::MAZES.end()
        ));
    }
    Ok(mazes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_evaluation_is_refused_with_nothing_to_drive_or_no_usable_maze() {
        let mut settings = Settings::default();
        let editor = EditorController::new("unused.json".to_owned());
        let wake: Wake = std::sync::Arc::new(|_| {});
        let mut tab = EvaluationController::default();
        let mut inputs = EvaluateInputs {
            settings: &mut settings,
            front: Vec::new(),
            selected: None,
            source: "nothing",
            editor: &editor,
        };
        tab.handle(EvaluateCommand::Run, &mut inputs, &wake);
        assert_eq!(
            tab.error.as_deref(),
            Some(EvaluateTarget::Front.missing()),
            "nothing to evaluate"
        );
        assert!(tab.job.is_none() && !tab.poll());
        // The mazes: a missing file is named; an empty choice is out of bounds.
        settings.eval_extra_mazes = "mazes/no-such-maze.json".to_owned();
        let e = evaluation_mazes(&settings, &editor).expect_err("no such maze");
        assert!(e.contains("no-such-maze"), "{e}");
        settings.eval_extra_mazes.clear();
        settings.eval_mazes.clear();
        let e = evaluation_mazes(&settings, &editor).expect_err("no maze");
        assert!(e.starts_with("0 mazes chosen"), "{e}");
        // The editor's blank maze is a maze like the others.
        settings.eval_mazes = vec![EDITOR_MAZE.to_owned(), "o-maze".to_owned()];
        let mazes = evaluation_mazes(&settings, &editor).expect("two mazes");
        assert_eq!(mazes.len(), 2);
        // Save with nothing shown writes nothing and says nothing.
        tab.error = None;
        tab.handle(
            EvaluateCommand::Save,
            &mut EvaluateInputs {
                settings: &mut settings,
                front: Vec::new(),
                selected: None,
                source: "nothing",
                editor: &editor,
            },
            &wake,
        );
        assert_eq!((tab.error.as_deref(), tab.saved.as_deref()), (None, None));
        // An experiment's own test: its trials, seed, time limit and bundled mazes.
        let mut tiny = ExperimentConfig::paper();
        tiny.robustness.trials = 2;
        tiny.seed = 7;
        tiny.episode.time_limit_secs = Some(6.0);
        tiny.robustness.mazes = vec!["arena".to_owned(), "o-maze".to_owned()];
        defaults_from(&mut settings, &tiny);
        assert_eq!(
            (
                settings.eval_trials,
                settings.eval_seed,
                settings.eval_time_limit_secs,
                settings.eval_mazes.clone()
            ),
            (
                2,
                7,
                Some(6.0),
                vec!["arena".to_owned(), "o-maze".to_owned()]
            )
        );
    }
}
