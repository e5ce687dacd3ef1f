//! The tabs' controllers — evolution, evaluation, replay, editor — each owning its runtime state and running its own commands after the frame; none holds an egui context, so each is driven through its commands in unit tests without a window.

pub mod editor;
pub mod evaluation;
pub mod evolution;
pub mod replay;

use std::sync::Arc;
use std::time::Duration;

/// Asks the UI for a frame within the duration given (the app's `request_repaint_after`;
/// nothing in tests): what background threads call when they have something to show.
pub type Wake = Arc<dyn Fn(Duration) + Send + Sync>;

/// A [`Wake`] that wakes nothing (tests, a window not yet open).
pub fn no_wake() -> Wake {
    Arc::new(|_| {})
}
