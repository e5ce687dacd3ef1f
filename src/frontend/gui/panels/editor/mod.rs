//! The maze editor tab: the file and its commands, the maze's properties, live validation, and the canvas where obstacles are dragged out, moved, resized and rotated and the emitter and the start pose dragged into place; the document itself is the editor's controller.

mod canvas;
pub mod geometry;

use egui::{Color32, Key, Modifiers};

use crate::frontend::gui::canvas::{CanvasView, ScreenFromMaze};
use crate::frontend::gui::command::Command;
use crate::frontend::gui::command::{EditorCommand, EvolutionCommand};
use crate::frontend::gui::controller::editor::EditorController;
use crate::frontend::gui::fields::{FieldNotes, bounded};
use crate::frontend::gui::panels::side_column_ui;
use crate::model::maze::{Obstacle, bounds};

use geometry::{Drag, Selection, Tool};

/// What the evolution tab is asked to do with a saved maze's file.
type MazeUse = fn(String) -> EvolutionCommand;

/// The editor tab's own state: what is selected, the tool, the grid, the drag in progress
/// and the canvas's pan and zoom (the maze and its file are the controller's).
pub struct EditorPanel {
    /// Selection.
    pub selection: Option<Selection>,
    /// Tool.
    pub tool: Tool,
    /// Snap to the grid.
    pub snap: bool,
    /// The canvas transform of the last frame (tests use it to aim the pointer).
    pub last_transform: Option<ScreenFromMaze>,
    /// New-maze size, metres.
    pub new_size_m: [f64; 2],
    drag: Option<(Selection, Drag)>,
    canvas: CanvasView,
    /// The controller's count of mazes started or opened when this selection was made.
    loads_seen: u64,
}

impl Default for EditorPanel {
    fn default() -> Self {
        Self {
            selection: None,
            tool: Tool::Select,
            snap: true,
            last_transform: None,
            new_size_m: [1.0, 1.0],
            drag: None,
            canvas: CanvasView::default(),
            loads_seen: 0,
        }
    }
}

impl EditorPanel {
    /// Adds an obstacle (an edit, undoable) and selects it.
    fn add_obstacle(&mut self, doc: &mut EditorController, o: Obstacle) {
        doc.checkpoint();
        doc.maze.obstacles.push(o);
        self.selection = Some(Selection::Obstacle(doc.maze.obstacles.len() - 1));
    }

    /// Deletes the selected obstacle.
    fn delete_selected(&mut self, doc: &mut EditorController) {
        if let Some(Selection::Obstacle(i)) = self.selection
            && i < doc.maze.obstacles.len()
        {
            doc.checkpoint();
            doc.maze.obstacles.remove(i);
            self.selection = None;
        }
    }

    /// Forgets a selected obstacle that no longer exists (after an undo, a redo, a new maze).
    fn fix_selection(&mut self, doc: &EditorController) {
        if self.loads_seen != doc.loads {
            self.loads_seen = doc.loads;
            self.selection = None;
        }
        if let Some(Selection::Obstacle(i)) = self.selection
            && i >= doc.maze.obstacles.len()
        {
            self.selection = None;
        }
    }

    /// The whole editor; returns commands for the app (opening and saving among them: the app
    /// runs them after the frame). `driver` names the hand-written controller chosen for
    /// replays.
    pub fn ui(
        &mut self,
        doc: &mut EditorController,
        ui: &mut egui::Ui,
        driver: &str,
    ) -> Vec<Command> {
        let mut out = Vec::new();
        self.fix_selection(doc);
        // Redo first: `consume_key` matches Ctrl+Z logically, so it would also eat Ctrl+Shift+Z.
        let (redo, undo, delete) = ui.input_mut(|i| {
            (
                i.consume_key(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z),
                i.consume_key(Modifiers::COMMAND, Key::Z),
                i.consume_key(Modifiers::NONE, Key::Delete),
            )
        });
        if redo {
            doc.redo();
        } else if undo {
            doc.undo();
        }
        self.fix_selection(doc);
        if delete {
            self.delete_selected(doc);
        }
        side_column_ui(ui, "editor-side", |ui| {
            self.side_ui(doc, ui, driver, &mut out);
        });
        egui::CentralPanel::default().show(ui, |ui| self.canvas_ui(doc, ui));
        question_ui(doc, ui, &mut out);
        out
    }

    fn side_ui(
        &mut self,
        doc: &mut EditorController,
        ui: &mut egui::Ui,
        driver: &str,
        out: &mut Vec<Command>,
    ) {
        ui.heading("Maze");
        let row_label = ui.label("file").id;
        ui.add(egui::TextEdit::singleline(&mut doc.path).desired_width(f32::INFINITY))
            .labelled_by(row_label);
        let notes = FieldNotes::new();
        ui.horizontal_wrapped(|ui| {
            if ui.button("New").clicked() {
                out.push(Command::Editor(EditorCommand::New {
                    size_m: self.new_size_m,
                    discard: false,
                }));
            }
            let size_label = ui.label("size").id;
            ui.add(
                bounded(
                    &mut self.new_size_m[0],
                    bounds::ARENA_SIDE_M,
                    "new maze width",
                    &notes,
                )
                .speed(0.05)
                .suffix(" m"),
            )
            .labelled_by(size_label);
            ui.label("×");
            ui.add(
                bounded(
                    &mut self.new_size_m[1],
                    bounds::ARENA_SIDE_M,
                    "new maze height",
                    &notes,
                )
                .speed(0.05)
                .suffix(" m"),
            )
            .labelled_by(size_label);
        });
        ui.horizontal_wrapped(|ui| {
            if ui.button("Open").clicked() {
                out.push(Command::Editor(EditorCommand::Open { discard: false }));
            }
            if ui.button("Save").clicked() {
                out.push(Command::Editor(EditorCommand::Save {
                    force: false,
                    overwrite: false,
                }));
            }
            if ui
                .add_enabled(doc.can_undo(), egui::Button::new("Undo"))
                .clicked()
            {
                doc.undo();
                self.fix_selection(doc);
            }
            if ui
                .add_enabled(doc.can_redo(), egui::Button::new("Redo"))
                .clicked()
            {
                doc.redo();
                self.fix_selection(doc);
            }
        });
        ui.horizontal_wrapped(|ui| {
            ui.selectable_value(&mut self.tool, Tool::Select, "Select / move");
            ui.selectable_value(&mut self.tool, Tool::AddObstacle, "Add obstacle");
            ui.checkbox(&mut self.snap, "snap");
        });
        if ui
            .add_enabled(
                matches!(self.selection, Some(Selection::Obstacle(_))),
                egui::Button::new("Delete obstacle"),
            )
            .clicked()
        {
            self.delete_selected(doc);
        }
        ui.separator();
        self.properties_ui(doc, ui, &notes);
        if let Some(n) = notes.take() {
            doc.note = Some(n);
        }
        if let Some(n) = doc.note.clone() {
            ui.add(
                egui::Label::new(
                    egui::RichText::new(format!("Note: {n}"))
                        .color(Color32::from_rgb(220, 170, 40)),
                )
                .wrap(),
            );
            if ui.small_button("ok").clicked() {
                doc.note = None;
            }
        }
        ui.separator();
        let problems = doc.problems();
        if problems.is_empty() {
            ui.colored_label(Color32::from_rgb(30, 140, 60), "Valid maze");
        } else {
            ui.colored_label(Color32::RED, format!("{} problem(s):", problems.len()));
            for p in &problems {
                ui.colored_label(Color32::RED, format!("• {p}"));
            }
        }
        ui.separator();
        ui.label("Try it:");
        ui.horizontal_wrapped(|ui| {
            if ui.button(format!("Drive {driver} here")).clicked() {
                out.push(Command::TryEditorMaze { baseline: true });
            }
            if ui.button("Drive selected controller here").clicked() {
                out.push(Command::TryEditorMaze { baseline: false });
            }
        });
        ui.horizontal_wrapped(|ui| {
            // Only a valid maze saved in a file, as it is there (never the name of a file
            // that failed to open, nor one the maze shown differs from).
            let file = doc
                .file()
                .filter(|_| problems.is_empty())
                .map(str::to_owned);
            let why_not = if problems.is_empty() {
                "save the maze to a file first"
            } else {
                "the maze breaks a rule: see above"
            };
            let hover = file
                .as_ref()
                .map_or_else(String::new, |f| format!("the maze saved in {f}"));
            let uses = [
                (
                    "Use for evolution",
                    EvolutionCommand::UseForEvolution as MazeUse,
                ),
                ("Add to robustness tests", EvolutionCommand::UseForTests),
            ];
            for (label, command) in uses {
                if ui
                    .add_enabled(file.is_some(), egui::Button::new(label))
                    .on_hover_text(&hover)
                    .on_disabled_hover_text(why_not)
                    .clicked()
                    && let Some(f) = &file
                {
                    out.push(Command::Evolution(command(f.clone())));
                }
            }
        });
        if let Some(e) = doc.error.clone() {
            ui.add(
                egui::Label::new(egui::RichText::new(format!("Error: {e}")).color(Color32::RED))
                    .wrap(),
            );
        }
        ui.label(
            egui::RichText::new(format!(
                "{}{}",
                doc.status,
                if doc.is_dirty() {
                    " (unsaved changes)"
                } else {
                    ""
                }
            ))
            .weak(),
        );
        ui.label(
            egui::RichText::new(
                "Drag to move; corner handles resize, the round handle rotates, the blue dot \
                 sets the heading. Right-drag pans, scroll zooms, double-click fits the maze \
                 again. Ctrl+Z / Ctrl+Shift+Z.",
            )
            .small()
            .weak(),
        );
    }

    fn properties_ui(&self, doc: &mut EditorController, ui: &mut egui::Ui, notes: &FieldNotes) {
        let before = doc.maze.clone();
        let mut m = doc.maze.clone();
        let name_label = ui.label("name").id;
        ui.add(egui::TextEdit::singleline(&mut m.name).desired_width(f32::INFINITY))
            .labelled_by(name_label);
        let description_label = ui.label("description").id;
        // Four lines at most; a long description scrolls.
        let four_lines = 4.0 * ui.text_style_height(&egui::TextStyle::Body) + 8.0;
        egui::ScrollArea::vertical()
            .id_salt("maze-description")
            .max_height(four_lines)
            .show(ui, |ui| {
                ui.add(
                    egui::TextEdit::multiline(&mut m.description)
                        .desired_rows(2)
                        .desired_width(f32::INFINITY),
                )
                .labelled_by(description_label);
            });
        egui::Grid::new("maze-props").num_columns(2).show(ui, |ui| {
            let row_label = ui.label("arena m").id;
            ui.horizontal(|ui| {
                ui.add(
                    bounded(
                        &mut m.arena.width_m,
                        bounds::ARENA_SIDE_M,
                        "arena width",
                        notes,
                    )
                    .speed(0.01),
                )
                .labelled_by(row_label);
                ui.add(
                    bounded(
                        &mut m.arena.height_m,
                        bounds::ARENA_SIDE_M,
                        "arena height",
                        notes,
                    )
                    .speed(0.01),
                )
                .labelled_by(row_label);
            });
            ui.end_row();
            let row_label = ui.label("time limit s").id;
            ui.add(bounded(
                &mut m.time_limit_secs,
                bounds::TIME_LIMIT_SECS,
                "time limit",
                notes,
            ))
            .labelled_by(row_label);
            ui.end_row();
            point_row(ui, "emitter m", &mut m.emitter.position_m);
            let row_label = ui.label("emitter range m").id;
            ui.add(
                bounded(
                    &mut m.emitter.range_m,
                    bounds::EMITTER_RANGE_M,
                    "emitter range",
                    notes,
                )
                .speed(0.005),
            )
            .labelled_by(row_label);
            ui.end_row();
            point_row(ui, "start m", &mut m.robot_start.position_m);
            let row_label = ui.label("heading °").id;
            ui.add(egui::DragValue::new(&mut m.robot_start.heading_deg).speed(1.0))
                .labelled_by(row_label);
            ui.end_row();
            if let Some(Selection::Obstacle(i)) = self.selection
                && let Some(o) = m.obstacles.get_mut(i)
            {
                ui.strong(format!("obstacle {i}"));
                ui.end_row();
                point_row(ui, "centre m", &mut o.center_m);
                let row_label = ui.label("size m").id;
                ui.horizontal(|ui| {
                    ui.add(
                        bounded(
                            &mut o.size_m[0],
                            bounds::OBSTACLE_SIDE_M,
                            "obstacle width",
                            notes,
                        )
                        .speed(0.005),
                    )
                    .labelled_by(row_label);
                    ui.add(
                        bounded(
                            &mut o.size_m[1],
                            bounds::OBSTACLE_SIDE_M,
                            "obstacle height",
                            notes,
                        )
                        .speed(0.005),
                    )
                    .labelled_by(row_label);
                });
                ui.end_row();
                let row_label = ui.label("rotation °").id;
                ui.add(egui::DragValue::new(&mut o.rotation_deg).speed(1.0))
                    .labelled_by(row_label);
                ui.end_row();
            }
        });
        if m != before {
            doc.checkpoint();
            doc.maze = m;
        }
    }
}

/// A grid row of a point's two coordinates in metres, dragged in 5 mm steps.
fn point_row(ui: &mut egui::Ui, label: &str, point_m: &mut [f64; 2]) {
    let row_label = ui.label(label).id;
    ui.horizontal(|ui| {
        for v in point_m.iter_mut() {
            ui.add(egui::DragValue::new(v).speed(0.005))
                .labelled_by(row_label);
        }
    });
    ui.end_row();
}

/// The dialog of a question the editor asks (unsaved changes, an invalid maze).
fn question_ui(doc: &EditorController, ui: &egui::Ui, out: &mut Vec<Command>) {
    let Some(q) = doc.question.clone() else {
        return;
    };
    egui::Window::new("Confirm")
        .collapsible(false)
        .resizable(false)
        .show(ui.ctx(), |ui| {
            ui.label(q.text());
            ui.horizontal(|ui| {
                let (verb, command) = q.go_ahead();
                if ui.button(verb).clicked() {
                    out.push(Command::Editor(command));
                }
                if ui.button("Cancel").clicked() {
                    out.push(Command::Editor(EditorCommand::Dismiss));
                }
            });
        });
}
