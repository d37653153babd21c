"""The study directory that `turnover sweep` writes, its index, and `load_study`.

Layout (docs/sweeps.md)::

    DIR/study.toml                         the study file as given
    DIR/index.json                         the study index (below), rewritten atomically
    DIR/runs/<label>/<r>/                  one run directory per realisation (turnover.run)
    DIR/attempts/<label>/<r>.jsonl         the run's lock (flock) and the log of its attempts
    DIR/.sweep.lock                        held by the driver while a sweep runs

index.json holds the study (name, seed, scale), every state point (label, kind, degradation
factors, sweep-axis values, config) and every run (its directory, seed, state, and for a
finished run the SHA-256 of its observables.nc). Infinite numbers are written as the strings
"inf" and "-inf" (JSON has no infinity); ``float()`` reads them back.

`load_study` stacks the finished runs of one kind into one xarray Dataset over (point,
realisation), backed by dask arrays read lazily from the run files.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from pathlib import Path
from typing import Any

import dask
import dask.array
import h5py
import numpy as np
import xarray as xr

from turnover._atomic import atomic_write
from turnover._files import read_json_document
from turnover._provenance import __version__, git_commit, now
from turnover.io.observables import ENGINE
from turnover.runner import STATUS_FILE, STATUS_FORMAT
from turnover.study import StudyError, label_value

STUDY_FILE = "study.toml"
INDEX_FILE = "index.json"
RUNS_DIR = "runs"
ATTEMPTS_DIR = "attempts"
DRIVER_LOCK = ".sweep.lock"
#: ``format`` entry of index.json that marks a turnover study directory.
INDEX_FORMAT = "turnover-study"
INDEX_SCHEMA_VERSION = 1
OBSERVABLES_FILE = "observables.nc"
#: Realisations per dask chunk of `load_study` (a disk study's per-annulus variables: about
#: 19 MB per chunk of 100 runs of 1201 observations).
REALISATION_CHUNK = 100


def sha256_file(path: str | os.PathLike[str]) -> str:
    """The SHA-256 of a file's bytes, as 64 hex digits."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def json_safe(value: Any) -> Any:
    """`value` with non-finite floats as the strings "inf", "-inf", "nan"."""
    if isinstance(value, float) and not math.isfinite(value):
        return repr(value)
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_safe(v) for v in value]
    return value


def read_index(out: str | os.PathLike[str]) -> dict[str, Any] | None:
    """index.json of a study directory, or None if there is none."""
    path = Path(out) / INDEX_FILE
    index = read_json_document(path, StudyError, INDEX_FORMAT, "turnover study directory")
    if index is None:
        return None
    if index.get("schema_version") != INDEX_SCHEMA_VERSION:
        raise StudyError(
            f"{path}: index schema version {index.get('schema_version')!r}; this turnover "
            f"reads version {INDEX_SCHEMA_VERSION}"
        )
    return index


def require_index(out: str | os.PathLike[str]) -> dict[str, Any]:
    """index.json of a study directory; raises StudyError saying whether the directory is
    missing or holds no study."""
    out = Path(out)
    if not out.is_dir():
        what = "is not a directory" if out.exists() else "no such directory"
        raise StudyError(f"{out}: {what} (expected a study directory from turnover sweep)")
    index = read_index(out)
    if index is None:
        raise StudyError(f"{out}: not a turnover study directory (no {INDEX_FILE})")
    return index


def write_index(out: str | os.PathLike[str], index: dict[str, Any]) -> None:
    """Write index.json atomically (a reader sees the old index or the whole new one)."""
    index = {**index, "updated": now(), "turnover_version": __version__, "git_commit": git_commit()}
    text = json.dumps(json_safe(index), indent=1, allow_nan=False) + "\n"
    atomic_write(Path(out) / INDEX_FILE, text.encode())


def read_run_status(run_dir: Path) -> dict[str, Any] | None:
    """status.json of a run directory, or None if there is none (or it is not a run's)."""
    try:
        return read_json_document(
            run_dir / STATUS_FILE, StudyError, STATUS_FORMAT, "turnover run directory"
        )
    except StudyError:
        return None


def describe_study(out: str | os.PathLike[str]) -> dict[str, Any]:
    """What a study directory holds: the study, its state points by kind, its runs by state
    (from each run's status.json; ``pending`` for runs not started) and the bytes on disk."""
    out = Path(out)
    index = require_index(out)
    points: dict[str, int] = {}
    for p in index["points"]:
        points[p["kind"]] = points.get(p["kind"], 0) + 1
    states: dict[str, int] = {}
    for entry in index["runs"].values():
        status = read_run_status(out / entry["dir"])
        state = "pending" if status is None else str(status.get("state"))
        states[state] = states.get(state, 0) + 1
    size = sum(f.stat().st_size for f in out.rglob("*") if f.is_file())
    return {
        "name": index["name"],
        "scale": index["scale"],
        "seed": index["seed"],
        "points": points,
        "runs": len(index["runs"]),
        "states": dict(sorted(states.items())),
        "bytes": size,
    }


def load_study(
    out: str | os.PathLike[str],
    kind: str | None = None,
    *,
    incomplete: bool = False,
    chunk: int = REALISATION_CHUNK,
) -> xr.Dataset:
    """The runs of a study directory as one Dataset stacked over (point, realisation).

    `kind` is ``"competition"`` (the pairs; the default when the study has pairs) or
    ``"homeostasis"`` (the single-clone runs). Every variable of observables.nc (docs/output.md)
    gains the leading dimensions ``point`` and ``realisation``. The variables are dask arrays
    read only when computed, one chunk per state point and `chunk` realisations, so the study
    need not fit in memory: opening it reads one file per state point (its coordinates).

    Coordinates: ``point`` (the state point labels), ``E_H`` and ``E_L`` (competition) or ``E``
    (homeostasis) along point, one coordinate per sweep axis (named by its dotted path),
    ``degradation_factor`` (point, clone), ``seed``, ``run_dir`` and ``finished`` (point,
    realisation), ``measure`` (point: the domain's length or area A). A coordinate that
    differs between state points (e.g. the annulus radii of a
    swept disk radius) gains the point dimension. State points observed at different times are
    aligned on the union of their times, padded with NaN. Attributes: the study's name, seed,
    scale and file text, `kind`, and the geometry, dimension and resolved config (TOML) of the
    first state point's runs.

    A study with runs that have not finished raises `StudyError`, unless ``incomplete=True``:
    then those runs are NaN (the integer counts become floating point) and ``finished`` says
    which are real.
    """
    out = Path(out)
    index = require_index(out)
    kinds = [
        k for k in ("competition", "homeostasis") if any(p["kind"] == k for p in index["points"])
    ]
    if kind is None:
        kind = kinds[0]
    if kind not in kinds:
        raise StudyError(
            f"{out}: kind = {kind!r}: the study has {' and '.join(map(repr, kinds))} runs"
        )
    if not isinstance(chunk, int) or chunk < 1:
        raise StudyError(f"chunk = {chunk!r}: allowed an integer >= 1")
    points = [p for p in index["points"] if p["kind"] == kind]
    n_points, n_real = len(points), max(p["realisations"] for p in points)
    row = {p["label"]: i for i, p in enumerate(points)}
    finished = np.zeros((n_points, n_real), dtype=bool)
    seeds = np.zeros((n_points, n_real), dtype=np.int64)
    run_dirs = np.full((n_points, n_real), "", dtype=object)
    paths: list[list[str | None]] = [[None] * n_real for _ in points]
    for entry in index["runs"].values():
        i = row.get(entry["point"])
        if i is None:
            continue
        r = entry["realisation"]
        seeds[i, r] = entry["seed"]
        run_dirs[i, r] = entry["dir"]
        status = read_run_status(out / entry["dir"])
        if status is not None and status.get("state") == "finished":
            finished[i, r] = True
            paths[i][r] = str(out / entry["dir"] / OBSERVABLES_FILE)
    missing = int(finished.size - finished.sum())
    if missing and not incomplete:
        first = next(
            run_dirs[i, r] or f"{points[i]['label']}/(realisation {r})"
            for i in range(n_points)
            for r in range(n_real)
            if not finished[i, r]
        )
        raise StudyError(
            f"{out}: {missing} of {finished.size} {kind} runs have not finished (first: "
            f"{first}); resume the sweep, or load with incomplete=True"
        )
    if not finished.any():
        raise StudyError(f"{out}: no {kind} run has finished yet")

    # one file per state point gives its coordinates; its realisations share its config
    templates: list[xr.Dataset | None] = []
    for i in range(n_points):
        first = next((path for path in paths[i] if path is not None), None)
        if first is None:
            templates.append(None)
            continue
        with xr.open_dataset(first, engine=ENGINE) as ds:
            templates.append(ds.drop_vars("degradation_factor", errors="ignore").load())
    reference = next(t for t in templates if t is not None)
    # a study grown over turnover versions: a variable that some runs lack (a newer
    # observable, with its coordinates) is NaN there
    variables: dict[str, xr.DataArray] = {}
    coordinates: dict[str, xr.DataArray] = {}
    for t in templates:
        if t is not None:
            for name, var in t.data_vars.items():
                variables.setdefault(name, var)
            for name, coord in t.coords.items():
                coordinates.setdefault(name, coord)
    partial = {n for n in variables if any(t is not None and n not in t for t in templates)}
    _check_stackable(out, points, templates, variables)
    times = reference["time"].values
    for t in templates:
        if t is not None and not np.array_equal(t["time"].values, times):
            times = np.union1d(times, t["time"].values)
    positions = [
        None
        if t is None or np.array_equal(t["time"].values, times)
        else np.searchsorted(times, t["time"].values)
        for t in templates
    ]
    padded = bool(missing) or any(p is not None for p in positions)

    data_vars = {}
    for name, var in variables.items():
        widen = (padded or name in partial) and var.dtype.kind in "iub"
        dtype = np.dtype(np.float64) if widen else var.dtype
        rest = var.shape[1:]
        attrs = dict(var.attrs)
        if name in partial:
            attrs["missing"] = "NaN for runs of a turnover version without this observable"
        blocks = [
            [
                dask.array.from_delayed(
                    dask.delayed(_read_block, pure=True)(
                        paths[i][r0 : r0 + chunk], name, positions[i], len(times), rest, dtype
                    ),
                    shape=(1, len(paths[i][r0 : r0 + chunk]), len(times), *rest),
                    dtype=dtype,
                )
                for r0 in range(0, n_real, chunk)
            ]
            for i in range(n_points)
        ]
        stacked = dask.array.concatenate(
            [dask.array.concatenate(b, axis=1) for b in blocks], axis=0
        )
        data_vars[name] = xr.Variable(("point", "realisation", *var.dims), stacked, attrs)

    coords: dict[str, Any] = {"time": ("time", times, reference["time"].attrs)}
    for name, coord in coordinates.items():
        if name == "time":
            continue
        values = [
            t[name].values if t is not None and name in t.coords else coord.values
            for t in templates
        ]
        if "time" in coord.dims:
            if all(
                t is None or name not in t.coords or t[name].equals(coord) for t in templates
            ) and not any(p is not None for p in positions):
                coords[name] = (coord.dims, coord.values, coord.attrs)
            else:  # e.g. step when dt differs between state points
                grid = np.full((n_points, len(times)), -1, dtype=coord.dtype)
                for i, t in enumerate(templates):
                    if t is not None and name in t.coords:
                        grid[i, np.searchsorted(times, t["time"].values)] = t[name].values
                coords[name] = (("point", *coord.dims), grid, coord.attrs)
        elif all(np.array_equal(v, coord.values) for v in values):
            coords[name] = (coord.dims, coord.values, coord.attrs)
        else:
            coords[name] = (("point", *coord.dims), np.stack(values), coord.attrs)
    labels = [p["label"] for p in points]
    factors = np.array([[float(e) for e in p["degradation_factors"]] for p in points])
    coords.update(
        point=("point", np.array(labels, dtype=object)),
        realisation=("realisation", np.arange(n_real)),
        degradation_factor=(("point", "clone"), factors),
        seed=(("point", "realisation"), seeds),
        run_dir=(("point", "realisation"), run_dirs),
        finished=(("point", "realisation"), finished),
    )
    if kind == "competition":
        coords["E_H"] = ("point", factors[:, 0])
        coords["E_L"] = ("point", factors[:, 1])
    else:
        coords["E"] = ("point", factors[:, 0])
    coords["measure"] = (
        "point",
        np.array([float(t.attrs["measure"]) if t is not None else np.nan for t in templates]),
        {"long_name": "length (1D) or area (2D) A of the domain"},
    )
    for path in points[0]["axes"]:
        coords[path] = ("point", np.array([axis_value(p["axes"][path]) for p in points]))
    study_file = out / STUDY_FILE
    attrs = {
        "study": index["name"],
        "study_seed": index["seed"],
        "scale": index["scale"],
        "kind": kind,
        "geometry": reference.attrs.get("geometry", ""),
        "dimension": reference.attrs.get("dimension", 2),
        "config": reference.attrs.get("config", ""),
        "study_toml": study_file.read_text(encoding="utf-8") if study_file.exists() else "",
    }
    return xr.Dataset(data_vars, coords, attrs)


def _check_stackable(
    out: Path,
    points: list[dict[str, Any]],
    templates: list[Any],
    variables: dict[str, xr.DataArray],
) -> None:
    """The state points must share their variables' dimensions (apart from time): e.g. not
    two annulus counts, not a 1D and a disk geometry."""
    geometries = {t.attrs.get("geometry") for t in templates if t is not None}
    if len(geometries) > 1:
        raise StudyError(
            f"{out}: cannot stack state points of different geometries "
            f"({', '.join(sorted(map(str, geometries)))})"
        )
    for point, t in zip(points, templates, strict=True):
        if t is None:
            continue
        for name, var in t.data_vars.items():
            other = variables[name]
            if var.dims != other.dims or var.shape[1:] != other.shape[1:] or var.dims[0] != "time":
                raise StudyError(
                    f"{out}: cannot stack {point['label']} with the other state points: "
                    f"{name} has dimensions {dict(zip(var.dims, var.shape, strict=True))}, not "
                    f"{dict(zip(other.dims, other.shape, strict=True))}"
                )


def _read_block(
    paths: list[str | None],
    name: str,
    positions: np.ndarray | None,
    length: int,
    rest: tuple[int, ...],
    dtype: np.dtype,
) -> np.ndarray:
    """One variable of several runs of one state point, as an array (1, runs, time, ...);
    NaN for a run that has not finished and at times the point was not observed. Read with
    h5py: an observables.nc variable is an HDF5 dataset of the same name (and reading it
    directly is a hundred times faster than opening the file with xarray)."""
    block = np.full((1, len(paths), length, *rest), np.nan if dtype.kind == "f" else 0, dtype)
    for k, path in enumerate(paths):
        if path is None:
            continue
        with h5py.File(path, "r") as f:
            if name not in f and dtype.kind == "f":
                continue  # an observable of a later turnover version: NaN
            if name not in f:
                raise StudyError(f"{path}: has no {name}, which other runs of its state point have")
            data = f[name][()]
        expected = length if positions is None else len(positions)
        if data.shape != (expected, *rest):
            raise StudyError(
                f"{path}: {name} has shape {data.shape}, not {(expected, *rest)} like the other "
                "runs of its state point; was the run changed after the sweep?"
            )
        if positions is None:
            block[0, k] = data
        else:
            block[0, k, positions] = data
    return block


def axis_value(value: Any) -> Any:
    """A sweep axis value as a coordinate: a number, bool or string; a list (e.g. a box
    size) as its label text, 16x16."""
    if isinstance(value, str) and value in ("inf", "-inf", "nan"):
        return float(value)
    if isinstance(value, list):
        return label_value([axis_value(v) for v in value])
    return value


__all__ = [
    "ATTEMPTS_DIR",
    "DRIVER_LOCK",
    "INDEX_FILE",
    "RUNS_DIR",
    "STUDY_FILE",
    "load_study",
    "read_index",
    "require_index",
    "sha256_file",
    "write_index",
]
