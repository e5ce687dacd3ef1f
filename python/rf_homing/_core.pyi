"""Type stubs of ``rf_homing._core``, the Rust core (PyO3). Every call is the command line's
own code and gives its numbers for the same seed."""

from os import PathLike
from typing import Any, Callable, Optional, Sequence, Union

_Path = Union[str, PathLike]
_MazeRef = Union[str, PathLike, "Maze"]

__version__: str

class Maze:
    """A maze, checked by every rule of ``check-maze``, with the name its tables give it."""

    def __init__(self, reference: str) -> None:
        """A bundled name (``arena``, ``o-maze``, ``t-maze``, ``8-maze``, ``s-maze``) or a maze
        file; ``ValueError`` naming the problem otherwise."""
    @staticmethod
    def from_json(text: str, name: str = "maze") -> "Maze":
        """A maze from its file's JSON text, checked."""
    @property
    def stem(self) -> str:
        """The name its tables and results use (the file's stem, the bundled name)."""
    @property
    def name(self) -> str:
        """The maze's own name."""
    @property
    def description(self) -> str:
        """How its layout was made."""
    @property
    def time_limit_secs(self) -> float:
        """Its episode length, simulated seconds."""
    @property
    def size_m(self) -> tuple[float, float]:
        """The arena's (width, height), metres."""
    def to_dict(self) -> dict[str, Any]:
        """The maze file's fields."""
    def to_json(self) -> str:
        """The maze file's JSON text."""
    def save(self, path: _Path) -> None:
        """Writes the maze file (atomically)."""
    def shortest_way_m(self) -> float:
        """The shortest way round the walls from the start into the emitter's range, metres."""

def load_mazes(references: Sequence[str]) -> list[Maze]:
    """Bundled names, maze files or folders of them (every ``*.json``, natural order)."""

def check_mazes(paths: Sequence[_Path]) -> list[tuple[str, Optional[str]]]:
    """``check-maze``: one (path, error or None) per file."""

def bundled_mazes() -> list[str]:
    """The bundled mazes' names: the paper's five environments in its order, then Kheperax's
    six (``kheperax-standard``, ...)."""

def generate_mazes(
    count: int = 12,
    seed: int = 0,
    kind: str = "mixed",
    size_m: tuple[float, float] = (1.0, 1.0),
    time_limit_secs: float = 60.0,
    min_way_m: Optional[float] = None,
) -> list[Maze]:
    """``generate-mazes``: valid, solvable mazes, maze k depending only on the spec, the seed
    and k, named ``<kind>-<seed>-<k>``; ``kind`` ``partitions``, ``pillars``, ``rooms`` or
    ``mixed``."""

class Controller:
    """A controller (its network and provenance, as a controller file holds it); ``step`` drives
    its network one control step at a time, carrying a recurrent network's state."""

    def __init__(self, path: _Path) -> None:
        """Loads a controller file, checked as the workbench loads it."""
    @staticmethod
    def from_genome(
        reals: Sequence[float], bits: Sequence[bool], kind: str = "feedforward", run: int = 0, id: int = 0
    ) -> "Controller":
        """A controller from a genome in its kind's layout (``feedforward``: 182 reals;
        ``recurrent``: 407; ``ctrnn``: 422; 18 more for direct links), 15 bits, keyed (run, id)."""
    @property
    def kind(self) -> str:
        """``feedforward``, ``recurrent`` or ``ctrnn``."""
    @property
    def direct_links(self) -> bool:
        """Whether it has direct input → output links."""
    @property
    def hidden_neurons(self) -> int:
        """Switched-on hidden neurons (F2)."""
    @property
    def key(self) -> tuple[int, int]:
        """(run, id)."""
    @property
    def score(self) -> dict[str, Any]:
        """Its evolved score: ``f1``, ``hidden_neurons`` (and ``novelty``)."""
    @property
    def reals(self) -> list[float]:
        """Real genes."""
    @property
    def bits(self) -> list[bool]:
        """Hidden-neuron switches."""
    @property
    def source(self) -> str:
        """The file it came from (``python`` for one made from a genome)."""
    def to_dict(self) -> dict[str, Any]:
        """The controller file's fields."""
    def save(self, path: _Path) -> None:
        """Writes its controller file."""
    def step(self, inputs: Sequence[float]) -> tuple[float, float]:
        """9 inputs in [0, 1] (8 IR, the receiver) → (left, right) outputs in [0, 1]; wheel speed
        = (2·o − 1) × 10 rad/s."""
    def reset(self) -> None:
        """Clears the recurrent state."""
    def run_episode(self, maze: Maze, seed: int = 0, noise: bool = True, record: bool = False) -> dict[str, Any]:
        """One whole episode as evolution's evaluation drives it: ``f1``, ``reached_at_secs``,
        ``collisions``, ``steps_in_contact``, ``duration_secs``; with ``record``, ``inputs`` and
        ``outputs`` of every step."""
    def export(self, to: str, out: _Path, name: Optional[str] = None) -> list[str]:
        """``rf-homing export``: ``to="c"`` (a .c and a .h) or ``"onnx"``, into ``out``."""

def load_controller_file(path: _Path) -> Controller:
    """Loads a controller file."""

def evaluate(
    controllers: Union[_Path, Controller, Sequence[Union[_Path, Controller]]],
    mazes: Optional[Union[_MazeRef, Sequence[_MazeRef]]] = None,
    trials: Optional[int] = None,
    seed: Optional[int] = None,
    time_limit_secs: Optional[float] = None,
    threads: int = 0,
) -> list[dict[str, Any]]:
    """``rf-homing evaluate``: every trial as a flat record (``controller_run``,
    ``controller_id``, ``evolved_f1``, ``evolved_hidden_neurons``, ``maze``, ``trial``,
    ``success``, ``time_secs``, ``extended_time_secs``, ``episode_fitness``, ``collisions``), which
    ``pandas.DataFrame`` takes as they are."""

class Results:
    """A results folder read back."""

    @property
    def summary(self) -> dict[str, Any]:
        """``summary.json``."""
    @property
    def history(self) -> list[dict[str, Any]]:
        """``history.csv``, one record per run and generation."""
    @property
    def controllers(self) -> list[Controller]:
        """Every run's final front."""
    @property
    def archives(self) -> dict[int, "Archive"]:
        """A quality-diversity experiment's final archive of each run (``archive/run<R>.json``)."""
    @property
    def problems(self) -> list[str]:
        """What did not load, naming each file."""

def load_results(dir: _Path) -> Results:
    """Reads a results folder as the workbench does. A quality-diversity experiment's
    ``history`` rows carry ``history.csv``'s archive columns (``coverage_pct``, ``qd_score``,
    ``max_fitness``, ``moqd_score``, ``global_hypervolume``; None where empty)."""

class Archive:
    """A quality-diversity run's archive file read back."""

    run: int
    """The run."""
    run_seed: int
    """Its seed."""
    generation: int
    """The generation it is the archive of."""
    network: str
    """The network kind of its genomes (``kheperax-mlp``, ``feedforward``, ...)."""
    grid_bins: Optional[list[int]]
    """Bins per dimension of its grid (None for a CVT)."""
    metrics: dict[str, Any]
    """``coverage_pct``, ``qd_score``, ``max_fitness``, ``cells``, ``filled_cells``, ``qd_offset``
    (MOME: ``moqd_score``, ``global_hypervolume``)."""
    elites: list[dict[str, Any]]
    """One flat record per elite: ``cell``, ``descriptor``, ``controller_run``, ``controller_id``,
    ``score_f1``, ``score_hidden_neurons``, ``genome_reals``, ``genome_bits``."""
    controllers: list[Controller]
    """Each elite as a Controller, in ``elites``' order."""
    path: str
    """The file it was read from."""
    def __len__(self) -> int: ...

def load_archive(path: _Path) -> Archive:
    """Reads an archive file (``archive/run<R>.json``): ``OSError`` if it cannot be read,
    ``ValueError`` if it is not an archive."""

def run_experiment(
    config: Optional[_Path] = None,
    out: Optional[_Path] = None,
    *,
    runs: Optional[int] = None,
    generations: Optional[int] = None,
    population: Optional[int] = None,
    seed: Optional[int] = None,
    algorithm: Optional[str] = None,
    threads: Optional[int] = None,
    force: bool = False,
    progress: Optional[Callable[[dict[str, Any]], Optional[bool]]] = None,
) -> dict[str, Any]:
    """``rf-homing --headless``: runs the experiment, gives its summary; ``progress`` gets one dict
    per event and stops the experiment by returning False."""

class HomingSim:
    """One robot's episode, stepped from Python (the backend of ``RfHoming-v0``)."""

    def __init__(self, maze: Maze, noise: bool = True, time_limit_secs: Optional[float] = None) -> None: ...
    def reset(self, seed: int) -> list[float]:
        """A fresh episode with noise from ``seed``; its first observation."""
    def step(self, left: float, right: float) -> tuple[list[float], float, bool]:
        """Wheel commands as fractions of the motor limit → (observation, reward, truncated);
        a NaN command raises ValueError."""
    def info(self) -> dict[str, Any]:
        """``f1``, ``time_secs``, ``steps``, ``reached_at_secs``, ``collisions``, ``pose``,
        ``ir_raw``, ``rf_signal``."""
    @property
    def total_steps(self) -> int:
        """Control steps in the episode."""
    @property
    def control_step_secs(self) -> float:
        """The control period, seconds."""
    def frame(self, width: int = 400) -> tuple[int, int, bytes]:
        """(height, width, RGB bytes) of the episode drawn."""

class VecHomingSim:
    """Many robots stepped in Rust in one call, the GIL released (buffers of float64)."""

    def __init__(self, mazes: Sequence[Maze], n: int, noise: bool = True, time_limit_secs: Optional[float] = None) -> None: ...
    @property
    def num_envs(self) -> int:
        """The number of robots."""
    def reset(self, indices: Sequence[int], seeds: Sequence[int], observations: Any) -> None:
        """Restarts those robots; writes their observations into ``observations`` [n, 9]."""
    def step(self, actions: Any, observations: Any, rewards: Any, truncated: Any) -> None:
        """``actions`` [n, 2] in; ``observations`` [n, 9], ``rewards`` [n], ``truncated`` [n] out."""
    def f1(self, k: int) -> float:
        """Robot k's F1 so far."""
    def run_constant(self, steps: int, left: float, right: float) -> int:
        """Steps every robot with fixed commands, in Rust alone; the steps made."""

class KheperaxSim:
    """One Kheperax robot's episode, stepped from Python (the backend of ``Kheperax-v0``)."""

    LASER_RANGE: float
    """A laser's reach from the robot's centre, maze units (float32 0.2)."""
    LASER_OUT_OF_RANGE: float
    """What a laser reads with nothing within reach (-1)."""
    BUMPER_ON: float
    """A bumper touching a wall (1)."""
    BUMPER_OFF: float
    """A bumper touching none (-1)."""
    ROBOT_RADIUS: float
    """The robot's radius, maze units."""
    MAX_WHEEL_STEP: float
    """The farthest a wheel moves in a step (an action of ±1)."""
    DEFAULT_EPISODE_STEPS: int
    """Kheperax's MAP-Elites example's episode length (250)."""
    OBSERVATION_SIZE: int
    """Three lasers, two bumpers."""
    DEFAULT_CONTACT: str
    """The project's default contact (``sliding``)."""
    CONTACTS: list[str]
    """Every contact's name (``sliding``, ``kheperax-exact``)."""

    def __init__(self, maze: Maze, contact: Optional[str] = None, episode_steps: Optional[int] = None) -> None:
        """``contact``: ``"sliding"`` (None: the default) or ``"kheperax-exact"``;
        ``episode_steps``: 1 to 100000 (None: 250). ``ValueError`` naming a bad one."""
    def reset(self) -> list[float]:
        """The episode again from the maze's start; its first observation."""
    def step(self, left: float, right: float) -> tuple[list[float], float, bool]:
        """Wheel commands (float32, clipped to [-1, 1]; NaN refused) → (observation, reward,
        truncated); ``RuntimeError`` after the last step."""
    def info(self) -> dict[str, Any]:
        """``steps``, ``pose``, ``kheperax_pose``, ``blocked``, ``first_contact_step``; at the end
        ``fitness`` and ``descriptor``."""
    @property
    def episode_steps(self) -> int:
        """Steps in the episode."""
    @property
    def contact(self) -> str:
        """How the robot meets walls."""
    @property
    def out_of_range(self) -> float:
        """What a laser reads beyond its reach in this world."""
    def frame(self, width: int = 400) -> tuple[int, int, bytes]:
        """(height, width, RGB bytes) of the episode drawn."""
    @staticmethod
    def sum_rewards(rewards: Sequence[float]) -> float:
        """An episode's fitness from its (float32) rewards, summed in Kheperax's order."""

class VecKheperaxSim:
    """Many Kheperax robots stepped in Rust in one call, the GIL released (float32 observations
    and actions, float64 rewards and flags)."""

    def __init__(self, mazes: Sequence[Maze], n: int, contact: Optional[str] = None, episode_steps: Optional[int] = None) -> None: ...
    @property
    def num_envs(self) -> int:
        """The number of robots."""
    def reset(self, indices: Sequence[int], observations: Any) -> None:
        """Restarts those robots; writes their observations into ``observations`` [n, 5]."""
    def step(self, actions: Any, observations: Any, rewards: Any, truncated: Any) -> None:
        """``actions`` [n, 2] in; ``observations`` [n, 5], ``rewards`` [n], ``truncated`` [n] out."""
    def fitness(self, k: int) -> Optional[float]:
        """Robot k's fitness once its episode has ended."""
    def descriptor(self, k: int) -> Optional[tuple[float, float]]:
        """Robot k's descriptor once its episode has ended."""
    def run_constant(self, steps: int, left: float, right: float) -> int:
        """Steps every robot with fixed commands, in Rust alone; the steps made."""

class KheperaxPolicy:
    """Kheperax's policy (an MLP of 5 inputs, 8 ReLU hidden neurons, 2 tanh outputs) computed in
    float32 as Kheperax computes it."""

    NUM_PARAMS: int
    """Parameters a policy takes (66)."""

    def __init__(self, params: Sequence[float], hidden_on: Sequence[bool] = ()) -> None:
        """66 parameters in ``ravel_pytree`` order (a Kheperax controller's ``reals``); hidden
        neurons switched off where ``hidden_on`` is False (empty: all on)."""
    def act(self, observation: Sequence[float]) -> tuple[float, float]:
        """5 inputs (3 lasers, 2 bumpers) → (left, right) actions in [-1, 1]."""
    @property
    def active_hidden(self) -> int:
        """Hidden neurons switched on."""

class Candidate:
    """A genome to evaluate, and the seed its evaluation gets."""

    reals: list[float]
    bits: list[bool]
    seed: int

class AskTell:
    """Ask/tell over the project's optimisers (PDE, NSGA-II, MAP-Elites, MOME)."""

    def __init__(
        self,
        num_reals: int,
        senses: Sequence[str],
        bounds: tuple[float, float] = (0.0, 1.0),
        num_bits: int = 0,
        algorithm: str = "pde",
        params: Optional[dict[str, Any]] = None,
        seed: int = 0,
        reference_point: Optional[Sequence[float]] = None,
        descriptor_dims: int = 0,
    ) -> None:
        """``senses``: ``"min"``/``"max"`` per objective; ``algorithm``: ``"pde"``,
        ``"nsga2"``, ``"map-elites"`` or ``"mome"``; ``params``: the TOML's ``[pde]``,
        ``[nsga2]``, ``[map_elites]`` or ``[mome]`` table; ``descriptor_dims``: the size of the
        descriptor each tell gives (quality-diversity: required, values in [0, 1])."""
    def ask(self) -> list[Candidate]:
        """The genomes to evaluate next."""
    def tell(self, objectives: Sequence[Sequence[float]], descriptors: Optional[Sequence[Sequence[float]]] = None) -> None:
        """Their objectives, in the ask's order."""
    @property
    def generation(self) -> Optional[int]:
        """Generations completed (0: the initial population)."""
    @property
    def evaluations(self) -> int:
        """Evaluations counted."""
    def population(self) -> list[dict[str, Any]]:
        """The population: ``id``, ``reals``, ``bits``, ``objectives``, ``born``."""
    def front(self) -> list[dict[str, Any]]:
        """The last generation's non-dominated members."""
    def archive(self) -> Optional[dict[str, Any]]:
        """A quality-diversity archive: ``metrics`` (``coverage_pct``, ``qd_score``,
        ``max_fitness``; MOME: ``moqd_score``, ``global_hypervolume``), each elite's ``cells``
        and ``descriptors`` in ``population()``'s order, ``grid_bins``; ``None`` otherwise."""
    @property
    def hypervolume(self) -> float:
        """The front's hypervolume (two objectives)."""

class HomingProblem:
    """The task of an experiment (the homing task or Kheperax's), for optimisers written in
    Python."""

    def __init__(self, config: Optional[_Path] = None, threads: int = 0) -> None: ...
    @property
    def num_reals(self) -> int:
        """Real genes of a genome."""
    @property
    def num_bits(self) -> int:
        """Bits of a genome."""
    @property
    def bounds(self) -> tuple[float, float]:
        """The real genes' bounds."""
    @property
    def kind(self) -> str:
        """The network kind."""
    @property
    def mazes(self) -> list[str]:
        """The evolution mazes."""
    @property
    def task(self) -> str:
        """``homing`` or ``kheperax``, as the config's ``[task] kind``."""
    @property
    def descriptor_dims(self) -> int:
        """The size of each genome's ``descriptor``."""
    def evaluate_genomes(
        self,
        reals: Sequence[Sequence[float]],
        bits: Sequence[Sequence[bool]],
        seed: int = 0,
        seeds: Optional[Sequence[int]] = None,
    ) -> list[dict[str, Any]]:
        """Scores genomes in parallel, the GIL released, as evolution does: ``{"f1",
        "hidden_neurons", "descriptor"}`` each (Kheperax's task: its fitness, and the final
        position as the QD archive takes it)."""
    def controller(self, reals: Sequence[float], bits: Sequence[bool], run: int = 0, id: int = 0) -> Controller:
        """A genome as a Controller."""
