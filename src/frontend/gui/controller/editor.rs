//! The maze editor's controller: the maze being edited with its file, its undo and redo, its validation, and the file work the editor's commands ask for (new, open, save) — no egui in it, so it is tested without a window.

use std::cell::RefCell;
use std::path::Path;

use crate::frontend::gui::command::EditorCommand;
use crate::model::maze::{
    Arena, Emitter, Maze, PAPER_EMITTER_RANGE_M, PAPER_TIME_LIMIT_SECS, PAPER_WALL_HEIGHT_M,
    StartPose,
};

/// Saved lengths are rounded to this many decimals of a metre (a micrometre), angles to as
/// many of a degree: far below anything the simulation resolves, and the file reads `0.7`, not
/// `0.7000000000000001`.
pub const SAVED_DECIMALS: i32 = 6;

/// What the editor asks the user before it goes on.
#[derive(Clone, Debug, PartialEq)]
pub enum EditorQuestion {
    /// A new maze of this size would lose the unsaved changes.
    DiscardForNew([f64; 2]),
    /// Opening a file would lose the unsaved changes.
    DiscardForOpen,
    /// The maze breaks a rule: save it anyway?
    SaveInvalid,
    /// The file named holds something the editor did not open or save: replace it?
    Overwrite {
        /// What the file holds and whose it is, in words.
        question: String,
        /// The maze breaks a rule and the user said to save it anyway.
        force: bool,
    },
}

impl EditorQuestion {
    /// What the dialog says.
    pub fn text(&self) -> &str {
        match self {
            Self::DiscardForNew(_) | Self::DiscardForOpen => {
                "The maze has unsaved changes. Discard them?"
            }
            Self::SaveInvalid => "The maze is not valid. Save it anyway?",
            Self::Overwrite { question, .. } => question,
        }
    }

    /// The label of the button that goes ahead, and the command it sends.
    pub fn go_ahead(&self) -> (&'static str, EditorCommand) {
        match self {
            Self::DiscardForNew(size_m) => (
                "Discard",
                EditorCommand::New {
                    size_m: *size_m,
                    discard: true,
                },
            ),
            Self::DiscardForOpen => ("Discard", EditorCommand::Open { discard: true }),
            Self::SaveInvalid => (
                "Save anyway",
                EditorCommand::Save {
                    force: true,
                    overwrite: false,
                },
            ),
            Self::Overwrite { force, .. } => (
                "Overwrite",
                EditorCommand::Save {
                    force: *force,
                    overwrite: true,
                },
            ),
        }
    }
}

/// Where the maze being edited came from.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
struct Origin {
    /// The file it was opened from or last saved to (`None`: a new maze).
    path: Option<String>,
    /// What that file held then, as text: a file that holds anything else was changed
    /// elsewhere, and is not overwritten unasked.
    #[serde(default)]
    text: Option<String>,
    /// Its name then.
    name: String,
    /// Its description then.
    description: String,
}

impl Origin {
    fn of(path: Option<String>, maze: &Maze) -> Self {
        let text = path.as_ref().and_then(|p| std::fs::read_to_string(p).ok());
        Self {
            path,
            text,
            name: maze.name.clone(),
            description: maze.description.clone(),
        }
    }
}

/// What the editor remembers between launches: the maze with its file (never the file
/// without its maze, which Save would then write blank), what the file held, and what was
/// last opened or saved (the unsaved changes are the difference).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EditorMemory {
    /// The maze being edited.
    maze: Maze,
    /// The file named in the editor.
    path: String,
    /// The maze as last opened or saved.
    saved: Maze,
    /// Where that came from.
    origin: Origin,
}

/// The editor's document: the maze, its file, what it was when last opened or saved, undo
/// and redo, and what the last command came to.
pub struct EditorController {
    /// The maze being edited.
    pub maze: Maze,
    /// Its file.
    pub path: String,
    /// The last error (a bad file, a failed save, a maze that cannot be driven in).
    pub error: Option<String>,
    /// A field changed what was typed into it.
    pub note: Option<String>,
    /// Status line.
    pub status: String,
    /// What the editor asks before it goes on, if anything.
    pub question: Option<EditorQuestion>,
    /// How many mazes were started or opened so far (the panel forgets its selection when
    /// another maze comes in).
    pub loads: u64,
    /// The maze as last opened, saved or started: what "unsaved changes" compares against.
    saved: Maze,
    /// Where that came from: the file (none for a new maze), and the maze's name and
    /// description then (a maze saved under another name takes that name unless it was
    /// renamed meanwhile).
    origin: Origin,
    undo: Vec<Maze>,
    redo: Vec<Maze>,
    /// The maze as last validated and what was found (the reachability check walks a grid, so
    /// it runs when the maze changes, not every frame).
    validation: RefCell<Option<(Maze, Vec<String>)>>,
}

/// Rounds every length and angle of a maze to [`SAVED_DECIMALS`] decimals.
pub fn tidy(maze: &mut Maze) {
    let k = 10f64.powi(SAVED_DECIMALS);
    let r = |v: &mut f64| {
        if v.is_finite() {
            *v = (*v * k).round() / k;
        }
    };
    r(&mut maze.arena.width_m);
    r(&mut maze.arena.height_m);
    r(&mut maze.arena.wall_height_m);
    for o in &mut maze.obstacles {
        o.center_m.iter_mut().for_each(r);
        o.size_m.iter_mut().for_each(r);
        r(&mut o.rotation_deg);
    }
    maze.emitter.position_m.iter_mut().for_each(r);
    r(&mut maze.emitter.range_m);
    maze.robot_start.position_m.iter_mut().for_each(r);
    r(&mut maze.robot_start.heading_deg);
    r(&mut maze.time_limit_secs);
}

/// A blank maze of the given size: the emitter near the top-left corner, the robot near the
/// bottom-right one, heading up.
pub fn blank_maze(width_m: f64, height_m: f64) -> Maze {
    Maze {
        name: "my-maze".to_owned(),
        description: "Authored in the rf-homing maze editor.".to_owned(),
        arena: Arena {
            width_m,
            height_m,
            wall_height_m: PAPER_WALL_HEIGHT_M,
        },
        obstacles: Vec::new(),
        walls: Vec::new(),
        emitter: Emitter {
            position_m: [width_m * 0.15, height_m * 0.85],
            range_m: PAPER_EMITTER_RANGE_M,
        },
        robot_start: StartPose {
            position_m: [width_m * 0.85, height_m * 0.15],
            heading_deg: 90.0,
        },
        time_limit_secs: PAPER_TIME_LIMIT_SECS,
        shortest_way_m: None,
        frame_origin_m: None,
    }
}

impl EditorController {
    /// An editor with a blank 1 m arena, to be saved at `path`.
    pub fn new(path: String) -> Self {
        let maze = blank_maze(1.0, 1.0);
        Self {
            saved: maze.clone(),
            origin: Origin::of(None, &maze),
            maze,
            path,
            error: None,
            note: None,
            status: String::new(),
            question: None,
            loads: 0,
            undo: Vec::new(),
            redo: Vec::new(),
            validation: RefCell::new(None),
        }
    }

    /// The editor as it was when the window last closed (`memory`), or a blank maze to be
    /// saved at `default_path`. A file changed elsewhere meanwhile is no longer the one the
    /// editor opened: Save asks before writing over it.
    pub fn restore(memory: Option<EditorMemory>, default_path: &str) -> Self {
        let Some(m) = memory else {
            return Self::new(default_path.to_owned());
        };
        let mut editor = Self::new(m.path);
        editor.maze = m.maze;
        editor.saved = m.saved;
        editor.origin = m.origin;
        if let Some(p) = editor.origin.path.clone()
            && std::fs::read_to_string(&p).ok() != editor.origin.text
        {
            editor.origin.path = None;
            editor.origin.text = None;
            editor.status = format!("{p} was changed since the editor last opened or saved it.");
        }
        editor
    }

    /// What the editor remembers between launches.
    pub fn memory(&self) -> EditorMemory {
        EditorMemory {
            maze: self.maze.clone(),
            path: self.path.clone(),
            saved: self.saved.clone(),
            origin: self.origin.clone(),
        }
    }

    /// The file the maze shown is saved in: the one it was opened from or last saved to,
    /// while it has no unsaved changes; `None` for a new maze or one with changes.
    pub fn file(&self) -> Option<&str> {
        self.origin.path.as_deref().filter(|_| !self.is_dirty())
    }

    /// The name the editor's maze goes by in the replay and the evaluate tables (and the
    /// reports saved from them): its file's stem while it is saved there, as `rf-homing
    /// evaluate --mazes FILE` names it, else its own name, made safe as a file name.
    pub fn stem(&self) -> String {
        if let Some(stem) = self
            .file()
            .and_then(|f| Path::new(f).file_stem())
            .and_then(|s| s.to_str())
        {
            return stem.to_owned();
        }
        let safe: String = self
            .maze
            .name
            .trim()
            .chars()
            .map(|c| {
                if c.is_alphanumeric() || "-_.".contains(c) {
                    c
                } else {
                    '-'
                }
            })
            .collect();
        if safe.trim_matches(['-', '.']).is_empty() {
            "editor-maze".to_owned()
        } else {
            safe
        }
    }

    /// Runs one of the editor's commands.
    pub fn handle(&mut self, command: EditorCommand) {
        match command {
            EditorCommand::New { size_m, discard } => {
                if self.is_dirty() && !discard {
                    self.question = Some(EditorQuestion::DiscardForNew(size_m));
                } else {
                    self.question = None;
                    self.new_maze(size_m);
                }
            }
            EditorCommand::Open { discard } => {
                if self.is_dirty() && !discard {
                    self.question = Some(EditorQuestion::DiscardForOpen);
                } else {
                    self.question = None;
                    self.open();
                }
            }
            EditorCommand::Save { force, overwrite } => {
                self.question = None;
                self.save(force, overwrite);
            }
            EditorCommand::Dismiss => self.question = None,
        }
    }

    /// Whether the maze differs from the one last opened, saved or started (undoing back to
    /// it leaves nothing unsaved).
    pub fn is_dirty(&self) -> bool {
        self.maze != self.saved
    }

    /// Whether there is an edit to undo.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Whether there is an undone edit to redo.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Records the state before an edit.
    pub fn checkpoint(&mut self) {
        self.undo.push(self.maze.clone());
        self.redo.clear();
    }

    /// Undoes the last edit.
    pub fn undo(&mut self) {
        if let Some(prev) = self.undo.pop() {
            self.redo.push(std::mem::replace(&mut self.maze, prev));
        }
    }

    /// Redoes the last undone edit.
    pub fn redo(&mut self) {
        if let Some(next) = self.redo.pop() {
            self.undo.push(std::mem::replace(&mut self.maze, next));
        }
    }

    /// Every rule the maze breaks (`check-maze`'s rules), validated again only after a change.
    pub fn problems(&self) -> Vec<String> {
        let mut cache = self.validation.borrow_mut();
        match &*cache {
            Some((m, p)) if *m == self.maze => p.clone(),
            _ => {
                let p = self.maze.problems();
                *cache = Some((self.maze.clone(), p.clone()));
                p
            }
        }
    }

    /// The maze if it is valid, else the problems.
    ///
    /// # Errors
    /// The validation problems, in words.
    pub fn valid_maze(&self) -> Result<Maze, String> {
        let p = self.problems();
        if p.is_empty() {
            Ok(self.maze.clone())
        } else {
            Err(format!("the editor's maze is not valid: {}", p.join("; ")))
        }
    }

    /// Starts a new blank maze.
    fn new_maze(&mut self, size_m: [f64; 2]) {
        self.maze = blank_maze(size_m[0], size_m[1]);
        self.saved = self.maze.clone();
        self.origin = Origin::of(None, &self.maze);
        self.undo.clear();
        self.redo.clear();
        self.loads += 1;
        self.status = "New maze.".to_owned();
    }

    /// Opens `path`; a bad file leaves the open maze as it was and says why.
    fn open(&mut self) {
        match Maze::load(Path::new(&self.path)) {
            Ok(m) => {
                self.saved = m.clone();
                self.origin = Origin::of(Some(self.path.clone()), &m);
                self.maze = m;
                self.undo.clear();
                self.redo.clear();
                self.loads += 1;
                self.error = None;
                self.status = format!("Opened {}", self.path);
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// Saved under another file than it came from with its name unchanged, the maze takes
    /// the file's stem as its name, and a maze opened from a file notes where it came from in
    /// place of a description left unchanged; returns what changed, in words.
    fn rename_for_new_file(&mut self) -> Option<String> {
        let path = Path::new(&self.path);
        let stem = path.file_stem()?.to_str()?.to_owned();
        if self.origin.path.as_deref() == Some(self.path.as_str())
            || self.maze.name != self.origin.name
            || stem == self.maze.name
        {
            return None;
        }
        let old = std::mem::replace(&mut self.maze.name, stem.clone());
        let mut what = format!("named '{stem}' after its file");
        if self.origin.path.is_some() && self.maze.description == self.origin.description {
            self.maze.description = format!("Edited in the rf-homing maze editor from '{old}'.");
            what.push_str(", its description says where it came from");
        }
        Some(what)
    }

    /// What the file at `path` holds, when it is not what the editor opened or saved there:
    /// the question to ask before writing over it.
    fn overwrite_question(&self, force: bool) -> Option<EditorQuestion> {
        let path = Path::new(&self.path);
        let text = match std::fs::read_to_string(path) {
            Ok(text) => text,
            // Nothing there (or not a file the editor could read back): nothing to lose.
            Err(_) if !path.exists() => return None,
            Err(_) => String::new(),
        };
        if crate::frontend::gui::files::is_bundled(path) {
            return Some(EditorQuestion::Overwrite {
                question: format!(
                    "'{}' is one of the workbench's bundled mazes. Type another file name to \
                     keep your maze beside it, or overwrite it?",
                    self.path
                ),
                force,
            });
        }
        if self.origin.path.as_deref() == Some(self.path.as_str())
            && self.origin.text.as_deref() == Some(text.as_str())
        {
            return None;
        }
        let holds = serde_json::from_str::<serde_json::Value>(&text)
            .ok()
            .and_then(|v| v.get("name").and_then(|n| n.as_str()).map(str::to_owned))
            .map_or_else(
                || "a file that is not a maze".to_owned(),
                |name| format!("the maze '{name}'"),
            );
        let whose = if self.origin.path.as_deref() == Some(self.path.as_str()) {
            "changed since the editor opened or saved it"
        } else {
            "which the editor did not open"
        };
        Some(EditorQuestion::Overwrite {
            question: format!(
                "'{}' already holds {holds}, {whose}. Overwrite it with the maze shown?",
                self.path
            ),
            force,
        })
    }

    /// Saves to `path` (lengths rounded to [`SAVED_DECIMALS`]); an invalid maze needs `force`,
    /// a file holding what the editor did not put there `overwrite` (without them it asks).
    fn save(&mut self, force: bool, overwrite: bool) -> bool {
        if !force && !self.problems().is_empty() {
            self.question = Some(EditorQuestion::SaveInvalid);
            return false;
        }
        if !overwrite && let Some(q) = self.overwrite_question(force) {
            self.question = Some(q);
            return false;
        }
        let before = self.maze.clone();
        let renamed = self.rename_for_new_file();
        tidy(&mut self.maze);
        match crate::output::files::save_maze(Path::new(&self.path), &self.maze) {
            Ok(()) => {
                if self.maze != before {
                    // Renaming and rounding are edits like others: undoable.
                    self.undo.push(before);
                    self.redo.clear();
                }
                self.saved = self.maze.clone();
                self.origin = Origin::of(Some(self.path.clone()), &self.maze);
                self.error = None;
                self.status = match renamed {
                    Some(what) => format!("Saved {} ({what})", self.path),
                    None => format!("Saved {}", self.path),
                };
                true
            }
            Err(e) => {
                self.maze = before;
                self.error = Some(e.to_string());
                false
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::expect_used)] // a panic is how a test reports failure

    use super::*;

    fn temp_dir(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!(
            "rf-homing-editor-controller-{name}-{}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("a temporary folder");
        dir
    }

    #[test]
    fn new_and_open_ask_before_losing_unsaved_changes_and_save_asks_for_an_invalid_maze() {
        let dir = temp_dir("ask");
        let file = dir.join("a.json");
        let mut editor = EditorController::new(file.display().to_string());
        editor.checkpoint();
        editor.maze.arena.width_m = 1.5;
        assert!(editor.is_dirty());
        editor.handle(EditorCommand::New {
            size_m: [2.0, 2.0],
            discard: false,
        });
        assert_eq!(
            editor.question,
            Some(EditorQuestion::DiscardForNew([2.0, 2.0]))
        );
        assert_eq!(editor.maze.arena.width_m, 1.5, "nothing lost yet");
        editor.handle(EditorCommand::Dismiss);
        assert_eq!(editor.question, None);
        editor.handle(EditorCommand::Open { discard: false });
        assert_eq!(editor.question, Some(EditorQuestion::DiscardForOpen));
        // Saved, then undone back to the saved maze: nothing unsaved.
        editor.handle(EditorCommand::Save {
            force: false,
            overwrite: false,
        });
        assert!(file.is_file(), "{:?}", editor.error);
        assert!(!editor.is_dirty());
        // An invalid maze: the editor asks, and writes only when told to.
        editor.checkpoint();
        editor.maze.robot_start.position_m = [5.0, 5.0];
        editor.handle(EditorCommand::Save {
            force: false,
            overwrite: false,
        });
        assert_eq!(editor.question, Some(EditorQuestion::SaveInvalid));
        let on_disk = Maze::load(&file).expect("the valid maze is still there");
        assert_eq!(on_disk.arena.width_m, 1.5);
        editor.undo();
        assert!(!editor.is_dirty(), "undo back to the saved maze");
        editor.handle(EditorCommand::New {
            size_m: [2.0, 1.0],
            discard: false,
        });
        assert_eq!(
            editor.maze.arena.width_m, 2.0,
            "nothing to lose: done at once"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
