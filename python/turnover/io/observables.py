"""The observables of one run as one xarray Dataset, written to netCDF-4/HDF5 (h5netcdf).

`observations_to_dataset` turns the sums that `Simulation.observe()` returns (one
`turnover.Observation` per observation time) into the quantities the paper analyses: counts
and fitness per clone, active density, the two pressure measures (mean backbone force F_int
and the virial) with the stress tensors, and in the disk the same per equal-area annulus and
per named region. Ratios are formed here, from the engine's sums, and nowhere else; a ratio
with a zero denominator (no cells of that kind) is NaN.

Units: length = node diameter (R = 0.5), time = the paper's time unit (k_death = 0.01), force
= the unit fixed by the Hertz prefactor K = 100 (docs/model.md, Units). `docs/output.md`
lists every variable.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from turnover._atomic import atomic_path
from turnover._provenance import __version__, git_commit, now
from turnover.config import Config
from turnover.observation import Observation

#: Version of the layout of observables.nc: bumped when a variable is renamed, removed or
#: changes meaning (new variables do not bump it).
SCHEMA_VERSION = 1

LENGTH = "node diameter"
TIME = "time unit"
FORCE = "force unit"
ENGINE = "h5netcdf"


def contact_measures(
    contacts: np.ndarray, alive: np.ndarray, clones: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The interface per cell and the contact mixing (docs/output.md) of the clones where the
    boolean mask `clones` is true, from ``contacts`` (..., clone, clone_other; symmetric) and
    ``count_alive`` (..., clone): with C_kl and N_k restricted to those clones,
    u = sum_{k<l} C_kl, a = sum_{k<=l} C_kl, interface = u / sum N, mixing = (u / a) /
    (1 - sum x_k^2), x_k = N_k / sum N. NaN where a denominator is 0."""
    c = np.asarray(contacts)[..., clones, :][..., clones]
    n = np.asarray(alive)[..., clones]
    every = np.triu(c).sum(axis=(-2, -1))
    unlike = every - np.trace(c, axis1=-2, axis2=-1)
    shares = _ratio(n, n.sum(axis=-1, keepdims=True))
    interface = _ratio(unlike, n.sum(axis=-1))
    return interface, _ratio(_ratio(unlike, every), 1.0 - (shares**2).sum(axis=-1))


def competing_share(counts: np.ndarray, config: Config) -> np.ndarray:
    """Each clone's share of `counts` (clone on the last axis) over the competing clones; NaN
    for a passive clone (docs/model.md, Cell types). Without passive clones: N_k / sum N."""
    competing = np.array([not p["passive"] for p in config.clone_parameters()])
    denominator = counts[..., competing].sum(axis=-1, keepdims=True)
    share = _ratio(counts, denominator)
    return np.where(competing, share, np.nan)


def observations_to_dataset(
    observations: Sequence[Observation],
    config: Config,
    *,
    seed: int,
    created: str | None = None,
) -> xr.Dataset:
    """One Dataset from the observations (`Simulation.observe()`) of one run, in time order
    (at least one).

    Dimensions ``time``, ``clone``, ``i``/``j`` (tensor components x, y), and in the disk
    ``annulus`` and ``region``. Attributes: the resolved config (TOML text), the seed, the
    turnover version, the git commit, the schema version, the geometry and the creation time
    (`created`, default now).
    """
    obs = list(observations)
    if not obs:
        raise ValueError("observations_to_dataset needs at least one observation")
    domain = config.domain
    d = domain.dimension
    area = domain.measure
    per_length = f"1/{LENGTH}" if d == 1 else f"1/{LENGTH}^2"
    pressure_units = FORCE if d == 1 else f"{FORCE}/{LENGTH}"
    clones = config.clones

    time = _stack([o.time for o in obs], np.float64)
    alive = _stack([o.alive for o in obs], np.int64)
    dead = _stack([o.dead for o in obs], np.int64)
    total = alive + dead
    interacting = _stack([o.interacting for o in obs], np.int64)
    force_alive = _stack([o.backbone_force_alive for o in obs], np.float64)
    force_dead = _stack([o.backbone_force_dead for o in obs], np.float64)
    virial_contact = _stack([o.virial_contact for o in obs], np.float64)
    virial_backbone = _stack([o.virial_backbone for o in obs], np.float64)
    virial = virial_contact + virial_backbone
    # (time, clone, clone_other), symmetric
    contacts = _stack([o.contacts for o in obs], np.int64)
    competing = np.array([not p["passive"] for p in config.clone_parameters()])
    interface, mixing = contact_measures(contacts, alive, competing)
    speed = _stack([o.speed for o in obs], np.float64)
    polarity = _stack([o.polarity for o in obs], np.float64)  # (time, clone, xy)

    tc, tij = ("time", "clone"), ("time", "i", "j")
    variables: dict[str, tuple[tuple[str, ...], np.ndarray, str, str]] = {
        "count_alive": (tc, alive, "1", "alive cells of the clone"),
        "count_dead": (tc, dead, "1", "dead cells of the clone not yet removed"),
        "count_total": (tc, total, "1", "cells of the clone present, alive + dead (N)"),
        "count_interacting": (
            tc,
            interacting,
            "1",
            "alive cells plus dead cells with S >= effective_removal_threshold",
        ),
        "fitness": (
            tc,
            competing_share(total, config),
            "1",
            "share of the cells present, N_clone / N^t, over the competing clones "
            "(NaN for a passive clone)",
        ),
        "mean_speed": (
            tc,
            _ratio(speed, alive),
            f"{LENGTH}/{TIME}",
            "mean centre speed |dc/dt| of the alive cells of the clone",
        ),
        "polar_order": (
            tc,
            _ratio(np.hypot(polarity[..., 0], polarity[..., 1]), alive),
            "1",
            "polar order |sum of (cos theta, sin theta)| / N_alive of the clone's polarity",
        ),
        "active_density": (
            ("time",),
            alive.sum(axis=1) / area,
            per_length,
            "alive cells (all clones) per " + ("length" if d == 1 else "area"),
        ),
        "backbone_force_alive_mean": (
            ("time",),
            _ratio(force_alive.sum(axis=1), alive.sum(axis=1)),
            FORCE,
            "mean backbone force F_int over the alive cells (homeostatic pressure P^h)",
        ),
        "backbone_force_alive_mean_per_clone": (
            tc,
            _ratio(force_alive, alive),
            FORCE,
            "mean backbone force F_int over the alive cells of the clone",
        ),
        "backbone_force_all_mean": (
            ("time",),
            _ratio(force_alive.sum(axis=1) + force_dead.sum(axis=1), total.sum(axis=1)),
            FORCE,
            "mean backbone force F_int over all cells present, alive and dead",
        ),
        "virial_pressure": (
            ("time",),
            np.trace(virial, axis1=1, axis2=2) / (d * area),
            pressure_units,
            "virial pressure (sum of r.F over contacts + sum of b f_s over cells) / (D A)",
        ),
        "contacts": (
            ("time", "clone", "clone_other"),
            contacts,
            "1",
            "contacting node pairs between alive cells of the two clones (symmetric)",
        ),
        "interface_per_cell": (
            ("time",),
            interface,
            "1",
            "contacting node pairs between alive cells of different competing clones per "
            "alive competing cell (coarsening: falls as same-clone patches grow)",
        ),
        "contact_mixing": (
            ("time",),
            mixing,
            "1",
            "share of unlike-clone contacts over its value for randomly mixed clones, "
            "1 - sum_k x_k^2, among the competing clones (1 = mixed, 0 = fully segregated)",
        ),
        "stress_contact": (
            tij,
            -virial_contact / area,
            pressure_units,
            "contact stress tensor -(1/A) sum of r (x) F over contacting node pairs",
        ),
        "stress_backbone": (
            tij,
            -virial_backbone / area,
            pressure_units,
            "backbone stress tensor -(1/A) sum of b f_s e (x) e over cells",
        ),
        "stress_total": (
            tij,
            -virial / area,
            pressure_units,
            "stress tensor of contacts and backbones (no wall term)",
        ),
    }
    coords: dict[str, Any] = {
        "time": ("time", time, {"units": TIME, "long_name": "simulation time t"}),
        "step": (
            "time",
            _stack([o.step for o in obs], np.int64),
            {"units": "1", "long_name": "engine step"},
        ),
        "clone": ("clone", [c["name"] for c in clones], {"long_name": "clone name"}),
        "degradation_factor": (
            "clone",
            np.array([c["degradation_factor"] for c in clones], dtype=np.float64),
            {"units": "1", "long_name": "degradation factor E of the clone"},
        ),
        "clone_other": ("clone_other", [c["name"] for c in clones], {"long_name": "clone name"}),
        "i": ("i", ["x", "y"], {"long_name": "tensor row component"}),
        "j": ("j", ["x", "y"], {"long_name": "tensor column component"}),
    }
    if config.domain.wall_radius is not None:
        radius = config.domain.wall_radius
        variables["wall_force_per_length"] = (
            ("time",),
            _stack([o.wall_force for o in obs], np.float64) / (2 * math.pi * radius),
            f"{FORCE}/{LENGTH}",
            "sum of |F_wall| over nodes per wall length 2 pi R_c",
        )
        variables["virial_wall"] = (
            tij,
            _stack([o.virial_wall for o in obs], np.float64),
            f"{FORCE}*{LENGTH}",
            "wall virial: sum of x (x) F_wall over nodes",
        )
        _add_annuli(variables, coords, obs, config, per_length, pressure_units)

    ds = xr.Dataset(
        {
            name: (dims, data, {"units": units, "long_name": long_name})
            for name, (dims, data, units, long_name) in variables.items()
        },
        coords=coords,
    )
    ds.attrs.update(
        title="turnover observables",
        geometry=str(config.geometry["kind"]),
        dimension=np.int64(d),
        measure=np.float64(area),
        seed=np.uint64(seed),
        config=config.to_toml(),
        turnover_version=__version__,
        git_commit=git_commit(),
        schema_version=np.int64(SCHEMA_VERSION),
        created=now() if created is None else created,
    )
    return ds


def _add_annuli(
    variables: dict[str, tuple[tuple[str, ...], np.ndarray, str, str]],
    coords: dict[str, Any],
    obs: list[Observation],
    config: Config,
    per_length: str,
    pressure_units: str,
) -> None:
    """Per equal-area annulus k and per named region (a set of annuli; sums are added over
    the region's annuli before dividing). Annulus areas are pi (r_{k+1}^2 - r_k^2), the
    outermost one up to R_c, although that annulus also holds cell parts pressed past it."""
    per_annulus = [o.annuli for o in obs]
    if any(a is None for a in per_annulus):
        raise ValueError("an observation of a disk run holds no annulus sums")
    edges = np.asarray(per_annulus[0].edges, dtype=np.float64)
    area = math.pi * (edges[1:] ** 2 - edges[:-1] ** 2)
    n_a = area.shape[0]
    regions = config.observe["regions"]
    member = np.zeros((len(regions), n_a), dtype=bool)
    for r, annuli in enumerate(regions.values()):
        member[r, list(annuli)] = True
    coords.update(
        annulus=("annulus", np.arange(n_a, dtype=np.int64), {"long_name": "annulus index k"}),
        annulus_inner_radius=(
            "annulus",
            edges[:-1],
            {"units": LENGTH, "long_name": "inner radius r_k = R_c sqrt(k / n_a)"},
        ),
        annulus_outer_radius=(
            "annulus",
            edges[1:],
            {
                "units": LENGTH,
                "long_name": "outer radius r_{k+1} (the outermost annulus is open-ended)",
            },
        ),
        annulus_area=(
            "annulus",
            area,
            {"units": f"{LENGTH}^2", "long_name": "annulus area pi (r_{k+1}^2 - r_k^2)"},
        ),
        region=("region", list(regions), {"long_name": "region name"}),
        region_annuli=(
            ("region", "annulus"),
            member,
            {"long_name": "the annuli that make up the region"},
        ),
        region_area=(
            "region",
            member @ area,
            {"units": f"{LENGTH}^2", "long_name": "region area (sum of its annuli)"},
        ),
    )

    alive = _stack([a.alive for a in per_annulus], np.float64)  # (time, annulus, clone)
    dead = _stack([a.dead for a in per_annulus], np.float64)
    sums = {
        "alive": alive,
        "dead": dead,
        "total": alive + dead,
        "virial": _stack([a.virial for a in per_annulus], np.float64),  # (time, annulus)
        "force": _stack([a.backbone_force_alive for a in per_annulus], np.float64),
        "nematic": _stack([a.nematic for a in per_annulus], np.float64),
        "weight": _stack([a.weight for a in per_annulus], np.float64),
        "area": area,
    }
    for dim, s in (("annulus", sums), ("region", _region_sums(sums, member))):
        tc, t = ("time", dim, "clone"), ("time", dim)
        alive_all = s["alive"].sum(axis=2)
        variables.update(
            {
                f"{dim}_alive": (
                    tc,
                    s["alive"],
                    "1",
                    f"area-weighted alive cells of the clone in the {dim}",
                ),
                f"{dim}_dead": (
                    tc,
                    s["dead"],
                    "1",
                    f"area-weighted dead cells of the clone in the {dim}",
                ),
                f"{dim}_total": (
                    tc,
                    s["total"],
                    "1",
                    f"area-weighted cells present in the {dim}, alive + dead",
                ),
                f"{dim}_fitness": (
                    tc,
                    competing_share(s["total"], config),
                    "1",
                    f"local fitness: the clone's share of the area-weighted cells in the {dim}"
                    " (over the competing clones; NaN for a passive clone)",
                ),
                f"{dim}_active_density": (
                    t,
                    alive_all / s["area"],
                    per_length,
                    f"area weight of the alive cells per {dim} area",
                ),
                f"{dim}_virial_pressure": (
                    t,
                    s["virial"] / (2 * s["area"]),
                    pressure_units,
                    f"local virial pressure: area-weighted cell virial shares / (2 x {dim} area)",
                ),
                f"{dim}_backbone_force_alive_mean": (
                    t,
                    _ratio(s["force"], alive_all),
                    FORCE,
                    f"area-weighted mean backbone force F_int of the alive cells in the {dim}",
                ),
                f"{dim}_nematic_order": (
                    t,
                    _ratio(s["nematic"], s["weight"]),
                    "1",
                    f"nematic order Phi = sum w phi / sum w in the {dim}"
                    " (+1 radial, -1 tangential)",
                ),
            }
        )


def _stack(values: Sequence[Any], dtype: type[np.generic]) -> np.ndarray:
    """One array over time from one field of each observation."""
    return np.stack([np.asarray(v, dtype=dtype) for v in values])


def _region_sums(sums: dict[str, np.ndarray], member: np.ndarray) -> dict[str, np.ndarray]:
    """Sums over each region's annuli: member is (region, annulus)."""
    m = member.astype(np.float64)
    out = {}
    for key, value in sums.items():
        if key == "area":
            out[key] = m @ value
        elif value.ndim == 3:  # (time, annulus, clone)
            out[key] = np.einsum("ra,tac->trc", m, value)
        else:  # (time, annulus)
            out[key] = value @ m.T
    return out


def _ratio(numerator: Any, denominator: Any) -> np.ndarray:
    """numerator / denominator, NaN where the denominator is 0 (no warning)."""
    num, den = np.broadcast_arrays(
        np.asarray(numerator, dtype=np.float64), np.asarray(denominator, dtype=np.float64)
    )
    out = np.full(num.shape, np.nan)
    np.divide(num, den, out=out, where=den != 0)
    return out


def append_observations(old: xr.Dataset, new: xr.Dataset) -> xr.Dataset:
    """`old` followed by `new` along time (a resumed run): attributes of `new`, except
    `created`, which stays that of `old`."""
    ds = xr.concat(
        [old, new],
        dim="time",
        data_vars="minimal",
        coords="minimal",
        compat="override",
        join="override",
        combine_attrs="override",
    )
    ds.attrs = {**new.attrs, "created": old.attrs.get("created", new.attrs["created"])}
    return ds


def write_observables(ds: xr.Dataset, path: str | os.PathLike[str]) -> Path:
    """Write `ds` to `path` (netCDF-4, h5netcdf engine) atomically: a reader sees the old file
    or the whole new one."""
    path = Path(path)
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine=ENGINE)
    return path


def read_observables(path: str | os.PathLike[str]) -> xr.Dataset:
    """Read an observables file into memory (the file is closed on return)."""
    return xr.load_dataset(path, engine=ENGINE)
