"""Homeostatic values of a single-clone run: plateau detection and block-averaged means.

The paper's homeostatic density rho_h and pressure P_h (Results A, Fig. 3c,d) are time averages
of a run after its population has reached a plateau. This module finds the plateau
(`plateau_start`), averages over non-overlapping blocks so that the error bar accounts for the
correlation in time (`block_average`), and collects the values of one run
(`homeostatic_values`) next to the theory's alive fraction (`turnover.analysis.active_fraction`).

All functions are pure: they read arrays or an ``observables.nc`` Dataset (docs/output.md) and
never run a simulation. Units are those of docs/output.md: time in the paper's time unit,
densities per unit length (1D) or area (2D), forces in the unit set by K = 100.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike

from turnover.analysis.theory import active_fraction
from turnover.config import Config

__all__ = [
    "block_average",
    "competing_clones",
    "homeostatic_values",
    "plateau_start",
    "stored_config",
]


def _block_average_last_axis(values: np.ndarray, block: int) -> tuple[np.ndarray, np.ndarray]:
    n = values.shape[-1]
    n_blocks = n // block
    if n_blocks == 0:
        nan = np.full(values.shape[:-1], np.nan)
        return nan, nan.copy()
    # Drop the leading remainder: the latest samples are the best equilibrated.
    used = values[..., n - n_blocks * block :]
    blocks = used.reshape((*values.shape[:-1], n_blocks, block))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", category=RuntimeWarning)  # all-NaN slices
        means = np.nanmean(blocks, axis=-1)  # all-NaN blocks give NaN, dropped below
        valid = np.sum(~np.isnan(means), axis=-1)
        mean = np.nanmean(means, axis=-1)
        std = np.nanstd(means, axis=-1, ddof=1) if n_blocks > 1 else np.full(mean.shape, np.nan)
    err = np.where(valid >= 2, std / np.sqrt(np.maximum(valid, 1)), np.nan)
    return np.asarray(mean, dtype=np.float64), np.asarray(err, dtype=np.float64)


def block_average(
    x: ArrayLike | xr.DataArray, block: int, dim: str = "time"
) -> tuple[float | np.ndarray | xr.DataArray, float | np.ndarray | xr.DataArray]:
    r"""Mean and standard error of a time series from non-overlapping blocks.

    The series of n samples is cut into m = floor(n / b) consecutive blocks of b = `block`
    samples (the n - m b leading samples are dropped, so the latest data are kept). With the
    block means :math:`\bar x_k`,

    .. math::

        \bar x = \frac1m \sum_{k=1}^m \bar x_k, \qquad
        \sigma_{\bar x} = \sqrt{\frac{1}{m(m-1)} \sum_{k=1}^m (\bar x_k - \bar x)^2},

    the standard error of the block means. For blocks longer than the correlation time the
    block means are nearly independent and :math:`\sigma_{\bar x}` is an honest error bar of a
    correlated series (Flyvbjerg and Petersen, J. Chem. Phys. 91, 461 (1989)); for iid samples
    of standard deviation sigma it estimates sigma / sqrt(m b). Used for the error bars of
    rho_h and P_h (paper Results A, Fig. 3c,d).

    NaN samples are skipped inside a block; a block of NaN only is dropped. Fewer than two
    valid blocks give a NaN error.

    Args:
        x: the samples, in the series' own unit. A 1D array, or an N-D array with time on the
            last axis, or a DataArray with dimension `dim`.
        block: b, samples per block (>= 1).
        dim: the time dimension of a DataArray.

    Returns:
        (mean, standard error), both in the unit of `x`: floats for a 1D input, arrays of the
        remaining axes for an N-D array, DataArrays without `dim` for a DataArray.
    """
    if block < 1:
        raise ValueError(f"block must be >= 1, got {block}")
    if isinstance(x, xr.DataArray):
        if dim not in x.dims:
            raise ValueError(f"the DataArray has no dimension {dim!r}: {x.dims}")
        moved = x.transpose(..., dim)
        mean, err = _block_average_last_axis(np.asarray(moved.values, dtype=np.float64), block)
        other = moved.isel({dim: 0}, drop=True)
        coords = {k: v for k, v in other.coords.items() if dim not in v.dims}
        return (
            xr.DataArray(mean, dims=other.dims, coords=coords, name=x.name),
            xr.DataArray(err, dims=other.dims, coords=coords, name=x.name),
        )
    values = np.asarray(x, dtype=np.float64)
    if values.ndim == 0:
        raise ValueError("x must have at least one dimension")
    mean, err = _block_average_last_axis(values, block)
    if values.ndim == 1:
        return float(mean), float(err)
    return mean, err


def plateau_start(
    series: ArrayLike | xr.DataArray,
    times: ArrayLike | None = None,
    *,
    tolerance: float = 0.05,
    window: int | None = None,
) -> float:
    r"""The first time after which a series stays on its plateau.

    Detector: the reference is the mean :math:`\langle x\rangle_\mathrm{end}` over the final
    half of the samples; the running mean :math:`m_i` is the mean of the `window` samples
    ending at sample i (fewer at the start). The plateau starts at the first sample i such that

    .. math::

        |m_j - \langle x\rangle_\mathrm{end}| \le \epsilon\,|\langle x\rangle_\mathrm{end}|
        \quad \text{for all } j \ge i,

    with :math:`\epsilon` = `tolerance` (relative; absolute when the reference is 0). Applied
    to N_total(t) = sum over clones of `count_total` (paper Results A: rho_h and P_h are
    averaged over the homeostatic state). NaN samples are ignored.

    Args:
        series: the samples x_i (any unit), 1D, in time order; a DataArray with a `time`
            coordinate supplies the times.
        times: the sample times (time unit); default the DataArray's `time`, else 0, 1, ...
        tolerance: epsilon, the allowed relative deviation of the running mean (> 0).
        window: samples in the running mean; default max(1, n // 20).

    Returns:
        The plateau's start time (time unit, or sample index when there are no times); NaN
        when the running mean never settles within the tolerance or there are no samples.
    """
    if tolerance <= 0:
        raise ValueError(f"tolerance must be > 0, got {tolerance}")
    if times is None and isinstance(series, xr.DataArray) and "time" in series.coords:
        times = series["time"].values
    values = np.asarray(series, dtype=np.float64).ravel()
    t = np.arange(values.size, dtype=np.float64) if times is None else np.asarray(times, float)
    if t.shape != values.shape:
        raise ValueError(f"times has shape {t.shape}, series {values.shape}")
    keep = ~np.isnan(values)
    values, t = values[keep], t[keep]
    n = values.size
    if n == 0:
        return math.nan
    w = max(1, n // 20) if window is None else int(window)
    if w < 1:
        raise ValueError(f"window must be >= 1, got {window}")
    reference = float(np.mean(values[n // 2 :]))
    cumulative = np.concatenate([[0.0], np.cumsum(values)])
    ends = np.arange(1, n + 1)
    starts = np.maximum(ends - w, 0)
    running = (cumulative[ends] - cumulative[starts]) / (ends - starts)
    scale = abs(reference) if reference != 0 else 1.0
    outside = np.abs(running - reference) > tolerance * scale
    if not outside.any():
        return float(t[0])
    last_outside = int(np.flatnonzero(outside)[-1])
    if last_outside == n - 1:
        return math.nan
    return float(t[last_outside + 1])


def stored_config(ds: xr.Dataset) -> Config:
    """The resolved config stored with a run's observables (attribute ``config``, TOML;
    docs/output.md), or with a study's Dataset (``load_study``: the config of its first state
    point, with the values of each swept parameter in the coordinates).

    Raises `ValueError` when `ds` has none (e.g. a Dataset built by hand: pass the config)."""
    text = ds.attrs.get("config")
    if not text:
        raise ValueError(
            "the Dataset has no stored config (attribute 'config' of observables.nc); pass "
            "config= (a turnover.Config) for the model parameters"
        )
    return Config.from_toml_text(str(text), source="the Dataset's config attribute")


def competing_clones(ds: xr.Dataset, config: Config | None = None) -> list[str]:
    """The clones of `ds` (its ``clone`` coordinate) that compete: all but the passive ones
    (growth_rate = 0 and death_rate = 0; docs/model.md, Cell types), by `config` or else the
    config stored with `ds` (`stored_config`; for a study the first state point's, whose
    passive clones are those of every point, docs/sweeps.md). Without either, every clone.

    Population fractions (the fitness N_H / N^t, the alive fraction) are taken over these:
    passive cells never grow, divide or die, so they are no part of the competition."""
    names = [str(c) for c in ds["clone"].values] if "clone" in ds.coords else []
    if config is None:
        if not ds.attrs.get("config"):
            return names
        config = stored_config(ds)
    competing = set(config.competing_clones())
    return [n for n in names if n in competing]


def homeostatic_values(
    ds: xr.Dataset,
    t_start: float | None = None,
    block: int = 10,
    *,
    tolerance: float = 0.05,
    t_min: float = 0.0,
    config: Config | None = None,
) -> xr.Dataset:
    r"""Time-averaged homeostatic density, pressures and alive fraction of one run.

    From one run's ``observables.nc`` Dataset (docs/output.md; for a study,
    ``load_study(DIR, "homeostasis").isel(point=p, realisation=r)``) over the samples with
    t >= t_start:

    * ``rho_h`` = mean of `active_density` (alive cells / A; 1/length in 1D, 1/area in 2D),
      the paper's homeostatic density rho^h (Results A, Fig. 3c);
    * ``P_h`` = mean of `backbone_force_alive_mean`, <F_int> over alive cells (force), the
      paper's homeostatic pressure P^h (Results A, Fig. 3d);
    * ``virial_pressure`` = mean of `virial_pressure` (force in 1D, force/length in 2D);
    * ``alive_fraction`` = mean of N_alive / N_interacting (sums over the competing clones,
      `competing_clones`, of `count_alive` and `count_interacting`; dimensionless), with
      ``alive_fraction_theory`` = 1 / (1 + k_death / k_deg(E)) (paper Eq. activedensity,
      `turnover.analysis.active_fraction`) for the E, k_death and T_deg of each clone
      (``clone`` dimension; a clone's own values where it has them, docs/model.md, Cell
      types).

    ``rho_h`` and the pressures are those of the whole domain, passive cells included.

    Each mean has a ``*_err`` standard error from `block_average` with `block` samples per
    block. When `t_start` is None it is `plateau_start` of N_total(t) over t >= `t_min` with
    `tolerance`; if no plateau is found, or it leaves fewer than two blocks (noisy small
    systems), the final half of those samples is used and the attribute ``plateau_detected``
    is False.

    Args:
        ds: one run's observables (dims time, clone).
        t_start: start of the average (time unit); None to detect the plateau.
        block: samples per block for the error bars.
        tolerance: relative tolerance of the plateau detector.
        t_min: earliest time considered by the detector (0 excludes the equilibration, which
            uses another E; docs/model.md).
        config: the run's config, whose model and clone parameters (k_death, T_deg, s) give
            the theory value and the competing clones; None: the config stored with `ds`
            (`stored_config`).

    Returns:
        A Dataset with the variables above and attributes ``t_start``, ``block``,
        ``n_samples`` and ``plateau_detected``.
    """
    plateau_detected = True
    model = (
        config if config is not None else (stored_config(ds) if ds.attrs.get("config") else None)
    )
    pick = {"clone": competing_clones(ds, model)} if "clone" in ds.coords else {}
    if t_start is None:
        total = ds["count_total"].sel(pick).sum("clone").sel(time=slice(t_min, None))
        t_start = plateau_start(total, tolerance=tolerance)
        times = total["time"].values
        if math.isnan(t_start) or np.count_nonzero(times >= t_start) < 2 * block:
            plateau_detected = False
            t_start = float(times[times.size // 2]) if times.size else t_min
    window = ds.sel(time=slice(t_start, None))
    interacting = window["count_interacting"].sel(pick).sum("clone").astype(np.float64)
    alive = window["count_alive"].sel(pick).sum("clone")
    alive_fraction = alive / interacting.where(interacting > 0)
    series = {
        "rho_h": window["active_density"],
        "P_h": window["backbone_force_alive_mean"],
        "virial_pressure": window["virial_pressure"],
        "alive_fraction": alive_fraction,
    }
    units = {
        "rho_h": "1/length (1D) or 1/area (2D)",
        "P_h": "force",
        "virial_pressure": "force (1D) or force/length (2D)",
        "alive_fraction": "1",
    }
    out = xr.Dataset()
    for name, values in series.items():
        mean, err = block_average(values, block, dim="time")
        out[name] = mean.assign_attrs(units=units[name])
        out[f"{name}_err"] = err.assign_attrs(units=units[name])
    if "degradation_factor" in ds.coords or "degradation_factor" in ds:
        e = ds["degradation_factor"]
        model = model if model is not None else stored_config(ds)
        if "clone" in e.dims:
            # each clone with its own k_death and T_deg (docs/model.md, Cell types)
            names = [c["name"] for c in model.clones]
            columns = []
            for c in e["clone"].values:
                column = e.sel(clone=[c])
                own = str(c) if str(c) in names else None
                fraction = active_fraction(column.values, config=model, clone=own)
                columns.append(column.copy(data=np.asarray(fraction, dtype=np.float64)))
            theory = xr.concat(columns, "clone")
        else:
            values = active_fraction(np.asarray(e.values), config=model)
            theory = xr.DataArray(
                np.asarray(values, dtype=np.float64).reshape(e.shape), dims=e.dims, coords=e.coords
            )
        out["alive_fraction_theory"] = theory.assign_attrs(units="1")
    out.attrs.update(
        t_start=float(t_start),
        block=int(block),
        n_samples=int(window.sizes["time"]),
        plateau_detected=int(plateau_detected),
    )
    return out
