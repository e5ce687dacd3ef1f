//! The three layouts: partitions with gaps, scattered pillars, rooms joined by doors — each drawn on the tick grid from a seeded stream.

use crate::model::rng::SimRng;
use rand::RngExt;

use super::grid::*;
use super::spec::*;

/// Partitions across the longer side (either, for a square), at random places at least
/// [`PARTITION_MIN_PITCH_M`] apart, each from a random one of the two walls it joins, leaving a
/// gap at the other; the emitter and the start in two different corridors, with no more
/// partitions between them than a way of `max_way_m` can go round (each crossing taken as half
/// the partitions' length).
pub(super) fn partitions(arena_t: [i64; 2], max_way_m: f64, rng: &mut SimRng) -> Layout {
    // Work in (along, across): partitions stand at positions along the `along` axis.
    let along_axis = match arena_t[0].cmp(&arena_t[1]) {
        std::cmp::Ordering::Greater => 0,
        std::cmp::Ordering::Less => 1,
        std::cmp::Ordering::Equal => rng.random_range(0..2usize),
    };
    let (length_t, across_t) = (arena_t[along_axis], arena_t[1 - along_axis]);
    let pitch_t = even_ticks(PARTITION_MIN_PITCH_M);
    let fit = u32::try_from(length_t / pitch_t - 1).unwrap_or(0);
    let count = rng.random_range(1..=fit.clamp(1, PARTITION_MAX_COUNT));
    // Spread the slack beyond the least pitches at random: sorted draws in [0, slack].
    let slack_t = (length_t - i64::from(count + 1) * pitch_t).max(0);
    let mut offsets_t: Vec<i64> = (0..count)
        .map(|_| even_in(rng, 0, slack_t).unwrap_or(0))
        .collect();
    offsets_t.sort_unstable();
    let thickness_t = even_ticks(WALL_THICKNESS_M);
    let half_t = thickness_t / 2;
    let to_arena = |along: [i64; 2], across: [i64; 2]| {
        // Edges (lo, hi) along each axis, mapped back to (x, y).
        let (x, y) = if along_axis == 0 {
            (along, across)
        } else {
            (across, along)
        };
        Region {
            lo_t: [x[0], y[0]],
            hi_t: [x[1], y[1]],
        }
    };
    let mut blocks = Vec::new();
    let mut gaps_m = Vec::new();
    let mut positions_t = Vec::new();
    for (i, offset_t) in offsets_t.iter().enumerate() {
        let at_t = (i as i64 + 1) * pitch_t + offset_t;
        let gap_t = even_length(rng, &PARTITION_GAP_M);
        let across = if rng.random_bool(0.5) {
            [0, across_t - gap_t]
        } else {
            [gap_t, across_t]
        };
        let r = to_arena([at_t - half_t, at_t + half_t], across);
        blocks.push(Block::from_edges(
            r.lo_t[0], r.lo_t[1], r.hi_t[0], r.hi_t[1],
        ));
        gaps_m.push(format!("{:.3}", metres(gap_t)));
        positions_t.push(at_t);
    }
    // Corridors between the walls and partitions.
    let mut edges_t = vec![0];
    for at_t in &positions_t {
        edges_t.extend([at_t - half_t, at_t + half_t]);
    }
    edges_t.push(length_t);
    let corridors: Vec<Region> = edges_t
        .chunks(2)
        .map(|c| to_arena([c[0], c[1]], [0, across_t]))
        .collect();
    let most_between = ((2.0 * max_way_m / metres(across_t)).floor() as usize).max(1);
    let emitter_k = rng.random_range(0..corridors.len() as u32) as usize;
    let candidates: Vec<usize> = (0..corridors.len())
        .filter(|&k| k != emitter_k && k.abs_diff(emitter_k) <= most_between)
        .collect();
    let start_k = match candidates.len() {
        0 => (emitter_k + 1) % corridors.len(),
        n => candidates[rng.random_range(0..n as u32) as usize],
    };
    let axis_name = if along_axis == 0 { "x" } else { "y" };
    Layout {
        arena_t,
        blocks,
        emitter_region: corridors[emitter_k],
        start_region: corridors[start_k],
        summary: format!(
            "{count} partition{s} {WALL_THICKNESS_M} m thick across the arena at {axis_name} = {at} m, each from one wall leaving a gap at the other ({gaps} m), at least {PARTITION_MIN_PITCH_M} m apart; the start and the emitter in different corridors",
            s = if count == 1 { "" } else { "s" },
            at = positions_t
                .iter()
                .map(|&t| format!("{:.3}", metres(t)))
                .collect::<Vec<_>>()
                .join(", "),
            gaps = gaps_m.join(", "),
        ),
    }
}

/// Pillars at random places with random sides and rotations, kept
/// [`PILLAR_CLEARANCE_M`] apart and from the walls; the start and the emitter anywhere free.
pub(super) fn pillars(arena_t: [i64; 2], rng: &mut SimRng) -> Layout {
    let area_m2 = metres(arena_t[0]) * metres(arena_t[1]);
    let fewest = ((PILLAR_DENSITY_PER_M2.start() * area_m2).ceil() as u32).max(1);
    let most = ((PILLAR_DENSITY_PER_M2.end() * area_m2).floor() as u32).max(fewest);
    let wanted = rng.random_range(fewest..=most).min(PILLAR_MAX_COUNT);
    let clearance_t = PILLAR_CLEARANCE_M * TICKS_PER_M;
    let mut blocks: Vec<Block> = Vec::new();
    for _ in 0..wanted {
        let size_t = [
            even_length(rng, &PILLAR_SIDE_M),
            even_length(rng, &PILLAR_SIDE_M),
        ];
        let rotation_deg = rng.random_range(0..PILLAR_MAX_ROTATION_DEG);
        let mut pillar = Block {
            center_t: [0, 0],
            size_t,
            rotation_deg,
        };
        let reach_t = (pillar.circumradius_t() + clearance_t).ceil() as i64;
        let region = Region {
            lo_t: [reach_t; 2],
            hi_t: [arena_t[0] - reach_t, arena_t[1] - reach_t],
        };
        let spot = place_point(rng, &region, PILLAR_PLACEMENT_TRIES, |p| {
            blocks.iter().all(|b| {
                let d = norm(p[0] - b.center_t[0] as f64, p[1] - b.center_t[1] as f64);
                d - b.circumradius_t() - pillar.circumradius_t() >= clearance_t
            })
        });
        if let Some(center_t) = spot {
            pillar.center_t = center_t;
            blocks.push(pillar);
        }
    }
    let whole = Region {
        lo_t: [0, 0],
        hi_t: arena_t,
    };
    Layout {
        arena_t,
        summary: format!(
            "{} pillars (sides {:.2}–{:.2} m, rotated 0–{PILLAR_MAX_ROTATION_DEG}°, their circumscribed circles at least {PILLAR_CLEARANCE_M} m apart and from the walls); the start and the emitter anywhere free",
            blocks.len(),
            PILLAR_SIDE_M.start(),
            PILLAR_SIDE_M.end(),
        ),
        blocks,
        emitter_region: whole,
        start_region: whole,
    }
}

/// Two different indices below `n` (n ≥ 2), uniformly.
fn two_distinct(rng: &mut SimRng, n: usize) -> (usize, usize) {
    let n = u32::try_from(n).unwrap_or(u32::MAX).max(2);
    let a = rng.random_range(0..n);
    let b = (a + rng.random_range(1..n)) % n;
    (a as usize, b as usize)
}

/// A grid of rooms (wall lines evenly spaced, moved by up to [`ROOM_JITTER_FRACTION`]), doors
/// on a random spanning tree of the rooms (randomised Kruskal) and, with
/// [`ROOM_EXTRA_DOOR_PROBABILITY`], in other walls; the emitter and the start in two different
/// rooms.
pub(super) fn rooms(arena_t: [i64; 2], rng: &mut SimRng) -> Layout {
    let thickness_t = even_ticks(WALL_THICKNESS_M);
    let half_t = thickness_t / 2;
    let per_side = |side_t: i64| {
        u32::try_from((metres(side_t) / ROOM_MIN_SIDE_M).floor() as i64)
            .unwrap_or(1)
            .clamp(1, ROOM_MAX_PER_SIDE)
    };
    let (most_cols, most_rows) = (per_side(arena_t[0]), per_side(arena_t[1]));
    let mut cols = rng.random_range(1..=most_cols);
    let mut rows = rng.random_range(1..=most_rows);
    if cols * rows == 1 {
        if most_cols >= most_rows {
            cols = most_cols.max(2);
        } else {
            rows = most_rows.max(2);
        }
    }
    // Wall lines: 0, the inner lines, the side.
    let mut lines = |n: u32, side_t: i64| -> Vec<i64> {
        let room_t = side_t / i64::from(n);
        let jitter_t = (ROOM_JITTER_FRACTION * room_t as f64) as i64;
        let mut at = vec![0];
        for i in 1..i64::from(n) {
            let even = i * room_t;
            at.push(even_in(rng, even - jitter_t, even + jitter_t).unwrap_or(even - even % 2));
        }
        at.push(side_t);
        at
    };
    let xs = lines(cols, arena_t[0]);
    let ys = lines(rows, arena_t[1]);
    let (cols_u, rows_u) = (cols as usize, rows as usize);
    let room = |c: usize, r: usize| r * cols_u + c;
    // Inner walls between neighbouring rooms: (room a, room b, vertical wall?, line, cell).
    let mut walls: Vec<(usize, usize, bool, usize, usize)> = Vec::new();
    for r in 0..rows_u {
        for c in 1..cols_u {
            walls.push((room(c - 1, r), room(c, r), true, c, r));
        }
    }
    for r in 1..rows_u {
        for c in 0..cols_u {
            walls.push((room(c, r - 1), room(c, r), false, r, c));
        }
    }
    // Randomised Kruskal: shuffle (Fisher–Yates on u32 draws), join rooms not yet joined.
    for i in (1..walls.len()).rev() {
        let j = rng.random_range(0..=i as u32) as usize;
        walls.swap(i, j);
    }
    let mut parent: Vec<usize> = (0..cols_u * rows_u).collect();
    // Door intervals per wall line: (vertical?, line) → [(lo, hi)] along the line.
    let mut doors: std::collections::BTreeMap<(bool, usize), Vec<[i64; 2]>> =
        std::collections::BTreeMap::new();
    let margin_t = even_ticks(DOOR_CORNER_MARGIN_M);
    let mut door_count = 0;
    for &(a, b, vertical, line, cell) in &walls {
        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
        let joined = ra == rb;
        if !joined {
            parent[ra] = rb;
        }
        if joined && !rng.random_bool(ROOM_EXTRA_DOOR_PROBABILITY) {
            continue;
        }
        let span = if vertical { &ys } else { &xs };
        let lo_t = span[cell] + half_t + margin_t;
        let hi_t = span[cell + 1] - half_t - margin_t;
        let width_t = even_length(rng, &DOOR_WIDTH_M).min((hi_t - lo_t) / 2 * 2);
        let door_lo_t = match even_in(rng, lo_t, hi_t - width_t) {
            Some(t) if width_t > 0 => t,
            // A wall too short for a door (not with the constants above): leave it closed.
            _ => continue,
        };
        doors
            .entry((vertical, line))
            .or_default()
            .push([door_lo_t, door_lo_t + width_t]);
        door_count += 1;
    }
    // Each inner wall line from wall to wall, cut at its doors.
    let mut blocks = Vec::new();
    for (vertical, n, at, side_t) in [
        (true, cols_u, &xs, arena_t[1]),
        (false, rows_u, &ys, arena_t[0]),
    ] {
        for (line, &line_t) in at.iter().enumerate().take(n).skip(1) {
            let mut cuts = doors.remove(&(vertical, line)).unwrap_or_default();
            cuts.sort_unstable();
            let mut from_t = 0;
            for [lo_t, hi_t] in cuts.into_iter().chain([[side_t, side_t]]) {
                if lo_t > from_t {
                    let across = [line_t - half_t, line_t + half_t];
                    blocks.push(if vertical {
                        Block::from_edges(across[0], from_t, across[1], lo_t)
                    } else {
                        Block::from_edges(from_t, across[0], lo_t, across[1])
                    });
                }
                from_t = hi_t;
            }
        }
    }
    let region = |k: usize| {
        let (c, r) = (k % cols_u, k / cols_u);
        let inset = |at: &[i64], i: usize, n: usize| {
            let lo = if i == 0 { at[0] } else { at[i] + half_t };
            let hi = if i + 1 == n {
                at[n]
            } else {
                at[i + 1] - half_t
            };
            [lo, hi]
        };
        let (x, y) = (inset(&xs, c, cols_u), inset(&ys, r, rows_u));
        Region {
            lo_t: [x[0], y[0]],
            hi_t: [x[1], y[1]],
        }
    };
    let (emitter_k, start_k) = two_distinct(rng, cols_u * rows_u);
    Layout {
        arena_t,
        blocks,
        emitter_region: region(emitter_k),
        start_region: region(start_k),
        summary: format!(
            "{cols} × {rows} rooms, walls {WALL_THICKNESS_M} m thick, {door_count} door{s} {:.2}–{:.2} m wide (a random spanning tree of the rooms, and each other wall with chance {ROOM_EXTRA_DOOR_PROBABILITY}); the start and the emitter in different rooms",
            DOOR_WIDTH_M.start(),
            DOOR_WIDTH_M.end(),
            s = if door_count == 1 { "" } else { "s" },
        ),
    }
}

/// The representative of `k`'s set in a union–find forest (halving the path).
fn find(parent: &mut [usize], mut k: usize) -> usize {
    while parent[k] != k {
        parent[k] = parent[parent[k]];
        k = parent[k];
    }
    k
}
