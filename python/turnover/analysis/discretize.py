"""Binning of continuous samples into integer ids, with the conventions of InformationMeasures.jl.

Each variable is binned on its own [min, max] range (marginal binning), as
InformationMeasures.jl `discretize_values` does (docs/pid.md, Discretisation). A constant
variable gets one bin in every mode. Ids are 0-based (Julia's are 1-based).

Modes:

* ``"uniform_width"`` (the Julia default; Discretizers.jl ``DiscretizeUniformWidth`` and
  ``LinearDiscretizer``): k bins of equal width; see `uniform_width_edges` and `encode`.
* ``"bayesian_blocks"`` (the NetworkInference.jl / PIDC default): Discretizers.jl's port of the
  old astroML algorithm, see `bayesian_blocks_edges`. Not astropy's (docs/pid.md, Discretisation).
* ``"quantile"``: k bins of equal counts, edges at the sample quantiles i/k (numpy's default
  linear interpolation). A sensitivity variant (docs/pid.md, Bias), not a port of Julia's
  ``"uniform_count"``, which is broken there (docs/pid.md, Discretisation).
* ``"discrete"``: every distinct value is its own bin, for categorical data and exact tests.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "BINNING_CONVENTIONS",
    "MODES",
    "Discretization",
    "Mode",
    "bayesian_blocks_edges",
    "discretize",
    "encode",
    "root_n_bins",
    "uniform_width_edges",
]

Mode = Literal["uniform_width", "bayesian_blocks", "quantile", "discrete"]
MODES: tuple[str, ...] = ("uniform_width", "bayesian_blocks", "quantile", "discrete")

#: What each mode does, in words, recorded with every result (docs/pid.md, What a result records).
BINNING_CONVENTIONS: dict[str, str] = {
    "uniform_width": (
        "per variable on its own [min, max]: k equal-width bins, edges lo + i (hi - lo)/k "
        "correctly rounded (<= 1 ulp from Julia's range); a value on an interior edge goes to "
        "the upper bin, the last bin is closed; a constant variable gets 1 bin "
        "(InformationMeasures.jl 0.3.1 / Discretizers.jl 3.2.4 'uniform_width')"
    ),
    "bayesian_blocks": (
        "per variable: Bayesian blocks, Discretizers.jl 3.2.4 variant (events fitness, p0 = 0.05, "
        "prior at the running cell count K, ties as counts); edges: min, chosen midpoints "
        "between sorted distinct values, max; a value on an interior edge goes to the upper "
        "bin, the last bin is closed; a constant variable gets 1 bin"
    ),
    "quantile": (
        "per variable: k bins with edges at the sample quantiles i/k (numpy linear "
        "interpolation); a value on an interior edge goes to the upper bin, the last bin is "
        "closed; a constant variable gets 1 bin"
    ),
    "discrete": "every distinct value is its own bin",
}


class Discretization(NamedTuple):
    """The bins of one variable.

    Attributes:
        ids: bin id of each sample, int64 in [0, n_bins).
        n_bins: number of bins used (empty bins included; 1 for a constant variable).
        edges: the n_bins + 1 bin edges, in the unit of the data; in mode ``"discrete"`` the
            n_bins distinct values instead.
    """

    ids: np.ndarray
    n_bins: int
    edges: np.ndarray


def as_samples(values: ArrayLike, name: str = "values") -> np.ndarray:
    """``values`` as a 1-D float64 array of at least one finite number, or ValueError."""
    x = np.asarray(values, dtype=np.float64)
    if x.ndim != 1:
        raise ValueError(f"{name} must be 1-D, got shape {x.shape}")
    if x.size == 0:
        raise ValueError(f"{name} is empty; at least one sample is needed")
    if not np.all(np.isfinite(x)):
        bad = int(np.flatnonzero(~np.isfinite(x))[0])
        raise ValueError(f"{name} must be finite, but {name}[{bad}] = {x[bad]}")
    return x


def check_bins(bins: object) -> int:
    """``bins`` as an int >= 1, or ValueError (bool and non-integral numbers are refused)."""
    if isinstance(bins, (bool, np.bool_)) or not isinstance(bins, (int, np.integer)):
        raise ValueError(f"a bin count must be an int >= 1, got {bins!r}")
    if bins < 1:
        raise ValueError(f"a bin count must be >= 1, got {bins}")
    return int(bins)


def root_n_bins(n: int) -> int:
    """The default bin count round(sqrt(n)), InformationMeasures.jl ``get_root_n``.

    sqrt(n) is never exactly x.5 for an integer n, so the rounding has no ties
    (docs/pid.md, Discretisation). Examples: 9 -> 3, 36 -> 6, 100 -> 10, 1000 -> 32.
    """
    return round(math.sqrt(n))


def uniform_width_edges(lo: float, hi: float, n_bins: int) -> np.ndarray:
    """The n_bins + 1 edges lo + i (hi - lo)/n_bins, i = 0..n_bins, each correctly rounded.

    Julia's ``range(lo, stop=hi, length=n_bins+1)`` (Discretizers.jl
    ``disc_uniformwidth.jl``) computes the same points in extended precision after lifting the
    end points to small rationals; these edges agree with it to 1 ulp, which matters only for
    data lying exactly on an edge (docs/pid.md, Discretisation). Exact rational arithmetic
    makes the edges scale exactly with the data under multiplication by a power of two.
    """
    n_bins = check_bins(n_bins)
    a, b = Fraction(lo), Fraction(hi)
    return np.array([float(a + (b - a) * i / n_bins) for i in range(n_bins + 1)])


def encode(values: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Bin id of each value: a for edges[a] <= v < edges[a+1], the last bin closed.

    Values outside the edges go to the nearest bin, as Discretizers.jl ``LinearDiscretizer``
    with ``force_outliers_to_closest = true`` (docs/pid.md, Discretisation).
    """
    ids = np.searchsorted(edges, values, side="right") - 1
    return np.clip(ids, 0, len(edges) - 2).astype(np.int64)


def bayesian_blocks_edges(values: ArrayLike) -> np.ndarray:
    r"""Bayesian-block edges of 1-D data, the Discretizers.jl variant (docs/pid.md, Discretisation).

    Dynamic programming over the cells between sorted distinct values (repeated values are
    counts): the best partition of the first K cells maximises the sum over blocks of the
    events fitness N_b ln(N_b / width_b) (Scargle et al. 2013, ApJ 764:167, Eq. 19) minus, per
    block, the prior 4 - ln(73.53 p0 K^{-0.478}) with p0 = 0.05 and K the number of cells
    processed so far. astropy (since PR #4301) evaluates this prior at the total count instead
    and gives different edges (e.g. [1, 5, 30] for [6, 2, 30, 4, 1, 1], where this gives
    [1, 1.5, 30]).

    Translated from Discretizers.jl 3.2.4 ``src/disc_bayesianblocks.jl`` (MIT, (c) 2015 Tim
    Wheeler; Bayesian blocks by M. P. H. Stumpf and T. Chan after J. Vanderplas' astroML code).

    Args:
        values: data with at least two distinct values (a constant variable has one bin and is
            handled by `discretize`).

    Returns:
        The edges, increasing: the minimum, the chosen midpoints, the maximum.
    """
    distinct, counts = np.unique(np.asarray(values, dtype=np.float64), return_counts=True)
    n = len(distinct)
    if n < 2:
        raise ValueError("Bayesian blocks need at least two distinct values")
    edges = np.concatenate(([distinct[0]], 0.5 * (distinct[:-1] + distinct[1:]), [distinct[-1]]))
    block_length = distinct[-1] - edges
    count = np.zeros(n)
    best = np.zeros(n)
    last = np.zeros(n, dtype=np.int64)
    for k in range(1, n + 1):
        widths = block_length[:k] - block_length[k]
        count[:k] += counts[k - 1]
        fit = count[:k] * np.log(count[:k] / widths)
        fit -= 4.0 - np.log(73.53 * 0.05 * k**-0.478)
        fit[1:] += best[: k - 1]
        i_max = int(np.argmax(fit))
        last[k - 1] = i_max
        best[k - 1] = fit[i_max]
    change_points = []
    index = n
    while True:
        change_points.append(index)
        if index == 0:
            break
        index = int(last[index - 1])
    return edges[np.array(change_points[::-1])]


def discretize(
    values: ArrayLike, mode: Mode = "uniform_width", bins: int | None = None
) -> Discretization:
    """Bin one variable.

    Args:
        values: 1-D finite samples.
        mode: ``"uniform_width"``, ``"bayesian_blocks"``, ``"quantile"`` or ``"discrete"``
            (see the module docstring).
        bins: bin count for ``"uniform_width"`` and ``"quantile"``; None gives round(sqrt(n)).
            Ignored by ``"bayesian_blocks"`` and ``"discrete"``.

    Returns:
        The ids, the number of bins and the edges. A constant variable gets all ids 0, one bin
        and edges [v, v] in every mode.
    """
    x = as_samples(values)
    if mode not in MODES:
        raise ValueError(f"unknown mode {mode!r}; use one of {', '.join(MODES)}")
    n_bins = root_n_bins(len(x)) if bins is None else check_bins(bins)
    lo, hi = float(x.min()), float(x.max())
    if lo == hi:
        return Discretization(np.zeros(len(x), dtype=np.int64), 1, np.array([lo, hi]))
    if mode == "discrete":
        distinct, ids = np.unique(x, return_inverse=True)
        return Discretization(ids.astype(np.int64), len(distinct), distinct)
    if mode == "uniform_width":
        edges = uniform_width_edges(lo, hi, n_bins)
    elif mode == "quantile":
        edges = np.quantile(x, np.arange(n_bins + 1) / n_bins)
    else:
        edges = bayesian_blocks_edges(x)
    return Discretization(encode(x, edges), len(edges) - 1, edges)
