"""What the tasks' Gymnasium environments share (:mod:`rf_homing.envs`, :mod:`rf_homing.kheperax_envs`): one robot stepped by its Rust sim, or many stepped by their vector sim in one call with Gymnasium's ``NEXT_STEP`` autoreset."""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

try:
    import gymnasium as gym
    from gymnasium import spaces
    from gymnasium.vector import AutoresetMode, VectorEnv
    from gymnasium.vector.utils import batch_space
except ImportError as e:  # pragma: no cover
    raise ImportError("rf_homing's environments need gymnasium: pip install gymnasium") from e

from ._core import Maze


def maze_of(maze: Any) -> Maze:
    """A ``Maze`` as it is, else the maze its name or file gives."""
    return maze if isinstance(maze, Maze) else Maze(str(maze))


class SimEnv(gym.Env):
    """One robot stepped by a task's sim (``HomingSim``, ``KheperaxSim``), the episode ending
    at its last step (``truncated``, never ``terminated``). A task gives its spaces, how it
    reads an action, and ``reset``."""

    def __init__(self, maze: Any, render_mode: str | None, render_width: int, sim: Callable[[Maze], Any]):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.maze = maze_of(maze)
        self.render_mode = render_mode
        self.render_width = int(render_width)
        self._sim = sim(self.maze)
        self.observation_space = self._observation_space()
        self.action_space = self._action_space()
        self._done = True

    @staticmethod
    def _observation_space() -> spaces.Box:
        raise NotImplementedError

    @staticmethod
    def _action_space() -> spaces.Box:
        raise NotImplementedError

    @staticmethod
    def _actions(action, shape: tuple[int, ...]) -> np.ndarray:
        """``action`` as a C-ordered array of ``shape``."""
        raise NotImplementedError

    def _started(self, obs):
        """The first observation and info of the episode just started."""
        self._done = False
        return np.asarray(obs, dtype=self.observation_space.dtype), self._sim.info()

    def step(self, action):
        """One step with the wheel commands ``action`` (left, right)."""
        if self._done:
            raise RuntimeError("the episode has ended: call reset()")
        a = self._actions(action, (2,))
        obs, reward, truncated = self._sim.step(float(a[0]), float(a[1]))
        self._done = truncated
        return np.asarray(obs, dtype=self.observation_space.dtype), float(reward), False, bool(truncated), self._sim.info()

    def render(self):
        """The maze, the path so far and the robot, as an (H, W, 3) uint8 array."""
        if self.render_mode != "rgb_array":
            return None
        h, w, rgb = self._sim.frame(self.render_width)
        return np.frombuffer(rgb, dtype=np.uint8).reshape(h, w, 3).copy()


class SimVectorEnv(VectorEnv):
    """``num_envs`` robots of a :class:`SimEnv`'s task stepped together by its vector sim
    (``VecHomingSim``, ``VecKheperaxSim``), ended episodes reset on the next step (Gymnasium's
    ``NEXT_STEP`` autoreset: that step's action is ignored, its reward 0). A task gives its
    single environment (``_single``), how it restarts robots and what ``info`` says of the
    episodes that end, and ``reset``."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP}
    _single: type[SimEnv] = SimEnv
    """The task's one-robot environment: its spaces and how it reads actions."""

    def __init__(self, num_envs: int, maze: Any, sim: Callable[[list[Maze], int], Any]):
        self.num_envs = int(num_envs)
        mazes = maze if isinstance(maze, (list, tuple)) else [maze]
        self.mazes = [maze_of(m) for m in mazes]
        self._sim = sim(self.mazes, self.num_envs)
        self.single_observation_space = self._single._observation_space()
        self.single_action_space = self._single._action_space()
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        n = self.num_envs
        single = self.single_observation_space
        self._obs = np.zeros((n, *single.shape), dtype=single.dtype)
        self._rewards = np.zeros(n, dtype=np.float64)
        self._truncated = np.zeros(n, dtype=np.float64)
        self._needs_reset = np.zeros(n, dtype=bool)

    def _check_seeds(self, seed) -> None:
        """Refuses a list of seeds that is not one per robot."""
        if isinstance(seed, (list, tuple)) and len(seed) != self.num_envs:
            raise ValueError(f"{self.num_envs} seeds needed, got {len(seed)}")

    def _restart(self, robots: list[int]) -> None:
        """Starts the episodes of ``robots`` again, their first observations into ``_obs``."""
        raise NotImplementedError

    def _ended(self, ended: np.ndarray, truncated: np.ndarray) -> dict[str, Any]:
        """``info`` on a step where the episodes of robots ``ended`` (``truncated`` marks
        them) have ended."""
        raise NotImplementedError

    def _started(self):
        """The first observations and info of every robot's episode just started."""
        self._needs_reset[:] = False
        return self._obs.copy(), {}

    def step(self, actions):
        """One step of every robot with ``actions`` [num_envs, 2]."""
        a = self._single._actions(actions, (self.num_envs, 2))
        self._sim.step(a, self._obs, self._rewards, self._truncated)
        truncated = self._truncated.astype(bool)
        restarted = np.flatnonzero(self._needs_reset)
        if restarted.size:
            self._restart(restarted.tolist())
            self._rewards[restarted] = 0.0
            truncated[restarted] = False
        ended = np.flatnonzero(truncated)
        info = self._ended(ended, truncated) if ended.size else {}
        self._needs_reset = truncated.copy()
        return self._obs.copy(), self._rewards.copy(), np.zeros(self.num_envs, dtype=bool), truncated, info
