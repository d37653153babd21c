"""Competition between two clones: fitness over time, the competition matrix, predictor quadrants.

The fitness of clone H in a pair is N_H / N^t, the `fitness` variable of ``observables.nc``
(docs/output.md; dimensionless), with N^t summed over the competing clones: a passive clone
(growth_rate = 0 and death_rate = 0, e.g. a tissue that confines the colony; docs/model.md, Cell
types) is no part of it (`competing_share`). A study (``turnover.load_study``, docs/sweeps.md)
adds the dimensions ``point`` (one per pair, coordinates ``E_H`` and ``E_L``) and ``realisation``.

* `fitness_series`: the ensemble mean and standard error of N_H / N^t over time (paper Fig. 2b).
* `final_fitness`: the same at the final time t_f.
* `competition_matrix`: final fitness arranged by (E_H, E_L) (paper Fig. 3a,b).
* `quadrant_counts`: how many pairs fall in each quadrant of fitness against the difference of a
  homeostatic predictor, Delta rho_h or Delta P_h (paper Fig. 3e,f).
* `competing_mixing`: the interface length per cell and the contact mixing of the competing
  clones (a passive clone's contacts left out).
* `coarsening_series`: the interface length per cell and the contact mixing over time, over all
  runs of a study.

All functions are pure functions of saved data.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike

from turnover.analysis.ensemble import ensemble
from turnover.io.observables import contact_measures

__all__ = [
    "coarsening_series",
    "competing_mixing",
    "competing_share",
    "competition_matrix",
    "final_fitness",
    "fitness_series",
    "quadrant_counts",
]


def competing_share(ds: xr.Dataset, prefix: str = "") -> xr.DataArray:
    r"""Each clone's share of the cells of the competing clones, N_clone / N^t with N^t summed
    over the competing clones only (a passive clone, docs/model.md, Cell types, is left out of
    N^t, and its own share is NaN): the stored ``<prefix>fitness``, which observables.nc holds
    so (`turnover.io.observables.competing_share`, docs/output.md).

    `prefix` picks the variable: ``""`` the whole domain (``fitness``), ``"annulus_"`` or
    ``"region_"`` the disk's local fitness (``annulus_fitness``, ``region_fitness``).

    Returns:
        A DataArray (dimensionless) with the dims of ``<prefix>fitness``.
    """
    return ds[f"{prefix}fitness"]


def _fitness(ds: xr.Dataset | xr.DataArray, clone: str) -> xr.DataArray:
    fitness = competing_share(ds) if isinstance(ds, xr.Dataset) else ds
    if "clone" in fitness.dims:
        fitness = fitness.sel(clone=clone)
    return fitness


def fitness_series(
    ds: xr.Dataset | xr.DataArray, clone: str = "H", dim: str = "realisation"
) -> xr.Dataset:
    r"""Ensemble mean and standard error of a clone's fitness over time.

    .. math::

        \langle f\rangle(t) = \frac1n\sum_{r=1}^n f_r(t), \qquad
        \sigma_{\langle f\rangle}(t) = \frac{s_f(t)}{\sqrt n},

    with f_r = N_clone / N^t of realisation r (dimensionless; N^t over the competing clones,
    `competing_share`), s_f the sample standard deviation
    (ddof = 1) and n the number of realisations with a value (NaN, e.g. an unfinished run of
    ``load_study(..., incomplete=True)``, is skipped). Paper Fig. 2b (N_H / N^t over time).

    Args:
        ds: a Dataset with a ``fitness`` variable (time, clone[, point, realisation, ...]), or
            the fitness DataArray itself.
        clone: the clone whose fitness is taken (``"H"`` in a pair), if there is a ``clone`` dim.
        dim: the ensemble dimension. Without it the mean is the value itself, the error NaN.

    Returns:
        A Dataset with ``mean`` and ``err`` (dimensionless) and ``n`` (count), over the
        remaining dimensions (time, and point for a study).
    """
    return ensemble(_fitness(ds, clone), dim)


def final_fitness(
    ds: xr.Dataset | xr.DataArray,
    clone: str = "H",
    dim: str = "realisation",
    time: float | None = None,
) -> xr.Dataset:
    r"""Ensemble mean and standard error of a clone's fitness N_clone / N^t at t_f.

    As `fitness_series` (same formula), at the last observation time (``time=None``) or at the
    observation nearest to `time`. Per realisation the last value that is not NaN is taken when
    ``time`` is None, so state points padded with NaN to a common time axis
    (docs/sweeps.md) give their own final value. Paper Fig. 3a,b (the competition matrix).

    Args:
        ds: as for `fitness_series`.
        clone: the clone, ``"H"`` in a pair.
        dim: the ensemble dimension.
        time: t_f (time unit), or None for each run's last observation.

    Returns:
        A Dataset with ``mean``, ``err`` (dimensionless) and ``n``, without the time dimension.
    """
    fitness = _fitness(ds, clone)
    if time is None:
        n_time = fitness.sizes["time"]
        index = xr.DataArray(np.arange(n_time), dims="time")
        last = index.where(fitness.notnull()).max("time").fillna(n_time - 1)
        last = last.astype(np.int64).load()  # a dask indexer cannot index
        final = fitness.isel(time=last, drop=True)
    else:
        final = fitness.sel(time=time, method="nearest", drop=True)
        final = final.drop_vars("time", errors="ignore")
    return ensemble(final, dim)


def competition_matrix(
    values: ArrayLike | xr.DataArray,
    e_high: ArrayLike | None = None,
    e_low: ArrayLike | None = None,
) -> xr.DataArray:
    r"""Arrange one value per pair into a matrix indexed by (E_H, E_L).

    Entry (E_H, E_L) is the value of the pair with those degradation factors (typically the
    ensemble-mean final fitness N_H / N^t at t_f, dimensionless; paper Fig. 3a,b), NaN where
    the study has no such pair. Rows and columns are the sorted distinct E_H and E_L; +/-inf
    are allowed. The neutral diagonal E_H = E_L is wherever the two coordinates coincide.

    Args:
        values: one value per pair, 1D. A DataArray over ``point`` with coordinates ``E_H`` and
            ``E_L`` (as from `final_fitness` on a study) supplies them.
        e_high: E_H of each pair (dimensionless); default the ``E_H`` coordinate of `values`.
        e_low: E_L of each pair; default the ``E_L`` coordinate of `values`.

    Returns:
        A 2D DataArray with dims (``E_H``, ``E_L``).

    Raises:
        ValueError: on mismatched lengths or a pair that appears twice.
    """
    if e_high is None or e_low is None:
        if not isinstance(values, xr.DataArray):
            raise ValueError("e_high and e_low are required unless values is a DataArray")
        e_high = values["E_H"].values if e_high is None else e_high
        e_low = values["E_L"].values if e_low is None else e_low
    v = np.asarray(values, dtype=np.float64).ravel()
    hi = np.asarray(e_high, dtype=np.float64).ravel()
    lo = np.asarray(e_low, dtype=np.float64).ravel()
    if not (v.size == hi.size == lo.size):
        raise ValueError(f"lengths differ: values {v.size}, e_high {hi.size}, e_low {lo.size}")
    rows, columns = np.unique(hi), np.unique(lo)
    matrix = np.full((rows.size, columns.size), np.nan)
    filled = np.zeros(matrix.shape, dtype=bool)
    for value, h, low in zip(v, hi, lo, strict=True):
        i, j = int(np.searchsorted(rows, h)), int(np.searchsorted(columns, low))
        if filled[i, j]:
            raise ValueError(f"pair (E_H={h:g}, E_L={low:g}) appears more than once")
        matrix[i, j], filled[i, j] = value, True
    name = values.name if isinstance(values, xr.DataArray) else None
    return xr.DataArray(
        matrix, dims=("E_H", "E_L"), coords={"E_H": rows, "E_L": columns}, name=name
    )


def quadrant_counts(
    fitness: ArrayLike, d_rho: ArrayLike, d_p: ArrayLike, neutral: float = 0.5
) -> xr.DataArray:
    r"""Count pairs in the four quadrants of fitness against each predictor.

    For each predictor Delta = Delta rho_h = rho_h(E_H) - rho_h(E_L) (1/length or 1/area) and
    Delta = Delta P_h = P_h(E_H) - P_h(E_L) (force), a pair falls in quadrant
    (fitness side, predictor sign) with side ``above`` if f > `neutral` and ``below`` if
    f < `neutral`, sign ``positive`` if Delta > 0 and ``negative`` if Delta < 0, f = N_H / N^t
    at t_f. A predictor that predicts the winner puts the pairs in (above, positive) and
    (below, negative). Pairs with f = neutral, Delta = 0 or a NaN are counted in no quadrant.
    Paper Fig. 3e,f.

    Args:
        fitness: f of each pair (dimensionless).
        d_rho: Delta rho_h of each pair.
        d_p: Delta P_h of each pair.
        neutral: the fitness of no advantage (0.5).

    Returns:
        Integer counts with dims (``predictor``: d_rho, d_p; ``fitness``: above, below;
        ``sign``: positive, negative), and the attribute ``n`` (pairs given).
    """
    f = np.asarray(fitness, dtype=np.float64).ravel()
    counts = np.zeros((2, 2, 2), dtype=np.int64)
    for k, delta in enumerate((d_rho, d_p)):
        d = np.asarray(delta, dtype=np.float64).ravel()
        if d.shape != f.shape:
            raise ValueError(f"predictor {k} has {d.size} values, fitness {f.size}")
        for i, side in enumerate((f > neutral, f < neutral)):
            for j, sign in enumerate((d > 0, d < 0)):
                counts[k, i, j] = int(np.count_nonzero(side & sign))
    return xr.DataArray(
        counts,
        dims=("predictor", "fitness", "sign"),
        coords={
            "predictor": ["d_rho", "d_p"],
            "fitness": ["above", "below"],
            "sign": ["positive", "negative"],
        },
        name="quadrant_counts",
        attrs={"n": int(f.size), "neutral": float(neutral)},
    )


def competing_mixing(ds: xr.Dataset, clones: list[str] | None = None) -> xr.Dataset:
    r"""The interface length per cell and the contact mixing of the competing clones (or of
    `clones`).

    With C_kl the contacting node pairs between alive cells of clones k and l (``contacts``,
    symmetric) and N_k the alive cells (``count_alive``), both restricted to the clones:

    .. math::

        u = \sum_{k<l} C_{kl}, \qquad a = \sum_{k\le l} C_{kl}, \qquad
        \text{interface} = u / \sum_k N_k, \qquad
        \text{mixing} = \frac{u / a}{1 - \sum_k x_k^2},\ x_k = N_k / \sum_l N_l,

    the definitions of ``interface_per_cell`` and ``contact_mixing`` (docs/output.md;
    `turnover.io.observables.contact_measures`). observables.nc holds them over the competing
    clones (a contact with a passive clone, docs/model.md, Cell types, is no interface), so
    without `clones` these are the stored variables; with `clones` they are computed from
    ``contacts`` over those clones. NaN where a denominator is 0.

    Returns:
        A Dataset with ``interface_per_cell`` and ``contact_mixing`` (dimensionless) over the
        dims of the stored ones.
    """
    stored = ds[["interface_per_cell", "contact_mixing"]]
    if clones is None:
        return stored  # observables.nc holds them over the competing clones
    names = [str(c) for c in ds["clone"].values]
    mask = np.array([name in clones for name in names])
    contacts = ds["contacts"].transpose(..., "clone", "clone_other")
    alive = ds["count_alive"].transpose(..., "clone")
    interface, mixing = contact_measures(contacts.values, alive.values, mask)
    dims = contacts.dims[:-2]
    attrs = {"competing": ", ".join(n for n in names if n in clones)}
    return xr.Dataset(
        {
            "interface_per_cell": xr.DataArray(
                interface,
                dims=dims,
                coords={d: contacts.coords[d] for d in dims if d in contacts.coords},
            ).assign_attrs(stored["interface_per_cell"].attrs, **attrs),
            "contact_mixing": xr.DataArray(
                mixing,
                dims=dims,
                coords={d: contacts.coords[d] for d in dims if d in contacts.coords},
            ).assign_attrs(stored["contact_mixing"].attrs, **attrs),
        }
    )


def coarsening_series(competition: xr.Dataset) -> xr.Dataset | None:
    """Coarsening of the clone domains over time: the mean and standard error, over every run
    of the study (all pairs and realisations together, `ensemble`), of the interface length
    per cell (`interface_per_cell`, length) and the contact mixing (`contact_mixing`,
    dimensionless) of docs/output.md, over the competing clones (`competing_mixing`).

    Returns:
        A Dataset over time with ``interface_mean``, ``interface_err``, ``mixing_mean`` and
        ``mixing_err``, computed; None for runs without contact counts (observables of
        turnover < 0.2).
    """
    if "interface_per_cell" not in competition:
        return None
    runs = competing_mixing(competition).stack(run=("point", "realisation"))
    interface = ensemble(runs["interface_per_cell"], "run")
    mixing = ensemble(runs["contact_mixing"], "run")
    return xr.Dataset(
        {
            "interface_mean": interface["mean"],
            "interface_err": interface["err"],
            "mixing_mean": mixing["mean"],
            "mixing_err": mixing["err"],
        }
    ).compute()
