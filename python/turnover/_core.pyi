"""Type stub of the compiled engine binding `turnover._core` (crates/turnover-py).

The binding is thin: configuration parsing, validation and defaults, the physics and the
checkpoint format live in the Rust crate `turnover-core`. Python code should use the public
wrappers in `turnover` (Config, Simulation, State) rather than this module directly.
"""

from typing import Any

import numpy as np
import numpy.typing as npt

__version__: str
#: The git commit the extension was built from ("-dirty" if the tree differed; "unknown").
build_commit: str

class ConfigError(ValueError):
    """A configuration value is missing, unknown, of the wrong type or out of range."""

class CheckpointError(ValueError):
    """A checkpoint is truncated, corrupted, of another schema version or not a checkpoint."""

class SimulationError(RuntimeError):
    """The simulation cannot continue (NaN, blow-up, ...); the message names step and cell."""

def default_config() -> dict[str, Any]:
    """Every default value, as a nested dict (no clones: they have no default)."""

def resolve_config(data: dict[str, Any]) -> dict[str, Any]:
    """Validate a nested config dict, fill defaults, return the resolved dict.

    Raises ConfigError naming the field, the value and what is allowed."""

def parse_config_toml(text: str, source: str) -> dict[str, Any]:
    """Parse TOML text (source: a path or label used in error messages) and resolve it."""

def config_to_toml(data: dict[str, Any]) -> str:
    """The resolved config as TOML text (inf and -inf written as TOML inf)."""

def degradation_scale(e: float, g: float) -> float:
    """S(E, g_deg), docs/model.md, Degradation (the paper's Eq. (3) corrected); E may be
    +-inf."""

def degradation_rate(
    e: float, degradation_time: float | None = None, threshold: float | None = None
) -> float:
    """k_deg(E), docs/model.md, Degradation (the paper's Eq. (4) corrected); +inf for
    E = +inf. Omitted parameters take the engine's defaults (``model.degradation_time``,
    ``model.effective_removal_threshold``)."""

def growth_regulation(
    force: float, stall_force: float | None = None, steepness: float | None = None
) -> float:
    """G(F) = 1/2 (1 - erf(lambda (F/F_stall - 1))), paper Eq. (2), docs/model.md, Growth.
    Omitted parameters take the engine's defaults (``model.stall_force``,
    ``model.growth_steepness``)."""

def node_weight(g: float, weight_at_birth: float | None = None) -> float:
    """w(g) = w0 + (1 - w0) g, docs/model.md, Contact force; omitted w0 takes
    ``model.node_weight_at_birth``."""

class Domain:
    """The domain of a config, as the engine sees it (docs/model.md, Parameters)."""

    def __init__(self, config: dict[str, Any]) -> None:
        """From a config dict (validated like `resolve_config`)."""
    @property
    def kind(self) -> str:
        """ "periodic-1d", "periodic-2d" or "disk"."""
    @property
    def dimension(self) -> int:
        """D: 1 for the ring, 2 for the box and the disk."""
    @property
    def measure(self) -> float:
        """A: the ring's length L, the box's area Lx Ly, or the disk's area pi R_c^2."""
    @property
    def periods(self) -> tuple[float, float]:
        """Period of each axis (0.0 = not periodic)."""
    @property
    def periodic(self) -> tuple[bool, bool]:
        """Whether each axis is periodic."""
    @property
    def wall_radius(self) -> float | None:
        """R_c of the disk's wall; None for the periodic kinds."""
    def wrap(self, positions: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """Positions (n, 2) mapped into the primary box as the engine wraps them (identity
        in the disk)."""

class Engine:
    """One simulation: the Rust `Simulation` behind a Python handle."""

    def __init__(self, config: dict[str, Any], seed: int) -> None:
        """Random fill at t = -equilibration_time (docs/model.md, Initialisation; the
        protocol is chosen by the config)."""

    @staticmethod
    def from_state(
        config: dict[str, Any], seed: int, time: float, cells: dict[str, npt.NDArray[Any]]
    ) -> Engine:
        """Start from given cells. Keys: id (int64), clone (int64), center (n,2), angle (n,),
        separation (n,), growth_progress (n,), alive (bool), death_time (n,; NaN if alive),
        parent (int64; -1 none). Raises ConfigError for inconsistent arrays."""

    @staticmethod
    def from_checkpoint(data: bytes) -> Engine:
        """Restore a checkpoint written by `checkpoint()`. Raises CheckpointError."""

    def checkpoint(self) -> bytes:
        """Versioned, digested, data-only snapshot of everything the trajectory depends on."""

    def advance(self, steps: int) -> None:
        """Take `steps` time steps (GIL released). Raises SimulationError on blow-up."""

    def set_threads(self, threads: int) -> None:
        """Change the worker-thread count (0 = all cores); results do not depend on it."""

    def steps_until(self, time: float) -> int:
        """Number of steps from the current time to reach `time` (0 if already there)."""

    @property
    def time(self) -> float: ...
    @property
    def step(self) -> int: ...
    @property
    def seed(self) -> int: ...
    @property
    def cell_count(self) -> int: ...
    @property
    def dt(self) -> float: ...
    @property
    def neighbor_builds(self) -> int:
        """Neighbour-list builds so far (a performance diagnostic)."""
    def config(self) -> dict[str, Any]:
        """The resolved config of this simulation."""

    def state(self) -> dict[str, Any]:
        """Keys: time (float), id, clone, parent (int64, n), center (n,2), angle, separation,
        growth_progress, death_time (n,), alive (bool n), nodes (n,2,2): [cell, P/N, xy]."""

    def degradation_scales(self) -> np.ndarray:
        """S of every cell at the current time (1 while alive), in the order of `state()`."""

    def forces(self) -> dict[str, np.ndarray]:
        """Forces of the current state without stepping: node_forces (n,2,2) external
        (contact + wall) force per node, backbone_force (n,) F_int (positive = compressed)."""

    def observe(self) -> dict[str, Any]:
        """The sums of `turnover.Observation` for the current state, as a dict keyed by its
        field names (time, step, alive, dead, interacting, backbone_force_alive,
        backbone_force_dead, virial_contact, virial_backbone, virial_wall, wall_force,
        contacts, speed, polarity); in the disk also ``annulus_<field>`` for each field of
        `turnover.observation.AnnulusSums`. Shapes and units are documented on
        `turnover.Observation`; `Simulation.observe` does the conversion."""
