//! What the panels ask for while they lay out: commands, each for the controller of its tab (or for the app, when it spans tabs), run after the frame (all file work happens there, none during layout).

pub use super::controller::editor::EditorCommand;
pub use super::controller::evaluation::EvaluateCommand;
pub use super::controller::evolution::EvolutionCommand;
pub use super::controller::replay::ReplayCommand;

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
    Close(super::controller::evolution::CloseChoice),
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
