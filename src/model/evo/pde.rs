//! PDE, the Pareto-frontier Differential Evolution of Abbass, Sarker & Newton (2001), elitist without archive, step by step as REFERENCE.md reads it.
//!
//! # Documented choices where the literature is vague
//! - **Survivors.** The non-dominated individuals survive. If fewer than `min_survivors` (3),
//!   the next front of the rest is promoted whole, front after front, until there are at least 3;
//!   a promoted front that would push the survivors past `max_survivors` is itself trimmed
//!   (by the crowding rule below) to fit, so that children always have room.
//!   If the first front alone has more than `max_survivors` (default: half the population,
//!   as Abbass used 50 of 100), the most crowded are removed one at a time: the one whose
//!   distance to its nearest neighbour in objective space (each objective scaled by its range
//!   on the front) is the smallest, ties to the later index.
//! - **Children.** α1, α2, α3 are three distinct survivors drawn uniformly. One real gene j is
//!   always crossed; every other real gene with probability `crossover_rate`:
//!   x = x_α1 + F·(x_α2 − x_α3), F ~ N(0, 1) drawn afresh for every gene (`step_per_gene`, the
//!   default, as REFERENCE.md writes the formula) or once per child. Then with probability `mutation_rate` a gene gets
//!   N(0, `mutation_rate`) added. Genes are clamped to the problem's bounds.
//! - **Bits.** With probability `crossover_rate` a bit becomes 1 if ρ_α1 + F·(ρ_α2 − ρ_α3) ≥ 0.5,
//!   else 0 (F drawn once per child); otherwise it is copied from α1. Then with
//!   probability `mutation_rate` it flips.
//! - **The domination rule.** A child joins only if it dominates its main parent α1. Each
//!   empty slot tries at most `max_child_attempts` children, every one evaluated and counted;
//!   if none dominates, the last one joins anyway, so the population is always refilled and
//!   the cost of a generation is bounded by `(population − survivors) × max_child_attempts`.
//! - **Evaluation.** Survivors keep the objectives of their own evaluation (no re-evaluation).

use rand::{Rng, RngExt};
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use super::algorithm::{Algorithm, Breeding, Generation, Slot, random_population};
use super::pareto::non_dominated_sort;
use super::{EvaluationError, Genome, Problem, Sense, dominates};
use crate::model::bounds::{NON_NEGATIVE, PROBABILITY, check_real};
use crate::model::rng::{derive_seed, rng_from_seed};

/// PDE's parameters; the defaults are the paper's Table 1 plus our documented choices.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PdeParams {
    /// Population size (the paper: 30).
    pub population: usize,
    /// Crossover probability per gene (the paper: 0.7).
    pub crossover_rate: f64,
    /// Mutation probability per gene, and the standard deviation of the Gaussian added to a
    /// mutated real gene (the paper: 0.01).
    pub mutation_rate: f64,
    /// Mean of the initial real genes' Gaussian (REFERENCE.md: 0.5).
    pub init_mean: f64,
    /// Standard deviation of the initial real genes' Gaussian (REFERENCE.md: 0.15).
    pub init_std_dev: f64,
    /// Fewest survivors: fronts are promoted until there are this many (the literature: 3).
    pub min_survivors: usize,
    /// Most survivors; `0` means half the population.
    pub max_survivors: usize,
    /// Children tried per empty slot before the last one is taken anyway (our choice: 2).
    pub max_child_attempts: u32,
    /// Draw the DE step F afresh for every gene (default) instead of once per child.
    pub step_per_gene: bool,
}

impl Default for PdeParams {
    fn default() -> Self {
        Self {
            population: 30,
            crossover_rate: 0.7,
            mutation_rate: 0.01,
            init_mean: 0.5,
            init_std_dev: 0.15,
            min_survivors: 3,
            max_survivors: 0,
            max_child_attempts: 2,
            step_per_gene: true,
        }
    }
}

impl PdeParams {
    /// The settings our ZDT validation uses (see BENCHMARKS.md): population 100, Abbass's
    /// survivor cap of half the population, one child per slot, and otherwise the paper's rates.
    pub fn zdt() -> Self {
        Self {
            population: 100,
            max_child_attempts: 1,
            ..Self::default()
        }
    }

    /// The effective survivor cap.
    pub fn survivor_cap(&self) -> usize {
        if self.max_survivors == 0 {
            (self.population / 2).max(self.min_survivors)
        } else {
            self.max_survivors
        }
    }

    /// Problems with the parameters, in words.
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        if self.population < 4 {
            out.push(format!(
                "pde.population must be at least 4, got {}",
                self.population
            ));
        }
        for (name, v) in [
            ("pde.crossover_rate", self.crossover_rate),
            ("pde.mutation_rate", self.mutation_rate),
        ] {
            check_real(&mut out, name, v, PROBABILITY);
        }
        if !self.init_mean.is_finite() {
            out.push("pde.init_mean must be finite".to_owned());
        }
        check_real(
            &mut out,
            "pde.init_std_dev",
            self.init_std_dev,
            NON_NEGATIVE,
        );
        if self.min_survivors < 3 {
            out.push(format!(
                "pde.min_survivors must be at least 3 (DE needs three parents), got {}",
                self.min_survivors
            ));
        }
        // (Only meaningful for a valid population: a too-small one was reported above.)
        if self.population >= 4
            && (self.survivor_cap() >= self.population || self.survivor_cap() < self.min_survivors)
        {
            out.push(format!(
                "pde.max_survivors must be between min_survivors ({}) and population − 1 ({}), got {}",
                self.min_survivors,
                self.population.saturating_sub(1),
                self.survivor_cap()
            ));
        }
        if self.max_child_attempts == 0 {
            out.push("pde.max_child_attempts must be at least 1".to_owned());
        }
        out
    }
}

/// A random initial genome: reals from N(init_mean, init_std_dev) clamped to the bounds, bits
/// fair coin flips.
pub fn initial_genome(
    params: &PdeParams,
    num_reals: usize,
    num_bits: usize,
    bounds: (f64, f64),
    rng: &mut impl Rng,
) -> Genome {
    let reals = (0..num_reals)
        .map(|_| {
            let z: f64 = StandardNormal.sample(rng);
            (params.init_mean + params.init_std_dev * z).clamp(bounds.0, bounds.1)
        })
        .collect();
    let bits = (0..num_bits).map(|_| rng.random_bool(0.5)).collect();
    Genome { reals, bits }
}

/// The survivors' indices into `objectives` (increasing), per the module doc's rule.
pub fn select_survivors(
    objectives: &[Vec<f64>],
    senses: &[Sense],
    min_survivors: usize,
    max_survivors: usize,
) -> Vec<usize> {
    let fronts = non_dominated_sort(objectives, senses);
    let mut survivors: Vec<usize> = Vec::new();
    let mut fronts_iter = fronts.into_iter();
    if let Some(first) = fronts_iter.next() {
        survivors = first;
    }
    if survivors.len() > max_survivors {
        trim_most_crowded(&mut survivors, objectives, max_survivors);
    }
    for mut front in fronts_iter {
        if survivors.len() >= min_survivors {
            break;
        }
        let room = max_survivors - survivors.len();
        if front.len() > room {
            trim_most_crowded(&mut front, objectives, room);
        }
        survivors.extend(front);
    }
    survivors.sort_unstable();
    survivors
}

/// Removes the most crowded members (smallest nearest-neighbour distance in range-scaled
/// objective space) until `keep` remain.
fn trim_most_crowded(members: &mut Vec<usize>, objectives: &[Vec<f64>], keep: usize) {
    let m = objectives.first().map_or(0, Vec::len);
    let span: Vec<f64> = (0..m)
        .map(|k| {
            let (lo, hi) = members
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &i| {
                    (lo.min(objectives[i][k]), hi.max(objectives[i][k]))
                });
            if hi > lo { hi - lo } else { 1.0 }
        })
        .collect();
    let dist = |a: usize, b: usize| -> f64 {
        (0..m)
            .map(|k| ((objectives[a][k] - objectives[b][k]) / span[k]).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    while members.len() > keep {
        let mut worst = 0;
        let mut worst_d = f64::INFINITY;
        for (pos, &i) in members.iter().enumerate() {
            let d = members
                .iter()
                .filter(|&&j| j != i)
                .map(|&j| dist(i, j))
                .fold(f64::INFINITY, f64::min);
            if d <= worst_d {
                worst_d = d;
                worst = pos;
            }
        }
        members.remove(worst);
    }
}

/// Draws three distinct indices below `n` (with replacement when `n < 3`).
pub fn pick_parents(n: usize, rng: &mut impl Rng) -> [usize; 3] {
    if n < 3 {
        return [
            rng.random_range(0..n),
            rng.random_range(0..n),
            rng.random_range(0..n),
        ];
    }
    let a = rng.random_range(0..n);
    let mut b = rng.random_range(0..n - 1);
    if b >= a {
        b += 1;
    }
    let mut c = rng.random_range(0..n - 2);
    for lowest in [a.min(b), a.max(b)] {
        if c >= lowest {
            c += 1;
        }
    }
    [a, b, c]
}

/// One child from a main parent and two supporting parents, per the module doc.
pub fn make_child(
    params: &PdeParams,
    main: &Genome,
    second: &Genome,
    third: &Genome,
    bounds: (f64, f64),
    rng: &mut impl Rng,
) -> Genome {
    let n = main.reals.len();
    let j = if n > 0 { rng.random_range(0..n) } else { 0 };
    let step_child: f64 = StandardNormal.sample(rng);
    let mut reals = Vec::with_capacity(n);
    for k in 0..n {
        let mut x = main.reals[k];
        if k == j || rng.random_bool(params.crossover_rate) {
            let f = if params.step_per_gene {
                StandardNormal.sample(rng)
            } else {
                step_child
            };
            x = main.reals[k] + f * (second.reals[k] - third.reals[k]);
        }
        if params.mutation_rate > 0.0 && rng.random_bool(params.mutation_rate) {
            let z: f64 = StandardNormal.sample(rng);
            x += params.mutation_rate * z;
        }
        reals.push(x.clamp(bounds.0, bounds.1));
    }
    let bits = (0..main.bits.len())
        .map(|k| {
            let as_f = |b: bool| if b { 1.0 } else { 0.0 };
            let mut bit = main.bits[k];
            if rng.random_bool(params.crossover_rate) {
                let v =
                    as_f(main.bits[k]) + step_child * (as_f(second.bits[k]) - as_f(third.bits[k]));
                bit = v >= 0.5;
            }
            if params.mutation_rate > 0.0 && rng.random_bool(params.mutation_rate) {
                bit = !bit;
            }
            bit
        })
        .collect();
    Genome { reals, bits }
}

/// PDE as an [`Algorithm`]: survivors by the module doc's rule, then one child per empty slot
/// under the domination rule.
#[derive(Clone, Debug)]
pub struct Pde {
    params: PdeParams,
}

impl Pde {
    /// PDE with these parameters.
    pub fn new(params: PdeParams) -> Self {
        Self { params }
    }
}

impl<P: Problem> Algorithm<P> for Pde {
    fn initial_genomes(&self, problem: &P, run_seed: u64) -> Vec<(Genome, u64)> {
        random_population(
            problem,
            run_seed,
            self.params.population,
            |nr, nb, bounds, rng| initial_genome(&self.params, nr, nb, bounds, rng),
        )
    }

    fn breed(&self, cx: &Generation<'_, P>) -> Result<Breeding<P::Artifact>, EvaluationError> {
        let params = &self.params;
        let objectives: Vec<Vec<f64>> =
            cx.population.iter().map(|i| i.objectives.clone()).collect();
        let keep = select_survivors(
            &objectives,
            cx.senses,
            params.min_survivors,
            params.survivor_cap(),
        );
        let survivors: Vec<_> = keep.iter().map(|&i| &cx.population[i]).collect();
        let needed = params.population.saturating_sub(survivors.len());
        let bounds = cx.evaluator.problem().real_bounds();
        let (seed, g) = (cx.run_seed, cx.generation as u64);
        let children = cx.evaluator.map_slots(needed, |slot| {
            let mut rng = rng_from_seed(derive_seed(seed, &[g, slot as u64, u64::MAX]));
            let mut attempt = 0u64;
            loop {
                let [a, b, c] = pick_parents(survivors.len(), &mut rng);
                let mut child = make_child(
                    params,
                    &survivors[a].genome,
                    &survivors[b].genome,
                    &survivors[c].genome,
                    bounds,
                    &mut rng,
                );
                cx.evaluator.problem().repair(&mut child);
                let eval_seed = derive_seed(seed, &[g, slot as u64, attempt]);
                let child = cx.evaluator.evaluate(child, eval_seed)?;
                attempt += 1;
                let wins = dominates(
                    &child.evaluation.objectives,
                    &survivors[a].objectives,
                    cx.senses,
                );
                if wins || attempt >= u64::from(params.max_child_attempts) {
                    return Ok((child, wins));
                }
            }
        })?;
        let children_dominating_parent = children.iter().map(|c| u64::from(c.1)).sum();
        let next = keep
            .iter()
            .map(|&i| Slot::Kept(i))
            .chain((0..children.len()).map(Slot::Offspring))
            .collect();
        Ok(Breeding {
            offspring: children.into_iter().map(|(c, _)| c).collect(),
            next,
            children_dominating_parent,
        })
    }
}
