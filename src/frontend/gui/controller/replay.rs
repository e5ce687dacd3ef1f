//! The replay tab's controller: the episode shown — who drives (the selected controller or a hand-written one), in which maze (bundled, a file, the editor's), with which noise seed — and the commands that start one; no egui in it.

use std::sync::Arc;

use crate::experiment::config::{KheperaxSettings, TaskSettings};
use crate::experiment::mazes::{NamedMaze, resolve_maze};
use crate::experiment::records::FrontController;
use crate::experiment::task::robot_model;
use crate::frontend::gui::command::ReplayCommand;
use crate::frontend::gui::replay::{Driver, Replay};
use crate::frontend::gui::settings::{EDITOR_MAZE, GENERATED_PREFIX, Settings};
use crate::model::maze::Maze;

use super::editor::EditorController;

/// What a replay is started from, lent by the app: the settings (the maze, the seed, the
/// hand-written driver, the noise), the selection, and the editor (for its maze).
pub struct ReplayInputs<'a> {
    /// The persisted settings.
    pub settings: &'a Settings,
    /// The selected controller, if any.
    pub selected: Option<&'a FrontController>,
    /// The maze editor.
    pub editor: &'a EditorController,
    /// The generated mazes of the latest sample shown (the replay can drive in them).
    pub generated: &'a [NamedMaze],
}

/// The replay tab's state.
#[derive(Default)]
pub struct ReplayController {
    /// The episode shown, if any.
    pub shown: Option<Replay>,
}

/// Why there is nothing to replay without a selection.
pub const NO_SELECTION: &str = "no controller selected: pick one in the Evolution tab first";

impl ReplayController {
    /// Runs one of the replay tab's commands.
    ///
    /// # Errors
    /// Nothing selected, or a replay maze that cannot be used, in words.
    pub fn handle(
        &mut self,
        command: ReplayCommand,
        inputs: &ReplayInputs<'_>,
    ) -> Result<(), String> {
        match command {
            ReplayCommand::Selected => {
                let c = inputs.selected.ok_or_else(|| NO_SELECTION.to_owned())?;
                self.start(Driver::Ann(Box::new(c.clone())), inputs)
            }
            ReplayCommand::Baseline => {
                self.start(Driver::Baseline(inputs.settings.baseline), inputs)
            }
            ReplayCommand::Again => match self.shown.as_ref().map(|r| r.driver.clone()) {
                Some(driver) => self.start(driver, inputs),
                None => Ok(()),
            },
            ReplayCommand::Clear => {
                self.shown = None;
                Ok(())
            }
        }
    }

    /// Replays `driver` in the replay maze with the replay seed, at the speed of the replay
    /// shown (or the remembered one).
    ///
    /// # Errors
    /// A replay maze that cannot be used, in words.
    pub fn start(&mut self, driver: Driver, inputs: &ReplayInputs<'_>) -> Result<(), String> {
        let (name, maze) = replay_maze(inputs)?;
        let settings = inputs.settings;
        let model = robot_model(settings.config.noise);
        let speed = self
            .shown
            .as_ref()
            .map_or(settings.replay_speed, |r| r.speed);
        let kheperax = match &settings.config.task {
            TaskSettings::Kheperax(k) => *k,
            TaskSettings::Homing => KheperaxSettings::default(),
        };
        self.shown = Some(Replay::new(
            driver,
            name,
            maze,
            &model,
            (settings.replay_seed, speed),
            kheperax,
        ));
        Ok(())
    }

    /// Advances the episode shown by a frame's wall time; returns whether it goes on playing
    /// (the next frame is wanted at once).
    pub fn advance(&mut self, dt_secs: f64) -> bool {
        match &mut self.shown {
            Some(r) => {
                r.advance(dt_secs);
                r.playing
            }
            None => false,
        }
    }
}

/// The maze a controller is replayed in when the replay maze is not one for its robot: a
/// Kheperax policy goes to its own first evolution maze when the replay maze is one of the
/// paper's five (the Khepera's arena and test mazes); `None`: the replay maze as it is.
pub fn maze_for(controller: &FrontController, replay_maze: &str) -> Option<String> {
    let paper = crate::experiment::bundled::PAPER_MAZES
        .iter()
        .any(|m| m.stem == replay_maze);
    if controller.network.kind().is_kheperax() && paper {
        controller.origin.mazes.first().cloned()
    } else {
        None
    }
}

/// The replay maze: a bundled name, a path, or the editor's maze, with the experiment's
/// time-limit override.
///
/// # Errors
/// A maze that does not load, or an editor maze that is not valid, in words.
pub fn replay_maze(inputs: &ReplayInputs<'_>) -> Result<(String, Arc<Maze>), String> {
    let name = inputs.settings.replay_maze.clone();
    let time_limit = inputs.settings.config.episode.time_limit_secs;
    if name == EDITOR_MAZE {
        let mut maze = inputs.editor.valid_maze()?;
        if let Some(t) = time_limit {
            maze.time_limit_secs = t;
        }
        return Ok((inputs.editor.stem(), Arc::new(maze)));
    }
    if let Some(stem) = name.strip_prefix(GENERATED_PREFIX) {
        // A generated maze keeps its own time limit: it was drawn for the way it asks.
        return inputs
            .generated
            .iter()
            .find(|m| m.stem == stem)
            .map(|m| (m.stem.clone(), m.maze.clone()))
            .ok_or_else(|| {
                format!("the generated maze '{stem}' is not in the latest sample shown any more")
            });
    }
    resolve_maze(&name, None, time_limit)
        .map(|m| (name, m.maze))
        .map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::expect_used)] // a panic is how a test reports failure

    use super::*;
    use crate::model::sim::BaselineKind;

    /// The inputs of a replay with nothing selected and no generated mazes.
    fn nothing_selected<'a>(
        settings: &'a Settings,
        editor: &'a EditorController,
    ) -> ReplayInputs<'a> {
        ReplayInputs {
            settings,
            selected: None,
            editor,
            generated: &[],
        }
    }

    #[test]
    fn the_replay_commands_start_keep_and_refuse_without_a_window() {
        let mut settings = Settings {
            baseline: BaselineKind::LeftWallFollower,
            ..Settings::default()
        };
        let editor = EditorController::new("unused.json".to_owned());
        let mut replay = ReplayController::default();
        let inputs = nothing_selected(&settings, &editor);
        // Nothing selected: refused, said why, nothing shown.
        assert_eq!(
            replay.handle(ReplayCommand::Selected, &inputs),
            Err(NO_SELECTION.to_owned())
        );
        assert!(replay.shown.is_none());
        // Again with nothing shown does nothing.
        replay
            .handle(ReplayCommand::Again, &inputs)
            .expect("nothing to do");
        assert!(replay.shown.is_none());
        replay
            .handle(ReplayCommand::Baseline, &inputs)
            .expect("the arena");
        let shown = replay.shown.as_mut().expect("a replay");
        assert_eq!(shown.driver.label(), "left-hand wall follower");
        assert_eq!(shown.maze_name, "arena");
        shown.speed = 8.0;
        // Again in another maze: the driver and the speed are kept.
        settings.replay_maze = "o-maze".to_owned();
        let inputs = nothing_selected(&settings, &editor);
        replay
            .handle(ReplayCommand::Again, &inputs)
            .expect("the O-maze");
        let shown = replay.shown.as_ref().expect("a replay");
        assert_eq!(
            (shown.maze_name.as_str(), shown.speed, shown.driver.label()),
            ("o-maze", 8.0, "left-hand wall follower".to_owned())
        );
        // A maze that does not exist: refused, the replay shown kept.
        settings.replay_maze = "no-such-maze.json".to_owned();
        let inputs = nothing_selected(&settings, &editor);
        let err = replay
            .handle(ReplayCommand::Baseline, &inputs)
            .expect_err("no such maze");
        assert!(err.contains("no-such-maze"), "{err}");
        assert_eq!(
            replay.shown.as_ref().map(|r| r.maze_name.as_str()),
            Some("o-maze")
        );
        // Playing, it asks for the next frame until the episode ends.
        assert!(replay.advance(0.1));
    }
}
