//! How a quality-diversity algorithm makes a child from elites: Vassiliades & Mouret's iso+line variation (Gaussian noise of σ_iso on every gene, plus a step of N(0, σ_line) along the line to a second elite), or the project's own operators — PDE's differential step from three elites, NSGA-II's SBX and polynomial mutation from two — and bit flips for the on/off genes.

use rand::{Rng, RngExt};
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::model::evo::Genome;
use crate::model::evo::nsga2::{Nsga2Params, make_children};
use crate::model::evo::pde::{PdeParams, make_child};

/// Which variation makes the children.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VariationKind {
    /// Iso+line (Vassiliades & Mouret 2018), QDax's `isoline_variation`.
    #[default]
    IsoLine,
    /// PDE's differential step and mutation (`[pde]`'s rates) from three elites.
    Pde,
    /// NSGA-II's SBX and polynomial mutation (`[nsga2]`'s settings) from two elites.
    Nsga2,
}

/// A variation with its parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Variation {
    /// Iso+line.
    IsoLine {
        /// σ_iso: the standard deviation of the noise on every gene.
        iso_sigma: f64,
        /// σ_line: the standard deviation of the step along the line between two elites.
        line_sigma: f64,
    },
    /// PDE's.
    Pde(PdeParams),
    /// NSGA-II's.
    Nsga2(Nsga2Params),
}

impl Variation {
    /// How many elites a child is made from.
    pub fn parents(&self) -> usize {
        match self {
            Self::IsoLine { .. } | Self::Nsga2(_) => 2,
            Self::Pde(_) => 3,
        }
    }

    /// A child of `parents` (at least [`Self::parents`] of them), its real genes clamped to
    /// `bounds` where they are finite, each of its bits flipped with `bit_flip_rate` (0: one
    /// over the number of bits).
    pub fn child(
        &self,
        parents: &[&Genome],
        bounds: (f64, f64),
        bit_flip_rate: f64,
        rng: &mut impl Rng,
    ) -> Genome {
        let clamp = |x: f64| {
            let x = if bounds.0.is_finite() {
                x.max(bounds.0)
            } else {
                x
            };
            if bounds.1.is_finite() {
                x.min(bounds.1)
            } else {
                x
            }
        };
        let mut child = match self {
            Self::IsoLine {
                iso_sigma,
                line_sigma,
            } => {
                let (x1, x2) = (parents[0], parents[1]);
                let line: f64 = StandardNormal.sample(rng);
                let reals = x1
                    .reals
                    .iter()
                    .zip(&x2.reals)
                    .map(|(&a, &b)| {
                        let z: f64 = StandardNormal.sample(rng);
                        clamp(a + iso_sigma * z + (b - a) * line * line_sigma)
                    })
                    .collect();
                Genome {
                    reals,
                    bits: x1.bits.clone(),
                }
            }
            Self::Pde(p) => make_child(p, parents[0], parents[1], parents[2], bounds, rng),
            Self::Nsga2(p) => {
                let [c, _] = make_children(p, parents[0], parents[1], bounds, rng);
                c
            }
        };
        if matches!(self, Self::IsoLine { .. }) {
            let rate = if bit_flip_rate > 0.0 {
                bit_flip_rate
            } else {
                1.0 / child.bits.len().max(1) as f64
            };
            for b in &mut child.bits {
                if rng.random_bool(rate.min(1.0)) {
                    *b = !*b;
                }
            }
        }
        child
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rng::rng_from_seed;

    #[test]
    fn iso_line_adds_noise_of_its_sigma_and_steps_along_the_line() {
        let a = Genome {
            reals: vec![0.0; 4000],
            bits: vec![],
        };
        let iso = Variation::IsoLine {
            iso_sigma: 0.2,
            line_sigma: 0.0,
        };
        let mut rng = rng_from_seed(1);
        let c = iso.child(&[&a, &a], (f64::NEG_INFINITY, f64::INFINITY), 0.0, &mut rng);
        let var = c.reals.iter().map(|x| x * x).sum::<f64>() / c.reals.len() as f64;
        assert!((var.sqrt() - 0.2).abs() < 0.01, "σ {}", var.sqrt());
        let b = Genome {
            reals: vec![1.0; 4000],
            bits: vec![],
        };
        let line = Variation::IsoLine {
            iso_sigma: 0.0,
            line_sigma: 1.0,
        };
        let c = line.child(&[&a, &b], (-10.0, 10.0), 0.0, &mut rng);
        assert!(
            c.reals.windows(2).all(|w| w[0] == w[1]),
            "one step along the line for every gene"
        );
    }
}
