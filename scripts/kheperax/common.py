"""Shared helpers for the Kheperax reference scripts (Python only, run with the
Kheperax venv: /var/tmp/kheperax-venv/bin/python, see docs/kheperax.md).

Nothing here re-implements Kheperax: every number comes from `kheperax==0.2.0` itself.
"""

from __future__ import annotations

import os

# JAX on the CPU, float32 (Kheperax's own setting: x64 stays disabled).
os.environ.setdefault("JAX_PLATFORMS", "cpu")
os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "3")

import warnings  # noqa: E402

warnings.filterwarnings("ignore")

import jax  # noqa: E402
import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402
from jax.flatten_util import ravel_pytree  # noqa: E402

from kheperax.tasks.config import KheperaxConfig  # noqa: E402
from kheperax.tasks.main import KheperaxTask  # noqa: E402
from kheperax.tasks.quad import make_quad_config  # noqa: E402

# The names used here. The three base maps are the keys of
# kheperax.envs.maze_maps.KHEPERAX_MAZES; the quad variants are built with
# kheperax.tasks.quad.make_quad_config, and Kheperax's own example
# (examples/final_distance/final_distance_me_training.py) names them "quad_<base>".
MAZE_NAMES = [
    "standard",
    "pointmaze",
    "snake",
    "quad_standard",
    "quad_pointmaze",
    "quad_snake",
]


def make_config(
    maze_name: str,
    episode_length: int = 250,
    lasers_minus_one: bool = True,
    hidden: tuple = (8,),
) -> KheperaxConfig:
    """The configuration the Kheperax MAP-Elites example uses
    (examples/main/me_training.ipynb cells 4 and 6), for any of MAZE_NAMES.

    lasers_minus_one=True is what every Kheperax example sets
    (`robot.replace(lasers_return_minus_one_if_out_of_range=True)`);
    the library default (Robot.create_default_robot) is False.
    """
    if maze_name.startswith("quad_"):
        cfg = make_quad_config(
            KheperaxConfig.get_default_for_map(maze_name[len("quad_") :])
        )
    else:
        cfg = KheperaxConfig.get_default_for_map(maze_name)
    cfg.episode_length = episode_length
    cfg.mlp_policy_hidden_layer_sizes = tuple(hidden)
    cfg.robot = cfg.robot.replace(
        lasers_return_minus_one_if_out_of_range=lasers_minus_one
    )
    return cfg


def make_task(cfg: KheperaxConfig, key=None):
    """(env, policy_network, scoring_fn) exactly as the example builds them."""
    if key is None:
        key = jax.random.PRNGKey(0)  # unused by create_default_task
    return KheperaxTask.create_default_task(cfg, random_key=key)


def score_flat_policies(genes, maze_name: str = "standard", batch: int = 2048):
    """Kheperax's own scoring of policies given as flat parameter vectors (ravel_pytree
    order, a Kheperax controller's `reals`), 250 steps, in batches of `batch` (the last one
    padded with zero policies): (descriptors, fitnesses) as float32 arrays."""
    cfg = make_config(maze_name, episode_length=250, lasers_minus_one=True)
    env, policy_network, scoring_fn = make_task(cfg, jax.random.PRNGKey(0))
    one = policy_network.init(jax.random.PRNGKey(0), jnp.zeros((env.observation_size,)))
    _, unravel = ravel_pytree(one)
    score = jax.jit(scoring_fn)
    genes = np.asarray(genes, np.float32)
    descriptors, fitnesses = [], []
    for i in range(0, len(genes), batch):
        chunk = genes[i : i + batch]
        n = len(chunk)
        padded = np.concatenate([chunk, np.zeros((batch - n, genes.shape[1]), np.float32)])
        f, d, _, _ = score(jax.vmap(unravel)(jnp.asarray(padded)), jax.random.PRNGKey(1))
        descriptors.append(np.asarray(d)[:n])
        fitnesses.append(np.asarray(f)[:n])
    return np.concatenate(descriptors), np.concatenate(fitnesses)


def walls_as_lists(maze):
    """All walls in Kheperax's order (Maze.walls = inside_walls ++ border_walls),
    as float32 values: [[x1, y1, x2, y2], ...]."""
    w = maze.walls
    arr = np.stack(
        [np.asarray(w.p1.x), np.asarray(w.p1.y), np.asarray(w.p2.x), np.asarray(w.p2.y)],
        axis=-1,
    ).astype(np.float32)
    return arr


def f32_str(x) -> str:
    """Shortest decimal string that round-trips to the same float32, both when parsed
    directly as f32 and when parsed as f64 and then rounded to f32 (checked; falls
    back to the exact f64 repr of the float32 value, 17 digits, when no short form
    passes both checks). Always contains a '.' or an 'e', so JSON readers see a float."""
    v = np.float32(x)
    if not np.isfinite(v):
        raise ValueError(f"non-finite value {v!r} cannot be written to JSON")
    cands = [
        np.format_float_positional(v, unique=True, trim="0"),
        np.format_float_scientific(v, unique=True, trim="0"),
    ]
    cands.sort(key=len)
    for s in cands:
        if np.float32(np.float64(s)) == v and np.float32(s) == v:
            return s
    return repr(float(v))


class F32:
    """Marker so the JSON writer below formats with f32_str."""

    __slots__ = ("v",)

    def __init__(self, v):
        self.v = v


def to_json(obj, indent: int = 0, level: int = 0) -> str:
    """Compact deterministic JSON writer: floats as f32_str, ints as ints, lists of
    scalars on one line, dict keys in insertion order."""
    pad = " " * (indent * (level + 1)) if indent else ""
    end = " " * (indent * level) if indent else ""
    nl = "\n" if indent else ""
    if isinstance(obj, dict):
        if not obj:
            return "{}"
        items = [
            f"{pad}{_json_str(k)}: {to_json(v, indent, level + 1)}" for k, v in obj.items()
        ]
        return "{" + nl + ("," + nl).join(items) + nl + end + "}"
    if isinstance(obj, (list, tuple, np.ndarray)):
        seq = list(obj)
        if all(not isinstance(v, (dict, list, tuple, np.ndarray)) for v in seq):
            return "[" + ",".join(to_json(v) for v in seq) + "]"
        items = [f"{pad}{to_json(v, indent, level + 1)}" for v in seq]
        return "[" + nl + ("," + nl).join(items) + nl + end + "]"
    if isinstance(obj, F32):
        return f32_str(obj.v)
    if isinstance(obj, (bool, np.bool_)):
        return "true" if obj else "false"
    if isinstance(obj, (int, np.integer)):
        return str(int(obj))
    if isinstance(obj, (float, np.floating)):
        return f32_str(obj)
    if obj is None:
        return "null"
    if isinstance(obj, str):
        return _json_str(obj)
    raise TypeError(type(obj))


def _json_str(s: str) -> str:
    import json

    return json.dumps(s, ensure_ascii=True)
