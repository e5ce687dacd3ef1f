//! What the panels ask for while they lay out: commands, run by the app after the frame (all file work happens there, none during layout).

use crate::experiment::config::ExperimentConfig;
use crate::experiment::records::ControllerKey;

/// What the panels asked for this frame.
#[derive(Clone, Debug)]
pub enum Command {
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
    /// Run a command the user confirmed would discard the experiment evolved here.
    Confirmed(Box<Command>),
    /// The user declined the command waiting for confirmation.
    CancelConfirmation,
    /// Load the experiment TOML.
    LoadConfig,
    /// Save the experiment TOML.
    SaveConfig,
    /// Load a results folder or a controller file.
    Load,
    /// Replay every loaded front controller once in its evolution maze, for the trajectory
    /// view (a results folder keeps no trajectories); the configuration the folder was run with.
    ReplayTrajectories(Box<ExperimentConfig>),
    /// Load a results folder as a reference front, drawn beside the current one (PDE beside NSGA-II).
    LoadReference,
    /// Stop drawing the reference front.
    ClearReference,
    /// Hide the error shown.
    DismissError,
    /// A field changed what was typed into it; say so.
    FieldNote(String),
    /// Hide the field note.
    DismissNote,
    /// Select a controller (and replay it).
    Select(ControllerKey),
    /// Replay the selected controller in the replay maze.
    ReplaySelected,
    /// Replay the chosen hand-written controller.
    ReplayBaseline,
    /// Replay the driver of the replay shown again, in the replay maze with the replay seed
    /// as they are now (after either changed).
    ReplayAgain,
    /// Use a maze file for evolution.
    UseForEvolution(String),
    /// Add a maze file to the robustness tests.
    UseForTests(String),
    /// The maze editor's own file work.
    Editor(EditorCommand),
    /// Evaluate the controllers the evaluate tab names in its mazes.
    Evaluate,
    /// Stop the evaluation running.
    StopEvaluation,
    /// Save the evaluation shown (summary.json, REPORT.md, figures) to the folder named.
    SaveEvaluation,
    /// Replay in the editor's maze (the hand-written controller, or the selected one).
    TryEditorMaze {
        /// Drive with the hand-written controller.
        baseline: bool,
    },
}

impl Command {
    /// The verb of a confirmation's button for this command, when the command may replace
    /// the experiment shown.
    pub fn discarding_verb(&self) -> Option<&'static str> {
        match self {
            Self::Start | Self::Step => Some("Discard it and start"),
            Self::Reset => Some("Discard it"),
            Self::Load => Some("Discard it and load"),
            _ => None,
        }
    }
}

/// What the maze editor asks for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum EditorCommand {
    /// Open the file named in the editor.
    Open,
    /// Save to the file named in the editor; an invalid maze needs `force`.
    Save {
        /// Save even though the maze breaks a rule.
        force: bool,
    },
}
