"""Competition against a swept cell parameter: a clone's death rate, its motility (issue 16).

A study that sweeps a cell parameter (docs/sweeps.md: an axis ``clones.<name>.<key>`` such as
``clones.H.death_rate`` or ``clones.H.self_propulsion``, or a motility parameter of every clone,
``model.self_propulsion`` or ``model.rotational_diffusion``) has one state point per value, the
value in the point's coordinate of that name (``turnover.load_study``). Each run is averaged
over the late half of the competition, t_f / 2 <= t <= t_f (`late_start`), then the runs of a
state point over their realisations (`time_average`: mean and standard error).

* `is_cell_parameter`, `parameter_axes`, `motility_axes`: which sweep axes these are.
* `mixing_table`: contact mixing and interface length per cell of the competing clones
  (`competing_mixing`) per state point.
* `sweep_fitness_table`: the fitness N_H / N^t over the competing clones per state point.

All functions are pure functions of saved data.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from turnover.analysis.competition import competing_mixing, competing_share
from turnover.analysis.ensemble import time_average

__all__ = [
    "MOTILITY_PARAMETERS",
    "is_cell_parameter",
    "late_start",
    "mixing_table",
    "motility_axes",
    "parameter_axes",
    "sweep_fitness_table",
]

#: The motility parameters of a clone (docs/model.md, Motility): f_a and D_r.
MOTILITY_PARAMETERS = ("self_propulsion", "rotational_diffusion")


def is_cell_parameter(axis: str) -> bool:
    """Whether a sweep axis is a cell parameter that the sweep figures draw against: a clone's
    own parameter (``clones.<name>.<key>``) or a motility parameter of ``[model]``
    (``model.self_propulsion``, ``model.rotational_diffusion``)."""
    parts = axis.split(".")
    if parts[0] == "clones":
        return len(parts) == 3
    return len(parts) == 2 and parts[0] == "model" and parts[1] in MOTILITY_PARAMETERS


def parameter_axes(study: xr.Dataset) -> list[str]:
    """The swept cell parameters of a study Dataset (`is_cell_parameter`): its coordinates
    over ``point`` with such a name and more than one value, in the order of the coordinates."""
    return [
        str(name)
        for name, coord in study.coords.items()
        if is_cell_parameter(str(name))
        and coord.dims == ("point",)
        and np.unique(coord.values).size > 1
    ]


def motility_axes(study: xr.Dataset) -> list[str]:
    """The `parameter_axes` that are motility parameters (f_a, D_r)."""
    return [a for a in parameter_axes(study) if a.rsplit(".", 1)[1] in MOTILITY_PARAMETERS]


def late_start(ds: xr.Dataset | xr.DataArray) -> float:
    """The start of the late half of the competition, t_f / 2, with t_f the last observation
    time (time unit). Raises `ValueError` when t_f <= 0 (no competition phase)."""
    t_final = float(ds["time"].max())
    if not t_final > 0:
        raise ValueError(f"the runs end at t = {t_final:g}: no competition phase (t > 0)")
    return t_final / 2


def _late_averages(
    values: dict[str, xr.DataArray], t_start: float | None, ds: xr.Dataset
) -> xr.Dataset:
    start = late_start(ds) if t_start is None else float(t_start)
    out = xr.Dataset()
    for name, series in values.items():
        stats = time_average(series, start)
        out[name] = stats["mean"].assign_attrs(series.attrs)
        out[f"{name}_err"] = stats["err"].assign_attrs(series.attrs)
        out["n"] = stats["n"]
    out.attrs.update(t_start=start, t_final=float(ds["time"].max()))
    return out


def mixing_table(competition: xr.Dataset, t_start: float | None = None) -> xr.Dataset:
    r"""Per state point: the contact mixing and the interface length per cell of the competing
    clones (`competing_mixing`; dimensionless), each run averaged over t >= `t_start` (default
    the late half, `late_start`), then mean and standard error over the realisations
    (`time_average`; a single realisation gets its block-average error).

    Returns:
        A Dataset over ``point`` (with the study's point coordinates: E_H, E_L and the swept
        values) with ``contact_mixing``, ``interface_per_cell``, their ``_err`` and ``n``; the
        attributes ``t_start`` and ``t_final``.
    """
    mixing = competing_mixing(competition)
    return _late_averages(
        {name: mixing[name] for name in ("contact_mixing", "interface_per_cell")},
        t_start,
        competition,
    )


def sweep_fitness_table(
    competition: xr.Dataset, clone: str = "H", t_start: float | None = None
) -> xr.Dataset:
    r"""Per state point: the fitness N_clone / N^t of `clone` (N^t over the competing clones,
    `competing_share`; dimensionless), each run averaged over t >= `t_start` (default the late
    half, `late_start`), then mean and standard error over the realisations (`time_average`).

    Returns:
        A Dataset over ``point`` with ``fitness``, ``fitness_err`` and ``n``; the attributes
        ``t_start``, ``t_final`` and ``clone``.
    """
    fitness = competing_share(competition).sel(clone=clone, drop=True)
    table = _late_averages({"fitness": fitness}, t_start, competition)
    table.attrs["clone"] = clone
    return table
