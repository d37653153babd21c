"""Confinement: radial profiles over the equal-area annuli, wall against bulk, and the radial
fitness of one clone against all others (paper Figs. 4 and 5).

Inputs are disk runs (``observables.nc``) or disk studies (``turnover.load_study``): the
``annulus_*`` and ``region_*`` variables of docs/output.md. Annulus k spans
r_k = R_c sqrt(k / n_a) to r_{k+1}; its equal-area midpoint is sqrt((r_k^2 + r_{k+1}^2) / 2).
R_c is the colony's radius (`colony_radius`): the wall's, or ``observe.annulus_radius`` for a
colony inside a ring of passive tissue (soft confinement, docs/howto/soft-confinement.md);
`boundary_profiles` puts both on r / R_c.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from turnover.analysis.competition import competing_share, final_fitness
from turnover.analysis.ensemble import ensemble, time_average
from turnover.analysis.homeostasis import competing_clones
from turnover.analysis.sweeps import late_start
from turnover.analysis.tables import point_config
from turnover.config import Config

__all__ = [
    "annulus_radius",
    "boundary_profiles",
    "colony_radius",
    "most_paired_factors",
    "radial_fitness_against_all",
    "radial_profiles",
    "radial_profiles_by_factor",
    "radial_table",
    "region_fitness_series",
]

#: The annulus profiles: output name -> observables variable.
PROFILES = {
    "fitness": "annulus_fitness",
    "active_density": "annulus_active_density",
    "backbone_force": "annulus_backbone_force_alive_mean",
    "virial_pressure": "annulus_virial_pressure",
    "nematic_order": "annulus_nematic_order",
}


def _require_annuli(ds: xr.Dataset) -> None:
    if "annulus_fitness" not in ds:
        raise ValueError("no annulus variables: radial profiles need disk runs (docs/output.md)")


def annulus_radius(ds: xr.Dataset) -> xr.DataArray:
    r"""Equal-area midpoint radius of each annulus, sqrt((r_k^2 + r_{k+1}^2) / 2) (length).

    It splits the annulus into two of equal area, so it is the radius a uniform density
    assigns to the annulus' mean."""
    _require_annuli(ds)
    r_in, r_out = ds["annulus_inner_radius"], ds["annulus_outer_radius"]
    return np.sqrt((r_in**2 + r_out**2) / 2).rename("radius").assign_attrs(units="length")


def radial_profiles(
    ds: xr.Dataset,
    t_start: float = 0.0,
    clone: str = "H",
    dim: str = "realisation",
    block: int = 10,
) -> xr.Dataset:
    r"""Time-averaged profiles over the annuli, ensemble mean and standard error.

    For t >= `t_start`, per annulus k: the local fitness of `clone` (area-weighted share of
    the cells present, dimensionless; paper Fig. 4), the active density rho_h(r) (alive cells
    per area, 1/area; Fig. 5c), the mean backbone force P_h(r) (force; Fig. 5d), the virial
    pressure (force/length) and the nematic order Phi(r) = sum w phi / sum w with
    phi = 2 (r_hat . e)^2 - 1 (+1 radial, -1 tangential; Fig. 5b). Each run is averaged over
    time, then over `dim` (`time_average`). A homogeneous, isotropic state gives flat profiles
    with Phi = 0.

    Args:
        ds: a disk run or study.
        t_start: start of the time average (time unit).
        clone: the clone of the fitness profile (skipped for a single competing clone: its
            fitness is 1). Shares are over the competing clones (`competing_share`).
        dim: the ensemble dimension.
        block: samples per block for the error of a single run.

    Returns:
        A Dataset with ``<name>`` and ``<name>_err`` for the five profiles, dims annulus (and
        point for a study), coordinate ``radius``.
    """
    _require_annuli(ds)
    out = xr.Dataset(coords={"radius": annulus_radius(ds)})
    for name, var in PROFILES.items():
        values = ds[var]
        if "clone" in values.dims:
            if len(competing_clones(ds)) < 2:
                continue
            values = competing_share(ds, "annulus_").sel(clone=clone, drop=True)
        stats = time_average(values, t_start, dim, block)
        out[name] = stats["mean"].assign_attrs(ds[var].attrs)
        out[f"{name}_err"] = stats["err"].assign_attrs(ds[var].attrs)
    out.attrs.update(t_start=float(t_start), clone=clone)
    return out


def region_fitness_series(ds: xr.Dataset, clone: str = "H", dim: str = "realisation") -> xr.Dataset:
    r"""Local fitness of `clone` per named region (wall, bulk, ...) over time.

    The clone's share of the area-weighted cells of the competing clones present in the
    region (`competing_share`), ensemble mean and
    standard error over `dim` (`ensemble`), dimensionless; paper Fig. 4 (wall against bulk).

    Returns:
        A Dataset with ``mean``, ``err`` and ``n`` over (time, region[, point]).
    """
    if "region_fitness" not in ds:
        raise ValueError("no region variables: wall and bulk need disk runs (docs/output.md)")
    return ensemble(competing_share(ds, "region_").sel(clone=clone, drop=True), dim)


def radial_fitness_against_all(
    study: xr.Dataset, degradation_factor: float, time: float | None = None
) -> xr.Dataset:
    r"""Final local fitness of the clone with E = `degradation_factor` against each opponent.

    For every pair of the study that contains E (as H or as L, neutral pairs excluded), the
    clone's area-weighted share of the cells in each annulus at t_f (`final_fitness` per
    annulus; ensemble mean and error), dimensionless. Paper Fig. 4 (fitness of one clone
    against all others as a function of r).

    Returns:
        A Dataset with ``mean``, ``err``, ``n`` over (``opponent``, annulus), coordinate
        ``radius``, sorted by the opponent's E.
    """
    _require_annuli(study)
    e = float(degradation_factor)
    e_h, e_l = study["E_H"].values, study["E_L"].values
    rows, opponents = [], []
    for p in np.flatnonzero(((e_h == e) | (e_l == e)) & (e_h != e_l)):
        point = study.isel(point=p)
        own = "H" if e_h[p] == e else "L"
        fitness = competing_share(point, "annulus_").sel(clone=own, drop=True)
        rows.append(final_fitness(fitness, own, time=time))
        opponents.append(float(e_l[p] if own == "H" else e_h[p]))
    if not rows:
        raise ValueError(f"the study has no non-neutral pair with E = {e:g}")
    out = xr.concat(rows, "opponent").assign_coords(opponent=opponents).sortby("opponent")
    out = out.drop_vars([c for c in ("point", "E_H", "E_L") if c in out.coords])
    return out.assign_coords(radius=annulus_radius(study)).assign_attrs(degradation_factor=e)


def most_paired_factors(study: xr.Dataset, n: int = 2) -> list[float]:
    """The (at most) `n` degradation factors E that appear in the most non-neutral pairs of a
    competition study, ties broken towards the larger E; E in no such pair are left out. The
    clones whose `radial_fitness_against_all` has the most opponents (paper Fig. 4)."""
    e_h, e_l = study["E_H"].values, study["E_L"].values
    non_neutral = e_h != e_l
    counts = {
        float(e): int(np.sum(((e_h == e) | (e_l == e)) & non_neutral))
        for e in np.unique(np.concatenate([e_h, e_l]))
    }
    return [e for e in sorted(counts, key=lambda e: (-counts[e], -e))[:n] if counts[e]]


def radial_profiles_by_factor(homeostasis: xr.Dataset) -> dict[float, xr.Dataset]:
    """`radial_profiles` of each state point of a homeostasis study, keyed by its E, in the
    study's order (paper Fig. 5), computed."""
    return {
        float(homeostasis["E"].values[p]): radial_profiles(homeostasis.isel(point=p)).compute()
        for p in range(homeostasis.sizes["point"])
    }


def radial_table(profiles: dict[float, xr.Dataset]) -> xr.Dataset:
    """The profiles of `radial_profiles_by_factor` as one Dataset over (E, annulus)."""
    table = xr.concat(list(profiles.values()), "E", coords="minimal", compat="override")
    return table.assign_coords(E=list(profiles)).drop_vars("point", errors="ignore")


def colony_radius(config: Config) -> float:
    """R_c of the annuli (length): ``observe.annulus_radius`` where the config gives one (a
    colony inside passive tissue, whose annuli end at the colony's edge), else the radius of
    the disk's wall. Raises `ValueError` outside the disk."""
    given = config.observe.get("annulus_radius")
    if given is not None:
        return float(given)
    wall = config.domain.wall_radius
    if wall is None:
        raise ValueError(f"a {config.domain.kind} has no colony radius: annuli need the disk")
    return float(wall)


def boundary_profiles(competition: xr.Dataset, t_start: float | None = None) -> xr.Dataset:
    r"""The radial structure of a colony at its boundary, per pair of a disk competition
    study: `radial_profiles` (the local fitness of H over the competing clones, the active
    density, the backbone force, the virial pressure and the nematic order, each time-averaged
    over t >= `t_start`, default the late half of the competition, `late_start`; mean and
    error over the realisations) with the coordinate ``relative_radius`` = r / R_c (the
    annulus' equal-area midpoint over `colony_radius`, dimensionless), so that a rigid wall and
    a ring of passive tissue compare annulus by annulus (issue 16).

    Returns:
        `radial_profiles` over (point, annulus) with the coordinates ``relative_radius``
        (point, annulus) and ``colony_radius`` (point); the attribute ``t_start``.
    """
    _require_annuli(competition)
    start = late_start(competition) if t_start is None else float(t_start)
    profiles = radial_profiles(competition, start)
    radii = [colony_radius(point_config(competition, p)) for p in range(competition.sizes["point"])]
    r_c = xr.DataArray(radii, dims="point", coords={"point": competition["point"]})
    relative = (profiles["radius"] / r_c).transpose("point", "annulus")
    relative = relative.assign_attrs(units="1", long_name="r / R_c")
    return profiles.assign_coords(relative_radius=relative, colony_radius=r_c)
