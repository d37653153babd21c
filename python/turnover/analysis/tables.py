"""Study-level tables: homeostatic values per E, and per pair the final fitness with the
differences of the homeostatic predictors.

Inputs are the Datasets of ``turnover.load_study(DIR, "homeostasis")`` and
``turnover.load_study(DIR, "competition")`` (docs/sweeps.md): dims ``point`` and
``realisation`` in front of each run's variables (docs/output.md).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import xarray as xr

from turnover.analysis.competition import final_fitness
from turnover.analysis.ensemble import ensemble
from turnover.analysis.homeostasis import competing_clones, homeostatic_values, stored_config
from turnover.config import Config

__all__ = [
    "homeostasis_table",
    "pair_table",
    "pid_table",
    "point_config",
    "regional_columns",
]

_VALUES = ("rho_h", "P_h", "virial_pressure", "alive_fraction")


def point_config(study: xr.Dataset, point: int) -> Config:
    """The config of one state point of a study Dataset (``load_study``): the stored config
    (`stored_config`) with the point's value of each swept model or clone parameter (the
    coordinates ``model.<key>`` and ``clones.<name>.<key>``, e.g. ``model.death_rate``,
    ``clones.H.death_rate``).

    Raises `ValueError` when the Dataset has no stored config."""
    config = stored_config(study)
    swept = {
        name: study[name].values[point].item()
        for name in study.coords
        if str(name).startswith(("model.", "clones.")) and study[name].dims == ("point",)
    }
    return config.with_values(swept) if swept else config


def homeostasis_table(
    study: xr.Dataset,
    t_start: float | None = None,
    block: int = 10,
    *,
    config: Config | None = None,
    **plateau: float,
) -> xr.Dataset:
    r"""Homeostatic rho_h, P_h, virial pressure, alive fraction and rho~_t per E.

    Each run gives `homeostatic_values` (time averages after the detected plateau, or after
    `t_start`; block-average errors); the realisations of one E are averaged. The error is the
    standard error over realisations when there are two or more, else the run's block error.
    ``rho_t`` is the interacting density rho~_t = (alive + dead with S >= s) / A of the competing
    clones (`competing_clones`), averaged over
    the same window, the rho~_t of the theory curve (paper Eq. activedensity). In the disk the
    same per named region: ``region_rho_h`` and ``region_P_h`` (dims E, region) from
    `region_active_density` and `region_backbone_force_alive_mean`.

    Args:
        study: homeostasis runs of a study (dims point, realisation, time, clone).
        t_start: start of the averages (time unit); None detects each run's plateau.
        block: samples per block.
        config: the config whose model parameters give alive_fraction_theory; None: each
            state point's own (`point_config`, from the config stored with `study`).
        **plateau: tolerance, t_min, ... passed to `homeostatic_values`.

    Returns:
        A Dataset over ``E`` (sorted) with ``<name>`` and ``<name>_err`` for rho_h (1/length or
        1/area), P_h (force), virial_pressure, alive_fraction (1), alive_fraction_theory,
        rho_t, and the attributes ``t_start`` (per E, the earliest start used) and ``config``
        (the TOML of the first state point's config, for the theory curves drawn with it).
    """
    if "E" not in study.coords:
        raise ValueError("homeostasis_table needs the homeostasis runs of a study (coord E)")
    rows = []
    first: Config | None = None
    for p in range(study.sizes["point"]):
        model = config if config is not None else point_config(study, p)
        first = first if first is not None else model
        runs = []
        for r in range(study.sizes["realisation"]):
            if not bool(study["finished"].isel(point=p, realisation=r)):
                continue
            run = study.isel(point=p, realisation=r).load()
            values = homeostatic_values(run, t_start, block, config=model, **plateau)
            window = run.sel(time=slice(values.attrs["t_start"], None))
            area = float(study["measure"].values[p])
            competing = competing_clones(run, model) if "clone" in run.coords else None
            pick = {} if competing is None else {"clone": competing}
            interacting = window["count_interacting"].sel(pick).sum("clone")
            rho_t = interacting.mean("time") / area
            values["rho_t"] = rho_t
            theory = values["alive_fraction_theory"]
            if competing is not None and "clone" in theory.dims:  # clone A, not a passive one
                values = values.drop_dims("clone").assign(
                    alive_fraction_theory=theory.sel(clone=competing)
                )
            values["t_start"] = values.attrs["t_start"]
            if "region_active_density" in run:
                values["region_rho_h"] = window["region_active_density"].mean("time")
                values["region_P_h"] = window["region_backbone_force_alive_mean"].mean("time")
            runs.append(values.drop_vars([c for c in values.coords if c != "region"]))
        if not runs:
            continue
        stacked = xr.concat(runs, "realisation")
        row = xr.Dataset()
        for name in (*_VALUES, "rho_t", "region_rho_h", "region_P_h"):
            if name not in stacked:
                continue
            stats = ensemble(stacked[name])
            row[name] = stats["mean"]
            err = stats["err"]
            if f"{name}_err" in stacked:
                single = stacked[f"{name}_err"].isel(realisation=0, drop=True)
                err = err.where(stats["n"] >= 2, single)
            row[f"{name}_err"] = err
        row["alive_fraction_theory"] = (
            stacked["alive_fraction_theory"].isel(realisation=0, drop=True).squeeze(drop=True)
        )
        row["t_start"] = stacked["t_start"].min()
        row["realisations"] = len(runs)
        rows.append(row.expand_dims(E=[float(study["E"].values[p])]))
    if not rows:
        raise ValueError("no finished homeostasis run")
    table = xr.concat(rows, "E").sortby("E")
    if first is not None:
        table.attrs["config"] = first.to_toml()
    return table


def regional_columns(table: xr.Dataset) -> tuple[xr.Dataset, xr.Dataset | None]:
    """A `homeostasis_table` split into its values for the whole domain and, in the disk, its
    per-region values (the variables with a ``region`` dimension; None without regions)."""
    whole = table.drop_dims("region", errors="ignore")
    if "region" not in table.dims:
        return whole, None
    return whole, table[[v for v in table.data_vars if "region" in table[v].dims]]


def pair_table(
    competition: xr.Dataset,
    homeostasis: xr.Dataset | None = None,
    time: float | None = None,
) -> xr.Dataset:
    r"""Per pair: final fitness of H (ensemble mean, error, n) and the predictor differences.

    ``fitness``: N_H / N^t at t_f (`final_fitness`); with a `homeostasis_table`,
    ``d_rho`` = rho_h(E_H) - rho_h(E_L) (1/length or 1/area), ``d_p`` = P_h(E_H) - P_h(E_L)
    (force) and ``d_virial`` for the virial pressure (paper Fig. 3e,f), NaN where an E has no
    homeostasis run. ``neutral`` marks E_H = E_L.

    Returns:
        A Dataset over ``point`` with coordinates E_H and E_L.
    """
    final = final_fitness(competition, "H", time=time)
    out = xr.Dataset(
        {"fitness": final["mean"], "fitness_err": final["err"], "n": final["n"]},
        coords={"E_H": competition["E_H"], "E_L": competition["E_L"]},
    )
    out["neutral"] = out["E_H"] == out["E_L"]
    if homeostasis is not None:
        for name, source in (("d_rho", "rho_h"), ("d_p", "P_h"), ("d_virial", "virial_pressure")):
            values = homeostasis[source]
            out[name] = ("point", _lookup(values, out["E_H"]) - _lookup(values, out["E_L"]))
    return out


def _lookup(values: xr.DataArray, e: xr.DataArray) -> np.ndarray:
    """values (dim E) at each E of `e`, NaN where absent."""
    table = dict(zip(values["E"].values.tolist(), values.values.tolist(), strict=True))
    return np.array([table.get(float(x), math.nan) for x in e.values], dtype=np.float64)


def pid_table(result: xr.Dataset) -> pd.DataFrame:
    """A `pid_over_time` result as a table: columns `atom`, `atom_null_lo`, `atom_null_hi`,
    `atom_null_mean` (bits) for each atom, one row per time."""
    parts = [result["value"].to_pandas()]
    for name in ("null_lo", "null_hi", "null_mean"):
        part = result[name].to_pandas()
        parts.append(part.rename(columns=lambda atom, name=name: f"{atom}_{name}"))
    return pd.concat(parts, axis=1)
