//! Writes the runs' checkpoint files on a background thread, a run's newer checkpoint replacing one not yet written, so that no generation waits for the JSON or the disk; errors come back to the run that wrote.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::{Arc, Condvar, Mutex, MutexGuard, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crate::experiment::runner::{CheckpointWriteError, RunCheckpoint};

/// Turns a run's checkpoint into the bytes of its file (the checkpoint writer's format).
pub(super) type Encode = dyn Fn(&RunCheckpoint) -> std::io::Result<Vec<u8>> + Send + Sync;

/// Writes the bytes of a file under its final name (atomically).
pub(super) type Write = dyn Fn(&PathBuf, &[u8]) -> Result<(), CheckpointWriteError> + Send + Sync;

/// What the thread and the runs share.
#[derive(Default)]
struct State {
    /// The newest checkpoint of each run not yet taken by the thread, and its file.
    pending: BTreeMap<usize, (PathBuf, RunCheckpoint)>,
    /// The run whose checkpoint the thread is writing now.
    writing: Option<usize>,
    /// The first failure of each run's writes, until the run hears of it.
    failed: BTreeMap<usize, CheckpointWriteError>,
    /// When each run's last checkpoint was queued.
    queued_at: BTreeMap<usize, Instant>,
    /// No more checkpoints: the thread ends once `pending` is empty.
    closed: bool,
}

struct Shared {
    state: Mutex<State>,
    /// Signalled when a checkpoint is queued or the writer closes.
    work: Condvar,
    /// Signalled when the thread finishes a checkpoint.
    written: Condvar,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

/// The background writer of run checkpoints (one thread for every run of an experiment).
pub(super) struct RunWriter {
    shared: Arc<Shared>,
    thread: Option<JoinHandle<()>>,
}

impl RunWriter {
    /// Starts the thread; each checkpoint is encoded by `encode` and written by `write`.
    pub(super) fn start(encode: Box<Encode>, write: Box<Write>) -> std::io::Result<Self> {
        let shared = Arc::new(Shared {
            state: Mutex::new(State::default()),
            work: Condvar::new(),
            written: Condvar::new(),
        });
        let thread = {
            let shared = shared.clone();
            std::thread::Builder::new()
                .name("rf-homing-checkpoints".into())
                .spawn(move || write_until_closed(&shared, &*encode, &*write))?
        };
        Ok(Self {
            shared,
            thread: Some(thread),
        })
    }

    /// Queues a run's checkpoint for `path`, in place of any of the run's not yet written.
    ///
    /// # Errors
    /// An earlier write of this run's that failed (once: the run is then expected to stop).
    pub(super) fn queue(
        &self,
        path: PathBuf,
        checkpoint: RunCheckpoint,
    ) -> Result<(), CheckpointWriteError> {
        let run = checkpoint.run;
        let mut state = self.shared.lock();
        if let Some(e) = state.failed.remove(&run) {
            return Err(e);
        }
        state.pending.insert(run, (path, checkpoint));
        state.queued_at.insert(run, Instant::now());
        drop(state);
        self.shared.work.notify_one();
        Ok(())
    }

    /// Whether the run has queued no checkpoint yet, or none for `interval`.
    pub(super) fn due(&self, run: usize, interval: Duration) -> bool {
        self.shared
            .lock()
            .queued_at
            .get(&run)
            .is_none_or(|at| at.elapsed() >= interval)
    }

    /// Waits until the run's last queued checkpoint is on disk.
    ///
    /// # Errors
    /// A write of this run's that failed.
    pub(super) fn flush(&self, run: usize) -> Result<(), CheckpointWriteError> {
        let mut state = self.shared.lock();
        while state.pending.contains_key(&run) || state.writing == Some(run) {
            state = self
                .shared
                .written
                .wait(state)
                .unwrap_or_else(PoisonError::into_inner);
        }
        state.failed.remove(&run).map_or(Ok(()), Err)
    }
}

impl Drop for RunWriter {
    /// Writes what is queued, then ends the thread.
    fn drop(&mut self) {
        self.shared.lock().closed = true;
        self.shared.work.notify_one();
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// The thread: takes the lowest run's pending checkpoint, writes it, and again, until closed
/// with nothing pending.
fn write_until_closed(shared: &Shared, encode: &Encode, write: &Write) {
    let mut state = shared.lock();
    loop {
        let Some((run, (path, checkpoint))) = state.pending.pop_first() else {
            if state.closed {
                return;
            }
            state = shared
                .work
                .wait(state)
                .unwrap_or_else(PoisonError::into_inner);
            continue;
        };
        state.writing = Some(run);
        drop(state);
        // A panic in the encoder or the writer is the run's failed write, not a thread gone
        // with `writing` still set (which `flush` would wait on for ever).
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            encode(&checkpoint)
                .map_err(|source| CheckpointWriteError {
                    path: path.clone(),
                    source,
                })
                .and_then(|bytes| write(&path, &bytes))
        }))
        .unwrap_or_else(|_| {
            Err(CheckpointWriteError {
                path: path.clone(),
                source: std::io::Error::other("the checkpoint writer panicked"),
            })
        });
        state = shared.lock();
        state.writing = None;
        if let Err(e) = outcome {
            state.failed.entry(run).or_insert(e);
        }
        shared.written.notify_all();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::evo::EngineState;

    fn checkpoint(run: usize, generation: usize) -> RunCheckpoint {
        RunCheckpoint {
            run,
            seed: 1,
            engine: EngineState {
                generation: Some(generation),
                ..EngineState::default()
            },
            history: Vec::new(),
            hall_of_fame: Vec::new(),
        }
    }

    /// The (run, generation) of every checkpoint written, in order.
    type Log = Arc<Mutex<Vec<(usize, usize)>>>;

    /// A writer whose files are a log of (run, generation) and whose writes to run 1 fail.
    fn logging() -> (RunWriter, Log) {
        let log = Arc::new(Mutex::new(Vec::new()));
        let written = log.clone();
        let writer = RunWriter::start(
            Box::new(
                |c| Ok(format!("{} {}", c.run, c.engine.generation.unwrap_or(0)).into_bytes()),
            ),
            Box::new(move |path, bytes| {
                let text = String::from_utf8_lossy(bytes).into_owned();
                let (run, generation) = text.split_once(' ').expect("two numbers");
                if run == "1" {
                    return Err(CheckpointWriteError {
                        path: path.clone(),
                        source: std::io::Error::other("no room"),
                    });
                }
                std::thread::sleep(std::time::Duration::from_millis(2));
                written
                    .lock()
                    .unwrap()
                    .push((run.parse().unwrap(), generation.parse().unwrap()));
                Ok(())
            }),
        )
        .expect("thread");
        (writer, log)
    }

    #[test]
    fn the_last_checkpoint_of_a_run_is_written_after_a_flush_and_older_ones_may_be_skipped() {
        let (writer, log) = logging();
        for g in 0..50 {
            writer
                .queue(PathBuf::from("run0.json"), checkpoint(0, g))
                .expect("queued");
        }
        writer.flush(0).expect("written");
        let written = log.lock().unwrap().clone();
        assert_eq!(written.last(), Some(&(0, 49)), "the newest is on disk");
        assert!(
            written.windows(2).all(|w| w[0].1 < w[1].1),
            "in order, none twice: {written:?}"
        );
        assert!(written.len() < 50, "a queued checkpoint was replaced");
    }

    #[test]
    fn a_run_is_due_a_checkpoint_at_first_and_again_only_once_the_interval_has_passed() {
        let (writer, _log) = logging();
        let interval = std::time::Duration::from_millis(200);
        assert!(writer.due(0, interval), "a run that has saved nothing");
        writer
            .queue(PathBuf::from("run0.json"), checkpoint(0, 0))
            .expect("queued");
        assert!(!writer.due(0, interval), "just saved");
        assert!(writer.due(2, interval), "another run keeps its own clock");
        std::thread::sleep(interval);
        assert!(writer.due(0, interval), "the interval has passed");
        assert!(writer.due(0, std::time::Duration::ZERO));
    }

    #[test]
    fn a_writer_that_panics_fails_the_write_instead_of_hanging_the_flush() {
        let writer = RunWriter::start(
            Box::new(|_| Ok(Vec::new())),
            Box::new(|_, _| panic!("a bug in the writer")),
        )
        .expect("thread");
        writer
            .queue(PathBuf::from("run0.json"), checkpoint(0, 0))
            .expect("queued");
        let e = writer.flush(0).expect_err("the panic is the run's failure");
        assert!(e.source.to_string().contains("panicked"), "{e}");
    }

    #[test]
    fn a_failed_write_is_reported_to_its_own_run_once() {
        let (writer, log) = logging();
        writer
            .queue(PathBuf::from("run1.json"), checkpoint(1, 0))
            .expect("queued");
        writer
            .queue(PathBuf::from("run0.json"), checkpoint(0, 0))
            .expect("queued");
        writer.flush(0).expect("run 0 is not run 1's failure");
        let e = writer.flush(1).expect_err("run 1's write failed");
        assert_eq!(e.path, PathBuf::from("run1.json"));
        assert!(writer.flush(1).is_ok(), "reported once");
        writer
            .queue(PathBuf::from("run0.json"), checkpoint(0, 1))
            .expect("queued");
        drop(writer);
        assert_eq!(
            log.lock().unwrap().last(),
            Some(&(0, 1)),
            "dropping the writer writes what is queued"
        );
    }
}
