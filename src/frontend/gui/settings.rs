//! What the GUI remembers between launches: a plain serde struct (runtime handles sit beside it, in the app), with the live-refresh and line-smoothing settings.

use serde::{Deserialize, Serialize};

use super::canvas::CanvasView;
use super::controller::editor::EditorMemory;
use super::evaluate::EvaluateTarget;
use crate::experiment::config::ExperimentConfig;
use crate::model::sim::BaselineKind;

/// The replay-maze name that means "the maze open in the editor".
pub const EDITOR_MAZE: &str = "(editor)";

/// The replay-maze value that names a generated maze of the latest sample (by its stem).
pub const GENERATED_PREFIX: &str = "generated:";

/// The workbench's tabs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Tab {
    /// Live evolution.
    #[default]
    Evolution,
    /// Replay a controller.
    Replay,
    /// Author mazes.
    Editor,
    /// Evaluate controllers in chosen mazes.
    Evaluate,
}

/// Which of the evolution tab's lower views shows when there is room for only one.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum LowerView {
    /// Best F1, hypervolume and evaluations per generation.
    #[default]
    History,
    /// The front's controllers.
    Controllers,
    /// The robustness table.
    Robustness,
}

/// What the evolution tab's maze view shows for an experiment that keeps an archive.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum MazeView {
    /// The quality-diversity archive over the descriptor.
    #[default]
    Archive,
    /// The front's trajectories.
    Trajectories,
}

/// The replay's speed when none was chosen yet: simulated seconds per wall-clock second.
pub const DEFAULT_REPLAY_SPEED: f32 = 4.0;

/// The replay speeds offered, simulated seconds per wall-clock second.
pub const REPLAY_SPEED_RANGE: std::ops::RangeInclusive<f32> = 0.25..=32.0;

/// What the UI remembers between launches (a plain serde struct; runtime handles sit beside it).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    /// The experiment being edited.
    pub config: ExperimentConfig,
    /// The TOML file for Load/Save.
    pub config_path: String,
    /// The experiment's settings as last loaded or saved to a file (`None`: the paper's):
    /// what tells settings edited since apart.
    pub config_baseline: Option<ExperimentConfig>,
    /// A results folder or controller file to load.
    pub load_path: String,
    /// Where the next experiment evolved here is written (a new or empty folder, as headless
    /// mode's `--out`); empty: a temporary folder until *Save results* moves it here. Not
    /// remembered (a folder once used holds results: the next Start would be refused), and
    /// emptied once used.
    #[serde(skip)]
    pub results_path: String,
    /// The replay maze (bundled name or path).
    pub replay_maze: String,
    /// The replay's noise seed.
    pub replay_seed: u64,
    /// The tab shown.
    pub tab: Tab,
    /// The evolution view's pan and zoom.
    pub evolution_canvas: CanvasView,
    /// The replay view's pan and zoom.
    pub replay_canvas: CanvasView,
    /// The maze editor's maze with its file (both or neither: a file name alone would be
    /// saved blank).
    pub editor: Option<EditorMemory>,
    /// How often the live views redraw for new generations while evolving, per second. Input
    /// (hover, drag, clicks) always redraws at once; this only paces the data-driven frames,
    /// each of which costs the evaluations CPU time on a software rasteriser.
    pub live_refresh_hz: f32,
    /// Anti-aliased (feathered) edges.
    pub line_smoothing: LineSmoothing,
    /// The hand-written controller "Replay baseline" uses.
    pub baseline: BaselineKind,
    /// The settings panel is open (it can be collapsed to give the views the width).
    pub side_panel_open: bool,
    /// The replay's speed, kept when the maze or the driver changes.
    pub replay_speed: f32,
    /// The evolution tab's lower view when they do not all fit.
    pub lower_view: LowerView,
    /// What the evaluate tab drives: the front or the selected controller.
    pub eval_target: EvaluateTarget,
    /// The bundled mazes (and the editor's, as `EDITOR_MAZE`) the evaluate tab tests in.
    pub eval_mazes: Vec<String>,
    /// More mazes for the evaluate tab: files and folders, comma separated.
    pub eval_extra_mazes: String,
    /// Trials per controller and maze in the evaluate tab (a results folder loaded sets its
    /// own, as `rf-homing evaluate` defaults to it).
    pub eval_trials: usize,
    /// The evaluate tab's seed (likewise).
    pub eval_seed: u64,
    /// The evaluate tab's time limit for every maze, seconds; `None`: each maze's own (as
    /// `rf-homing evaluate` without `--time-limit`).
    pub eval_time_limit_secs: Option<f64>,
    /// Where the evaluate tab saves a report (a folder, as `rf-homing evaluate --out`).
    pub eval_save_path: String,
    /// The maze files used lately (opened or saved in the editor, chosen for evolution or the
    /// tests), the latest first: the maze lists offer them.
    pub recent_mazes: Vec<String>,
    /// What the evolution tab's maze view shows when the experiment keeps an archive.
    pub maze_view: MazeView,
    /// The folder the selected controller is exported to (C or ONNX).
    pub export_path: String,
}

/// How many maze files [`Settings::recent_mazes`] keeps.
pub const RECENT_MAZES: usize = 8;

/// The file a new maze is saved to at first.
pub const DEFAULT_EDITOR_PATH: &str = "mazes/my-maze.json";

/// The mazes the evaluate tab tests in at first: the arena and the paper's four test mazes.
pub const DEFAULT_EVAL_MAZES: [&str; 5] = ["arena", "o-maze", "t-maze", "8-maze", "s-maze"];

/// Whether shapes get egui's anti-aliasing feather: a one-pixel soft edge on every line and
/// shape, which on a software rasteriser costs about a quarter of each frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum LineSmoothing {
    /// On with a GPU, off when wgpu runs on the CPU (lavapipe).
    #[default]
    Auto,
    /// Always smooth.
    On,
    /// Never: hard edges, faster frames.
    Off,
}

impl LineSmoothing {
    /// Whether to feather, given whether the renderer is a software one.
    pub fn enabled(self, software_renderer: bool) -> bool {
        match self {
            Self::Auto => !software_renderer,
            Self::On => true,
            Self::Off => false,
        }
    }
}

/// The default of [`Settings::live_refresh_hz`]. On lavapipe a frame of the evolution tab
/// costs about 50 ms of CPU (the rasteriser's threads, the UI thread and the X server), and
/// egui draws a widget it has not seen before twice, so one update a second (about 1.2 frames)
/// leaves about 97 % of two cores to evolution (`BENCHMARKS.md`); on a GPU, raise it freely.
pub const DEFAULT_LIVE_REFRESH_HZ: f32 = 1.0;

/// The range offered for [`Settings::live_refresh_hz`].
pub const LIVE_REFRESH_HZ_RANGE: std::ops::RangeInclusive<f32> = 0.5..=60.0;

impl Settings {
    /// Puts a maze file first among the recent ones (a bundled name is never recent).
    pub fn remember_maze(&mut self, path: &str) {
        if crate::experiment::bundled::maze_json(path).is_some() {
            return;
        }
        self.recent_mazes.retain(|p| p != path);
        self.recent_mazes.insert(0, path.to_owned());
        self.recent_mazes.truncate(RECENT_MAZES);
    }

    /// The pause between data-driven frames while evolving.
    pub fn live_refresh_interval(&self) -> std::time::Duration {
        let hz = if self.live_refresh_hz.is_finite() {
            self.live_refresh_hz
                .clamp(*LIVE_REFRESH_HZ_RANGE.start(), *LIVE_REFRESH_HZ_RANGE.end())
        } else {
            DEFAULT_LIVE_REFRESH_HZ
        };
        std::time::Duration::from_secs_f32(1.0 / hz)
    }
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            config: ExperimentConfig::paper(),
            config_path: "assets/experiments/paper.toml".to_owned(),
            config_baseline: None,
            load_path: "results/paper".to_owned(),
            results_path: String::new(),
            replay_maze: "arena".to_owned(),
            replay_seed: 1,
            tab: Tab::Evolution,
            evolution_canvas: CanvasView::default(),
            replay_canvas: CanvasView::default(),
            editor: None,
            live_refresh_hz: DEFAULT_LIVE_REFRESH_HZ,
            line_smoothing: LineSmoothing::Auto,
            baseline: BaselineKind::Avoider,
            side_panel_open: true,
            replay_speed: DEFAULT_REPLAY_SPEED,
            lower_view: LowerView::History,
            eval_target: EvaluateTarget::Front,
            eval_mazes: DEFAULT_EVAL_MAZES.map(str::to_owned).to_vec(),
            eval_extra_mazes: String::new(),
            eval_trials: crate::session::evaluate::DEFAULT_TRIALS,
            eval_seed: crate::session::evaluate::DEFAULT_SEED,
            eval_time_limit_secs: None,
            eval_save_path: "results/evaluation".to_owned(),
            recent_mazes: Vec::new(),
            maze_view: MazeView::Archive,
            export_path: "exported".to_owned(),
        }
    }
}
