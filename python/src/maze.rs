//! Mazes from Python: loading and checking maze files, the bundled mazes, generated mazes.

use std::path::PathBuf;
use std::sync::Arc;

use pyo3::prelude::*;
use rf_homing::experiment::mazes::{NamedMaze, expand_maze_refs};
use rf_homing::model::maze::Maze;
use rf_homing::model::maze::generate::{GeneratorSpec, MazeKind, generate_set};

use crate::{bad, failed, io, record_to_py};

/// A maze, checked: what one maze file holds, and the name its tables give it.
#[pyclass(module = "rf_homing._core", name = "Maze", frozen)]
#[derive(Clone)]
pub struct PyMaze {
    pub(crate) named: NamedMaze,
}

impl PyMaze {
    pub(crate) fn maze(&self) -> &Arc<Maze> {
        &self.named.maze
    }
}

#[pymethods]
impl PyMaze {
    /// Loads a maze: a bundled name (`arena`, `o-maze`, `t-maze`, `8-maze`, `s-maze`) or a
    /// maze file; refused with `ValueError` unless it passes every rule of `check-maze`.
    #[new]
    fn new(reference: &str) -> PyResult<Self> {
        let mut found = expand_maze_refs(&[reference.to_owned()], None).map_err(bad)?;
        if found.len() != 1 {
            return Err(bad(format!(
                "'{reference}' names {} mazes; load a folder with rf_homing.load_mazes",
                found.len()
            )));
        }
        Ok(Self {
            named: found.remove(0),
        })
    }

    /// Parses a maze from its JSON text (the file format), checked.
    #[staticmethod]
    #[pyo3(signature = (text, name = "maze"))]
    fn from_json(text: &str, name: &str) -> PyResult<Self> {
        let maze = Maze::from_json_str(text, std::path::Path::new(name)).map_err(bad)?;
        let problems = maze.problems();
        if !problems.is_empty() {
            return Err(bad(format!("maze '{name}': {}", problems.join("; "))));
        }
        Ok(Self {
            named: NamedMaze {
                stem: name.to_owned(),
                maze: Arc::new(maze),
            },
        })
    }

    /// The stem its tables and results name it by (`arena`, a file's stem).
    #[getter]
    fn stem(&self) -> String {
        self.named.stem.clone()
    }

    /// The maze's own name.
    #[getter]
    fn name(&self) -> String {
        self.maze().name.clone()
    }

    /// Its description.
    #[getter]
    fn description(&self) -> String {
        self.maze().description.clone()
    }

    /// Its episode length, simulated seconds.
    #[getter]
    fn time_limit_secs(&self) -> f64 {
        self.maze().time_limit_secs
    }

    /// The arena's (width, height), metres.
    #[getter]
    fn size_m(&self) -> (f64, f64) {
        (self.maze().arena.width_m, self.maze().arena.height_m)
    }

    /// The maze as the file's fields (a dict).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        record_to_py(py, &**self.maze())
    }

    /// The maze file's JSON text, in the bundled mazes' layout.
    fn to_json(&self) -> PyResult<String> {
        let bytes = rf_homing::model::maze::json::to_json(self.maze()).map_err(failed)?;
        String::from_utf8(bytes).map_err(failed)
    }

    /// Writes the maze file (atomically).
    fn save(&self, path: PathBuf) -> PyResult<()> {
        let bytes = rf_homing::model::maze::json::to_json(self.maze()).map_err(failed)?;
        rf_homing::output::files::write_atomically(&path, &bytes).map_err(io)
    }

    /// The length of the shortest way round the walls from the start into the emitter's
    /// range, metres, for the robot's body.
    fn shortest_way_m(&self) -> f64 {
        let radius = rf_homing::model::robot::KheperaGeometry::default().body_radius_m;
        self.maze().shortest_way_to_range_m(radius)
    }

    fn __repr__(&self) -> String {
        format!(
            "Maze('{}': {} obstacles)",
            self.named.stem,
            self.maze().obstacles.len()
        )
    }
}

/// Loads mazes: bundled names, files, or folders of maze files (every `*.json`, in natural
/// order), as `--mazes` takes them; refused with `ValueError` naming the bad one.
#[pyfunction]
pub(crate) fn load_mazes(references: Vec<String>) -> PyResult<Vec<PyMaze>> {
    let found = expand_maze_refs(&references, None).map_err(bad)?;
    Ok(found.into_iter().map(|named| PyMaze { named }).collect())
}

/// Checks maze files as `rf-homing check-maze` does: one `(path, error)` per file, `error`
/// `None` for a good one.
#[pyfunction]
pub(crate) fn check_mazes(paths: Vec<PathBuf>) -> Vec<(String, Option<String>)> {
    paths
        .iter()
        .zip(rf_homing::model::maze::check_files(&paths))
        .map(|(p, r)| (p.display().to_string(), r.err().map(|e| e.to_string())))
        .collect()
}

/// The bundled mazes' names: the paper's five environments in its order, then Kheperax's
/// mazes (`kheperax-standard`, ...).
#[pyfunction]
pub(crate) fn bundled_mazes() -> Vec<String> {
    rf_homing::experiment::bundled::mazes()
        .map(|m| m.stem.to_owned())
        .collect()
}

/// Generates `count` valid, solvable mazes as `rf-homing generate-mazes` does: maze k
/// depends only on the spec, `seed` and k, and is named `<kind>-<seed>-<k>` as its file. `kind`: `partitions`, `pillars`, `rooms` or
/// `mixed`.
#[pyfunction]
#[pyo3(signature = (count = 12, seed = 0, kind = "mixed", size_m = (1.0, 1.0), time_limit_secs = 60.0, min_way_m = None))]
pub(crate) fn generate_mazes(
    py: Python<'_>,
    count: usize,
    seed: u64,
    kind: &str,
    size_m: (f64, f64),
    time_limit_secs: f64,
    min_way_m: Option<f64>,
) -> PyResult<Vec<PyMaze>> {
    let kind: MazeKind = serde_json::from_value(serde_json::Value::String(kind.to_owned()))
        .map_err(|_| {
            bad(format!(
                "kind must be partitions, pillars, rooms or mixed, got '{kind}'"
            ))
        })?;
    let defaults = GeneratorSpec::default();
    let spec = GeneratorSpec {
        kind,
        width_m: size_m.0,
        height_m: size_m.1,
        time_limit_secs,
        min_way_m: min_way_m.unwrap_or(defaults.min_way_m),
        ..defaults
    };
    let problems = spec.problems();
    if !problems.is_empty() {
        return Err(bad(problems.join("; ")));
    }
    if count > rf_homing::frontend::generate::MAX_COUNT {
        return Err(bad(format!(
            "at most {} mazes a call",
            rf_homing::frontend::generate::MAX_COUNT
        )));
    }
    let mazes = py
        .detach(|| generate_set(&spec, seed, count))
        .map_err(bad)?;
    Ok(mazes
        .into_iter()
        .enumerate()
        .map(|(k, g)| {
            // Named by its file's stem, as the command names it.
            let stem = rf_homing::frontend::generate::file_stem(kind, seed, k);
            let mut maze = g.maze;
            maze.name.clone_from(&stem);
            PyMaze {
                named: NamedMaze {
                    stem,
                    maze: Arc::new(maze),
                },
            }
        })
        .collect())
}

/// Mazes from a Python argument: one reference or maze, or a list of them.
pub(crate) fn mazes_from(obj: &Bound<'_, PyAny>) -> PyResult<Vec<NamedMaze>> {
    if let Ok(m) = obj.cast::<PyMaze>() {
        return Ok(vec![m.get().named.clone()]);
    }
    if let Ok(s) = obj.extract::<String>() {
        return expand_maze_refs(&[s], None).map_err(bad);
    }
    if let Ok(p) = obj.extract::<PathBuf>() {
        return expand_maze_refs(&[p.display().to_string()], None).map_err(bad);
    }
    let mut out = Vec::new();
    for item in obj.try_iter()? {
        out.extend(mazes_from(&item?)?);
    }
    Ok(out)
}
