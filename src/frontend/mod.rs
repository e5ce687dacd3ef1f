//! The two front-ends over one session: the command line with headless mode, and the GUI workbench (with the `gui` feature, on by default).

pub mod cli;
pub mod cluster;
pub mod console;
pub mod evaluate;
pub mod export;
pub mod generate;
#[cfg(feature = "gui")]
pub mod gui;
pub mod headless;
