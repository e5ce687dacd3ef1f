//! The evolution controller driven through its commands, with no window.

#![allow(clippy::expect_used)] // a panic is how a test reports failure

use super::*;
use crate::experiment::config::Overrides;
use crate::experiment::records::ControllerKey;

fn tiny() -> ExperimentConfig {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/tiny.toml");
    let mut e = Experiment::load(Some(&path), &Overrides::default()).expect("tiny.toml");
    e.config.robustness.enabled = false;
    e.config.runs = 1;
    e.config
}

/// Polls the controller as the frames would, until `done` holds.
fn poll_until(
    c: &mut EvolutionController,
    error: &mut Option<String>,
    done: impl Fn(&EvolutionController) -> bool,
) -> Vec<Command> {
    let start = std::time::Instant::now();
    let mut follow = Vec::new();
    while !done(c) {
        assert!(start.elapsed().as_secs() < 120, "timed out");
        follow.extend(c.poll(0, error));
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    follow
}

#[test]
fn the_evolution_commands_run_select_guard_and_reset_an_experiment_without_a_window() {
    let mut settings = Settings {
        config: tiny(),
        ..Settings::default()
    };
    let mut error = None;
    let wake = super::super::no_wake();
    let mut c = EvolutionController::new(None, &settings.config);
    assert!(
        c.maze().is_some(),
        "the settings' maze is shown before anything runs"
    );
    // A TOML file that is not there: an error naming it, the settings kept.
    settings.config_path = "/nonexistent/rf-homing.toml".to_owned();
    let mut cx = EvolutionContext {
        settings: &mut settings,
        error: &mut error,
        wake: &wake,
    };
    let e = c
        .handle(EvolutionCommand::LoadConfig { discard: false }, &mut cx)
        .expect_err("no such file");
    assert!(e.contains("/nonexistent/rf-homing.toml"), "{e}");
    assert_eq!(cx.settings.config, tiny());
    // Start, then poll until it ends, as the frames do.
    c.handle(EvolutionCommand::Start, &mut cx).expect("starts");
    assert!(c.is_running());
    assert_eq!(c.status_line(), "Evolving…");
    poll_until(&mut c, &mut error, |c| !c.is_running());
    c.poll(0, &mut error);
    assert_eq!(error, None);
    assert!(c.status.starts_with("Finished"), "{}", c.status);
    assert_eq!(c.progress(&settings).1, "3/3 generations");
    // Selecting a front controller replays it; an unknown one is refused.
    let key = c.view.all_fronts()[0].key;
    let mut cx = EvolutionContext {
        settings: &mut settings,
        error: &mut error,
        wake: &wake,
    };
    let follow = c
        .handle(EvolutionCommand::Select(key), &mut cx)
        .expect("selects");
    assert!(matches!(
        follow.as_slice(),
        [Command::Replay(ReplayCommand::Selected)]
    ));
    assert_eq!(c.selected.as_ref().map(|s| s.key), Some(key));
    let unknown = ControllerKey { run: 5, id: 1 };
    assert!(
        c.handle(EvolutionCommand::Select(unknown), &mut cx)
            .is_err()
    );
    // The experiment evolved here is kept only here: Start, Step and Reset ask first.
    for command in [
        EvolutionCommand::Start,
        EvolutionCommand::Step,
        EvolutionCommand::Reset,
    ] {
        assert!(
            c.confirmation_for(&command, cx.settings).is_some(),
            "{command:?}"
        );
    }
    assert!(
        c.confirmation_for(&EvolutionCommand::Pause, cx.settings)
            .is_none()
    );
    // Reset forgets it, the selection and the replay of it.
    let follow = c.handle(EvolutionCommand::Reset, &mut cx).expect("resets");
    assert!(matches!(
        follow.as_slice(),
        [Command::Replay(ReplayCommand::Clear)]
    ));
    assert!(c.view.all_fronts().is_empty() && c.selected.is_none());
    assert!(
        c.confirmation_for(&EvolutionCommand::Start, cx.settings)
            .is_none()
    );
}
