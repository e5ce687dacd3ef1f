//! The controller and the optimisers on small cases and known fronts: the forward pass, PDE's steps, NSGA-II's operators, hypervolume, sorting, reproducibility.

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test or a benchmark reports failure

use std::sync::Arc;

use rf_homing::model::ann::{MAX_HIDDEN, NUM_INPUTS, NUM_REAL_GENES, Network, sigmoid};
use rf_homing::model::evo::nsga2::{Nsga2Params, tournament};
use rf_homing::model::evo::pareto::{
    crowding_distance, hypervolume_2d, merge_fronts, non_dominated, non_dominated_sort,
};
use rf_homing::model::evo::pde::{PdeParams, make_child, select_survivors};
use rf_homing::model::evo::zdt::{Zdt, ZdtKind};
use rf_homing::model::evo::{AlgorithmConfig, Engine, Genome, Sense, dominates};
use rf_homing::model::rng::rng_from_seed;

const MIN2: [Sense; 2] = [Sense::Minimize, Sense::Minimize];

#[test]
fn forward_pass_matches_hand_computation_and_switched_off_neurons_take_no_part() {
    // Two neurons on: h0 gets weight 1 from input 0, h1 weight −2 from input 8; biases 0.5, 0.
    let mut reals = vec![0.0; NUM_REAL_GENES];
    reals[0] = 1.0; // w_in[0][0]
    reals[NUM_INPUTS + 8] = -2.0; // w_in[1][8]
    let b_hidden = MAX_HIDDEN * NUM_INPUTS;
    reals[b_hidden] = 0.5;
    let w_out = b_hidden + MAX_HIDDEN;
    reals[w_out] = 3.0; // left ← h0
    reals[w_out + MAX_HIDDEN + 1] = 1.5; // right ← h1
    reals[w_out + MAX_HIDDEN + 2] = 7.0; // right ← h2 (switched off below)
    let b_out = w_out + 2 * MAX_HIDDEN;
    reals[b_out] = -1.0;
    reals[b_out + 1] = 0.25;
    let mut bits = vec![false; MAX_HIDDEN];
    bits[0] = true;
    bits[1] = true;
    let net = Network::from_genome(&reals, &bits).expect("shape");
    assert_eq!(net.active_hidden(), 2);
    let mut x = [0.0; NUM_INPUTS];
    x[0] = 0.8;
    x[8] = 0.3;
    let h0 = sigmoid(0.8 + 0.5);
    let h1 = sigmoid(-0.6);
    let left = sigmoid(3.0 * h0 - 1.0);
    let right = sigmoid(1.5 * h1 + 0.25);
    let [l, r] = net.forward(&x);
    assert!(
        (l - left).abs() < 1e-12 && (r - right).abs() < 1e-12,
        "{l} {r} vs {left} {right}"
    );
    // h2 is off: its weight of 7 must not matter; switching it on changes the right wheel.
    bits[2] = true;
    let on = Network::from_genome(&reals, &bits).expect("shape");
    let [_, r_on] = on.forward(&x);
    assert!((r_on - sigmoid(1.5 * h1 + 7.0 * sigmoid(0.0) + 0.25)).abs() < 1e-12);
    assert!(Network::from_genome(&reals[1..], &bits).is_err());
}

#[test]
fn survivors_are_exactly_the_non_dominated_set() {
    // Maximise F1, minimise F2, as in the robot task.
    let senses = [Sense::Maximize, Sense::Minimize];
    let objs = vec![
        vec![100.0, 3.0],
        vec![50.0, 1.0],
        vec![90.0, 3.0],
        vec![120.0, 5.0],
        vec![40.0, 2.0],
        vec![10.0, 0.0],
    ];
    let survivors = select_survivors(&objs, &senses, 3, 15);
    assert_eq!(survivors, vec![0, 1, 3, 5]);
    assert_eq!(survivors, non_dominated(&objs, &senses));
}

#[test]
fn fewer_than_three_non_dominated_promotes_the_next_front() {
    let objs = vec![
        vec![0.0, 0.0],
        vec![1.0, 2.0],
        vec![2.0, 1.0],
        vec![3.0, 3.0],
        vec![4.0, 4.0],
    ];
    // Point 0 dominates all; the next front {1, 2} is promoted whole.
    assert_eq!(select_survivors(&objs, &MIN2, 3, 10), vec![0, 1, 2]);
    // Still short of 3 after the first promotion: promote again.
    let chain = vec![
        vec![0.0, 0.0],
        vec![1.0, 1.0],
        vec![2.0, 2.0],
        vec![3.0, 3.0],
    ];
    assert_eq!(select_survivors(&chain, &MIN2, 3, 10), vec![0, 1, 2]);
}

#[test]
fn a_front_larger_than_the_cap_loses_its_most_crowded_members() {
    // Five points on a line; 1 and 2 are nearly on top of each other.
    let objs = vec![
        vec![0.0, 4.0],
        vec![1.0, 3.0],
        vec![1.01, 2.99],
        vec![3.0, 1.0],
        vec![4.0, 0.0],
    ];
    let s = select_survivors(&objs, &MIN2, 3, 4);
    assert_eq!(s.len(), 4);
    assert!(s.contains(&0) && s.contains(&3) && s.contains(&4), "{s:?}");
}

fn genome(reals: Vec<f64>, bits: Vec<bool>) -> Genome {
    Genome { reals, bits }
}

#[test]
fn children_follow_the_de_formula_and_bits_the_half_rule() {
    let params = PdeParams {
        crossover_rate: 1.0,
        mutation_rate: 0.0,
        step_per_gene: false,
        ..PdeParams::default()
    };
    let a = genome(vec![0.1, 0.2, 0.3, 0.4], vec![true, false, true, false]);
    let b = genome(vec![0.5, 0.9, -0.3, 0.0], vec![false, true, true, false]);
    let c = genome(vec![0.4, 0.1, 0.1, 1.0], vec![true, true, true, false]);
    for seed in 0..50 {
        let child = make_child(
            &params,
            &a,
            &b,
            &c,
            (-100.0, 100.0),
            &mut rng_from_seed(seed),
        );
        // One F for the whole child: (child − a) / (b − c) is the same for every gene.
        let f = (child.reals[0] - a.reals[0]) / (b.reals[0] - c.reals[0]);
        for k in 0..4 {
            let expected = a.reals[k] + f * (b.reals[k] - c.reals[k]);
            assert!((child.reals[k] - expected).abs() < 1e-12);
        }
        // Bit 0: ρ = 1 + F(0 − 1) ≥ 0.5 ⇔ F ≤ 0.5. Bit 1: 0 + F(1 − 1) = 0 → 0.
        // Bit 2: ρ2 = ρ3 → copied. Bit 3: 0 → 0.
        assert_eq!(child.bits, vec![f <= 0.5, false, true, false], "F = {f}");
    }
    // Without crossover only gene j changes.
    let no_cross = PdeParams {
        crossover_rate: 0.0,
        mutation_rate: 0.0,
        ..PdeParams::default()
    };
    for seed in 0..20 {
        let child = make_child(
            &no_cross,
            &a,
            &b,
            &c,
            (-100.0, 100.0),
            &mut rng_from_seed(seed),
        );
        let changed = (0..4).filter(|&k| child.reals[k] != a.reals[k]).count();
        assert_eq!(changed, 1);
        assert_eq!(child.bits, a.bits);
    }
    // Bounds clamp the child.
    let child = make_child(&params, &a, &b, &c, (0.15, 0.35), &mut rng_from_seed(3));
    assert!(child.reals.iter().all(|x| (0.15..=0.35).contains(x)));
}

#[test]
fn hypervolume_matches_hand_computed_fronts() {
    let pts = vec![vec![0.2, 0.8], vec![0.5, 0.4], vec![0.9, 0.1]];
    // Strips: [0.2,0.5]×0.2 + [0.5,0.9]×0.6 + [0.9,1]×0.9 = 0.06 + 0.24 + 0.09.
    assert!((hypervolume_2d(&pts, &[1.0, 1.0], &MIN2) - 0.39).abs() < 1e-12);
    // A dominated point and a point outside the reference add nothing.
    let mut more = pts.clone();
    more.push(vec![0.6, 0.6]);
    more.push(vec![1.2, 0.0]);
    assert!((hypervolume_2d(&more, &[1.0, 1.0], &MIN2) - 0.39).abs() < 1e-12);
    // Mixed senses, as in the robot task: F1 = 100 with 2 neurons against (0, 16): 100 × 14.
    let senses = [Sense::Maximize, Sense::Minimize];
    assert!((hypervolume_2d(&[vec![100.0, 2.0]], &[0.0, 16.0], &senses) - 1400.0).abs() < 1e-9);
    assert!(
        (hypervolume_2d(&[vec![100.0, 2.0], vec![200.0, 4.0]], &[0.0, 16.0], &senses)
            - (1400.0 + 100.0 * 12.0))
            .abs()
            < 1e-9
    );
    assert_eq!(hypervolume_2d(&[], &[1.0, 1.0], &MIN2), 0.0);
}

#[test]
fn non_dominated_sort_property_holds_on_random_sets() {
    use rand::RngExt;
    let mut rng = rng_from_seed(99);
    for _ in 0..200 {
        let n = rng.random_range(1..40);
        let objs: Vec<Vec<f64>> = (0..n)
            .map(|_| {
                vec![
                    f64::from(rng.random_range(0..8u8)),
                    f64::from(rng.random_range(0..8u8)),
                ]
            })
            .collect();
        let fronts = non_dominated_sort(&objs, &MIN2);
        let mut seen: Vec<usize> = fronts.iter().flatten().copied().collect();
        seen.sort_unstable();
        assert_eq!(
            seen,
            (0..n).collect::<Vec<_>>(),
            "every point in exactly one front"
        );
        for (r, front) in fronts.iter().enumerate() {
            for &i in front {
                for &j in front {
                    assert!(
                        !dominates(&objs[i], &objs[j], &MIN2),
                        "no domination within a front"
                    );
                }
                if r > 0 {
                    assert!(
                        fronts[r - 1]
                            .iter()
                            .any(|&p| dominates(&objs[p], &objs[i], &MIN2)),
                        "each later point is dominated by the front before"
                    );
                }
            }
        }
        assert_eq!(fronts[0], non_dominated(&objs, &MIN2));
    }
}

#[test]
fn merged_front_is_the_non_dominated_union_without_duplicates() {
    let senses = [Sense::Maximize, Sense::Minimize];
    let run_a = vec![vec![100.0, 1.0], vec![200.0, 3.0]];
    let run_b = vec![vec![150.0, 1.0], vec![200.0, 3.0], vec![300.0, 6.0]];
    let merged = merge_fronts(&[run_a, run_b], &senses);
    assert_eq!(merged, vec![(0, 1), (1, 0), (1, 2)]);
}

#[test]
fn crowding_distance_and_tournament_on_hand_made_cases() {
    let front = vec![
        vec![0.0, 4.0],
        vec![1.0, 3.0],
        vec![3.0, 1.0],
        vec![4.0, 0.0],
    ];
    let d = crowding_distance(&front);
    assert!(d[0].is_infinite() && d[3].is_infinite());
    // Point 1: neighbours 0 and 2 → (3 − 0)/4 + (4 − 1)/4 = 1.5; point 2 likewise.
    assert!((d[1] - 1.5).abs() < 1e-12 && (d[2] - 1.5).abs() < 1e-12);
    let rank = [0, 0, 1];
    let crowd = [0.5, 2.0, 9.0];
    assert_eq!(tournament(0, 2, &rank, &crowd), 0, "lower rank wins");
    assert_eq!(
        tournament(0, 1, &rank, &crowd),
        1,
        "same rank: larger crowding distance wins"
    );
}

/// An engine of `algorithm` on the ZDT problem `kind`, seeded with `seed`, on `threads` threads
/// (0: all).
fn zdt_engine(kind: ZdtKind, algorithm: AlgorithmConfig, seed: u64, threads: usize) -> Engine<Zdt> {
    Engine::new(Arc::new(Zdt::new(kind)), algorithm, seed, threads).expect("engine")
}

fn zdt_hypervolume(kind: ZdtKind, algorithm: AlgorithmConfig, seed: u64, budget: u64) -> f64 {
    let mut engine = zdt_engine(kind, algorithm, seed, 0);
    let mut last = engine.step().expect("a generation");
    loop {
        let next = engine.step().expect("a generation");
        if next.evaluations > budget {
            return last.hypervolume;
        }
        last = next;
    }
}

#[test]
fn pde_converges_on_zdt1_and_zdt2() {
    for (kind, at_least, true_front) in [(ZdtKind::Zdt1, 0.65, "2/3"), (ZdtKind::Zdt2, 0.32, "1/3")]
    {
        let hv = zdt_hypervolume(kind, AlgorithmConfig::Pde(PdeParams::zdt()), 1, 25_000);
        assert!(
            hv >= at_least,
            "{kind:?} hypervolume {hv} (true front {true_front})"
        );
    }
    // And every point of the final ZDT1 front lies near the true front.
    let mut engine = zdt_engine(ZdtKind::Zdt1, AlgorithmConfig::Pde(PdeParams::zdt()), 1, 0);
    let mut report = engine.step().expect("a generation");
    while report.evaluations < 20_000 {
        report = engine.step().expect("a generation");
    }
    let zdt1 = Zdt::new(ZdtKind::Zdt1);
    assert_eq!(zdt1.true_front_f2(0.25), 0.5, "ZDT1's front is 1 − √f1");
    for m in &report.front {
        let gap = m.objectives[1] - zdt1.true_front_f2(m.objectives[0]);
        assert!(
            (0.0..0.05).contains(&gap),
            "point {:?} is {gap} above the true front",
            m.objectives
        );
    }
}

#[test]
fn nsga2_converges_on_zdt1() {
    let hv = zdt_hypervolume(
        ZdtKind::Zdt1,
        AlgorithmConfig::Nsga2(Nsga2Params::default()),
        1,
        25_000,
    );
    assert!(hv >= 0.65, "ZDT1 hypervolume {hv}");
}

#[test]
fn seeded_runs_repeat_exactly_and_threads_do_not_matter() {
    let run = |threads: usize, seed: u64| {
        let mut engine = zdt_engine(
            ZdtKind::Zdt3,
            AlgorithmConfig::Pde(PdeParams {
                population: 40,
                ..PdeParams::default()
            }),
            seed,
            threads,
        );
        (0..15)
            .map(|_| engine.step().expect("a generation"))
            .map(|r| {
                (
                    r.evaluations,
                    r.population
                        .iter()
                        .map(|i| (i.id, i.objectives.clone()))
                        .collect::<Vec<_>>(),
                )
            })
            .collect::<Vec<_>>()
    };
    let one = run(1, 5);
    assert_eq!(one, run(2, 5), "1 and 2 threads give bit-identical runs");
    assert_eq!(one, run(1, 5));
    assert_ne!(one, run(1, 6));
}

#[test]
fn a_checkpoint_whose_genomes_do_not_fit_the_problem_is_refused_by_name() {
    let algorithm = AlgorithmConfig::Pde(PdeParams {
        population: 8,
        ..PdeParams::default()
    });
    let problem = Arc::new(Zdt::new(ZdtKind::Zdt1));
    let mut engine = Engine::new(problem.clone(), algorithm.clone(), 3, 1).expect("engine");
    engine.step().expect("a generation");
    let state = engine.snapshot();
    let pool = Arc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("pool"),
    );
    Engine::restore(
        problem.clone(),
        algorithm.clone(),
        3,
        pool.clone(),
        state.clone(),
    )
    .expect("the state as saved restores");
    // One more real gene (a checkpoint of another configuration, or edited by hand): a
    // later child would index past the shorter parents' genes.
    let mut longer = state;
    let id = longer.population[2].id;
    longer.population[2].genome.reals.push(0.0);
    let e = Engine::restore(problem, algorithm, 3, pool, longer)
        .err()
        .expect("refused")
        .to_string();
    assert!(
        e.contains(&format!("individual {id} has")) && e.contains("real genes"),
        "{e}"
    );
}
