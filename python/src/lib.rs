//! `rf_homing._core`: the rf-homing workbench's Rust core for Python — mazes, controllers, evaluation, results and archives, experiments, the episodes behind the Gymnasium environments (the homing task's and Kheperax's), ask/tell, and export; every call is the command line's own code.

mod archive;
mod controller;
mod kheperax;
mod maze;
mod optimise;
mod runs;
mod sim;
mod vector;

use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// Input that cannot be used (a bad file, a value out of bounds): `ValueError`.
pub(crate) fn bad(message: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(message.to_string())
}

/// Wheel commands must be numbers: a NaN (a controller's bug, as a rule) is refused, naming
/// the robot (`robot`: its index in a vector sim) and what the commands are (`meaning`).
pub(crate) fn refuse_nan_commands(
    left: f64,
    right: f64,
    robot: Option<usize>,
    meaning: &str,
) -> PyResult<()> {
    if left.is_nan() || right.is_nan() {
        let whose = robot.map_or(String::new(), |k| format!(" of robot {k}"));
        return Err(bad(format!(
            "the wheel commands{whose} (left {left}, right {right}) must be numbers, not NaN: {meaning}"
        )));
    }
    Ok(())
}

/// A failure while running or writing: `RuntimeError`.
pub(crate) fn failed(message: impl std::fmt::Display) -> PyErr {
    PyRuntimeError::new_err(message.to_string())
}

/// A file that cannot be written: `OSError`.
pub(crate) fn io(message: impl std::fmt::Display) -> PyErr {
    PyOSError::new_err(message.to_string())
}

/// A session's error as Python's: bad input a `ValueError`, a failure a `RuntimeError`, a
/// stop by a signal a `KeyboardInterrupt` (its message says how to resume).
pub(crate) fn session_error(e: &rf_homing::session::SessionError) -> PyErr {
    match e {
        rf_homing::session::SessionError::BadInput(m) => bad(m),
        rf_homing::session::SessionError::Failed(m) => failed(m),
        rf_homing::session::SessionError::Interrupted(m) => {
            pyo3::exceptions::PyKeyboardInterrupt::new_err(m.to_string())
        }
    }
}

/// A JSON value as plain Python objects (dict, list, float, int, str, bool, None).
pub(crate) fn to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => {
            if let Some(i) = n.as_u64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(a) => {
            let list = PyList::empty(py);
            for x in a {
                list.append(to_py(py, x)?)?;
            }
            list.into_any()
        }
        Value::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A serialisable record as Python objects.
pub(crate) fn record_to_py<'py>(
    py: Python<'py>,
    r: &impl serde::Serialize,
) -> PyResult<Bound<'py, PyAny>> {
    to_py(py, &serde_json::to_value(r).map_err(failed)?)
}

/// A record flattened one level for a table (`{"controller": {"run": 0}}` →
/// `{"controller_run": 0}`), so that `pandas.DataFrame` takes a list of them as they are.
pub(crate) fn flat_record<'py>(
    py: Python<'py>,
    r: &impl serde::Serialize,
) -> PyResult<Bound<'py, PyAny>> {
    let v = serde_json::to_value(r).map_err(failed)?;
    let serde_json::Value::Object(o) = v else {
        return to_py(py, &v);
    };
    let mut flat = serde_json::Map::new();
    for (k, x) in o {
        match x {
            serde_json::Value::Object(inner) => {
                for (ik, ix) in inner {
                    flat.insert(format!("{k}_{ik}"), ix);
                }
            }
            other => {
                flat.insert(k, other);
            }
        }
    }
    to_py(py, &serde_json::Value::Object(flat))
}

/// A Python value (dict, list, numbers…) as JSON, through Python's `json` module.
pub(crate) fn from_py(obj: &Bound<'_, PyAny>) -> PyResult<serde_json::Value> {
    let json = obj.py().import("json")?;
    let text: String = json.call_method1("dumps", (obj,))?.extract()?;
    serde_json::from_str(&text).map_err(bad)
}

/// The module: every class and function of the core, as `rf_homing` imports them.
#[pymodule]
mod _core {
    #[pymodule_export]
    use crate::archive::{PyArchive, load_archive};
    #[pymodule_export]
    use crate::controller::{PyController, load_controller_file};
    #[pymodule_export]
    use crate::kheperax::{KheperaxPolicy, KheperaxSim, VecKheperaxSim};
    #[pymodule_export]
    use crate::maze::{PyMaze, bundled_mazes, check_mazes, generate_mazes, load_mazes};
    #[pymodule_export]
    use crate::optimise::{AskTell, Candidate, HomingProblem};
    #[pymodule_export]
    use crate::runs::{PyResults, evaluate, load_results, run_experiment};
    #[pymodule_export]
    use crate::sim::{HomingSim, VecHomingSim};
    use pyo3::prelude::*;

    /// The package's version.
    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add("__version__", env!("CARGO_PKG_VERSION"))
    }
}
