//! The episode behind the Gymnasium environments: one robot (`HomingSim`) or many stepped in Rust in one call with the GIL released (`VecHomingSim`), each step the simulation's own (`Episode::observe`, `Episode::act`), its reward the step's share of F1.

use std::sync::{Arc, Mutex, PoisonError};

use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use rf_homing::experiment::task::robot_model;
use rf_homing::model::maze::Maze;
use rf_homing::model::robot::{NoiseConfig, RobotModel};
use rf_homing::model::sim::{Episode, Observation, Pose2, WheelSpeeds};

use crate::maze::PyMaze;
use crate::vector::{Robot, Stepped, WHEELS, reset_rows, run_constant_all, step_all};
use crate::{bad, failed, refuse_nan_commands};

/// The maze and robot an episode borrows.
pub(crate) struct Owned {
    maze: Arc<Maze>,
    model: RobotModel,
}

self_cell::self_cell!(
    /// An episode with the maze and robot it borrows.
    pub(crate) struct EpisodeCell {
        owner: Owned,
        #[covariant]
        dependent: Episode,
    }
);

fn new_cell(maze: &Arc<Maze>, model: &RobotModel, seed: u64) -> EpisodeCell {
    EpisodeCell::new(
        Owned {
            maze: maze.clone(),
            model: model.clone(),
        },
        |o| Episode::new(&o.maze, &o.model, seed),
    )
}

/// The observation's size: 8 IR readings and the RF receiver.
const OBSERVATION_SIZE: usize = 9;

/// Observation as the network's inputs: 8 IR readings / 1023, then (S − 1) / 49.
fn inputs(o: &Observation) -> [f64; OBSERVATION_SIZE] {
    o.network_inputs()
}

impl Robot<f64, OBSERVATION_SIZE> for EpisodeCell {
    fn done(&self) -> bool {
        self.borrow_dependent().is_done()
    }

    fn observe(&mut self) -> [f64; OBSERVATION_SIZE] {
        self.with_dependent_mut(|_, ep| inputs(&ep.observe()))
    }

    /// A step's reward is its term of F1 over the time limit.
    fn step(&mut self, action: [f64; WHEELS]) -> Stepped<f64, OBSERVATION_SIZE> {
        self.with_dependent_mut(|owned, ep| {
            let limit = owned.model.geometry.wheel_speed_limit_rad_per_s;
            // A fraction of the motor limit: a network output o is 2·o − 1.
            let (_, _, term) = ep.act(WheelSpeeds {
                left_rad_per_s: action[0] * limit,
                right_rad_per_s: action[1] * limit,
            });
            let truncated = ep.is_done();
            let observation = inputs(&ep.observe());
            Stepped {
                observation,
                reward: term / owned.maze.time_limit_secs,
                truncated,
            }
        })
    }
}

fn model_of(noise: bool) -> RobotModel {
    robot_model(if noise {
        NoiseConfig::default()
    } else {
        NoiseConfig::off()
    })
}

fn maze_with_limit(maze: &PyMaze, time_limit_secs: Option<f64>) -> PyResult<Arc<Maze>> {
    let mut m = maze.maze().clone();
    if let Some(t) = time_limit_secs {
        if !(t.is_finite() && rf_homing::experiment::config::bounds::TIME_LIMIT_SECS.contains(&t)) {
            return Err(bad(format!(
                "time_limit_secs must be from 1 to 3600, got {t}"
            )));
        }
        Arc::make_mut(&mut m).time_limit_secs = t;
    }
    Ok(m)
}

/// What the homing sim's wheel commands are, for [`refuse_nan_commands`]'s message.
const COMMANDS_MEANING: &str = "they are fractions of the motor limit in [-1, 1]";

/// One robot in one maze, stepped from Python: the backend of `RfHoming-v0`.
#[pyclass(module = "rf_homing._core", name = "HomingSim")]
pub struct HomingSim {
    maze: Arc<Maze>,
    model: RobotModel,
    cell: Mutex<EpisodeCell>,
    path: Vec<Pose2>,
}

#[pymethods]
impl HomingSim {
    /// An episode in `maze` (a `Maze`), sensor and wheel noise on unless `noise=False`, its
    /// length the maze's time limit unless `time_limit_secs`.
    #[new]
    #[pyo3(signature = (maze, noise = true, time_limit_secs = None))]
    fn new(maze: &PyMaze, noise: bool, time_limit_secs: Option<f64>) -> PyResult<Self> {
        let maze = maze_with_limit(maze, time_limit_secs)?;
        let model = model_of(noise);
        let cell = new_cell(&maze, &model, 0);
        Ok(Self {
            maze,
            model,
            cell: Mutex::new(cell),
            path: Vec::new(),
        })
    }

    /// Starts a fresh episode whose noise comes from `seed`; gives the first observation.
    fn reset(&mut self, seed: u64) -> [f64; OBSERVATION_SIZE] {
        let mut cell = new_cell(&self.maze, &self.model, seed);
        let o = cell.observe();
        self.path = vec![cell.borrow_dependent().pose()];
        *self.cell.get_mut().unwrap_or_else(PoisonError::into_inner) = cell;
        o
    }

    /// One control step with the wheel commands as fractions of the motor limit (each in
    /// [−1, 1]; beyond it is clamped; NaN is refused): (next observation, reward,
    /// truncated). The reward is this step's term of F1 divided by the time limit, so an
    /// episode's rewards sum to its F1.
    fn step(&mut self, left: f64, right: f64) -> PyResult<([f64; OBSERVATION_SIZE], f64, bool)> {
        refuse_nan_commands(left, right, None, COMMANDS_MEANING)?;
        let cell = self.cell.get_mut().unwrap_or_else(PoisonError::into_inner);
        let s = cell.step([left, right]);
        self.path.push(cell.borrow_dependent().pose());
        Ok((s.observation, s.reward, s.truncated))
    }

    /// The episode so far: `f1` (F1 as the project scores it, exactly), `time_secs`,
    /// `steps`, `reached_at_secs`, `collisions`, `pose` (x m, y m, heading rad), `ir_raw`
    /// (the 8 readings, 0–1023), `rf_signal` (S, 1–50).
    fn info<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let cell = self.cell.get_mut().unwrap_or_else(PoisonError::into_inner);
        let o = cell.with_dependent_mut(|_, ep| ep.observe());
        let ep = cell.borrow_dependent();
        let d = PyDict::new(py);
        let pose = ep.pose();
        d.set_item("f1", ep.fitness_f1())?;
        d.set_item(
            "time_secs",
            ep.steps_taken() as f64 * self.model.control_step_secs,
        )?;
        d.set_item("steps", ep.steps_taken())?;
        d.set_item("reached_at_secs", ep.reached_at_secs())?;
        d.set_item("collisions", ep.collisions())?;
        d.set_item("pose", (pose.x_m, pose.y_m, pose.heading_rad))?;
        d.set_item("ir_raw", o.ir_raw.to_vec())?;
        d.set_item("rf_signal", o.rf_signal)?;
        Ok(d)
    }

    /// Control steps in the whole episode.
    #[getter]
    fn total_steps(&self) -> usize {
        self.cell
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .borrow_dependent()
            .total_steps()
    }

    /// The control period, seconds.
    #[getter]
    fn control_step_secs(&self) -> f64 {
        self.model.control_step_secs
    }

    /// The episode drawn: (height, width, RGB bytes), `width` pixels wide.
    #[pyo3(signature = (width = 400))]
    fn frame<'py>(&self, py: Python<'py>, width: u32) -> PyResult<(u32, u32, Bound<'py, PyBytes>)> {
        let pose = self
            .cell
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .borrow_dependent()
            .pose();
        let radius = self.model.geometry.body_radius_m;
        let f =
            rf_homing::output::render::episode_frame(&self.maze, pose, &self.path, width, radius)
                .map_err(failed)?;
        Ok((f.height, f.width, PyBytes::new(py, &f.rgb)))
    }
}

/// Many robots, each in its own episode, stepped in Rust in one call with the GIL released:
/// the backend of the vector environment. Arrays are passed as buffers (NumPy arrays of
/// float64, C order).
#[pyclass(module = "rf_homing._core", name = "VecHomingSim")]
pub struct VecHomingSim {
    mazes: Vec<Arc<Maze>>,
    model: RobotModel,
    cells: Vec<EpisodeCell>,
}

#[pymethods]
impl VecHomingSim {
    /// `n` episodes in `mazes` (one `Maze` for all, or a list of `n`), noise as `HomingSim`.
    #[new]
    #[pyo3(signature = (mazes, n, noise = true, time_limit_secs = None))]
    fn new(
        mazes: Vec<PyRef<'_, PyMaze>>,
        n: usize,
        noise: bool,
        time_limit_secs: Option<f64>,
    ) -> PyResult<Self> {
        if n == 0 || !(mazes.len() == 1 || mazes.len() == n) {
            return Err(bad(format!("give one maze or {n}, and n ≥ 1")));
        }
        let mazes: Vec<Arc<Maze>> = (0..n)
            .map(|k| maze_with_limit(&mazes[k % mazes.len()], time_limit_secs))
            .collect::<PyResult<_>>()?;
        let model = model_of(noise);
        let cells = mazes.iter().map(|m| new_cell(m, &model, 0)).collect();
        Ok(Self {
            mazes,
            model,
            cells,
        })
    }

    /// The number of robots.
    #[getter]
    fn num_envs(&self) -> usize {
        self.cells.len()
    }

    /// Restarts the episodes of robots `indices`, each with noise from its seed in `seeds`;
    /// writes their first observations into their rows of `observations` ([n, 9]).
    fn reset(
        &mut self,
        py: Python<'_>,
        indices: Vec<usize>,
        seeds: Vec<u64>,
        observations: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
        let n = self.cells.len();
        if indices.len() != seeds.len() || indices.iter().any(|&k| k >= n) {
            return Err(bad(format!(
                "reset needs as many seeds as indices, each below {n}"
            )));
        }
        reset_rows(py, observations, n, &indices, |j, k| {
            let mut cell = new_cell(&self.mazes[k], &self.model, seeds[j]);
            let o = cell.observe();
            self.cells[k] = cell;
            o
        })
    }

    /// One control step of every robot: `actions` [n, 2] (fractions of the motor limit) in;
    /// `observations` [n, 9], `rewards` [n] and `truncated` [n] (1.0 where the episode just
    /// reached its time limit) written. A robot whose episode has ended stays where it is
    /// (reward 0) until it is reset.
    fn step(
        &mut self,
        py: Python<'_>,
        actions: &Bound<'_, PyAny>,
        observations: &Bound<'_, PyAny>,
        rewards: &Bound<'_, PyAny>,
        truncated: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
        step_all(
            py,
            &mut self.cells,
            actions,
            |k, [left, right]: [f64; WHEELS]| {
                refuse_nan_commands(left, right, Some(k), COMMANDS_MEANING)
            },
            observations,
            rewards,
            truncated,
        )
    }

    /// Robot `k`'s F1 so far (exactly as the project scores its episode).
    fn f1(&self, k: usize) -> PyResult<f64> {
        self.cells
            .get(k)
            .map(|c| c.borrow_dependent().fitness_f1())
            .ok_or_else(|| bad(format!("no robot {k}")))
    }

    /// Runs `steps` control steps of every robot with all wheels at the same `action`, in
    /// Rust alone (for timing the per-call overhead away); gives the steps made.
    fn run_constant(&mut self, py: Python<'_>, steps: usize, left: f64, right: f64) -> usize {
        run_constant_all(py, &mut self.cells, steps, [left, right])
    }
}
