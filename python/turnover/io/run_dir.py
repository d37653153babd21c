"""The run directory that `turnover.run` writes: its files, status.json, and `describe`.

Layout (docs/output.md)::

    OUT/config.toml        the resolved config, with the run's seed and final time
    OUT/observables.nc     the observations (turnover.io.observables), rewritten atomically
                           at every checkpoint
    OUT/trajectory.gsd     snapshots (turnover.io.trajectory), only if observe.snapshot_every
                           > 0; append-only, committed at every checkpoint
    OUT/checkpoint.ckpt    the engine checkpoint (docs/decisions/0006-checkpoint-format.md)
    OUT/status.json        the run's state (running, finished, interrupted, failed), the time
                           and step of the last checkpoint, seed, version, host and pid
    OUT/failure.ckpt       the state at a blow-up, for inspection; not resumed from

status.json is a JSON object whose ``format`` is ``"turnover-run"`` (`STATUS_FORMAT`): a
directory without it is not a run directory. A directory is in use while its status.json says
``running`` and names a live process on this host (`refuse_if_in_use`): two processes never
write one run directory. The order in which the run loop writes these files, and what a kill
at any moment leaves, is described in `turnover.runner`.

This module imports neither xarray nor gsd until `describe` needs them, so that the study
directory (`turnover.io.study_dir`) and the study file (`turnover.study`) stay quick to import.
"""

from __future__ import annotations

import json
import os
import socket
from pathlib import Path
from typing import Any

from turnover._atomic import atomic_write
from turnover._core import ConfigError
from turnover._files import read_json_document
from turnover._provenance import __version__, git_commit, now
from turnover.config import Config

CONFIG_FILE = "config.toml"
OBSERVABLES_FILE = "observables.nc"
TRAJECTORY_FILE = "trajectory.gsd"
CHECKPOINT_FILE = "checkpoint.ckpt"
STATUS_FILE = "status.json"
#: The state at a blow-up, for inspection (`Simulation.load_checkpoint`); not resumed from.
FAILURE_FILE = "failure.ckpt"
RUN_FILES = (
    CONFIG_FILE,
    OBSERVABLES_FILE,
    TRAJECTORY_FILE,
    CHECKPOINT_FILE,
    STATUS_FILE,
    FAILURE_FILE,
)
#: ``format`` entry of status.json that marks a turnover run directory.
STATUS_FORMAT = "turnover-run"


class RunDirectoryError(ConfigError):
    """A run directory cannot be used as asked (exists, is not a run directory, holds a run
    of another config or seed, or lacks a file that resuming needs)."""


# --- status.json ---------------------------------------------------------------------------


def read_status(out: Path) -> dict[str, Any] | None:
    """status.json of a run directory, or None if there is none; one that cannot be read
    or is not a run's raises `RunDirectoryError`."""
    return read_json_document(
        out / STATUS_FILE, RunDirectoryError, STATUS_FORMAT, "turnover run directory"
    )


def try_read_status(out: Path) -> dict[str, Any] | None:
    """status.json of a run directory, or None if there is none (or it cannot be read, or
    is not a run's)."""
    try:
        return read_status(out)
    except RunDirectoryError:
        return None


def write_status(out: Path, state: str, fields: dict[str, Any], **extra: Any) -> None:
    """Write status.json atomically: its format, `state`, the run's `fields` (time and step
    of the last checkpoint, start and final time, seed, counts), the writer (version, commit,
    time, host and pid, which `refuse_if_in_use` reads), then `extra`."""
    status = {
        "format": STATUS_FORMAT,
        "state": state,
        **fields,
        "turnover_version": __version__,
        "git_commit": git_commit(),
        "updated": now(),
        "host": socket.gethostname(),
        "pid": os.getpid(),
        **extra,
    }
    text = json.dumps(status, indent=2) + "\n"
    atomic_write(out / STATUS_FILE, text.encode())


# --- in use, empty, cleaned ----------------------------------------------------------------


def refuse_if_in_use(out: Path, status: dict[str, Any]) -> None:
    """Two processes must not write one run directory: refuse one that a live process on
    this host has marked as running."""
    pid = status.get("pid")
    if status.get("state") != "running" or status.get("host") != socket.gethostname():
        return
    if not isinstance(pid, int) or pid == os.getpid() or pid <= 0:
        return
    if not process_alive(pid):
        return
    raise RunDirectoryError(
        f"{out}: in use by a running turnover process (pid {pid}); stop it first"
    )


def process_alive(pid: int) -> bool:
    """Whether process `pid` exists and has not exited (a killed process may linger as a
    zombie until its parent reaps it)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass  # exists, owned by another user
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return True  # no /proc: trust kill(0)
    return stat.rsplit(")", 1)[-1].split()[0] not in ("Z", "X")


def non_empty(out: Path) -> bool:
    """Whether `out` is a directory with something in it."""
    return out.is_dir() and any(out.iterdir())


def remove_run_files(out: Path) -> None:
    """Remove a run's files from `out` (other files stay)."""
    # the checkpoint first and status.json last: a kill in between leaves a run directory
    # without a checkpoint, which --resume starts again
    for name in (CHECKPOINT_FILE, OBSERVABLES_FILE, TRAJECTORY_FILE, CONFIG_FILE, STATUS_FILE):
        (out / name).unlink(missing_ok=True)
    remove_temporaries(out)


def remove_temporaries(out: Path) -> None:
    """Temporary files of atomic writes that a killed process left behind."""
    for name in RUN_FILES:
        for tmp in out.glob(f".{name}.*.tmp"):
            tmp.unlink(missing_ok=True)


# --- turnover info -------------------------------------------------------------------------


def describe(out: str | os.PathLike[str]) -> dict[str, Any]:
    """What a run directory holds: its status, config, the number of observations and
    frames, and the files with their sizes (bytes). Raises RunDirectoryError for a
    directory that is not a run directory."""
    import xarray as xr

    from turnover.io import observables, trajectory

    out = Path(out)
    if not out.is_dir():
        raise RunDirectoryError(f"{out}: no such directory")
    status = read_status(out)
    if status is None:
        raise RunDirectoryError(f"{out}: not a turnover run directory (no {STATUS_FILE})")
    config = Config.from_toml(out / CONFIG_FILE)
    info: dict[str, Any] = {"status": status, "config": config, "files": {}}
    for name in RUN_FILES:
        path = out / name
        if path.exists():
            info["files"][name] = path.stat().st_size
    info["observations"] = None
    info["frames"] = None
    info["problems"] = []
    if (out / OBSERVABLES_FILE).exists():
        try:
            with xr.open_dataset(out / OBSERVABLES_FILE, engine=observables.ENGINE) as ds:
                info["observations"] = ds.sizes["time"]
                if ds.sizes["time"]:
                    info["observed_times"] = (float(ds.time[0]), float(ds.time[-1]))
        except (OSError, ValueError) as e:
            info["problems"].append(f"{OBSERVABLES_FILE} cannot be read ({e})")
    if (out / TRAJECTORY_FILE).exists():
        try:
            info["frames"] = trajectory.frame_count(out / TRAJECTORY_FILE)
        except (OSError, RuntimeError) as e:
            info["problems"].append(f"{TRAJECTORY_FILE} cannot be read ({e})")
    info["recovery"] = recovery_hint(status, config) if status.get("state") == "failed" else None
    info["in_use"] = False
    if status.get("state") == "running":
        try:
            refuse_if_in_use(out, status)
        except RunDirectoryError:
            info["in_use"] = True
    return info


def recovery_hint(status: dict[str, Any], config: Config) -> str:
    """What will let a failed run continue: resuming as it is fails at the same step (the
    run is deterministic), so an entry that a resume may change
    (``turnover.runner.RESUME_CHANGEABLE_KEYS``) must change."""
    error = str(status.get("error") or "")
    if "max_cells" in error:
        limit = int(config.run["max_cells"])
        return (
            f"raise run.max_cells (now {limit}) if this size is wanted: --resume --set "
            f"run.max_cells={10 * limit}; resuming unchanged fails at the same step"
        )
    dt = float(config.dt)
    return (
        f"resume with a smaller dt (now {dt:g}): --resume --set dt={dt / 2:g} continues from "
        "the last good checkpoint; resuming unchanged fails at the same step"
    )


__all__ = [
    "CHECKPOINT_FILE",
    "CONFIG_FILE",
    "FAILURE_FILE",
    "OBSERVABLES_FILE",
    "RUN_FILES",
    "STATUS_FILE",
    "STATUS_FORMAT",
    "TRAJECTORY_FILE",
    "RunDirectoryError",
    "describe",
    "read_status",
    "refuse_if_in_use",
    "try_read_status",
    "write_status",
]
