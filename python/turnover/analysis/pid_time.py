"""Partial information decomposition over time, with its permutation null and bin sweep
(paper Fig. 6; docs/pid.md, Samples over time).

Samples: by default one per non-neutral clone pair, the target its ensemble-mean fitness N_H /
N^t at time t, the sources Delta rho_h and Delta P_h of the pair (homeostatic values of the two
clones, `turnover.analysis.tables.homeostasis_table`). The option ``definition="realisation"``
makes every realisation a sample (its own fitness, the pair's predictors). In the disk a region
(``"wall"``, ``"bulk"``) takes the local fitness in that region as the target and the region's
homeostatic rho_h and P_h as the sources.

Because the plug-in estimate is heavily biased at these sample sizes (docs/pid.md, Bias), every
result carries the permutation null (target shuffled across samples) and the PID at the
neighbouring bin counts.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from turnover.analysis.ensemble import ensemble
from turnover.analysis.pid import pid
from turnover.analysis.pid_baselines import neighbouring_bins, pid_permutation_null

__all__ = ["PID_ATOMS", "pid_over_time", "pid_samples"]

#: The quantities stored per time: the four atoms and the joint mutual information (bits).
PID_ATOMS = ("redundancy", "unique1", "unique2", "synergy", "mi_joint")

DEFINITIONS = ("pair-mean", "realisation")


def pid_samples(
    competition: xr.Dataset,
    homeostasis: xr.Dataset,
    *,
    region: str | None = None,
    definition: str = "pair-mean",
) -> xr.Dataset:
    """The PID samples of a study: target fitness over time and the two predictors.

    Args:
        competition: the competition runs of a study (``load_study(DIR, "competition")``).
        homeostasis: `homeostasis_table` of the same geometry (its region values for a
            region).
        region: None for the global fitness, or a region name of the disk runs.
        definition: ``"pair-mean"`` (one sample per non-neutral pair, ensemble-mean fitness)
            or ``"realisation"`` (one sample per realisation).

    Returns:
        A Dataset with ``target`` (sample, time; dimensionless), ``d_rho`` (sample; 1/length
        or 1/area) and ``d_p`` (sample; force), attributes ``definition`` (in words), ``n``,
        ``region`` and ``dropped`` (samples left out because none of their runs finished).
    """
    if definition not in DEFINITIONS:
        raise ValueError(f"definition = {definition!r}: allowed {', '.join(DEFINITIONS)}")
    e_h, e_l = competition["E_H"].values, competition["E_L"].values
    pairs = np.flatnonzero(e_h != e_l)
    if pairs.size == 0:
        raise ValueError("the study has no non-neutral pair")
    if region is None:
        fitness = competition["fitness"].sel(clone="H", drop=True)
        rho, pressure = homeostasis["rho_h"], homeostasis["P_h"]
        where = "global"
    else:
        if "region_fitness" not in competition or region not in competition["region"].values:
            raise ValueError(f"region {region!r}: not a region of these runs")
        fitness = competition["region_fitness"].sel(clone="H", region=region, drop=True)
        rho = homeostasis["region_rho_h"].sel(region=region, drop=True)
        pressure = homeostasis["region_P_h"].sel(region=region, drop=True)
        where = f"region {region}"
    fitness = fitness.isel(point=pairs)

    def delta(values: xr.DataArray) -> np.ndarray:
        table = dict(zip(values["E"].values.tolist(), values.values.tolist(), strict=True))
        missing = sorted({float(e) for e in (*e_h[pairs], *e_l[pairs])} - set(table))
        if missing:
            raise ValueError(f"no homeostasis value for E = {missing}")
        return np.array([table[float(e_h[p])] - table[float(e_l[p])] for p in pairs])

    d_rho, d_p = delta(rho), delta(pressure)
    if definition == "pair-mean":
        target = ensemble(fitness)["mean"].rename(point="sample").transpose("sample", "time")
        text = f"one per non-neutral pair; target: ensemble-mean N_H/N^t ({where})"
    else:
        n_real = fitness.sizes["realisation"]
        target = fitness.stack(sample=("point", "realisation")).transpose("sample", "time")
        target = target.drop_vars(["sample", "point", "realisation"], errors="ignore")
        d_rho, d_p = np.repeat(d_rho, n_real), np.repeat(d_p, n_real)
        text = f"one per realisation of a non-neutral pair; target: its N_H/N^t ({where})"
    target = target.drop_vars([c for c in target.coords if c != "time"])
    observed = target.notnull().any("time").values  # a pair whose runs have not finished
    target, d_rho, d_p = (
        target.isel(sample=np.flatnonzero(observed)),
        d_rho[observed],
        d_p[observed],
    )
    return xr.Dataset(
        {"target": target, "d_rho": ("sample", d_rho), "d_p": ("sample", d_p)},
        attrs={
            "definition": text,
            "n": int(target.sizes["sample"]),
            "region": where,
            "dropped": int(np.count_nonzero(~observed)),
        },
    )


def pid_over_time(
    samples: xr.Dataset,
    *,
    times: int | np.ndarray | None = 40,
    bins: int | None = None,
    mode: str = "uniform_width",
    spread: int = 1,
    n_perm: int = 200,
    null_quantiles: tuple[float, float] = (0.05, 0.95),
    seed: int = 0,
) -> xr.Dataset:
    r"""PID of (Delta rho_h, Delta P_h; fitness) at each time, with null band and bin sweep.

    At each time t: ``value`` = `pid`(d_rho, d_p, target(t)) (Williams-Beer I_min, plug-in,
    uniform-width bins, round(sqrt(n)) unless `bins`; bits), ``null_lo``/``null_hi`` = the
    `null_quantiles` of `pid_permutation_null` (`n_perm` shuffles of the target) and
    ``null_mean`` its mean, and ``sweep`` = the PID at the neighbouring bin counts
    (`neighbouring_bins` within `spread`). unique1 is the information of Delta rho_h alone,
    unique2 that of Delta P_h alone (docs/pid.md, Estimator). Times where the target has NaN
    (runs not observed there) are skipped; those where it is constant give all-zero atoms.

    Args:
        samples: from `pid_samples`.
        times: None for every observation time, an int for that many times evenly spread over
            t >= 0, or the times themselves (nearest observations are used).
        bins: bin count for all three variables; None for round(sqrt(n)).
        mode: the binning of `pid` (``"uniform_width"``, the paper's default, or
            ``"bayesian_blocks"``, ``"quantile"``); the bin sweep is skipped for Bayesian
            blocks, which choose their own bins.
        spread: the bin sweep covers round(sqrt(n)) +/- spread (at least 2).
        n_perm: permutations of the null.
        null_quantiles: the quantiles of the null band.
        seed: seed of the permutations (each time uses seed + its index).

    Returns:
        A Dataset over (time, atom) and (time, bins, atom), bits, with the attributes of the
        samples and ``bins`` (the count used), ``n_perm``.
    """
    target = samples["target"]
    all_times = target["time"].values
    if times is None:
        chosen = all_times
    elif np.isscalar(times):
        later = all_times[all_times >= 0]
        if later.size == 0:
            raise ValueError("no observation at t >= 0")
        idx = np.unique(np.round(np.linspace(0, later.size - 1, int(times))).astype(int))
        chosen = later[idx]
    else:
        chosen = target.sel(time=np.asarray(times, dtype=float), method="nearest")["time"].values
    n = int(samples.attrs.get("n", target.sizes["sample"]))
    k = int(bins) if bins is not None else None
    if mode == "bayesian_blocks":
        sweep_bins: tuple[int, ...] = ()
    elif k is None:
        sweep_bins = neighbouring_bins(n, spread)
    else:
        sweep_bins = tuple(range(max(2, k - spread), k + spread + 1))
    s1, s2 = samples["d_rho"].values, samples["d_p"].values
    rows_t, value, lo, hi, mean, sweep = [], [], [], [], [], []
    for i, t in enumerate(chosen):
        y = target.sel(time=t).values
        if not np.all(np.isfinite(y)):
            continue
        null = pid_permutation_null(s1, s2, y, n_perm=n_perm, seed=seed + i, bins=k, mode=mode)
        atoms = null.observed.atoms()
        q = null.quantile(list(null_quantiles))
        m = null.mean()
        rows_t.append(float(t))
        value.append([atoms[a] for a in PID_ATOMS])
        lo.append([float(q[a][0]) for a in PID_ATOMS])
        hi.append([float(q[a][1]) for a in PID_ATOMS])
        mean.append([float(m[a]) for a in PID_ATOMS])
        sweep.append(
            [[pid(s1, s2, y, bins=b, mode=mode).atoms()[a] for a in PID_ATOMS] for b in sweep_bins]
        )
    if not rows_t:
        raise ValueError("the target has no time at which every sample has a value")
    ta, tba = ("time", "atom"), ("time", "bins", "atom")
    used = pid(s1, s2, target.sel(time=rows_t[0]).values, bins=k, mode=mode).n_bins[2]
    return xr.Dataset(
        {
            "value": (ta, np.array(value)),
            "null_lo": (ta, np.array(lo)),
            "null_hi": (ta, np.array(hi)),
            "null_mean": (ta, np.array(mean)),
            "sweep": (tba, np.array(sweep).reshape(len(rows_t), len(sweep_bins), len(PID_ATOMS))),
        },
        coords={"time": rows_t, "atom": list(PID_ATOMS), "bins": list(sweep_bins)},
        attrs={
            **samples.attrs,
            "bins": int(used),
            "mode": mode,
            "n_perm": int(n_perm),
            "units": "bit",
        },
    )
