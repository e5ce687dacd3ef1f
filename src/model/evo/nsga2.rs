//! NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002): fast non-dominated sorting, crowding distance, binary tournament, SBX and polynomial mutation, bit-flip for binary genes.

use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

use super::algorithm::{Algorithm, Breeding, Generation, Slot, random_population};
use super::pareto::{crowding_distance, non_dominated_sort};
use super::{EvaluationError, Genome, Problem, Sense};
use crate::model::bounds::{NON_NEGATIVE, PROBABILITY, check_real};
use crate::model::rng::{derive_seed, rng_from_seed};

/// NSGA-II's parameters; defaults are the field's standard settings (REFERENCE.md).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Nsga2Params {
    /// Population size (standard: 100).
    pub population: usize,
    /// SBX crossover probability per pair (standard: 1.0).
    pub crossover_rate: f64,
    /// SBX distribution index η_c (standard: 20).
    pub sbx_eta: f64,
    /// Polynomial mutation probability per real gene; `0` means 1/n (standard).
    pub mutation_rate: f64,
    /// Polynomial mutation distribution index η_m (standard: 20).
    pub mutation_eta: f64,
    /// Bit-flip probability per binary gene; `0` means 1/(number of bits).
    pub bit_flip_rate: f64,
}

impl Default for Nsga2Params {
    fn default() -> Self {
        Self {
            population: 100,
            crossover_rate: 1.0,
            sbx_eta: 20.0,
            mutation_rate: 0.0,
            mutation_eta: 20.0,
            bit_flip_rate: 0.0,
        }
    }
}

impl Nsga2Params {
    /// Problems with the parameters, in words.
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        if self.population < 4 || !self.population.is_multiple_of(2) {
            out.push(format!(
                "nsga2.population must be even and at least 4, got {}",
                self.population
            ));
        }
        for (name, v, range) in [
            ("nsga2.crossover_rate", self.crossover_rate, PROBABILITY),
            ("nsga2.mutation_rate", self.mutation_rate, PROBABILITY),
            ("nsga2.bit_flip_rate", self.bit_flip_rate, PROBABILITY),
            ("nsga2.sbx_eta", self.sbx_eta, NON_NEGATIVE),
            ("nsga2.mutation_eta", self.mutation_eta, NON_NEGATIVE),
        ] {
            check_real(&mut out, name, v, range);
        }
        out
    }
}

/// Rank (front number, 0 best) and crowding distance of every individual.
pub fn rank_and_crowding(objectives: &[Vec<f64>], senses: &[Sense]) -> (Vec<usize>, Vec<f64>) {
    let n = objectives.len();
    let mut rank = vec![0; n];
    let mut crowd = vec![0.0; n];
    for (r, front) in non_dominated_sort(objectives, senses).iter().enumerate() {
        let pts: Vec<Vec<f64>> = front.iter().map(|&i| objectives[i].clone()).collect();
        for (&i, d) in front.iter().zip(crowding_distance(&pts)) {
            rank[i] = r;
            crowd[i] = d;
        }
    }
    (rank, crowd)
}

/// The crowded-comparison winner of a binary tournament between `a` and `b` (lower rank,
/// then larger crowding distance, then `a`).
pub fn tournament(a: usize, b: usize, rank: &[usize], crowd: &[f64]) -> usize {
    if rank[a] != rank[b] {
        return if rank[a] < rank[b] { a } else { b };
    }
    if crowd[b] > crowd[a] { b } else { a }
}

/// Environmental selection: the indices of the `n` best of a merged population, by fronts and
/// then by crowding distance within the last front that fits partly.
pub fn select(objectives: &[Vec<f64>], senses: &[Sense], n: usize) -> Vec<usize> {
    let mut chosen = Vec::with_capacity(n);
    for front in non_dominated_sort(objectives, senses) {
        if chosen.len() + front.len() <= n {
            chosen.extend(front);
            continue;
        }
        let pts: Vec<Vec<f64>> = front.iter().map(|&i| objectives[i].clone()).collect();
        let d = crowding_distance(&pts);
        let mut order: Vec<usize> = (0..front.len()).collect();
        order.sort_by(|&a, &b| d[b].total_cmp(&d[a]).then(a.cmp(&b)));
        for k in order.into_iter().take(n - chosen.len()) {
            chosen.push(front[k]);
        }
        break;
    }
    chosen
}

/// Simulated binary crossover of one gene pair within bounds (Deb & Agrawal 1995, bounded form).
fn sbx_pair(x1: f64, x2: f64, lo: f64, hi: f64, eta: f64, rng: &mut impl Rng) -> (f64, f64) {
    if (x1 - x2).abs() < 1e-14 {
        return (x1, x2);
    }
    let (y1, y2) = if x1 < x2 { (x1, x2) } else { (x2, x1) };
    let u: f64 = rng.random();
    let beta_q = |beta: f64| {
        let alpha = 2.0 - beta.powf(-(eta + 1.0));
        if u <= 1.0 / alpha {
            (u * alpha).powf(1.0 / (eta + 1.0))
        } else {
            (1.0 / (2.0 - u * alpha)).powf(1.0 / (eta + 1.0))
        }
    };
    let b1 = 1.0 + 2.0 * (y1 - lo) / (y2 - y1);
    let c1 = 0.5 * ((y1 + y2) - beta_q(b1) * (y2 - y1));
    let b2 = 1.0 + 2.0 * (hi - y2) / (y2 - y1);
    let c2 = 0.5 * ((y1 + y2) + beta_q(b2) * (y2 - y1));
    let (c1, c2) = (c1.clamp(lo, hi), c2.clamp(lo, hi));
    if rng.random_bool(0.5) {
        (c2, c1)
    } else {
        (c1, c2)
    }
}

/// Polynomial mutation of one gene within bounds (Deb's bounded form).
fn polynomial_mutation(x: f64, lo: f64, hi: f64, eta: f64, rng: &mut impl Rng) -> f64 {
    let span = hi - lo;
    if span <= 0.0 {
        return x;
    }
    let d1 = (x - lo) / span;
    let d2 = (hi - x) / span;
    let u: f64 = rng.random();
    let p = 1.0 / (eta + 1.0);
    let dq = if u < 0.5 {
        (2.0 * u + (1.0 - 2.0 * u) * (1.0 - d1).powf(eta + 1.0)).powf(p) - 1.0
    } else {
        1.0 - (2.0 * (1.0 - u) + 2.0 * (u - 0.5) * (1.0 - d2).powf(eta + 1.0)).powf(p)
    };
    (x + dq * span).clamp(lo, hi)
}

/// Two children from two parents: SBX per gene (each gene with probability ½ when the pair
/// crosses), uniform crossover of the bits, then polynomial mutation and bit flips.
pub fn make_children(
    params: &Nsga2Params,
    a: &Genome,
    b: &Genome,
    bounds: (f64, f64),
    rng: &mut impl Rng,
) -> [Genome; 2] {
    let (lo, hi) = bounds;
    let mut c1 = a.clone();
    let mut c2 = b.clone();
    if rng.random_bool(params.crossover_rate) {
        for k in 0..a.reals.len() {
            if rng.random_bool(0.5) {
                let (x, y) = sbx_pair(a.reals[k], b.reals[k], lo, hi, params.sbx_eta, rng);
                c1.reals[k] = x;
                c2.reals[k] = y;
            }
        }
        for k in 0..a.bits.len() {
            if rng.random_bool(0.5) {
                c1.bits[k] = b.bits[k];
                c2.bits[k] = a.bits[k];
            }
        }
    }
    let pm = if params.mutation_rate > 0.0 {
        params.mutation_rate
    } else {
        1.0 / a.reals.len().max(1) as f64
    };
    let pb = if params.bit_flip_rate > 0.0 {
        params.bit_flip_rate
    } else {
        1.0 / a.bits.len().max(1) as f64
    };
    for c in [&mut c1, &mut c2] {
        for x in &mut c.reals {
            if rng.random_bool(pm) {
                *x = polynomial_mutation(*x, lo, hi, params.mutation_eta, rng);
            }
        }
        for bit in &mut c.bits {
            if rng.random_bool(pb) {
                *bit = !*bit;
            }
        }
    }
    [c1, c2]
}

/// A random initial genome: reals uniform within the bounds, bits fair coin flips.
pub fn initial_genome(
    num_reals: usize,
    num_bits: usize,
    bounds: (f64, f64),
    rng: &mut impl Rng,
) -> Genome {
    Genome {
        reals: (0..num_reals)
            .map(|_| rng.random_range(bounds.0..=bounds.1))
            .collect(),
        bits: (0..num_bits).map(|_| rng.random_bool(0.5)).collect(),
    }
}

/// NSGA-II as an [`Algorithm`]: binary tournaments by rank and crowding, SBX and polynomial
/// mutation, then environmental selection over parents and offspring together.
#[derive(Clone, Debug)]
pub struct Nsga2 {
    params: Nsga2Params,
}

impl Nsga2 {
    /// NSGA-II with these parameters.
    pub fn new(params: Nsga2Params) -> Self {
        Self { params }
    }
}

impl<P: Problem> Algorithm<P> for Nsga2 {
    fn initial_genomes(&self, problem: &P, run_seed: u64) -> Vec<(Genome, u64)> {
        random_population(problem, run_seed, self.params.population, initial_genome)
    }

    fn breed(&self, cx: &Generation<'_, P>) -> Result<Breeding<P::Artifact>, EvaluationError> {
        let params = &self.params;
        let population = cx.population;
        let objectives: Vec<Vec<f64>> = population.iter().map(|i| i.objectives.clone()).collect();
        let (rank, crowd) = rank_and_crowding(&objectives, cx.senses);
        let n = population.len();
        let bounds = cx.evaluator.problem().real_bounds();
        let (seed, g) = (cx.run_seed, cx.generation as u64);
        let mut rng = rng_from_seed(derive_seed(seed, &[g, u64::MAX]));
        let mut genomes: Vec<(Genome, u64)> = Vec::with_capacity(params.population);
        while genomes.len() < params.population {
            let mut pick = || {
                let a = rng.random_range(0..n);
                let b = rng.random_range(0..n);
                tournament(a, b, &rank, &crowd)
            };
            let (p1, p2) = (pick(), pick());
            let children = make_children(
                params,
                &population[p1].genome,
                &population[p2].genome,
                bounds,
                &mut rng,
            );
            for mut c in children {
                if genomes.len() < params.population {
                    cx.evaluator.problem().repair(&mut c);
                    let slot = genomes.len() as u64;
                    genomes.push((c, derive_seed(seed, &[g, slot, 0])));
                }
            }
        }
        let offspring = cx.evaluator.evaluate_all(genomes)?;
        // Environmental selection over parents then offspring, kept in that order.
        let merged: Vec<Vec<f64>> = objectives
            .into_iter()
            .chain(offspring.iter().map(|o| o.evaluation.objectives.clone()))
            .collect();
        let mut chosen = select(&merged, cx.senses, params.population);
        chosen.sort_unstable();
        let next = chosen
            .into_iter()
            .map(|i| {
                if i < n {
                    Slot::Kept(i)
                } else {
                    Slot::Offspring(i - n)
                }
            })
            .collect();
        Ok(Breeding {
            offspring,
            next,
            children_dominating_parent: 0,
        })
    }
}
