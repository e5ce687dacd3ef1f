//! The QD metrics of an archive from its elites' cells and objectives: coverage, QD-score, the best fitness, and for fronts per cell the MOQD-score and the global hypervolume (QDax's `default_qd_metrics` and `default_moqd_metrics`).

use super::super::Sense;
use super::super::archive::QdMetrics;
use super::super::pareto::{hypervolume_2d, non_dominated};

/// A fitness (the first objective) as "higher is better".
pub fn ascending(value: f64, sense: Sense) -> f64 {
    -sense.to_min(value)
}

/// The metrics of an archive of `cells` cells whose elites sit in `member_cells` with
/// `objectives` (the reported ones, in the problem's senses); with `fronts`, each cell holds a
/// front and its hypervolume against `reference` counts (two objectives). Returns the metrics
/// and each cell's value (its best fitness, or its front's hypervolume).
pub fn archive_metrics(
    cells: usize,
    member_cells: &[usize],
    objectives: &[Vec<f64>],
    senses: &[Sense],
    reference: &[f64],
    qd_offset: f64,
    fronts: bool,
) -> (QdMetrics, Vec<Option<f64>>) {
    let mut best: Vec<Option<f64>> = vec![None; cells];
    for (&c, o) in member_cells.iter().zip(objectives) {
        if let (Some(slot), Some(&v)) = (best.get_mut(c), o.first()) {
            let a = ascending(v, senses[0]);
            *slot = Some(slot.map_or(a, |b: f64| b.max(a)));
        }
    }
    let filled = best.iter().filter(|b| b.is_some()).count();
    let qd_score: f64 = best.iter().flatten().map(|b| b + qd_offset).sum();
    let max_fitness = best
        .iter()
        .flatten()
        .copied()
        .fold(None, |m: Option<f64>, b| Some(m.map_or(b, |m| m.max(b))))
        // Back from "higher is better" to the objective's own sense.
        .map_or(f64::NAN, |b| -senses[0].to_min(b));
    let mut metrics = QdMetrics {
        evaluations: 0,
        cells,
        filled_cells: filled,
        coverage_pct: 100.0 * filled as f64 / cells.max(1) as f64,
        qd_score,
        qd_offset,
        max_fitness,
        moqd_score: None,
        global_hypervolume: None,
    };
    if !fronts || senses.len() != 2 {
        return (metrics, best);
    }
    let mut per_cell: Vec<Vec<Vec<f64>>> = vec![Vec::new(); cells];
    for (&c, o) in member_cells.iter().zip(objectives) {
        if let Some(f) = per_cell.get_mut(c) {
            f.push(o.clone());
        }
    }
    let values: Vec<Option<f64>> = per_cell
        .iter()
        .map(|f| (!f.is_empty()).then(|| hypervolume_2d(f, reference, senses)))
        .collect();
    metrics.moqd_score = Some(values.iter().flatten().sum());
    let global: Vec<Vec<f64>> = non_dominated(objectives, senses)
        .into_iter()
        .map(|k| objectives[k].clone())
        .collect();
    metrics.global_hypervolume = Some(hypervolume_2d(&global, reference, senses));
    (metrics, values)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coverage_qd_score_and_moqd_score_follow_their_definitions() {
        let senses = [Sense::Maximize, Sense::Minimize];
        // Cells 0 and 2 filled; cell 0 holds a front of two.
        let cells = [0, 0, 2];
        let objectives = vec![vec![-0.1, 3.0], vec![-0.2, 1.0], vec![-0.05, 2.0]];
        let (m, values) = archive_metrics(4, &cells, &objectives, &senses, &[-0.3, 5.0], 0.5, true);
        assert_eq!((m.filled_cells, m.coverage_pct), (2, 50.0));
        assert!((m.qd_score - ((-0.1 + 0.5) + (-0.05 + 0.5))).abs() < 1e-12);
        assert_eq!(m.max_fitness, -0.05);
        // Cell 0: (−0.1, 3) and (−0.2, 1) against (−0.3, 5): 0.2·2 + 0.1·2 = 0.6.
        assert!((values[0].unwrap() - 0.6).abs() < 1e-12);
        assert!((m.moqd_score.unwrap() - (0.6 + 0.25 * 3.0)).abs() < 1e-12);
        assert!(m.global_hypervolume.unwrap() >= values[0].unwrap());
        assert_eq!(values[1], None);
    }
}
