"""The paper's figures in its layout, from analysed saved data (never from a simulation).

Each function takes the results of `turnover.analysis` (tables, series, profiles, PIDs) per
geometry, draws one multi-panel figure and writes it as PNG and PDF (`save_figure`); it
returns the PNG's path. Geometries are keyed ``"periodic-1d"``, ``"periodic-2d"``,
``"disk"``; a panel is drawn for each geometry given. Colours: Okabe-Ito, the same per clone
(H blue, L vermillion) and per geometry in every panel.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from turnover._core import growth_regulation
from turnover.analysis.competition import competition_matrix, quadrant_counts
from turnover.analysis.homeostasis import stored_config
from turnover.analysis.theory import active_fraction, degradation_scale, model_parameters
from turnover.config import Config
from turnover.plot import draw_cells, save_figure
from turnover.plot_analysis import (
    draw_competition_matrix,
    draw_fitness_series,
    draw_homeostasis,
)
from turnover.state import State

__all__ = [
    "GEOMETRY_COLORS",
    "GEOMETRY_LABELS",
    "coarsening_figure",
    "confinement_figure",
    "disk_structure_figure",
    "homeostasis_competition_figure",
    "model_functions_figure",
    "pid_figure",
    "snapshot_fitness_figure",
]

#: Per study key: the three geometries, and ``disk-soft``, a colony inside passive tissue (a disk
#: with a passive clone and ``observe.annulus_radius``; `turnover.figures.make`).
GEOMETRY_LABELS = {
    "periodic-1d": "1D periodic",
    "periodic-2d": "2D periodic",
    "disk": "disk",
    "disk-soft": "disk in passive tissue",
}
GEOMETRY_COLORS = {
    "periodic-1d": "#009E73",
    "periodic-2d": "#0072B2",
    "disk": "#CC79A7",
    "disk-soft": "#E69F00",
}
#: The paper's clone set (Fig. 1d).
PAPER_E = (-20.0, -10.0, -5.0, -2.0, 0.0, 2.0, 5.0, 10.0, 20.0)
#: Okabe-Ito in an order that keeps neighbouring pairs apart (colour-blind safe).
PAIR_COLORS = ("#000000", "#E69F00", "#56B4E9", "#009E73", "#CC79A7", "#0072B2", "#D55E00")
_ATOM_LABELS = {
    "unique1": r"unique $\Delta\rho_h$",
    "unique2": r"unique $\Delta P_h$",
    "redundancy": "redundant",
    "synergy": "synergistic",
}


#: The model parameters of the theory of the alive fraction (k_death, T_deg, s).
_THEORY_PARAMETERS = ("death_rate", "degradation_time", "effective_removal_threshold")


def _table_config(table: xr.Dataset) -> Config | None:
    """The config stored with an analysis table (`homeostasis_table`), or None (the engine's
    defaults) for a table without one."""
    return stored_config(table) if table.attrs.get("config") else None


def _pair_label(e_h: float, e_l: float) -> str:
    return f"$E_H$ = {e_h:g}, $E_L$ = {e_l:g}"


def _e_colors(n: int) -> list[tuple[float, float, float, float]]:
    """n colours for a series of E values: viridis without its palest end (colour-blind
    safe, ordered, every colour visible on white)."""
    from matplotlib import colormaps

    cmap = colormaps["viridis"]
    return [cmap(0.85 * k / max(1, n - 1)) for k in range(n)]


def _units(geometry: str) -> tuple[str, str]:
    """(density unit, pressure unit of the virial) of a geometry."""
    return ("1/length", "force") if geometry == "periodic-1d" else ("1/area", "force/length")


def model_functions_figure(
    path: str | os.PathLike[str],
    config: Config | None = None,
    degradation_factors: tuple[float, ...] = PAPER_E,
    dpi: int = 150,
) -> Path:
    r"""Fig. 1c,d: the growth regulation G(F_int) and the degradation profile S(E, g).

    Both are the engine's functions; the parameters come from `config` (default: the
    engine's defaults)."""
    m = model_parameters(config)
    fig = Figure(figsize=(9.0, 3.6))
    ax_g, ax_s = fig.subplots(1, 2)
    force = np.linspace(0.0, 3.0 * float(m["stall_force"]), 300)
    g = [
        growth_regulation(float(f), float(m["stall_force"]), float(m["growth_steepness"]))
        for f in force
    ]
    ax_g.plot(force, g, color="#0072B2")
    ax_g.axvline(float(m["stall_force"]), color="0.5", ls="--", lw=1, label=r"$F_\mathrm{stall}$")
    ax_g.set_xlabel(r"backbone force $F_\mathrm{int}$ (force)")
    ax_g.set_ylabel(r"growth regulation $G(F_\mathrm{int})$")
    ax_g.set_title("(c) pressure-regulated growth", fontsize=10)
    ax_g.legend(fontsize=8)
    ax_g.grid(alpha=0.3)
    grid = np.linspace(0.0, 1.0, 200)
    for e, color in zip(degradation_factors, _e_colors(len(degradation_factors)), strict=True):
        ax_s.plot(grid, degradation_scale(e, grid), color=color, label=f"E = {e:g}")
    ax_s.axhline(float(m["effective_removal_threshold"]), color="0.5", ls=":", lw=1)
    ax_s.set_xlabel(r"degradation progress $g_\mathrm{deg}$")
    ax_s.set_ylabel(r"degradation scale $S(E, g_\mathrm{deg})$")
    ax_s.set_title("(d) dead-cell degradation", fontsize=10)
    ax_s.legend(fontsize=7, ncol=2)
    ax_s.grid(alpha=0.3)
    fig.tight_layout()
    return save_figure(fig, path, dpi, pdf=True)


def snapshot_fitness_figure(
    path: str | os.PathLike[str],
    snapshot: tuple[State, Config, str] | None,
    series: Mapping[str, xr.Dataset],
    dpi: int = 150,
) -> Path:
    """Fig. 2: (a) a snapshot coloured by clone, dead cells shaded by S; (b) N_H / N^t over
    time, ensemble mean +/- standard error, one panel per geometry, one line per pair.

    `series[geometry]` is `fitness_series` of a competition study (dims point, time)."""
    n = len(series) + (snapshot is not None)
    fig = Figure(figsize=(4.2 * n, 3.8))
    axes = np.atleast_1d(fig.subplots(1, n))
    k = 0
    if snapshot is not None:
        state, cfg, title = snapshot
        draw_cells(axes[0], state, cfg, ticks=False)
        axes[0].set_title(f"(a) {title}", fontsize=9)
        k = 1
    for geometry, ds in series.items():
        ax = axes[k]
        for p in range(ds.sizes["point"]):
            point = ds.isel(point=p)
            draw_fitness_series(
                ax,
                ds["time"].values,
                point["mean"].values,
                point["err"].values,
                _pair_label(float(point["E_H"]), float(point["E_L"])),
                color=PAIR_COLORS[p % len(PAIR_COLORS)],
            )
        ax.set_title(f"(b) {GEOMETRY_LABELS.get(geometry, geometry)}", fontsize=10)
        ax.legend(fontsize=6, loc="best")
        k += 1
    fig.tight_layout()
    return save_figure(fig, path, dpi, pdf=True)


def homeostasis_competition_figure(
    path: str | os.PathLike[str],
    homeostasis: Mapping[str, xr.Dataset],
    pairs: Mapping[str, xr.Dataset],
    dpi: int = 150,
) -> Path:
    r"""Fig. 3, one column per geometry: (a,b) competition matrix of the final fitness;
    (c) rho_h(E) with the theory curve rho~_t / (1 + k_death / k_deg(E)) for one rho~_t (the
    mean over E); (d) P_h(E), backbone force and (right axis) virial pressure; (e,f) final
    fitness against Delta rho_h and Delta P_h with the quadrant counts.

    `homeostasis[geometry]` is a `homeostasis_table`, `pairs[geometry]` a `pair_table`."""
    geometries = [g for g in GEOMETRY_LABELS if g in homeostasis or g in pairs]
    fig = Figure(figsize=(4.6 * len(geometries), 16.0))
    axes = np.asarray(fig.subplots(5, len(geometries), squeeze=False))
    for j, geometry in enumerate(geometries):
        name = GEOMETRY_LABELS[geometry]
        density, virial_unit = _units(geometry)
        table = pairs.get(geometry)
        h = homeostasis.get(geometry)
        ax = axes[0, j]
        if table is not None:
            matrix = competition_matrix(
                table["fitness"].values, table["E_H"].values, table["E_L"].values
            )
            image = draw_competition_matrix(ax, matrix, title=f"(a) {name}: $N_H/N^t$ at $t_f$")
            fig.colorbar(image, ax=ax, shrink=0.8)
        else:
            ax.set_axis_off()
        ax = axes[1, j]
        if h is not None:
            rho_t = float(np.nanmean(h["rho_t"].values))
            draw_homeostasis(
                ax,
                h["E"].values,
                h["rho_h"].values,
                h["rho_h_err"].values,
                rho_t,
                ylabel=rf"$\rho_h$ ({density})",
                config=_table_config(h),
            )
            ax.set_title(rf"(c) {name}: theory with one $\tilde\rho_t$ = {rho_t:.3g}", fontsize=9)
            ax = axes[2, j]
            e = h["E"].values
            ax.errorbar(
                e,
                h["P_h"].values,
                yerr=np.nan_to_num(h["P_h_err"].values),
                fmt="o-",
                color="#0072B2",
                capsize=3,
                label=r"$P_h = \langle F_\mathrm{int}\rangle$",
            )
            ax.set_ylabel(r"$P_h$ (force)")
            ax.set_xlabel("degradation factor $E$")
            right = ax.twinx()
            right.errorbar(
                e,
                h["virial_pressure"].values,
                yerr=np.nan_to_num(h["virial_pressure_err"].values),
                fmt="s--",
                color="#D55E00",
                capsize=3,
                label="virial pressure",
            )
            right.set_ylabel(f"virial pressure ({virial_unit})", color="#D55E00")
            ax.set_title(f"(d) {name}: homeostatic pressure", fontsize=9)
            ax.legend(
                handles=[*ax.get_legend_handles_labels()[0], *right.get_legend_handles_labels()[0]],
                fontsize=7,
                loc="best",
            )
            ax.grid(alpha=0.3)
        else:
            axes[1, j].set_axis_off()
            axes[2, j].set_axis_off()
        for row, (key, label, unit) in enumerate(
            (("d_rho", r"\Delta\rho_h", density), ("d_p", r"\Delta P_h", "force")), start=3
        ):
            ax = axes[row, j]
            if table is None or key not in table:
                ax.set_axis_off()
                continue
            keep = ~table["neutral"].values
            f, d = table["fitness"].values[keep], table[key].values[keep]
            err = np.nan_to_num(table["fitness_err"].values[keep])
            ax.errorbar(d, f, yerr=err, fmt="o", color=GEOMETRY_COLORS[geometry], capsize=2)
            ax.axhline(0.5, color="0.4", ls="--", lw=1)
            ax.axvline(0.0, color="0.4", ls="--", lw=1)
            q = quadrant_counts(f, table["d_rho"].values[keep], table["d_p"].values[keep]).sel(
                predictor=key
            )
            c = {
                (f, g): int(q.sel(fitness=f, sign=g))
                for f in ("above", "below")
                for g in ("positive", "negative")
            }
            text = (
                f"above & +: {c['above', 'positive']}   above & -: {c['above', 'negative']}\n"
                f"below & +: {c['below', 'positive']}   below & -: {c['below', 'negative']}"
            )
            ax.text(0.02, 0.02, text, transform=ax.transAxes, fontsize=7, va="bottom")
            ax.set_xlabel(f"${label}$ ({unit})")
            ax.set_ylabel("$N_H/N^t$ at $t_f$")
            ax.set_ylim(0, 1)
            ax.set_title(f"({'e' if row == 3 else 'f'}) {name}", fontsize=9)
            ax.grid(alpha=0.3)
    fig.tight_layout()
    return save_figure(fig, path, dpi, pdf=True)


def confinement_figure(
    path: str | os.PathLike[str],
    regions: xr.Dataset,
    radial: Mapping[float, xr.Dataset],
    dpi: int = 150,
) -> Path:
    """Fig. 4 (disk): (top) local fitness of H at the wall and in the bulk over time, one
    panel per non-neutral pair; (bottom) final local fitness of one clone against each other
    clone over the annuli.

    `regions` is `region_fitness_series` of the disk competition study (dims point, time,
    region); `radial[E]` is `radial_fitness_against_all` for that E."""
    pairs = [
        p
        for p in range(regions.sizes["point"])
        if float(regions["E_H"][p]) != float(regions["E_L"][p])
    ]
    n_top, n_bottom = max(1, len(pairs)), max(1, len(radial))
    n = max(n_top, n_bottom)
    fig = Figure(figsize=(4.0 * n, 7.0))
    axes = np.asarray(fig.subplots(2, n, squeeze=False))
    styles = {"wall": ("#D55E00", "-"), "bulk": ("#0072B2", "-")}
    for k, p in enumerate(pairs):
        ax = axes[0, k]
        point = regions.isel(point=p)
        for region in point["region"].values:
            color, _ = styles.get(str(region), ("0.4", ":"))
            r = point.sel(region=region)
            draw_fitness_series(
                ax,
                regions["time"].values,
                r["mean"].values,
                r["err"].values,
                str(region),
                color=color,
                ylabel="local $N_H/N^t$",
            )
        ax.set_title(f"(a) {_pair_label(float(point['E_H']), float(point['E_L']))}", fontsize=9)
    for k in range(len(pairs), n):
        axes[0, k].set_axis_off()
    for k, (e, ds) in enumerate(sorted(radial.items())):
        ax = axes[1, k]
        colors = _e_colors(ds.sizes["opponent"])
        for i, opponent in enumerate(ds["opponent"].values):
            row = ds.sel(opponent=opponent)
            color = colors[i]
            ax.errorbar(
                ds["radius"].values,
                row["mean"].values,
                yerr=np.nan_to_num(row["err"].values),
                fmt="o-",
                color=color,
                capsize=2,
                label=f"vs E = {opponent:g}",
            )
        ax.axhline(0.5, color="0.4", ls="--", lw=1)
        ax.set_ylim(0, 1)
        ax.set_xlabel("radius $r$ (annulus midpoint)")
        ax.set_ylabel(f"local fitness of E = {e:g} at $t_f$")
        ax.set_title(f"(b) E = {e:g} against the others", fontsize=9)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    for k in range(len(radial), n):
        axes[1, k].set_axis_off()
    fig.tight_layout()
    return save_figure(fig, path, dpi, pdf=True)


def disk_structure_figure(
    path: str | os.PathLike[str],
    snapshot: tuple[State, Config, str] | None,
    profiles: Mapping[float, xr.Dataset],
    dpi: int = 150,
) -> Path:
    r"""Fig. 5 (disk): (a) a snapshot coloured by orientation phi_i and a zoom at the wall;
    (b) nematic order Phi(r); (c) rho_h(r); (d) P_h(r), one curve per E.

    `profiles[E]` is `radial_profiles` of the homeostasis run of that E."""
    fig = Figure(figsize=(18.0, 4.0))
    axes = fig.subplots(1, 5, width_ratios=[1.2, 0.8, 1, 1, 1])
    if snapshot is not None:
        state, cfg, title = snapshot
        draw_cells(axes[0], state, cfg, color_by="orientation", ticks=False)
        wall = float(cfg.domain.wall_radius or 0.0)
        half = max(0.12 * wall, 2.0)
        zoom = axes[1]
        draw_cells(zoom, state, cfg, color_by="orientation", ticks=False)
        zoom.set_xlim(wall - 2.2 * half, wall + 0.3 * half)
        zoom.set_ylim(-1.25 * half, 1.25 * half)
        axes[0].indicate_inset_zoom(zoom, edgecolor="0.3")
        axes[0].set_title(f"(a) {title}", fontsize=8)
        zoom.set_title(r"wall; $\phi_i$: radial +1 (purple), tangential -1 (brown)", fontsize=7)
    else:
        axes[0].set_axis_off()
        axes[1].set_axis_off()
    keys = sorted(profiles)
    colors = _e_colors(len(keys))
    panels = (
        ("nematic_order", r"$\Phi(r)$", "(b) nematic order"),
        ("active_density", r"$\rho_h(r)$ (1/area)", "(c) active density"),
        ("backbone_force", r"$P_h(r)$ (force)", "(d) homeostatic pressure"),
    )
    for ax, (name, ylabel, title) in zip(axes[2:], panels, strict=True):
        for i, e in enumerate(keys):
            ds = profiles[e]
            ax.errorbar(
                ds["radius"].values,
                ds[name].values,
                yerr=np.nan_to_num(ds[f"{name}_err"].values),
                fmt="o-",
                ms=3,
                color=colors[i],
                capsize=2,
                label=f"E = {e:g}",
            )
        if name == "nematic_order":
            ax.axhline(0.0, color="0.4", ls="--", lw=1)
        ax.set_xlabel("radius $r$ (annulus midpoint)")
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=9)
        ax.grid(alpha=0.3)
    axes[2].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    return save_figure(fig, path, dpi, pdf=True)


def pid_figure(
    path: str | os.PathLike[str], results: Mapping[str, xr.Dataset], dpi: int = 150
) -> Path:
    """Fig. 6: the PID atoms over time, one column per sample set (1D, 2D, disk wall, disk
    bulk), one row per atom; the line is the estimate, the band the permutation null (5-95 %),
    thin lines the neighbouring bin counts. Every panel says n and the bin count.

    `results[label]` is `pid_over_time`."""
    labels = list(results)
    fig = Figure(figsize=(max(3.8 * len(labels), 8.0), 10.0))
    axes = np.asarray(fig.subplots(4, len(labels), squeeze=False, sharex="col"))
    for j, label in enumerate(labels):
        ds = results[label]
        t = ds["time"].values
        for i, atom in enumerate(_ATOM_LABELS):
            ax = axes[i, j]
            ax.fill_between(
                t,
                ds["null_lo"].sel(atom=atom),
                ds["null_hi"].sel(atom=atom),
                color="0.8",
                label="permutation null 5-95 %",
            )
            for b in ds["bins"].values:
                if int(b) != int(ds.attrs["bins"]):
                    ax.plot(
                        t,
                        ds["sweep"].sel(bins=b, atom=atom),
                        color="#56B4E9",
                        lw=0.8,
                        label=f"{int(b)} bins",
                    )
            ax.plot(
                t,
                ds["value"].sel(atom=atom),
                color="#0072B2",
                lw=1.8,
                label=f"{ds.attrs['bins']} bins",
            )
            ax.set_ylabel(f"{_ATOM_LABELS[atom]} (bit)")
            ax.grid(alpha=0.3)
            if i == 0:
                ax.set_title(f"{label} (n = {ds.attrs['n']})", fontsize=9)
                ax.legend(fontsize=6, loc="best")
        axes[-1, j].set_xlabel("time $t$")
    first = results[labels[0]].attrs
    fig.suptitle(
        f"samples: {first.get('definition', '?')}; plug-in Williams-Beer PID, "
        f"{first.get('mode', 'uniform_width')} bins, {first.get('n_perm', '?')} permutations",
        fontsize=9,
    )
    fig.tight_layout()
    return save_figure(fig, path, dpi, pdf=True)


def coarsening_figure(
    path: str | os.PathLike[str], series: Mapping[str, xr.Dataset], dpi: int = 150
) -> Path:
    """Coarsening (paper Discussion): unlike-clone contacts per alive cell and the contact
    mixing index over time, ensemble mean +/- standard error over all competition runs,
    one line per geometry.

    `series[geometry]` is a Dataset with ``interface_mean``/``_err`` and ``mixing_mean``/
    ``_err`` over time (`turnover.figures.make` builds it with `ensemble`)."""
    fig = Figure(figsize=(9.0, 3.6))
    ax_i, ax_m = fig.subplots(1, 2)
    for geometry, ds in series.items():
        color = GEOMETRY_COLORS.get(geometry, "0.3")
        name = GEOMETRY_LABELS.get(geometry, geometry)
        for ax, key in ((ax_i, "interface"), (ax_m, "mixing")):
            m, s = ds[f"{key}_mean"].values, np.nan_to_num(ds[f"{key}_err"].values)
            ax.plot(ds["time"].values, m, color=color, label=name)
            ax.fill_between(ds["time"].values, m - s, m + s, color=color, alpha=0.25, lw=0)
    ax_i.set_ylabel("unlike contacts per alive cell")
    ax_m.set_ylabel("contact mixing (1 mixed, 0 segregated)")
    ax_m.axhline(1.0, color="0.4", ls="--", lw=1)
    for ax in (ax_i, ax_m):
        ax.set_xlabel("time $t$")
        ax.axvline(0.0, color="0.6", ls=":", lw=1)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    ax_i.set_title("interface length per cell", fontsize=10)
    ax_m.set_title("mixing of the clones", fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path, dpi, pdf=True)


def alive_fraction_figure(
    path: str | os.PathLike[str], homeostasis: Mapping[str, xr.Dataset], dpi: int = 150
) -> Path:
    r"""Little's law per E: the measured alive fraction N_alive / N_interacting against
    1 / (1 + k_death / k_deg(E)) (paper Eq. activedensity), one series per geometry."""
    fig = Figure(figsize=(5.0, 3.6))
    ax = fig.add_subplot()
    for geometry, h in homeostasis.items():
        ax.errorbar(
            h["E"].values,
            h["alive_fraction"].values,
            yerr=np.nan_to_num(h["alive_fraction_err"].values),
            fmt="o",
            capsize=3,
            color=GEOMETRY_COLORS.get(geometry, "0.3"),
            label=GEOMETRY_LABELS.get(geometry, geometry),
        )
    e = np.linspace(min(PAPER_E), max(PAPER_E), 200)
    label = r"$1/(1+k_\mathrm{death}/k_\mathrm{deg}(E))$"
    # one curve per set of model parameters (one for studies of the same model)
    curves: dict[tuple[float | None, ...], list[str]] = {}
    for geometry, h in homeostasis.items():
        m = model_parameters(_table_config(h))
        key = tuple(float(m[k]) for k in _THEORY_PARAMETERS)
        curves.setdefault(key, []).append(GEOMETRY_LABELS.get(geometry, geometry))
    for (k_death, t_deg, threshold), names in (curves or {(None, None, None): []}).items():
        ax.plot(
            e,
            active_fraction(e, k_death, t_deg, threshold),
            color="#D55E00",
            label=label if len(curves) < 2 else f"{label}, {', '.join(names)}",
        )
    ax.set_xlabel("degradation factor $E$")
    ax.set_ylabel(r"alive fraction $N_\mathrm{alive}/N_\mathrm{interacting}$")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return save_figure(fig, path, dpi, pdf=True)
