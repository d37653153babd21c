"""What the paper measures of one state, as sums over cells (`Simulation.observe()`).

An `Observation` holds sums, never ratios: `turnover.io.observables` forms the observables of
a run (fitness, densities, pressures, stresses) from a sequence of them. Units: length = node
diameter (R = 0.5), time = the paper's time unit (k_death = 0.01), force = the unit fixed by
the Hertz prefactor K = 100 (docs/model.md, Units). n_clones is the number of clones of the
config, n_a the number of annuli (``observe.annulus_count``, disk only).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]


@dataclass(frozen=True, kw_only=True, eq=False)
class AnnulusSums:
    """Sums per equal-area annulus k of the disk: cell i enters annulus k with its area
    fraction ``w_ik = |cell_i & annulus_k| / |cell_i|`` (docs/output.md, observables.nc)."""

    edges: FloatArray
    """r_k = R_c sqrt(k / n_a), k = 0..n_a, shape (n_a + 1,), in node diameters; the
    outermost annulus extends past r_{n_a} = R_c."""
    alive: FloatArray
    """Area-weighted alive cells, shape (n_a, n_clones), dimensionless."""
    dead: FloatArray
    """Area-weighted dead cells not yet removed, shape (n_a, n_clones), dimensionless."""
    virial: FloatArray
    """Area-weighted cell virial shares (half of r.F of each contact plus b f_s), shape
    (n_a,), in force units x node diameters."""
    backbone_force_alive: FloatArray
    """Area-weighted sum of F_int over the alive cells, shape (n_a,), in force units."""
    nematic: FloatArray
    """Sum of w phi, phi = 2 (r_hat . e)^2 - 1 (+1 radial, -1 tangential), shape (n_a,),
    dimensionless."""
    weight: FloatArray
    """Sum of the area weights w over all cells, shape (n_a,), dimensionless."""


@dataclass(frozen=True, kw_only=True, eq=False)
class Observation:
    """The sums the paper's observables are formed from, of the state at one time.

    Counts and sums per clone have shape (n_clones,), in the order of the config's clones.
    `Simulation.observe()` returns one; `turnover.io.observables.observations_to_dataset`
    turns a sequence of them into the Dataset of observables.nc (docs/output.md).
    """

    time: float
    """t, the simulation time (negative during equilibration), in time units."""
    step: int
    """Steps taken since the start (the fill); in a run directory, the run's step."""
    alive: IntArray
    """Alive cells of each clone, shape (n_clones,), int64."""
    dead: IntArray
    """Dead cells of each clone not yet removed, shape (n_clones,), int64."""
    interacting: IntArray
    """Alive cells plus dead cells with S >= effective_removal_threshold, shape
    (n_clones,), int64."""
    backbone_force_alive: FloatArray
    """Sum of the backbone force F_int (positive under compression) over the alive cells of
    each clone, shape (n_clones,), in force units."""
    backbone_force_dead: FloatArray
    """Sum of F_int over the dead cells of each clone, shape (n_clones,), in force units."""
    virial_contact: FloatArray
    """Sum over contacting node pairs (each once) of r (x) F, F the force on a from b and
    r = x_a - x_b, shape (2, 2), in force units x node diameters."""
    virial_backbone: FloatArray
    """Sum over cells of b f_s e (x) e, shape (2, 2), in force units x node diameters."""
    virial_wall: FloatArray
    """Sum over nodes of x (x) F_wall, shape (2, 2), in force units x node diameters; zero
    outside the disk."""
    wall_force: float
    """Sum over nodes of the wall force's magnitude ``|F_wall|``, in force units; zero
    outside the disk."""
    contacts: IntArray
    """Contacting node pairs (each once) between alive cells, by clone: entry [k, l] counts
    the pairs of a clone-k node and a clone-l node; shape (n_clones, n_clones), int64,
    symmetric."""
    speed: FloatArray
    """Sum over the alive cells of each clone of the centre speed ``|dc/dt|``, shape
    (n_clones,), in node diameters per time unit."""
    polarity: FloatArray
    """Sum over the alive cells of each clone of the polarity unit vector (cos theta,
    sin theta), shape (n_clones, 2), dimensionless."""
    annuli: AnnulusSums | None = None
    """The sums per equal-area annulus in the disk; None in the periodic geometries."""

    @classmethod
    def _from_engine(cls, data: dict[str, Any]) -> Observation:
        """The observation from the dict of `turnover._core.Engine.observe`, whose keys are
        the field names (the annulus sums prefixed ``annulus_``): the one place that reads
        it."""
        values = {f.name: data[f.name] for f in dataclasses.fields(cls) if f.name in data}
        if "annulus_edges" in data:
            values["annuli"] = AnnulusSums(
                **{f.name: data[f"annulus_{f.name}"] for f in dataclasses.fields(AnnulusSums)}
            )
        values.update(
            time=float(data["time"]), step=int(data["step"]), wall_force=float(data["wall_force"])
        )
        return cls(**values)


__all__ = ["AnnulusSums", "Observation"]
