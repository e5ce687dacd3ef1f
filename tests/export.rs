//! Controllers exported for a robot: the C export, compiled by the system's C compiler, gives the Rust network's outputs to the last bit on 10,000 inputs recorded in real episodes, for every network kind; the `export` command writes C and ONNX files.

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test reports failure

mod common;

use std::path::Path;
use std::process::Command;
use std::sync::Arc;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rf_homing::experiment::bundled::PAPER_MAZES;
use rf_homing::experiment::records::{ControllerKey, FrontController, Origin, Score};
use rf_homing::experiment::task::robot_model;
use rf_homing::model::ann::{MAX_HIDDEN, NUM_INPUTS};
use rf_homing::model::brain::{BrainController, NetworkKind};
use rf_homing::model::evo::Genome;
use rf_homing::model::maze::Maze;
use rf_homing::model::robot::NoiseConfig;
use rf_homing::model::sim::{
    BraitenbergAvoider, Controller, Episode, Observation, WallFollower, WallSide, WheelSpeeds,
};
use rf_homing::output::export::{ExportFormat, NetworkParams, export_controller};

/// Inputs recorded per network: the issue's 10,000.
const RECORDED_STEPS: usize = 10_000;

/// Keeps what a driver's sensors read at each step.
struct Recorder {
    driver: Box<dyn Controller>,
    inputs: Vec<[f64; NUM_INPUTS]>,
}

impl Controller for Recorder {
    fn wheel_speeds(&mut self, observation: &Observation) -> WheelSpeeds {
        self.inputs.push(observation.network_inputs());
        self.driver.wheel_speeds(observation)
    }
}

/// A controller of `kind` whose genes are drawn from `seed`, `on` hidden neurons switched on.
fn controller(kind: NetworkKind, direct: bool, on: usize, seed: u64) -> FrontController {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let reals = (0..kind.num_reals_with(direct))
        .map(|_| rng.random_range(-3.0..3.0))
        .collect();
    let mut bits = vec![false; MAX_HIDDEN];
    while bits.iter().filter(|&&b| b).count() < on {
        bits[rng.random_range(0..MAX_HIDDEN)] = true;
    }
    let mut c = FrontController::new(
        ControllerKey { run: 0, id: seed },
        0,
        0,
        Score {
            f1: 0.0,
            hidden_neurons: on,
            novelty: None,
        },
        Genome { reals, bits },
        kind,
        Origin::default(),
    )
    .expect("genome");
    c.score.hidden_neurons = c.network.active_hidden();
    c
}

/// 10,000 inputs of real episodes — wall followers (left and right in turn) and the
/// Braitenberg avoider in the bundled mazes, with noise — each with whether an episode starts
/// there.
fn recorded_inputs() -> Vec<(bool, [f64; NUM_INPUTS])> {
    let model = robot_model(NoiseConfig::default());
    let mazes: Vec<Arc<Maze>> = PAPER_MAZES
        .iter()
        .map(|m| Arc::new(Maze::from_json_str(m.json, Path::new(m.stem)).expect("maze")))
        .collect();
    let mut out = Vec::with_capacity(RECORDED_STEPS);
    let mut episode = 0;
    while out.len() < RECORDED_STEPS {
        let driver: Box<dyn Controller> = match episode % 3 {
            0 => Box::new(WallFollower::new(10.0, WallSide::Left)),
            1 => Box::new(WallFollower::new(10.0, WallSide::Right)),
            _ => Box::new(BraitenbergAvoider::new(10.0)),
        };
        let mut rec = Recorder {
            driver,
            inputs: Vec::new(),
        };
        let mut e = Episode::new(&mazes[episode % mazes.len()], &model, 1000 + episode as u64);
        while !e.is_done() && out.len() + rec.inputs.len() < RECORDED_STEPS {
            e.step(&mut rec);
        }
        out.extend(rec.inputs.into_iter().enumerate().map(|(k, x)| (k == 0, x)));
        episode += 1;
    }
    out
}

/// The Rust network's outputs on the recorded inputs, its state cleared where an episode
/// starts.
fn rust_outputs(c: &FrontController, steps: &[(bool, [f64; NUM_INPUTS])]) -> Vec<[f64; 2]> {
    let mut driver: BrainController = c.network.controller(10.0);
    steps
        .iter()
        .map(|(start, x)| {
            if *start {
                driver = c.network.controller(10.0);
            }
            driver.think(x).1
        })
        .collect()
}

fn cc() -> String {
    std::env::var("CC").unwrap_or_else(|_| "cc".to_owned())
}

/// Exports `c` to C, compiles it with a harness that replays `steps`, and gives its outputs.
fn c_outputs(
    c: &FrontController,
    steps: &[(bool, [f64; NUM_INPUTS])],
    dir: &Path,
) -> Vec<[f64; 2]> {
    let name = "ctl";
    export_controller(c, ExportFormat::C, dir, name, "a test").expect("export");
    let harness = format!(
        r#"#include <stdio.h>
#include "{name}.h"
int main(int argc, char **argv)
{{
    FILE *in, *out;
    double rec[10], o[2];
    {name}_state state;
    if (argc != 3) return 2;
    in = fopen(argv[1], "rb");
    out = fopen(argv[2], "wb");
    if (!in || !out) return 3;
    {name}_reset(&state);
    while (fread(rec, sizeof(double), 10, in) == 10) {{
        if (rec[0] != 0.0) {name}_reset(&state);
        {name}_step(rec + 1, &state, o);
        fwrite(o, sizeof(double), 2, out);
    }}
    fclose(in);
    fclose(out);
    return 0;
}}
"#
    );
    std::fs::write(dir.join("harness.c"), harness).unwrap();
    let exe = dir.join("harness");
    // The system's C compiler (cc), which must build it.
    common::succeeds(
        Command::new(cc())
            .args([
                "-std=c99",
                "-pedantic",
                "-Wall",
                "-Wextra",
                "-Werror",
                "-O2",
                "-ffp-contract=off",
                "-o",
            ])
            .arg(&exe)
            .arg(dir.join("harness.c"))
            .arg(dir.join(format!("{name}.c")))
            .arg("-lm"),
    );
    let input: Vec<u8> = steps
        .iter()
        .flat_map(|(reset, x)| {
            std::iter::once(if *reset { 1.0 } else { 0.0 })
                .chain(x.iter().copied())
                .flat_map(f64::to_le_bytes)
                .collect::<Vec<u8>>()
        })
        .collect();
    std::fs::write(dir.join("in.bin"), input).unwrap();
    common::succeeds(
        Command::new(&exe)
            .arg(dir.join("in.bin"))
            .arg(dir.join("out.bin")),
    );
    let bytes = std::fs::read(dir.join("out.bin")).unwrap();
    bytes
        .chunks_exact(16)
        .map(|b| {
            [
                f64::from_le_bytes(b[..8].try_into().unwrap()),
                f64::from_le_bytes(b[8..].try_into().unwrap()),
            ]
        })
        .collect()
}

#[test]
fn c_exports_of_every_network_kind_give_the_rust_outputs_bit_for_bit_on_recorded_episodes() {
    let cases = [
        ("feed-forward", NetworkKind::FeedForward, false, 5),
        (
            "feed-forward, one neuron",
            NetworkKind::FeedForward,
            false,
            1,
        ),
        (
            "feed-forward, no neuron",
            NetworkKind::FeedForward,
            false,
            0,
        ),
        ("Elman", NetworkKind::Recurrent, false, 6),
        ("Elman with direct links", NetworkKind::Recurrent, true, 4),
        ("CTRNN", NetworkKind::Ctrnn, false, 7),
        ("CTRNN with direct links", NetworkKind::Ctrnn, true, 3),
        (
            "CTRNN, no neuron, direct links",
            NetworkKind::Ctrnn,
            true,
            0,
        ),
    ];
    let steps = recorded_inputs();
    assert_eq!(steps.len(), RECORDED_STEPS);
    let near_walls = steps
        .iter()
        .filter(|(_, x)| x[..8].iter().any(|&v| v > 0.0))
        .count();
    let hearing = steps.iter().filter(|(_, x)| x[8] > 0.0).count();
    assert!(
        near_walls > 1000 && hearing > 100,
        "the episodes meet walls ({near_walls} steps) and hear the emitter ({hearing})"
    );
    for (k, (what, kind, direct, on)) in cases.into_iter().enumerate() {
        let c = controller(kind, direct, on, 40 + k as u64);
        assert_eq!(c.network.active_hidden(), on, "{what}");
        let want = rust_outputs(&c, &steps);
        let dir = common::scratch(&format!("c-{k}"));
        let got = c_outputs(&c, &steps, &dir);
        assert_eq!(got.len(), steps.len(), "{what}");
        for (i, (want, got)) in want.iter().zip(&got).enumerate() {
            assert!(
                want[0].to_bits() == got[0].to_bits() && want[1].to_bits() == got[1].to_bits(),
                "{what}: step {i}: Rust {want:?}, C {got:?}"
            );
        }
    }
}

#[test]
fn the_exported_parameters_are_the_networks_own() {
    for (kind, direct) in [
        (NetworkKind::FeedForward, false),
        (NetworkKind::Recurrent, true),
        (NetworkKind::Ctrnn, false),
    ] {
        let c = controller(kind, direct, 6, 7);
        let p = NetworkParams::of(&c).expect("params");
        assert_eq!(p.hidden.len(), 6);
        for (n, h) in p.hidden.iter().enumerate() {
            assert!(c.network.is_active(h.index));
            for j in 0..NUM_INPUTS {
                assert_eq!(h.w_in[j], c.network.weight_in(h.index, j));
            }
            for o in 0..2 {
                assert_eq!(p.w_out[o][n], c.network.weight_out(o, h.index));
            }
            for (m, other) in p.hidden.iter().enumerate() {
                if let Some(w) = c.network.weight_recurrent(h.index, other.index) {
                    assert_eq!(h.w_recurrent[m], w);
                }
            }
            if let Some(tau) = c.network.time_constant_steps(h.index) {
                assert!((h.rate.recip() - tau).abs() < 1e-9 * tau);
            }
        }
        assert_eq!(p.w_direct.is_some(), c.network.has_direct_links());
        if let Some(d) = p.w_direct {
            assert_eq!(Some(d[1][3]), c.network.weight_direct(1, 3));
        }
    }
}

#[test]
fn the_export_command_writes_c_and_onnx_and_refuses_a_bad_controller() {
    let dir = common::scratch("cli");
    let file = common::repo("tests/data/fuzz/seeds/controller-v2.json");
    let out = common::succeeds(
        common::bin()
            .args(["export"])
            .arg(&file)
            .args(["--to", "c", "--out"])
            .arg(&dir),
    );
    let printed = String::from_utf8_lossy(&out.stdout);
    assert!(
        printed.contains("controller_v2.c") && printed.contains("controller_v2.h"),
        "{printed}"
    );
    let header = std::fs::read_to_string(dir.join("controller_v2.h")).unwrap();
    for fact in [
        "controller_v2_step",
        "0.032",
        "1023",
        "(2 * output - 1) * 10 rad/s",
        "CONTROLLER_V2_STATE_SIZE",
    ] {
        assert!(header.contains(fact), "the header says {fact}");
    }
    common::succeeds(
        common::bin()
            .args(["export"])
            .arg(&file)
            .args(["--to", "onnx", "--name", "robot", "--out"])
            .arg(&dir),
    );
    let model = std::fs::read(dir.join("robot.onnx")).unwrap();
    assert!(model.len() > 1000 && model.windows(9).any(|w| w == b"state_out"));
    let bad = common::bin()
        .args(["export", "Cargo.toml", "--to", "c", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2), "bad input exits 2");
    let bad_name = common::bin()
        .args(["export"])
        .arg(&file)
        .args(["--to", "c", "--name", "9lives", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(bad_name.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad_name.stderr).contains("C identifier"));
}

#[test]
fn a_kheperax_policy_is_refused_by_name_not_misread_as_a_khepera_network() {
    let kind = NetworkKind::KheperaxMlp;
    let c = FrontController::new(
        ControllerKey { run: 0, id: 1 },
        0,
        0,
        Score {
            f1: 0.0,
            hidden_neurons: 0,
            novelty: None,
        },
        Genome {
            reals: vec![0.1; kind.num_reals()],
            bits: Vec::new(),
        },
        kind,
        Origin::default(),
    )
    .expect("a Kheperax genome");
    let dir = common::scratch("kheperax-export");
    for format in [ExportFormat::C, ExportFormat::Onnx] {
        let refused = export_controller(&c, format, &dir, "policy", "a test")
            .expect_err("a Kheperax policy has no Khepera export");
        assert!(refused.to_string().contains("Kheperax"), "{refused}");
    }
    assert!(
        std::fs::read_dir(&dir).map_or(true, |mut d| d.next().is_none()),
        "nothing is written"
    );
}
