//! Parity with Kheperax itself: the fixture (`tests/data/kheperax/`, written by Kheperax 0.2.0 through `scripts/kheperax/make_fixture.py`) holds 1000 policies' descriptors and fitnesses in each of its six mazes, and the first policies' every step; the re-implementation must reproduce them.

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test reports failure

mod common;
use common::repo;

use rf_homing::model::kheperax::numerics::xla_sum;
use rf_homing::model::kheperax::{
    Contact, KheperaxWorld, LaserCodegen, Mlp, Pose32, Segment, Stepper, run_episode,
};
use serde_json::Value;

/// The fixture's six mazes, as its `fixture.json` lists them (each one's results are in
/// `fixture_<maze>.json`).
fn mazes() -> Vec<String> {
    let names: Vec<String> = json("fixture")["mazes"]
        .as_array()
        .expect("mazes")
        .iter()
        .map(|m| m.as_str().expect("a maze's name").to_owned())
        .collect();
    assert_eq!(names.len(), 6, "the fixture's mazes: {names:?}");
    names
}

fn json(name: &str) -> Value {
    let text = std::fs::read_to_string(repo(&format!("tests/data/kheperax/{name}.json")))
        .expect("the fixture");
    serde_json::from_str(&text).expect("JSON")
}

fn f32s(v: &Value) -> Vec<f32> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number") as f32)
        .collect()
}

/// The fixture's policies: flat parameter vectors in `ravel_pytree` order.
fn policies() -> Vec<Mlp> {
    json("fixture")["params"]
        .as_array()
        .expect("params")
        .iter()
        .map(|p| {
            let flat: Vec<f64> = f32s(p).into_iter().map(f64::from).collect();
            Mlp::from_params(&flat, &[]).expect("66 parameters")
        })
        .collect()
}

/// A fixture maze's world, from its own list of walls (inside walls and borders, in
/// Kheperax's frame and order).
fn world(doc: &Value) -> KheperaxWorld {
    let walls: Vec<Segment> = doc["walls"]
        .as_array()
        .expect("walls")
        .iter()
        .map(|w| {
            let w = f32s(w);
            Segment {
                x1: w[0],
                y1: w[1],
                x2: w[2],
                y2: w[3],
            }
        })
        .collect();
    let s = &doc["start"];
    let start = Pose32 {
        x: s["x"].as_f64().unwrap() as f32,
        y: s["y"].as_f64().unwrap() as f32,
        angle: s["angle"].as_f64().unwrap() as f32,
    };
    let inside = doc["num_inside_walls"].as_u64().unwrap() as usize;
    let limits = &doc["limits"];
    let mut w = KheperaxWorld::new(
        walls[..inside].to_vec(),
        [
            limits[0][0].as_f64().unwrap() as f32,
            limits[0][1].as_f64().unwrap() as f32,
        ],
        [
            limits[1][0].as_f64().unwrap() as f32,
            limits[1][1].as_f64().unwrap() as f32,
        ],
        start,
    );
    assert_eq!(w.walls(), walls, "the borders in Kheperax's order");
    if !doc["lasers_return_minus_one_if_out_of_range"]
        .as_bool()
        .unwrap()
    {
        w.out_of_range = rf_homing::model::kheperax::world::LASER_RANGE;
    }
    w.laser_codegen = LaserCodegen::for_walls(w.walls().len());
    assert_eq!(
        w.laser_codegen == LaserCodegen::Wide,
        doc["maze"] == "quad_standard",
        "only quad_standard's laser loop is the wide one"
    );
    w
}

#[test]
fn every_fixture_policy_ends_where_kheperax_puts_it_bit_for_bit() {
    let policies = policies();
    for maze in mazes() {
        let doc = json(&format!("fixture_{maze}"));
        let w = world(&doc);
        let results = &doc["results"];
        let (descriptors, fitnesses) = (
            results["descriptor"].as_array().unwrap(),
            f32s(&results["fitness"]),
        );
        let mut exact = 0;
        let mut fit_exact = 0;
        for (k, policy) in policies.iter().enumerate() {
            let out = run_episode(&w, policy, 250, Contact::KheperaxExact, 1);
            let want = f32s(&descriptors[k]);
            if out.descriptor() == [want[0], want[1]] {
                exact += 1;
            }
            if out.fitness.to_bits() == fitnesses[k].to_bits() {
                fit_exact += 1;
            }
        }
        assert_eq!(
            (exact, fit_exact),
            (policies.len(), policies.len()),
            "{maze}: descriptors and fitnesses equal to Kheperax's, bit for bit"
        );
    }
}

#[test]
fn the_first_policies_follow_kheperax_step_by_step() {
    let policies = policies();
    let doc = json("fixture_standard");
    let w = world(&doc);
    for tr in doc["trajectories"].as_array().unwrap() {
        let k = tr["policy"].as_u64().unwrap() as usize;
        let out = run_episode(&w, &policies[k], 250, Contact::KheperaxExact, 1);
        let (xs, ys, angles) = (f32s(&tr["x"]), f32s(&tr["y"]), f32s(&tr["angle"]));
        for (t, pose) in out.trajectory.iter().take(250).enumerate() {
            assert_eq!(
                [pose.x, pose.y, pose.angle],
                [xs[t], ys[t], angles[t]],
                "policy {k}, step {t}"
            );
        }
    }
}

/// How far a final position through the workbench's maze files may be from Kheperax's and
/// still agree: a fiftieth of a 50 × 50 grid's cell (they agree bit for bit; the tolerance is
/// the stated one, so that a build on another CPU without FMA still passes).
const FILE_PARITY_TOLERANCE: f32 = 4e-4;

#[test]
fn through_the_bundled_maze_files_at_least_99_percent_of_policies_agree_in_every_maze() {
    let policies = policies();
    for maze in mazes() {
        let doc = json(&format!("fixture_{maze}"));
        let path = repo(&format!("mazes/kheperax/{}.json", maze.replace('_', "-")));
        let file = rf_homing::model::maze::Maze::load(&path).expect("the maze file loads");
        let w = KheperaxWorld::from_maze(&file);
        assert_eq!(
            w.origin_m,
            if maze.starts_with("quad_") {
                [1.0, 1.0]
            } else {
                [0.0, 0.0]
            },
            "{maze}: the robot computes in Kheperax's frame"
        );
        let descriptors = doc["results"]["descriptor"].as_array().unwrap();
        let (mut within, mut exact) = (0, 0);
        for (k, policy) in policies.iter().enumerate() {
            let out = run_episode(&w, policy, 250, Contact::KheperaxExact, 250);
            let want = f32s(&descriptors[k]);
            let got = out.descriptor();
            if got == [want[0], want[1]] {
                exact += 1;
            }
            if (got[0] - want[0]).abs() <= FILE_PARITY_TOLERANCE
                && (got[1] - want[1]).abs() <= FILE_PARITY_TOLERANCE
            {
                within += 1;
            }
        }
        eprintln!("{maze}: {exact} of 1000 exact, {within} within {FILE_PARITY_TOLERANCE}");
        assert!(
            within * 100 >= 99 * policies.len(),
            "{maze}: only {within} of {} within {FILE_PARITY_TOLERANCE}",
            policies.len()
        );
        assert_eq!(
            exact,
            policies.len(),
            "{maze}: the same frame gives the same bits"
        );
    }
}

#[test]
fn a_stepped_episode_is_the_whole_episode_step_by_step_under_both_contacts() {
    let policies = policies();
    for maze in mazes() {
        let w = std::sync::Arc::new(world(&json(&format!("fixture_{maze}"))));
        for contact in [Contact::KheperaxExact, Contact::Sliding] {
            let (mut stuck, mut slid) = (0, 0);
            for policy in policies.iter().take(100) {
                let whole = run_episode(&w, policy, 250, contact, 1);
                let mut s = Stepper::new(w.clone(), contact);
                let mut rewards = Vec::new();
                let mut blocked = 0;
                for t in 0..250 {
                    assert_eq!(
                        s.pose(),
                        whole.trajectory[t],
                        "{maze} {contact:?}: step {t}"
                    );
                    if t == 249 {
                        assert_eq!(s.pose(), whole.before_last);
                    }
                    let step = s.step(policy.act(&s.observation()));
                    rewards.push(step.reward);
                    blocked += u32::from(step.blocked);
                }
                assert_eq!(s.pose(), whole.final_pose, "{maze} {contact:?}");
                assert_eq!(xla_sum(&rewards).to_bits(), whole.fitness.to_bits());
                assert_eq!(blocked, whole.blocked_steps);
                assert_eq!(s.first_contact_step(), whole.first_contact_step);
                assert_eq!(s.steps(), 250);
                if whole.first_contact_step.is_some() {
                    match contact {
                        Contact::KheperaxExact => stuck += 1,
                        Contact::Sliding => slid += 1,
                    }
                }
            }
            assert!(
                stuck + slid > 0,
                "{maze} {contact:?}: some policies meet a wall, so both branches are tried"
            );
        }
    }
}

/// A run of `config` (kheperax-me or kheperax-mome, small) on `threads` threads under
/// `contact`: each generation's archive metrics and the final population's genes and
/// objectives, as bits.
fn qd_fingerprint(config: &str, contact: Contact, threads: usize) -> Vec<Vec<u64>> {
    use rf_homing::experiment::config::{Experiment, Overrides, TaskSettings};
    use rf_homing::model::evo::Engine;
    let mut e = Experiment::load(
        Some(&repo(&format!("assets/experiments/{config}.toml"))),
        &Overrides::default(),
    )
    .expect(config);
    for p in [&mut e.config.map_elites, &mut e.config.mome] {
        p.batch_size = 96;
        p.initial_population = 96;
    }
    if let TaskSettings::Kheperax(k) = &mut e.config.task {
        k.contact = contact;
    }
    let task = std::sync::Arc::new(rf_homing::experiment::task::homing_task(&e));
    let mut engine = Engine::new(task, e.config.algorithm_config(), 5, threads).expect("engine");
    let mut out = Vec::new();
    for _ in 0..4 {
        let report = engine.step().expect("generation");
        let m = report.archive.expect("an archive").metrics;
        out.push(vec![
            m.evaluations,
            m.filled_cells as u64,
            m.qd_score.to_bits(),
            m.max_fitness.to_bits(),
            m.moqd_score.unwrap_or(0.0).to_bits(),
        ]);
    }
    for i in engine.population() {
        let mut bits: Vec<u64> = i.genome.reals.iter().map(|v| v.to_bits()).collect();
        bits.extend(i.genome.bits.iter().map(|&b| u64::from(b)));
        bits.extend(i.objectives.iter().map(|v| v.to_bits()));
        out.push(bits);
    }
    out
}

#[test]
fn map_elites_and_mome_on_kheperax_give_the_same_bits_on_1_2_and_3_threads() {
    for config in ["kheperax-me", "kheperax-mome"] {
        for contact in [Contact::KheperaxExact, Contact::Sliding] {
            let one = qd_fingerprint(config, contact, 1);
            assert!(one.len() > 4 + 20, "{config}: an archive of some elites");
            for threads in [2, 3] {
                assert_eq!(
                    one,
                    qd_fingerprint(config, contact, threads),
                    "{config}, {contact:?}: 1 and {threads} threads"
                );
            }
        }
    }
}
