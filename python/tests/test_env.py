"""The Gymnasium environments: Gymnasium's checker, the reward's sum is the project's F1,
seeding, truncation, rendering, and the vector environment steps the same episodes."""

from __future__ import annotations


import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import rf_homing as rf
from conftest import run_releasing_the_gil
from rf_homing.envs import HomingEnv, HomingVectorEnv, TASKS

CONTROLLER = str(__import__("pathlib").Path(__file__).resolve().parents[2] / "tests/data/fuzz/seeds/controller-v2.json")


def drive(env, controller, seed):
    """An episode of ``env`` driven by the controller's network: (rewards, last info, steps)."""
    obs, info = env.reset(seed=seed)
    controller.reset()
    rewards, steps = [], 0
    while True:
        left, right = controller.step(list(obs))
        obs, reward, terminated, truncated, info = env.step([2 * left - 1, 2 * right - 1])
        assert env.observation_space.contains(obs)
        rewards.append(reward)
        steps += 1
        assert not terminated
        if truncated:
            return rewards, info, steps


def test_every_task_is_registered_and_passes_gymnasiums_checker():
    for env_id in TASKS:
        env = gym.make(env_id, render_mode="rgb_array")
        check_env(env.unwrapped, skip_render_check=False)
        env.close()


def test_an_episodes_rewards_sum_to_the_projects_f1():
    c = rf.load_controller(CONTROLLER)
    for maze in ["arena", "o-maze"]:
        env = HomingEnv(maze=maze)
        rewards, info, steps = drive(env, c, seed=21)
        rust = c.run_episode(rf.Maze(maze), seed=21)
        assert steps == 1875
        assert info["f1"] == rust["f1"], "the episode is the simulation's, bit for bit"
        assert sum(rewards) == pytest.approx(rust["f1"], rel=1e-12, abs=1e-12)
        assert info["collisions"] == rust["collisions"]
        assert info["reached_at_secs"] == rust["reached_at_secs"]
        # And evaluation's F1 of the same episode (the robustness trial with this seed would
        # derive its own; here the episode seed is given directly).
        assert rust["f1"] > 0 or maze != "arena"


def test_seeding_truncation_and_rendering():
    env = HomingEnv(time_limit_secs=2.0, render_mode="rgb_array")
    a, _ = env.reset(seed=4)
    b, _ = env.reset(seed=4)
    assert np.array_equal(a, b)
    trajectories = []
    for _ in range(2):
        env.reset(seed=9)
        obs = [env.step([0.3, 0.9])[0] for _ in range(20)]
        trajectories.append(np.array(obs))
    assert np.array_equal(*trajectories)
    env.reset(seed=9)
    steps = 0
    while not env.step([1.0, 1.0])[3]:
        steps += 1
    assert steps + 1 == env._sim.total_steps == 63, "2 s of 32-ms steps, rounded half away from zero"
    with pytest.raises(RuntimeError):
        env.step([0.0, 0.0])
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.shape == (400, 400, 3) and frame.std() > 0


def test_nan_wheel_commands_are_refused_naming_the_robot():
    env = HomingEnv(time_limit_secs=2.0)
    env.reset(seed=1)
    with pytest.raises(ValueError, match="wheel commands .*must be numbers, not NaN"):
        env.step([float("nan"), 0.0])
    env.step([np.inf, -np.inf])  # beyond [-1, 1] is clamped to the motor limit
    venv = HomingVectorEnv(3, time_limit_secs=2.0)
    venv.reset(seed=1)
    actions = np.zeros((3, 2))
    actions[2, 1] = np.nan
    with pytest.raises(ValueError, match="of robot 2"):
        venv.step(actions)


def test_the_vector_env_steps_the_single_envs_episodes():
    n = 6
    venv = HomingVectorEnv(n, time_limit_secs=3.0)
    obs, _ = venv.reset(seed=100)
    single = [HomingEnv(time_limit_secs=3.0) for _ in range(n)]
    expected = np.array([e.reset(seed=100 + k)[0] for k, e in enumerate(single)])
    assert np.array_equal(obs, expected)
    rng = np.random.default_rng(0)
    total = np.zeros(n)
    for t in range(round(3.0 / 0.032)):
        actions = rng.uniform(-1, 1, size=(n, 2))
        obs, rewards, terminated, truncated, info = venv.step(actions)
        for k, e in enumerate(single):
            o, r, _, tr, inf = e.step(actions[k])
            assert np.array_equal(obs[k], o) and rewards[k] == r and truncated[k] == tr
        total += rewards
    assert truncated.all() and not terminated.any()
    assert np.array_equal(info["f1"], [e._sim.info()["f1"] for e in single])
    # Next step: every robot starts again (its action ignored, reward 0).
    obs, rewards, _, truncated, _ = venv.step(np.zeros((n, 2)))
    assert not truncated.any() and (rewards == 0).all()


def test_the_vector_env_releases_the_gil_while_it_steps():
    # 1,024 robots: some 0.2 s of stepping here, four times the 0.05 s the check needs (256
    # took 0.045-0.056 s, a clean clone's CI once under it).
    venv = HomingVectorEnv(1024)
    venv.reset(seed=0)
    run_releasing_the_gil(lambda: venv._sim.run_constant(1875, 0.5, 0.4))
