"""The paper-scale validation (issue 18) from its study directories, validation/data/paper-*:
progress and compute, the homeostatic density and pressure per E, N_H / N^t over time per pair
with z against the neutral drift, the disk's wall and bulk fitness, and the figures.

    python validation/paper_scale.py > validation/results-paper-scale.md

Figures go to validation/figures-paper-scale/. Only finished runs count; a study that has not
started is listed as such. z compares a pair's mean with the drift of the neutral pairs of the
same domain (docs/validation.md, At the paper's scale):

    z(t) = (mean_r f_r(t) - 1/2) / (s_0(t) / sqrt(n)),  s_0(t)^2 = mean over neutral runs of
    (f(t) - 1/2)^2,

f = N_H / N^t, n the pair's finished realisations. By the symmetry of a neutral pair (two clones
that differ in their label only, labels drawn at random) its expected fitness is exactly 1/2, so
s_0 is taken about 1/2 with one degree of freedom per neutral run.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import xarray as xr
from report import homeostasis_rows  # validation/report.py: one table printer for both reports

from turnover import Study, StudyError, load_study
from turnover.analysis import (
    ensemble,
    homeostasis_table,
    region_fitness_series,
    regional_columns,
)
from turnover.analysis.competition import competing_share
from turnover.analysis.homeostasis import stored_config
from turnover.io.study_dir import read_attempts, read_index, try_read_status
from turnover.plot_analysis import draw_homeostasis

ROOT = Path(__file__).resolve().parent
DATA = ROOT / "data"
FIGURES = ROOT / "figures-paper-scale"
#: The studies, in the issue's order of priority (with decision 0018's 20 x 20 checks), then
#: those beyond the issue's list: paper-w1-20 and the ring's check (decision 0020).
STUDIES = (
    "paper-periodic-2d",
    "paper-periodic-2d-steepness",
    "paper-box-size",
    "paper-steepness-20",
    "paper-dead-min-20",
    "paper-degrade-backbone-20",
    "paper-periodic-2d-degrade-backbone",
    "paper-disk",
    "paper-periodic-1d",
    "paper-periodic-2d-dt1e-3",
    "paper-w1-20",
    "paper-periodic-1d-degrade-backbone",
)
TIMES = (0.0, 1000.0, 2000.0, 3000.0, 4000.0, 5000.0)
#: The pairs whose outcome is measured against the box size, and the studies that hold them.
BOX_PAIRS = ("H=2,L=-20", "H=0,L=0")
BOX_STUDIES = ("paper-box-size", "paper-periodic-2d")
#: The times of the box-size table.
BOX_TIMES = [1000.0, 3000.0, 5000.0]


def committed_study(name: str) -> Study:
    """The study of `name` from its committed file, not the directory's copy: a directory run
    with part of a sweep (decision 0018) holds only the points run so far."""
    return Study.from_toml(ROOT / "studies" / f"{name}.toml")


def pair_of(label: str) -> str:
    """A state point's pair ("H=2,L=-20"), without the sweep axes of the label."""
    return label.split(",geometry")[0]


def attempt_hours(out: Path, run_id: str) -> tuple[float, int]:
    """Core-hours of a run's attempts that ended (one thread each) and its attempts killed
    without an end record (their time is unknown)."""
    records = read_attempts(out / "attempts" / f"{run_id}.jsonl")
    ends = [r for r in records if r["event"] == "end"]
    starts = sum(1 for r in records if r["event"] == "start")
    return sum(float(r.get("wall_s", 0.0)) for r in ends) / 3600.0, starts - len(ends)


def work(r) -> float:
    """A run's work in node-free units: domain measure x time steps (the engine is O(N) and N
    is proportional to the measure at homeostasis)."""
    config = r.point.config
    span = float(config.run["final_time"]) + float(config.run["equilibration_time"])
    return config.domain.measure * span / float(config.dt)


def costs() -> None:
    """Per study: runs finished, compute used, and the compute left, at the rate per unit of
    `work` that the finished runs of the same dimension measured (partly run runs counted by
    the time they have left)."""
    rows, used_work, used_hours = [], {1: 0.0, 2: 0.0}, {1: 0.0, 2: 0.0}
    for name in STUDIES:
        out = DATA / name
        started = read_index(out) is not None
        study = committed_study(name)
        hours, killed, finished, left = 0.0, 0, 0, 0.0
        for r in study.realisations():
            dim = r.point.config.domain.dimension
            h, k = attempt_hours(out, r.id) if started else (0.0, 0)
            hours, killed = hours + h, killed + k
            status = try_read_status(out / r.run_dir) if started else None
            state = status.get("state") if status else None
            if state == "finished":
                finished += 1
                used_work[dim] += work(r)
                used_hours[dim] += h
                continue
            start = -float(r.point.config.run["equilibration_time"])
            end = float(r.point.config.run["final_time"])
            reached = float(status["time"]) if status else start
            left += work(r) * (end - reached) / (end - start)
        dims = {r.point.config.domain.dimension for r in study.realisations()}
        rows.append((name, finished, len(study), hours, killed, left, dims))
    print("| study | runs finished | core-hours used | core-hours left (estimate) |")
    print("| --- | --- | --- | --- |")
    total_used = total_left = 0.0
    for name, finished, total, hours, killed, left, dims in rows:
        rate = [used_hours[d] / used_work[d] for d in dims if used_work[d] > 0]
        estimate = left * rate[0] if len(rate) == 1 else math.nan
        total_used += hours
        total_left += estimate
        note = f" (+{killed} attempts without an end: running or killed)" if killed else ""
        print(f"| {name} | {finished} of {total} | {hours:.1f}{note} | {estimate:.0f} |")
    print(f"| all | | {total_used:.1f} | {total_left:.0f} |\n")
    print(
        "Left: at the core-hours per unit of work (domain measure x time steps) of the finished "
        "runs of the same dimension, on this machine's shared cores.\n"
    )


def drift_z(mean, s0, n):
    """z of a pair's mean against the neutral drift s0 (the module docstring); NaN for n = 0,
    where the mean is NaN."""
    return (mean - 0.5) * np.sqrt(n) / s0


def domain_key(ds: xr.Dataset, point: int) -> str:
    """The state point's sweep-axis values (the domain of a box-size study), as text."""
    axes = [name for name in ds.coords if "." in name and "point" in ds[name].dims]
    return ", ".join(f"{a} = {ds[a].values[point]}" for a in axes) or "-"


def fmt(mean: float, err: float) -> str:
    if not np.isfinite(mean):
        return "-"
    return f"{mean:.3f} ± {err:.3f}" if np.isfinite(err) else f"{mean:.3f}"


def progress(name: str, out: Path) -> None:
    """Runs per state point of the committed study file, by state (a point the directory does
    not hold yet counts as pending)."""
    study = committed_study(name)
    states: dict[str, dict[str, int]] = {}
    for r in study.realisations():
        status = try_read_status(out / r.run_dir)
        state = status.get("state", "pending") if status else "pending"
        per = states.setdefault(r.point.label, {})
        per[state] = per.get(state, 0) + 1
    print(f"### {name}\n")
    print("| state point | finished | other |")
    print("| --- | --- | --- |")
    for label, per in states.items():
        total = sum(per.values())
        other = ", ".join(f"{n} {s}" for s, n in sorted(per.items()) if s != "finished") or "-"
        print(f"| {label} | {per.get('finished', 0)} of {total} | {other} |")
    print()


def fitness_table(name: str, ds: xr.Dataset) -> dict[str, xr.Dataset]:
    """The time-course table of every pair with a finished run, and per domain the neutral
    spread; returns the series per point label (mean, err, n, and s0 of its domain) for the
    figures."""
    f = competing_share(ds).sel(clone="H", drop=True)
    f = f.where(ds["finished"]).load()
    neutral = ds["E_H"].values == ds["E_L"].values
    domains = [domain_key(ds, p) for p in range(ds.sizes["point"])]
    spread = {}
    for d in set(domains):
        rows = [p for p in range(ds.sizes["point"]) if domains[p] == d and neutral[p]]
        # A domain without a neutral pair (the time-step check) selects no rows: its count is
        # 0 and its s0 NaN, so z is left blank.
        dev = (f.isel(point=rows) - 0.5) ** 2
        count = dev.notnull().sum(("point", "realisation"))
        s0 = np.sqrt(dev.sum(("point", "realisation")) / count.where(count > 0))
        spread[d] = (s0, count)
    print(
        f"### {name}: N_H / N^t\n\nMean ± s.e. over the finished realisations; z at t = 5000 "
        "against the neutral drift of the same domain; the last column counts the realisations "
        "above 1/2 at t = 5000, with the range of their final values.\n"
    )
    print(
        "| pair | domain | n | "
        + " | ".join(f"t = {t:g}" for t in TIMES)
        + " | z at 5000 | above 1/2 at 5000 |"
    )
    print("| --- | --- | --- | " + " | ".join("---" for _ in TIMES) + " | --- | --- |")
    series = {}
    for p in range(ds.sizes["point"]):
        fp = f.isel(point=p)
        stats = ensemble(fp)
        n, mean, err = stats["n"], stats["mean"], stats["err"]
        if int(n.max()) == 0:  # started, none finished: the progress table counts it
            continue
        s0, neutral_count = spread[domains[p]]
        n0 = int(neutral_count.max())
        z = drift_z(mean, s0, n)
        label = str(ds["point"].values[p])
        series[label] = xr.Dataset(
            {
                "mean": mean,
                "err": err,
                "n": n,
                "s0": s0,
                "neutral_count": neutral_count,
                "z": z,
                "runs": fp.dropna("realisation", how="all"),
            }
        )
        at = series[label].sel(time=list(TIMES), method="nearest")
        cells = [fmt(float(m), float(e)) for m, e in zip(at["mean"], at["err"], strict=True)]
        n_final = int(n.sel(time=TIMES[-1], method="nearest"))
        z_final = float(z.sel(time=TIMES[-1], method="nearest"))
        runs = f"{n0} neutral run{'' if n0 == 1 else 's'}"
        z_text = f"{z_final:+.1f} (s0 of {runs})" if np.isfinite(z_final) else "-"
        if neutral[p]:
            z_text = "neutral"
        final = fp.sel(time=TIMES[-1], method="nearest").values
        final = final[np.isfinite(final)]
        above = (
            f"{int((final > 0.5).sum())} of {final.size} ({final.min():.2f} to {final.max():.2f})"
            if final.size
            else "-"
        )
        print(
            f"| {pair_of(label)} | {domains[p]} | {n_final} | "
            + " | ".join(cells)
            + f" | {z_text} | {above} |"
        )
    print()
    for d, (s0, count) in sorted(spread.items()):
        n0 = int(count.max())
        if n0:
            at = ", ".join(f"{float(s0.sel(time=t, method='nearest')):.3f}" for t in TIMES)
            print(
                f"Neutral spread s0 ({d}; {n0} run{'' if n0 == 1 else 's'}) at t = "
                f"{', '.join(f'{t:g}' for t in TIMES)}: {at}\n"
            )
    return series


def homeostasis(name: str, out: Path) -> None:
    """rho_h, P_h and the alive fraction per E from the finished homeostasis runs, against the
    theory rho~_t / (1 + k_d / k_deg(E)) with one rho~_t (the mean over E) and Little's law
    (docs/validation.md, claims 1 and 2)."""
    if "homeostasis" not in committed_study(name).kinds():
        return
    try:
        ds = load_study(out, "homeostasis", incomplete=True)
        table = homeostasis_table(ds)
    except (StudyError, ValueError):  # none finished yet
        print(f"### {name}: homeostasis\n\nNo finished homeostasis run yet.\n")
        return
    print(f"### {name}: homeostasis\n")
    print(
        "Averages after each run's plateau (block errors; the standard error over "
        "realisations where there are two).\n"
    )
    whole = regional_columns(table)[0].to_dataframe().reset_index()
    homeostasis_rows(whole)
    geometry = committed_study(name).points[0].config.geometry
    path = plot_homeostasis(name, whole, stored_config(table), geometry)
    print(f"Figure: `{path.relative_to(ROOT.parent)}`.\n")


def save(fig: plt.Figure, stem: str, title: str | None = None) -> Path:
    """Write `fig` to FIGURES/<stem>.png (with its title, if given) and close it."""
    if title is not None:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    FIGURES.mkdir(exist_ok=True)
    path = FIGURES / f"{stem}.png"
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def plot_homeostasis(name: str, h: pd.DataFrame, config, geometry: dict) -> Path:
    """rho_h(E) with the theory curve (one rho~_t) and P_h(E), beside the reduced-scale study's
    values of the same geometry (validation/figures, `turnover figures`) where they exist."""
    reduced = ROOT / "figures" / f"homeostasis-{geometry['kind']}.csv"
    small = pd.read_csv(reduced) if reduced.exists() else None
    size = (
        " x ".join(f"{x:g}" for x in geometry["size"])
        if "size" in geometry
        else f"R = {geometry['radius']:g}"
        if "radius" in geometry
        else f"L = {geometry['length']:g}"
    )
    unit = "length" if geometry["kind"] == "periodic-1d" else "area"
    fig, (left, right) = plt.subplots(1, 2, figsize=(9.0, 3.6))
    draw_homeostasis(
        left,
        h["E"],
        h["rho_h"],
        h["rho_h_err"],
        float(h["rho_t"].mean()),
        ylabel=f"rho_h (alive cells per {unit})",
        label=f"{name} ({size})",
        config=config,
    )
    right.errorbar(
        h["E"], h["P_h"], yerr=h["P_h_err"], fmt="o-", capsize=3, label=f"{name} ({size})"
    )
    if small is not None:
        label = f"reduced scale ({reduced.stem.removeprefix('homeostasis-')})"
        for ax, key in ((left, "rho_h"), (right, "P_h")):
            ax.errorbar(
                small["E"],
                small[key],
                yerr=small[f"{key}_err"],
                fmt="s",
                mfc="none",
                color="0.45",
                capsize=2,
                label=label,
            )
    right.set_xlabel("degradation factor E")
    right.set_ylabel("P_h = <F_int> (force)")
    for ax in (left, right):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    return save(fig, f"{name}-homeostasis", f"{name}: homeostatic density and pressure")


def plot_series(name: str, series: dict[str, xr.Dataset], ds: xr.Dataset) -> Path:
    shown = [p for p in range(ds.sizes["point"]) if str(ds["point"].values[p]) in series]
    domains = sorted({domain_key(ds, p) for p in shown})
    fig, axes = plt.subplots(
        1, len(domains), figsize=(max(5.5, 4.2 * len(domains)), 3.6), sharey=True, squeeze=False
    )
    for ax, d in zip(axes[0], domains, strict=True):
        for p in shown:
            if domain_key(ds, p) != d:
                continue
            label = str(ds["point"].values[p])
            s = series[label]
            t = s["mean"]["time"].values
            n_final = int(s["n"].max())
            line = ax.plot(t, s["mean"], lw=1.2, label=f"{pair_of(label)} (n = {n_final})")[0]
            ax.fill_between(
                t,
                s["mean"] - s["err"],
                s["mean"] + s["err"],
                color=line.get_color(),
                alpha=0.25,
                lw=0,
            )
            for run in s["runs"].transpose("realisation", ...):  # each realisation, thin
                ax.plot(t, run, lw=0.4, alpha=0.5, color=line.get_color())
        ax.axhline(0.5, color="0.5", lw=0.6, ls=":")
        ax.set_xlabel("t")
        ax.set_title(d if d != "-" else name, fontsize=9)
        ax.legend(fontsize=7, loc="best")
    axes[0][0].set_ylabel("N_H / N^t (mean ± s.e.; thin: each run)")
    return save(fig, f"{name}-fitness", f"{name}: fitness of H over time")


def disk_regions(name: str, ds: xr.Dataset) -> Path | None:
    if "region_fitness" not in ds:
        return None
    finished = ds.where(ds["finished"])
    regions = region_fitness_series(finished).load()
    shares = competing_share(finished, "region_").sel(clone="H", drop=True).load()
    print(f"### {name}: wall and bulk fitness of H (Fig. 4a)\n")
    print("| pair | region | " + " | ".join(f"t = {t:g}" for t in TIMES) + " |")
    print("| --- | --- | " + " | ".join("---" for _ in TIMES) + " |")
    fig, axes = plt.subplots(
        1, ds.sizes["point"], figsize=(4.2 * ds.sizes["point"], 3.4), sharey=True, squeeze=False
    )
    for p, ax in zip(range(ds.sizes["point"]), axes[0], strict=True):
        label = str(ds["point"].values[p])
        for region in regions["region"].values:
            r = regions.isel(point=p).sel(region=region)
            cells = [
                fmt(
                    float(r["mean"].sel(time=t, method="nearest")),
                    float(r["err"].sel(time=t, method="nearest")),
                )
                for t in TIMES
            ]
            print(f"| {label} | {region} | " + " | ".join(cells) + " |")
            t = r["time"].values
            line = ax.plot(t, r["mean"], lw=1.2, label=str(region))[0]
            ax.fill_between(
                t,
                r["mean"] - r["err"],
                r["mean"] + r["err"],
                color=line.get_color(),
                alpha=0.25,
                lw=0,
            )
        if {"wall", "bulk"} <= set(regions["region"].values):
            print(wall_minus_bulk_row(label, shares.isel(point=p)))
        ax.axhline(0.5, color="0.5", lw=0.6, ls=":")
        ax.set_title(f"{label} (n = {int(regions['n'].isel(point=p).max())})", fontsize=9)
        ax.set_xlabel("t")
        ax.legend(fontsize=7)
    axes[0][0].set_ylabel("local N_H / N^t")
    print(
        "\nwall - bulk: the two regions' difference per realisation, mean ± s.e. (paired); "
        "the last cell adds in how many realisations the wall is above 1/2 at t = "
        f"{TIMES[-1]:g}.\n"
    )
    return save(fig, f"{name}-regions")


def wall_minus_bulk_row(label: str, shares: xr.DataArray) -> str:
    """Table row of the paired wall - bulk share of H over TIMES, with the wall's count > 1/2."""
    at = shares.sel(time=list(TIMES), method="nearest")
    diff = ensemble(at.sel(region="wall") - at.sel(region="bulk"))
    cells = [fmt(float(m), float(e)) for m, e in zip(diff["mean"], diff["err"], strict=True)]
    final = at.sel(region="wall").isel(time=-1).values
    final = final[~np.isnan(final)]
    cells[-1] += f"; wall > 1/2 in {int((final > 0.5).sum())} of {final.size}"
    return f"| {label} | wall - bulk | " + " | ".join(cells) + " |"


def pooled(entries: list[xr.Dataset], times: list[float]) -> dict[str, np.ndarray]:
    """One ensemble from independent ensembles of the same pair and configuration: their
    realisations together, and s0 from all their neutral runs (each ensemble's s0^2 weighted by
    its neutral run count), at `times`."""
    at = [s.sel(time=times, method="nearest") for s in entries]
    runs = np.concatenate([a["runs"].transpose("realisation", "time").values for a in at])
    stats = ensemble(xr.DataArray(runs, dims=("realisation", "time")))
    n, mean, err = (stats[k].values for k in ("n", "mean", "err"))
    count = sum(a["neutral_count"].values for a in at)
    s0 = np.sqrt(sum(a["neutral_count"].values * a["s0"].values ** 2 for a in at) / count)
    return {
        "n": n,
        "mean": mean,
        "err": err,
        "s0": s0,
        "neutral_count": count,
        "z": drift_z(mean, s0, n),
    }


def box_size(results: dict[str, tuple[dict[str, xr.Dataset], xr.Dataset]]) -> Path | None:
    """E = 2 vs -20 and 0 vs 0 against the box side: the legs of paper-box-size and the 50 x 50
    runs of paper-periodic-2d (its own seed: an independent sample), as time courses side by
    side and the fitness at t = 5000 against the side; where two studies hold the same pair
    and box (the 50 x 50 repetition), a pooled row and marker too."""
    panels: dict[float, list[tuple[str, str, xr.Dataset]]] = {}
    for name in BOX_STUDIES:
        if name not in results:
            continue
        series, ds = results[name]
        for label, s in series.items():
            pair = pair_of(label)
            if pair not in BOX_PAIRS:
                continue
            side = round(math.sqrt(float(ds["measure"].sel(point=label))), 1)
            panels.setdefault(side, []).append((pair, name, s))
    if not panels:
        return None
    print("### The outcome against the box size\n")
    print("| box | pair | study | n | t = 1000 | t = 3000 | t = 5000 | z at 5000 |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    sides = sorted(panels)
    fig, axes = plt.subplots(
        1, len(sides) + 1, figsize=(3.6 * (len(sides) + 1), 3.4), squeeze=False
    )
    colors = {"H=2,L=-20": "C0", "H=0,L=0": "C1"}
    styles = {"paper-box-size": "-", "paper-periodic-2d": "--"}
    final = axes[0][-1]
    for ax, side in zip(axes[0], sides, strict=False):
        by_pair: dict[str, list[xr.Dataset]] = {}
        for pair, name, s in panels[side]:
            at = s.sel(time=BOX_TIMES, method="nearest")
            n = int(at["n"][-1])
            z = float(at["z"][-1])
            z_text = "neutral" if pair == "H=0,L=0" else (f"{z:+.1f}" if np.isfinite(z) else "-")
            cells = " | ".join(
                fmt(float(m), float(e)) for m, e in zip(at["mean"], at["err"], strict=True)
            )
            print(f"| {side:g} x {side:g} | {pair} | {name} | {n} | {cells} | {z_text} |")
            by_pair.setdefault(pair, []).append(s)
            t = s["time"].values
            ax.plot(
                t,
                s["mean"],
                color=colors[pair],
                ls=styles[name],
                lw=1.2,
                label=f"{pair}, {name} (n = {int(s['n'].max())})",
            )
            ax.fill_between(
                t, s["mean"] - s["err"], s["mean"] + s["err"], color=colors[pair], alpha=0.2, lw=0
            )
            if pair == "H=2,L=-20" and n > 0:
                final.errorbar(
                    side - (0 if name == "paper-box-size" else 1.0),
                    float(at["mean"][-1]),
                    yerr=float(at["err"][-1]) if n > 1 else None,
                    fmt="o" if name == "paper-box-size" else "s",
                    color=colors[pair],
                    capsize=3,
                    label=f"2 vs -20, {name}",
                )
            if pair == "H=0,L=0" and n > 0:
                s0 = float(s["s0"].sel(time=5000.0, method="nearest"))
                final.errorbar(
                    side + (0.8 if name == "paper-box-size" else 1.6),
                    0.5,
                    yerr=s0,
                    fmt="_",
                    color=colors[pair],
                    capsize=3,
                    label=f"0 vs 0: 1/2 ± s0 (one run), {name}",
                )
        for pair, entries in by_pair.items():
            if len(entries) < 2:
                continue
            pool = pooled(entries, BOX_TIMES)
            cells = " | ".join(
                fmt(float(m), float(e)) for m, e in zip(pool["mean"], pool["err"], strict=True)
            )
            count = int(pool["neutral_count"][-1])
            z_text = "neutral" if pair == "H=0,L=0" else f"{pool['z'][-1]:+.1f}"
            z_text += f" (s0 = {pool['s0'][-1]:.3f} of {count} neutral runs)"
            print(
                f"| {side:g} x {side:g} | {pair} | pooled ({len(entries)} studies) | "
                f"{int(pool['n'][-1])} | {cells} | {z_text} |"
            )
            if pair == "H=2,L=-20":
                final.errorbar(
                    side - 2.0,
                    pool["mean"][-1],
                    yerr=pool["err"][-1],
                    fmt="D",
                    color="k",
                    capsize=3,
                    label="2 vs -20, pooled",
                )
        ax.axhline(0.5, color="0.5", lw=0.6, ls=":")
        ax.set_title(f"{side:g} x {side:g}", fontsize=9)
        ax.set_xlabel("t")
        ax.set_ylim(0.2, 0.85)
        ax.legend(fontsize=6, loc="upper left")
    axes[0][0].set_ylabel("N_H / N^t (mean ± s.e.)")
    final.axhline(0.5, color="0.5", lw=0.6, ls=":")
    final.set_xlim(15, 55)
    final.set_xlabel("box side")
    final.set_title("t = 5000 (72 generations)", fontsize=9)
    final.set_ylim(0.2, 0.85)
    handles, labels = final.get_legend_handles_labels()
    unique = dict(zip(labels, handles, strict=True))  # each study labels its marker once per box
    final.legend(unique.values(), unique.keys(), fontsize=6, loc="upper right")
    print()
    return save(fig, "box-size-fitness", "E = 2 vs -20 and 0 vs 0 against the box size")


def main() -> None:
    print("# Validation at the paper's scale: measured results\n")
    print(
        "Written by `validation/paper_scale.py` from `validation/data/paper-*` "
        "(finished runs only).\n"
    )
    print("## Compute\n")
    costs()
    print("## Progress\n")
    present = []
    for name in STUDIES:
        out = DATA / name
        if read_index(out) is None:
            print(f"### {name}\n\nNot started.\n")
            continue
        progress(name, out)
        present.append(name)
    print("## Homeostasis\n")
    for name in present:
        homeostasis(name, DATA / name)
    print("## Fitness over time\n")
    results = {}
    for name in present:
        try:
            ds = load_study(DATA / name, "competition", incomplete=True)
        except StudyError:  # no competition run has finished yet
            print(f"### {name}\n\nNo finished competition run yet.\n")
            continue
        series = fitness_table(name, ds)
        results[name] = (series, ds)
        figure = plot_series(name, series, ds)
        print(f"![{name}](figures-paper-scale/{figure.name})\n")
        regions = disk_regions(name, ds)
        if regions is not None:
            print(f"![{name} regions](figures-paper-scale/{regions.name})\n")
    figure = box_size(results)
    if figure is not None:
        print(f"![box size](figures-paper-scale/{figure.name})\n")


if __name__ == "__main__":
    sys.exit(main())
