//! The simulation core against geometry: IR readings, the radio, walls that hold, determinism, and the maze files.

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test or a benchmark reports failure

use std::path::{Path, PathBuf};

use rf_homing::model::maze::{Emitter, Maze, StartPose};
use rf_homing::model::rng::{derive_seed, rng_from_seed};
use rf_homing::model::robot::{IrTable, NoiseConfig, RadioModel, RobotModel};
use rf_homing::model::sim::{
    ContactModel, Controller, Episode, Observation, WheelSpeeds, World, run_episode,
};

fn bundled(stem: &str) -> Maze {
    Maze::load(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("mazes/{stem}.json")))
        .expect("bundled maze loads")
}

/// An empty 1 m arena with the robot at a pose.
fn empty_arena_with_robot(x_m: f64, y_m: f64, heading_deg: f64) -> Maze {
    let mut maze = bundled("arena");
    maze.robot_start = StartPose {
        position_m: [x_m, y_m],
        heading_deg,
    };
    maze.emitter = Emitter {
        position_m: [0.05, 0.95],
        range_m: 0.3,
    };
    maze
}

fn quiet_model() -> RobotModel {
    RobotModel {
        noise: NoiseConfig::off(),
        ..RobotModel::default()
    }
}

fn read_sensors(maze: &Maze, model: &RobotModel, seed: u64) -> Observation {
    let world = World::new(maze, &model.geometry, model.control_step_secs);
    let pose = world.robot_pose();
    rf_homing::model::sim::sensors::sense(&world, maze, model, pose, &mut rng_from_seed(seed))
}

#[test]
fn front_ir_readings_follow_the_lookup_table_at_known_distances() {
    let model = quiet_model();
    let table = IrTable::default();
    // Facing the right wall (x = 1) head-on: ds2 and ds3 sit 0.027 m ahead of the centre.
    for gap_m in [0.005, 0.01, 0.02, 0.03, 0.04, 0.049] {
        let x = 1.0 - 0.027 - gap_m;
        let obs = read_sensors(&empty_arena_with_robot(x, 0.5, 0.0), &model, 1);
        let expected = 1023.0 * (1.0 - gap_m / 0.05);
        for k in [2, 3] {
            assert!(
                (obs.ir_raw[k] - expected).abs() < 1.0,
                "gap {gap_m} m: ds{k} read {} but the table says {expected}",
                obs.ir_raw[k]
            );
        }
        // The rear sensors see nothing within 5 cm.
        assert_eq!(obs.ir_raw[6], 0.0);
        assert_eq!(obs.ir_raw[7], 0.0);
    }
    assert_eq!(table.lookup(None).0, 0.0);
}

#[test]
fn angled_ir_sensor_measures_along_its_own_ray() {
    let model = quiet_model();
    // Heading 45°: ds4 looks at −45°, i.e. straight along +x, towards the right wall.
    // ds4 sits at (forward 0.021, left −0.0185) in the robot frame.
    let (s, c) = 45f64.to_radians().sin_cos();
    let sensor_x_offset = c * 0.021 - s * (-0.0185);
    let gap_m = 0.02;
    let x = 1.0 - sensor_x_offset - gap_m;
    let obs = read_sensors(&empty_arena_with_robot(x, 0.5, 45.0), &model, 1);
    let expected = 1023.0 * (1.0 - gap_m / 0.05);
    assert!(
        (obs.ir_raw[4] - expected).abs() < 1.0,
        "ds4 read {} expected {expected}",
        obs.ir_raw[4]
    );
}

#[test]
fn ir_noise_stays_within_the_tables_relative_level() {
    let model = RobotModel::default();
    let gap_m = 0.025;
    let maze = empty_arena_with_robot(1.0 - 0.027 - gap_m, 0.5, 0.0);
    let expected = 1023.0 * 0.5;
    let readings: Vec<f64> = (0..200)
        .map(|s| read_sensors(&maze, &model, s).ir_raw[2])
        .collect();
    let mean = readings.iter().sum::<f64>() / readings.len() as f64;
    let sd =
        (readings.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / readings.len() as f64).sqrt();
    // Relative noise at half range: 0.005 → σ ≈ 2.6 units.
    assert!((mean - expected).abs() < 1.0, "mean {mean}");
    assert!(sd > 1.0 && sd < 5.0, "sd {sd}");
}

#[test]
fn radio_follows_inverse_square_inside_range_and_is_silent_outside() {
    let radio = RadioModel::default();
    assert!((radio.signal(0.25, 0.3) - 16.0).abs() < 1e-9);
    assert!((radio.signal(0.2, 0.3) - 25.0).abs() < 1e-9);
    assert_eq!(radio.signal(0.1, 0.3), 50.0, "capped at 50 within 0.141 m");
    assert_eq!(radio.signal(0.31, 0.3), 1.0, "nothing beyond the range");
    assert_eq!(radio.signal(0.9, 0.3), 1.0);
    assert_eq!(radio.normalise(1.0), 0.0);
    assert_eq!(radio.normalise(50.0), 1.0);
    // Through the sensors: robot 0.2 m from the emitter.
    let mut maze = empty_arena_with_robot(0.5, 0.5, 0.0);
    maze.emitter.position_m = [0.5, 0.7];
    let obs = read_sensors(&maze, &quiet_model(), 3);
    assert!((obs.rf_signal - 25.0).abs() < 1e-6, "S = {}", obs.rf_signal);
    maze.emitter.position_m = [0.5, 0.85];
    assert_eq!(read_sensors(&maze, &quiet_model(), 3).rf_signal, 1.0);
}

/// Random wheel commands, changed every few steps.
struct RandomDriver {
    rng: rf_homing::model::rng::SimRng,
    current: WheelSpeeds,
    steps: u32,
}

impl Controller for RandomDriver {
    fn wheel_speeds(&mut self, _: &Observation) -> WheelSpeeds {
        use rand::RngExt;
        if self.steps.is_multiple_of(10) {
            self.current = WheelSpeeds {
                left_rad_per_s: self.rng.random_range(-12.0..12.0),
                right_rad_per_s: self.rng.random_range(-12.0..12.0),
            };
        }
        self.steps += 1;
        self.current
    }
}

#[test]
fn random_driving_never_leaves_the_arena_nor_sinks_into_obstacles() {
    let model = RobotModel::default();
    let r = model.geometry.body_radius_m;
    let tolerance_m = 0.003;
    for (stem, contact) in ["arena", "o-maze", "t-maze", "8-maze", "s-maze"]
        .into_iter()
        .flat_map(|m| {
            [
                (m, ContactModel::ParryProjection),
                (m, ContactModel::RapierSolver),
            ]
        })
    {
        let maze = bundled(stem);
        for seed in 0..12 {
            let mut driver = RandomDriver {
                rng: rng_from_seed(derive_seed(seed, &[1])),
                current: WheelSpeeds::default(),
                steps: 0,
            };
            let mut episode = Episode::with_contact_model(&maze, &model, seed, contact);
            while !episode.is_done() {
                episode.step(&mut driver);
                let p = episode.pose();
                assert!(
                    p.x_m >= r - tolerance_m
                        && p.x_m <= maze.arena.width_m - r + tolerance_m
                        && p.y_m >= r - tolerance_m
                        && p.y_m <= maze.arena.height_m - r + tolerance_m,
                    "{stem} {contact:?} seed {seed}: robot at ({}, {}) left the arena",
                    p.x_m,
                    p.y_m
                );
                for (i, o) in maze.obstacles.iter().enumerate() {
                    let d = o.distance_to_m([p.x_m, p.y_m]);
                    assert!(
                        d >= r - tolerance_m,
                        "{stem} {contact:?} seed {seed}: robot sank {} m into obstacle {i}",
                        r - d
                    );
                }
            }
        }
    }
}

#[test]
fn same_seed_same_trajectory_other_seed_differs_with_noise() {
    let maze = bundled("o-maze");
    let run = |model: &RobotModel, seed| {
        run_episode(
            &maze,
            model,
            &mut rf_homing::model::sim::BraitenbergAvoider::new(10.0),
            seed,
            4,
        )
    };
    let noisy = RobotModel::default();
    let a = run(&noisy, 11);
    let b = run(&noisy, 11);
    let c = run(&noisy, 12);
    assert_eq!(a, b, "same seed, same episode");
    assert_ne!(
        a.trajectory, c.trajectory,
        "noise makes another seed differ"
    );
    // Without noise the seed does not matter.
    let quiet = quiet_model();
    assert_eq!(run(&quiet, 1).trajectory, run(&quiet, 2).trajectory);
}

#[test]
fn driving_straight_into_a_wall_stops_at_the_wall_and_counts_a_collision() {
    struct Ahead;
    impl Controller for Ahead {
        fn wheel_speeds(&mut self, _: &Observation) -> WheelSpeeds {
            WheelSpeeds {
                left_rad_per_s: 10.0,
                right_rad_per_s: 10.0,
            }
        }
    }
    let model = quiet_model();
    let maze = empty_arena_with_robot(0.5, 0.5, 0.0);
    let out = run_episode(&maze, &model, &mut Ahead, 0, 1);
    let last = out.trajectory.last().copied().expect("trajectory");
    assert!(
        (last.x_m - (1.0 - model.geometry.body_radius_m)).abs() < 0.003,
        "stopped at x = {}",
        last.x_m
    );
    assert_eq!(out.collisions, 1);
    // Full speed ahead until the wall: F1 terms are (1 − i)·1·1·1·1 while i = 0.
    assert!(
        out.fitness_f1 > 0.0 && out.fitness_f1 < 31.25,
        "F1 = {}",
        out.fitness_f1
    );
    assert!(out.reached_at_secs.is_none());
}

#[test]
fn the_baseline_avoider_finds_the_emitter_in_the_arena() {
    let model = RobotModel::default();
    let maze = bundled("arena");
    let reached = (0..10)
        .filter(|&s| {
            run_episode(
                &maze,
                &model,
                &mut rf_homing::model::sim::BraitenbergAvoider::new(10.0),
                s,
                8,
            )
            .reached_at_secs
            .is_some()
        })
        .count();
    assert!(
        reached >= 8,
        "the baseline reached the emitter in {reached}/10 episodes"
    );
}

#[test]
fn every_bundled_maze_loads_and_validates() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("mazes");
    let mut stems = Vec::new();
    for entry in std::fs::read_dir(&dir).expect("mazes/") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "json") {
            let maze = Maze::load(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(maze.problems().is_empty());
            assert!(
                !maze.description.is_empty(),
                "{} says how it follows the paper",
                path.display()
            );
            stems.push(
                path.file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default(),
            );
        }
    }
    stems.sort();
    assert_eq!(stems, ["8-maze", "arena", "o-maze", "s-maze", "t-maze"]);
}

/// The error loading `text` gives, which must name the file.
fn refused(case: &str, text: &str) -> String {
    let path = Path::new("bad/maze.json");
    match Maze::from_json_str(text, path) {
        Ok(_) => panic!("{case}: accepted a bad maze: {text}"),
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.contains("bad/maze.json"),
                "{case}: the error names the file: {msg}"
            );
            msg
        }
    }
}

/// A malformed maze: the O-maze with one edit, and what its error must say.
struct BadMaze {
    /// What is wrong, as a failure names it.
    case: &'static str,
    /// The maze's text.
    text: String,
    /// What the error must say.
    says: &'static str,
}

/// The O-maze with its first `from` replaced by `to` (which must change it).
fn edited(from: &str, to: &str) -> String {
    let good = include_str!("../mazes/o-maze.json");
    let text = good.replacen(from, to, 1);
    assert_ne!(text, good, "the edit of '{from}' changes the maze");
    text
}

/// The O-maze's one obstacle, as its file writes it.
const O_MAZE_OBSTACLE: &str =
    "{ \"center_m\": [0.5, 0.5], \"size_m\": [0.3, 0.3], \"rotation_deg\": 0.0 }";

#[test]
fn malformed_mazes_are_refused_with_messages_naming_file_and_problem() {
    let good = include_str!("../mazes/o-maze.json");
    assert!(Maze::from_json_str(good, Path::new("o.json")).is_ok());
    let many: Vec<String> = (0..201)
        .map(|k| {
            format!(
                "{{ \"center_m\": [{:.3}, 0.5], \"size_m\": [0.001, 0.001] }}",
                0.2 + k as f64 * 0.001
            )
        })
        .collect();
    let cases = [
        BadMaze {
            case: "not JSON",
            text: "{ not json".to_owned(),
            says: "line 1",
        },
        BadMaze {
            case: "an unknown field",
            text: edited("\"name\"", "\"nmae\""),
            says: "unknown field",
        },
        BadMaze {
            case: "a string for a number",
            text: edited("\"width_m\": 1.0", "\"width_m\": \"wide\""),
            says: "invalid type",
        },
        BadMaze {
            case: "a negative width",
            text: edited("\"width_m\": 1.0", "\"width_m\": -1.0"),
            says: "arena.width_m must be from 0.12 to 10 m, got -1",
        },
        BadMaze {
            case: "an obstacle of no height",
            text: edited("\"size_m\": [0.3, 0.3]", "\"size_m\": [0.3, 0.0]"),
            says: "obstacles[0].size_m[1]",
        },
        BadMaze {
            case: "an emitter outside the arena",
            text: edited("\"position_m\": [0.1, 0.9]", "\"position_m\": [1.5, 0.9]"),
            says: "emitter",
        },
        BadMaze {
            case: "a start inside an obstacle",
            text: edited("\"position_m\": [0.9, 0.1]", "\"position_m\": [0.5, 0.5]"),
            says: "overlaps obstacles[0]",
        },
        BadMaze {
            case: "a start against the wall",
            text: edited("\"position_m\": [0.9, 0.1]", "\"position_m\": [0.99, 0.1]"),
            says: "boundary wall",
        },
        BadMaze {
            case: "a start outside the arena",
            text: edited("\"position_m\": [0.9, 0.1]", "\"position_m\": [2.0, 0.1]"),
            says: "outside",
        },
        BadMaze {
            case: "a heading that is not finite",
            text: edited("\"heading_deg\": 315.0", "\"heading_deg\": 1e999"),
            says: "out of range",
        },
        // Bounds on sizes and times, so that no accepted maze can exhaust time or memory.
        BadMaze {
            case: "a time limit beyond its bound",
            text: edited("\"time_limit_secs\": 60.0", "\"time_limit_secs\": 1e300"),
            says: "time_limit_secs must be from 1 to 3600 s",
        },
        BadMaze {
            case: "an arena beyond its bound",
            text: edited("\"width_m\": 1.0", "\"width_m\": 1e6"),
            says: "arena.width_m",
        },
        BadMaze {
            case: "more obstacles than the bound",
            text: edited(O_MAZE_OBSTACLE, &many.join(", ")),
            says: "201 obstacles and walls: at most 200",
        },
        // An obstacle is checked whole, not only its centre.
        BadMaze {
            case: "an obstacle reaching out of the arena",
            text: edited("\"size_m\": [0.3, 0.3]", "\"size_m\": [3.0, 0.3]"),
            says: "obstacles[0] reaches outside",
        },
        // An emitter walled in by obstacles is refused: no way leads into its range.
        BadMaze {
            case: "an emitter walled in",
            text: edited(
                O_MAZE_OBSTACLE,
                "{ \"center_m\": [0.5, 0.6], \"size_m\": [1.0, 0.04] }",
            ),
            says: "cannot be reached",
        },
        BadMaze {
            case: "a recorded way that is not a length",
            text: edited(
                "\"time_limit_secs\": 60.0",
                "\"time_limit_secs\": 60.0, \"shortest_way_m\": -1.0",
            ),
            says: "shortest_way_m must be a length",
        },
    ];
    for c in &cases {
        let msg = refused(c.case, &c.text);
        assert!(
            msg.contains(c.says),
            "{}: the error says '{}': {msg}",
            c.case,
            c.says
        );
    }
}

#[test]
fn free_motion_follows_the_differential_drive_kinematics() {
    struct Constant(WheelSpeeds);
    impl Controller for Constant {
        fn wheel_speeds(&mut self, _: &Observation) -> WheelSpeeds {
            self.0
        }
    }
    let model = quiet_model();
    let g = model.geometry;
    // Straight ahead at half speed for 1 s (31 steps of 32 ms ≈ 0.992 s) in the open.
    let maze = empty_arena_with_robot(0.3, 0.5, 0.0);
    let mut episode = Episode::new(&maze, &model, 0);
    let mut ahead = Constant(WheelSpeeds {
        left_rad_per_s: 5.0,
        right_rad_per_s: 5.0,
    });
    for _ in 0..31 {
        episode.step(&mut ahead);
    }
    let expected_x = 0.3 + 5.0 * g.wheel_radius_m * 31.0 * model.control_step_secs;
    let p = episode.pose();
    assert!(
        (p.x_m - expected_x).abs() < 1e-5 && (p.y_m - 0.5).abs() < 1e-5,
        "{p:?} vs x = {expected_x}"
    );
    // Spinning on the spot: the centre stays, the heading turns at r·(ωR − ωL)/axle.
    let mut spin = Constant(WheelSpeeds {
        left_rad_per_s: -4.0,
        right_rad_per_s: 4.0,
    });
    let mut episode = Episode::new(&maze, &model, 0);
    for _ in 0..10 {
        episode.step(&mut spin);
    }
    let p = episode.pose();
    let turn = g.wheel_radius_m * 8.0 / g.axle_length_m * 10.0 * model.control_step_secs;
    assert!((p.x_m - 0.3).abs() < 1e-6 && (p.y_m - 0.5).abs() < 1e-6);
    assert!(
        (p.heading_rad - turn).abs() < 1e-4,
        "heading {} vs {turn}",
        p.heading_rad
    );
    // And the same drive ends at the wall, through the solver's contacts, not past it.
    let mut episode = Episode::new(&maze, &model, 0);
    let mut full = Constant(WheelSpeeds {
        left_rad_per_s: 10.0,
        right_rad_per_s: 10.0,
    });
    while !episode.is_done() {
        episode.step(&mut full);
    }
    assert!((episode.pose().x_m - (1.0 - g.body_radius_m)).abs() < 0.003);
}

#[test]
fn geodesic_distance_is_straight_in_the_open_and_winds_round_walls() {
    use rf_homing::model::maze::Obstacle;
    use rf_homing::model::maze::geodesic::{DistanceField, GEODESIC_CELL_M};
    let radius = RobotModel::default().geometry.body_radius_m;
    let open = empty_arena_with_robot(0.5, 0.5, 0.0);
    let field = DistanceField::new(&open, radius);
    for p in [[0.5, 0.5], [0.9, 0.1], [0.2, 0.8]] {
        let straight = (p[0] - 0.05_f64).hypot(p[1] - 0.95);
        let d = field.distance_m(p);
        // 8-connected steps overestimate a straight line by at most about 8 %.
        assert!(
            d >= straight - 2.0 * GEODESIC_CELL_M && d <= straight * 1.09 + 2.0 * GEODESIC_CELL_M,
            "{p:?}: {d} vs {straight}"
        );
    }
    // A wall across the way: the distance goes round its end.
    let mut walled = open.clone();
    walled.obstacles.push(Obstacle {
        center_m: [0.5, 0.4],
        size_m: [0.06, 0.8],
        rotation_deg: 0.0,
    });
    let d = DistanceField::new(&walled, radius).distance_m([0.9, 0.1]);
    let round =
        (0.9_f64 - 0.5).hypot(0.8 + radius - 0.1) + (0.5_f64 - 0.05).hypot(0.95 - 0.8 - radius);
    assert!(d >= round - 0.05 && d <= round * 1.15, "{d} vs {round}");
    // The S-maze's way is much longer than the straight line, and finite.
    let s = bundled("s-maze");
    let d = DistanceField::new(&s, radius).distance_m(s.robot_start.position_m);
    assert!(d.is_finite() && d > 2.2, "{d}");
    // A walled-in emitter cannot be reached.
    let mut shut = open.clone();
    shut.obstacles.push(Obstacle {
        center_m: [0.5, 0.75],
        size_m: [1.0, 0.06],
        rotation_deg: 0.0,
    });
    let f = DistanceField::new(&shut, radius);
    assert!(f.distance_m([0.5, 0.3]).is_infinite());
}

#[test]
fn progress_measures_the_share_of_the_way_covered() {
    use rf_homing::model::maze::geodesic::DistanceField;
    let maze = empty_arena_with_robot(0.9, 0.1, 0.0);
    let field = DistanceField::new(&maze, RobotModel::default().geometry.body_radius_m);
    assert_eq!(field.progress(std::iter::empty()), 0.0);
    assert_eq!(field.progress([[0.9, 0.1], [0.9, 0.1]]), 0.0);
    // Going away is no progress; halfway there (and back) is about a half.
    assert_eq!(field.progress([[0.9, 0.1], [0.95, 0.05]]), 0.0);
    let half = field.progress([[0.9, 0.1], [0.475, 0.525], [0.9, 0.1]]);
    assert!((half - 0.5).abs() < 0.06, "{half}");
    let all = field.progress([[0.9, 0.1], [0.06, 0.94]]);
    assert!(all > 0.97, "{all}");

    // Over time: the mean of the progress so far at each pose, so sooner is more.
    assert_eq!(field.progress_over_time(std::iter::empty()), 0.0);
    let (start, goal) = ([0.9, 0.1], [0.06, 0.94]);
    let early = field.progress_over_time([start, goal, goal, goal]);
    let late = field.progress_over_time([start, start, start, goal]);
    assert!((early - 0.75 * all).abs() < 1e-12, "{early}");
    assert!((late - 0.25 * all).abs() < 1e-12, "{late}");
    assert_eq!(
        field.progress([start, start, start, goal]),
        all,
        "the furthest measure does not see when"
    );
    // Going back does not undo what was covered.
    let back = field.progress_over_time([start, goal, start, start]);
    assert_eq!(back, early);
}

#[test]
fn the_wall_followers_keep_to_their_wall_and_thread_winding_mazes() {
    use rf_homing::model::sim::{WallFollower, WallSide};
    let model = RobotModel::default();
    let limit = model.geometry.wheel_speed_limit_rad_per_s;
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let serpentine = Maze::load(&root.join("mazes/training/serpentine.json")).expect("maze");
    let partition = Maze::load(&root.join("mazes/training/partition.json")).expect("maze");
    for seed in 0..3 {
        for side in [WallSide::Right, WallSide::Left] {
            let mut c = WallFollower::new(limit, side);
            let out = run_episode(&serpentine, &model, &mut c, seed, 8);
            assert!(
                out.reached_at_secs.is_some(),
                "{side:?} follower, seed {seed}: serpentine"
            );
        }
        // Over the partition's top only with the partition on the left.
        let mut left = WallFollower::new(limit, WallSide::Left);
        assert!(
            run_episode(&partition, &model, &mut left, seed, 8)
                .reached_at_secs
                .is_some()
        );
        let mut right = WallFollower::new(limit, WallSide::Right);
        assert!(
            run_episode(&partition, &model, &mut right, seed, 8)
                .reached_at_secs
                .is_none()
        );
    }
}

/// A controller that always asks for the same wheel speeds.
struct Constant(WheelSpeeds);

impl Controller for Constant {
    fn wheel_speeds(&mut self, _: &Observation) -> WheelSpeeds {
        self.0
    }
}

#[test]
fn the_projection_contacts_end_each_step_where_rapiers_solver_does() {
    use rand::{RngExt, SeedableRng};
    let g = RobotModel::default().geometry;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let mut worst_m: f64 = 0.0;
    for stem in ["arena", "o-maze", "t-maze", "8-maze", "s-maze"] {
        let mut maze = bundled(stem);
        let mut poses = 0;
        while poses < 300 {
            // A pose between 0.2 and 4 mm from the nearest wall or obstacle, any heading, and a
            // random command: one step from a fresh world under each model.
            let p: [f64; 2] = [rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)];
            let walls = p[0].min(p[1]).min(1.0 - p[0]).min(1.0 - p[1]);
            let gap = maze
                .obstacles
                .iter()
                .map(|o| o.distance_to_m(p))
                .fold(walls, f64::min)
                - g.body_radius_m;
            if !(0.0002..0.004).contains(&gap) {
                continue;
            }
            poses += 1;
            maze.robot_start.position_m = p;
            maze.robot_start.heading_deg = rng.random_range(0.0..360.0);
            let (v, w) = (rng.random_range(-0.09..0.09), rng.random_range(-3.0..3.0));
            let mut a = World::with_contact_model(&maze, &g, 0.032, ContactModel::RapierSolver);
            let mut b = World::with_contact_model(&maze, &g, 0.032, ContactModel::ParryProjection);
            a.step(v, w);
            b.step(v, w);
            let (pa, pb) = (a.robot_pose(), b.robot_pose());
            worst_m = worst_m.max((pa.x_m - pb.x_m).hypot(pa.y_m - pb.y_m));
            // Rapier integrates the turn linearised (cos − ω·dt·sin, renormalised), which falls
            // short of ω·dt by ≈ (ω·dt)³/3; the projection turns by ω·dt exactly.
            let dh = (pa.heading_rad - pb.heading_rad).rem_euclid(std::f64::consts::TAU);
            assert!(
                dh.min(std::f64::consts::TAU - dh) < 1e-3,
                "{stem}: heading {} vs {}",
                pa.heading_rad,
                pb.heading_rad
            );
        }
    }
    // Measured: 0.13 mm at most, and under 0.1 µm for 99 % of the poses.
    assert!(worst_m < 2e-4, "the models part by {worst_m} m in one step");
}

#[test]
fn the_projection_slides_along_walls_as_rapiers_solver_does() {
    let model = quiet_model();
    for heading_deg in [0.0, -10.0, -30.0, -45.0, -60.0, -80.0, -90.0] {
        let maze = empty_arena_with_robot(0.5, 0.5, heading_deg);
        for (left, right) in [(10.0, 10.0), (10.0, 9.0)] {
            let run = |contact| {
                let mut e = Episode::with_contact_model(&maze, &model, 0, contact);
                let mut c = Constant(WheelSpeeds {
                    left_rad_per_s: left,
                    right_rad_per_s: right,
                });
                let mut poses = Vec::new();
                while !e.is_done() {
                    e.step(&mut c);
                    poses.push(e.pose());
                }
                (poses, e.collisions())
            };
            let (a, collisions_a) = run(ContactModel::RapierSolver);
            let (b, collisions_b) = run(ContactModel::ParryProjection);
            let worst = a
                .iter()
                .zip(&b)
                .map(|(p, q)| (p.x_m - q.x_m).hypot(p.y_m - q.y_m))
                .fold(0.0, f64::max);
            // A minute of pressing into walls and sliding along them (measured: 0.11 mm).
            assert!(
                worst < 3e-4,
                "heading {heading_deg}°, wheels ({left}, {right}): {worst} m apart"
            );
            assert!(
                collisions_a.abs_diff(collisions_b) <= 1,
                "collisions {collisions_a} vs {collisions_b}"
            );
        }
    }
}

#[test]
fn contact_means_touching_under_the_projection_and_within_rapiers_prediction_under_the_solver() {
    let g = RobotModel::default().geometry;
    let along_the_bottom_wall = |gap_m: f64, contact| {
        let maze = empty_arena_with_robot(0.5, g.body_radius_m + gap_m, 0.0);
        let mut world = World::with_contact_model(&maze, &g, 0.032, contact);
        (0..50)
            .filter(|_| {
                world.step(g.max_speed_m_per_s(), 0.0);
                world.robot_in_contact()
            })
            .count()
    };
    assert_eq!(
        along_the_bottom_wall(0.0, ContactModel::ParryProjection),
        50
    );
    assert_eq!(
        along_the_bottom_wall(0.002, ContactModel::ParryProjection),
        0
    );
    // The solver's steps report rapier's active contacts, up to its 2-cm prediction distance,
    // wherever the free-motion test hands the step to the solver (within about 12 mm).
    assert_eq!(along_the_bottom_wall(0.002, ContactModel::RapierSolver), 50);
    assert_eq!(along_the_bottom_wall(0.010, ContactModel::RapierSolver), 50);
    assert_eq!(along_the_bottom_wall(0.015, ContactModel::RapierSolver), 0);
    // Pressing into a wall at an angle slides along it, touching all the way (the wall is
    // reached after about 143 of the 200 steps).
    let maze = empty_arena_with_robot(0.5, 0.2, -30.0);
    let mut world = World::new(&maze, &g, 0.032);
    let mut touching = 0;
    for _ in 0..200 {
        world.step(g.max_speed_m_per_s(), 0.0);
        touching += usize::from(world.robot_in_contact());
    }
    let p = world.robot_pose();
    assert!((p.y_m - g.body_radius_m).abs() < 1e-6, "{p:?}");
    assert!(touching >= 55, "{touching}");
}
