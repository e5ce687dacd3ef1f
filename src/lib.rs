//! rf-homing: evolve neural controllers that home a Khepera-like robot in on an RF emitter, with Pareto multi-objective optimisation.
//!
//! The crate is layered; each folder imports only the ones above it in this list:
//! - [`model`]: the model cores with no I/O and no UI — mazes, the robot, the simulation, the
//!   controller network and the evolution;
//! - [`experiment`]: the experiment layer — configuration, the homing task and its result
//!   vocabulary, the robustness protocol, and the runner that turns runs into one stream of events;
//! - [`output`]: what the stream becomes — results on disk, the report and its figures, the
//!   Rerun recording;
//! - [`session`]: one experiment with its sinks open, shared by both front-ends;
//! - [`frontend`]: the command line and headless mode, and the GUI.

pub mod experiment;
pub mod frontend;
pub mod fuzzing;
pub mod model;
pub mod output;
pub mod session;
