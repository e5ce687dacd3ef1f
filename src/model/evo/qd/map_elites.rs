//! MAP-Elites (Mouret & Clune 2015) as QDax runs it: each generation a batch of children of elites drawn uniformly (with replacement) is evaluated; in each cell the batch's best child (the last of equals) replaces the elite if it is strictly fitter.

use std::collections::BTreeMap;

use super::super::algorithm::{Breeding, Evaluated, Generation, Slot};
use super::super::{EvaluationError, Problem, Sense};
use super::metrics::ascending;
use super::shared::{CellRule, Inserted, QdCore};
use super::{QdSetup, Tessellation, offspring, pick};

/// MAP-Elites.
#[derive(Debug)]
pub struct MapElites {
    core: QdCore,
}

impl MapElites {
    /// MAP-Elites with these settings.
    pub fn new(setup: QdSetup) -> Self {
        Self {
            core: QdCore::new(setup),
        }
    }
}

/// A candidate for a cell: its fitness (higher is better) and where it comes from.
#[derive(Clone, Copy, Debug)]
struct Candidate {
    cell: usize,
    fitness: f64,
    slot: Slot,
}

/// QDax's insertion: in each cell the batch's best candidate (the last of equals) replaces the
/// incumbent if it is strictly fitter (any finite fitness fills an empty cell). Returns the
/// archive in cell order and how many of the batch entered it.
fn insert(incumbents: Vec<Candidate>, batch: &[Candidate]) -> Inserted {
    let mut cells: BTreeMap<usize, Candidate> =
        incumbents.into_iter().map(|c| (c.cell, c)).collect();
    let mut best: BTreeMap<usize, Candidate> = BTreeMap::new();
    for c in batch.iter().filter(|c| !c.fitness.is_nan()) {
        match best.get(&c.cell) {
            Some(b) if b.fitness > c.fitness => {}
            _ => {
                best.insert(c.cell, *c);
            }
        }
    }
    let mut entered = 0;
    for (cell, c) in best {
        if cells.get(&cell).is_none_or(|i| c.fitness > i.fitness) {
            cells.insert(cell, c);
            entered += 1;
        }
    }
    Inserted {
        next: cells.into_values().map(|c| c.slot).collect(),
        entered,
    }
}

/// The offspring as candidates for their cells, in batch order.
fn offspring_candidates<P: Problem>(
    t: &Tessellation,
    problem: &P,
    offspring: &[Evaluated<P::Artifact>],
) -> Vec<Candidate> {
    let sense = sense0(problem);
    offspring
        .iter()
        .enumerate()
        .map(|(k, o)| Candidate {
            cell: t.cell(&o.behaviour),
            fitness: ascending(o.evaluation.objectives[0], sense),
            slot: Slot::Offspring(k),
        })
        .collect()
}

fn sense0<P: Problem>(problem: &P) -> Sense {
    problem.senses().first().copied().unwrap_or(Sense::Maximize)
}

impl CellRule for MapElites {
    const FRONTS: bool = false;

    fn core(&self) -> &QdCore {
        &self.core
    }

    fn first_archive<P: Problem>(
        &self,
        t: &Tessellation,
        problem: &P,
        offspring: &[Evaluated<P::Artifact>],
    ) -> Vec<Slot> {
        insert(Vec::new(), &offspring_candidates(t, problem, offspring)).next
    }

    fn next_archive<P: Problem>(
        &self,
        t: &Tessellation,
        cx: &Generation<'_, P>,
    ) -> Result<Breeding<P::Artifact>, EvaluationError> {
        let problem = cx.evaluator.problem();
        let sense = sense0(problem);
        let elites = cx.population.len();
        let offspring = offspring(&self.core.setup, cx, |n, rng| pick(elites, n, rng))?;
        let incumbents: Vec<Candidate> = cx
            .population
            .iter()
            .enumerate()
            .map(|(i, e)| Candidate {
                cell: t.cell(&e.behaviour),
                fitness: ascending(e.objectives[0], sense),
                slot: Slot::Kept(i),
            })
            .collect();
        let archive = insert(incumbents, &offspring_candidates(t, problem, &offspring));
        Ok(archive.breeding(offspring))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(cell: usize, fitness: f64, slot: Slot) -> Candidate {
        Candidate {
            cell,
            fitness,
            slot,
        }
    }

    #[test]
    fn the_batch_best_replaces_only_a_strictly_worse_elite_and_the_last_of_equals_wins() {
        let incumbents = vec![c(3, 1.0, Slot::Kept(0)), c(7, 2.0, Slot::Kept(1))];
        let batch = [
            c(3, 1.0, Slot::Offspring(0)),  // equal: does not replace
            c(7, 2.5, Slot::Offspring(1)),  // better
            c(7, 2.5, Slot::Offspring(2)),  // as good: the last of equals is the batch best
            c(5, -9.0, Slot::Offspring(3)), // an empty cell
            c(5, f64::NAN, Slot::Offspring(4)),
        ];
        let Inserted { next, entered } = insert(incumbents, &batch);
        assert_eq!(
            next,
            vec![Slot::Kept(0), Slot::Offspring(3), Slot::Offspring(2)],
            "cell order"
        );
        assert_eq!(entered, 2);
    }
}
