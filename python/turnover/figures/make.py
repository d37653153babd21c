"""`turnover figures`: every analysis and figure that a set of study directories supports.

`make_figures` loads each study (`turnover.load_study`), computes the analyses of
`turnover.analysis` from the saved observables and trajectories only, writes the paper's
figures (`turnover.figures.paper`), a movie, the analysis tables as CSV, and
``figures.json``: what was written, what was skipped and why, the studies used and the code
version.
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from turnover._atomic import atomic_write
from turnover._provenance import __version__, git_commit, now
from turnover.analysis.competition import fitness_series
from turnover.analysis.confinement import (
    radial_fitness_against_all,
    radial_profiles,
    region_fitness_series,
)
from turnover.analysis.ensemble import ensemble
from turnover.analysis.pid_time import pid_over_time, pid_samples
from turnover.analysis.tables import homeostasis_table, pair_table
from turnover.config import Config
from turnover.figures import paper
from turnover.figures.movie import movie
from turnover.io.study_dir import axis_value, load_study, require_index
from turnover.io.trajectory import frame_count, read_frame
from turnover.study import StudyError

__all__ = ["FigureReport", "make_figures"]

#: What a call wrote and skipped, in the figure directory.
RECORD_FILE = "figures.json"
#: Fewer non-neutral pairs than this give no PID (a 2 x 2 x 2 table of 2 samples says nothing).
MIN_PID_SAMPLES = 3


@dataclass
class FigureReport:
    """What `make_figures` did: files written (with the seconds each took) and skipped items."""

    out: Path
    written: list[tuple[Path, float]] = field(default_factory=list)
    skipped: list[tuple[str, str]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    #: Per PID sample set: n, the sample definition, bins, mode, permutations, dropped pairs.
    pid: dict[str, dict[str, Any]] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        return {
            "written": [{"file": str(p), "seconds": round(s, 2)} for p, s in self.written],
            "skipped": [{"item": i, "reason": r} for i, r in self.skipped],
            "notes": self.notes,
            "pid": self.pid,
        }


@dataclass
class _Study:
    path: Path
    geometry: str
    homeostasis: xr.Dataset | None
    competition: xr.Dataset | None
    config: Config


def _load(path: Path, report: FigureReport, select: Mapping[str, str]) -> _Study:
    index = require_index(path)
    axes = _sweep_axes(index)
    for key in select:
        if key not in axes:
            swept = ", ".join(axes) if axes else "no parameter"
            raise StudyError(f"{path}: select {key}: the study sweeps {swept}")
    for key, values in axes.items():
        if len(values) > 1 and key not in select:
            raise StudyError(
                f"{path}: the study sweeps {key} ({', '.join(values)}); the figures show one "
                f"value of each swept parameter: select one, e.g. --select {key}={values[0]}"
            )
    loaded: dict[str, xr.Dataset | None] = {}
    for kind in ("homeostasis", "competition"):
        if not any(p["kind"] == kind for p in index["points"]):
            loaded[kind] = None
            continue
        try:
            ds = load_study(path, kind, incomplete=True)
        except StudyError as e:
            report.skipped.append((f"{path.name}: {kind} runs", str(e)))
            loaded[kind] = None
            continue
        ds = _select(ds, select, path)
        missing = int((~ds["finished"].values).sum())
        if missing:
            report.notes.append(
                f"{path}: {missing} of {ds['finished'].size} {kind} runs have not finished; "
                "the figures use the finished ones"
            )
        loaded[kind] = ds
    first = next((d for d in loaded.values() if d is not None), None)
    if first is None:
        raise StudyError(f"{path}: no run of the study has finished")
    if select:
        chosen = ", ".join(f"{k} = {v}" for k, v in select.items())
        report.notes.append(f"{path}: the state points with {chosen}")
    return _Study(
        path,
        str(first.attrs["geometry"]),
        loaded["homeostasis"],
        loaded["competition"],
        Config.from_toml_text(first.attrs["config"]),
    )


def _sweep_axes(index: dict[str, Any]) -> dict[str, list[str]]:
    """The sweep axes of a study and their values, as text the way `load_study`'s
    coordinates hold them (a box size as 16x16), from its index."""
    axes: dict[str, list[str]] = {}
    for point in index["points"]:
        for key, value in point["axes"].items():
            values = axes.setdefault(key, [])
            if str(axis_value(value)) not in values:
                values.append(str(axis_value(value)))
    return axes


def _select(ds: xr.Dataset, select: Mapping[str, str], path: Path) -> xr.Dataset:
    """The state points of `ds` whose sweep coordinates have the selected values."""
    keep = np.ones(ds.sizes["point"], dtype=bool)
    for key, text in select.items():
        values = ds[key].values
        if np.issubdtype(values.dtype, np.number):
            try:
                wanted = float(text)
            except ValueError:
                raise StudyError(f"{path}: select {key}={text}: {key} is a number") from None
            keep &= np.isclose(values.astype(float), wanted, rtol=1e-12, atol=0.0)
        else:
            keep &= values.astype(str) == text
    if not keep.any():
        chosen = ", ".join(f"{k}={v}" for k, v in select.items())
        raise StudyError(f"{path}: no state point has {chosen}")
    return ds.isel(point=np.flatnonzero(keep))


#: Where a snapshot or movie is taken from first: the 2D box shows the most.
_SNAPSHOT_ORDER = ("periodic-2d", "disk", "periodic-1d")


def _snapshot_run(study: _Study) -> tuple[Path, Config] | None:
    """The first finished competition run with a trajectory (else homeostasis run)."""
    for ds in (study.competition, study.homeostasis):
        if ds is None:
            continue
        for p in range(ds.sizes["point"]):
            for r in range(ds.sizes["realisation"]):
                if not bool(ds["finished"].values[p, r]):
                    continue
                run = study.path / str(ds["run_dir"].values[p, r])
                gsd = run / "trajectory.gsd"
                if gsd.exists() and frame_count(gsd) > 0:
                    return run, Config.from_toml(run / "config.toml")
    return None


def make_figures(
    studies: Sequence[str | os.PathLike[str]],
    out: str | os.PathLike[str],
    *,
    pid_times: int = 40,
    pid_permutations: int = 200,
    pid_definition: str = "pair-mean",
    movie_frames: int = 200,
    select: Mapping[str, str] | None = None,
    progress: Callable[[str, int], None] | None = None,
    overwrite: bool = False,
) -> FigureReport:
    """Analyse the studies and write every figure they support into `out`.

    Studies are keyed by geometry (one study per geometry; a second study of the same
    geometry is skipped with a note). Figures that need data the studies lack are skipped,
    with the reason, in the report and in ``figures.json``.

    Args:
        studies: study directories (``turnover sweep --out``).
        out: the figure directory (created).
        pid_times: times of the PID over time (evenly spread over t >= 0).
        pid_permutations: permutations of each PID null.
        pid_definition: what one PID sample is, ``"pair-mean"`` or ``"realisation"``
            (`pid_samples`).
        movie_frames: most frames of the movie.
        select: one value per sweep axis of the studies (``{"dt": "0.002"}``): the figures
            show those state points. A study that sweeps a parameter needs a value for it.
        progress: called before each step with a short text and the number of steps
            planned (known once the studies are loaded; a bar's total).
        overwrite: replace the figures in a non-empty `out`: the files its figures.json
            lists are removed first (after the studies have loaded), so that no figure of an
            earlier call survives that this one does not write. Without it a non-empty `out`
            is refused.

    Raises `StudyError` for a study directory that cannot be read or a non-empty `out`
    without `overwrite`.
    """
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise StudyError(f"{out}: exists and is not a directory")
    if not overwrite and out.is_dir() and any(out.iterdir()):
        raise StudyError(
            f"{out}: exists and is not empty; pass --overwrite (overwrite=True) to replace the "
            f"figures in it (the files its {RECORD_FILE} lists are removed), or choose a new "
            "directory"
        )
    report = FigureReport(out)
    # steps: load each study, analyse each geometry, the figures, the PID of each sample set
    planned = 2 * len(studies) + len(_FIGURE_STEPS)

    def say(text: str) -> None:
        if progress is not None:
            progress(text, planned)

    by_geometry: dict[str, _Study] = {}
    for path in map(Path, studies):
        say(f"loading {path}")
        study = _load(path, report, select or {})
        if study.geometry in by_geometry:
            report.notes.append(f"{path}: a second {study.geometry} study; only the first is used")
            continue
        by_geometry[study.geometry] = study
    ordered = [by_geometry[g] for g in paper.GEOMETRY_LABELS if g in by_geometry]
    planned = len(studies) + len(ordered) + len(_FIGURE_STEPS)
    planned += sum(
        3 if s.geometry == "disk" else 1
        for s in ordered
        if s.competition is not None and s.homeostasis is not None
    )
    out.mkdir(parents=True, exist_ok=True)
    _remove_earlier_figures(out)

    def write(name: str, make: Callable[[], Path | None]) -> None:
        assert name in _FIGURE_STEPS, name
        say(name)
        start = time.perf_counter()
        try:
            path = make()
        except _Skip as e:
            report.skipped.append((name, str(e)))
            return
        if path is not None:
            report.written.append((path, time.perf_counter() - start))
            if path.suffix == ".png" and path.with_suffix(".pdf").exists():
                report.written.append((path.with_suffix(".pdf"), 0.0))

    # analyses
    homeo, pairs, series, coarsening = {}, {}, {}, {}
    for s in ordered:
        say(f"analysing {s.geometry}")
        if s.homeostasis is not None:
            homeo[s.geometry] = homeostasis_table(s.homeostasis)
            table = homeo[s.geometry]
            _csv(
                table.drop_dims("region", errors="ignore"),
                out / f"homeostasis-{s.geometry}.csv",
                report,
            )
            if "region" in table.dims:
                regional = table[[v for v in table.data_vars if "region" in table[v].dims]]
                _csv(regional, out / f"homeostasis-regions-{s.geometry}.csv", report)
        if s.competition is not None:
            pairs[s.geometry] = pair_table(s.competition, homeo.get(s.geometry))
            _csv(pairs[s.geometry], out / f"pairs-{s.geometry}.csv", report)
            series[s.geometry] = fitness_series(s.competition).compute()
            if "interface_per_cell" in s.competition:
                runs = s.competition[["interface_per_cell", "contact_mixing"]].stack(
                    run=("point", "realisation")
                )
                interface = ensemble(runs["interface_per_cell"], "run")
                mixing = ensemble(runs["contact_mixing"], "run")
                coarsening[s.geometry] = xr.Dataset(
                    {
                        "interface_mean": interface["mean"],
                        "interface_err": interface["err"],
                        "mixing_mean": mixing["mean"],
                        "mixing_err": mixing["err"],
                    }
                ).compute()

    write(
        "fig1-model-functions.png",
        lambda: paper.model_functions_figure(
            out / "fig1-model-functions.png", ordered[0].config if ordered else None
        ),
    )

    def fig2() -> Path:
        if not series:
            raise _Skip("no competition runs")
        snap = None
        for s in sorted(ordered, key=lambda s: _SNAPSHOT_ORDER.index(s.geometry)):
            found = _snapshot_run(s)
            if found is not None:
                run, cfg = found
                state = read_frame(run / "trajectory.gsd", -1)
                snap = (
                    state,
                    cfg,
                    f"{paper.GEOMETRY_LABELS[s.geometry]}, {run.parent.name}, t = {state.time:g}",
                )
                break
        if snap is None:
            report.skipped.append(
                (
                    "fig2 panel (a) snapshot",
                    "no run has a trajectory ([observe] snapshot_every = 0)",
                )
            )
        return paper.snapshot_fitness_figure(out / "fig2-snapshot-fitness.png", snap, series)

    write("fig2-snapshot-fitness.png", fig2)

    def fig3() -> Path:
        if not homeo and not pairs:
            raise _Skip("no finished runs")
        return paper.homeostasis_competition_figure(
            out / "fig3-homeostasis-competition.png", homeo, pairs
        )

    write("fig3-homeostasis-competition.png", fig3)

    def alive() -> Path:
        if not homeo:
            raise _Skip("no homeostasis runs")
        return paper.alive_fraction_figure(out / "alive-fraction.png", homeo)

    write("alive-fraction.png", alive)
    disk = by_geometry.get("disk")

    def fig4() -> Path:
        if disk is None or disk.competition is None:
            raise _Skip("needs a disk study with competition runs")
        c = disk.competition
        regions = region_fitness_series(c).compute()
        radial = {}
        e_values = np.concatenate([c["E_H"].values, c["E_L"].values])
        non_neutral = c["E_H"].values != c["E_L"].values
        counts = {
            float(e): int(np.sum(((c["E_H"].values == e) | (c["E_L"].values == e)) & non_neutral))
            for e in np.unique(e_values)
        }
        for e in sorted(counts, key=lambda e: (-counts[e], -e))[:2]:
            if counts[e]:
                radial[e] = radial_fitness_against_all(c, e).compute()
        final = regions.isel(time=-1, drop=True)
        _csv(final.to_dataframe(), out / "regions-final-disk.csv", report)
        return paper.confinement_figure(out / "fig4-confinement-fitness.png", regions, radial)

    write("fig4-confinement-fitness.png", fig4)

    def fig5() -> Path:
        if disk is None or disk.homeostasis is None:
            raise _Skip("needs a disk study with homeostasis runs")
        h = disk.homeostasis
        profiles = {
            float(h["E"].values[p]): radial_profiles(h.isel(point=p)).compute()
            for p in range(h.sizes["point"])
        }
        table = xr.concat(list(profiles.values()), "E", coords="minimal", compat="override")
        table = table.assign_coords(E=list(profiles))
        _csv(
            table.drop_vars("point", errors="ignore").to_dataframe(),
            out / "radial-disk.csv",
            report,
        )
        found = _snapshot_run(disk)
        snap = None
        if found is not None:
            run, cfg = found
            state = read_frame(run / "trajectory.gsd", -1)
            snap = (state, cfg, f"{run.parent.name}, t = {state.time:g}")
        else:
            report.skipped.append(("fig5 panel (a) snapshot", "no disk run has a trajectory"))
        return paper.disk_structure_figure(out / "fig5-disk-structure.png", snap, profiles)

    write("fig5-disk-structure.png", fig5)

    def fig6() -> Path:
        results = {}
        for s in ordered:
            if s.competition is None or s.geometry not in homeo:
                report.skipped.append(
                    (f"PID {s.geometry}", "needs competition and homeostasis runs")
                )
                continue
            regions = [None] if s.geometry != "disk" else [None, "wall", "bulk"]
            for region in regions:
                label = paper.GEOMETRY_LABELS[s.geometry] + ("" if region is None else f" {region}")
                say(f"PID {label}")
                try:
                    samples = pid_samples(
                        s.competition, homeo[s.geometry], region=region, definition=pid_definition
                    )
                except ValueError as e:
                    report.skipped.append((f"PID {label}", str(e)))
                    continue
                if samples.attrs["n"] < MIN_PID_SAMPLES or not np.all(
                    np.isfinite(samples["d_rho"])
                ):
                    report.skipped.append(
                        (
                            f"PID {label}",
                            f"{samples.attrs['n']} non-neutral pairs with homeostasis values; "
                            f"needs {MIN_PID_SAMPLES}",
                        )
                    )
                    continue
                if samples.attrs["dropped"]:
                    report.notes.append(
                        f"PID {label}: {samples.attrs['dropped']} pairs left out (no finished run)"
                    )
                try:
                    result = pid_over_time(
                        samples.compute(), times=pid_times, n_perm=pid_permutations
                    )
                except ValueError as e:
                    report.skipped.append((f"PID {label}", str(e)))
                    continue
                results[label] = result
                keys = ("n", "definition", "bins", "mode", "n_perm", "dropped")
                report.pid[label] = {k: result.attrs.get(k) for k in keys}
                _csv(_pid_table(result), out / f"pid-{label.replace(' ', '-')}.csv", report)
        if not results:
            raise _Skip("no sample set with enough non-neutral pairs")
        return paper.pid_figure(out / "fig6-pid.png", results)

    write("fig6-pid.png", fig6)

    def coarse() -> Path:
        if not coarsening:
            raise _Skip(
                "needs competition runs with contact counts (observables of turnover >= 0.2)"
            )
        return paper.coarsening_figure(out / "coarsening.png", coarsening)

    write("coarsening.png", coarse)

    def film() -> Path:
        for s in sorted(ordered, key=lambda s: _SNAPSHOT_ORDER.index(s.geometry)):
            found = _snapshot_run(s)
            if found is not None:
                run, cfg = found
                return movie(
                    run / "trajectory.gsd",
                    cfg,
                    out / f"movie-{s.geometry}",
                    max_frames=movie_frames,
                )
        raise _Skip("no run has a trajectory ([observe] snapshot_every = 0)")

    write("movie", film)
    record = {
        "created": now(),
        "turnover_version": __version__,
        "git_commit": git_commit(),
        "studies": {s.geometry: str(s.path) for s in ordered},
        **report.as_dict(),
    }
    atomic_write(out / RECORD_FILE, json.dumps(record, indent=2).encode())
    return report


def _remove_earlier_figures(out: Path) -> None:
    """Remove what an earlier `make_figures` wrote into `out`: the files its figures.json
    lists, by name (the folder may have been moved since), and figures.json last. Files it
    did not write stay."""
    record_path = out / RECORD_FILE
    try:
        record = json.loads(record_path.read_text(encoding="utf-8"))
        listed = [Path(w["file"]) for w in record["written"]]
    except FileNotFoundError:
        return
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise StudyError(
            f"{record_path}: cannot be read ({e}), so the figures it lists cannot be removed; "
            "remove the directory or choose a new one"
        ) from None
    for path in listed:
        (out / path.name).unlink(missing_ok=True)
    record_path.unlink()


#: The figure steps of `make_figures`, in order (one progress step each).
_FIGURE_STEPS = (
    "fig1-model-functions.png",
    "fig2-snapshot-fitness.png",
    "fig3-homeostasis-competition.png",
    "alive-fraction.png",
    "fig4-confinement-fitness.png",
    "fig5-disk-structure.png",
    "fig6-pid.png",
    "coarsening.png",
    "movie",
)


class _Skip(Exception):
    """A figure the studies do not support; the message says why."""


def _pid_table(result: xr.Dataset) -> pd.DataFrame:
    """The atoms over time with their null band: columns `atom`, `atom_null_lo`,
    `atom_null_hi`, `atom_null_mean` (bits), one row per time."""
    parts = [result["value"].to_pandas()]
    for name in ("null_lo", "null_hi", "null_mean"):
        part = result[name].to_pandas()
        parts.append(part.rename(columns=lambda atom, name=name: f"{atom}_{name}"))
    return pd.concat(parts, axis=1)


def _csv(table: Any, path: Path, report: FigureReport) -> None:
    frame = table.to_dataframe() if isinstance(table, xr.Dataset) else table
    atomic_write(path, frame.to_csv().encode())
    report.written.append((path, 0.0))
