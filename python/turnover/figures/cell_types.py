"""Figures of the cell-type studies (issue 16), from analysed saved data (never a simulation).

* `boundary_figure`: the radial structure of a colony at a rigid wall and at a ring of passive
  tissue side by side, against r / R_c (`turnover.analysis.boundary_profiles`).
* `sweep_fitness_figure`: the fitness over time and its late-half average against a swept cell
  parameter (`turnover.analysis.sweep_fitness_table`), e.g. a clone's death rate.
* `sweep_mixing_figure`: the contact mixing and the interface length per cell against a swept
  motility parameter (`turnover.analysis.mixing_table`).

Each writes PNG and PDF (`save_figure`) and returns the PNG's path.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import xarray as xr
from matplotlib import colormaps
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from turnover.figures.paper import PAIR_COLORS
from turnover.plot import save_figure
from turnover.plot_analysis import draw_fitness_series

__all__ = ["axis_label", "boundary_figure", "sweep_fitness_figure", "sweep_mixing_figure"]

#: Symbols of the cell parameters (docs/model.md, Cell types and Motility).
_SYMBOLS = {
    "self_propulsion": "$f_a$",
    "rotational_diffusion": "$D_r$",
    "death_rate": r"$k_\mathrm{death}$",
    "growth_rate": r"$k_\mathrm{growth}$",
    "degradation_time": r"$T_\mathrm{deg}$",
    "stall_force": r"$F_\mathrm{stall}$",
}
#: Marker and line style of each boundary (in the order given).
_BOUNDARY_STYLES = (("o", "-"), ("s", "--"), ("^", ":"))


def axis_label(axis: str) -> str:
    """A sweep axis as an axis label: ``clones.H.death_rate`` -> k_death of H, with the axis."""
    parts = axis.split(".")
    symbol = _SYMBOLS.get(parts[-1], parts[-1])
    owner = f" of {parts[1]}" if parts[0] == "clones" else " (every clone)"
    return f"{symbol}{owner}  [{axis}]"


def _pair_key(ds: xr.Dataset, p: int) -> tuple[float, float]:
    return float(ds["E_H"].values[p]), float(ds["E_L"].values[p])


def boundary_figure(
    path: str | os.PathLike[str], profiles: Mapping[str, xr.Dataset], dpi: int = 150
) -> Path:
    """(a) the local fitness of H over the competing clones, (b) the active density and (c) the
    nematic order against r / R_c, the annuli measured from the colony's edge: one marker and
    line style per boundary (the keys of `profiles`, e.g. rigid wall and passive tissue), one
    colour per pair. Mean +/- standard error over the realisations of the late-half averages.

    `profiles[label]` is `boundary_profiles` of a disk competition study (dims point,
    annulus)."""
    fig = Figure(figsize=(13.5, 4.0))
    axes = fig.subplots(1, 3)
    panels = (
        ("fitness", "local $N_H/N^t$", "(a) local fitness of H"),
        ("active_density", r"$\rho(r)$ alive cells (1/area)", "(b) active density"),
        ("nematic_order", r"$\Phi(r)$ (+1 radial, -1 tangential)", "(c) nematic order"),
    )
    pairs: list[tuple[float, float]] = []
    for k, (label, ds) in enumerate(profiles.items()):
        marker, line = _BOUNDARY_STYLES[k % len(_BOUNDARY_STYLES)]
        for p in range(ds.sizes["point"]):
            pair = _pair_key(ds, p)
            if pair not in pairs:
                pairs.append(pair)
            color = PAIR_COLORS[pairs.index(pair) % len(PAIR_COLORS)]
            x = ds["relative_radius"].values[p]
            for ax, (name, _, _) in zip(axes, panels, strict=True):
                if name not in ds:
                    continue
                ax.errorbar(
                    x,
                    ds[name].values[p],
                    yerr=np.nan_to_num(ds[f"{name}_err"].values[p]),
                    fmt=marker + line,
                    ms=4,
                    color=color,
                    capsize=2,
                    label=f"{label}, $E_H$ = {pair[0]:g}, $E_L$ = {pair[1]:g}",
                )
    starts = sorted({float(ds.attrs.get("t_start", np.nan)) for ds in profiles.values()})
    for ax, (name, ylabel, title) in zip(axes, panels, strict=True):
        if name == "fitness":
            ax.axhline(0.5, color="0.4", ls="--", lw=1)
            ax.set_ylim(0, 1)
        if name == "nematic_order":
            ax.axhline(0.0, color="0.4", ls="--", lw=1)
        ax.axvline(1.0, color="0.6", ls=":", lw=1)
        ax.set_xlim(0, 1.05)
        ax.set_xlabel("$r / R_c$ (annulus midpoint; $R_c$ the colony's edge)")
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=6, loc="best")
    window = ", ".join(f"{t:g}" for t in starts)
    fig.suptitle(f"soft against rigid boundary; each run averaged over t >= {window}", fontsize=9)
    fig.tight_layout()
    return save_figure(fig, path, dpi, pdf=True)


def _groups(table: xr.Dataset, axis: str, others: Sequence[str]) -> list[tuple[str, np.ndarray]]:
    """The state points of `table` in lines along `axis`: one line per value of the `others`
    (the other swept parameters) and per pair, each sorted by its `axis` value. Returns
    (label, point indices) per line."""
    keys: dict[tuple[object, ...], list[int]] = {}
    several_pairs = len({_pair_key(table, p) for p in range(table.sizes["point"])}) > 1
    for p in range(table.sizes["point"]):
        key: tuple[object, ...] = tuple(table[o].values[p].item() for o in others)
        if several_pairs:
            key += _pair_key(table, p)
        keys.setdefault(key, []).append(p)
    lines = []
    for key, points in keys.items():
        names = [f"{o.rsplit('.', 1)[1]} = {v:g}" for o, v in zip(others, key, strict=False)]
        if several_pairs:
            names.append(f"$E_H$ = {key[-2]:g}, $E_L$ = {key[-1]:g}")
        order = np.argsort(table[axis].values[points], kind="stable")
        lines.append((", ".join(names), np.asarray(points)[order]))
    return lines


def _draw_against(ax: Axes, table: xr.Dataset, axis: str, others: Sequence[str], name: str) -> None:
    """`name` (mean +/- err) against `axis`, one line per `_groups` line."""
    for k, (label, points) in enumerate(_groups(table, axis, others)):
        ax.errorbar(
            table[axis].values[points],
            table[name].values[points],
            yerr=np.nan_to_num(table[f"{name}_err"].values[points]),
            fmt="o-",
            capsize=3,
            color=PAIR_COLORS[k % len(PAIR_COLORS)],
            label=label or None,
        )
    ax.set_xlabel(axis_label(axis), fontsize=8)
    ax.grid(alpha=0.3)
    if any(label for label, _ in _groups(table, axis, others)):
        ax.legend(fontsize=6)


def _window_text(table: xr.Dataset) -> str:
    return f"t = {table.attrs['t_start']:g} to {table.attrs['t_final']:g}"


def sweep_fitness_figure(
    path: str | os.PathLike[str],
    rows: Sequence[tuple[str, str, list[str], xr.Dataset, xr.Dataset]],
    dpi: int = 150,
) -> Path:
    """One row per swept cell parameter: (a) the fitness N_H / N^t (over the competing clones)
    over time, ensemble mean +/- standard error, one line per value; (b) its average over the
    late half (shaded in (a)) against the parameter, mean +/- standard error over the
    realisations.

    Each row is (title, axis, other swept axes, `fitness_series` over (point, time),
    `sweep_fitness_table`)."""
    fig = Figure(figsize=(10.0, 3.8 * len(rows)))
    axes = np.asarray(fig.subplots(len(rows), 2, squeeze=False))
    for (title, axis, others, series, table), (ax_t, ax_p) in zip(rows, axes, strict=True):
        values = table[axis].values
        span = np.ptp(values) or 1.0
        cmap = colormaps["viridis"]
        ax_t.axvspan(table.attrs["t_start"], table.attrs["t_final"], color="0.92", lw=0)
        for p in np.argsort(values, kind="stable"):
            extra = [f"{o.rsplit('.', 1)[1]} = {table[o].values[p]:g}" for o in others]
            draw_fitness_series(
                ax_t,
                series["time"].values,
                series["mean"].values[p],
                series["err"].values[p],
                ", ".join([f"{axis.rsplit('.', 1)[1]} = {values[p]:g}", *extra]),
                color=cmap(0.85 * (values[p] - values.min()) / span),
            )
        ax_t.set_title(f"(a) {title}: fitness over time", fontsize=9)
        ax_t.legend(fontsize=6, loc="best")
        _draw_against(ax_p, table, axis, others, "fitness")
        ax_p.axhline(0.5, color="0.4", ls="--", lw=1)
        ax_p.set_ylim(0, 1)
        ax_p.set_ylabel(f"$N_{{{table.attrs['clone']}}}/N^t$, {_window_text(table)}")
        ax_p.set_title(f"(b) {title}: late-half fitness", fontsize=9)
    fig.tight_layout()
    return save_figure(fig, path, dpi, pdf=True)


def sweep_mixing_figure(
    path: str | os.PathLike[str],
    rows: Sequence[tuple[str, str, list[str], xr.Dataset]],
    dpi: int = 150,
) -> Path:
    """One row per swept motility parameter: (a) the contact mixing (1 mixed, 0 segregated)
    and (b) the interface length per cell (unlike contacts per alive cell) of the competing
    clones against the parameter, each run averaged over the late half of the competition,
    mean +/- standard error over the realisations.

    Each row is (title, axis, other swept axes, `mixing_table`)."""
    fig = Figure(figsize=(10.0, 3.8 * len(rows)))
    axes = np.asarray(fig.subplots(len(rows), 2, squeeze=False))
    for (title, axis, others, table), (ax_m, ax_i) in zip(rows, axes, strict=True):
        _draw_against(ax_m, table, axis, others, "contact_mixing")
        ax_m.axhline(1.0, color="0.4", ls="--", lw=1)
        ax_m.set_ylabel(f"contact mixing, {_window_text(table)}", fontsize=8)
        ax_m.set_title(f"(a) {title}: mixing of the clones", fontsize=9)
        _draw_against(ax_i, table, axis, others, "interface_per_cell")
        ax_i.set_ylabel(f"unlike contacts per alive cell, {_window_text(table)}", fontsize=8)
        ax_i.set_title(f"(b) {title}: interface length per cell", fontsize=9)
    fig.tight_layout()
    return save_figure(fig, path, dpi, pdf=True)
