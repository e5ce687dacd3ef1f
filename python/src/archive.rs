//! A quality-diversity run's archive file (`archive/run<R>.json`) read back from Python through the library's `load_archive`: its metrics, its elites as flat records, and each elite as a `Controller`.

use std::path::{Path, PathBuf};

use pyo3::prelude::*;
use pyo3::types::PyList;
use rf_homing::output::archive_file::load_archive as load_archive_file;
use rf_homing::output::controllers::ControllerFileError;

use crate::controller::PyController;
use crate::{bad, flat_record, io, record_to_py};

/// A quality-diversity run's archive, as its file holds it: `run`, `run_seed`, `generation`,
/// `network` (the kind its genomes encode), `grid_bins` (`None` for a CVT), `metrics`
/// (`coverage_pct`, `qd_score`, `max_fitness`, ...), `elites` (one flat record per elite —
/// `cell`, `descriptor`, `controller_run`, `controller_id`, `score_f1`,
/// `score_hidden_neurons`, `genome_reals`, `genome_bits` — which `pandas.DataFrame` takes) and
/// `controllers` (each elite as a `Controller`, in the same order).
#[pyclass(module = "rf_homing._core", name = "Archive", frozen, get_all)]
pub struct PyArchive {
    /// The run.
    run: usize,
    /// Its seed.
    run_seed: u64,
    /// The generation it is the archive of.
    generation: usize,
    /// The network kind of its genomes.
    network: String,
    /// Bins per dimension of its grid (`None` for a CVT).
    grid_bins: Option<Vec<usize>>,
    /// Its metrics.
    metrics: Py<PyAny>,
    /// The elites, cell by cell, as flat records.
    elites: Py<PyList>,
    /// The elites as controllers.
    controllers: Py<PyList>,
    /// The file it was read from.
    path: String,
}

#[pymethods]
impl PyArchive {
    fn __len__(&self, py: Python<'_>) -> usize {
        self.elites.bind(py).len()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Archive(run {}, generation {}, {} elites)",
            self.run,
            self.generation,
            self.elites.bind(py).len()
        )
    }
}

/// Reads an archive file, checked as the workbench reads it.
pub(crate) fn load(py: Python<'_>, path: &Path) -> PyResult<PyArchive> {
    let (file, controllers) = load_archive_file(path).map_err(|e| match e {
        ControllerFileError::Io { .. } => io(e),
        ControllerFileError::Invalid { .. } => bad(e),
    })?;
    let elites = PyList::empty(py);
    for e in &file.elites {
        elites.append(flat_record(py, e)?)?;
    }
    let wrapped = PyList::empty(py);
    for c in controllers {
        wrapped.append(Py::new(
            py,
            PyController::wrap(c, path.display().to_string()),
        )?)?;
    }
    Ok(PyArchive {
        run: file.run,
        run_seed: file.run_seed,
        generation: file.generation,
        network: file.network.name().to_owned(),
        grid_bins: file.grid_bins.clone(),
        metrics: record_to_py(py, &file.metrics)?.unbind(),
        elites: elites.unbind(),
        controllers: wrapped.unbind(),
        path: path.display().to_string(),
    })
}

/// Reads a quality-diversity run's archive file (`archive/run<R>.json` of a results folder).
#[pyfunction]
pub fn load_archive(py: Python<'_>, path: PathBuf) -> PyResult<PyArchive> {
    load(py, &path)
}
