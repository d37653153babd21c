"""`turnover figures`: every analysis and figure that a set of study directories supports.

`make_figures` loads each study (`turnover.load_study`), computes the analyses of
`turnover.analysis` from the saved observables and trajectories only, writes the paper's
figures (`turnover.figures.paper`), the figures of the cell-type studies
(`turnover.figures.cell_types`: soft against rigid boundary, fitness and mixing against a swept
cell parameter), a movie, the analysis tables as CSV, and ``figures.json``: what was written,
what was skipped and why, the studies used and the code version.

A study is keyed by its geometry, except a soft confinement (a disk study with a passive clone
and ``observe.annulus_radius``: a colony inside passive tissue), keyed ``disk-soft``, so that it
is drawn beside a rigid disk. A study that sweeps a cell parameter (`is_cell_parameter`:
``clones.H.death_rate``, ``clones.H.self_propulsion``, ``model.rotational_diffusion``, ...)
without a selection of it is a parameter sweep: it is drawn against that parameter only.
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
import xarray as xr

from turnover._atomic import atomic_write
from turnover._provenance import __version__, git_commit, now
from turnover.analysis.competition import coarsening_series, fitness_series
from turnover.analysis.confinement import (
    boundary_profiles,
    most_paired_factors,
    radial_fitness_against_all,
    radial_profiles_by_factor,
    radial_table,
    region_fitness_series,
)
from turnover.analysis.pid_time import pid_over_time, pid_samples
from turnover.analysis.sweeps import (
    is_cell_parameter,
    mixing_table,
    motility_axes,
    parameter_axes,
    sweep_fitness_table,
)
from turnover.analysis.tables import (
    homeostasis_table,
    pair_table,
    pid_table,
    point_config,
    regional_columns,
)
from turnover.config import Config
from turnover.figures import cell_types, paper
from turnover.figures.movie import movie
from turnover.io.run_dir import CONFIG_FILE, TRAJECTORY_FILE
from turnover.io.study_dir import axis_value, load_study, require_index
from turnover.io.trajectory import frame_count, read_frame
from turnover.state import State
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
    #: The swept cell parameters with more than one value (a parameter sweep), else empty.
    sweeps: list[str] = field(default_factory=list)

    @property
    def key(self) -> str:
        """The geometry, or ``disk-soft`` for a colony inside passive tissue (`_is_soft`)."""
        return "disk-soft" if _is_soft(self.geometry, self.config) else self.geometry

    @property
    def name(self) -> str:
        """The study's name (``study.name``, else its directory's), for file names."""
        ds = self.competition if self.competition is not None else self.homeostasis
        name = str(ds.attrs.get("study") or self.path.name) if ds is not None else self.path.name
        return "".join(c if c.isalnum() or c in "-_." else "-" for c in name)


def _is_soft(geometry: str, config: Config) -> bool:
    """A soft confinement: a disk with a passive clone and annuli measured from the colony's
    edge (``observe.annulus_radius``; docs/howto/soft-confinement.md)."""
    passive = len(config.competing_clones()) < len(config.clones)
    return geometry == "disk" and passive and config.observe.get("annulus_radius") is not None


def _load(path: Path, report: FigureReport, select: Mapping[str, str]) -> _Study:
    index = require_index(path)
    axes = _sweep_axes(index)
    for key in select:
        if key not in axes:
            swept = ", ".join(axes) if axes else "no parameter"
            raise StudyError(f"{path}: select {key}: the study sweeps {swept}")
    for key, values in axes.items():
        if len(values) > 1 and key not in select and not is_cell_parameter(key):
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
    sweeps = parameter_axes(first)
    if sweeps:
        report.notes.append(
            f"{path}: sweeps {', '.join(sweeps)}; drawn against it (sweep-*.png) and in no "
            "other figure (select one value, --select KEY=VALUE, for those)"
        )
    return _Study(
        path,
        str(first.attrs["geometry"]),
        loaded["homeostasis"],
        loaded["competition"],
        point_config(first, 0),
        sweeps,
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
                gsd = run / TRAJECTORY_FILE
                if gsd.exists() and frame_count(gsd) > 0:
                    return run, Config.from_toml(run / CONFIG_FILE)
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

    Studies are keyed by geometry, a soft confinement as ``disk-soft`` (one study per key; a
    second study of the same key is skipped with a note); a parameter sweep (a study that
    sweeps a cell parameter, not selected) is drawn against that parameter only, and there
    may be several. Figures that need data the studies lack are skipped,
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
    out = _figure_directory(Path(out), overwrite)
    report = FigureReport(out)
    # steps: load each study, analyse each geometry, the figures, the PID of each sample set
    say = _Progress(progress, 2 * len(studies) + len(_FIGURES))
    ordered, sweeps = _load_studies(studies, report, select or {}, say)
    say.planned = len(studies) + len(ordered) + len(_FIGURES)
    say.planned += sum(len(_pid_regions(s)) for s in ordered if _has_pid_runs(s))
    out.mkdir(parents=True, exist_ok=True)
    _remove_earlier_figures(out)
    figures = _Figures(
        out,
        report,
        ordered,
        sweeps,
        say,
        pid_times=pid_times,
        pid_permutations=pid_permutations,
        pid_definition=pid_definition,
        movie_frames=movie_frames,
    )
    for study in ordered:
        say(f"analysing {study.key}")
        _analyse(figures, study)
    for name, draw in _FIGURES.items():
        _write(figures, name, draw)
    _write_record(figures)
    return report


class _Progress:
    """`make_figures`' progress callback with the number of steps planned so far."""

    def __init__(self, progress: Callable[[str, int], None] | None, planned: int) -> None:
        self.progress = progress
        self.planned = planned

    def __call__(self, text: str) -> None:
        if self.progress is not None:
            self.progress(text, self.planned)


@dataclass
class _Figures:
    """What the figure functions share: where they write, the report, the studies ordered by
    key (`_Study.key`), the parameter sweeps, the analyses of the studies (filled by
    `_analyse`) and the options of `make_figures`."""

    out: Path
    report: FigureReport
    studies: list[_Study]
    sweeps: list[_Study]
    say: _Progress
    pid_times: int
    pid_permutations: int
    pid_definition: str
    movie_frames: int
    #: Per study key: `homeostasis_table`, `pair_table`, `fitness_series`, `coarsening_series`.
    homeostasis: dict[str, xr.Dataset] = field(default_factory=dict)
    pairs: dict[str, xr.Dataset] = field(default_factory=dict)
    series: dict[str, xr.Dataset] = field(default_factory=dict)
    coarsening: dict[str, xr.Dataset] = field(default_factory=dict)

    def study(self, key: str) -> _Study | None:
        return next((s for s in self.studies if s.key == key), None)

    def disk(self, need: str) -> _Study | None:
        """The rigid disk study, else the soft confinement (with a note), that has `need`
        runs ("homeostasis" or "competition")."""
        for key in ("disk", "disk-soft"):
            study = self.study(key)
            if study is not None and getattr(study, need) is not None:
                if key == "disk-soft":
                    self.report.notes.append(
                        f"{study.path}: no rigid disk study with {need} runs; the disk figures "
                        "show the soft confinement (annuli and wall region at the colony's edge)"
                    )
                return study
        return None

    def csv(self, table: Any, name: str) -> None:
        _csv(table, self.out / name, self.report)


def _figure_directory(out: Path, overwrite: bool) -> Path:
    """`out`, if the figures may be written into it."""
    if out.exists() and not out.is_dir():
        raise StudyError(f"{out}: exists and is not a directory")
    if not overwrite and out.is_dir() and any(out.iterdir()):
        raise StudyError(
            f"{out}: exists and is not empty; pass --overwrite (overwrite=True) to replace the "
            f"figures in it (the files its {RECORD_FILE} lists are removed), or choose a new "
            "directory"
        )
    return out


def _load_studies(
    studies: Sequence[str | os.PathLike[str]],
    report: FigureReport,
    select: Mapping[str, str],
    say: _Progress,
) -> tuple[list[_Study], list[_Study]]:
    """The studies, one per key (`_Study.key`; a second one is noted and left out), in the
    order of `paper.GEOMETRY_LABELS`, and the parameter sweeps (any number), in the order
    given."""
    by_key: dict[str, _Study] = {}
    sweeps: list[_Study] = []
    for path in map(Path, studies):
        say(f"loading {path}")
        study = _load(path, report, select)
        if study.sweeps:
            sweeps.append(study)
            continue
        if study.key in by_key:
            report.notes.append(f"{path}: a second {study.key} study; only the first is used")
            continue
        by_key[study.key] = study
    return [by_key[g] for g in paper.GEOMETRY_LABELS if g in by_key], sweeps


def _analyse(figures: _Figures, study: _Study) -> None:
    """The analyses of one study that the figures draw, and their tables (CSV)."""
    key = study.key
    if study.homeostasis is not None:
        table = homeostasis_table(study.homeostasis)
        figures.homeostasis[key] = table
        whole, regional = regional_columns(table)
        figures.csv(whole, f"homeostasis-{key}.csv")
        if regional is not None:
            figures.csv(regional, f"homeostasis-regions-{key}.csv")
    if study.competition is not None:
        pairs = pair_table(study.competition, figures.homeostasis.get(key))
        figures.pairs[key] = pairs
        figures.csv(pairs, f"pairs-{key}.csv")
        figures.series[key] = fitness_series(study.competition).compute()
        coarsening = coarsening_series(study.competition)
        if coarsening is not None:
            figures.coarsening[key] = coarsening


def _write(figures: _Figures, name: str, draw: Callable[[_Figures], Path | None]) -> None:
    """One figure step: draw it, and record the files written (or why it was skipped)."""
    report = figures.report
    figures.say(name)
    start = time.perf_counter()
    try:
        path = draw(figures)
    except _Skip as e:
        report.skipped.append((name, str(e)))
        return
    if path is not None:
        report.written.append((path, time.perf_counter() - start))
        if path.suffix == ".png" and path.with_suffix(".pdf").exists():
            report.written.append((path.with_suffix(".pdf"), 0.0))


def _write_record(figures: _Figures) -> None:
    """figures.json: what was written and skipped, the studies and the code version."""
    record = {
        "created": now(),
        "turnover_version": __version__,
        "git_commit": git_commit(),
        "studies": {s.key: str(s.path) for s in figures.studies},
        "sweeps": {s.name: str(s.path) for s in figures.sweeps},
        **figures.report.as_dict(),
    }
    atomic_write(figures.out / RECORD_FILE, json.dumps(record, indent=2).encode())


def _first_snapshot(studies: Sequence[_Study]) -> tuple[_Study, Path, Config] | None:
    """The study, run and config of the first run with a trajectory, in `_SNAPSHOT_ORDER`."""
    for study in sorted(studies, key=lambda s: _SNAPSHOT_ORDER.index(s.geometry)):
        found = _snapshot_run(study)
        if found is not None:
            return (study, *found)
    return None


def _last_frame(run: Path, config: Config, where: str) -> tuple[State, Config, str]:
    """The last trajectory frame of `run` as a snapshot panel: state, config and title."""
    state = read_frame(run / TRAJECTORY_FILE, -1)
    return state, config, f"{where}{run.parent.name}, t = {state.time:g}"


def _model_functions(figures: _Figures) -> Path:
    """Fig. 1c,d with the model parameters of the first study."""
    first = [*figures.studies, *figures.sweeps]
    config = first[0].config if first else None
    return paper.model_functions_figure(figures.out / "fig1-model-functions.png", config)


def _snapshot_fitness(figures: _Figures) -> Path:
    """Fig. 2: a snapshot and the fitness over time of each geometry."""
    if not figures.series:
        raise _Skip("no competition runs")
    found = _first_snapshot(figures.studies)
    snap = None
    if found is not None:
        study, run, config = found
        snap = _last_frame(run, config, f"{paper.GEOMETRY_LABELS[study.key]}, ")
    else:
        figures.report.skipped.append(
            ("fig2 panel (a) snapshot", "no run has a trajectory ([observe] snapshot_every = 0)")
        )
    return paper.snapshot_fitness_figure(
        figures.out / "fig2-snapshot-fitness.png", snap, figures.series
    )


def _homeostasis_competition(figures: _Figures) -> Path:
    """Fig. 3: competition matrices, homeostatic density and pressure, fitness against them."""
    if not figures.homeostasis and not figures.pairs:
        raise _Skip("no finished runs")
    return paper.homeostasis_competition_figure(
        figures.out / "fig3-homeostasis-competition.png", figures.homeostasis, figures.pairs
    )


def _alive_fraction(figures: _Figures) -> Path:
    """The alive fraction against Little's law."""
    if not figures.homeostasis:
        raise _Skip("no homeostasis runs")
    return paper.alive_fraction_figure(figures.out / "alive-fraction.png", figures.homeostasis)


def _confinement(figures: _Figures) -> Path:
    """Fig. 4: wall against bulk fitness and the radial fitness of the most paired clones."""
    disk = figures.disk("competition")
    if disk is None or disk.competition is None:
        raise _Skip("needs a disk study with competition runs")
    competition = disk.competition
    regions = region_fitness_series(competition).compute()
    radial = {
        e: radial_fitness_against_all(competition, e).compute()
        for e in most_paired_factors(competition)
    }
    figures.csv(regions.isel(time=-1, drop=True).to_dataframe(), f"regions-final-{disk.key}.csv")
    return paper.confinement_figure(figures.out / "fig4-confinement-fitness.png", regions, radial)


def _disk_structure(figures: _Figures) -> Path:
    """Fig. 5: a disk snapshot and the radial profiles of each E."""
    disk = figures.disk("homeostasis")
    if disk is None or disk.homeostasis is None:
        raise _Skip("needs a disk study with homeostasis runs")
    profiles = radial_profiles_by_factor(disk.homeostasis)
    figures.csv(radial_table(profiles).to_dataframe(), f"radial-{disk.key}.csv")
    found = _snapshot_run(disk)
    snap = None
    if found is not None:
        snap = _last_frame(*found, "")
    else:
        figures.report.skipped.append(("fig5 panel (a) snapshot", "no disk run has a trajectory"))
    return paper.disk_structure_figure(figures.out / "fig5-disk-structure.png", snap, profiles)


def _has_pid_runs(study: _Study) -> bool:
    return study.competition is not None and study.homeostasis is not None


def _pid_regions(study: _Study) -> list[str | None]:
    """The PID sample sets of a study: the whole domain, and in the disk wall and bulk."""
    return [None] if study.geometry != "disk" else [None, "wall", "bulk"]


def _pid(figures: _Figures) -> Path:
    """Fig. 6: the PID over time of each sample set, with its table (CSV)."""
    results = {}
    for study in figures.studies:
        if study.competition is None or study.key not in figures.homeostasis:
            figures.report.skipped.append(
                (f"PID {study.key}", "needs competition and homeostasis runs")
            )
            continue
        for region in _pid_regions(study):
            label = paper.GEOMETRY_LABELS[study.key] + ("" if region is None else f" {region}")
            figures.say(f"PID {label}")
            result = _pid_of(figures, study, region, label)
            if result is None:
                continue
            results[label] = result
            keys = ("n", "definition", "bins", "mode", "n_perm", "dropped")
            figures.report.pid[label] = {k: result.attrs.get(k) for k in keys}
            figures.csv(pid_table(result), f"pid-{label.replace(' ', '-')}.csv")
    if not results:
        raise _Skip("no sample set with enough non-neutral pairs")
    return paper.pid_figure(figures.out / "fig6-pid.png", results)


def _pid_of(figures: _Figures, study: _Study, region: str | None, label: str) -> xr.Dataset | None:
    """The PID over time of one sample set, or None (skipped, with the reason)."""
    report = figures.report
    assert study.competition is not None
    try:
        samples = pid_samples(
            study.competition,
            figures.homeostasis[study.key],
            region=region,
            definition=figures.pid_definition,
        )
    except ValueError as e:
        report.skipped.append((f"PID {label}", str(e)))
        return None
    if samples.attrs["n"] < MIN_PID_SAMPLES or not np.all(np.isfinite(samples["d_rho"])):
        report.skipped.append(
            (
                f"PID {label}",
                f"{samples.attrs['n']} non-neutral pairs with homeostasis values; "
                f"needs {MIN_PID_SAMPLES}",
            )
        )
        return None
    if samples.attrs["dropped"]:
        report.notes.append(
            f"PID {label}: {samples.attrs['dropped']} pairs left out (no finished run)"
        )
    try:
        return pid_over_time(
            samples.compute(), times=figures.pid_times, n_perm=figures.pid_permutations
        )
    except ValueError as e:
        report.skipped.append((f"PID {label}", str(e)))
        return None


def _coarsening(figures: _Figures) -> Path:
    """Interface length per cell and contact mixing over time."""
    if not figures.coarsening:
        raise _Skip("needs competition runs with contact counts (observables of turnover >= 0.2)")
    return paper.coarsening_figure(figures.out / "coarsening.png", figures.coarsening)


def _boundary(figures: _Figures) -> Path:
    """The radial structure at a rigid wall and at passive tissue side by side, over r / R_c,
    for the pairs that both studies ran."""
    rigid, soft = figures.study("disk"), figures.study("disk-soft")
    if rigid is None or soft is None or rigid.competition is None or soft.competition is None:
        raise _Skip(
            "needs a disk study and a soft-confinement study (a disk study with a passive clone "
            "and observe.annulus_radius), both with competition runs"
        )
    pairs = [_pairs(s.competition) for s in (rigid, soft)]
    common = [p for p in pairs[0] if p in pairs[1]]
    if not common:
        raise _Skip("the disk and the soft-confinement study ran no pair in common")
    profiles, tables = {}, []
    for label, study, found in zip(
        ("rigid wall", "passive tissue"), (rigid, soft), pairs, strict=True
    ):
        assert study.competition is not None
        ds = boundary_profiles(study.competition.isel(point=[found[p] for p in common]))
        profiles[label] = ds.compute()
        # per boundary its own R_c and r / R_c; the pairs, not the point labels, align
        row = profiles[label].reset_coords(["relative_radius", "colony_radius"])
        row = row.assign_coords(point=[f"H={h:g},L={low:g}" for h, low in common])
        tables.append(row.expand_dims(boundary=[label]))
    table = xr.concat(tables, "boundary", coords="minimal", compat="override")
    figures.csv(table.to_dataframe(), "boundary-radial.csv")
    return cell_types.boundary_figure(figures.out / "boundary-radial.png", profiles)


def _pairs(competition: xr.Dataset) -> dict[tuple[float, float], int]:
    """(E_H, E_L) -> point index of a competition study."""
    e_h, e_l = competition["E_H"].values, competition["E_L"].values
    return {(float(h), float(low)): p for p, (h, low) in enumerate(zip(e_h, e_l, strict=True))}


def _sweep_rows(figures: _Figures, motility: bool) -> list[tuple[_Study, str, list[str]]]:
    """(study, axis, the other swept axes) per swept cell parameter of the parameter sweeps
    with competition runs (with `motility`: only f_a and D_r)."""
    rows = []
    for study in figures.sweeps:
        if study.competition is None:
            continue
        axes = motility_axes(study.competition) if motility else study.sweeps
        rows += [(study, a, [o for o in study.sweeps if o != a]) for a in axes]
    return rows


def _sweep_fitness(figures: _Figures) -> Path:
    """Fitness over time and its late-half average against each swept cell parameter."""
    rows = _sweep_rows(figures, motility=False)
    if not rows:
        raise _Skip("needs a study that sweeps a cell parameter (e.g. clones.H.death_rate)")
    drawn = []
    for study, axis, others in rows:
        assert study.competition is not None
        table = sweep_fitness_table(study.competition).compute()
        figures.csv(table, f"sweep-fitness-{study.name}.csv")
        series = fitness_series(study.competition).compute()
        drawn.append((study.name, axis, others, series, table))
    return cell_types.sweep_fitness_figure(figures.out / "sweep-fitness.png", drawn)


def _sweep_mixing(figures: _Figures) -> Path:
    """Contact mixing and interface length per cell against each swept motility parameter."""
    rows = _sweep_rows(figures, motility=True)
    if not rows:
        raise _Skip(
            "needs a study that sweeps a motility parameter (clones.H.self_propulsion, "
            "model.rotational_diffusion, ...)"
        )
    drawn = []
    for study, axis, others in rows:
        assert study.competition is not None
        if "interface_per_cell" not in study.competition:
            figures.report.skipped.append(
                (f"sweep-mixing {study.name}", "no contact counts (observables of turnover < 0.2)")
            )
            continue
        table = mixing_table(study.competition).compute()
        figures.csv(table, f"sweep-mixing-{study.name}.csv")
        drawn.append((study.name, axis, others, table))
    if not drawn:
        raise _Skip("no parameter sweep with contact counts")
    return cell_types.sweep_mixing_figure(figures.out / "sweep-mixing.png", drawn)


def _movie(figures: _Figures) -> Path:
    """A movie of the first run with a trajectory."""
    found = _first_snapshot(figures.studies)
    if found is None:
        raise _Skip("no run has a trajectory ([observe] snapshot_every = 0)")
    study, run, config = found
    return movie(
        run / TRAJECTORY_FILE,
        config,
        figures.out / f"movie-{study.key}",
        max_frames=figures.movie_frames,
    )


class _Skip(Exception):
    """A figure the studies do not support; the message says why."""


#: The figure steps of `make_figures`, in order (one progress step each): name -> function.
_FIGURES: dict[str, Callable[[_Figures], Path | None]] = {
    "fig1-model-functions.png": _model_functions,
    "fig2-snapshot-fitness.png": _snapshot_fitness,
    "fig3-homeostasis-competition.png": _homeostasis_competition,
    "alive-fraction.png": _alive_fraction,
    "fig4-confinement-fitness.png": _confinement,
    "fig5-disk-structure.png": _disk_structure,
    "fig6-pid.png": _pid,
    "coarsening.png": _coarsening,
    "boundary-radial.png": _boundary,
    "sweep-fitness.png": _sweep_fitness,
    "sweep-mixing.png": _sweep_mixing,
    "movie": _movie,
}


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


def _csv(table: Any, path: Path, report: FigureReport) -> None:
    frame = table.to_dataframe() if isinstance(table, xr.Dataset) else table
    atomic_write(path, frame.to_csv().encode())
    report.written.append((path, 0.0))
