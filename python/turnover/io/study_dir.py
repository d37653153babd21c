"""The study directory that `turnover sweep` writes: its layout, index, attempts log and
locks, and `load_study`.

Layout (docs/sweeps.md)::

    DIR/study.toml                         the study file as given
    DIR/index.json                         the study index (below), rewritten atomically
    DIR/runs/<label>/<r>/                  one run directory per realisation
                                           (turnover.io.run_dir)
    DIR/attempts/<label>/<r>.jsonl         the run's lock (flock) and the log of its attempts
    DIR/.sweep.lock                        held by the driver while a sweep runs
    DIR/stop                               created by a driver that was asked to stop

index.json holds the study (name, seed, scale), every state point (label, kind, degradation
factors, sweep-axis values, config) and every run (its directory, seed, state, and for a
finished run the SHA-256 of its observables.nc). Infinite numbers are written as the strings
"inf" and "-inf" (JSON has no infinity); ``float()`` reads them back. `open_index` creates
the index of a new study directory or checks that a study may resume an existing one.

A lock (`FileLock`) is an exclusive `fcntl.flock` on a file that also logs its owners, one
JSON object a line: the driver's on ``.sweep.lock`` (`driver_lock`), a run's on its attempts
file, whose "start" and "end" records are the log of the run's attempts (`read_attempts`).

`load_study` stacks the finished runs of one kind into one xarray Dataset over (point,
realisation), backed by dask arrays read lazily from the run files. dask, h5py and xarray are
imported only there, so that this module, which `turnover.study` imports for its labels and
errors, is quick to import.
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import json
import math
import os
import re
import socket
import time
from collections.abc import Callable, Iterator
from pathlib import Path, PurePosixPath
from typing import TYPE_CHECKING, Any

import numpy as np

from turnover._atomic import atomic_write
from turnover._core import ConfigError
from turnover._files import read_json_document
from turnover._provenance import __version__, git_commit, now
from turnover.config import Config
from turnover.io.run_dir import OBSERVABLES_FILE, try_read_status

if TYPE_CHECKING:
    import xarray as xr

STUDY_FILE = "study.toml"
INDEX_FILE = "index.json"
RUNS_DIR = "runs"
ATTEMPTS_DIR = "attempts"
ATTEMPTS_SUFFIX = ".jsonl"
DRIVER_LOCK = ".sweep.lock"
#: Created in the study directory by a driver that got SIGINT or SIGTERM: every task that sees
#: it checkpoints its run after the current chunk and returns (removed when a sweep starts).
STOP_FILE = "stop"
#: ``format`` entry of index.json that marks a turnover study directory.
INDEX_FORMAT = "turnover-study"
INDEX_SCHEMA_VERSION = 1
#: Config keys that may differ between a study directory and the study that resumes it
#: (``run.final_time`` only later: the finished runs are then extended).
RESUME_FREE_KEYS = frozenset({"threads"})
EXTENSIBLE_KEY = "run.final_time"
#: Seconds between two polls of a held lock.
LOCK_POLL = 0.5
#: Realisations per dask chunk of `load_study` (a disk study's per-annulus variables: about
#: 19 MB per chunk of 100 runs of 1201 observations).
REALISATION_CHUNK = 100
#: What a label value may be made of: it names directories.
_SAFE = re.compile(r"^[A-Za-z0-9._+-]+$")


class StudyError(ConfigError):
    """A study file that cannot be run as written (names the field, the value and what is
    allowed), or a study directory that does not match the study."""


# --- names ---------------------------------------------------------------------------------


def label_value(value: Any, path: str = "", fail: Any = None) -> str:
    """A value as it appears in a label (which names the state point's directories): the
    shortest repr of a float without a trailing ".0" (20, 0.05, -inf), true/false, a list
    joined by "x" (16x16). A text that cannot name a directory raises `fail(message)`
    (default `StudyError`)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        text = repr(value)
        return text[:-2] if text.endswith(".0") else text
    if isinstance(value, int):
        return str(value)
    if isinstance(value, list):
        return "x".join(label_value(v, path, fail) for v in value)
    text = str(value)
    if not _SAFE.match(text):
        message = (
            f"sweep.{path}: the value {text!r} cannot name a directory; allowed letters, "
            "digits and . _ + -"
        )
        raise (fail(message) if fail else StudyError(message))
    return text


def run_path(label: str, name: str) -> PurePosixPath:
    """A run's directory relative to the study directory: runs/<label>/<name>."""
    return PurePosixPath(RUNS_DIR, label, name)


def attempts_path(label: str, name: str) -> str:
    """A run's attempts file (its lock) relative to the study directory:
    attempts/<label>/<name>.jsonl."""
    return f"{ATTEMPTS_DIR}/{label}/{name}{ATTEMPTS_SUFFIX}"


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


# --- creating and resuming the index --------------------------------------------------------


def open_index(study: Any, out: Path, resume: bool) -> dict[str, Any]:
    """The index of a new study directory, or that of the study being resumed (with the
    runs the study adds). `study` is a `turnover.study.Study`; a new directory gets its
    study.toml and index.json, and a directory that holds something else, or another study
    (`RESUME_FREE_KEYS`, `EXTENSIBLE_KEY`), raises `StudyError`."""
    existing = read_index(out)
    if existing is None:
        others = sorted(p.name for p in out.iterdir() if p.name != DRIVER_LOCK)
        if others:
            what = "nothing to resume there" if resume else "choose a new directory for the study"
            raise StudyError(
                f"{out}: exists, is not empty ({others[0]}, ...) and holds no study "
                f"({INDEX_FILE}); {what}"
            )
        index = new_index(study)
        atomic_write(out / STUDY_FILE, study.text.encode())
        write_index(out, index)
        return index
    if not resume:
        raise StudyError(
            f"{out}: holds a study already ({INDEX_FILE}); pass --resume (resume=True) to "
            "continue it, or choose another directory"
        )
    _check_same_study(study, existing, out)
    fresh = new_index(study)
    for run_id in fresh["runs"]:
        if run_id in existing["runs"]:
            fresh["runs"][run_id] = existing["runs"][run_id]
    fresh["created"] = existing.get("created", fresh["created"])
    if study.text != (out / STUDY_FILE).read_text(encoding="utf-8"):
        atomic_write(out / STUDY_FILE, study.text.encode())
    return fresh


def new_index(study: Any) -> dict[str, Any]:
    """The index of a `turnover.study.Study` whose runs have not started (all pending)."""
    points = [
        {
            "label": p.label,
            "kind": p.kind,
            # every clone of the runs, the study's own first (H and L, or A), then any
            # extra (passive) clone: the clone dimension of their observables
            "clones": [c["name"] for c in p.config.clones],
            "degradation_factors": [float(c["degradation_factor"]) for c in p.config.clones],
            "axes": dict(p.axes),
            "realisations": p.realisations,
            "config": p.config.to_toml(),
        }
        for p in study.points
    ]
    runs = {
        r.id: {
            "point": r.point.label,
            "realisation": r.index,
            "dir": str(r.run_dir),
            "attempts": attempts_path(r.point.label, r.name),
            "seed": r.seed,
            "state": "pending",
            "sha256": None,
        }
        for r in study.realisations()
    }
    return {
        "format": INDEX_FORMAT,
        "schema_version": INDEX_SCHEMA_VERSION,
        "name": study.name,
        "seed": study.seed,
        "scale": study.scale,
        **({"set": study.overrides} if study.overrides else {}),
        "created": now(),
        "points": points,
        "runs": runs,
    }


def _check_same_study(study: Any, existing: dict[str, Any], out: Path) -> None:
    """Refuse to resume a directory with a study whose runs would differ from its runs."""
    again = f"resume with the study's own file ({out / STUDY_FILE}) or choose a new directory"
    if existing["seed"] != study.seed:
        raise StudyError(
            f"{out}: holds the study with study.seed = {existing['seed']}, not {study.seed}; "
            f"{again}"
        )
    if existing["scale"] != study.scale:
        raise StudyError(
            f"{out}: holds the study at scale {existing['scale']!r}, not {study.scale!r}; "
            f"resume with --scale {existing['scale']} (scale={existing['scale']!r})"
        )
    points = {p.label: p for p in study.points}
    for old in existing["points"]:
        new = points.get(old["label"])
        if new is None:
            raise StudyError(
                f"{out}: holds the state point {old['label']}, which this study does not have; "
                f"{again}"
            )
        before = Config.from_toml_text(old["config"])
        differing = before.differences(new.config) - RESUME_FREE_KEYS
        if EXTENSIBLE_KEY in differing:
            was, now_ = float(before.run["final_time"]), float(new.config.run["final_time"])
            if now_ < was:
                raise StudyError(
                    f"{out}: the state point {old['label']} runs to t = {was:g}; a study "
                    f"resumed with run.final_time = {now_:g} would shorten it (extending is "
                    f"allowed, shortening is not); {again}"
                )
            differing.discard(EXTENSIBLE_KEY)
        if differing:
            raise StudyError(
                f"{out}: the state point {old['label']} was run with another config (it "
                f"differs in {', '.join(sorted(differing))}); {again}"
            )
    runs = {r.id: r for r in study.realisations()}
    for run_id, entry in existing["runs"].items():
        r = runs.get(run_id)
        if r is None or str(r.run_dir) != entry["dir"] or r.seed != entry["seed"]:
            raise StudyError(
                f"{out}: holds the run {run_id}, which this study does not have (or with "
                f"another directory or seed); {again}"
            )


# --- locks and the attempts log -------------------------------------------------------------


class FileLock:
    """An exclusive `fcntl.flock` on a file that also logs its owners (JSON lines).

    flock locks are released by the kernel when their holder dies, so a killed worker or
    driver never leaves a stale lock. They exclude processes on one host; across hosts they
    hold only where the shared file system implements them (docs/sweeps.md, Locks).
    """

    def __init__(self, path: Path) -> None:
        self.path = path
        self.fd: int | None = None

    def acquire(
        self,
        *,
        blocking: bool = True,
        on_wait: Callable[[dict[str, Any] | None], None] | None = None,
    ) -> float:
        """Take the lock, polling while another process holds it; returns the seconds
        waited. With ``blocking=False`` raises `LockHeld` instead of waiting."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_APPEND, 0o644)
        began = time.perf_counter()
        told = False
        while True:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                break
            except BlockingIOError:
                if not blocking:
                    os.close(fd)
                    raise LockHeld(self.owner()) from None
                if on_wait is not None and not told:
                    on_wait(self.owner())
                    told = True
                time.sleep(LOCK_POLL)
        self.fd = fd
        return time.perf_counter() - began

    def log(self, record: dict[str, Any]) -> None:
        assert self.fd is not None
        os.write(self.fd, (json.dumps(record) + "\n").encode())
        os.fsync(self.fd)

    def truncate(self) -> None:
        assert self.fd is not None
        os.ftruncate(self.fd, 0)

    def release(self) -> None:
        if self.fd is not None:
            fcntl.flock(self.fd, fcntl.LOCK_UN)
            os.close(self.fd)
            self.fd = None

    def owner(self) -> dict[str, Any] | None:
        """The last owner the file names (its last "start" record)."""
        try:
            lines = self.path.read_text(encoding="utf-8").splitlines()
        except OSError:
            return None
        for line in reversed(lines):
            try:
                record = json.loads(line)
            except json.JSONDecodeError:
                continue
            if isinstance(record, dict) and record.get("event") == "start":
                return record
        return None


class LockHeld(Exception):
    """Another process holds a `FileLock` (`owner`: its last "start" record, if any)."""

    def __init__(self, owner: dict[str, Any] | None) -> None:
        super().__init__(owner)
        self.owner = owner


def read_attempts(path: str | os.PathLike[str]) -> list[dict[str, Any]]:
    """The records of an attempts file (attempts/<label>/<r>.jsonl): one "start" and, unless
    the attempt was killed, one "end" per attempt."""
    try:
        lines = Path(path).read_text(encoding="utf-8").splitlines()
    except FileNotFoundError:
        return []
    return [json.loads(line) for line in lines if line.strip()]


@contextlib.contextmanager
def driver_lock(out: Path) -> Iterator[None]:
    """One driver per study directory at a time: hold ``.sweep.lock``, naming this process
    in it; raises `StudyError` naming the driver that holds it."""
    lock = FileLock(out / DRIVER_LOCK)
    try:
        lock.acquire(blocking=False)
    except LockHeld as held:
        who = held.owner or {}
        raise StudyError(
            f"{out}: another sweep is running in it (pid {who.get('pid', '?')} on "
            f"{who.get('host', '?')} since {who.get('time', '?')}); wait for it or stop it"
        ) from None
    try:
        lock.truncate()
        lock.log(
            {"event": "start", "pid": os.getpid(), "host": socket.gethostname(), "time": now()}
        )
        yield
    finally:
        lock.release()


# --- reading ---------------------------------------------------------------------------------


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
        status = try_read_status(out / entry["dir"])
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
    import dask
    import dask.array
    import xarray as xr

    from turnover.io.observables import ENGINE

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
        status = try_read_status(out / entry["dir"])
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
    import h5py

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
    "STOP_FILE",
    "STUDY_FILE",
    "FileLock",
    "LockHeld",
    "StudyError",
    "attempts_path",
    "describe_study",
    "driver_lock",
    "label_value",
    "load_study",
    "new_index",
    "open_index",
    "read_attempts",
    "read_index",
    "require_index",
    "run_path",
    "sha256_file",
    "write_index",
]
