"""Ensemble statistics over realisations, shared by the study-level analyses.

* `ensemble`: mean, standard error and count over the realisations at each remaining index.
* `time_average`: a time average per run, then the ensemble mean; the error is the spread over
  realisations when there are two or more, else the block-average error of the single run.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from turnover.analysis.homeostasis import block_average

__all__ = ["ensemble", "time_average"]


def ensemble(values: xr.DataArray, dim: str = "realisation") -> xr.Dataset:
    r"""Mean, standard error and count of `values` over `dim`, skipping NaN.

    .. math:: \bar v = \frac1n \sum_r v_r, \qquad \sigma_{\bar v} = s_v / \sqrt n,

    s_v the sample standard deviation (ddof = 1); the error is NaN for n < 2. Without `dim`
    the mean is the value itself and the error NaN. Units: those of `values`.

    Returns:
        A Dataset with ``mean``, ``err`` and ``n`` over the remaining dimensions.
    """
    if dim not in values.dims:
        n = values.notnull().astype(np.int64)
        return xr.Dataset({"mean": values, "err": xr.full_like(values, np.nan, float), "n": n})
    n = values.notnull().sum(dim)
    # dividing by NaN (not by 0) where n is too small: NaN without a warning, also in dask
    mean = values.sum(dim, skipna=True) / n.where(n > 0)
    squares = ((values - mean) ** 2).sum(dim, skipna=True)
    err = np.sqrt(squares / (n - 1).where(n >= 2) / n.where(n >= 2))
    return xr.Dataset({"mean": mean, "err": err, "n": n})


def time_average(
    values: xr.DataArray, t_start: float, dim: str = "realisation", block: int = 10
) -> xr.Dataset:
    r"""Time average over t >= `t_start` per run, then `ensemble` over `dim`.

    With one realisation (or without `dim`) the error is the `block_average` standard error of
    that run's series (`block` samples per block), so a single homeostasis run still gets an
    error bar; with two or more it is the standard error over the realisations.

    Returns:
        A Dataset with ``mean``, ``err`` and ``n`` (realisations with a value), without time.
    """
    window = values.sel(time=slice(t_start, None))
    with np.errstate(all="ignore"):
        per_run = window.mean("time", skipna=True)
    out = ensemble(per_run, dim)
    single = out["n"] < 2
    if bool(single.any()):
        _, err = block_average(window, block, dim="time")
        if dim in err.dims:
            err = err.where(per_run.notnull()).max(dim, skipna=True)
        out["err"] = out["err"].where(~single, err)
    return out
