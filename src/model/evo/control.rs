//! Run control between generations: run, pause, single-step and stop, shared by a worker thread and whoever drives it.

use std::sync::{Condvar, Mutex, PoisonError};

/// What the worker is allowed to do next.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunState {
    /// Generations follow one another.
    Running,
    /// Waiting; `steps` more generations may run before pausing again.
    Paused {
        /// Generations granted by Step.
        steps: u32,
    },
    /// Stop after the current generation.
    Stopped,
}

/// A small shared switch: the worker calls [`RunControl::wait_turn`] before each generation.
#[derive(Debug)]
pub struct RunControl {
    state: Mutex<RunState>,
    changed: Condvar,
}

impl Default for RunControl {
    fn default() -> Self {
        Self::new(RunState::Running)
    }
}

impl RunControl {
    /// A switch in the given state.
    pub fn new(state: RunState) -> Self {
        Self {
            state: Mutex::new(state),
            changed: Condvar::new(),
        }
    }

    fn set(&self, f: impl FnOnce(&mut RunState)) {
        let mut s = self.state.lock().unwrap_or_else(PoisonError::into_inner);
        f(&mut s);
        self.changed.notify_all();
    }

    /// Let generations run.
    pub fn run(&self) {
        self.set(|s| {
            if *s != RunState::Stopped {
                *s = RunState::Running;
            }
        });
    }

    /// Pause before the next generation.
    pub fn pause(&self) {
        self.set(|s| {
            if *s == RunState::Running {
                *s = RunState::Paused { steps: 0 };
            }
        });
    }

    /// Run exactly one more generation, then pause.
    pub fn step(&self) {
        self.set(|s| match s {
            RunState::Running => *s = RunState::Paused { steps: 1 },
            RunState::Paused { steps } => *steps += 1,
            RunState::Stopped => {}
        });
    }

    /// Stop for good (after the generation in progress).
    pub fn stop(&self) {
        self.set(|s| *s = RunState::Stopped);
    }

    /// The state now.
    pub fn state(&self) -> RunState {
        *self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Whether [`Self::wait_turn`] would block now (paused, no step asked for).
    pub fn would_wait(&self) -> bool {
        self.state() == RunState::Paused { steps: 0 }
    }

    /// Whether a stop was asked for.
    pub fn is_stopped(&self) -> bool {
        self.state() == RunState::Stopped
    }

    /// Blocks while paused; returns `false` when stopped, `true` when one generation may run.
    pub fn wait_turn(&self) -> bool {
        let mut s = self.state.lock().unwrap_or_else(PoisonError::into_inner);
        loop {
            match *s {
                RunState::Running => return true,
                RunState::Stopped => return false,
                RunState::Paused { steps } if steps > 0 => {
                    *s = RunState::Paused { steps: steps - 1 };
                    return true;
                }
                RunState::Paused { .. } => {
                    s = self.changed.wait(s).unwrap_or_else(PoisonError::into_inner);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_grants_exactly_one_generation_and_stop_ends_the_run() {
        let c = RunControl::new(RunState::Paused { steps: 0 });
        c.step();
        assert!(c.wait_turn());
        assert_eq!(c.state(), RunState::Paused { steps: 0 });
        c.stop();
        assert!(!c.wait_turn());
        c.run();
        assert!(c.is_stopped(), "a stopped run stays stopped");
    }

    #[test]
    fn a_paused_worker_resumes_when_run_is_called() {
        let c = std::sync::Arc::new(RunControl::new(RunState::Paused { steps: 0 }));
        let c2 = c.clone();
        let t = std::thread::Builder::new()
            .name("test-worker".into())
            .spawn(move || c2.wait_turn())
            .expect("spawn");
        std::thread::sleep(std::time::Duration::from_millis(20));
        c.run();
        assert!(t.join().expect("join"));
    }
}
