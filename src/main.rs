//! The `rf-homing` binary: a thin shell over the library (GUI, headless mode, evaluation, maze generation and checks).

use std::process::ExitCode;

use clap::Parser;
use rf_homing::frontend::cli::{Cli, Command};
use rf_homing::frontend::{cluster, evaluate, generate, gui, headless};

fn main() -> ExitCode {
    let cli = Cli::parse();
    match &cli.command {
        Some(Command::CheckMaze { files }) => check_mazes(files),
        Some(Command::GenerateMazes(args)) => ExitCode::from(generate::run(args) as u8),
        Some(Command::Evaluate(args)) => ExitCode::from(evaluate::run(args) as u8),
        Some(Command::Merge(args)) => ExitCode::from(cluster::merge_command(args) as u8),
        Some(Command::Sweep(command)) => ExitCode::from(cluster::sweep(command) as u8),
        None if cli.headless => ExitCode::from(headless::run(&cli) as u8),
        None => match cli.launch() {
            Ok(launch) => gui::run_native(launch, cli.out.clone()),
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(headless::Exit::BadInput as u8)
            }
        },
    }
}

fn check_mazes(files: &[std::path::PathBuf]) -> ExitCode {
    let mut bad = 0;
    for (path, result) in files.iter().zip(rf_homing::model::maze::check_files(files)) {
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
