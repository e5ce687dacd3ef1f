//! Optimisation from Python, both ways: ask/tell over the project's algorithms (PDE, NSGA-II, MAP-Elites, MOME, and any added to `AlgorithmConfig`) for an objective computed in Python, and the homing task's batch evaluation of genomes for an optimiser written in Python (CMA-ES, say).

use std::path::PathBuf;
use std::sync::Arc;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;
use rf_homing::experiment::config::Overrides;
use rf_homing::experiment::task::{HomingTask, homing_task};
use rf_homing::model::evo::ask_tell::{AskTell as Core, ExternalSpec, Told};
use rf_homing::model::evo::nsga2::Nsga2Params;
use rf_homing::model::evo::pde::PdeParams;
use rf_homing::model::evo::qd::{QdParams, QdSetup};
use rf_homing::model::evo::{AlgorithmConfig, AlgorithmName, Genome, Problem, Sense};
use rf_homing::model::rng::derive_seed;
use rf_homing::session::Launch;

use crate::controller::PyController;
use crate::{bad, failed, from_py, record_to_py, session_error};

fn sense_from(s: &str) -> PyResult<Sense> {
    match s {
        "min" | "minimize" | "minimise" => Ok(Sense::Minimize),
        "max" | "maximize" | "maximise" => Ok(Sense::Maximize),
        other => Err(bad(format!("a sense is 'min' or 'max', got '{other}'"))),
    }
}

/// An algorithm's configuration from its name and parameters, as the experiment TOML's
/// `[pde]`, `[nsga2]`, `[map_elites]` or `[mome]` table holds them (unknown keys refused; a
/// quality-diversity algorithm's PDE or NSGA-II variation takes those operators' defaults).
fn algorithm_from(name: &str, params: Option<&Bound<'_, PyAny>>) -> PyResult<AlgorithmConfig> {
    let mut v = match params {
        Some(p) => from_py(p)?,
        None => serde_json::Value::Object(serde_json::Map::new()),
    };
    if let Some(qd) = AlgorithmName::ALL
        .into_iter()
        .find(|a| a.is_qd() && a.as_str() == name)
    {
        let params: QdParams =
            serde_json::from_value(v).map_err(|e| bad(format!("{name} params: {e}")))?;
        let problems = params.problems(name);
        if !problems.is_empty() {
            return Err(bad(problems.join("; ")));
        }
        let setup = QdSetup::resolve(params, &PdeParams::default(), &Nsga2Params::default());
        return Ok(match qd {
            AlgorithmName::Mome => AlgorithmConfig::Mome(setup),
            _ => AlgorithmConfig::MapElites(setup),
        });
    }
    let serde_json::Value::Object(map) = &mut v else {
        return Err(bad("params must be a dict"));
    };
    map.insert(
        "algorithm".into(),
        serde_json::Value::String(name.to_owned()),
    );
    let config: AlgorithmConfig =
        serde_json::from_value(v).map_err(|e| bad(format!("{name} params: {e}")))?;
    let problems = config.problems();
    if !problems.is_empty() {
        return Err(bad(problems.join("; ")));
    }
    Ok(config)
}

/// One genome to evaluate: its real genes, its bits, and the seed its evaluation gets (for
/// a noisy objective).
#[pyclass(module = "rf_homing._core", name = "Candidate", frozen, get_all)]
pub struct Candidate {
    /// Real genes.
    reals: Vec<f64>,
    /// Binary genes.
    bits: Vec<bool>,
    /// The evaluation's seed.
    seed: u64,
}

#[pymethods]
impl Candidate {
    fn __repr__(&self) -> String {
        format!(
            "Candidate({} reals, {} bits, seed {})",
            self.reals.len(),
            self.bits.len(),
            self.seed
        )
    }
}

/// Ask/tell over one of the project's optimisers: `ask()` gives the genomes it would
/// evaluate next, `tell(objectives)` their objectives (one sequence per genome, in the
/// senses given), and the run goes on exactly as the engine's would on a problem computing
/// them (bit for bit; PDE's generation is two asks: first children, then second tries).
#[pyclass(module = "rf_homing._core", name = "AskTell")]
pub struct AskTell {
    core: Core,
}

#[pymethods]
impl AskTell {
    /// `num_reals` real genes in `bounds`, `num_bits` bits, one objective per `senses` entry
    /// (`"min"` or `"max"`); `algorithm` `"pde"`, `"nsga2"`, `"map-elites"` or `"mome"` with
    /// `params` as the TOML's `[pde]`/`[nsga2]`/`[map_elites]`/`[mome]` table;
    /// `reference_point` for the hypervolume of two objectives; `descriptor_dims` the size
    /// of the behaviour descriptor each tell gives (a quality-diversity algorithm needs one,
    /// each value in [0, 1]).
    #[new]
    #[pyo3(signature = (num_reals, senses, bounds = (0.0, 1.0), num_bits = 0, algorithm = "pde", params = None, seed = 0, reference_point = None, descriptor_dims = 0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        num_reals: usize,
        senses: Vec<String>,
        bounds: (f64, f64),
        num_bits: usize,
        algorithm: &str,
        params: Option<&Bound<'_, PyAny>>,
        seed: u64,
        reference_point: Option<Vec<f64>>,
        descriptor_dims: usize,
    ) -> PyResult<Self> {
        let senses: Vec<Sense> = senses
            .iter()
            .map(|s| sense_from(s))
            .collect::<PyResult<_>>()?;
        let reference_point = reference_point.unwrap_or_else(|| vec![0.0; senses.len()]);
        if reference_point.len() != senses.len() {
            return Err(bad("reference_point needs one value per objective"));
        }
        let spec = ExternalSpec {
            num_reals,
            num_bits,
            real_bounds: bounds,
            senses,
            reference_point,
            descriptor_dims,
        };
        let core = Core::new(spec, algorithm_from(algorithm, params)?, seed).map_err(bad)?;
        Ok(Self { core })
    }

    /// The genomes to evaluate next (asking again before a tell gives the same ones).
    fn ask(&mut self) -> PyResult<Vec<Candidate>> {
        let asked = self.core.ask().map_err(failed)?;
        Ok(asked
            .iter()
            .map(|(g, seed)| Candidate {
                reals: g.reals.clone(),
                bits: g.bits.clone(),
                seed: *seed,
            })
            .collect())
    }

    /// The objectives of the last ask's genomes, in its order (and, optionally, a behaviour
    /// descriptor for each, which the engine keeps for novelty and quality-diversity
    /// algorithms). NaN is refused; ±inf marks an infeasible genome.
    #[pyo3(signature = (objectives, descriptors = None))]
    fn tell(
        &mut self,
        objectives: Vec<Vec<f64>>,
        descriptors: Option<Vec<Vec<f64>>>,
    ) -> PyResult<()> {
        let n = objectives.len();
        let descriptors = descriptors.unwrap_or_else(|| vec![Vec::new(); n]);
        if descriptors.len() != n {
            return Err(bad("one descriptor per genome"));
        }
        let told = objectives
            .into_iter()
            .zip(descriptors)
            .map(|(objectives, descriptor)| Told {
                objectives,
                descriptor,
            })
            .collect();
        self.core.tell(told).map_err(bad)
    }

    /// Generations completed (0: the initial population; `None` before it).
    #[getter]
    fn generation(&self) -> Option<usize> {
        self.core.generation()
    }

    /// Evaluations the completed generations counted.
    #[getter]
    fn evaluations(&self) -> u64 {
        self.core.evaluations()
    }

    /// The population after the last completed generation: one dict per member (`id`,
    /// `reals`, `bits`, `objectives`, `born`).
    fn population<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let out = PyList::empty(py);
        for i in self.core.population() {
            let d = PyDict::new(py);
            d.set_item("id", i.id)?;
            d.set_item("reals", i.genome.reals.clone())?;
            d.set_item("bits", i.genome.bits.clone())?;
            d.set_item("objectives", i.objectives.clone())?;
            d.set_item("born", i.born)?;
            out.append(d)?;
        }
        Ok(out)
    }

    /// A quality-diversity algorithm's archive after the last completed generation: its
    /// metrics (`coverage_pct`, `qd_score`, `max_fitness`, and for MOME `moqd_score` and
    /// `global_hypervolume`), each elite's `cell` and `descriptor` in `population`'s order,
    /// and `grid_bins` for a grid; `None` for PDE and NSGA-II, or before the first
    /// generation.
    fn archive<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(a) = self.core.last_report().and_then(|r| r.archive.clone()) else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("metrics", record_to_py(py, &a.metrics)?)?;
        d.set_item("cells", a.member_cells.clone())?;
        d.set_item("descriptors", a.descriptors.clone())?;
        d.set_item("grid_bins", a.grid_bins.clone())?;
        Ok(Some(d))
    }

    /// The last completed generation's non-dominated members (as `population`'s dicts).
    fn front<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let out = PyList::empty(py);
        if let Some(r) = self.core.last_report() {
            for m in &r.front {
                let d = PyDict::new(py);
                d.set_item("id", m.id)?;
                d.set_item("reals", m.genome.reals.clone())?;
                d.set_item("bits", m.genome.bits.clone())?;
                d.set_item("objectives", m.objectives.clone())?;
                out.append(d)?;
            }
        }
        Ok(out)
    }

    /// The last completed generation's front hypervolume against the reference point (two
    /// objectives; 0 otherwise).
    #[getter]
    fn hypervolume(&self) -> f64 {
        self.core.last_report().map_or(0.0, |r| r.hypervolume)
    }
}

/// The task of an experiment (the homing task or Kheperax's; its mazes, noise, network kind,
/// aggregation), for an optimiser written in Python: `evaluate_genomes` scores a batch of genomes in parallel with
/// the GIL released, each exactly as evolution's evaluation scores it (`HomingTask::score`).
#[pyclass(module = "rf_homing._core", name = "HomingProblem", frozen)]
pub struct HomingProblem {
    task: Arc<HomingTask>,
    task_kind: String,
    pool: rayon::ThreadPool,
}

#[pymethods]
impl HomingProblem {
    /// The task of `config` (a TOML file; default: the paper's homing task), evaluated on
    /// `threads` threads (0: every core; results do not depend on it).
    #[new]
    #[pyo3(signature = (config = None, threads = 0))]
    fn new(config: Option<PathBuf>, threads: usize) -> PyResult<Self> {
        let launch = Launch {
            config,
            overrides: Overrides::default(),
            ..Launch::default()
        };
        let experiment = launch.experiment().map_err(|e| session_error(&e))?;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("rf-homing-eval-{i}"))
            .build()
            .map_err(failed)?;
        // The task's name as the config's `[task] kind` spells it.
        let task_kind = serde_json::to_value(&experiment.config.task)
            .ok()
            .and_then(|v| v.get("kind").and_then(|k| k.as_str().map(str::to_owned)))
            .unwrap_or_default();
        Ok(Self {
            task: Arc::new(homing_task(&experiment)),
            task_kind,
            pool,
        })
    }

    /// The task its genomes are scored on, as the config's `[task] kind` names it (`homing`,
    /// `kheperax`).
    #[getter]
    fn task(&self) -> String {
        self.task_kind.clone()
    }

    /// The size of the behaviour descriptor `evaluate_genomes` gives.
    #[getter]
    fn descriptor_dims(&self) -> usize {
        self.task.behaviour_dims()
    }

    /// Real genes of a genome.
    #[getter]
    fn num_reals(&self) -> usize {
        self.task.num_reals()
    }

    /// Bits of a genome (one per hidden neuron: switched on or off).
    #[getter]
    fn num_bits(&self) -> usize {
        self.task.num_bits()
    }

    /// The real genes' bounds (children are clamped into them by the project's algorithms).
    #[getter]
    fn bounds(&self) -> (f64, f64) {
        self.task.real_bounds()
    }

    /// The network kind its genomes encode.
    #[getter]
    fn kind(&self) -> &'static str {
        self.task.kind.name()
    }

    /// The evolution mazes' names.
    #[getter]
    fn mazes(&self) -> Vec<String> {
        self.task.mazes.iter().map(|m| m.name.clone()).collect()
    }

    /// Scores genomes: `reals` one sequence per genome (real genes outside the bounds are
    /// clamped, as the project's algorithms clamp theirs), `bits` one per genome or one for
    /// all; evaluation k gets `seeds[k]`, or `derive_seed(seed, [k])` from `seed`. Gives one
    /// `{"f1", "hidden_neurons", "descriptor"}` per genome: `f1` the task's fitness (Kheperax's
    /// task: its fitness, float32 widened exactly), `descriptor` the behaviour the task's
    /// descriptor gives it, as novelty and the quality-diversity archive take it (Kheperax's:
    /// the final position as fractions of the maze's size).
    #[pyo3(signature = (reals, bits, seed = 0, seeds = None))]
    fn evaluate_genomes<'py>(
        &self,
        py: Python<'py>,
        reals: Vec<Vec<f64>>,
        bits: Vec<Vec<bool>>,
        seed: u64,
        seeds: Option<Vec<u64>>,
    ) -> PyResult<Bound<'py, PyList>> {
        let n = reals.len();
        if !(bits.len() == 1 || bits.len() == n) {
            return Err(bad(format!(
                "bits: one for all or one per genome ({n}), got {}",
                bits.len()
            )));
        }
        let seeds = match seeds {
            Some(s) if s.len() == n => s,
            Some(s) => return Err(bad(format!("{} seeds for {n} genomes", s.len()))),
            None => (0..n as u64).map(|k| derive_seed(seed, &[k])).collect(),
        };
        let (lo, hi) = self.task.real_bounds();
        let genomes: Vec<Genome> = reals
            .into_iter()
            .enumerate()
            .map(|(k, r)| Genome {
                reals: r
                    .into_iter()
                    .map(|x| if x.is_nan() { 0.0 } else { x.clamp(lo, hi) })
                    .collect(),
                bits: bits[if bits.len() == 1 { 0 } else { k }].clone(),
            })
            .collect();
        let task = self.task.clone();
        let pool = &self.pool;
        let scores = py.detach(|| {
            pool.install(|| {
                genomes
                    .par_iter()
                    .zip(seeds.par_iter())
                    .map(|(g, &s)| {
                        task.score(g, s)
                            .map(|(score, artifact)| (score, task.behaviour(&artifact)))
                    })
                    .collect::<Vec<_>>()
            })
        });
        let out = PyList::empty(py);
        for s in scores {
            let (s, descriptor) = s.map_err(bad)?;
            let d = PyDict::new(py);
            d.set_item("f1", s.f1)?;
            d.set_item("hidden_neurons", s.hidden_neurons)?;
            d.set_item("descriptor", descriptor)?;
            out.append(d)?;
        }
        Ok(out)
    }

    /// A genome as a `Controller` (keyed `run`, `id`), to evaluate, replay or export it.
    #[pyo3(signature = (reals, bits, run = 0, id = 0))]
    fn controller(
        &self,
        reals: Vec<f64>,
        bits: Vec<bool>,
        run: usize,
        id: u64,
    ) -> PyResult<PyController> {
        let (lo, hi) = self.task.real_bounds();
        let reals = reals.into_iter().map(|x| x.clamp(lo, hi)).collect();
        let c = PyController::from_genome_kind(reals, bits, self.task.kind, run, id)?;
        Ok(c)
    }
}
