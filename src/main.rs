//! The `rf-homing` binary: a thin shell over the library (GUI, headless mode, evaluation, maze generation and checks).

use std::process::ExitCode;

use clap::Parser;
use rf_homing::frontend::cli::{Cli, Command};
use rf_homing::frontend::console::Exit;
#[cfg(feature = "gui")]
use rf_homing::frontend::gui;
use rf_homing::frontend::{cluster, evaluate, export, generate, headless};

fn main() -> ExitCode {
    let cli = Cli::parse();
    if cli.command.is_some() || cli.headless {
        // Every command but the window stops cleanly on the first signal (the window keeps the
        // default: a Ctrl-C in its terminal closes it).
        rf_homing::frontend::console::install_signal_handler();
    }
    match &cli.command {
        Some(Command::CheckMaze { files }) => check_mazes(files),
        Some(Command::GenerateMazes(args)) => generate::run(args).code(),
        Some(Command::Evaluate(args)) => evaluate::run(args).code(),
        Some(Command::Merge(args)) => cluster::merge_command(args).code(),
        Some(Command::Sweep(command)) => cluster::sweep(command).code(),
        Some(Command::Export(args)) => export::run(args).code(),
        None if cli.headless => headless::run(&cli).code(),
        None => open_window(&cli),
    }
}

/// The workbench's window.
#[cfg(feature = "gui")]
fn open_window(cli: &Cli) -> ExitCode {
    match cli.launch() {
        Ok(launch) => gui::run_native(launch, cli.out.clone()),
        Err(e) => {
            eprintln!("error: {e}");
            Exit::BadInput.code()
        }
    }
}

/// A build without the `gui` feature has no window: it says so and how to run instead.
#[cfg(not(feature = "gui"))]
fn open_window(_: &Cli) -> ExitCode {
    eprintln!(
        "error: this build of rf-homing has no GUI (it was built without the `gui` feature): run it with --headless, or use a subcommand (evaluate, export, generate-mazes, check-maze, merge, sweep); build with the default features for the workbench"
    );
    Exit::BadInput.code()
}

fn check_mazes(files: &[std::path::PathBuf]) -> ExitCode {
    let mut bad = 0;
    for (path, result) in files.iter().zip(rf_homing::model::maze::check_files(files)) {
        match result {
            Ok(maze) if maze.walls.is_empty() => println!(
                "ok: {} ({}: {} obstacles)",
                path.display(),
                maze.name,
                maze.obstacles.len()
            ),
            Ok(maze) => println!(
                "ok: {} ({}: {} obstacles, {} walls)",
                path.display(),
                maze.name,
                maze.obstacles.len(),
                maze.walls.len()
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
