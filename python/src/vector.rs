//! What the two vector environments' backends (`VecHomingSim`, `VecKheperaxSim`) share: NumPy buffers read and written, and every robot reset, stepped or run at constant wheels in Rust with the GIL released.

use pyo3::buffer::PyBuffer;
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::bad;

/// The wheel commands a robot takes a step: left, right.
pub(crate) const WHEELS: usize = 2;

/// A buffer's element type as NumPy names it, for the error messages.
pub(crate) trait Named: pyo3::buffer::Element + Copy + Default {
    /// `float64`, `float32`.
    const NAME: &'static str;
}

impl Named for f64 {
    const NAME: &'static str = "float64";
}

impl Named for f32 {
    const NAME: &'static str = "float32";
}

/// `n` values read from a buffer (a C-ordered NumPy array of `T`).
pub(crate) fn read<T: Named>(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    n: usize,
    what: &str,
) -> PyResult<Vec<T>> {
    let buf = PyBuffer::<T>::get(obj)
        .map_err(|e| bad(format!("{what} must be a buffer of {}: {e}", T::NAME)))?;
    if buf.item_count() != n {
        return Err(bad(format!(
            "{what} needs {n} {} values, got {}",
            T::NAME,
            buf.item_count()
        )));
    }
    let mut v = vec![T::default(); n];
    buf.copy_to_slice(py, &mut v)?;
    Ok(v)
}

/// `values` written into a writable buffer of as many `T`.
pub(crate) fn write<T: Named>(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    values: &[T],
    what: &str,
) -> PyResult<()> {
    let buf = PyBuffer::<T>::get(obj)
        .map_err(|e| bad(format!("{what} must be a buffer of {}: {e}", T::NAME)))?;
    if buf.item_count() != values.len() || buf.readonly() {
        return Err(bad(format!(
            "{what} must be a writable buffer of {} {} values",
            values.len(),
            T::NAME
        )));
    }
    buf.copy_from_slice(py, values)
}

/// What one step of a robot gave: its next observation (`N` values of `T`), its reward and
/// whether its episode has just ended.
pub(crate) struct Stepped<T, const N: usize> {
    pub(crate) observation: [T; N],
    pub(crate) reward: T,
    pub(crate) truncated: bool,
}

/// One robot's episode as a vector environment steps it, observing `N` values of `T` and
/// taking [`WHEELS`] wheel commands of `T`.
pub(crate) trait Robot<T, const N: usize>: Send {
    /// Whether the episode has ended.
    fn done(&self) -> bool;
    /// What the robot sees now.
    fn observe(&mut self) -> [T; N];
    /// One step with the wheel commands `action`.
    fn step(&mut self, action: [T; WHEELS]) -> Stepped<T, N>;
}

/// The observations [n, N] of `T` in `observations` with the rows `indices` replaced, row `k`
/// by `reset(j, k)` for the `j`th index `k` (each already checked below n).
pub(crate) fn reset_rows<T: Named, const N: usize>(
    py: Python<'_>,
    observations: &Bound<'_, PyAny>,
    n: usize,
    indices: &[usize],
    mut reset: impl FnMut(usize, usize) -> [T; N],
) -> PyResult<()> {
    let mut all = read::<T>(py, observations, N * n, "observations")?;
    for (j, &k) in indices.iter().enumerate() {
        all[N * k..N * (k + 1)].copy_from_slice(&reset(j, k));
    }
    write(py, observations, &all, "observations")
}

/// One step of every robot in `robots` with its row of `actions` ([n, 2] of `T`, each pair
/// first passed to `check` with its robot's index, before any robot moves), in parallel with
/// the GIL released; a robot whose episode has ended stays where it is (reward 0, truncated
/// 1.0). Written: `observations` [n, N] of `T`, `rewards` [n] and `truncated` [n] (1.0 where
/// the episode just ended) of float64.
pub(crate) fn step_all<T, const N: usize, R>(
    py: Python<'_>,
    robots: &mut [R],
    actions: &Bound<'_, PyAny>,
    check: impl Fn(usize, [T; WHEELS]) -> PyResult<()>,
    observations: &Bound<'_, PyAny>,
    rewards: &Bound<'_, PyAny>,
    truncated: &Bound<'_, PyAny>,
) -> PyResult<()>
where
    T: Named + Send + Sync + Into<f64>,
    R: Robot<T, N>,
{
    let a = read::<T>(py, actions, WHEELS * robots.len(), "actions")?;
    for (k, pair) in a.chunks_exact(WHEELS).enumerate() {
        check(k, [pair[0], pair[1]])?;
    }
    let results: Vec<Stepped<T, N>> = py.detach(|| {
        robots
            .par_iter_mut()
            .zip(a.par_chunks_exact(WHEELS))
            .map(|(robot, a)| {
                if robot.done() {
                    return Stepped {
                        observation: robot.observe(),
                        reward: T::default(),
                        truncated: true,
                    };
                }
                robot.step([a[0], a[1]])
            })
            .collect()
    });
    let obs: Vec<T> = results.iter().flat_map(|s| s.observation).collect();
    let rew: Vec<f64> = results.iter().map(|s| s.reward.into()).collect();
    let trunc: Vec<f64> = results
        .iter()
        .map(|s| if s.truncated { 1.0 } else { 0.0 })
        .collect();
    write(py, observations, &obs, "observations")?;
    write(py, rewards, &rew, "rewards")?;
    write(py, truncated, &trunc, "truncated")
}

/// Up to `steps` steps of every robot with all wheels at `action`, in parallel with the GIL
/// released; the steps made.
pub(crate) fn run_constant_all<T, const N: usize, R>(
    py: Python<'_>,
    robots: &mut [R],
    steps: usize,
    action: [T; WHEELS],
) -> usize
where
    T: Copy + Send + Sync,
    R: Robot<T, N>,
{
    py.detach(|| {
        robots
            .par_iter_mut()
            .map(|robot| {
                let mut made = 0;
                while made < steps && !robot.done() {
                    robot.step(action);
                    made += 1;
                }
                made
            })
            .sum()
    })
}
