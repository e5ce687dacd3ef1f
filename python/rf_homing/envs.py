"""Gymnasium environments of the project's tasks, stepped by the Rust simulation: the homing task's here, Kheperax's in :mod:`rf_homing.kheperax_envs`, every one registered from :data:`TASKS`.

``RfHoming-v0`` — the paper's homing task: the robot starts at the maze's start pose (the
arena by default) and should reach and stay near the RF emitter.

- **Observation** (``Box(0, 1, (9,), float64)``): the controller's inputs. ``obs[0:8]``: the
  eight IR sensors ds0…ds7 (left side 85°, front-left 45°, front, front, front-right −45°,
  right side −85°, rear, rear), each the Khepera lookup-table reading (0 = nothing within
  5 cm, 1023 = touching) divided by 1023, with the simulation's sensor noise. ``obs[8]``: the
  RF receiver, (S − 1) / 49 where S = 1/r² (r in metres to the emitter), clamped to [1, 50],
  inside the emitter's range (0.3 m) and 1 outside it (so 0 out of range, 1 within 0.141 m).
- **Action** (``Box(-1, 1, (2,), float64)``): the left and right wheel commands as fractions
  of the motor limit (10 rad/s, 0.075 m/s at the rim); beyond ±1 is clamped. A network output
  o ∈ [0, 1] is the command 2·o − 1.
- **Reward**: each control step's term of F1, (1 − i)·S·V·W_L·W_R (i the highest normalised
  IR reading, V the mean absolute wheel command, W_L = (l + 1)/2, W_R = (r + 1)/2), divided by
  the episode's time limit T in seconds, so an episode's rewards sum to its F1 as the project
  scores it (the sum of the terms over T; ``info["f1"]`` is that value exactly, the rewards'
  sum equals it up to rounding).
- **Episode**: the maze's time limit (60 s = 1875 control steps of 32 ms). The task has no
  terminal state (F1 goes on counting while the robot stays in range), so ``terminated`` is
  always False and ``truncated`` is True at the time limit.
- **Seeding**: ``reset(seed=s)`` runs the episode whose noise comes from seed s — the episode
  ``Controller.run_episode(maze, seed=s)`` and evolution run; without a seed one is drawn from
  the environment's generator.
- ``render_mode="rgb_array"``: the maze, the path so far and the robot, as an RGB array.

``Kheperax-v0`` — Kheperax's maze task (QDax's benchmark, re-implemented bit for bit):
:mod:`rf_homing.kheperax_envs` says what it observes, does and earns. Another task is one
entry of :data:`TASKS`.
"""

from __future__ import annotations

from typing import Any, Optional

import numpy as np

try:
    import gymnasium as gym
    from gymnasium import spaces
except ImportError as e:  # pragma: no cover
    raise ImportError("rf_homing.envs needs gymnasium: pip install gymnasium") from e

from ._core import HomingSim, VecHomingSim
from ._sim_envs import SimEnv, SimVectorEnv
from .kheperax_envs import DEFAULT_MAZE as KHEPERAX_DEFAULT_MAZE

CONTROL_STEP_SECS = 0.032
"""The control period, seconds."""


class HomingEnv(SimEnv):
    """The homing task as a Gymnasium environment (the module's doc says what it observes,
    does and earns). ``maze``: a bundled name, a maze file or a ``Maze``; ``noise``: the
    simulation's sensor and wheel noise (on, as in evolution); ``time_limit_secs``: the
    episode's length instead of the maze's."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": int(round(1 / CONTROL_STEP_SECS))}

    def __init__(
        self,
        maze: Any = "arena",
        noise: bool = True,
        time_limit_secs: Optional[float] = None,
        render_mode: Optional[str] = None,
        render_width: int = 400,
    ):
        super().__init__(maze, render_mode, render_width, lambda m: HomingSim(m, noise, time_limit_secs))

    @staticmethod
    def _observation_space() -> spaces.Box:
        return spaces.Box(0.0, 1.0, shape=(9,), dtype=np.float64)

    @staticmethod
    def _action_space() -> spaces.Box:
        return spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float64)

    @staticmethod
    def _actions(action, shape: tuple[int, ...]) -> np.ndarray:
        return np.ascontiguousarray(action, dtype=np.float64).reshape(shape)

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Starts an episode; ``seed`` is its noise seed (a non-negative int)."""
        super().reset(seed=seed)
        if seed is None:
            seed = int(self.np_random.integers(0, 2**63 - 1))
        return self._started(self._sim.reset(int(seed)))


class HomingVectorEnv(SimVectorEnv):
    """``num_envs`` robots of the homing task stepped together in Rust, in parallel on every
    core with the GIL released, one call a step. Each robot is an episode of
    :class:`HomingEnv` (the same observation, action, reward); ended episodes are reset on the
    next step (Gymnasium's ``NEXT_STEP`` autoreset: that step's action is ignored, its reward
    0). ``reset(seed=s)`` gives robot k the episode seed ``s + k``. ``info["f1"]`` holds each
    episode's F1 on the step it ends (``info["_f1"]`` marks which)."""

    _single = HomingEnv

    def __init__(self, num_envs: int = 8, maze: Any = "arena", noise: bool = True, time_limit_secs: Optional[float] = None):
        sim = lambda mazes, n: VecHomingSim(mazes, n, noise, time_limit_secs)
        super().__init__(num_envs, maze, sim)

    def _seeds(self, n: int) -> list[int]:
        return [int(s) for s in self.np_random.integers(0, 2**63 - 1, size=n)]

    def reset(self, *, seed=None, options: Optional[dict] = None):
        """Starts every robot's episode: ``seed`` an int (robot k gets ``seed + k``), a list of
        one seed per robot, or None (drawn from the environment's generator)."""
        self._check_seeds(seed)
        if isinstance(seed, (list, tuple)):
            super().reset(seed=None if seed[0] is None else int(seed[0]))
            seeds = [int(s) if s is not None else self._seeds(1)[0] for s in seed]
        else:
            super().reset(seed=seed)
            seeds = [int(seed) + k for k in range(self.num_envs)] if seed is not None else self._seeds(self.num_envs)
        self._sim.reset(list(range(self.num_envs)), seeds, self._obs)
        return self._started()

    def _restart(self, robots: list[int]) -> None:
        self._sim.reset(robots, self._seeds(len(robots)), self._obs)

    def _ended(self, ended: np.ndarray, truncated: np.ndarray) -> dict[str, Any]:
        f1 = np.full(self.num_envs, np.nan)
        for k in ended:
            f1[k] = self._sim.f1(int(k))
        return {"f1": f1, "_f1": truncated.copy()}


TASKS: dict[str, dict[str, Any]] = {
    "RfHoming-v0": {
        "entry_point": "rf_homing.envs:HomingEnv",
        "vector_entry_point": "rf_homing.envs:HomingVectorEnv",
        "kwargs": {"maze": "arena"},
    },
    "Kheperax-v0": {
        "entry_point": "rf_homing.kheperax_envs:KheperaxEnv",
        "vector_entry_point": "rf_homing.kheperax_envs:KheperaxVectorEnv",
        "kwargs": {"maze": KHEPERAX_DEFAULT_MAZE},
    },
}
"""Every task's environment: its id, entry points and default arguments (one per kind of
task the project has: ``[task] kind = "homing"`` and ``"kheperax"``). A new task is one
more entry."""


def register_envs() -> None:
    """Registers every environment of :data:`TASKS` with Gymnasium (once)."""
    for env_id, spec in TASKS.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, **spec)
