//! The experiment layer: configuration, the homing task and the typed vocabulary of its results, the robustness protocol, and the runner that turns runs into one stream of events.

pub mod archive;
pub mod bundled;
pub mod config;
pub mod faults;
pub mod generation;
pub mod mazes;
pub mod paper;
pub mod priority;
pub mod records;
pub mod robustness;
pub mod runner;
pub mod sweep;
pub mod task;
pub mod training;
pub mod validation;
