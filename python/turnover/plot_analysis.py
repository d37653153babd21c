"""Figures of the analyses: competition matrix, homeostatic density, fitness over time.

Each function draws from already computed values (`turnover.analysis.competition`,
`turnover.analysis.homeostasis`), writes one PNG with matplotlib's Agg backend through the object
API (no pyplot, no global state, no display needed) and returns the path.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.colors import Colormap, TwoSlopeNorm
from matplotlib.figure import Figure
from matplotlib.image import AxesImage
from numpy.typing import ArrayLike

from turnover.analysis.theory import active_fraction
from turnover.config import Config
from turnover.plot import save_figure

__all__ = [
    "draw_competition_matrix",
    "draw_fitness_series",
    "draw_homeostasis",
    "plot_competition_matrix",
    "plot_fitness_series",
    "plot_homeostasis",
]

#: ColorBrewer's PuOr: diverging and safe for the common colour-vision deficiencies.
_DIVERGING = "PuOr"
#: Okabe-Ito blue and vermillion (colour-blind safe).
_MEASURED = "#0072B2"
_THEORY = "#D55E00"


def _e_text(e: float) -> str:
    return "∞" if e == math.inf else "-∞" if e == -math.inf else f"{e:g}"


def plot_competition_matrix(
    matrix: xr.DataArray,
    path: str | os.PathLike[str],
    *,
    annotate: bool = True,
    title: str | None = None,
    dpi: int = 150,
) -> Path:
    """Draw the competition matrix N_H / N^t at t_f over (E_H, E_L) (paper Fig. 3a,b).

    The colour map is diverging (PuOr) and centred on 0.5, the neutral fitness, over [0, 1];
    absent pairs (NaN) are grey. Rows are E_H, columns E_L, in the matrix's order.

    Args:
        matrix: a 2D DataArray with dims (E_H, E_L), from
            `turnover.analysis.competition.competition_matrix` (dimensionless values).
        path: the PNG to write.
        annotate: write each value in its cell.
        title: an optional title.
        dpi: resolution.

    Returns:
        The path written.
    """
    rows, columns = matrix.sizes["E_H"], matrix.sizes["E_L"]
    fig = Figure(figsize=(1.0 + 0.55 * columns + 1.5, 1.0 + 0.5 * rows))
    ax = fig.add_subplot()
    image = draw_competition_matrix(ax, matrix, annotate=annotate, title=title)
    bar = fig.colorbar(image, ax=ax)
    bar.set_label("$N_H/N^t$ at $t_f$")
    return save_figure(fig, path, dpi)


def draw_competition_matrix(
    ax: Axes, matrix: xr.DataArray, *, annotate: bool = True, title: str | None = None
) -> AxesImage:
    """`plot_competition_matrix` into an existing Axes; returns the image (for a colour bar)."""
    m = matrix.transpose("E_H", "E_L")
    values = np.ma.masked_invalid(np.asarray(m.values, dtype=np.float64))
    rows = [_e_text(float(e)) for e in m["E_H"].values]
    columns = [_e_text(float(e)) for e in m["E_L"].values]
    cmap = _colormap()
    image = ax.imshow(
        values,
        cmap=cmap,
        norm=TwoSlopeNorm(vmin=0.0, vcenter=0.5, vmax=1.0),
        origin="lower",
        aspect="auto",
    )
    ax.set_xticks(range(len(columns)), columns)
    ax.set_yticks(range(len(rows)), rows)
    ax.set_xlabel("$E_L$")
    ax.set_ylabel("$E_H$")
    if title:
        ax.set_title(title)
    if annotate:
        for i in range(values.shape[0]):
            for j in range(values.shape[1]):
                if values.mask is not np.ma.nomask and values.mask[i, j]:
                    continue
                v = float(values[i, j])
                ax.text(
                    j,
                    i,
                    f"{v:.2f}",
                    ha="center",
                    va="center",
                    fontsize=7,
                    color="white" if abs(v - 0.5) > 0.35 else "black",
                )
    return image


def _colormap() -> Colormap:
    from matplotlib import colormaps

    return colormaps[_DIVERGING].with_extremes(bad="#bbbbbb")


def _positions(e: np.ndarray) -> tuple[np.ndarray, float, float]:
    """x positions of E values: finite E as is, +/-inf beyond the finite range."""
    finite = e[np.isfinite(e)]
    lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (-1.0, 1.0)
    span = max(hi - lo, 1.0)
    x_minus, x_plus = lo - 0.15 * span, hi + 0.15 * span
    x = np.where(e == math.inf, x_plus, np.where(e == -math.inf, x_minus, e))
    return x, x_minus, x_plus


def plot_homeostasis(
    e_values: ArrayLike,
    rho_h: ArrayLike,
    rho_err: ArrayLike,
    path: str | os.PathLike[str],
    theory_rho_t: float | None = None,
    *,
    ylabel: str = r"$\rho_h$ (1/area)",
    config: Config | None = None,
    dpi: int = 150,
) -> Path:
    r"""Draw the measured homeostatic density rho_h(E) with error bars (paper Fig. 3c).

    With `theory_rho_t` = rho~_t (one interacting density for all E, e.g. the mean over the
    runs) the theory curve rho~_t / (1 + k_death / k_deg(E)) = rho~_t * active_fraction(E)
    (paper Eq. activedensity) is drawn too. E = +/-inf are drawn beyond the finite range and
    labelled with the infinity sign.

    Args:
        e_values: E of each run (dimensionless).
        rho_h: measured rho_h (1/length in 1D, 1/area in 2D), e.g. from `homeostatic_values`.
        rho_err: its standard error (same unit).
        path: the PNG to write.
        theory_rho_t: rho~_t for the theory curve (same unit), or None for no curve.
        ylabel: the y-axis label (say 1/length for 1D).
        config: the runs' config, whose model parameters (k_death, T_deg, s) give the theory
            curve (e.g. `turnover.analysis.homeostasis.stored_config` of a homeostasis table);
            None: the engine's defaults.
        dpi: resolution.

    Returns:
        The path written.
    """
    fig = Figure(figsize=(5.0, 3.6))
    draw_homeostasis(
        fig.add_subplot(),
        e_values,
        rho_h,
        rho_err,
        theory_rho_t,
        ylabel=ylabel,
        config=config,
    )
    return save_figure(fig, path, dpi)


def draw_homeostasis(
    ax: Axes,
    e_values: ArrayLike,
    rho_h: ArrayLike,
    rho_err: ArrayLike,
    theory_rho_t: float | None = None,
    *,
    ylabel: str = r"$\rho_h$ (1/area)",
    label: str = "measured",
    color: str = _MEASURED,
    config: Config | None = None,
) -> None:
    """`plot_homeostasis` into an existing Axes (the same arguments, without path and dpi)."""
    e = np.asarray(e_values, dtype=np.float64).ravel()
    rho = np.asarray(rho_h, dtype=np.float64).ravel()
    err = np.asarray(rho_err, dtype=np.float64).ravel()
    order = np.argsort(e)
    e, rho, err = e[order], rho[order], err[order]
    x, x_minus, x_plus = _positions(e)
    ax.errorbar(x, rho, yerr=np.nan_to_num(err), fmt="o", color=color, capsize=3, label=label)
    if theory_rho_t is not None:
        finite = e[np.isfinite(e)]
        if finite.size:
            grid = np.linspace(finite.min(), finite.max(), 200)
            curve = theory_rho_t * np.asarray(active_fraction(grid, config=config))
            ax.plot(
                grid,
                curve,
                "-",
                color=_THEORY,
                label=r"$\tilde\rho_t/(1+k_\mathrm{death}/k_\mathrm{deg})$",
            )
        infinite = e[~np.isfinite(e)]
        if infinite.size:
            xi = np.where(infinite > 0, x_plus, x_minus)
            yi = theory_rho_t * np.asarray(active_fraction(infinite, config=config))
            ax.plot(
                xi,
                np.atleast_1d(yi),
                "s",
                mfc="none",
                color=_THEORY,
                label="theory at ±∞" if finite.size == 0 else None,
            )
    if not np.all(np.isfinite(e)):
        ticks = [
            t
            for t in ax.get_xticks()
            if e[np.isfinite(e)].size == 0
            or e[np.isfinite(e)].min() <= t <= e[np.isfinite(e)].max()
        ]
        labels = [f"{t:g}" for t in ticks]
        if np.any(e == -math.inf):
            ticks, labels = [x_minus, *ticks], ["-∞", *labels]
        if np.any(e == math.inf):
            ticks, labels = [*ticks, x_plus], [*labels, "∞"]
        ax.set_xticks(ticks, labels)
    ax.set_xlabel("degradation factor $E$")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)


def plot_fitness_series(
    times: ArrayLike,
    mean: ArrayLike,
    err: ArrayLike,
    path: str | os.PathLike[str],
    label: str | None = None,
    *,
    dpi: int = 150,
) -> Path:
    """Draw the ensemble-mean fitness N_H / N^t over time with a +/- 1 standard error band.

    Paper Fig. 2b. The neutral value 0.5 is drawn as a dashed line.

    Args:
        times: observation times (time unit).
        mean: ensemble mean of N_H / N^t (dimensionless), from `fitness_series`.
        err: its standard error (NaN draws no band).
        path: the PNG to write.
        label: the legend label, e.g. ``"E_H = 20, E_L = 0"``.
        dpi: resolution.

    Returns:
        The path written.
    """
    fig = Figure(figsize=(5.0, 3.4))
    draw_fitness_series(fig.add_subplot(), times, mean, err, label)
    return save_figure(fig, path, dpi)


def draw_fitness_series(
    ax: Axes,
    times: ArrayLike,
    mean: ArrayLike,
    err: ArrayLike,
    label: str | None = None,
    *,
    color: str = _MEASURED,
    ylabel: str = "$N_H/N^t$",
) -> None:
    """`plot_fitness_series` into an existing Axes; several calls overlay several series."""
    t = np.asarray(times, dtype=np.float64).ravel()
    m = np.asarray(mean, dtype=np.float64).ravel()
    s = np.asarray(err, dtype=np.float64).ravel()
    ax.plot(t, m, "-", color=color, label=label)
    ax.fill_between(t, m - s, m + s, color=color, alpha=0.25, linewidth=0)
    ax.axhline(0.5, color="0.4", linestyle="--", linewidth=1)
    ax.set_ylim(0.0, 1.0)
    ax.set_xlabel("time $t$")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    if label:
        ax.legend(loc="best", fontsize=8)
