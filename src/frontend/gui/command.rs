//! What the panels ask for while they lay out: commands, each for the controller of its tab (or for the app, when it spans tabs), run after the frame (all file work happens there, none during layout).

use crate::experiment::config::ExperimentConfig;
use crate::experiment::records::ControllerKey;
use crate::output::export::ExportFormat;

use super::trajectories::TrajectorySource;

/// What the panels asked for this frame.
#[derive(Clone, Debug)]
pub enum Command {
    /// The evolution tab's (and the settings panel's).
    Evolution(EvolutionCommand),
    /// The replay tab's.
    Replay(ReplayCommand),
    /// The evaluate tab's.
    Evaluate(EvaluateCommand),
    /// The maze editor's.
    Editor(EditorCommand),
    /// Drive in the editor's maze (the hand-written controller, or the selected one), shown
    /// in the replay tab; an invalid maze stays in the editor, with why.
    TryEditorMaze {
        /// Drive with the hand-written controller.
        baseline: bool,
    },
    /// Ask the user before a command goes on (it runs if they agree).
    Ask(Box<Confirmation>),
    /// Run a command the user confirmed.
    Confirmed(Box<Command>),
    /// The user declined the command waiting for confirmation.
    CancelConfirmation,
    /// Hide the error shown.
    DismissError,
    /// A field changed what was typed into it; say so.
    FieldNote(String),
    /// Hide the field note.
    DismissNote,
    /// The user's answer to what closing the window asked.
    Close(CloseChoice),
}

impl Command {
    /// Selects a controller (and replays it): what a click on it in a plot or a list asks.
    pub fn select(key: crate::experiment::records::ControllerKey) -> Self {
        Self::Evolution(EvolutionCommand::Select(key))
    }
}

/// A command that would lose or replace something (the experiment evolved here, a file),
/// waiting for the user's answer.
#[derive(Clone, Debug)]
pub struct Confirmation {
    /// The dialog's title.
    pub title: &'static str,
    /// What the dialog asks.
    pub question: String,
    /// The label of the button that goes ahead.
    pub verb: &'static str,
    /// What runs when the user goes ahead.
    pub command: Command,
}

/// What the maze editor asks for.
#[derive(Clone, Debug, PartialEq)]
pub enum EditorCommand {
    /// Start a blank maze of this size, metres (after asking, when there are unsaved
    /// changes, unless `discard`).
    New {
        /// Width and height.
        size_m: [f64; 2],
        /// The user agreed to lose the unsaved changes.
        discard: bool,
    },
    /// Open the file named in the editor (after asking, when there are unsaved changes,
    /// unless `discard`).
    Open {
        /// The user agreed to lose the unsaved changes.
        discard: bool,
    },
    /// Save to the file named in the editor; an invalid maze needs `force`, and a file that
    /// holds something the editor did not open or save (another maze, or this one changed
    /// on disk since) needs `overwrite` (without them the editor asks).
    Save {
        /// Save even though the maze breaks a rule.
        force: bool,
        /// Replace what the file holds.
        overwrite: bool,
    },
    /// The user declined what the question shown asked.
    Dismiss,
}

/// What the evaluate tab asks for.
#[derive(Clone, Debug, PartialEq)]
pub enum EvaluateCommand {
    /// Evaluate the controllers the tab names in its mazes.
    Run,
    /// Stop the evaluation running.
    Stop,
    /// Save the evaluation shown (summary.json, REPORT.md, figures) to the folder named.
    Save,
    /// Set the tab's trials, seed, time limit and bundled test mazes to an experiment's own
    /// test, as `rf-homing evaluate` on its folder defaults to it.
    DefaultsFrom(Box<ExperimentConfig>),
}

/// What the replay tab asks for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ReplayCommand {
    /// Replay the selected controller in the replay maze.
    Selected,
    /// Replay the chosen hand-written controller.
    Baseline,
    /// Replay the driver of the replay shown again, in the replay maze with the replay seed
    /// as they are now (after either changed).
    Again,
    /// Forget the episode shown (its driver's experiment was reset).
    Clear,
}

/// What the evolution tab and the settings panel ask for.
#[derive(Clone, Debug)]
pub enum EvolutionCommand {
    /// Start a new experiment from the settings.
    Start,
    /// Pause between generations.
    Pause,
    /// Resume.
    Resume,
    /// One generation, then pause (starts a new experiment, paused, if none runs).
    Step,
    /// Stop after the current generation.
    Stop,
    /// Forget the results.
    Reset,
    /// Move the experiment evolved here from its temporary folder to the results folder
    /// named.
    SaveResults,
    /// Load the experiment TOML (`discard`: the user agreed to lose settings edited since
    /// they were last loaded or saved).
    LoadConfig {
        /// Replace settings that were edited and saved to no file.
        discard: bool,
    },
    /// Save the experiment TOML (`overwrite`: the user said to write over what is there).
    SaveConfig {
        /// Write over a file the window did not load, or a bundled one.
        overwrite: bool,
    },
    /// Load a results folder or a controller file.
    Load,
    /// Drive every front controller shown that has no path once in its evolution maze, in
    /// the background (a results folder keeps no trajectories).
    ReplayTrajectories(Box<TrajectorySource>),
    /// Load a results folder as a reference front, drawn beside the current one (PDE beside NSGA-II).
    LoadReference,
    /// Stop drawing the reference front.
    ClearReference,
    /// Select a controller (and replay it).
    Select(ControllerKey),
    /// Export the selected controller into the export folder (`overwrite`: the user said to
    /// write over the files of that name there).
    Export {
        /// C or ONNX.
        format: ExportFormat,
        /// Write over files that are there.
        overwrite: bool,
    },
    /// Use a maze file for evolution.
    UseForEvolution(String),
    /// Add a maze file to the robustness tests.
    UseForTests(String),
}

/// How the user answered the close question.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CloseChoice {
    /// Stop after the current generation (results and checkpoint written), then close.
    StopAndClose,
    /// Stop if running, save the results to the folder typed, then close.
    SaveAndClose,
    /// Close and let the unsaved experiment go.
    CloseWithoutSaving,
    /// Keep the window open.
    Cancel,
}
