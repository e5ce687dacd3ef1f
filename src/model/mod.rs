//! The model cores, plain libraries with no I/O beyond parsing and no UI: mazes, the robot, random streams, the simulation, the controller network and the evolution.

pub mod ann;
pub mod bounds;
pub mod brain;
pub mod evo;
pub mod input;
pub mod kheperax;
pub mod maze;
pub mod recurrent;
pub mod rng;
pub mod robot;
pub mod sim;
