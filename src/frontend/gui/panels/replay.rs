//! The replay tab: choose the maze, the noise seed and the driver (the selected controller or a hand-written one), then watch the episode with its sensors and network.

use egui::Color32;

use crate::experiment::records::ControllerKey;
use crate::frontend::gui::canvas::{
    RobotLayer, TrajectoryLayer, draw_robot, draw_trajectories, maze_canvas_ui,
};
use crate::frontend::gui::command::{Command, ReplayCommand};
use crate::frontend::gui::layout::side_width;
use crate::frontend::gui::panels::choice_combo;
use crate::frontend::gui::replay::Replay;
use crate::frontend::gui::settings::Settings;
use crate::model::sim::BaselineKind;

use super::maze_choice::{MazeChoice, maze_choice_ui};
use crate::frontend::gui::settings::EDITOR_MAZE;

/// The label of the button that replays the chosen hand-written controller.
pub fn replay_baseline_label(kind: BaselineKind) -> String {
    format!("Replay {}", kind.label())
}

/// The tab; `mazes` is what its maze list offers.
pub fn replay_ui(
    ui: &mut egui::Ui,
    settings: &mut Settings,
    replay: Option<&mut Replay>,
    selected: Option<ControllerKey>,
    mazes: &[MazeChoice],
    out: &mut Vec<Command>,
) {
    let mut replay = replay;
    let has_replay = replay.is_some();
    egui::Panel::top("replay-controls").show(ui, |ui| {
        let before = (settings.replay_maze.clone(), settings.replay_seed);
        ui.horizontal_wrapped(|ui| {
            let maze_label = ui.label("maze").id;
            maze_choice_ui(
                ui,
                "replay-maze",
                &mut settings.replay_maze,
                maze_label,
                mazes,
            );
            if ui
                .selectable_label(settings.replay_maze == EDITOR_MAZE, "editor's maze")
                .clicked()
            {
                settings.replay_maze = EDITOR_MAZE.to_owned();
            }
            let row_label = ui.label("noise seed").id;
            ui.add(egui::DragValue::new(&mut settings.replay_seed))
                .labelled_by(row_label);
        });
        ui.horizontal_wrapped(|ui| {
            if ui
                .add_enabled(selected.is_some(), egui::Button::new("Replay selected"))
                .on_disabled_hover_text(
                    "select a front controller first: click it in the Pareto plot or the list",
                )
                .clicked()
            {
                out.push(Command::Replay(ReplayCommand::Selected));
            }
            ui.separator();
            let before_baseline = settings.baseline;
            let baseline_label = ui.label("hand-written").id;
            let combo = egui::ComboBox::from_id_salt("baseline-kind");
            choice_combo(ui, combo, &mut settings.baseline, BaselineKind::ALL, |k| {
                k.label()
            })
            .labelled_by(baseline_label);
            if ui
                .button(replay_baseline_label(settings.baseline))
                .clicked()
                || before_baseline != settings.baseline
            {
                out.push(Command::Replay(ReplayCommand::Baseline));
            }
        });
        if before != (settings.replay_maze.clone(), settings.replay_seed) {
            out.push(if has_replay {
                Command::Replay(ReplayCommand::Again)
            } else if selected.is_some() {
                Command::Replay(ReplayCommand::Selected)
            } else {
                Command::Replay(ReplayCommand::Baseline)
            });
        }
        match replay.as_deref_mut() {
            Some(r) => r.controls_ui(ui),
            None => {
                ui.add(egui::Label::new("Select a front controller (click it in the Pareto plot or the list), load one, or replay a hand-written one.").wrap());
            }
        }
    });
    let Some(replay) = replay else {
        return;
    };
    egui::Panel::right("replay-side")
        .resizable(false)
        .exact_size(side_width(ui.available_width()))
        .show(ui, |ui| {
            egui::ScrollArea::vertical()
                .id_salt("replay-side-scroll")
                .auto_shrink(false)
                .show(ui, |ui| {
                    ui.heading("Sensors");
                    replay.sensors_ui(ui);
                    ui.separator();
                    ui.heading("Network");
                    replay.network_ui(ui);
                });
        });
    egui::CentralPanel::default().show(ui, |ui| {
        let maze = replay.maze.clone();
        let (response, t) = maze_canvas_ui(ui, &maze, &mut settings.replay_canvas, true);
        let painter = ui.painter_at(response.rect);
        let path = replay.path_so_far();
        draw_trajectories(
            &painter,
            &t,
            &[TrajectoryLayer {
                poses: &path,
                color: Color32::from_rgb(40, 90, 200),
                width: 2.0,
            }],
        );
        if let Some(step) = replay.kheperax_step() {
            // Kheperax's robot: its disc, its three lasers and its bumpers.
            painter.extend(crate::frontend::gui::replay::kheperax::robot_shapes(
                &t, step,
            ));
        } else if let Some(rec) = replay.current() {
            draw_robot(
                &painter,
                &t,
                &RobotLayer {
                    pose: rec.pose,
                    observation: Some(rec.observation),
                },
            );
        }
    });
}
