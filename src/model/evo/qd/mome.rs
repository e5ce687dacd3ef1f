//! Multi-objective MAP-Elites (MOME, Pierrot et al. 2022) as QDax runs it: each cell keeps a Pareto front of at most `max_front` elites over the reported objectives; children, of elites drawn by a uniform cell then a uniform member, join their cell's front one at a time in batch order (the front recomputed, the newest dropped when it is full).

use std::collections::BTreeMap;

use super::super::algorithm::{Breeding, Evaluated, Generation, Slot};
use super::super::pareto::non_dominated;
use super::super::{EvaluationError, Problem};
use super::shared::{CellRule, Inserted, QdCore};
use super::{QdSetup, Tessellation, offspring};
use rand::RngExt;

/// MOME.
#[derive(Debug)]
pub struct Mome {
    core: QdCore,
}

impl Mome {
    /// MOME with these settings.
    pub fn new(setup: QdSetup) -> Self {
        Self {
            core: QdCore::new(setup),
        }
    }
}

/// A front member: its reported objectives and where it comes from.
#[derive(Clone, Debug)]
struct Member {
    objectives: Vec<f64>,
    slot: Slot,
}

/// Adds candidates `(cell, member)` one at a time, in order, to the cells' fronts: the
/// archive in cell order (each front in its order), and how many candidates stayed.
fn insert(
    mut fronts: BTreeMap<usize, Vec<Member>>,
    batch: Vec<(usize, Member)>,
    senses: &[crate::model::evo::Sense],
    max_front: usize,
) -> Inserted {
    for (cell, m) in batch {
        if m.objectives.iter().any(|v| !v.is_finite()) {
            continue;
        }
        let front = fronts.entry(cell).or_default();
        front.push(m);
        let objectives: Vec<Vec<f64>> = front.iter().map(|m| m.objectives.clone()).collect();
        let keep = non_dominated(&objectives, senses);
        let mut kept: Vec<Member> = keep.into_iter().map(|k| front[k].clone()).collect();
        kept.truncate(max_front);
        *front = kept;
    }
    let slots: Vec<Slot> = fronts.into_values().flatten().map(|m| m.slot).collect();
    let entered = slots
        .iter()
        .filter(|s| matches!(s, Slot::Offspring(_)))
        .count() as u64;
    Inserted {
        next: slots,
        entered,
    }
}

/// The offspring as members for their cells' fronts (their reported objectives), in batch
/// order.
fn offspring_members<P: Problem>(
    t: &Tessellation,
    problem: &P,
    offspring: &[Evaluated<P::Artifact>],
) -> Vec<(usize, Member)> {
    let k = problem.reported_objectives();
    offspring
        .iter()
        .enumerate()
        .map(|(i, o)| {
            (
                t.cell(&o.behaviour),
                Member {
                    objectives: o.evaluation.objectives[..k].to_vec(),
                    slot: Slot::Offspring(i),
                },
            )
        })
        .collect()
}

impl CellRule for Mome {
    const FRONTS: bool = true;

    fn core(&self) -> &QdCore {
        &self.core
    }

    fn first_archive<P: Problem>(
        &self,
        t: &Tessellation,
        problem: &P,
        offspring: &[Evaluated<P::Artifact>],
    ) -> Vec<Slot> {
        let k = problem.reported_objectives();
        let batch = offspring_members(t, problem, offspring);
        let senses = problem.senses();
        insert(
            BTreeMap::new(),
            batch,
            &senses[..k],
            self.core.setup.params.max_front,
        )
        .next
    }

    fn next_archive<P: Problem>(
        &self,
        t: &Tessellation,
        cx: &Generation<'_, P>,
    ) -> Result<Breeding<P::Artifact>, EvaluationError> {
        let problem = cx.evaluator.problem();
        let k = problem.reported_objectives();
        let cells: Vec<usize> = cx.population.iter().map(|e| t.cell(&e.behaviour)).collect();
        // The population's members by cell (it is in cell order, but the grouping does not
        // rely on it).
        let mut by_cell: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
        for (i, &c) in cells.iter().enumerate() {
            by_cell.entry(c).or_default().push(i);
        }
        let groups: Vec<&Vec<usize>> = by_cell.values().collect();
        // Each parent from a uniform cell, then a uniform member of its front.
        let offspring = offspring(&self.core.setup, cx, |n, rng| {
            (0..n)
                .map(|_| {
                    let group = groups[rng.random_range(0..groups.len())];
                    group[rng.random_range(0..group.len())]
                })
                .collect()
        })?;
        let mut fronts: BTreeMap<usize, Vec<Member>> = BTreeMap::new();
        for (i, e) in cx.population.iter().enumerate() {
            fronts.entry(cells[i]).or_default().push(Member {
                objectives: e.objectives[..k].to_vec(),
                slot: Slot::Kept(i),
            });
        }
        let batch = offspring_members(t, problem, &offspring);
        let senses = problem.senses();
        let archive = insert(
            fronts,
            batch,
            &senses[..k],
            self.core.setup.params.max_front,
        );
        Ok(archive.breeding(offspring))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::evo::Sense;

    fn m(f1: f64, hidden: f64, slot: Slot) -> Member {
        Member {
            objectives: vec![f1, hidden],
            slot,
        }
    }

    #[test]
    fn a_cell_keeps_its_front_the_newest_dropped_when_it_is_full() {
        let senses = [Sense::Maximize, Sense::Minimize];
        let mut fronts = BTreeMap::new();
        fronts.insert(
            4,
            vec![m(10.0, 2.0, Slot::Kept(0)), m(5.0, 1.0, Slot::Kept(1))],
        );
        let batch = vec![
            (4, m(12.0, 2.0, Slot::Offspring(0))), // dominates Kept(0)
            (4, m(3.0, 0.0, Slot::Offspring(1))),  // a third point: the front is full (2)
            (9, m(1.0, 1.0, Slot::Offspring(2))),  // a new cell
        ];
        let Inserted { next, entered } = insert(fronts, batch, &senses, 2);
        assert_eq!(
            next,
            vec![Slot::Kept(1), Slot::Offspring(0), Slot::Offspring(2)]
        );
        assert_eq!(entered, 2);
    }
}
