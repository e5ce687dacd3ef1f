//! The two front-ends over one session: the command line with headless mode, and the GUI workbench.

pub mod cli;
pub mod cluster;
pub mod console;
pub mod evaluate;
pub mod generate;
pub mod gui;
pub mod headless;
