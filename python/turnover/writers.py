"""Writers: what a run records, each on its own trigger (`turnover.triggers`).

A writer is any object with a `trigger` and a ``write(sim)`` method (`Writer`); it may also
have ``flush()`` (make what it wrote durable: a run calls it before each checkpoint) and
``close()`` (a run calls it at its end, also after an error). `Simulation.run` calls
``write(sim)`` after the step that reaches each of its trigger's times; `turnover.run` adds
the writers of the run directory (observables.nc, trajectory.gsd, checkpoint.ckpt) and calls
each writer once more at the first state of a new run. As HOOMD-blue's writers::

    class CloneCounts:
        trigger = turnover.triggers.Periodic(10.0)

        def __init__(self):
            self.rows = []

        def write(self, sim):
            self.rows.append((sim.time, sim.observe().alive))

    counts = CloneCounts()
    sim.run(until=100.0, writers=[counts])      # or turnover.run(cfg, out, writers=[counts])

A resumed `turnover.run` continues from its last checkpoint, so a writer of a run that was
killed may see the steps after that checkpoint twice; the run directory's own writers drop
what lies after it (docs/output.md, Checkpoints, kills and resume).
"""

from __future__ import annotations

import dataclasses
import os
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Protocol, runtime_checkable

from turnover._provenance import __version__, git_commit
from turnover.io import observables, trajectory
from turnover.triggers import Trigger

if TYPE_CHECKING:
    import xarray as xr

    from turnover.config import Config
    from turnover.observation import Observation
    from turnover.simulation import Simulation


class PopulationWarning(RuntimeWarning):
    """The population of a run died out (no alive cell left)."""


@runtime_checkable
class Writer(Protocol):
    """What `Simulation.run` and `turnover.run` call: ``write(sim)`` when `trigger` fires.

    Optional: ``flush()``, called before each checkpoint of `turnover.run`, and ``close()``,
    called at its end."""

    trigger: Trigger

    def write(self, sim: Simulation) -> None:
        """Record the current state of `sim`."""


def flush(writer: Writer) -> None:
    """``writer.flush()``, where the writer has one."""
    method = getattr(writer, "flush", None)
    if method is not None:
        method()


def close(writer: Writer) -> None:
    """``writer.close()``, where the writer has one."""
    method = getattr(writer, "close", None)
    if method is not None:
        method()


class ObservablesWriter:
    """Takes an `Observation` (`Simulation.observe`) each time `trigger` fires; `flush`
    writes all of them to `path` as observables.nc (`turnover.io.observables`).

    `config` and `seed` are recorded in the file. `kept` is a Dataset of earlier observations
    that the new ones follow (a resumed run), `step_offset` is added to the simulation's step
    (an engine restarted by a resume counts from 0) and `attrs` are further attributes of the
    file. The first observation with no alive cell warns once (`PopulationWarning`).
    """

    def __init__(
        self,
        trigger: Trigger,
        path: str | os.PathLike[str],
        config: Config,
        *,
        seed: int,
        created: str | None = None,
        kept: xr.Dataset | None = None,
        step_offset: int = 0,
        attrs: Mapping[str, str] | None = None,
    ) -> None:
        self.trigger = trigger
        self.path = Path(path)
        self.config = config
        self.seed = seed
        self.created = created
        self.kept = kept
        self.step_offset = step_offset
        self.attrs = dict(attrs or {})
        #: The observations taken by this writer, in time order.
        self.observations: list[Observation] = []
        self.extinct = False

    def write(self, sim: Simulation) -> None:
        o = sim.observe()
        o = dataclasses.replace(o, step=o.step + self.step_offset)
        if not self.extinct and int(o.alive.sum()) == 0:
            self.extinct = True
            warnings.warn(
                f"{self.path.parent}: the population died out at t = {o.time:g} (step "
                f"{o.step}): no alive cell is left, so nothing can grow again. Likely cause: "
                "growth too slow for the death rate (model.growth_rate * G(F) < "
                "model.death_rate / ln 2), or a very small domain. The run continues to its "
                "final time.",
                PopulationWarning,
                stacklevel=2,
            )
        self.observations.append(o)

    @property
    def count(self) -> int:
        """Observations in the file once flushed: those kept and those taken."""
        return (0 if self.kept is None else self.kept.sizes["time"]) + len(self.observations)

    def dataset(self) -> xr.Dataset:
        """The kept observations followed by those taken, as one Dataset."""
        if not self.observations:
            if self.kept is None:
                raise ValueError(f"{self.path}: no observation to write yet")
            ds = self.kept.copy()
            ds.attrs.update(
                config=self.config.to_toml(),
                turnover_version=__version__,
                git_commit=git_commit(),
            )
        else:
            ds = observables.observations_to_dataset(
                self.observations, self.config, seed=self.seed, created=self.created
            )
            if self.kept is not None:
                ds = observables.append_observations(self.kept, ds)
        ds.attrs.update(self.attrs)
        return ds

    def flush(self) -> None:
        """Rewrite `path` with every observation, atomically."""
        observables.write_observables(self.dataset(), self.path)


class SnapshotWriter:
    """Appends a frame (the cells, their S and the step) to the GSD file `path` each time
    `trigger` fires (`turnover.io.trajectory`; OVITO reads it).

    `append` continues an existing file of `frames` frames (a resumed run); `step_offset` is
    added to the simulation's step. The file is open until `close`.
    """

    def __init__(
        self,
        trigger: Trigger,
        path: str | os.PathLike[str],
        config: Config,
        *,
        append: bool = False,
        frames: int = 0,
        step_offset: int = 0,
    ) -> None:
        self.trigger = trigger
        self.path = Path(path)
        self.step_offset = step_offset
        #: Frames in the file: those it held and those appended.
        self.frames = frames
        self._file = trajectory.TrajectoryWriter(self.path, config, append=append)

    def write(self, sim: Simulation) -> None:
        self._file.append(sim.state(), sim.degradation_scales(), sim.step + self.step_offset)
        self.frames += 1

    def flush(self) -> None:
        self._file.flush()

    def close(self) -> None:
        self._file.close()


class CheckpointWriter:
    """Writes a checkpoint of the simulation to `path` (atomically) each time `trigger`
    fires, after flushing the writers `flush_first`: a run killed at any moment leaves files
    that hold everything up to its last checkpoint."""

    def __init__(
        self,
        trigger: Trigger,
        path: str | os.PathLike[str],
        flush_first: Sequence[Writer] = (),
    ) -> None:
        self.trigger = trigger
        self.path = Path(path)
        self.flush_first = list(flush_first)

    def write(self, sim: Simulation) -> None:
        for writer in self.flush_first:
            flush(writer)
        sim.save_checkpoint(self.path)


__all__ = [
    "CheckpointWriter",
    "ObservablesWriter",
    "PopulationWarning",
    "SnapshotWriter",
    "Writer",
    "close",
    "flush",
]
