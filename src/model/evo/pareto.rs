//! Pareto tools: non-dominated sorting, crowding distance, the exact 2-D hypervolume and the merge of local fronts into a global one.

use super::{Sense, dominates};

/// Fast non-dominated sort (Deb et al. 2002): the indices of each front, best first, each
/// front in increasing index order.
pub fn non_dominated_sort(objectives: &[Vec<f64>], senses: &[Sense]) -> Vec<Vec<usize>> {
    let n = objectives.len();
    let mut dominated_by_me: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut domination_count = vec![0usize; n];
    for i in 0..n {
        for j in (i + 1)..n {
            if dominates(&objectives[i], &objectives[j], senses) {
                dominated_by_me[i].push(j);
                domination_count[j] += 1;
            } else if dominates(&objectives[j], &objectives[i], senses) {
                dominated_by_me[j].push(i);
                domination_count[i] += 1;
            }
        }
    }
    let mut fronts = Vec::new();
    let mut current: Vec<usize> = (0..n).filter(|&i| domination_count[i] == 0).collect();
    while !current.is_empty() {
        let mut next = Vec::new();
        for &i in &current {
            for &j in &dominated_by_me[i] {
                domination_count[j] -= 1;
                if domination_count[j] == 0 {
                    next.push(j);
                }
            }
        }
        next.sort_unstable();
        fronts.push(current);
        current = next;
    }
    fronts
}

/// The indices of the non-dominated points, in increasing order. One or two objectives take
/// a sort (n log n: a quality-diversity archive holds thousands of points), more the pairwise
/// test; both give the same set.
pub fn non_dominated(objectives: &[Vec<f64>], senses: &[Sense]) -> Vec<usize> {
    let finite = objectives
        .iter()
        .all(|o| o.len() == senses.len() && o.iter().all(|v| v.is_finite()));
    match senses.len() {
        1 | 2 if finite => non_dominated_sorted(objectives, senses),
        _ => non_dominated_pairwise(objectives, senses),
    }
}

/// [`non_dominated`] by testing every pair.
pub fn non_dominated_pairwise(objectives: &[Vec<f64>], senses: &[Sense]) -> Vec<usize> {
    (0..objectives.len())
        .filter(|&i| {
            !objectives
                .iter()
                .any(|o| dominates(o, &objectives[i], senses))
        })
        .collect()
}

/// [`non_dominated`] of finite points of one or two objectives, by a sweep in sorted order.
fn non_dominated_sorted(objectives: &[Vec<f64>], senses: &[Sense]) -> Vec<usize> {
    let key = |i: usize| -> [f64; 2] {
        let o = &objectives[i];
        [
            senses[0].to_min(o[0]),
            senses.get(1).map_or(0.0, |s| s.to_min(o[1])),
        ]
    };
    let mut order: Vec<usize> = (0..objectives.len()).collect();
    order.sort_by(|&a, &b| {
        let (ka, kb) = (key(a), key(b));
        ka[0].total_cmp(&kb[0]).then(ka[1].total_cmp(&kb[1]))
    });
    let mut keep = Vec::new();
    // The lowest second objective of every point with a strictly lower first one.
    let mut best_before = f64::INFINITY;
    let mut g = 0;
    while g < order.len() {
        let first = key(order[g])[0];
        let end = order[g..]
            .iter()
            .position(|&i| key(i)[0] != first)
            .map_or(order.len(), |k| g + k);
        // In a group of equal first objectives only those of its lowest second one can be
        // non-dominated, and only if no earlier point is as low in the second.
        let lowest = key(order[g])[1];
        if lowest < best_before {
            keep.extend(
                order[g..end]
                    .iter()
                    .copied()
                    .filter(|&i| key(i)[1] == lowest),
            );
        }
        best_before = best_before.min(lowest);
        g = end;
    }
    keep.sort_unstable();
    keep
}

/// Crowding distance of each point of one front (Deb et al. 2002): boundary points get
/// infinity; the others the sum over objectives of their neighbours' normalised gap.
pub fn crowding_distance(front: &[Vec<f64>]) -> Vec<f64> {
    let n = front.len();
    let mut distance = vec![0.0; n];
    if n == 0 {
        return distance;
    }
    let m = front[0].len();
    #[allow(clippy::needless_range_loop)] // k indexes the objective inside every point
    for k in 0..m {
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| front[a][k].total_cmp(&front[b][k]).then(a.cmp(&b)));
        let (lo, hi) = (front[order[0]][k], front[order[n - 1]][k]);
        distance[order[0]] = f64::INFINITY;
        distance[order[n - 1]] = f64::INFINITY;
        let span = hi - lo;
        if span <= 0.0 {
            continue;
        }
        for w in 1..n.saturating_sub(1) {
            let gap = front[order[w + 1]][k] - front[order[w - 1]][k];
            distance[order[w]] += gap / span;
        }
    }
    distance
}

/// The exact hypervolume of a set of 2-objective points against a reference point, all in the
/// objectives' own senses. Points that do not strictly dominate the reference add nothing.
pub fn hypervolume_2d(points: &[Vec<f64>], reference: &[f64], senses: &[Sense]) -> f64 {
    assert_eq!(senses.len(), 2, "hypervolume_2d takes two objectives");
    let r = [
        senses[0].to_min(reference[0]),
        senses[1].to_min(reference[1]),
    ];
    let mut pts: Vec<[f64; 2]> = points
        .iter()
        .map(|p| [senses[0].to_min(p[0]), senses[1].to_min(p[1])])
        .filter(|p| p[0] < r[0] && p[1] < r[1] && p[0].is_finite() && p[1].is_finite())
        .collect();
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let mut volume = 0.0;
    let mut best_y = r[1];
    for (i, p) in pts.iter().enumerate() {
        if p[1] >= best_y {
            continue;
        }
        // The strip from this x to the next point that lowers y is bounded above by y = p[1].
        let next_x = pts[i + 1..]
            .iter()
            .find(|q| q[1] < p[1])
            .map_or(r[0], |q| q[0]);
        volume += (next_x - p[0]) * (r[1] - p[1]);
        best_y = p[1];
    }
    volume
}

/// The hypervolume of a front of one or two objectives (in their own senses) against a
/// reference point: for one objective the best value's distance beyond the reference, for two
/// [`hypervolume_2d`]; NaN for more (no exact measure is computed here).
pub fn hypervolume(points: &[Vec<f64>], reference: &[f64], senses: &[Sense]) -> f64 {
    match senses.len() {
        2 => hypervolume_2d(points, reference, senses),
        1 => points
            .iter()
            .map(|o| (senses[0].to_min(reference[0]) - senses[0].to_min(o[0])).max(0.0))
            .fold(0.0, f64::max),
        _ => f64::NAN,
    }
}

/// Merges several local fronts into the global front: the non-dominated union, with exact
/// duplicates of objectives kept once (the first met). Returns `(which front, index in it)`.
pub fn merge_fronts(fronts: &[Vec<Vec<f64>>], senses: &[Sense]) -> Vec<(usize, usize)> {
    let mut all: Vec<(usize, usize, &Vec<f64>)> = Vec::new();
    for (f, front) in fronts.iter().enumerate() {
        for (i, o) in front.iter().enumerate() {
            all.push((f, i, o));
        }
    }
    let objectives: Vec<Vec<f64>> = all.iter().map(|(_, _, o)| (*o).clone()).collect();
    let mut out: Vec<(usize, usize)> = Vec::new();
    let mut kept: Vec<&Vec<f64>> = Vec::new();
    for k in non_dominated(&objectives, senses) {
        let (f, i, o) = all[k];
        if kept.contains(&o) {
            continue;
        }
        kept.push(o);
        out.push((f, i));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    #[test]
    fn the_sorted_front_is_the_pairwise_one_ties_included() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for case in 0..400 {
            let n = rng.random_range(0..60);
            let k = 1 + case % 2;
            let senses: Vec<Sense> = (0..k)
                .map(|_| {
                    if rng.random_bool(0.5) {
                        Sense::Maximize
                    } else {
                        Sense::Minimize
                    }
                })
                .collect();
            // Few distinct values, so that ties abound.
            let points: Vec<Vec<f64>> = (0..n)
                .map(|_| {
                    (0..k)
                        .map(|_| f64::from(rng.random_range(0..6u8)))
                        .collect()
                })
                .collect();
            assert_eq!(
                non_dominated(&points, &senses),
                non_dominated_pairwise(&points, &senses),
                "case {case}: {points:?} {senses:?}"
            );
        }
    }
}
