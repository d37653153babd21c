"""One realization in one run directory: build, step, observe, write, checkpoint, resume.

`run` (exported as `turnover.run`) writes a run directory ``out``: config.toml,
observables.nc, trajectory.gsd (if ``observe.snapshot_every`` > 0), checkpoint.ckpt and
status.json. `turnover.io.run_dir` owns that format (the file names, status.json, `describe`,
the in-use check); this module is the run loop.

The run's files are written by writers (`turnover.writers`) on periodic triggers
(`turnover.triggers.Periodic`): observations at the first state and on the grid
t = k ``observe.every`` (k an integer, t < 0 included), snapshots at the first state and on
t = k ``observe.snapshot_every``, checkpoints at the first state, on t = k
``observe.checkpoint_every`` and at the end; `run`'s ``writers`` add the user's own. At a
checkpoint the GSD file is flushed, then observables.nc rewritten (then the user's writers
flushed), then the checkpoint written, then status.json: a run killed at any moment leaves
files that hold everything up to the last checkpoint, and perhaps more, which ``resume=True``
drops before it continues. Since the trajectory does not depend on when it is observed or
checkpointed (architecture.md, Contracts), a resumed run's files hold the same values as an
uninterrupted run's.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import signal
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from turnover._atomic import atomic_write
from turnover._core import ConfigError, SimulationError
from turnover._provenance import now
from turnover._signals import on_stop_signals
from turnover.config import Config, _flatten
from turnover.io import observables, run_dir, trajectory
from turnover.io.run_dir import (
    CHECKPOINT_FILE,
    CONFIG_FILE,
    FAILURE_FILE,
    OBSERVABLES_FILE,
    STATUS_FILE,
    TRAJECTORY_FILE,
    RunDirectoryError,
    describe,
)
from turnover.simulation import Progress, Simulation, _seed
from turnover.state import State
from turnover.triggers import Periodic
from turnover.writers import (
    CheckpointWriter,
    ObservablesWriter,
    PopulationWarning,
    SnapshotWriter,
    Writer,
)
from turnover.writers import close as close_writer

#: Config entries that may differ between a run directory and the config that resumes it:
#: the seed and final time are the run's own (``seed=``, ``final_time=``), and the thread
#: count does not change the trajectory.
RESUME_FREE_KEYS = frozenset({"threads", "run.seed", "run.final_time"})
#: Config entries that a resume may change, to recover a failed run: numerics and limits,
#: not the model. The run continues from its last checkpoint's cells with the new values
#: (`_Job.resumed`), and status.json and observables.nc record the change (``resumes``).
RESUME_CHANGEABLE_KEYS = frozenset(
    {"dt", "neighbors.skin", "run.max_cells", "observe.checkpoint_every"}
)
#: Of those, the ones the engine holds: changing one restarts the engine from the cells.
_ENGINE_KEYS = frozenset({"dt", "neighbors.skin", "run.max_cells"})
_TOML_SEED_LIMIT = 2**63


class RunInterrupted(KeyboardInterrupt):
    """A run stopped on request (SIGINT, SIGTERM or `run`'s ``stop_when``) after it wrote a
    checkpoint of the state it reached and marked its directory interrupted; ``resume=True``
    continues it. `signum` is the signal's number (None for ``stop_when``)."""

    def __init__(self, message: str, signum: int | None) -> None:
        super().__init__(message)
        self.signum = signum


def run(
    config: Config | str | os.PathLike[str] | None,
    out: str | os.PathLike[str],
    seed: int | None = None,
    *,
    resume: bool = False,
    overwrite: bool = False,
    final_time: float | None = None,
    progress: Progress = True,
    stop_when: Callable[[], bool] | None = None,
    start_from: str | os.PathLike[str] | None = None,
    writers: Sequence[Writer] = (),
) -> Path:
    """Run one realization of `config` into the directory `out` and return its path.

    `config` is a `Config` or the path of a TOML file; with ``resume=True`` it may be None
    (the run directory's own config.toml). `seed` overrides ``run.seed`` and `final_time`
    ``run.final_time``.

    Without `resume` or `overwrite` an existing non-empty `out` is refused. `overwrite`
    replaces the run files in it. ``resume=True`` continues the run in `out` from its last
    checkpoint (a killed run); with `final_time` later than the run's it extends a finished
    run; an empty or missing `out` starts a new run. Resuming refuses a directory that is not
    a run directory, a config that differs from the run's (the keys are named; the thread
    count, ``run.seed`` and ``run.final_time`` may differ) and a `seed` that is not the run's.

    `progress` shows a progress bar (time reached, cells present, speed) on stderr for runs
    that last more than a few seconds; a callable is called instead, after every chunk, with
    the time reached and the cells present (`turnover.sweep` uses it). Raises
    `RunDirectoryError` (a `ConfigError`) for the refusals above, `ConfigError` for a bad
    config, `SimulationError` if the simulation blows up (the last checkpoint stays usable).

    SIGINT (Ctrl-C) and SIGTERM (a batch system's time limit, `timeout`), when `run` is called
    in the main thread, stop the run gracefully: it finishes the current chunk (about one time
    unit), writes a checkpoint, marks the directory interrupted and raises `RunInterrupted`
    (a `KeyboardInterrupt`); a second signal stops it at once. `stop_when`, polled after each
    chunk, does the same from any thread (`turnover.sweep` uses it).

    `start_from` starts the run from a saved state instead of the random fill: a run
    directory (its last checkpoint), a checkpoint file, or ``PATH.gsd:FRAME`` (a trajectory
    frame; ``PATH.gsd`` alone is its last frame). The run starts at that state's time with
    `config`'s parameters and runs to its ``run.final_time``; status.json and observables.nc
    name the source (``started_from``). Raises `RunDirectoryError` for a source that cannot
    be read or that a resumed run did not start from.

    `writers` (`turnover.writers.Writer`) are written with the run's own: at the first state
    of a new run, then after the step that reaches each time of their trigger, after the
    observation and snapshot of that step and before its checkpoint; each is flushed before
    every checkpoint and closed at the end. A resumed run continues from its last checkpoint,
    so they may see the steps after it twice.
    """
    out = Path(out)
    if resume and overwrite:
        raise ConfigError("resume and overwrite exclude each other: choose one")
    if out.exists() and not out.is_dir():
        raise RunDirectoryError(f"{out}: exists and is not a directory")
    status = run_dir.read_status(out)
    if config is None:
        if not (resume and status is not None):
            raise ConfigError("a config is needed, except to resume an existing run directory")
        config = out / CONFIG_FILE
    if not isinstance(config, Config):
        config = Config.from_toml(config)

    origin = None if start_from is None else _starting_state(start_from)
    if resume and status is not None:
        run_dir.refuse_if_in_use(out, status)
        if origin is not None and not _same_origin(status.get("started_from"), origin[1]):
            raise RunDirectoryError(
                f"{out}: holds a run that did not start from {origin[1]['source']}; resume "
                "it without --from, or start the new run in another directory"
            )
        if (out / CHECKPOINT_FILE).exists():
            run_seed, changes = _check_resumable(out, config, status, seed)
            job = _Job.resumed(out, config, status, run_seed, final_time, changes)
            job.execute(progress, stop_when, writers)
            return out
        # killed before its first checkpoint: nothing to keep, start it again (from its
        # saved state, if it had one)
        if origin is None and status.get("started_from"):
            origin = _starting_state(status["started_from"]["source"])
        if seed is None:
            seed = int(status["seed"])
        if final_time is None:
            final_time = float(status["final_time"])
    elif resume:
        if run_dir.non_empty(out):
            raise RunDirectoryError(
                f"{out}: not a turnover run directory (no {STATUS_FILE}); nothing to resume there"
            )
    elif run_dir.non_empty(out):
        if not overwrite:
            raise RunDirectoryError(
                f"{out}: exists and is not empty; pass --overwrite (overwrite=True) to "
                "replace the run in it or --resume (resume=True) to continue it"
            )
        if status is not None:
            run_dir.refuse_if_in_use(out, status)
    job = _Job.fresh(out, config, seed, final_time, origin)  # fails before any deletion
    out.mkdir(parents=True, exist_ok=True)
    run_dir.remove_run_files(out)
    job.start()
    job.execute(progress, stop_when, writers)
    return out


class _Job:
    """The state of one invocation of `run`: the simulation, its writers (the observations
    taken by this process and those kept from earlier processes, the open trajectory, the
    checkpoint) and the run's status."""

    def __init__(
        self,
        out: Path,
        config: Config,
        sim: Simulation,
        *,
        seed: int,
        final_time: float,
        start_time: float,
        created: str,
        kept: xr.Dataset | None,
        kept_frames: int,
        fresh: bool,
        step_offset: int = 0,
        resumes: list[dict[str, Any]] | None = None,
        started_from: dict[str, Any] | None = None,
    ) -> None:
        self.out = out
        self.config = config
        self.sim = sim
        self.seed = seed
        self.engine_seed = sim.seed
        self.final_time = final_time
        self.start_time = start_time
        self.fresh = fresh
        self.kept_frames = kept_frames
        # the run's step = the engine's + step_offset (an engine restarted by a resume with a
        # changed dt counts from 0); the resumes that changed the config, for provenance
        self.step_offset = step_offset
        self.resumes = list(resumes or [])
        # what status.json says of the checkpoint on disk (a restarted engine's seed, offset
        # and resume record count only once its first checkpoint is written)
        self.on_disk = (self.engine_seed, step_offset, list(resumes or []))
        # the last checkpoint on disk, and whether this process has written one
        self.checkpoint_step: int | None = None if fresh else self.step
        self.checkpoint_time: float | None = None if fresh else sim.time
        self.checkpointed = False
        #: Where a run from a saved state started (`run`'s ``start_from``), for provenance.
        self.started_from = started_from
        attrs = {}
        if started_from is not None:  # provenance: the saved state it started from
            attrs["started_from"] = json.dumps(started_from)
        if self.resumes:  # provenance: where a resume changed the config
            attrs["resumes"] = json.dumps(self.resumes)
        self.observables = ObservablesWriter(
            Periodic(float(config.observe["every"])),
            out / OBSERVABLES_FILE,
            config,
            seed=seed,
            created=created,
            kept=kept,
            step_offset=step_offset,
            attrs=attrs,
        )
        # opened by execute_loop
        self.snapshots: SnapshotWriter | None = None
        self.checkpointer: _RunCheckpoint | None = None
        # a stop asked for by a signal (its number) or by stop_when (0)
        self.stop_signal: int | None = None
        self.stop_when: Callable[[], bool] | None = None

    @classmethod
    def fresh(
        cls,
        out: Path,
        config: Config,
        seed: int | None,
        final_time: float | None,
        origin: tuple[State, dict[str, Any]] | None = None,
    ) -> _Job:
        run_seed = _seed(config, seed)
        config = _effective_config(config, run_seed, final_time)
        if origin is None:
            sim = Simulation(config, seed=run_seed)
        else:
            state, _ = origin
            final = float(config.run["final_time"])
            if not final > state.time:
                raise ConfigError(
                    f"run.final_time: got {final:g}; a run from a saved state at "
                    f"t = {state.time:g} needs a later final time (--final-time or "
                    "run.final_time)"
                )
            sim = Simulation.from_state(config, state, seed=run_seed)
        job = cls(
            out,
            config,
            sim,
            seed=run_seed,
            final_time=float(config.run["final_time"]),
            start_time=sim.time,
            created=now(),
            kept=None,
            kept_frames=0,
            fresh=True,
            started_from=None if origin is None else origin[1],
        )
        return job

    def start(self) -> None:
        """Mark the (emptied) directory as this run's: status.json first, so that a kill at
        any moment leaves a directory that --resume accepts."""
        self.write_status("running")
        atomic_write(self.out / CONFIG_FILE, self.config.to_toml().encode())

    @classmethod
    def resumed(
        cls,
        out: Path,
        config: Config,
        status: dict[str, Any],
        seed: int,
        final_time: float | None,
        changes: dict[str, tuple[Any, Any]] | None = None,
    ) -> _Job:
        sim = Simulation.load_checkpoint(out / CHECKPOINT_FILE, threads=config.threads)
        engine_seed = int(status.get("engine_seed", seed))
        if sim.seed != engine_seed:
            raise RunDirectoryError(
                f"{out}: {CHECKPOINT_FILE} holds seed {sim.seed}, {STATUS_FILE} seed {engine_seed}"
            )
        step_offset = int(status.get("step_offset", 0))
        resumes = list(status.get("resumes", []))
        final = float(status["final_time"] if final_time is None else final_time)
        if final < sim.time - 0.5 * sim.dt:
            raise RunDirectoryError(
                f"{out}: final time {final:g} is before the time the run has reached ({sim.time:g})"
            )
        config = _effective_config(config, seed, final)
        # the engine's entries as the checkpoint holds them (config.toml may already carry
        # those of a resume that failed before its first checkpoint)
        changes = {k: v for k, v in (changes or {}).items() if k not in _ENGINE_KEYS}
        held, wanted = dict(_flatten(sim.config.to_dict())), dict(_flatten(config.to_dict()))
        for key in sorted(_ENGINE_KEYS):
            if held.get(key) != wanted.get(key):
                changes[key] = (held.get(key), wanted.get(key))
        if changes:
            step = sim.step + step_offset
            if changes.keys() & _ENGINE_KEYS:
                # a new engine from the checkpoint's cells: same cells, time and clone set;
                # alive cells draw their remaining lifetimes anew (exact in distribution:
                # death comes at a constant rate), from a seed of its own
                engine_seed = _restart_seed(seed, step)
                sim = Simulation.from_state(config, sim.state(), seed=engine_seed)
                step_offset = step
            resumes.append(
                {
                    "time": sim.time,
                    "step": step,
                    "changed": {k: list(v) for k, v in sorted(changes.items())},
                    "after": status.get("state"),
                    "error": status.get("error"),
                    "engine_seed": engine_seed,
                    "at": now(),
                }
            )
        config = _effective_config(config, seed, final)
        path = out / OBSERVABLES_FILE
        try:
            kept = observables.read_observables(path)
        except (OSError, ValueError) as e:
            raise RunDirectoryError(f"{path}: cannot be read to resume the run ({e})") from None
        reached = sim.step + step_offset
        kept = kept.isel(time=kept["step"].values <= reached)
        frames = 0
        if float(config.observe["snapshot_every"]) > 0:
            gsd_path = out / TRAJECTORY_FILE
            if not gsd_path.exists():
                raise RunDirectoryError(f"{gsd_path}: missing; cannot resume the run")
            try:
                frames = int(np.count_nonzero(trajectory.frame_steps(gsd_path) <= reached))
                trajectory.keep_frames(gsd_path, frames)
            except (OSError, RuntimeError, ValueError) as e:
                raise RunDirectoryError(
                    f"{gsd_path}: cannot be read to resume the run ({e})"
                ) from None
        run_dir.remove_temporaries(out)
        job = cls(
            out,
            config,
            sim,
            seed=seed,
            final_time=final,
            start_time=float(status["start_time"]),
            created=str(kept.attrs.get("created", now())),
            kept=kept,
            kept_frames=frames,
            fresh=False,
            step_offset=step_offset,
            resumes=resumes,
            started_from=status.get("started_from"),
        )
        job.on_disk = (
            int(status.get("engine_seed", seed)),
            int(status.get("step_offset", 0)),
            list(status.get("resumes", [])),
        )
        atomic_write(out / CONFIG_FILE, config.to_toml().encode())
        return job

    @property
    def step(self) -> int:
        """The run's step: the engine's, plus the steps before an engine restart."""
        return self.sim.step + self.step_offset

    # --- the loop ------------------------------------------------------------------------

    @property
    def frames(self) -> int:
        """Frames in trajectory.gsd."""
        return self.kept_frames if self.snapshots is None else self.snapshots.frames

    def execute(
        self,
        progress: Progress,
        stop_when: Callable[[], bool] | None = None,
        writers: Sequence[Writer] = (),
    ) -> None:
        if not self.fresh and self.steps_to(self.final_time) == 0 and self.finished_before():
            return
        self.stop_when = stop_when
        with self.stop_signals():
            self.execute_loop(progress, writers)

    def execute_loop(self, progress: Progress, extra: Sequence[Writer]) -> None:
        try:
            snapshot_every = float(self.config.observe["snapshot_every"])
            if snapshot_every > 0:
                self.snapshots = SnapshotWriter(
                    Periodic(snapshot_every),
                    self.out / TRAJECTORY_FILE,
                    self.config,
                    append=not self.fresh,
                    frames=self.kept_frames,
                    step_offset=self.step_offset,
                )
            gsd = [] if self.snapshots is None else [self.snapshots]
            # at a checkpoint: trajectory.gsd, then observables.nc, then the user's writers
            self.checkpointer = _RunCheckpoint(self, [*gsd, self.observables, *extra])
            # at one step: the observation, the snapshot, the user's writers, the checkpoint
            writers: list[Writer] = [self.observables, *gsd, *extra, self.checkpointer]
            if self.fresh:
                for writer in writers:
                    writer.write(self.sim)
            else:  # in use from now on, not from its first checkpoint: a second --resume is refused
                self.write_status("running")
            self.sim.run(
                self.final_time, progress, writers=writers, before_chunk=self.stop_if_asked
            )
            if not self.checkpointed or self.checkpoint_step != self.step:
                self.checkpoint()
        except SimulationError as e:
            failure = self.out / FAILURE_FILE
            self.sim.save_checkpoint(failure)
            self.write_status("failed", error=str(e), failure_state=FAILURE_FILE)
            raise SimulationError(
                f"{e} The state at the failure is saved in {failure} "
                "(turnover.Simulation.load_checkpoint); the last checkpoint stays resumable."
            ) from None
        except _Stop:
            self.checkpoint()
            name = "stop_when" if not self.stop_signal else signal.Signals(self.stop_signal).name
            self.write_status("interrupted", stopped_by=name)
            raise RunInterrupted(
                f"{self.out}: stopped by {name} at t = {self.sim.time:g}; checkpoint written",
                self.stop_signal or None,
            ) from None
        except KeyboardInterrupt:
            self.write_status("interrupted")
            raise
        finally:
            for writer in [self.snapshots, *extra]:
                if writer is not None:
                    close_writer(writer)

    def stop_signals(self) -> contextlib.AbstractContextManager[None]:
        """SIGINT and SIGTERM ask the run to stop after the current chunk (a second one raises
        KeyboardInterrupt at once)."""

        def ask_to_stop(signum: int) -> None:
            if self.stop_signal is not None:
                raise KeyboardInterrupt
            self.stop_signal = signum

        return on_stop_signals(ask_to_stop)

    def stop_if_asked(self) -> None:
        if self.stop_signal is None and self.stop_when is not None and self.stop_when():
            self.stop_signal = 0
        if self.stop_signal is not None:
            raise _Stop

    def finished_before(self) -> bool:
        status = run_dir.read_status(self.out)
        return status is not None and status.get("state") == "finished"

    def steps_to(self, t: float) -> int:
        """Steps from now to time t; 0 once the step at which t is reached is reached."""
        return self.sim.steps_until(t)

    # --- the checkpoint ------------------------------------------------------------------

    def checkpoint(self) -> None:
        """Flush GSD, rewrite observables.nc, flush the user's writers, write the checkpoint,
        update status.json (`_RunCheckpoint`)."""
        assert self.checkpointer is not None
        self.checkpointer.write(self.sim)

    def checkpoint_written(self) -> None:
        self.checkpoint_step = self.step
        self.checkpoint_time = self.sim.time
        self.on_disk = (self.engine_seed, self.step_offset, list(self.resumes))
        self.checkpointed = True
        finished = self.steps_to(self.final_time) == 0
        self.write_status("finished" if finished else "running")

    def write_status(self, state: str, **extra: Any) -> None:
        fields = {
            "time": self.checkpoint_time,
            "step": self.checkpoint_step,
            "start_time": self.start_time,
            "final_time": self.final_time,
            "seed": self.seed,
            "observations": self.observables.count,
            "frames": self.frames,
        }
        if self.started_from is not None:
            extra["started_from"] = self.started_from
        engine_seed, step_offset, resumes = self.on_disk
        if resumes:
            extra.update(engine_seed=engine_seed, step_offset=step_offset, resumes=resumes)
        run_dir.write_status(self.out, state, fields, **extra)


class _RunCheckpoint(CheckpointWriter):
    """The run's checkpoint writer: flushes the other writers, writes checkpoint.ckpt, then
    records it in status.json (`_Job.checkpoint_written`)."""

    def __init__(self, job: _Job, flush_first: Sequence[Writer]) -> None:
        trigger = Periodic(float(job.config.observe["checkpoint_every"]))
        super().__init__(trigger, job.out / CHECKPOINT_FILE, flush_first)
        self.job = job

    def write(self, sim: Simulation) -> None:
        super().write(sim)
        self.job.checkpoint_written()


class _Stop(Exception):
    """Raised between chunks once a stop was asked for (`_Job.stop_if_asked`)."""


def _effective_config(config: Config, seed: int, final_time: float | None) -> Config:
    """The config as run: its final time, and its seed where TOML can hold it."""
    values: dict[str, Any] = {}
    if final_time is not None:
        values["run.final_time"] = float(final_time)
    if seed < _TOML_SEED_LIMIT:
        values["run.seed"] = seed
    return config.with_values(values) if values else config


def _starting_state(source: str | os.PathLike[str]) -> tuple[State, dict[str, Any]]:
    """The state that `run`'s ``start_from`` names, and its provenance record: a run
    directory (its checkpoint.ckpt), a checkpoint file, ``PATH.gsd`` (the last frame) or
    ``PATH.gsd:FRAME``."""
    text = os.fspath(source)
    path, frame = Path(text), None
    head, sep, tail = text.rpartition(":")
    if sep and head.endswith(".gsd"):
        try:
            frame = int(tail)
        except ValueError:
            raise RunDirectoryError(
                f"--from {text}: the frame must be an integer (PATH.gsd:FRAME, e.g. "
                f"{head}:-1 for the last)"
            ) from None
        path = Path(head)
    if path.is_dir():
        if not (path / CHECKPOINT_FILE).exists():
            raise RunDirectoryError(
                f"--from {text}: no {CHECKPOINT_FILE} in that directory (not a run directory, "
                f"or a run killed before its first checkpoint); name a trajectory frame as "
                f"{path / TRAJECTORY_FILE}:FRAME"
            )
        path = path / CHECKPOINT_FILE
    if not path.exists():
        raise RunDirectoryError(f"--from {text}: no such file or directory")
    record: dict[str, Any] = {"source": text, "file": str(path.resolve())}
    try:
        if path.suffix == ".gsd":
            index = -1 if frame is None else frame
            state = trajectory.read_frame(path, index)
            count = trajectory.frame_count(path)
            record["frame"] = index % count
            record["frames"] = count
        else:
            sim = Simulation.load_checkpoint(path)
            state = sim.state()
            record.update(seed=sim.seed, step=sim.step)
    except (OSError, RuntimeError, ValueError, IndexError) as e:
        raise RunDirectoryError(f"--from {text}: cannot be read ({e})") from None
    record["time"] = float(state.time)
    record["cells"] = len(state)
    return state, record


def _same_origin(recorded: dict[str, Any] | None, given: dict[str, Any]) -> bool:
    """Whether a run's ``started_from`` names the same file and frame as `given`."""
    if not recorded:
        return False
    return (recorded.get("file"), recorded.get("frame")) == (given["file"], given.get("frame"))


def _check_resumable(
    out: Path, config: Config, status: dict[str, Any], seed: int | None
) -> tuple[int, dict[str, tuple[Any, Any]]]:
    """The run's seed and the changed entries of `RESUME_CHANGEABLE_KEYS` (key: (old, new)),
    after checking that `config` and `seed` are otherwise those of the run."""
    path = out / CONFIG_FILE
    try:
        stored = Config.from_toml(path)
    except ConfigError as e:
        raise RunDirectoryError(f"{path}: cannot be read to resume the run ({e})") from None
    differing = stored.differences(config) - RESUME_FREE_KEYS
    refused = differing - RESUME_CHANGEABLE_KEYS
    if refused:
        raise RunDirectoryError(
            f"{out}: the config differs from the run's {CONFIG_FILE} in "
            f"{', '.join(sorted(refused))}; resume with the run's own config (only "
            f"{', '.join(sorted(RESUME_CHANGEABLE_KEYS))} may change) or start a new run in "
            "another directory"
        )
    run_seed = int(status["seed"])
    if seed is not None and _seed(config, seed) != run_seed:
        raise RunDirectoryError(
            f"{out}: holds the run with seed {run_seed}, not {seed}; resume without a seed "
            "or start a new run in another directory"
        )
    old, new = dict(_flatten(stored.to_dict())), dict(_flatten(config.to_dict()))
    return run_seed, {key: (old.get(key), new.get(key)) for key in differing}


def _restart_seed(seed: int, step: int) -> int:
    """The engine seed of a run restarted at `step` with a changed config: its random
    streams must not repeat those of the run's first `step` steps (keyed by seed and step)."""
    digest = hashlib.sha256(f"turnover-restart:{seed}:{step}".encode()).digest()
    return int.from_bytes(digest[:8], "little") % _TOML_SEED_LIMIT


__all__ = ["PopulationWarning", "RunDirectoryError", "RunInterrupted", "describe", "run"]
