//! The `rf-homing` binary: a thin shell over the library (GUI, headless mode, maze checks).

use std::process::ExitCode;

use clap::Parser;
use rf_homing::cli::{Cli, Command};

fn main() -> ExitCode {
    let cli = Cli::parse();
    match &cli.command {
        Some(Command::CheckMaze { files }) => check_mazes(files),
        None if cli.headless => ExitCode::from(rf_homing::headless::run(&cli) as u8),
        None => rf_homing::gui::run_native(cli),
    }
}

fn check_mazes(files: &[std::path::PathBuf]) -> ExitCode {
    let mut bad = 0;
    for (path, result) in files.iter().zip(rf_homing::maze::check_files(files)) {
        match result {
            Ok(maze) => println!(
                "ok: {} ({}: {} obstacles)",
                path.display(),
                maze.name,
                maze.obstacles.len()
            ),
            Err(e) => {
                bad += 1;
                eprintln!("error: {e}");
            }
        }
    }
    if bad == 0 {
        ExitCode::SUCCESS
    } else {
        eprintln!("{bad} of {} maze files are bad", files.len());
        ExitCode::from(1)
    }
}
