"""Kheperax's maze task as Gymnasium environments, stepped by the Rust core's bit-exact re-implementation of Kheperax.

``Kheperax-v0`` — QDax's Khepera-like maze benchmark (``kheperax==0.2.0``), as the project
runs it (``[task] kind = "kheperax"``, ``src/model/kheperax/``): a disc of radius 0.015 in a
maze of unit-length walls (``kheperax-standard`` by default; the six bundled Kheperax mazes or
any maze file), starting where Kheperax starts it, computing in float32 exactly as Kheperax's
XLA build does.

- **Observation** (``Box(low, high, (5,), float32)``): what Kheperax's policy sees, exactly.
  ``obs[0:3]``: the three lasers at −45°, 0° and +45° from the heading — the distance from the
  robot's **centre** to the nearest wall the ray crosses, in maze units (``[0, 0.2]``; the
  quad mazes' frame is Kheperax's own ``[-1, 1]²``), or **−1** when the ray meets nothing
  within its reach of 0.2 (the project's world, as every Kheperax example, sets
  ``lasers_return_minus_one_if_out_of_range``; Kheperax's library default would read 0.2
  there, which the project does not offer). So a laser reads −1 or a value in ``[0, 0.2]``,
  never in between. ``obs[3:5]``: the two bumpers, +1 when a wall lies within the radius on
  that side (Kheperax's "left" is a wall at a relative angle in (−90°, 0°], i.e. the robot's
  right-hand side in a y-up frame; "right" [0°, 90°)), else −1 — computed at the pose
  **before** the step, as Kheperax does. The bounds come from the Rust core
  (``KheperaxSim.LASER_RANGE``, ``LASER_OUT_OF_RANGE``, ``BUMPER_ON``, ``BUMPER_OFF``).
- **Action** (``Box(-1, 1, (2,), float32)``): the left and right wheel commands, as the
  policy's tanh outputs; each is rounded to float32 and clipped to [−1, 1] (as Kheperax clips
  it) and moves its wheel ``0.025 × command`` this step. NaN is refused (``ValueError``).
- **Reward**: Kheperax's, minus the squared wheel moves, ``−(d_l² + d_r²)``, in float32
  (at most 0.00125 a step away from 0). ``info["fitness"]`` at the episode's last step is
  the episode's fitness exactly as Kheperax — and the project's evaluation — computes it: the
  float32 rewards summed in XLA's blocked order (``KheperaxSim.sum_rewards`` sums any list of
  rewards that way). A plain float64 sum of the rewards differs from it by rounding only
  (at most 1.4e-8 over 250 steps on 200 of Kheperax's fixture policies: float32 sums).
- **Episode**: ``episode_steps`` steps (250, as Kheperax's MAP-Elites example; Kheperax's own
  default is 1000). The task has no terminal state: ``terminated`` is always False and
  ``truncated`` is True at the last step. At that step ``info["descriptor"]`` is the
  episode's final-position descriptor as the project computes it and its quality-diversity
  archive takes it: the position **before the last step** (Kheperax's descriptor), as
  fractions of the maze's size (in ``[0, 1]`` but for a robot that ended a little inside a
  wall, which Kheperax's own contact allows).
- **Contact** (``contact``): ``"sliding"`` (the project's default: a move into a wall slides
  along it) or ``"kheperax-exact"`` (Kheperax's own rule: the collision is tested at the pose
  before the move, so a robot that enters a wall stays there; use it for parity with
  Kheperax).
- **Seeding**: the task is deterministic (no noise, one start): ``reset(seed=s)`` seeds the
  environment's generator as Gymnasium asks, and every episode of the same actions is the
  same whatever the seed.
- ``render_mode="rgb_array"``: the maze, the path so far and the robot, as an RGB array.

``info`` at every step: ``steps``, ``pose`` (x, y in metres and heading in radians, in the
maze file's frame), ``kheperax_pose`` (x, y, angle in Kheperax's own frame, its float32
values), ``blocked`` (the step's move met a wall), ``first_contact_step``.
"""

from __future__ import annotations

from typing import Any, Optional

import numpy as np

try:
    from gymnasium import spaces
except ImportError as e:  # pragma: no cover
    raise ImportError("rf_homing.kheperax_envs needs gymnasium: pip install gymnasium") from e

from ._core import KheperaxSim, VecKheperaxSim
from ._sim_envs import SimEnv, SimVectorEnv

DEFAULT_MAZE = "kheperax-standard"
"""Kheperax's MAP-Elites example's maze."""

DEFAULT_CONTACT: str = KheperaxSim.DEFAULT_CONTACT
"""The project's default contact (``sliding``)."""

DEFAULT_EPISODE_STEPS: int = KheperaxSim.DEFAULT_EPISODE_STEPS
"""Kheperax's MAP-Elites example's episode length (250)."""

RENDER_FPS = 50
"""Frames a second for a video of an episode (Kheperax has no clock; a presentation choice:
a 250-step episode plays in 5 s)."""


class KheperaxEnv(SimEnv):
    """Kheperax's maze task as a Gymnasium environment (the module's doc says what it
    observes, does and earns). ``maze``: a bundled name (``kheperax-standard``,
    ``kheperax-pointmaze``, ``kheperax-snake``, ``kheperax-quad-*``), a maze file or a
    ``Maze``; ``contact``: ``"sliding"`` (default) or ``"kheperax-exact"``;
    ``episode_steps``: steps per episode (250)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": RENDER_FPS}

    def __init__(
        self,
        maze: Any = DEFAULT_MAZE,
        contact: str = DEFAULT_CONTACT,
        episode_steps: int = DEFAULT_EPISODE_STEPS,
        render_mode: Optional[str] = None,
        render_width: int = 400,
    ):
        super().__init__(maze, render_mode, render_width, lambda m: KheperaxSim(m, contact, int(episode_steps)))

    @staticmethod
    def _observation_space() -> spaces.Box:
        s = KheperaxSim
        low = [min(s.LASER_OUT_OF_RANGE, 0.0)] * 3 + [s.BUMPER_OFF] * 2
        high = [max(s.LASER_RANGE, s.LASER_OUT_OF_RANGE)] * 3 + [s.BUMPER_ON] * 2
        return spaces.Box(np.array(low, dtype=np.float32), np.array(high, dtype=np.float32), dtype=np.float32)

    @staticmethod
    def _action_space() -> spaces.Box:
        return spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)

    @staticmethod
    def _actions(action, shape: tuple[int, ...]) -> np.ndarray:
        a = np.asarray(action, dtype=np.float32)
        if a.size != int(np.prod(shape)):
            raise ValueError(f"Kheperax takes {shape} wheel commands (left, right), got an array of shape {a.shape}")
        return np.ascontiguousarray(a.reshape(shape))

    @property
    def episode_steps(self) -> int:
        """Steps per episode."""
        return self._sim.episode_steps

    @property
    def contact(self) -> str:
        """How the robot meets walls."""
        return self._sim.contact

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Starts an episode at the maze's start (deterministic: ``seed`` only seeds the
        environment's generator)."""
        super().reset(seed=seed)
        return self._started(self._sim.reset())


class KheperaxVectorEnv(SimVectorEnv):
    """``num_envs`` Kheperax robots stepped together in Rust, in parallel on every core with
    the GIL released, one call a step. Each robot is an episode of :class:`KheperaxEnv` (the
    same observation, action, reward, bit for bit); ended episodes restart on the next step
    (Gymnasium's ``NEXT_STEP`` autoreset: that step's action is ignored, its reward 0). On the
    step an episode ends, ``info["fitness"]`` [num_envs] and ``info["descriptor"]``
    [num_envs, 2] hold its fitness and descriptor (NaN for the others; ``info["_fitness"]``
    and ``info["_descriptor"]`` mark which). ``maze``: one for all or a list of
    ``num_envs``."""

    _single = KheperaxEnv

    def __init__(
        self,
        num_envs: int = 8,
        maze: Any = DEFAULT_MAZE,
        contact: str = DEFAULT_CONTACT,
        episode_steps: int = DEFAULT_EPISODE_STEPS,
    ):
        super().__init__(num_envs, maze, lambda mazes, n: VecKheperaxSim(mazes, n, contact, int(episode_steps)))

    def reset(self, *, seed=None, options: Optional[dict] = None):
        """Starts every robot's episode (deterministic: ``seed``, an int or one per robot,
        only seeds the environment's generator)."""
        self._check_seeds(seed)
        super().reset(seed=seed[0] if isinstance(seed, (list, tuple)) else seed)
        self._restart(list(range(self.num_envs)))
        return self._started()

    def _restart(self, robots: list[int]) -> None:
        self._sim.reset(robots, self._obs)

    def _ended(self, ended: np.ndarray, truncated: np.ndarray) -> dict[str, Any]:
        fitness = np.full(self.num_envs, np.nan)
        descriptor = np.full((self.num_envs, 2), np.nan)
        for k in ended:
            fitness[k] = self._sim.fitness(int(k))
            descriptor[k] = self._sim.descriptor(int(k))
        return {"fitness": fitness, "_fitness": truncated.copy(), "descriptor": descriptor, "_descriptor": truncated.copy()}
