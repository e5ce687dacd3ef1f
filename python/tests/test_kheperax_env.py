"""``Kheperax-v0``: Gymnasium's checker, Kheperax's own fixture and the project's evaluation
reproduced bit for bit by an episode driven from Python, the fitness and its float64 sum,
truncation, determinism, rendering, refusals, and the vector form."""

from __future__ import annotations

import json
import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import rf_homing as rf
from conftest import REPO, run_releasing_the_gil
from rf_homing.kheperax_envs import KheperaxEnv, KheperaxVectorEnv

FIXTURE = REPO / "tests" / "data" / "kheperax"
KHEPERAX_ME = REPO / "assets" / "experiments" / "kheperax-me.toml"
# The fixture's six mazes, by their fixture names and bundled names.
MAZES = {
    "standard": "kheperax-standard",
    "pointmaze": "kheperax-pointmaze",
    "snake": "kheperax-snake",
    "quad_standard": "kheperax-quad-standard",
    "quad_pointmaze": "kheperax-quad-pointmaze",
    "quad_snake": "kheperax-quad-snake",
}


def fixture(name: str) -> dict:
    return json.loads((FIXTURE / f"{name}.json").read_text())


@pytest.fixture(scope="module")
def params() -> list[list[float]]:
    """The fixture's 1000 policies (66 float32 parameters each, written so that they parse
    back to the same float32)."""
    return fixture("fixture")["params"]


def f32(x) -> np.ndarray:
    return np.asarray(x, dtype=np.float32)


def drive(env: KheperaxEnv, policy: rf.KheperaxPolicy) -> dict:
    """One episode of ``env`` driven by ``policy``'s own actions: every observation, action,
    reward and info."""
    obs, info = env.reset(seed=0)
    out = {"obs": [obs], "actions": [], "rewards": [], "infos": [info], "terminated": [], "truncated": []}
    while True:
        action = policy.act(obs)
        obs, reward, terminated, truncated, info = env.step(action)
        assert env.observation_space.contains(obs)
        for key, value in [("actions", action), ("rewards", reward), ("infos", info), ("terminated", terminated), ("truncated", truncated)]:
            out[key].append(value)
        if truncated:
            return out
        out["obs"].append(obs)


def test_kheperax_v0_passes_gymnasiums_checker_under_both_contacts_and_in_a_quad_maze():
    for contact in rf.KheperaxSim.CONTACTS:
        for maze in ["kheperax-standard", "kheperax-quad-snake"]:
            env = gym.make("Kheperax-v0", maze=maze, contact=contact, render_mode="rgb_array")
            assert env.unwrapped.contact == contact
            check_env(env.unwrapped, skip_render_check=False)
            env.close()
    assert KheperaxEnv().contact == "sliding" == rf.KheperaxSim.DEFAULT_CONTACT, "the project's default"
    assert KheperaxEnv().episode_steps == 250, "Kheperax's MAP-Elites example's"


def test_the_spaces_are_kheperaxs_lasers_bumpers_and_wheels():
    env = KheperaxEnv()
    space = env.observation_space
    assert space.dtype == np.float32 and space.shape == (5,)
    assert list(space.low) == [-1.0] * 5
    assert list(space.high) == [f32(0.2)] * 3 + [1.0, 1.0], "the lasers' reach, the bumpers' +1"
    assert env.action_space.dtype == np.float32 and list(env.action_space.low) == [-1, -1]
    obs, _ = env.reset()
    lasers = obs[:3]
    assert all(x == -1.0 or 0.0 <= x <= f32(0.2) for x in lasers), "−1 or a distance within reach"
    assert set(obs[3:]) <= {-1.0, 1.0}
    assert env._sim.out_of_range == -1.0


def test_an_episode_is_kheperaxs_fixture_step_by_step(params):
    """The fixture's first policies' every step (written by Kheperax 0.2.0 itself): the
    observations the policy sees, its actions, the poses, the blocked steps, and at the end
    Kheperax's fitness and descriptor — all bit for bit, in float32."""
    doc = fixture("fixture_standard")
    env = KheperaxEnv("kheperax-standard", contact="kheperax-exact")
    for tr in doc["trajectories"]:
        k = tr["policy"]
        ep = drive(env, rf.KheperaxPolicy(params[k]))
        assert len(ep["rewards"]) == 250
        assert np.array_equal(np.array(ep["obs"]), f32(tr["obs"])), f"policy {k}: observations"
        assert np.array_equal(f32(ep["actions"]), f32(tr["action"])), f"policy {k}: actions"
        poses = f32([info["kheperax_pose"] for info in ep["infos"][:250]])
        assert np.array_equal(poses, f32(np.array([tr["x"], tr["y"], tr["angle"]]).T)), f"policy {k}: poses"
        blocked = "".join("1" if info["blocked"] else "0" for info in ep["infos"][1:])
        assert blocked == tr["collided"], f"policy {k}: the steps that did not move"
        last = ep["infos"][-1]
        assert f32(last["fitness"]) == f32(doc["results"]["fitness"][k])
        assert list(f32(last["descriptor"])) == list(f32(doc["results"]["descriptor"][k]))


def test_in_every_fixture_maze_the_env_ends_where_kheperax_does(params):
    """20 policies in each of the six mazes (Kheperax's own contact): the fitness and the
    position before the last step (Kheperax's descriptor, in its own frame) bit for bit; the
    descriptor the project's, a fraction of the maze's size."""
    for name, maze in MAZES.items():
        doc = fixture(f"fixture_{name}")
        env = KheperaxEnv(maze, contact="kheperax-exact")
        for k in range(0, 1000, 50):
            ep = drive(env, rf.KheperaxPolicy(params[k]))
            before_last = ep["infos"][-2]["kheperax_pose"][:2]
            want = f32(doc["results"]["descriptor"][k])
            assert list(f32(before_last)) == list(want), f"{name} policy {k}"
            assert f32(ep["infos"][-1]["fitness"]) == f32(doc["results"]["fitness"][k]), f"{name} policy {k}"
            shift, size = (1.0, 2.0) if name.startswith("quad_") else (0.0, 1.0)
            expected = [(float(v) + shift) / size for v in want]
            assert ep["infos"][-1]["descriptor"] == pytest.approx(expected, abs=1e-15)


def config_with(path, old: str, new: str) -> str:
    """kheperax-me.toml with every ``old`` replaced by ``new``, written to ``path``."""
    text = KHEPERAX_ME.read_text()
    assert old in text, old
    path.write_text(text.replace(old, new))
    return str(path)


def test_the_env_gives_the_rust_evaluations_fitness_and_descriptor_bit_for_bit(params, tmp_path):
    """The project's evaluation of a genome (``HomingProblem.evaluate_genomes`` on
    kheperax-me.toml's task, and variants of it) and the environment driven by the same
    genome's policy agree to the last bit, under both contacts and in a quad maze (another
    frame)."""
    genomes = params[:40]
    cases = {
        ("kheperax-standard", "kheperax-exact"): str(KHEPERAX_ME),
        ("kheperax-standard", "sliding"): config_with(tmp_path / "sliding.toml", 'contact = "kheperax-exact"', 'contact = "sliding"'),
        ("kheperax-quad-snake", "kheperax-exact"): config_with(tmp_path / "quad.toml", '"kheperax-standard"', '"kheperax-quad-snake"'),
    }
    descriptors = {}
    for (maze, contact), config in cases.items():
        problem = rf.HomingProblem(config)
        assert (problem.task, problem.kind, problem.num_reals, problem.num_bits) == ("kheperax", "kheperax-mlp", 66, 0)
        assert problem.mazes == [maze] and problem.descriptor_dims == 2
        rust = problem.evaluate_genomes(genomes, [[]])
        env = KheperaxEnv(maze, contact=contact)
        for k, (g, r) in enumerate(zip(genomes, rust)):
            last = drive(env, rf.KheperaxPolicy(g))["infos"][-1]
            assert last["fitness"].hex() == r["f1"].hex(), f"{maze} {contact} genome {k}: fitness"
            assert [x.hex() for x in last["descriptor"]] == [x.hex() for x in r["descriptor"]], f"{maze} {contact} genome {k}"
        descriptors[(maze, contact)] = [r["descriptor"] for r in rust]
    exact, sliding = descriptors[("kheperax-standard", "kheperax-exact")], descriptors[("kheperax-standard", "sliding")]
    assert sum(a != b for a, b in zip(exact, sliding)) >= 5, "the contact changes where robots that meet walls end"


def test_the_rewards_sum_to_the_fitness_in_kheperaxs_order_and_to_within_rounding_in_float64(params):
    env = KheperaxEnv(contact="kheperax-exact")
    plain_differs = 0
    for k in range(20):
        ep = drive(env, rf.KheperaxPolicy(params[k]))
        rewards, fitness = ep["rewards"], ep["infos"][-1]["fitness"]
        limit = 2 * rf.KheperaxSim.MAX_WHEEL_STEP**2
        assert all(-limit * (1 + 1e-6) <= r <= 0.0 for r in rewards), "minus the squared wheel moves"
        assert all(f32(r) == r for r in rewards), "each reward a float32"
        assert rf.KheperaxSim.sum_rewards(rewards) == fitness, "Kheperax's order gives the fitness exactly"
        assert math.isclose(sum(rewards), fitness, rel_tol=0.0, abs_tol=1e-6), "a float64 sum: rounding only"
        assert math.isclose(math.fsum(rewards), fitness, rel_tol=0.0, abs_tol=1e-6)
        plain_differs += sum(rewards) != fitness
        assert all("fitness" not in info for info in ep["infos"][:-1]), "the fitness at the end only"
    assert plain_differs > 0, "the float64 sum is not the fitness: that is why info holds it"


def test_episodes_truncate_at_the_step_limit_and_are_the_same_whatever_the_seed():
    env = KheperaxEnv(episode_steps=5)
    flags = []
    env.reset(seed=1)
    for _ in range(5):
        _, _, terminated, truncated, info = env.step([0.3, 0.8])
        flags.append((terminated, truncated))
    assert flags == [(False, False)] * 4 + [(False, True)]
    assert info["steps"] == 5 and len(info["descriptor"]) == 2
    with pytest.raises(RuntimeError, match="reset"):
        env.step([0.0, 0.0])
    runs = []
    for seed in [1, 2, None]:
        obs, _ = env.reset(seed=seed)
        steps = [obs] + [env.step([0.9, -0.2])[0] for _ in range(5)]
        runs.append((np.array(steps), env._sim.info()["fitness"]))
    assert all(np.array_equal(runs[0][0], r[0]) and runs[0][1] == r[1] for r in runs), "deterministic"
    assert KheperaxEnv(episode_steps=1000).episode_steps == 1000


def test_rendering_draws_the_maze_the_path_and_the_robot():
    env = KheperaxEnv("kheperax-quad-pointmaze", render_mode="rgb_array", render_width=300)
    env.reset()
    start = env.render()
    assert start.dtype == np.uint8 and start.shape == (300, 300, 3) and start.std() > 0
    for _ in range(40):
        env.step([1.0, 0.6])
    moved = env.render()
    assert moved.shape == start.shape and (moved != start).any(axis=2).sum() > 20, "the path and the robot moved"
    assert KheperaxEnv().render() is None


def test_bad_input_is_refused_naming_the_problem():
    with pytest.raises(ValueError, match="no-such-maze"):
        KheperaxEnv("no-such-maze")
    with pytest.raises(ValueError, match="no-such-maze"):
        gym.make("Kheperax-v0", maze="no-such-maze")
    with pytest.raises(ValueError, match="contact must be 'sliding' or 'kheperax-exact', got 'exact'"):
        KheperaxEnv(contact="exact")
    for steps in [0, -3, 10**9]:
        with pytest.raises(ValueError, match="episode_steps must be from 1 to 100000"):
            KheperaxEnv(episode_steps=steps)
    with pytest.raises(ValueError, match="render_mode"):
        KheperaxEnv(render_mode="human")
    env = KheperaxEnv()
    env.reset()
    with pytest.raises(ValueError, match="NaN"):
        env.step([float("nan"), 0.0])
    with pytest.raises(ValueError, match="shape"):
        env.step([0.1, 0.2, 0.3])
    env.step([np.inf, -np.inf])  # beyond [-1, 1] is clipped, as Kheperax clips it
    with pytest.raises(ValueError, match="66 parameters"):
        rf.KheperaxPolicy([0.1] * 65)
    with pytest.raises(ValueError, match="finite"):
        rf.KheperaxPolicy([float("nan")] + [0.0] * 65)
    with pytest.raises(ValueError, match="5 inputs"):
        rf.KheperaxPolicy([0.1] * 66).act([0.0] * 9)
    venv = KheperaxVectorEnv(3)
    venv.reset()
    actions = np.zeros((3, 2), dtype=np.float32)
    actions[2, 1] = np.nan
    with pytest.raises(ValueError, match="robot 2"):
        venv.step(actions)
    with pytest.raises(ValueError, match="shape"):
        venv.step(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="no robot 7"):
        venv._sim.fitness(7)


def test_the_vector_env_steps_the_single_envs_episodes_bit_for_bit():
    mazes = ["kheperax-standard", "kheperax-snake", "kheperax-pointmaze", "kheperax-quad-standard"]
    n, steps = len(mazes), 30
    venv = KheperaxVectorEnv(n, maze=mazes, contact="kheperax-exact", episode_steps=steps)
    single = [KheperaxEnv(m, contact="kheperax-exact", episode_steps=steps) for m in mazes]
    obs, _ = venv.reset(seed=5)
    first = np.array([e.reset()[0] for e in single])
    assert obs.dtype == np.float32 and np.array_equal(obs, first)
    rng = np.random.default_rng(0)
    for t in range(steps):
        actions = rng.uniform(-1.2, 1.2, size=(n, 2)).astype(np.float32)
        obs, rewards, terminated, truncated, info = venv.step(actions)
        for k, e in enumerate(single):
            o, r, _, tr, last = e.step(actions[k])
            assert np.array_equal(obs[k], o) and rewards[k] == r and truncated[k] == tr, (t, k)
    assert truncated.all() and not terminated.any()
    assert list(info["fitness"]) == [e._sim.info()["fitness"] for e in single]
    assert info["descriptor"].tolist() == [e._sim.info()["descriptor"] for e in single]
    assert info["_fitness"].all()
    # Next step: every robot starts again (its action ignored, its reward 0).
    obs, rewards, _, truncated, info = venv.step(np.zeros((n, 2), dtype=np.float32))
    assert not truncated.any() and (rewards == 0).all() and np.array_equal(obs, first) and info == {}


def test_the_vector_env_releases_the_gil_while_it_steps():
    # 4,096 robots: some 0.2 s of stepping here, four times the 0.05 s the check needs (1,024
    # took 0.047 s on a clean clone's CI, under it; as test_env.py's twin).
    venv = KheperaxVectorEnv(4096, episode_steps=1000)
    venv.reset()
    made = run_releasing_the_gil(lambda: venv._sim.run_constant(1000, 0.5, 0.4))
    assert made == 4096 * 1000


def test_the_homing_task_gives_its_descriptor_too():
    problem = rf.HomingProblem()
    assert problem.task == "homing"
    c = rf.load_controller(str(REPO / "tests/data/fuzz/seeds/controller-v2.json"))
    (r,) = problem.evaluate_genomes([c.reals], [c.bits], seed=3)
    assert len(r["descriptor"]) == problem.descriptor_dims > 0
    assert all(0.0 <= x <= 1.0 for x in r["descriptor"])
