"""rf-homing from Python: the workbench's Rust core — mazes, controllers, evaluation,
results and quality-diversity archives, experiments — Gymnasium environments of its two
tasks (``RfHoming-v0``, ``Kheperax-v0``), Kheperax's policy, ask/tell over the project's
optimisers, and controllers exported to C and ONNX.

Every function calls the same Rust code as the ``rf-homing`` command line and gives the
same numbers for the same seed.
"""

from ._core import (
    Archive,
    AskTell,
    Candidate,
    Controller,
    HomingProblem,
    HomingSim,
    KheperaxPolicy,
    KheperaxSim,
    Maze,
    Results,
    VecHomingSim,
    VecKheperaxSim,
    __version__,
    bundled_mazes,
    check_mazes,
    evaluate,
    generate_mazes,
    load_archive,
    load_controller_file,
    load_mazes,
    load_results,
    run_experiment,
)
from . import genome

__all__ = [
    "Archive",
    "AskTell",
    "Candidate",
    "Controller",
    "HomingProblem",
    "HomingSim",
    "KheperaxPolicy",
    "KheperaxSim",
    "Maze",
    "Results",
    "VecHomingSim",
    "VecKheperaxSim",
    "__version__",
    "bundled_mazes",
    "check_mazes",
    "evaluate",
    "generate_mazes",
    "genome",
    "load_archive",
    "load_controller",
    "load_mazes",
    "load_results",
    "run_experiment",
]


def load_controller(path) -> Controller:
    """Loads a controller file (``controllers/run<R>-id<ID>.json``), checked as the workbench
    loads it; the same as ``Controller(path)``."""
    return load_controller_file(path)


try:  # The Gymnasium environments, when Gymnasium is installed.
    from .envs import register_envs as _register_envs

    _register_envs()
except ImportError:  # pragma: no cover - gymnasium is optional
    pass
