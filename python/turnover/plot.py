"""Figures from saved or current data; plotting never runs a simulation.

`snapshot` draws the cells of one `State`; `clone_fractions` the composition over time,
`clone_counts` the cells per clone over time; `run_figures` draws those three for one run
directory (`turnover plot`). Each writes a PNG and returns its path. They use matplotlib's
object API (no pyplot), so they change no global matplotlib state and work without a display.
"""

from __future__ import annotations

import io
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
from matplotlib.collections import EllipseCollection
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Rectangle

from turnover._atomic import atomic_write
from turnover.analysis.theory import degradation_scale
from turnover.config import Config
from turnover.state import State

#: Okabe-Ito (colour-blind safe): blue, vermillion, bluish green, orange, sky blue, reddish
#: purple, yellow, black. Clone k has colour k in every figure.
_PALETTE = (
    "#0072B2",
    "#D55E00",
    "#009E73",
    "#E69F00",
    "#56B4E9",
    "#CC79A7",
    "#F0E442",
    "#000000",
)
_DEAD_TINT = np.array([0.82, 0.82, 0.82])
#: 1D rings longer than this are drawn as several stacked rows (in node diameters).
_RING_ROW_LENGTH = 100.0


def clone_color(index: int) -> tuple[float, float, float]:
    """The colour of clone `index`, the same in every figure."""
    return to_rgb(_PALETTE[index % len(_PALETTE)])


def _clone_label(clone: dict[str, object], passive: bool = False) -> str:
    if passive:
        return f"{clone['name']} (passive)"
    e = float(clone["degradation_factor"])  # type: ignore[arg-type]
    e_text = "∞" if e == math.inf else "-∞" if e == -math.inf else f"{e:g}"
    return f"{clone['name']} (E = {e_text})"


def snapshot(
    state: State,
    config: Config,
    path: str | os.PathLike[str],
    *,
    title: str | None = None,
    color_by: str = "clone",
    zoom_wall: bool = False,
    dpi: int = 150,
) -> Path:
    """A figure of every cell (`draw_cells`) with axis labels, title and legend or colour
    bar; ``zoom_wall`` (disk) adds an inset magnifying a stretch of the wall. Lengths in node
    diameters. Returns `path`.
    """
    domain = config.domain
    kind = domain.kind
    if kind == "periodic-2d":
        size = np.asarray(domain.periods, dtype=np.float64)
        fig = Figure(figsize=(7.5, 0.5 + 6.5 * size[1] / size[0]))
        where = f"periodic box {size[0]:g} x {size[1]:g}"
    elif kind == "disk":
        fig = Figure(figsize=(7.5, 7.0))
        where = f"disk of radius {domain.wall_radius:g}"
    elif kind == "periodic-1d":
        length = domain.periods[0]
        rows, row_length, row_gap = _ring_rows(length, float(config.model["node_radius"]))
        fig = Figure(figsize=(12.0, 2.0 + 12.0 * rows * row_gap / row_length))
        where = f"ring of length {length:g}"
    else:
        raise ValueError(f"unknown geometry kind {kind!r}")
    ax = fig.add_subplot()
    colorbar = draw_cells(ax, state, config, color_by=color_by, zoom_wall=zoom_wall)
    if domain.dimension == 1:
        ax.set_xlabel("position along the ring, from the row's start (node diameters)")
        ax.set_ylabel("row start")
    else:
        ax.set_xlabel("x (node diameters)")
        ax.set_ylabel("y (node diameters)")
    n = len(state)
    alive = int(np.count_nonzero(state.alive))
    ax.set_title(
        title or f"t = {state.time:.1f}: {alive} alive, {n - alive} dead cells ({where})",
        fontsize=10,
    )
    if colorbar is not None:
        mappable, label = colorbar
        fig.colorbar(mappable, ax=ax, shrink=0.7, label=label)
    else:
        handles = [
            Line2D(
                [],
                [],
                marker="o",
                ls="",
                mfc=clone_color(k),
                mec="0.3",
                ms=8,
                label=_clone_label(c, bool(params["passive"])),
            )
            for k, (c, params) in enumerate(
                zip(config.clones, config.clone_parameters(), strict=True)
            )
        ]
        handles.append(Patch(fc=_DEAD_TINT, ec="0.5", label="dead, shaded by S (grey: S = 0)"))
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9)
    return save_figure(fig, path, dpi)


def draw_cells(
    ax: Any,
    state: State,
    config: Config,
    *,
    color_by: str = "clone",
    zoom_wall: bool = False,
    ticks: bool = True,
) -> tuple[Any, str] | None:
    """Draw every cell of `state` into `ax` as its two disks of radius R at the nodes, alive
    cells on top of dead ones, and set the limits to the domain.

    ``color_by="clone"``: colour = clone; a dead cell is shaded from its clone's colour
    (S = 1) to light grey (S = 0) by its degradation scale S(E, g_deg) (paper Fig. 2a).
    ``color_by="orientation"``: in the disk phi_i = 2 (r_hat . e)^2 - 1 (+1 radial,
    -1 tangential; paper Fig. 5a), elsewhere the backbone angle mod pi; dead cells grey.
    Periodic box: positions wrapped into [0, Lx) x [0, Ly), disks cut by an edge drawn on
    both sides, the box outlined. Disk: the wall circle of radius R_c (``zoom_wall``: an
    inset at (R_c, 0)). 1D ring: stacked rows of 100. ``ticks=False`` for a figure panel or a
    movie frame. Returns (mappable, label) for a colour bar (orientation) or None (clone: the
    colours are `clone_color`).
    """
    radius = float(config.model["node_radius"])
    domain = config.domain
    n = len(state)
    clone = state.clone
    if n and (clone.min() < 0 or clone.max() >= len(config.clones)):
        raise ValueError(
            f"state has clone indices {clone.min()} to {clone.max()}, the config has "
            f"{len(config.clones)} clones (indices 0 to {len(config.clones) - 1})"
        )
    if color_by not in ("clone", "orientation"):
        raise ValueError(f"color_by = {color_by!r}: allowed 'clone' or 'orientation'")
    xy = state.nodes.reshape(2 * n, 2)
    cell_faces, colorbar = _cell_faces(state, config, color_by)
    node_faces = np.repeat(cell_faces, 2, axis=0)
    node_alive = np.repeat(state.alive, 2)
    kind = domain.kind
    if kind == "periodic-2d":
        size = np.asarray(domain.periods, dtype=np.float64)
        xy, index = _periodic_images(np.mod(xy, size), size, radius)
        node_faces, node_alive = node_faces[index], node_alive[index]
    elif kind == "periodic-1d":
        length = domain.periods[0]
        rows, row_length, row_gap = _ring_rows(length, radius)
        x = np.mod(xy[:, 0], length)
        row = np.minimum((x // row_length).astype(np.int64), rows - 1)
        xy = np.stack([x - row * row_length, -row * row_gap], axis=1)
    elif kind != "disk":
        raise ValueError(f"unknown geometry kind {kind!r}")
    ax.set_aspect("equal")
    order = np.argsort(node_alive, kind="stable")
    xy, node_faces = xy[order], node_faces[order]
    _draw_disks(ax, xy, node_faces, radius)
    if kind == "periodic-2d":
        ax.add_patch(Rectangle((0, 0), size[0], size[1], fill=False, lw=1.0, ec="0.2"))
        ax.set_xlim(0, size[0])
        ax.set_ylim(0, size[1])
    elif kind == "disk":
        wall = float(domain.wall_radius)
        ax.add_patch(Circle((0, 0), wall, fill=False, lw=1.5, ec="0.2"))
        if zoom_wall:
            _wall_inset(ax, xy, node_faces, radius, wall)
        ax.set_xlim(-wall - radius, wall + radius)
        ax.set_ylim(-wall - radius, wall + radius)
    else:
        for r in range(rows):
            strip = Rectangle(
                (0, -r * row_gap - radius), row_length, 2 * radius, fc="0.95", ec="0.6", lw=0.5
            )
            strip.set_zorder(0)
            ax.add_patch(strip)
        ax.set_xlim(-radius, row_length + radius)
        ax.set_ylim(-(rows - 1) * row_gap - 2 * radius, 2 * radius)
        ax.set_yticks([-r * row_gap for r in range(rows)])
        ax.set_yticklabels([f"{r * row_length:g}" for r in range(rows)])
    if not ticks:
        ax.set_xticks([])
        ax.set_yticks([])
    return colorbar


def _ring_rows(length: float, radius: float) -> tuple[int, float, float]:
    """How a ring is laid out: rows of at most `_RING_ROW_LENGTH`, their length and spacing."""
    rows = max(1, math.ceil(length / _RING_ROW_LENGTH - 1e-9))
    return rows, length / rows, 4.0 * radius


def _cell_faces(
    state: State, config: Config, color_by: str
) -> tuple[npt.NDArray[np.float64], tuple[Any, str] | None]:
    """Face colour of each cell, and (mappable, label) for a colour bar or None."""
    n = len(state)
    alive = np.asarray(state.alive, dtype=bool)
    faces = np.empty((n, 3))
    if color_by == "clone":
        e = np.array([float(c["degradation_factor"]) for c in config.clones])[state.clone]
        # each clone's own T_deg (docs/model.md, Cell types)
        t_deg = np.array([p["degradation_time"] for p in config.clone_parameters()])
        death = np.where(alive, np.nan, np.asarray(state.death_time, dtype=np.float64))
        g = (state.time - death) / t_deg[state.clone]
        scale = np.where(alive, 1.0, degradation_scale(e, np.where(alive, 0.0, g)))
        base = np.array([clone_color(int(k)) for k in state.clone]).reshape(n, 3)
        faces[:] = scale[:, None] * base + (1 - scale[:, None]) * _DEAD_TINT
        return faces, None
    from matplotlib import colormaps
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    e_axis = np.stack([np.cos(state.angle), np.sin(state.angle)], axis=1).reshape(n, 2)
    if config.domain.wall_radius is not None:
        center = np.asarray(state.center, dtype=np.float64).reshape(n, 2)
        r_hat = center / np.maximum(np.linalg.norm(center, axis=1, keepdims=True), 1e-12)
        value = 2 * np.sum(r_hat * e_axis, axis=1) ** 2 - 1
        cmap, norm = colormaps["PuOr"], Normalize(-1.0, 1.0)
        label = r"$\phi_i = 2(\hat r\cdot e)^2 - 1$ (+1 radial, -1 tangential)"
    else:
        value = np.mod(np.asarray(state.angle, dtype=np.float64), math.pi)
        cmap, norm = colormaps["twilight"], Normalize(0.0, math.pi)
        label = "backbone angle mod $\\pi$"
    faces[:] = cmap(norm(value))[:, :3]
    faces[~alive] = _DEAD_TINT
    return faces, (ScalarMappable(norm=norm, cmap=cmap), label)


def _draw_disks(ax: Any, xy: npt.NDArray[np.float64], faces: npt.NDArray[np.float64], r: float):
    diameters = np.full(xy.shape[0], 2.0 * r)
    ax.add_collection(
        EllipseCollection(
            diameters,
            diameters,
            np.zeros(xy.shape[0]),
            units="xy",
            offsets=xy,
            offset_transform=ax.transData,
            facecolors=faces,
            edgecolors=0.6 * faces,
            linewidths=0.3,
        )
    )


def _wall_inset(ax: Any, xy: Any, faces: Any, radius: float, wall: float) -> None:
    """An inset magnifying the wall around (R_c, 0): a window of a fifth of R_c."""
    half = max(0.1 * wall, 3 * radius)
    inset = ax.inset_axes((0.62, 0.62, 0.36, 0.36))
    near = np.hypot(xy[:, 0] - wall, xy[:, 1]) < 3 * half
    _draw_disks(inset, xy[near], faces[near], radius)
    inset.add_patch(Circle((0, 0), wall, fill=False, lw=1.5, ec="0.2"))
    inset.set_xlim(wall - 1.6 * half, wall + 0.4 * half)
    inset.set_ylim(-half, half)
    inset.set_aspect("equal")
    inset.set_xticks([])
    inset.set_yticks([])
    ax.indicate_inset_zoom(inset, edgecolor="0.3")


def _periodic_images(
    xy: npt.NDArray[np.float64], size: npt.NDArray[np.float64], radius: float
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]]:
    """Wrapped positions plus the images of nodes within R of an edge (one per edge and
    corner crossed), so that a disk cut by the box edge shows on both sides.

    Returns the positions and, for each, the index of the node it images."""
    points = [xy]
    index = [np.arange(xy.shape[0])]
    for sx in (-1, 0, 1):
        for sy in (-1, 0, 1):
            if sx == 0 and sy == 0:
                continue
            near = np.ones(xy.shape[0], dtype=bool)
            for axis, s in ((0, sx), (1, sy)):
                if s == 1:  # near the low edge: its image lies past the high edge
                    near &= xy[:, axis] < radius
                elif s == -1:
                    near &= xy[:, axis] > size[axis] - radius
            shift = np.array([sx, sy]) * size
            points.append(xy[near] + shift)
            index.append(np.flatnonzero(near))
    return np.concatenate(points), np.concatenate(index)


def clone_fractions(
    times: Sequence[float] | npt.ArrayLike,
    counts: npt.ArrayLike,
    clone_names: Sequence[str],
    path: str | os.PathLike[str],
    *,
    death_rate: float | None = None,
    dpi: int = 150,
) -> Path:
    """Plot each clone's fraction N_clone / N_total over time (the fitness of docs/output.md).

    `counts` is (n_times, n_clones): cells of each clone present (alive plus dead, until
    removal). Shades the equilibration t < 0 (labels not inherited) and marks 0.5. With
    `death_rate` (k_death) a top axis shows generations t k_death / ln 2. Returns `path`.
    """
    times = np.asarray(times, dtype=np.float64)
    counts = np.asarray(counts, dtype=np.float64)
    if times.ndim != 1 or counts.shape != (times.shape[0], len(clone_names)):
        raise ValueError(
            f"counts has shape {counts.shape}; expected (n_times, n_clones) ="
            f" ({times.shape[0] if times.ndim == 1 else '?'}, {len(clone_names)})"
        )
    total = counts.sum(axis=1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        fraction = np.where(total > 0, counts / total, np.nan)

    fig = Figure(figsize=(8.0, 4.5))
    ax = fig.add_subplot()
    if times.size and times.min() < 0:
        ax.axvspan(
            times.min(),
            min(0.0, times.max()),
            fc="0.9",
            ec="none",
            label="equilibration (labels not inherited)",
        )
    for k, name in enumerate(clone_names):
        ax.plot(times, fraction[:, k], color=clone_color(k), lw=1.5, label=name)
    ax.axhline(0.5, ls="--", lw=1.0, color="0.4", label="1/2")
    if times.size:
        ax.set_xlim(times.min(), times.max())
    ax.set_ylim(0.0, 1.0)
    ax.set_xlabel("time t (time units)")
    ax.set_ylabel("fraction N_clone / N_total (alive + dead)")
    if death_rate is not None and death_rate > 0:
        per_generation = math.log(2.0) / death_rate
        top = ax.secondary_xaxis(
            "top", functions=(lambda t: t / per_generation, lambda g: g * per_generation)
        )
        top.set_xlabel("generations t k_death / ln 2")
    ax.legend(loc="best", fontsize=9)
    ax.grid(alpha=0.3)
    return save_figure(fig, path, dpi)


def clone_counts(
    times: Sequence[float] | npt.ArrayLike,
    alive: npt.ArrayLike,
    dead: npt.ArrayLike,
    clone_names: Sequence[str],
    path: str | os.PathLike[str],
    *,
    dpi: int = 150,
) -> Path:
    """Plot each clone's alive cells (solid) and dead cells not yet removed (dotted) over
    time, and all alive cells (black); `alive` and `dead` are (n_times, n_clones). Shades the
    equilibration t < 0. Returns `path`."""
    times = np.asarray(times, dtype=np.float64)
    alive = np.asarray(alive, dtype=np.float64)
    dead = np.asarray(dead, dtype=np.float64)
    fig = Figure(figsize=(8.0, 4.5))
    ax = fig.add_subplot()
    if times.size and times.min() < 0:
        ax.axvspan(times.min(), min(0.0, times.max()), fc="0.9", ec="none", label="equilibration")
    if len(clone_names) > 1:
        ax.plot(times, alive.sum(axis=1), color="0.1", lw=1.5, label="alive, all clones")
    for k, name in enumerate(clone_names):
        ax.plot(times, alive[:, k], color=clone_color(k), lw=1.5, label=f"{name} alive")
        ax.plot(times, dead[:, k], color=clone_color(k), lw=1.2, ls=":", label=f"{name} dead")
    if times.size:
        ax.set_xlim(times.min(), times.max())
    ax.set_ylim(bottom=0.0)
    ax.set_xlabel("time t (time units)")
    ax.set_ylabel("cells")
    ax.legend(loc="best", fontsize=9)
    ax.grid(alpha=0.3)
    return save_figure(fig, path, dpi)


def run_figures(
    run_dir: str | os.PathLike[str], out: str | os.PathLike[str] | None = None
) -> list[Path]:
    """A quick look at one run directory (`turnover plot`): ``fitness.png`` (each competing
    clone's N_clone / N^t over time, N^t over the competing clones, so a passive clone is
    left out, docs/model.md, Cell types; runs with two or more), ``counts.png`` (alive and dead
    cells per clone over time) and ``last-frame.png`` (the last trajectory frame, or the last
    checkpoint's cells without a trajectory), written into `out` (default ``run_dir/plots``),
    replacing those three files. Reads saved files only. Returns the paths written."""
    from turnover.io.observables import read_observables
    from turnover.io.run_dir import CHECKPOINT_FILE, OBSERVABLES_FILE, TRAJECTORY_FILE, describe
    from turnover.io.trajectory import frame_count, read_frame
    from turnover.simulation import Simulation

    run_dir = Path(run_dir)
    info = describe(run_dir)  # refuses what is not a run directory
    config = info["config"]
    target = run_dir / "plots" if out is None else Path(out)
    if not (run_dir / OBSERVABLES_FILE).exists():
        raise FileNotFoundError(f"{run_dir}: no {OBSERVABLES_FILE} yet (the run has not started)")
    ds = read_observables(run_dir / OBSERVABLES_FILE)
    names = [str(c["name"]) for c in config.clones]
    competing = config.competing_clones()
    # the generations axis needs one k_death: that of the competing clones where they share it
    rates = {p["death_rate"] for p in config.clone_parameters() if not p["passive"]}
    times = ds["time"].values
    target.mkdir(parents=True, exist_ok=True)
    written = []
    if len(competing) > 1:
        written.append(
            clone_fractions(
                times,
                ds["count_total"].sel(clone=competing).values,
                competing,
                target / "fitness.png",
                death_rate=rates.pop() if len(rates) == 1 else None,
            )
        )
    written.append(
        clone_counts(
            times, ds["count_alive"].values, ds["count_dead"].values, names, target / "counts.png"
        )
    )
    trajectory = run_dir / TRAJECTORY_FILE
    if trajectory.exists() and frame_count(trajectory) > 0:
        state, source = read_frame(trajectory, -1), "last frame"
    elif (run_dir / CHECKPOINT_FILE).exists():
        state = Simulation.load_checkpoint(run_dir / CHECKPOINT_FILE).state()
        source = "last checkpoint (no trajectory)"
    else:
        return written
    alive = int(np.count_nonzero(state.alive))
    title = (
        f"{run_dir.name}, {source}: t = {state.time:.1f}, {alive} alive, {len(state) - alive} dead"
    )
    written.append(snapshot(state, config, target / "last-frame.png", title=title))
    return written


def save_figure(
    fig: Figure, path: str | os.PathLike[str], dpi: int = 150, *, pdf: bool = False
) -> Path:
    """Write `fig` as PNG to `path` atomically, and with ``pdf=True`` also as PDF next to it
    (same name, ``.pdf``). Returns the PNG's path."""
    path = Path(path)
    for fmt, target in (("png", path), ("pdf", path.with_suffix(".pdf")))[: 2 if pdf else 1]:
        buffer = io.BytesIO()
        fig.savefig(buffer, format=fmt, dpi=dpi, bbox_inches="tight")
        atomic_write(target, buffer.getvalue())
    return path
