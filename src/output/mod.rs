//! What an experiment's event stream becomes: results on disk (`summary.json`, controllers, `history.csv`), the Markdown report and its figures, and the Rerun recording; and controllers exported for a robot (C, ONNX).

pub mod archive_file;
pub mod checkpoint;
pub mod controller_file;
pub mod controllers;
pub mod export;
pub mod figures;
pub mod files;
pub mod legacy;
pub mod qd_figures;
pub mod render;
pub mod report;
pub mod rerun_log;
pub mod results;
mod run_writer;
pub mod style;
pub mod summary;
pub mod svg;
pub mod sweep_report;
