//! Evaluations, results folders and whole experiments from Python: `evaluate` (the robustness protocol, as `rf-homing evaluate`), `load_results`, and `run_experiment` (as `--headless`) with a progress callback.

use std::path::PathBuf;
use std::sync::{Arc, Mutex, PoisonError};

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rf_homing::experiment::config::bounds;
use rf_homing::experiment::config::{AlgorithmName, Overrides};
use rf_homing::experiment::generation::HistoryRow;
use rf_homing::experiment::mazes::check_distinct_stems;
use rf_homing::experiment::runner::{Event, RunOptions};
use rf_homing::model::evo::RunControl;
use rf_homing::model::robot::NoiseConfig;
use rf_homing::model::sim::episode::DEFAULT_TRAJECTORY_STRIDE_STEPS;
use rf_homing::output::results::load_results as load_results_dir;
use rf_homing::output::results::{HISTORY_HEADER, HISTORY_QD_HEADER};
use rf_homing::output::summary::Summary;
use rf_homing::session::evaluate::{DEFAULT_SEED, DEFAULT_TRIALS, EvaluateRequest, Evaluation};
use rf_homing::session::{Launch, Notice, OutMode, Session, Sinks};

use crate::controller::PyController;
use crate::maze::mazes_from;
use crate::{bad, failed, flat_record, record_to_py, session_error, to_py};

/// Runs the robustness protocol as `rf-homing evaluate` does — every controller, `trials`
/// fresh-noise trials in each maze — and gives every trial as a flat record (a dict:
/// `controller_run`, `controller_id`, `evolved_f1`, `evolved_hidden_neurons`, `maze`,
/// `trial`, `success`, `time_secs`, `extended_time_secs`, `episode_fitness`, `collisions`),
/// so that `pandas.DataFrame(records)` takes them as they are. `controllers`: results
/// folders, controller files and `Controller`s; `mazes`: bundled names, files, folders or
/// `Maze`s (default: the first results folder's test mazes). Without a results folder the
/// defaults are 3 trials and seed 1, as the command's. The GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (controllers, mazes = None, trials = None, seed = None, time_limit_secs = None, threads = 0))]
pub fn evaluate<'py>(
    py: Python<'py>,
    controllers: &Bound<'py, PyAny>,
    mazes: Option<&Bound<'py, PyAny>>,
    trials: Option<usize>,
    seed: Option<u64>,
    time_limit_secs: Option<f64>,
    threads: usize,
) -> PyResult<Bound<'py, PyList>> {
    let items: Vec<Bound<'py, PyAny>> =
        if controllers.cast::<PyController>().is_ok() || controllers.extract::<PathBuf>().is_ok() {
            vec![controllers.clone()]
        } else {
            controllers.try_iter()?.collect::<PyResult<_>>()?
        };
    let mut sources = Vec::new();
    let mut objects = Vec::new();
    for item in &items {
        if let Ok(c) = item.cast::<PyController>() {
            let c = c.get();
            objects.push((c.inner.clone(), c.source.clone()));
        } else {
            sources.push(item.extract::<PathBuf>()?);
        }
    }
    let named = match mazes {
        Some(m) => mazes_from(m)?,
        None => Vec::new(),
    };
    let evaluation = if sources.is_empty() {
        if named.is_empty() {
            return Err(bad("evaluate: name the mazes to evaluate in"));
        }
        let request = EvaluateRequest {
            sources: Vec::new(),
            mazes: Vec::new(),
            trials,
            seed,
            time_limit_secs,
            threads,
        };
        check(&request, named.len())?;
        Evaluation {
            controllers: Vec::new(),
            mazes: named,
            trials: trials.unwrap_or(DEFAULT_TRIALS),
            seed: seed.unwrap_or(DEFAULT_SEED),
            noise: NoiseConfig::default(),
            stride_steps: DEFAULT_TRAJECTORY_STRIDE_STEPS,
            threads,
        }
    } else {
        // The command's own loading: the results folders' defaults, its checks.
        let request = EvaluateRequest {
            sources,
            mazes: if named.is_empty() {
                Vec::new()
            } else {
                vec!["arena".to_owned()] // replaced below by the mazes given
            },
            trials,
            seed,
            time_limit_secs,
            threads,
        };
        let mut e = request.load().map_err(|e| session_error(&e))?;
        if !named.is_empty() {
            e.mazes = named;
            if let Some(t) = time_limit_secs {
                for m in &mut e.mazes {
                    Arc::make_mut(&mut m.maze).time_limit_secs = t;
                }
            }
        }
        e
    };
    let mut evaluation = evaluation;
    if let Some(t) = time_limit_secs {
        if !(t.is_finite() && bounds::TIME_LIMIT_SECS.contains(&t)) {
            return Err(bad(format!(
                "evaluate: time_limit_secs must be from {} to {} s",
                bounds::TIME_LIMIT_SECS.start(),
                bounds::TIME_LIMIT_SECS.end()
            )));
        }
        for m in &mut evaluation.mazes {
            Arc::make_mut(&mut m.maze).time_limit_secs = t;
        }
    }
    evaluation.controllers.extend(objects);
    check_distinct_stems(&evaluation.mazes).map_err(bad)?;
    for (k, (c, source)) in evaluation.controllers.iter().enumerate() {
        if let Some((_, other)) = evaluation.controllers[..k]
            .iter()
            .find(|(o, _)| o.key == c.key)
        {
            return Err(bad(format!(
                "evaluate: {} comes from both '{other}' and '{source}'; their trials would share seeds — give each controller its own (run, id)",
                c.key
            )));
        }
    }
    if evaluation.controllers.is_empty() {
        return Err(bad("evaluate: no controllers"));
    }
    let control = RunControl::default();
    let evaluated = py
        .detach(|| evaluation.run(None, None, &control, |_| {}))
        .map_err(|e| session_error(&e))?;
    let out = PyList::empty(py);
    for t in &evaluated.summary.robustness {
        out.append(flat_record(py, t)?)?;
    }
    Ok(out)
}

fn check(request: &EvaluateRequest, mazes: usize) -> PyResult<()> {
    if let Some(t) = request.trials
        && !bounds::TRIALS.contains(&t)
    {
        return Err(bad(format!(
            "evaluate: trials must be from {} to {}, got {t}",
            bounds::TRIALS.start(),
            bounds::TRIALS.end()
        )));
    }
    if !bounds::MAZES.contains(&mazes) {
        return Err(bad(format!(
            "evaluate: {mazes} mazes, at most {} are allowed",
            bounds::MAZES.end()
        )));
    }
    if !bounds::THREADS.contains(&request.threads) {
        return Err(bad(format!(
            "evaluate: threads must be at most {}",
            bounds::THREADS.end()
        )));
    }
    Ok(())
}

/// A results folder read back: `summary` (the `summary.json` record as dicts), `history`
/// (one flat record per run and generation, as `history.csv`), `controllers` (each run's
/// final front), `archives` (a quality-diversity run's archive file by run) and `problems`
/// (every file that did not load, in words).
#[pyclass(module = "rf_homing._core", name = "Results", frozen, get_all)]
pub struct PyResults {
    /// `summary.json` as dicts and lists.
    summary: Py<PyAny>,
    /// `history.csv` as flat records (`run`, `generation`, `evaluations`, …, `front` as a
    /// list of `{hidden_neurons, f1}`; a quality-diversity run's rows also its archive's
    /// columns, `coverage_pct`, `qd_score`, `max_fitness`, `moqd_score`,
    /// `global_hypervolume`, `None` where the file leaves one empty).
    history: Py<PyList>,
    /// Every run's final front, as `Controller`s.
    controllers: Py<PyList>,
    /// Each quality-diversity run's final archive (`archive/run<R>.json`), by run.
    archives: Py<PyDict>,
    /// What did not load, naming each file.
    problems: Vec<String>,
}

/// Reads a results folder (`--out` of an experiment) as the workbench does.
#[pyfunction]
pub fn load_results(py: Python<'_>, dir: PathBuf) -> PyResult<PyResults> {
    let loaded = load_results_dir(&dir).map_err(bad)?;
    let history = PyList::empty(py);
    for row in &loaded.history {
        history.append(history_record(py, row)?)?;
    }
    let mut problems: Vec<String> = loaded.problems.iter().map(ToString::to_string).collect();
    let archives = PyDict::new(py);
    for r in &loaded.summary.runs {
        if let Some(file) = &r.archive {
            match crate::archive::load(py, &dir.join(file)) {
                Ok(a) => archives.set_item(r.run, Py::new(py, a)?)?,
                Err(e) => problems.push(e.value(py).to_string()),
            }
        }
    }
    let controllers = PyList::empty(py);
    for (_, front) in loaded.fronts {
        for c in front {
            let source = dir
                .join("controllers")
                .join(format!("run{}-id{}.json", c.key.run, c.key.id))
                .display()
                .to_string();
            controllers.append(Py::new(py, PyController::wrap(c, source))?)?;
        }
    }
    Ok(PyResults {
        summary: record_to_py(py, &loaded.summary)?.unbind(),
        history: history.unbind(),
        controllers: controllers.unbind(),
        archives: archives.unbind(),
        problems,
    })
}

/// A history row as `history.csv` has it: a quality-diversity row's archive metrics as the
/// columns the file's header names (`None` where the row has none), not one nested record.
fn history_record<'py>(py: Python<'py>, row: &HistoryRow) -> PyResult<Bound<'py, PyAny>> {
    let mut v = serde_json::to_value(row).map_err(failed)?;
    if let Some(o) = v.as_object_mut()
        && let Some(qd) = o.remove("qd")
    {
        let plain: Vec<&str> = HISTORY_HEADER.split(',').collect();
        for column in HISTORY_QD_HEADER.split(',').filter(|c| !plain.contains(c)) {
            let value = qd.get(column).cloned().unwrap_or(serde_json::Value::Null);
            o.insert(column.to_owned(), value);
        }
    }
    to_py(py, &v)
}

/// Runs an experiment as `rf-homing --headless` does — `config` a TOML file (default: the
/// bundled paper protocol), the overrides as its flags — and gives its summary (the
/// `summary.json` record). With `out` the results folder is written (refused if it holds
/// files, unless `force`). `progress`, if given, is called with a dict for each event
/// (`{"event": "generation", "run", "generation", "evaluations", "best_f1",
/// "hypervolume"}`, `"run_started"`, `"run_finished"`, `"validated"`, `"robustness"`);
/// returning `False` stops the experiment after the current generation, as Ctrl-C does
/// (which works too). The GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (config = None, out = None, *, runs = None, generations = None, population = None, seed = None, algorithm = None, threads = None, force = false, progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn run_experiment<'py>(
    py: Python<'py>,
    config: Option<PathBuf>,
    out: Option<PathBuf>,
    runs: Option<usize>,
    generations: Option<usize>,
    population: Option<usize>,
    seed: Option<u64>,
    algorithm: Option<&str>,
    threads: Option<usize>,
    force: bool,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let algorithm = match algorithm {
        None => None,
        Some(name) => Some(
            AlgorithmName::ALL
                .into_iter()
                .find(|a| a.as_str() == name)
                .ok_or_else(|| {
                    let names: Vec<&str> = AlgorithmName::ALL.iter().map(|a| a.as_str()).collect();
                    bad(format!(
                        "algorithm must be one of {}, got '{name}'",
                        names.join(", ")
                    ))
                })?,
        ),
    };
    let launch = Launch {
        config,
        overrides: Overrides {
            runs,
            generations,
            population,
            seed,
            algorithm,
            threads,
            ..Overrides::default()
        },
        ..Launch::default()
    };
    let problems = launch.overrides.problems();
    if !problems.is_empty() {
        return Err(bad(problems.join("; ")));
    }
    let experiment = launch.experiment().map_err(|e| session_error(&e))?;
    let sinks = Sinks {
        out_dir: out,
        mode: if force {
            OutMode::Force
        } else {
            OutMode::Fresh
        },
        ..Sinks::default()
    };
    let warnings: Mutex<Vec<String>> = Mutex::default();
    let session = Session::open(experiment.clone(), &sinks, |n| {
        if let Notice::Warning(w) = n {
            warnings
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .push(w);
        }
    })
    .map_err(|e| session_error(&e))?;
    let control = RunControl::default();
    let raised: Mutex<Option<PyErr>> = Mutex::default();
    let finished = py.detach(|| {
        session.run(&control, RunOptions::default(), |notice| {
            let Notice::Event(event) = notice else {
                return;
            };
            Python::attach(|py| {
                let keep_going = py.check_signals().and_then(|()| match &progress {
                    Some(f) => {
                        let d = event_dict(py, event)?;
                        let r = f.call1(py, (d,))?;
                        // `False` stops; `None` (no return) or anything else goes on.
                        Ok(!matches!(r.bind(py).extract::<bool>(), Ok(false)))
                    }
                    None => Ok(true),
                });
                match keep_going {
                    Ok(true) => {}
                    Ok(false) => control.stop(),
                    Err(e) => {
                        control.stop();
                        raised
                            .lock()
                            .unwrap_or_else(PoisonError::into_inner)
                            .get_or_insert(e);
                    }
                }
            });
        })
    });
    if let Some(e) = raised.into_inner().unwrap_or_else(PoisonError::into_inner) {
        return Err(e);
    }
    let finished = finished.map_err(|e| session_error(&e))?;
    let summary = finished
        .summary
        .unwrap_or_else(|| Summary::of(&experiment, &finished.outcome));
    record_to_py(py, &summary)
}

fn event_dict<'py>(py: Python<'py>, event: &Event) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    match event {
        Event::RunStarted { run, seed } => {
            d.set_item("event", "run_started")?;
            d.set_item("run", run)?;
            d.set_item("seed", seed)?;
        }
        Event::Generation(g) => {
            d.set_item("event", "generation")?;
            d.set_item("run", g.run)?;
            d.set_item("generation", g.generation)?;
            d.set_item("evaluations", g.evaluations)?;
            d.set_item("best_f1", g.best_f1())?;
            d.set_item("hypervolume", g.hypervolume)?;
            d.set_item("front_size", g.front.len())?;
        }
        Event::Validated(v) => {
            d.set_item("event", "validated")?;
            d.set_item("run", v.run)?;
            d.set_item("front_size", v.front.len())?;
        }
        Event::RunFinished { run } => {
            d.set_item("event", "run_finished")?;
            d.set_item("run", run)?;
        }
        Event::Robustness(r) => {
            d.set_item("event", "robustness")?;
            d.set_item("trials", r.trials.len())?;
        }
    }
    Ok(d)
}
