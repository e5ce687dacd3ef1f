//! Fault injection for the fault-tolerance tests: `RF_HOMING_FAULT=panic:RUN:GENERATION` makes run RUN panic right after its generation GENERATION, so that a test can see a run thread's panic end the experiment with an error instead of a hang.

use std::sync::OnceLock;

/// The environment variable that asks for a fault.
pub const FAULT_ENV: &str = "RF_HOMING_FAULT";

/// The fault asked for, parsed once.
fn requested() -> Option<(usize, usize)> {
    static FAULT: OnceLock<Option<(usize, usize)>> = OnceLock::new();
    *FAULT.get_or_init(|| {
        let v = std::env::var(FAULT_ENV).ok()?;
        let mut parts = v.strip_prefix("panic:")?.split(':');
        let run = parts.next()?.parse().ok()?;
        let generation = parts.next()?.parse().ok()?;
        Some((run, generation))
    })
}

/// Panics if a test asked this run to fail after this generation.
///
/// # Panics
/// When asked to, by [`FAULT_ENV`].
pub fn after_generation(run: usize, generation: usize) {
    if requested() == Some((run, generation)) {
        #[allow(clippy::panic)] // the whole point: a fault, injected on request
        {
            panic!("fault injected by {FAULT_ENV}: run {run} after generation {generation}");
        }
    }
}
