//! rf-homing: evolve neural controllers that home a Khepera-like robot in on an RF emitter, with Pareto multi-objective optimisation.
//!
//! The simulation ([`sim`]), the controller ([`ann`]) and the evolution ([`evo`]) are plain
//! libraries with no UI; the experiment runner ([`experiment`]) turns them into one stream of
//! events that the GUI, the Rerun logger and the results writer consume.

pub mod ann;
pub mod bundled;
pub mod cli;
pub mod config;
pub mod evo;
pub mod experiment;
pub mod figures;
pub mod gui;
pub mod headless;
pub mod maze;
pub mod priority;
pub mod report;
pub mod rerun_log;
pub mod results;
pub mod rng;
pub mod robot;
pub mod robustness;
pub mod sim;
pub mod task;
