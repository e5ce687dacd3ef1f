//! What the panels ask for while they lay out: commands, run by the app after the frame (all file work happens there, none during layout).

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
    /// One generation, then pause (starts paused if idle).
    Step,
    /// Stop after the current generation.
    Stop,
    /// Forget the results.
    Reset,
    /// Load the experiment TOML.
    LoadConfig,
    /// Save the experiment TOML.
    SaveConfig,
    /// Load a results folder or a controller file.
    Load,
    /// Load a results folder as a reference front, drawn beside the current one (PDE beside NSGA-II).
    LoadReference,
    /// Stop drawing the reference front.
    ClearReference,
    /// Hide the error shown.
    DismissError,
    /// Select a controller (and replay it).
    Select(ControllerKey),
    /// Replay the baseline.
    ReplayBaseline,
    /// Use a maze file for evolution.
    UseForEvolution(String),
    /// Add a maze file to the robustness tests.
    UseForTests(String),
    /// The maze editor's own file work.
    Editor(EditorCommand),
    /// Replay in the editor's maze (the baseline, or the selected controller).
    TryEditorMaze {
        /// Drive with the baseline.
        baseline: bool,
    },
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
