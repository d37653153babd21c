"""Cell states and forces as numpy arrays, one row per cell (model reference, Cell state).

`State` is what `Simulation.state()` returns, and what `Simulation.from_state` starts from; it
can be built by hand from arrays, e.g. two cells in contact::

    State(time=0.0, clone=[0, 0], center=[[1.0, 2.0], [1.9, 2.0]], angle=[0.0, 0.0],
          separation=[0.0, 0.0], growth_progress=[0.0, 0.0])

Lengths are in node diameters (R = 0.5), times in the paper's time units.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from turnover._core import ConfigError

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]


@dataclass(kw_only=True, eq=False)
class State:
    """The cells present at one time (alive, and dead until removal).

    Arrays have one row per cell, n = len(state); `nodes` is [cell, P/N, xy].
    Optional when built by hand: `id` (default 0..n-1), `parent` (-1: none), `death_time`
    (NaN: alive), `alive` (True), `polarity` (NaN: drawn at random), and `nodes`, derived
    from the centre, angle and separation as x_P = c + (b/2) e, x_N = c - (b/2) e with
    e = (cos phi, sin phi) (docs/model.md, Cell state).
    `Simulation.from_state` uses centre, angle and separation; `nodes` is for reading.
    """

    time: float = 0.0
    """t, simulation time (negative during equilibration)."""
    id: IntArray | None = None
    """Stable cell ids (int64, n)."""
    clone: IntArray
    """Index into the config's clones (int64, n)."""
    parent: IntArray | None = None
    """Id of the mother cell, -1 if none (int64, n)."""
    center: FloatArray
    """c, cell centre (n, 2); y = 0 in 1D."""
    angle: FloatArray
    """phi, backbone angle w.r.t. the x axis (n,); 0 or pi in 1D."""
    separation: FloatArray
    """b, distance between the nodes P and N (n,)."""
    growth_progress: FloatArray
    """g, growth progress in [0, 1); rest length b_eq = 2 R g (n,)."""
    death_time: FloatArray | None = None
    """t_death (n,), NaN while alive."""
    alive: BoolArray | None = None
    """Alive (True) or dead (n, bool)."""
    polarity: FloatArray | None = None
    """theta, direction of self-propulsion w.r.t. the x axis (n,), radians in [-pi, pi)
    (docs/model.md, Motility); NaN (the default when built by hand) = a random polarity."""
    nodes: FloatArray | None = None
    """x_P, x_N: node positions (n, 2, 2) as [cell, P/N, xy]."""

    def __post_init__(self) -> None:
        try:
            self.time = float(self.time)
        except (TypeError, ValueError):
            raise ConfigError(f"State.time = {self.time!r}: must be a number") from None
        clone = _as_array("clone", self.clone, np.int64)
        if clone.ndim != 1:
            raise ConfigError(
                f"State.clone has shape {clone.shape}; expected (n,), one entry per cell"
            )
        n = clone.shape[0]
        self.clone = clone
        self.center = _checked("center", self.center, np.float64, (n, 2))
        self.angle = _checked("angle", self.angle, np.float64, (n,))
        self.separation = _checked("separation", self.separation, np.float64, (n,))
        self.growth_progress = _checked("growth_progress", self.growth_progress, np.float64, (n,))
        self.id = _checked("id", np.arange(n) if self.id is None else self.id, np.int64, (n,))
        self.parent = _checked(
            "parent", np.full(n, -1) if self.parent is None else self.parent, np.int64, (n,)
        )
        self.death_time = _checked(
            "death_time",
            np.full(n, np.nan) if self.death_time is None else self.death_time,
            np.float64,
            (n,),
        )
        self.alive = _checked(
            "alive", np.ones(n, bool) if self.alive is None else self.alive, np.bool_, (n,)
        )
        self.polarity = _checked(
            "polarity",
            np.full(n, np.nan) if self.polarity is None else self.polarity,
            np.float64,
            (n,),
        )
        if self.nodes is None:
            self.nodes = node_positions(self.center, self.angle, self.separation)
        else:
            self.nodes = _checked("nodes", self.nodes, np.float64, (n, 2, 2))

    def __len__(self) -> int:
        return int(self.clone.shape[0])

    def cells(self) -> dict[str, Any]:
        """The per-cell arrays that define the state (no `time`, no derived `nodes`)."""
        return {
            f.name: getattr(self, f.name)
            for f in dataclasses.fields(self)
            if f.name not in ("time", "nodes")
        }


@dataclass(kw_only=True, eq=False)
class Forces:
    """Forces of one state, without stepping (model reference, Contact force to Wall)."""

    node_forces: FloatArray
    """External force (contact + wall) on each node, (n, 2, 2) as [cell, P/N, xy]."""
    backbone_force: FloatArray
    """F_int, the backbone spring force f_s (n,); positive under compression."""

    def __post_init__(self) -> None:
        backbone = _as_array("backbone_force", self.backbone_force, np.float64)
        if backbone.ndim != 1:
            raise ConfigError(f"Forces.backbone_force has shape {backbone.shape}; expected (n,)")
        self.backbone_force = backbone
        n = backbone.shape[0]
        self.node_forces = _checked("node_forces", self.node_forces, np.float64, (n, 2, 2))

    def __len__(self) -> int:
        return int(self.backbone_force.shape[0])


def node_positions(center: FloatArray, angle: FloatArray, separation: FloatArray) -> FloatArray:
    """x_P = c + (b/2) e and x_N = c - (b/2) e, e = (cos phi, sin phi) (model reference, Cell
    state).

    Returns (n, 2, 2) as [cell, P/N, xy].
    """
    half = (
        0.5
        * np.asarray(separation, dtype=np.float64)[:, None]
        * np.stack([np.cos(angle), np.sin(angle)], axis=-1)
    )
    center = np.asarray(center, dtype=np.float64)
    return np.stack([center + half, center - half], axis=1)


def _as_array(name: str, value: Any, dtype: type[np.generic]) -> np.ndarray:
    owner = "Forces" if name in ("node_forces", "backbone_force") else "State"
    try:
        raw = np.asarray(value)
    except ValueError as e:  # ragged nested lists
        raise ConfigError(f"{owner}.{name} is not a rectangular array: {e}") from None
    if (
        dtype is np.int64
        and raw.dtype.kind == "f"
        and not np.all(np.isfinite(raw) & (raw == np.round(raw)))
    ):
        raise ConfigError(f"{owner}.{name} must hold integers, got {raw.dtype} values")
    if dtype is np.bool_ and raw.dtype.kind not in "bui":
        raise ConfigError(f"{owner}.{name} must hold booleans, got {raw.dtype} values")
    try:
        return np.asarray(raw, dtype=dtype, order="C")
    except (TypeError, ValueError) as e:
        raise ConfigError(f"{owner}.{name} cannot be read as {np.dtype(dtype)}: {e}") from None


def _checked(name: str, value: Any, dtype: type[np.generic], shape: tuple[int, ...]) -> np.ndarray:
    array = _as_array(name, value, dtype)
    if array.shape != shape:
        owner = "Forces" if name in ("node_forces", "backbone_force") else "State"
        expected = "(n,)" if len(shape) == 1 else "(" + ", ".join(["n", *map(str, shape[1:])]) + ")"
        raise ConfigError(
            f"{owner}.{name} has shape {array.shape}; expected {expected} = {shape}"
            f" for n = {shape[0]} cells"
        )
    return array
