"""Baselines that every plug-in PID must be shown with: a permutation null, a cluster bootstrap
and a sweep over bin counts (docs/pid.md, Baselines).

The plug-in PID of independent variables is far from zero at the sample sizes of the paper
(about 1 bit of synergy for n = 36 with round(sqrt(n)) bins; docs/pid.md, Bias), and the atoms
change with the binning (same section). All random draws come from a numpy Generator
seeded by the caller, so every baseline is reproducible.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from turnover.analysis.discretize import root_n_bins
from turnover.analysis.pid import ATOMS, PIDResult, bin_samples, decompose, pid

__all__ = [
    "PIDNull",
    "PIDResampling",
    "default_bin_sweep",
    "neighbouring_bins",
    "pid_bin_sweep",
    "pid_bootstrap",
    "pid_permutation_null",
]

# A null value within this of the observed one counts as >= it: a permuted table can give the
# same value with a different summation order.
_TIE = 1e-12


@dataclass(frozen=True, eq=False)
class PIDResampling:
    """PIDs of resampled data next to the observed one.

    Attributes:
        observed: the PID of the data as given.
        replicates: for each name in `turnover.analysis.pid.ATOMS`, the values over the
            resamples, in units of log(base) (bits for base 2).
        seed: the seed of the numpy Generator (None if a Generator was passed).
    """

    observed: PIDResult
    replicates: dict[str, np.ndarray]
    seed: int | None

    @property
    def size(self) -> int:
        """Number of resamples."""
        return len(self.replicates[ATOMS[0]])

    def mean(self) -> dict[str, float]:
        """Mean of each quantity over the resamples."""
        return {name: float(np.mean(v)) for name, v in self.replicates.items()}

    def quantile(self, q: ArrayLike) -> dict[str, np.ndarray | float]:
        """Quantile(s) q in [0, 1] of each quantity over the resamples (numpy linear rule)."""
        out = {name: np.quantile(v, q) for name, v in self.replicates.items()}
        return {name: float(v) if np.ndim(v) == 0 else v for name, v in out.items()}


@dataclass(frozen=True, eq=False)
class PIDNull(PIDResampling):
    """The target-permutation null of a PID (docs/pid.md, Baselines)."""

    def p_value(self) -> dict[str, float]:
        """(1 + #{null >= observed}) / (1 + B) for each quantity, B = number of permutations."""
        observed = self.observed.atoms()
        return {
            name: (1 + int(np.sum(v >= observed[name] - _TIE))) / (1 + len(v))
            for name, v in self.replicates.items()
        }

    def corrected(self) -> dict[str, float]:
        """Shuffle-corrected values, observed - null mean. Not clamped: a negative value means
        the observed quantity is below what chance alone gives."""
        observed = self.observed.atoms()
        return {name: observed[name] - m for name, m in self.mean().items()}


def _generator(seed: int | np.random.Generator | None) -> tuple[np.random.Generator, int | None]:
    if isinstance(seed, np.random.Generator):
        return seed, None
    return np.random.default_rng(seed), seed


def _stack(rows: list[dict[str, float]]) -> dict[str, np.ndarray]:
    return {name: np.array([row[name] for row in rows]) for name in ATOMS}


def pid_permutation_null(
    source1: ArrayLike,
    source2: ArrayLike,
    target: ArrayLike,
    *,
    n_perm: int = 999,
    seed: int | np.random.Generator | None = 0,
    **pid_kwargs: Any,
) -> PIDNull:
    """PID with the target shuffled across samples, n_perm times.

    Shuffling T keeps both marginals and the S1-S2 dependence and destroys every dependence on
    T, so the null distribution is the bias of the estimator at this n and binning. The binned
    target ids are permuted directly: binning is permutation-invariant, so this equals
    rebinning each shuffled target.

    Args:
        source1, source2, target: as for `turnover.analysis.pid`.
        n_perm: number of permutations B (>= 1).
        seed: seed of ``numpy.random.default_rng``, or a Generator.
        **pid_kwargs: bins, mode, method, estimator, base, sample: as for `pid`.

    Returns:
        The observed PID and the null values; `PIDNull.p_value` and `PIDNull.corrected`.
    """
    if n_perm < 1:
        raise ValueError(f"n_perm must be >= 1, got {n_perm}")
    observed = pid(source1, source2, target, **pid_kwargs)
    ids, n_bins = bin_samples(
        source1, source2, target, pid_kwargs.get("bins"), pid_kwargs.get("mode", "uniform_width")
    )
    rng, seed_used = _generator(seed)
    weight = np.ones(len(ids[0]))
    rows = []
    for _ in range(n_perm):
        shuffled = (ids[0], ids[1], rng.permutation(ids[2]))
        rows.append(decompose(shuffled, weight, n_bins, observed.method, observed.base)[0])
    return PIDNull(observed, _stack(rows), seed_used)


def pid_bootstrap(
    source1: ArrayLike,
    source2: ArrayLike,
    target: ArrayLike,
    *,
    groups: ArrayLike | None = None,
    n_boot: int = 1000,
    seed: int | np.random.Generator | None = 0,
    **pid_kwargs: Any,
) -> PIDResampling:
    """PID of bootstrap resamples, drawing whole groups with replacement (docs/pid.md, Baselines).

    Samples of one group (e.g. the replicates of one clone pair, or the time points of one
    trajectory) are not independent, so groups are resampled as clusters. Each resample is
    binned afresh with the same rule. The plug-in bias grows under resampling (repeated samples
    fill fewer cells), so use the spread, not the location.

    Args:
        source1, source2, target: as for `turnover.analysis.pid`.
        groups: group label of each sample; None makes every sample its own group.
        n_boot: number of resamples (>= 1).
        seed: seed of ``numpy.random.default_rng``, or a Generator.
        **pid_kwargs: as for `pid`.

    Returns:
        The observed PID and the bootstrap values.
    """
    if n_boot < 1:
        raise ValueError(f"n_boot must be >= 1, got {n_boot}")
    observed = pid(source1, source2, target, **pid_kwargs)
    data = [np.asarray(v, dtype=np.float64) for v in (source1, source2, target)]
    labels = np.arange(len(data[0])) if groups is None else np.asarray(groups)
    if labels.shape != data[0].shape:
        raise ValueError(f"groups must have one label per sample, got shape {labels.shape}")
    _, group_of = np.unique(labels, return_inverse=True)
    members = [np.flatnonzero(group_of == g) for g in range(group_of.max() + 1)]
    rng, seed_used = _generator(seed)
    rows = []
    for _ in range(n_boot):
        chosen = rng.integers(len(members), size=len(members))
        index = np.concatenate([members[g] for g in chosen])
        rows.append(pid(*(x[index] for x in data), **pid_kwargs).atoms())
    return PIDResampling(observed, _stack(rows), seed_used)


def neighbouring_bins(n: int, spread: int = 1) -> tuple[int, ...]:
    """The default bin count round(sqrt(n)) and its neighbours within ``spread``, all >= 2."""
    k = root_n_bins(n)
    return tuple(range(max(2, k - spread), max(2, k + spread) + 1))


def default_bin_sweep(n: int) -> tuple[int, ...]:
    """Bin counts {2, 3, 4, 5} and round(sqrt(n)) with its neighbours (docs/pid.md, Baselines)."""
    return tuple(sorted({2, 3, 4, 5, *neighbouring_bins(n)}))


def pid_bin_sweep(
    source1: ArrayLike,
    source2: ArrayLike,
    target: ArrayLike,
    *,
    bins: tuple[int, ...] | None = None,
    **pid_kwargs: Any,
) -> dict[int, PIDResult]:
    """PID for several bin counts, the same count for all three variables.

    Args:
        source1, source2, target: as for `turnover.analysis.pid`.
        bins: the bin counts; None gives `default_bin_sweep` of the sample size.
        **pid_kwargs: mode (``"uniform_width"`` or ``"quantile"``), method, estimator, base,
            sample: as for `pid`.

    Returns:
        The PID for each bin count, in increasing order of the count.
    """
    mode = pid_kwargs.get("mode", "uniform_width")
    if mode not in ("uniform_width", "quantile"):
        raise ValueError(f"a bin sweep needs mode 'uniform_width' or 'quantile', got {mode!r}")
    counts = default_bin_sweep(len(np.asarray(target))) if bins is None else tuple(sorted(bins))
    return {k: pid(source1, source2, target, bins=k, **pid_kwargs) for k in counts}
