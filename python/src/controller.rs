//! Controllers from Python: loading controller files, making one from a genome, driving its network step by step or through a whole episode, and exporting it to C or ONNX.

use std::path::PathBuf;
use std::sync::{Arc, Mutex, PoisonError};

use pyo3::prelude::*;
use pyo3::types::PyDict;
use rf_homing::experiment::records::{ControllerKey, FrontController, Origin, Score};
use rf_homing::experiment::task::{ann_controller, robot_model};
use rf_homing::model::ann::NUM_INPUTS;
use rf_homing::model::brain::{BrainController, NetworkKind};
use rf_homing::model::evo::Genome;
use rf_homing::model::robot::NoiseConfig;
use rf_homing::model::sim::{Controller, Episode, Observation, WheelSpeeds};
use rf_homing::output::controllers::{controller_json, load_controller};
use rf_homing::output::export::{ExportFormat, export_controller, identifier_from};

use crate::maze::PyMaze;
use crate::{bad, failed, io, to_py};

/// A network kind from its name.
pub(crate) fn kind_from(name: &str) -> PyResult<NetworkKind> {
    serde_json::from_value(serde_json::Value::String(name.to_owned())).map_err(|_| {
        bad(format!(
            "kind must be feedforward, recurrent, ctrnn or kheperax-mlp, got '{name}'"
        ))
    })
}

/// A controller: its network and where it came from, as a controller file holds it. Its
/// `step` drives the network one control step at a time, carrying a recurrent network's
/// state.
#[pyclass(module = "rf_homing._core", name = "Controller", frozen)]
pub struct PyController {
    pub(crate) inner: FrontController,
    pub(crate) source: String,
    driver: Mutex<BrainController>,
}

impl PyController {
    /// A controller of `kind` from a genome, keyed (`run`, `id`), its score its hidden neurons.
    pub(crate) fn from_genome_kind(
        reals: Vec<f64>,
        bits: Vec<bool>,
        kind: NetworkKind,
        run: usize,
        id: u64,
    ) -> PyResult<Self> {
        if reals.iter().any(|r| !r.is_finite()) {
            return Err(bad("a weight is not a finite number"));
        }
        let mut c = FrontController::new(
            ControllerKey { run, id },
            0,
            0,
            Score {
                f1: 0.0,
                hidden_neurons: 0,
                novelty: None,
            },
            Genome { reals, bits },
            kind,
            Origin::default(),
        )
        .map_err(bad)?;
        c.score.hidden_neurons = c.network.active_hidden();
        Ok(Self::wrap(c, "python".to_owned()))
    }

    /// Refuses to drive the Khepera with Kheperax's policy (it takes its own robot's five
    /// inputs): such a controller is kept for its genome and score only.
    fn drivable(&self) -> PyResult<()> {
        let kind = self.inner.network.kind();
        if kind.is_kheperax() {
            return Err(bad(format!(
                "a {} controller drives Kheperax's simulated robot, not the Khepera: run it through rf-homing's kheperax task",
                kind.name()
            )));
        }
        Ok(())
    }

    pub(crate) fn wrap(inner: FrontController, source: String) -> Self {
        let driver = Mutex::new(ann_controller(
            &inner.network,
            &robot_model(NoiseConfig::default()),
        ));
        Self {
            inner,
            source,
            driver,
        }
    }
}

/// Wraps a controller to keep what its network saw and gave at each step.
struct Recording<'a> {
    inner: &'a mut BrainController,
    limit: f64,
    inputs: Vec<[f64; NUM_INPUTS]>,
    outputs: Vec<[f64; 2]>,
}

impl Controller for Recording<'_> {
    fn wheel_speeds(&mut self, observation: &Observation) -> WheelSpeeds {
        let x = observation.network_inputs();
        let (_, [l, r]) = self.inner.think(&x);
        self.inputs.push(x);
        self.outputs.push([l, r]);
        // BrainController's own mapping, so the episode is the one it drives.
        WheelSpeeds {
            left_rad_per_s: (2.0 * l - 1.0) * self.limit,
            right_rad_per_s: (2.0 * r - 1.0) * self.limit,
        }
    }
}

#[pymethods]
impl PyController {
    /// Loads a controller file (format 2, or format 1), checked as the workbench loads it.
    #[new]
    fn new(path: PathBuf) -> PyResult<Self> {
        let c = load_controller(&path).map_err(bad)?;
        Ok(Self::wrap(c, path.display().to_string()))
    }

    /// A controller from a genome in the layout of its kind (`model::ann`, `model::recurrent`;
    /// `reals` long enough for direct links gives them), keyed (`run`, `id`).
    #[staticmethod]
    #[pyo3(signature = (reals, bits, kind = "feedforward", run = 0, id = 0))]
    fn from_genome(
        reals: Vec<f64>,
        bits: Vec<bool>,
        kind: &str,
        run: usize,
        id: u64,
    ) -> PyResult<Self> {
        Self::from_genome_kind(reals, bits, kind_from(kind)?, run, id)
    }

    /// Its network's kind: `feedforward`, `recurrent`, `ctrnn` or `kheperax-mlp`.
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.network.kind().name()
    }

    /// Whether it has direct input → output links.
    #[getter]
    fn direct_links(&self) -> bool {
        self.inner.network.has_direct_links()
    }

    /// Switched-on hidden neurons (F2).
    #[getter]
    fn hidden_neurons(&self) -> usize {
        self.inner.network.active_hidden()
    }

    /// (run, id).
    #[getter]
    fn key(&self) -> (usize, u64) {
        (self.inner.key.run, self.inner.key.id)
    }

    /// Its score as evolved: `{"f1", "hidden_neurons", "novelty"?}`.
    #[getter]
    fn score<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::record_to_py(py, &self.inner.score)
    }

    /// Real genes.
    #[getter]
    fn reals(&self) -> Vec<f64> {
        self.inner.genome.reals.clone()
    }

    /// Hidden-neuron switches.
    #[getter]
    fn bits(&self) -> Vec<bool> {
        self.inner.genome.bits.clone()
    }

    /// Where it was loaded from (`python` for one made from a genome).
    #[getter]
    fn source(&self) -> String {
        self.source.clone()
    }

    /// The controller file's fields, as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = controller_json(&self.inner).map_err(failed)?;
        to_py(py, &serde_json::from_str(&text).map_err(failed)?)
    }

    /// Writes its controller file.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        rf_homing::output::controllers::save_controller(&path, &self.inner).map_err(io)
    }

    /// One control step of the network: 9 inputs in [0, 1] (8 IR, the receiver) to the two
    /// outputs in [0, 1] (left, right wheel; speed = (2·o − 1) × 10 rad/s). A recurrent
    /// network's state is carried to the next call; `reset` clears it.
    fn step(&self, inputs: Vec<f64>) -> PyResult<(f64, f64)> {
        self.drivable()?;
        let x: [f64; NUM_INPUTS] = inputs.try_into().map_err(|v: Vec<f64>| {
            bad(format!("step takes {NUM_INPUTS} inputs, got {}", v.len()))
        })?;
        let mut d = self.driver.lock().unwrap_or_else(PoisonError::into_inner);
        let (_, [l, r]) = d.think(&x);
        Ok((l, r))
    }

    /// Clears the recurrent state (as at an episode's start).
    fn reset(&self) {
        *self.driver.lock().unwrap_or_else(PoisonError::into_inner) =
            ann_controller(&self.inner.network, &robot_model(NoiseConfig::default()));
    }

    /// Drives one whole episode in `maze` (noise from `seed`; `noise=False` for none), as
    /// evolution's evaluation does: `{"f1", "reached_at_secs", "collisions",
    /// "steps_in_contact", "duration_secs"}`, and with `record=True` also `"inputs"` (every
    /// step's 9 network inputs) and `"outputs"` (the network's 2 outputs).
    #[pyo3(signature = (maze, seed = 0, noise = true, record = false))]
    fn run_episode<'py>(
        &self,
        py: Python<'py>,
        maze: &PyMaze,
        seed: u64,
        noise: bool,
        record: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        self.drivable()?;
        let model = robot_model(if noise {
            NoiseConfig::default()
        } else {
            NoiseConfig::off()
        });
        let maze_arc: Arc<_> = maze.maze().clone();
        let network = self.inner.network.clone();
        let stride = rf_homing::model::sim::episode::DEFAULT_TRAJECTORY_STRIDE_STEPS;
        let (f1, reached, collisions, contact, duration, inputs, outputs) = py.detach(|| {
            let mut driver = ann_controller(&network, &model);
            if !record {
                // Evolution's own runner.
                let o = rf_homing::model::sim::run_episode(
                    &maze_arc,
                    &model,
                    &mut driver,
                    seed,
                    stride,
                );
                return (
                    o.fitness_f1,
                    o.reached_at_secs,
                    o.collisions,
                    o.steps_in_contact,
                    o.duration_secs,
                    Vec::new(),
                    Vec::new(),
                );
            }
            let mut rec = Recording {
                inner: &mut driver,
                limit: model.geometry.wheel_speed_limit_rad_per_s,
                inputs: Vec::new(),
                outputs: Vec::new(),
            };
            let mut episode = Episode::new(&maze_arc, &model, seed);
            while !episode.is_done() {
                episode.step(&mut rec);
            }
            (
                episode.fitness_f1(),
                episode.reached_at_secs(),
                episode.collisions(),
                episode.steps_in_contact(),
                episode.steps_taken() as f64 * model.control_step_secs,
                rec.inputs,
                rec.outputs,
            )
        });
        let d = PyDict::new(py);
        d.set_item("f1", f1)?;
        d.set_item("reached_at_secs", reached)?;
        d.set_item("collisions", collisions)?;
        d.set_item("steps_in_contact", contact)?;
        d.set_item("duration_secs", duration)?;
        if record {
            let inputs: Vec<Vec<f64>> = inputs.into_iter().map(|x| x.to_vec()).collect();
            let outputs: Vec<Vec<f64>> = outputs.into_iter().map(|x| x.to_vec()).collect();
            d.set_item("inputs", inputs)?;
            d.set_item("outputs", outputs)?;
        }
        Ok(d)
    }

    /// Exports its network for a robot as `rf-homing export` does: `to="c"` writes
    /// `<name>.c` and `<name>.h`, `to="onnx"` `<name>.onnx`, into `out` (created if needed).
    /// `name` defaults to the source file's stem as a C identifier. Gives the files' paths.
    #[pyo3(signature = (to, out, name = None))]
    fn export(&self, to: &str, out: PathBuf, name: Option<String>) -> PyResult<Vec<String>> {
        let format = match to {
            "c" => ExportFormat::C,
            "onnx" => ExportFormat::Onnx,
            other => return Err(bad(format!("to must be 'c' or 'onnx', got '{other}'"))),
        };
        let name = name.unwrap_or_else(|| {
            let stem = std::path::Path::new(&self.source)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            identifier_from(if self.source == "python" {
                "controller"
            } else {
                &stem
            })
        });
        let exported = export_controller(&self.inner, format, &out, &name, &self.source).map_err(
            |e| match e {
                rf_homing::output::export::ExportError::Write(w) => io(w),
                other => bad(other),
            },
        )?;
        Ok(exported
            .files
            .iter()
            .map(|p| p.display().to_string())
            .collect())
    }

    fn __repr__(&self) -> String {
        format!(
            "Controller({}, {} with {} hidden neurons, F1 {:.2})",
            self.inner.key,
            self.inner.network.kind().name(),
            self.inner.network.active_hidden(),
            self.inner.score.f1
        )
    }
}

/// Loads a controller file (the same as `Controller(path)`).
#[pyfunction]
pub(crate) fn load_controller_file(path: PathBuf) -> PyResult<PyController> {
    PyController::new(path)
}
