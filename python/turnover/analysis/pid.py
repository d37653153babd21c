r"""Partial information decomposition (PID) of two sources about one target, Williams-Beer I_min.

For sources S1, S2 and target T with joint distribution p(s1, s2, t):

.. math::

    \mathrm{Red} &= \sum_t p(t)\,\min_{i\in\{1,2\}} \sum_{s_i} p(s_i|t)
        \log\frac{p(s_i, t)}{p(s_i)\,p(t)} \quad(\text{method "wb"}),
        \qquad \mathrm{Red} = \min(I_1, I_2)\quad(\text{"mmi"}),\\
    U_i &= I(S_i;T) - \mathrm{Red},\qquad
    \mathrm{Syn} = I(S_1,S_2;T) - I(S_1;T) - I(S_2;T) + \mathrm{Red},

so Red + U_i = I(S_i;T) and Red + U1 + U2 + Syn = I(S1,S2;T). Williams & Beer 2010,
arXiv:1004.2515; the implementation follows InformationMeasures.jl 0.3.1
``get_partial_information_decomposition`` (docs/pid.md, Estimator): plug-in (maximum-likelihood)
probabilities, logarithms in ``base`` (2: bits), 0 log 0 = 0, and negative round-off in any
quantity set to 0. `pid` takes samples and bins them (`turnover.analysis.discretize`);
`pid_from_pmf` takes a probability table.

The plug-in estimate is strongly biased upwards at small n, synergy most (docs/pid.md, Bias), so
report it with `turnover.analysis.pid_baselines` (permutation null, bootstrap, bin sweep).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from turnover._core import __version__
from turnover.analysis.discretize import (
    BINNING_CONVENTIONS,
    MODES,
    Mode,
    as_samples,
    check_bins,
    discretize,
    root_n_bins,
)

__all__ = ["ATOMS", "METHODS", "Method", "PIDResult", "bin_samples", "pid", "pid_from_pmf"]

Method = Literal["wb", "mmi"]
METHODS: tuple[str, ...] = ("wb", "mmi")
#: The information quantities of a `PIDResult`, in the order of `PIDResult.atoms`.
ATOMS: tuple[str, ...] = ("redundancy", "unique1", "unique2", "synergy", "mi1", "mi2", "mi_joint")

# Round-off below zero is set to 0, as Julia does for the unique and synergy atoms; anything
# more negative than this cannot come from WB or MMI and is a bug.
_NEGATIVE_BUG = -1e-9


@dataclass(frozen=True)
class PIDResult:
    """One partial information decomposition, in units of ``log(base)`` (bits for base 2).

    Attributes:
        redundancy: Red, information about T that both sources carry (I_min or MMI).
        unique1: U1 = I(S1;T) - Red.
        unique2: U2 = I(S2;T) - Red.
        synergy: Syn = I(S1,S2;T) - I(S1;T) - I(S2;T) + Red.
        mi1: I(S1;T).
        mi2: I(S2;T).
        mi_joint: I(S1,S2;T).
        target_entropy: H(T) of the binned target; 0 means nothing can be explained.
        n: number of samples; None for `pid_from_pmf`.
        n_bins: bins actually used for (S1, S2, T), after the bin rule, constant variables and
            Bayesian blocks.
        occupied_cells: cells of the n_bins[0] x n_bins[1] x n_bins[2] table with p > 0.
        mode: the binning mode (``"pmf"`` for `pid_from_pmf`).
        binning: the binning convention in words (`BINNING_CONVENTIONS`).
        method: ``"wb"`` (Williams-Beer I_min) or ``"mmi"`` (minimum mutual information).
        estimator: ``"maximum_likelihood"`` (plug-in), the only estimator offered.
        base: logarithm base.
        sample: what one sample is, as given by the caller (e.g. "one per non-neutral clone
            pair; target: ensemble-mean N_H/N^t at t = 1000").
        version: turnover version that computed it.
    """

    redundancy: float
    unique1: float
    unique2: float
    synergy: float
    mi1: float
    mi2: float
    mi_joint: float
    target_entropy: float
    n: int | None
    n_bins: tuple[int, int, int]
    occupied_cells: int
    mode: str
    binning: str
    method: str
    estimator: str
    base: float
    sample: str
    version: str

    @property
    def total_cells(self) -> int:
        """Cells of the joint table, n_bins[0] * n_bins[1] * n_bins[2]."""
        return math.prod(self.n_bins)

    def atoms(self) -> dict[str, float]:
        """The seven information quantities of `ATOMS`, by name."""
        return {name: getattr(self, name) for name in ATOMS}

    def as_dict(self) -> dict[str, object]:
        """Every field, for saving (e.g. as JSON or netCDF attributes)."""
        return dataclasses.asdict(self)

    def as_julia_dict(self) -> dict[str, float]:
        """The atoms under InformationMeasures.jl's keys."""
        return {
            "redundancy": self.redundancy,
            "unique_1": self.unique1,
            "unique_2": self.unique2,
            "synergy": self.synergy,
        }


def _check_method(method: str) -> None:
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; use one of {', '.join(METHODS)}")


def _check_base(base: float) -> float:
    base = float(base)
    if not (math.isfinite(base) and base > 1.0):
        raise ValueError(f"base must be finite and > 1 (2 gives bits), got {base}")
    return base


def _entropy(p: np.ndarray) -> float:
    """-sum p ln p over p > 0, in nats."""
    p = p[p > 0]
    return float(-np.sum(p * np.log(p)))


def _probabilities(
    codes: np.ndarray, weight: np.ndarray, total: float
) -> tuple[np.ndarray, np.ndarray]:
    """The distinct cell codes and their probabilities, sum(weight in cell) / total."""
    cells, inverse = np.unique(codes, return_inverse=True)
    return cells, np.bincount(inverse, weights=weight) / total


def _specific_information(
    source: np.ndarray,
    target: np.ndarray,
    weight: np.ndarray,
    total: float,
    p_source: np.ndarray,
    p_target: np.ndarray,
) -> tuple[np.ndarray, float]:
    """I(T=t; S) = sum_s p(s|t) ln[p(s,t) / (p(s) p(t))] for every target bin t, and H(S, T),
    in nats, from the occupied (s, t) cells only."""
    n_target = len(p_target)
    cells, p_joint = _probabilities(source * n_target + target, weight, total)
    s, t = np.divmod(cells, n_target)
    terms = (p_joint / p_target[t]) * np.log(p_joint / (p_source[s] * p_target[t]))
    return np.bincount(t, weights=terms, minlength=n_target), _entropy(p_joint)


def decompose(
    ids: tuple[np.ndarray, np.ndarray, np.ndarray],
    weight: np.ndarray,
    n_bins: tuple[int, int, int],
    method: str,
    base: float,
) -> tuple[dict[str, float], float, int]:
    """The seven quantities of `ATOMS` in units of log(base), H(T) and the occupied cells.

    The joint table is never built: ids (one entry per sample or table cell, repeats allowed)
    and weights (counts or probabilities, any positive total) are grouped into the occupied
    cells, so the cost is O(n log n) whatever the number of bins.
    """
    i1, i2, it = ids
    b1, b2, bt = n_bins
    if b1 * b2 * bt >= 2**63:
        raise ValueError(f"a {b1} x {b2} x {bt} table has too many cells to index in int64")
    total = float(weight.sum())
    p1 = np.bincount(i1, weights=weight, minlength=b1) / total
    p2 = np.bincount(i2, weights=weight, minlength=b2) / total
    pt = np.bincount(it, weights=weight, minlength=bt) / total
    spec1, h1t = _specific_information(i1, it, weight, total, p1, pt)
    spec2, h2t = _specific_information(i2, it, weight, total, p2, pt)
    _, p12 = _probabilities(i1 * b2 + i2, weight, total)
    cells, p12t = _probabilities((i1 * b2 + i2) * bt + it, weight, total)
    h1, h2, ht = _entropy(p1), _entropy(p2), _entropy(pt)
    h12, h12t = _entropy(p12), _entropy(p12t)

    mi1 = h1 + ht - h1t
    mi2 = h2 + ht - h2t
    mi_joint = h12 + ht - h12t
    # Williams-Beer: the p(t)-weighted minimum of the specific informations; MMI: min(I1, I2)
    wb = float(np.sum(pt * np.minimum(spec1, spec2)))
    redundancy = min(mi1, mi2) if method == "mmi" else wb
    raw = {
        "redundancy": redundancy,
        "unique1": mi1 - redundancy,
        "unique2": mi2 - redundancy,
        "synergy": mi_joint - mi1 - mi2 + redundancy,
        "mi1": mi1,
        "mi2": mi2,
        "mi_joint": mi_joint,
    }
    scale = math.log(base)
    atoms = {}
    for name, value in raw.items():
        value /= scale
        if value < _NEGATIVE_BUG:
            raise AssertionError(f"PID {name} = {value:.3e} < 0: a bug, please report it")
        atoms[name] = max(value, 0.0)
    return atoms, ht / scale, len(cells)


def bin_samples(
    source1: ArrayLike,
    source2: ArrayLike,
    target: ArrayLike,
    bins: int | tuple[int, int, int] | None = None,
    mode: Mode = "uniform_width",
) -> tuple[tuple[np.ndarray, np.ndarray, np.ndarray], tuple[int, int, int]]:
    """Validate three samples and bin each on its own range (see `pid` for the arguments).

    Returns:
        The bin ids of (S1, S2, T) and the bins used for each.
    """
    names = ("source1", "source2", "target")
    samples = [
        as_samples(v, name) for v, name in zip((source1, source2, target), names, strict=True)
    ]
    lengths = {len(x) for x in samples}
    if len(lengths) != 1:
        shown = ", ".join(f"{name} {len(x)}" for name, x in zip(names, samples, strict=True))
        raise ValueError(f"source1, source2 and target must have equal lengths, got {shown}")
    if mode not in MODES:
        raise ValueError(f"unknown mode {mode!r}; use one of {', '.join(MODES)}")
    n = len(samples[0])
    if bins is None:
        per_variable = (root_n_bins(n),) * 3
    elif isinstance(bins, tuple):
        if len(bins) != 3:
            raise ValueError(f"bins as a tuple needs 3 counts (S1, S2, T), got {bins!r}")
        per_variable = tuple(check_bins(b) for b in bins)
    else:
        per_variable = (check_bins(bins),) * 3
    binned = [discretize(x, mode, k) for x, k in zip(samples, per_variable, strict=True)]
    ids = (binned[0].ids, binned[1].ids, binned[2].ids)
    return ids, (binned[0].n_bins, binned[1].n_bins, binned[2].n_bins)


def pid(
    source1: ArrayLike,
    source2: ArrayLike,
    target: ArrayLike,
    *,
    bins: int | tuple[int, int, int] | None = None,
    mode: Mode = "uniform_width",
    method: Method = "wb",
    estimator: str = "maximum_likelihood",
    base: float = 2.0,
    sample: str = "",
) -> PIDResult:
    """PID of samples: bin each variable, count the joint table, decompose (module docstring).

    Equivalent to InformationMeasures.jl 0.3.1
    ``get_partial_information_decomposition(source1, source2, target; mode, number_of_bins=bins)``
    with the default estimator and base: the target is the *third* argument (docs/pid.md,
    Estimator).

    Args:
        source1: S1, 1-D finite samples (e.g. Delta rho_h per clone pair).
        source2: S2, same length (e.g. Delta P_h).
        target: T, same length (e.g. N_H/N^t at one time).
        bins: bins per variable for ``"uniform_width"`` and ``"quantile"``: None gives
            round(sqrt(n)) for all three (Julia's rule), an int k gives k for all three, a
            3-tuple sets (S1, S2, T) separately. Ignored by ``"bayesian_blocks"`` and
            ``"discrete"``.
        mode: binning, see `turnover.analysis.discretize` (``"uniform_width"``,
            ``"bayesian_blocks"``, ``"quantile"``, ``"discrete"``).
        method: ``"wb"`` (Williams-Beer I_min, as Julia) or ``"mmi"`` (Red = min(I1, I2)).
        estimator: ``"maximum_likelihood"`` only. Julia's ``"miller_madow"`` equals it inside
            the PID, and its ``"dirichlet"`` and ``"shrinkage"`` add pseudo-counts over the
            whole table; they are not offered (docs/pid.md, Estimator).
        base: logarithm base; 2 gives bits.
        sample: what one sample is, recorded in the result.

    Returns:
        The atoms, the mutual informations, H(T), n, the bins used and the definition.

    Raises:
        ValueError: unequal lengths, no samples, NaN or infinite values, a bin count that is not
            an int >= 1, an unknown mode, method or estimator, or a bad base.
    """
    _check_method(method)
    if estimator != "maximum_likelihood":
        raise ValueError(
            f"unknown estimator {estimator!r}; only 'maximum_likelihood' (plug-in) is offered"
        )
    base = _check_base(base)
    ids, n_bins = bin_samples(source1, source2, target, bins, mode)
    atoms, target_entropy, occupied = decompose(ids, np.ones(len(ids[0])), n_bins, method, base)
    return PIDResult(
        **atoms,
        target_entropy=target_entropy,
        n=len(ids[0]),
        n_bins=n_bins,
        occupied_cells=occupied,
        mode=mode,
        binning=BINNING_CONVENTIONS[mode],
        method=method,
        estimator=estimator,
        base=base,
        sample=sample,
        version=__version__,
    )


def pid_from_pmf(
    pmf: ArrayLike, method: Method = "wb", base: float = 2.0, sample: str = ""
) -> PIDResult:
    """PID of a probability table p[s1, s2, t] (module docstring for the formulas).

    Args:
        pmf: 3-D array of non-negative finite numbers with a positive sum, indexed (S1, S2, T);
            normalised here.
        method: ``"wb"`` or ``"mmi"``.
        base: logarithm base; 2 gives bits.
        sample: what the table describes, recorded in the result.

    Returns:
        The decomposition; ``n`` is None and ``mode`` is ``"pmf"``.
    """
    _check_method(method)
    base = _check_base(base)
    p = np.asarray(pmf, dtype=np.float64)
    if p.ndim != 3:
        raise ValueError(f"pmf must be 3-D (s1, s2, t), got shape {p.shape}")
    if not np.all(np.isfinite(p)) or np.any(p < 0):
        raise ValueError("pmf entries must be finite and >= 0")
    if not p.sum() > 0:
        raise ValueError("pmf must have a positive sum")
    occupied = np.nonzero(p)
    ids = tuple(axis.astype(np.int64) for axis in occupied)
    shape = (p.shape[0], p.shape[1], p.shape[2])
    atoms, target_entropy, n_cells = decompose(ids, p[occupied], shape, method, base)
    return PIDResult(
        **atoms,
        target_entropy=target_entropy,
        n=None,
        n_bins=shape,
        occupied_cells=n_cells,
        mode="pmf",
        binning="given probability table",
        method=method,
        estimator="maximum_likelihood",
        base=base,
        sample=sample,
        version=__version__,
    )
