//! Kheperax's maze task stepped from Python: one robot (`KheperaxSim`, the backend of `Kheperax-v0`) or many in one call with the GIL released (`VecKheperaxSim`), each step the library's `Stepper`, each episode's fitness summed as Kheperax sums it; and Kheperax's policy (`KheperaxPolicy`) to drive them.

use std::sync::Arc;

use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use rf_homing::experiment::config::task_bounds::KHEPERAX_EPISODE_STEPS;
use rf_homing::experiment::task::{kheperax_final_position, kheperax_pose_m};
use rf_homing::model::kheperax::numerics::xla_sum;
use rf_homing::model::kheperax::policy::NUM_INPUTS;
use rf_homing::model::kheperax::world::{
    BUMPER_OFF, BUMPER_ON, LASER_OUT_OF_RANGE, LASER_RANGE, ROBOT_RADIUS,
};
use rf_homing::model::kheperax::{
    Contact, DEFAULT_EPISODE_STEPS, KheperaxWorld, MAX_WHEEL_STEP, Mlp, NUM_HIDDEN, NUM_PARAMS,
    Pose32, Stepper,
};
use rf_homing::model::maze::Maze;
use rf_homing::model::sim::Pose2;

use crate::maze::PyMaze;
use crate::vector::{Robot, Stepped, WHEELS, reset_rows, run_constant_all, step_all};
use crate::{bad, failed, refuse_nan_commands};

/// Every contact, the default first.
const CONTACTS: [Contact; 2] = [Contact::Sliding, Contact::KheperaxExact];

/// A contact's name in the experiment config (`sliding`, `kheperax-exact`).
fn contact_name(c: Contact) -> String {
    serde_json::to_value(c)
        .ok()
        .and_then(|v| v.as_str().map(str::to_owned))
        .unwrap_or_default()
}

/// A contact from its config name, `None` the project's default.
fn contact_from(name: Option<&str>) -> PyResult<Contact> {
    let Some(name) = name else {
        return Ok(Contact::default());
    };
    serde_json::from_value(serde_json::Value::String(name.to_owned())).map_err(|_| {
        let names: Vec<String> = CONTACTS
            .iter()
            .map(|&c| format!("'{}'", contact_name(c)))
            .collect();
        bad(format!(
            "contact must be {}, got '{name}'",
            names.join(" or ")
        ))
    })
}

/// An episode length, `None` Kheperax's example's.
fn steps_from(steps: Option<i64>) -> PyResult<usize> {
    let Some(steps) = steps else {
        return Ok(DEFAULT_EPISODE_STEPS);
    };
    usize::try_from(steps)
        .ok()
        .filter(|s| KHEPERAX_EPISODE_STEPS.contains(s))
        .ok_or_else(|| {
            bad(format!(
                "episode_steps must be from {} to {}, got {steps}",
                KHEPERAX_EPISODE_STEPS.start(),
                KHEPERAX_EPISODE_STEPS.end()
            ))
        })
}

/// A wheel command pair as the policy's float32 actions; NaN refused (Kheperax would carry it
/// into the pose), anything else as Kheperax takes it (clipped to [−1, 1] by the step).
fn action_of(left: f64, right: f64, robot: Option<usize>) -> PyResult<[f32; WHEELS]> {
    refuse_nan_commands(left, right, robot, "Kheperax's actions lie in [-1, 1]")?;
    Ok([left as f32, right as f32])
}

/// The maze and the world of Kheperax's robot in it.
#[derive(Clone)]
struct Place {
    maze: Arc<Maze>,
    world: Arc<KheperaxWorld>,
}

impl Place {
    fn of(maze: &PyMaze) -> Self {
        let maze = maze.maze().clone();
        let world = Arc::new(KheperaxWorld::from_maze(&maze));
        Self { maze, world }
    }
}

/// One episode as the environments step it: the library's `Stepper`, its length, the rewards
/// so far (the fitness is their sum in Kheperax's order), the pose the last step began at (the
/// descriptor) and, for a picture, the path.
struct Run {
    place: Place,
    contact: Contact,
    steps: usize,
    stepper: Stepper,
    rewards: Vec<f32>,
    before_last: Option<Pose32>,
    blocked: bool,
    path: Option<Vec<Pose2>>,
}

impl Run {
    fn new(place: Place, contact: Contact, steps: usize, keep_path: bool) -> Self {
        let stepper = Stepper::new(place.world.clone(), contact);
        let path = keep_path.then(|| vec![kheperax_pose_m(&place.world, &stepper.pose())]);
        Self {
            stepper,
            contact,
            steps,
            rewards: Vec::with_capacity(steps),
            before_last: None,
            blocked: false,
            path,
            place,
        }
    }

    fn restart(&mut self) {
        *self = Self::new(
            self.place.clone(),
            self.contact,
            self.steps,
            self.path.is_some(),
        );
    }

    /// The episode's fitness, once it has ended.
    fn fitness(&self) -> Option<f32> {
        self.done().then(|| xla_sum(&self.rewards))
    }

    /// The episode's descriptor, once it has ended.
    fn descriptor(&self) -> Option<[f64; 2]> {
        let arena = [
            self.place.maze.arena.width_m,
            self.place.maze.arena.height_m,
        ];
        self.before_last
            .map(|p| kheperax_final_position(&self.place.world, arena, &p))
    }
}

impl Robot<f32, NUM_INPUTS> for Run {
    fn done(&self) -> bool {
        self.stepper.steps() >= self.steps
    }

    fn observe(&mut self) -> [f32; NUM_INPUTS] {
        self.stepper.observation()
    }

    fn step(&mut self, action: [f32; WHEELS]) -> Stepped<f32, NUM_INPUTS> {
        let before = self.stepper.pose();
        let s = self.stepper.step(action);
        self.rewards.push(s.reward);
        self.blocked = s.blocked;
        let truncated = self.done();
        if truncated {
            self.before_last = Some(before);
        }
        if let Some(path) = &mut self.path {
            path.push(kheperax_pose_m(&self.place.world, &self.stepper.pose()));
        }
        Stepped {
            observation: self.stepper.observation(),
            reward: s.reward,
            truncated,
        }
    }
}

/// One Kheperax robot in one maze, stepped from Python: the backend of `Kheperax-v0`.
#[pyclass(module = "rf_homing._core", name = "KheperaxSim")]
pub struct KheperaxSim {
    run: Run,
}

#[pymethods]
impl KheperaxSim {
    /// An episode of Kheperax's robot in `maze` (a `Maze`; Kheperax's are `kheperax-standard`,
    /// ...), meeting walls by `contact` (`"sliding"`, the project's default, or
    /// `"kheperax-exact"`, Kheperax's own rule), `episode_steps` steps long (default 250, as
    /// Kheperax's MAP-Elites example).
    #[new]
    #[pyo3(signature = (maze, contact = None, episode_steps = None))]
    fn new(maze: &PyMaze, contact: Option<&str>, episode_steps: Option<i64>) -> PyResult<Self> {
        let run = Run::new(
            Place::of(maze),
            contact_from(contact)?,
            steps_from(episode_steps)?,
            true,
        );
        Ok(Self { run })
    }

    /// Starts the episode again at the maze's start (the task is deterministic: every episode
    /// of the same actions is the same); gives the first observation.
    fn reset(&mut self) -> [f32; NUM_INPUTS] {
        self.run.restart();
        self.run.observe()
    }

    /// One step with the wheel commands `left`, `right` (rounded to float32, clipped to
    /// [−1, 1] as Kheperax clips them; NaN refused): (next observation, reward, truncated).
    /// The reward is Kheperax's, minus the squared wheel moves, in float32.
    fn step(&mut self, left: f64, right: f64) -> PyResult<([f32; NUM_INPUTS], f32, bool)> {
        if self.run.done() {
            return Err(failed("the episode has ended: call reset()"));
        }
        let s = self.run.step(action_of(left, right, None)?);
        Ok((s.observation, s.reward, s.truncated))
    }

    /// The episode so far: `steps`, `pose` (x m, y m, heading rad, in the maze's frame),
    /// `kheperax_pose` (x, y, angle in Kheperax's own frame, its float32 values), `blocked`
    /// (the last step's move met a wall), `first_contact_step`; once it has ended also
    /// `fitness` (Kheperax's, its rewards summed in its order, exactly) and `descriptor`
    /// (the final position as the QD archive takes it: the pose before the last step, a
    /// fraction of the maze's size).
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let r = &self.run;
        let p = r.stepper.pose();
        let m = kheperax_pose_m(&r.place.world, &p);
        let d = PyDict::new(py);
        d.set_item("steps", r.stepper.steps())?;
        d.set_item("pose", (m.x_m, m.y_m, m.heading_rad))?;
        d.set_item("kheperax_pose", (p.x, p.y, p.angle))?;
        d.set_item("blocked", r.blocked)?;
        d.set_item("first_contact_step", r.stepper.first_contact_step())?;
        if let (Some(f), Some(desc)) = (r.fitness(), r.descriptor()) {
            d.set_item("fitness", f)?;
            d.set_item("descriptor", desc.to_vec())?;
        }
        Ok(d)
    }

    /// Steps in the whole episode.
    #[getter]
    fn episode_steps(&self) -> usize {
        self.run.steps
    }

    /// How the robot meets walls (`sliding` or `kheperax-exact`).
    #[getter]
    fn contact(&self) -> String {
        contact_name(self.run.contact)
    }

    /// What a laser reads when it hits nothing within its range, in this world.
    #[getter]
    fn out_of_range(&self) -> f32 {
        self.run.place.world.out_of_range
    }

    /// The episode drawn: (height, width, RGB bytes), `width` pixels wide.
    #[pyo3(signature = (width = 400))]
    fn frame<'py>(&self, py: Python<'py>, width: u32) -> PyResult<(u32, u32, Bound<'py, PyBytes>)> {
        let r = &self.run;
        let pose = kheperax_pose_m(&r.place.world, &r.stepper.pose());
        let path = r.path.as_deref().unwrap_or_default();
        let f = rf_homing::output::render::episode_frame(
            &r.place.maze,
            pose,
            path,
            width,
            f64::from(ROBOT_RADIUS),
        )
        .map_err(failed)?;
        Ok((f.height, f.width, PyBytes::new(py, &f.rgb)))
    }

    /// An episode's fitness from its rewards (float32), summed in Kheperax's order (XLA's
    /// blocked sum): what `info()["fitness"]` gives for the episode's rewards.
    #[staticmethod]
    fn sum_rewards(rewards: Vec<f32>) -> f32 {
        xla_sum(&rewards)
    }

    /// A laser's reach from the robot's centre (maze units; float32 0.2).
    #[classattr]
    const LASER_RANGE: f32 = LASER_RANGE;
    /// What a laser reads with nothing within reach (every Kheperax example's −1).
    #[classattr]
    const LASER_OUT_OF_RANGE: f32 = LASER_OUT_OF_RANGE;
    /// A bumper that touches a wall.
    #[classattr]
    const BUMPER_ON: f32 = BUMPER_ON;
    /// A bumper that touches none.
    #[classattr]
    const BUMPER_OFF: f32 = BUMPER_OFF;
    /// The robot's radius (maze units).
    #[classattr]
    const ROBOT_RADIUS: f32 = ROBOT_RADIUS;
    /// The farthest a wheel moves in one step (an action of ±1).
    #[classattr]
    const MAX_WHEEL_STEP: f32 = MAX_WHEEL_STEP;
    /// Kheperax's MAP-Elites example's episode length.
    #[classattr]
    const DEFAULT_EPISODE_STEPS: usize = DEFAULT_EPISODE_STEPS;
    /// The observation's size: three lasers, two bumpers.
    #[classattr]
    const OBSERVATION_SIZE: usize = NUM_INPUTS;

    /// The project's default contact.
    #[classattr]
    #[allow(non_snake_case)]
    fn DEFAULT_CONTACT() -> String {
        contact_name(Contact::default())
    }

    /// Every contact's name.
    #[classattr]
    #[allow(non_snake_case)]
    fn CONTACTS() -> Vec<String> {
        CONTACTS.iter().map(|&c| contact_name(c)).collect()
    }
}

/// Many Kheperax robots, each in its own episode, stepped in Rust in one call with the GIL
/// released: the backend of the vector environment. Observations and actions are float32
/// buffers, rewards and the truncation flags float64 (NumPy arrays, C order).
#[pyclass(module = "rf_homing._core", name = "VecKheperaxSim")]
pub struct VecKheperaxSim {
    runs: Vec<Run>,
}

impl VecKheperaxSim {
    fn robot(&self, k: usize) -> PyResult<&Run> {
        self.runs
            .get(k)
            .ok_or_else(|| bad(format!("no robot {k} (there are {})", self.runs.len())))
    }
}

#[pymethods]
impl VecKheperaxSim {
    /// `n` episodes in `mazes` (one `Maze` for all, or a list of `n`), `contact` and
    /// `episode_steps` as `KheperaxSim`'s.
    #[new]
    #[pyo3(signature = (mazes, n, contact = None, episode_steps = None))]
    fn new(
        mazes: Vec<PyRef<'_, PyMaze>>,
        n: usize,
        contact: Option<&str>,
        episode_steps: Option<i64>,
    ) -> PyResult<Self> {
        if n == 0 || !(mazes.len() == 1 || mazes.len() == n) {
            return Err(bad(format!(
                "give one maze or {n}, and n ≥ 1 (got {} mazes)",
                mazes.len()
            )));
        }
        let (contact, steps) = (contact_from(contact)?, steps_from(episode_steps)?);
        let places: Vec<Place> = mazes.iter().map(|m| Place::of(m)).collect();
        let runs = (0..n)
            .map(|k| Run::new(places[k % places.len()].clone(), contact, steps, false))
            .collect();
        Ok(Self { runs })
    }

    /// The number of robots.
    #[getter]
    fn num_envs(&self) -> usize {
        self.runs.len()
    }

    /// Restarts the episodes of robots `indices`; writes their first observations into their
    /// rows of `observations` ([n, 5] float32).
    fn reset(
        &mut self,
        py: Python<'_>,
        indices: Vec<usize>,
        observations: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
        let n = self.runs.len();
        if let Some(k) = indices.iter().find(|&&k| k >= n) {
            return Err(bad(format!("no robot {k} (there are {n})")));
        }
        reset_rows(py, observations, n, &indices, |_, k| {
            self.runs[k].restart();
            self.runs[k].observe()
        })
    }

    /// One step of every robot: `actions` [n, 2] float32 in (NaN refused, before any robot
    /// moves); `observations` [n, 5], `rewards` [n] and `truncated` [n] (1.0 where the episode
    /// just reached its last step) written. A robot whose episode has ended stays where it is
    /// (reward 0, truncated 1.0) until it is reset.
    fn step(
        &mut self,
        py: Python<'_>,
        actions: &Bound<'_, PyAny>,
        observations: &Bound<'_, PyAny>,
        rewards: &Bound<'_, PyAny>,
        truncated: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
        let check = |k, [left, right]: [f32; WHEELS]| {
            action_of(f64::from(left), f64::from(right), Some(k)).map(drop)
        };
        step_all(
            py,
            &mut self.runs,
            actions,
            check,
            observations,
            rewards,
            truncated,
        )
    }

    /// Robot `k`'s fitness (exactly as `KheperaxSim`'s), `None` before its episode has ended.
    fn fitness(&self, k: usize) -> PyResult<Option<f32>> {
        Ok(self.robot(k)?.fitness())
    }

    /// Robot `k`'s descriptor (as `KheperaxSim`'s), `None` before its episode has ended.
    fn descriptor(&self, k: usize) -> PyResult<Option<(f64, f64)>> {
        Ok(self.robot(k)?.descriptor().map(|[x, y]| (x, y)))
    }

    /// Runs up to `steps` steps of every robot with all wheels at the same commands, in Rust
    /// alone (for timing the per-call overhead away); gives the steps made.
    fn run_constant(
        &mut self,
        py: Python<'_>,
        steps: usize,
        left: f64,
        right: f64,
    ) -> PyResult<usize> {
        let action = action_of(left, right, None)?;
        Ok(run_constant_all(py, &mut self.runs, steps, action))
    }
}

/// Kheperax's policy (QDax's MLP: 5 inputs, 8 ReLU hidden neurons, 2 tanh outputs) from its 66
/// parameters, computed in float32 as Kheperax's XLA build computes it: what the project's
/// Kheperax task drives its robot with.
#[pyclass(module = "rf_homing._core", name = "KheperaxPolicy", frozen)]
pub struct KheperaxPolicy {
    mlp: Mlp,
}

#[pymethods]
impl KheperaxPolicy {
    /// The policy of `params` (66 values in `ravel_pytree` order — `b0` (8), `K0` (5 × 8),
    /// `b1` (2), `K1` (8 × 2) — each rounded to float32; a Kheperax controller's `reals`), with
    /// hidden neuron j switched off where `hidden_on[j]` is false (empty: all on).
    #[new]
    #[pyo3(signature = (params, hidden_on = Vec::new()))]
    fn new(params: Vec<f64>, hidden_on: Vec<bool>) -> PyResult<Self> {
        if params.iter().any(|p| !(*p as f32).is_finite()) {
            return Err(bad(
                "a Kheperax policy parameter is not a finite float32 number",
            ));
        }
        let mlp = Mlp::from_params(&params, &hidden_on).ok_or_else(|| {
            bad(format!(
                "a Kheperax policy takes {NUM_PARAMS} parameters and no or {NUM_HIDDEN} hidden-neuron switches, got {} and {}",
                params.len(),
                hidden_on.len()
            ))
        })?;
        Ok(Self { mlp })
    }

    /// The actions (left, right), each in [−1, 1], for an observation of 5 values (the three
    /// lasers, the two bumpers, as the environment gives them).
    fn act(&self, observation: Vec<f32>) -> PyResult<(f32, f32)> {
        let obs: [f32; NUM_INPUTS] = observation.try_into().map_err(|v: Vec<f32>| {
            bad(format!(
                "a Kheperax policy sees {NUM_INPUTS} inputs (3 lasers, 2 bumpers), got {}",
                v.len()
            ))
        })?;
        let [l, r] = self.mlp.act(&obs);
        Ok((l, r))
    }

    /// Hidden neurons switched on.
    #[getter]
    fn active_hidden(&self) -> usize {
        self.mlp.active_hidden()
    }

    /// Parameters a policy takes.
    #[classattr]
    const NUM_PARAMS: usize = NUM_PARAMS;
}
