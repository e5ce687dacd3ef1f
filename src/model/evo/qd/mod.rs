//! Quality-diversity: MAP-Elites (Mouret & Clune 2015) and multi-objective MAP-Elites (MOME, Pierrot et al. 2022) through the [`crate::model::evo::Algorithm`] trait — the population is the archive, its elites in cell order, so the engine, checkpoints and every output serve them as they serve PDE and NSGA-II.
//!
//! An elite's cell comes from its behaviour ([`crate::model::evo::Problem::behaviour`], a
//! point of `[0, 1]^d`) through a [`Tessellation`]; fitness is the first objective (in its
//! own sense). Every random draw derives from the run's seed and a path (generation, child),
//! and children are inserted in batch order, so results are the same for any thread count.
//! `tessellation` cuts the space, `variation` makes children, `map_elites` and `mome` are the
//! two algorithms, `metrics` computes what they report.

pub mod map_elites;
pub mod metrics;
pub mod mome;
mod shared;
pub mod tessellation;
pub mod variation;

use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

pub use tessellation::{Tessellation, TessellationSpec};
pub use variation::{Variation, VariationKind};

use super::algorithm::{Evaluated, Generation};
use super::{EvaluationError, Genome, Problem};
use crate::model::bounds::{PROBABILITY, check_count, check_real};
use crate::model::rng::{SimRng, derive_seed, rng_from_seed};

/// The bounds of the QD settings.
pub mod bounds {
    use std::ops::RangeInclusive;
    /// Children per generation.
    pub const BATCH_SIZE: RangeInclusive<usize> = 1..=100_000;
    /// The initial population (0: the batch size).
    pub const INITIAL_POPULATION: RangeInclusive<usize> = 0..=100_000;
    /// σ_iso and σ_line.
    pub const SIGMA: RangeInclusive<f64> = 0.0..=100.0;
    /// A MOME cell's front.
    pub const MAX_FRONT: RangeInclusive<usize> = 1..=1_000;
}

/// The settings of MAP-Elites and MOME (`[map_elites]` or `[mome]` in the experiment TOML).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct QdParams {
    /// Children made and evaluated each generation (Kheperax's example: 2048).
    pub batch_size: usize,
    /// Random genomes evaluated into the empty archive first (0: the batch size).
    pub initial_population: usize,
    /// How the descriptor space is cut (Kheperax's example: a 50 × 50 grid).
    pub archive: TessellationSpec,
    /// How children are made.
    pub variation: VariationKind,
    /// Iso+line's σ_iso (Kheperax's example: 0.2).
    pub iso_sigma: f64,
    /// Iso+line's σ_line (Kheperax's example: 0).
    pub line_sigma: f64,
    /// Iso+line: the probability that a child's on/off gene flips (0: one over the number of
    /// bits).
    pub bit_flip_rate: f64,
    /// Added to each filled cell's fitness in the QD-score (Kheperax's example: 0.5).
    pub qd_offset: f64,
    /// MOME: the most elites a cell's front keeps (MOME's paper: 50; QDax's examples: 10).
    pub max_front: usize,
}

impl Default for QdParams {
    fn default() -> Self {
        Self {
            batch_size: 2048,
            initial_population: 0,
            archive: TessellationSpec::default(),
            variation: VariationKind::IsoLine,
            iso_sigma: 0.2,
            line_sigma: 0.0,
            bit_flip_rate: 0.0,
            qd_offset: crate::model::kheperax::QD_OFFSET,
            max_front: 10,
        }
    }
}

impl QdParams {
    /// The initial population's size.
    pub fn initial_size(&self) -> usize {
        if self.initial_population == 0 {
            self.batch_size
        } else {
            self.initial_population
        }
    }

    /// Every problem with the parameters, naming `key`'s fields.
    pub fn problems(&self, key: &str) -> Vec<String> {
        let mut out = Vec::new();
        for (name, v, range) in [
            ("batch_size", self.batch_size, bounds::BATCH_SIZE),
            (
                "initial_population",
                self.initial_population,
                bounds::INITIAL_POPULATION,
            ),
            ("max_front", self.max_front, bounds::MAX_FRONT),
        ] {
            check_count(&mut out, &format!("{key}.{name}"), v, range);
        }
        for (name, v) in [
            ("iso_sigma", self.iso_sigma),
            ("line_sigma", self.line_sigma),
        ] {
            check_real(&mut out, &format!("{key}.{name}"), v, bounds::SIGMA);
        }
        let bit_flip_key = format!("{key}.bit_flip_rate");
        check_real(&mut out, &bit_flip_key, self.bit_flip_rate, PROBABILITY);
        if !self.qd_offset.is_finite() {
            out.push(format!("{key}.qd_offset must be a finite number"));
        }
        out
    }
}

/// A QD algorithm's settings with the variation resolved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QdSetup {
    /// The settings.
    pub params: QdParams,
    /// The variation, with the parameters of the operators it borrows.
    pub variation: Variation,
}

impl QdSetup {
    /// The settings with their variation resolved: iso+line from its own σs, PDE's or
    /// NSGA-II's operators with the parameters given (the experiment's `[pde]`/`[nsga2]`).
    pub fn resolve(
        params: QdParams,
        pde: &crate::model::evo::pde::PdeParams,
        nsga2: &crate::model::evo::nsga2::Nsga2Params,
    ) -> Self {
        let variation = match params.variation {
            VariationKind::IsoLine => Variation::IsoLine {
                iso_sigma: params.iso_sigma,
                line_sigma: params.line_sigma,
            },
            VariationKind::Pde => Variation::Pde(pde.clone()),
            VariationKind::Nsga2 => Variation::Nsga2(nsga2.clone()),
        };
        Self { params, variation }
    }
}

/// A genome for an empty archive: the problem's own draw, else reals uniform within the
/// bounds (or N(0, 1) where they are infinite) and fair bits.
fn random_genome<P: Problem>(problem: &P, rng: &mut SimRng) -> Genome {
    if let Some(g) = problem.initial_genome(rng) {
        return g;
    }
    let (lo, hi) = problem.real_bounds();
    Genome {
        reals: (0..problem.num_reals())
            .map(|_| {
                if lo.is_finite() && hi.is_finite() {
                    rng.random_range(lo..=hi)
                } else {
                    rand_distr::Distribution::<f64>::sample(&rand_distr::StandardNormal, rng)
                }
            })
            .collect(),
        bits: (0..problem.num_bits())
            .map(|_| rng.random_bool(0.5))
            .collect(),
    }
}

/// The initial population of a QD algorithm: [`QdParams::initial_size`] draws.
fn initial_genomes<P: Problem>(
    params: &QdParams,
    problem: &P,
    run_seed: u64,
) -> Vec<(Genome, u64)> {
    super::algorithm::random_population(problem, run_seed, params.initial_size(), |_, _, _, rng| {
        random_genome(problem, rng)
    })
}

/// Child `k`'s stream in generation `g`, and its evaluation's seed.
fn child_streams(run_seed: u64, g: u64, k: usize) -> (SimRng, u64) {
    (
        rng_from_seed(derive_seed(run_seed, &[g, k as u64, u64::MAX])),
        derive_seed(run_seed, &[g, k as u64, 0]),
    )
}

/// A generation's batch of children ([`QdParams::batch_size`]), each from its own streams,
/// made and evaluated on the evaluation threads in one pass (the same for any number of
/// them): the variation of the elites at the population indices `parents(n, rng)` draws (`n`
/// the variation's number of parents), or a fresh draw while the archive is empty; each
/// repaired by the problem.
///
/// # Errors
/// The first failed evaluation's, in batch order.
fn offspring<P: Problem>(
    setup: &QdSetup,
    cx: &Generation<'_, P>,
    parents: impl Fn(usize, &mut SimRng) -> Vec<usize> + Sync + Send,
) -> Result<Vec<Evaluated<P::Artifact>>, EvaluationError> {
    let problem = cx.evaluator.problem();
    let bounds = problem.real_bounds();
    let g = cx.generation as u64;
    cx.evaluator.map_slots(setup.params.batch_size, |k| {
        let (mut rng, seed) = child_streams(cx.run_seed, g, k);
        let mut child = if cx.population.is_empty() {
            random_genome(problem, &mut rng)
        } else {
            let chosen: Vec<&Genome> = parents(setup.variation.parents(), &mut rng)
                .into_iter()
                .map(|i| &cx.population[i].genome)
                .collect();
            setup
                .variation
                .child(&chosen, bounds, setup.params.bit_flip_rate, &mut rng)
        };
        problem.repair(&mut child);
        cx.evaluator.evaluate(child, seed)
    })
}

/// Draws `n` indices below `len` uniformly, with replacement.
fn pick(len: usize, n: usize, rng: &mut impl Rng) -> Vec<usize> {
    (0..n).map(|_| rng.random_range(0..len)).collect()
}
