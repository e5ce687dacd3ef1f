#!/usr/bin/env python3
"""Make the Kheperax parity fixture: tests/data/kheperax/*.json.

Run from the repository root with the Kheperax venv (see docs/kheperax.md):

    /var/tmp/kheperax-venv/bin/python scripts/kheperax/make_fixture.py

It regenerates the fixture bit for bit (fixed seed, deterministic JAX on the CPU,
deterministic JSON writer; tested: two runs give identical files).

What it does
------------
* Draws N=1000 policy parameter vectors for Kheperax's MLP (5 -> 8 -> 2, relu hidden,
  tanh output) with a fixed seed:
    - even indices: Kheperax's example initialisation, i.e.
      `jax.vmap(policy_network.init)(keys, zeros((N, 5)))` (flax Dense kernels
      lecun_uniform = U(-sqrt(3/fan_in), +sqrt(3/fan_in)), biases 0);
    - odd indices: the same initialisation followed by one QDax
      `isoline_variation(x, x, key, iso_sigma=0.2, line_sigma=0.0)`, i.e. every
      parameter (biases too) plus N(0, 0.2^2) -- the MAP-Elites example's mutation --
      so that non-zero biases are exercised.
* For each maze (standard, pointmaze, snake, quad_standard, quad_pointmaze,
  quad_snake), with the MAP-Elites example's configuration (episode 250,
  lasers_return_minus_one_if_out_of_range=True), evaluates all N with Kheperax's own
  scoring function (the one MAP-Elites calls): fitness and descriptor.
* Re-plays every policy with a step-by-step scan over Kheperax's own `env.reset` /
  `env.step` / `policy_network.apply`, recording the pose, and checks that it agrees
  with the scoring function bit for bit (fitness, descriptor, obs, actions).
* Also writes one extra file for the standard maze with the library default
  lasers_return_minus_one_if_out_of_range=False (out-of-range lasers read 0.2).

Output files (all in tests/data/kheperax/):
  fixture.json                       metadata + the N flat parameter vectors
  fixture_<maze>.json                per maze: walls, start, per-policy results,
                                     per-step trajectories of the first 10 policies
  fixture_standard_default_lasers.json   the same for the library-default laser flag
                                     (trajectories of the first 2 policies only)
"""

from __future__ import annotations

import argparse
import hashlib
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from common import (  # noqa: E402
    F32,
    MAZE_NAMES,
    jax,
    jnp,
    make_config,
    make_task,
    np,
    to_json,
    walls_as_lists,
)

import flax  # noqa: E402
import kheperax  # noqa: E402
import qdax  # noqa: E402
from jax.flatten_util import ravel_pytree  # noqa: E402
from qdax.core.emitters.mutation_operators import isoline_variation  # noqa: E402

FORMAT_VERSION = 1
SEED = 20240925
N_POLICIES = 1000
N_TRAJ = 10
EPISODE_LENGTH = 250
ISO_SIGMA = 0.2

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT_DIR = os.path.join(REPO, "tests", "data", "kheperax")


def draw_params(policy_network, key):
    """The N policies as a batched flax pytree, plus the flat (N, 66) matrix."""
    key, k_init, k_mut = jax.random.split(key, 3)
    keys = jax.random.split(k_init, N_POLICIES)
    fake_batch = jnp.zeros(shape=(N_POLICIES, 5))
    init_variables = jax.vmap(policy_network.init)(keys, fake_batch)
    mutated, _ = isoline_variation(
        init_variables, init_variables, k_mut, iso_sigma=ISO_SIGMA, line_sigma=0.0
    )
    odd = (jnp.arange(N_POLICIES) % 2) == 1
    params = jax.tree_util.tree_map(
        lambda a, b: jnp.where(odd.reshape((-1,) + (1,) * (a.ndim - 1)), b, a),
        init_variables,
        mutated,
    )
    flat = jax.vmap(lambda p: ravel_pytree(p)[0])(params)
    return params, np.asarray(flat, dtype=np.float32)


def make_rollout(env, policy_network, episode_length):
    """A step-by-step replay with Kheperax's own reset/step/apply, recording what the
    scoring function does not keep (pose, collision flag)."""

    def rollout(params, key):
        state = env.reset(key)

        def body(state, _):
            robot = state.robot
            collided = robot.collides(state.maze)
            actions = policy_network.apply(params, state.obs)
            next_state = env.step(state, actions)
            rec = dict(
                x=jnp.asarray(robot.posture.x, jnp.float32),
                y=jnp.asarray(robot.posture.y, jnp.float32),
                angle=jnp.asarray(robot.posture.angle, jnp.float32),
                obs=state.obs,
                action=actions,
                reward=jnp.asarray(next_state.reward, jnp.float32),
                collided=collided,
                state_desc=state.info["state_descriptor"],
            )
            return next_state, rec

        final, recs = jax.lax.scan(body, state, None, length=episode_length)
        fp = final.robot.posture
        final_pose = jnp.stack(
            [
                jnp.asarray(fp.x, jnp.float32),
                jnp.asarray(fp.y, jnp.float32),
                jnp.asarray(fp.angle, jnp.float32),
            ]
        )
        return recs, final_pose

    return jax.jit(jax.vmap(rollout, in_axes=(0, None)))


def first_true(mask_2d):
    """Index of the first True per row, -1 if none."""
    any_ = mask_2d.any(axis=1)
    idx = mask_2d.argmax(axis=1)
    return np.where(any_, idx, -1).astype(np.int64)


def run_maze(maze_name, lasers_minus_one, params, key, n_traj=N_TRAJ):
    cfg = make_config(maze_name, EPISODE_LENGTH, lasers_minus_one)
    env, policy_network, scoring_fn = make_task(cfg)

    # 1. Kheperax's own scoring function (what MAP-Elites calls).
    t0 = time.time()
    fitnesses, descriptors, extra, _ = jax.jit(scoring_fn)(params, key)
    fitnesses = np.asarray(fitnesses, np.float32)
    descriptors = np.asarray(descriptors, np.float32)
    tr = extra["transitions"]
    t1 = time.time()

    # 2. Step-by-step replay.
    recs, final_pose = make_rollout(env, policy_network, EPISODE_LENGTH)(params, key)
    recs = jax.tree_util.tree_map(np.asarray, recs)
    final_pose = np.asarray(final_pose, np.float32)
    t2 = time.time()

    # 3. Cross-checks: the replay must be the scoring function, bit for bit.
    checks = {
        "obs_bit_exact": bool(np.array_equal(np.asarray(tr.obs), recs["obs"])),
        "actions_bit_exact": bool(np.array_equal(np.asarray(tr.actions), recs["action"])),
        "rewards_bit_exact": bool(np.array_equal(np.asarray(tr.rewards), recs["reward"])),
        "state_desc_bit_exact": bool(
            np.array_equal(np.asarray(tr.state_desc), recs["state_desc"])
        ),
        # the descriptor is the state descriptor of the last transition, i.e. the
        # position BEFORE the last step (after episode_length - 1 moves)
        "descriptor_is_pose_before_last_step": bool(
            np.array_equal(
                descriptors, np.stack([recs["x"][:, -1], recs["y"][:, -1]], axis=-1)
            )
        ),
        "fitness_is_sum_of_rewards_xla_order": bool(
            np.array_equal(
                fitnesses,
                np.array(
                    [xla_sum_f32(r) for r in np.asarray(tr.rewards, np.float32)],
                    np.float32,
                ),
            )
        ),
        "fitness_max_abs_diff_vs_f64_sum": float(
            np.max(np.abs(fitnesses - np.asarray(tr.rewards, np.float64).sum(axis=1)))
        ),
    }
    assert checks["obs_bit_exact"] and checks["actions_bit_exact"], checks
    assert checks["state_desc_bit_exact"] and checks["rewards_bit_exact"], checks

    collided = recs["collided"]
    stuck_step = first_true(collided)
    # Once the pose collides, the robot never moves again (Robot.move keeps the
    # previous robot): check it.
    for i in range(N_POLICIES):
        s = stuck_step[i]
        if s >= 0:
            assert collided[i, s:].all(), (maze_name, i)
            assert (recs["x"][i, s:] == recs["x"][i, s]).all()
            assert (recs["y"][i, s:] == recs["y"][i, s]).all()
            assert (recs["angle"][i, s:] == recs["angle"][i, s]).all()
    checks["stuck_is_permanent"] = True

    robot = cfg.robot
    maze_doc = {
        "format_version": FORMAT_VERSION,
        "maze": maze_name,
        "lasers_return_minus_one_if_out_of_range": bool(lasers_minus_one),
        "episode_length": EPISODE_LENGTH,
        "limits": [[F32(v) for v in cfg.limits[0]], [F32(v) for v in cfg.limits[1]]],
        "start": {
            "x": F32(robot.posture.x),
            "y": F32(robot.posture.y),
            "angle": F32(robot.posture.angle),
        },
        "walls_note": "Maze.walls order (inside walls then the 4 border walls), "
        "float32 values, each [x1, y1, x2, y2]",
        "walls": [[F32(v) for v in row] for row in walls_as_lists(cfg.maze)],
        "num_inside_walls": int(np.asarray(cfg.maze.inside_walls.p1.x).shape[0]),
        "checks": checks,
        "results_note": "per policy i (same order as fixture.json params): "
        "descriptor = Kheperax's behaviour descriptor = (x, y) before the last "
        "(250th) step, i.e. after 249 moves; fitness = "
        "Kheperax's fitness (sum of rewards); stuck_step = first step t (0-based) "
        "at which the pose before step t collides (the robot never moves again), "
        "-1 if never",
        "results": {
            "descriptor": [[F32(a), F32(b)] for a, b in descriptors],
            "fitness": [F32(v) for v in fitnesses],
            "stuck_step": [int(v) for v in stuck_step],
        },
        "trajectories_note": "for the first policies: arrays over steps t = 0..249; "
        "x, y, angle = pose before step t (t = 0 is the start pose); obs = the "
        "observation the policy sees at step t = [laser(-pi/4), laser(0), "
        "laser(+pi/4), bumper_left, bumper_right]; action = raw policy output (tanh) "
        "at step t, [left, right]; collided = character t is '1' when the pose before step t "
        "intersects a wall (then step t does not move); final_pose = (x, y, angle) "
        "after all 250 steps. The reward of step t is -(n*n) with n = "
        "sqrt(w0*w0 + w1*w1), w = clip(clip(action, -1, 1) * 0.025, -0.025, 0.025)",
        "trajectories": [
            {
                "policy": i,
                "x": [F32(v) for v in recs["x"][i]],
                "y": [F32(v) for v in recs["y"][i]],
                "angle": [F32(v) for v in recs["angle"][i]],
                "obs": [[F32(v) for v in row] for row in recs["obs"][i]],
                "action": [[F32(v) for v in row] for row in recs["action"][i]],
                "collided": "".join("1" if c else "0" for c in recs["collided"][i]),
                "final_pose": [F32(v) for v in final_pose[i]],
            }
            for i in range(n_traj)
        ],
    }
    stats = dict(
        maze=maze_name,
        scoring_s=round(t1 - t0, 2),
        replay_s=round(t2 - t1, 2),
        stuck=int((stuck_step >= 0).sum()),
        fit_min=float(fitnesses.min()),
        fit_max=float(fitnesses.max()),
    )
    return maze_doc, stats


def xla_sum_f32(r):
    """The float32 summation order XLA:CPU uses for jnp.sum over 250 rewards
    (reduce-window of 32 with 3 zeros of padding each side, 8 interleaved lanes per
    window combined pairwise, then the 8 window sums combined pairwise); see
    docs/kheperax.md."""
    r = np.asarray(r, np.float32)
    n = r.shape[0]
    nblk = -(-n // 32)
    pad_total = nblk * 32 - n
    lo = pad_total // 2
    p = np.concatenate(
        [np.zeros(lo, np.float32), r, np.zeros(pad_total - lo, np.float32)]
    )

    def tree(v):
        v = np.asarray(v, np.float32)
        while v.shape[0] > 1:
            h = v.shape[0] // 2
            v = (v[:h] + v[h:]).astype(np.float32)
        return v[0]

    sums = []
    for b in range(nblk):
        blk = p[32 * b : 32 * (b + 1)]
        lanes = np.zeros(8, np.float32)
        for i in range(32):
            lanes[i % 8] = np.float32(lanes[i % 8] + blk[i])
        sums.append(tree(lanes))
    return tree(np.array(sums, np.float32))


def write(path, doc):
    text = to_json(doc, indent=1) + "\n"
    with open(path, "w") as f:
        f.write(text)
    return hashlib.sha256(text.encode()).hexdigest()[:16], len(text)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out-dir", default=OUT_DIR)
    args = ap.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)

    key = jax.random.PRNGKey(SEED)
    key, k_params, k_eval = jax.random.split(key, 3)

    _, policy_network, _ = make_task(make_config("standard"))
    params, flat = draw_params(policy_network, k_params)

    # the flattening order, checked on policy 0
    p0 = jax.tree_util.tree_map(lambda x: x[0], params)
    leaves = jax.tree_util.tree_leaves_with_path(p0)
    order = [(jax.tree_util.keystr(k), list(v.shape)) for k, v in leaves]
    manual = np.concatenate([np.asarray(v).reshape(-1) for _, v in leaves])
    assert np.array_equal(manual, flat[0])
    assert order == [
        ("['params']['Dense_0']['bias']", [8]),
        ("['params']['Dense_0']['kernel']", [5, 8]),
        ("['params']['Dense_1']['bias']", [2]),
        ("['params']['Dense_1']['kernel']", [8, 2]),
    ], order

    meta = {
        "format_version": FORMAT_VERSION,
        "kheperax_version": kheperax.__version__,
        "qdax_version": getattr(qdax, "__version__", "0.4.0"),
        "jax_version": jax.__version__,
        "flax_version": flax.__version__,
        "generator": "scripts/kheperax/make_fixture.py",
        "seed": SEED,
        "num_policies": N_POLICIES,
        "episode_length": EPISODE_LENGTH,
        "mazes": MAZE_NAMES,
        "files": {m: f"fixture_{m}.json" for m in MAZE_NAMES}
        | {"standard_default_lasers": "fixture_standard_default_lasers.json"},
        "config": {
            "robot_radius": F32(0.015),
            "wheels_dist": F32(0.03),
            "laser_angles": [F32(-np.pi / 4), 0.0, F32(np.pi / 4)],
            "laser_range": F32(0.2),
            "action_scale": F32(0.025),
            "std_noise_sensor_measures": 0.0,
            "std_noise_wheel_velocities": 0.0,
            "action_repeat": 1,
            "lasers_return_minus_one_if_out_of_range": True,
            "task": "kheperax.tasks.main.KheperaxTask (reward = -|wheel_velocities|^2)",
        },
        "policy": {
            "architecture": "qdax MLP layer_sizes=(8, 2): h = relu(obs @ K0 + b0); "
            "action = tanh(h @ K1 + b1); obs has 5 entries "
            "[laser(-pi/4), laser(0), laser(+pi/4), bumper_left, bumper_right]; "
            "action = [left wheel, right wheel] in [-1, 1], wheel velocity = "
            "clip(action, -1, 1) * 0.025",
            "num_params": int(flat.shape[1]),
            "flattening": "jax.flatten_util.ravel_pytree order (= "
            "jax.tree_util.tree_leaves, dict keys sorted, each leaf row-major): "
            "[0:8] Dense_0.bias b0[j]; [8:48] Dense_0.kernel K0[i][j] at 8 + 8*i + j "
            "(i = input 0..4, j = hidden 0..7); [48:50] Dense_1.bias b1[k]; "
            "[50:66] Dense_1.kernel K1[j][k] at 50 + 2*j + k (j = hidden 0..7, "
            "k = output 0..1)",
            "leaves": [[name, shape] for name, shape in order],
            "distribution": "even indices: Kheperax example init "
            "(jax.vmap(policy_network.init)): K0 ~ U(-sqrt(3/5), sqrt(3/5)), "
            "K1 ~ U(-sqrt(3/8), sqrt(3/8)), b0 = b1 = 0. odd indices: that init "
            "then qdax isoline_variation(x, x, iso_sigma=0.2, line_sigma=0) = "
            "every parameter + N(0, 0.04)",
        },
        "params": [[F32(v) for v in row] for row in flat],
    }
    digests = {}
    h, n = write(os.path.join(args.out_dir, "fixture.json"), meta)
    digests["fixture.json"] = (h, n)

    runs = [(m, True, f"fixture_{m}.json", N_TRAJ) for m in MAZE_NAMES]
    runs.append(("standard", False, "fixture_standard_default_lasers.json", 2))
    for maze_name, lasers_minus_one, fname, n_traj in runs:
        doc, stats = run_maze(maze_name, lasers_minus_one, params, k_eval, n_traj)
        h, n = write(os.path.join(args.out_dir, fname), doc)
        digests[fname] = (h, n)
        print(fname, stats, doc["checks"], flush=True)

    total = sum(n for _, n in digests.values())
    for k, (h, n) in digests.items():
        print(f"{k:40s} {n:9d} bytes sha256[:16]={h}")
    print(f"total {total} bytes")


if __name__ == "__main__":
    main()
