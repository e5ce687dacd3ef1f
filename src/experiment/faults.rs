//! Fault injection for the fault-tolerance tests: `RF_HOMING_FAULT=panic:RUN:GENERATION` makes run RUN panic right after its generation GENERATION, so that a test can see a run thread's panic end the experiment with an error instead of a hang; `RF_HOMING_FAULT=slow-merge:MS` makes `merge` wait MS milliseconds after each file it writes, so that a test can signal or kill it in the middle.

use std::sync::OnceLock;

/// The environment variable that asks for a fault.
pub const FAULT_ENV: &str = "RF_HOMING_FAULT";

/// A fault a test can ask for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Fault {
    /// A run's thread panics after a generation: (run, generation).
    Panic(usize, usize),
    /// `merge` waits this many milliseconds after each file.
    SlowMerge(u64),
}

/// The fault asked for, parsed once.
fn requested() -> Option<Fault> {
    static FAULT: OnceLock<Option<Fault>> = OnceLock::new();
    *FAULT.get_or_init(|| {
        let v = std::env::var(FAULT_ENV).ok()?;
        if let Some(ms) = v.strip_prefix("slow-merge:") {
            return ms.parse().ok().map(Fault::SlowMerge);
        }
        let mut parts = v.strip_prefix("panic:")?.split(':');
        let run = parts.next()?.parse().ok()?;
        let generation = parts.next()?.parse().ok()?;
        Some(Fault::Panic(run, generation))
    })
}

/// Panics if a test asked this run to fail after this generation.
///
/// # Panics
/// When asked to, by [`FAULT_ENV`].
pub fn after_generation(run: usize, generation: usize) {
    if requested() == Some(Fault::Panic(run, generation)) {
        #[allow(clippy::panic)] // the whole point: a fault, injected on request
        {
            panic!("fault injected by {FAULT_ENV}: run {run} after generation {generation}");
        }
    }
}

/// Waits after a file `merge` wrote, if a test asked it to be slow.
pub fn merge_step() {
    if let Some(Fault::SlowMerge(ms)) = requested() {
        std::thread::sleep(std::time::Duration::from_millis(ms));
    }
}
