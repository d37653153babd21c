"""One simulation: a Python handle on the Rust engine (`turnover._core.Engine`).

The engine owns the state and the physics; this class converts arguments and results, advances
in chunks so that Ctrl-C, a progress bar and a run's writers act between them, and writes
checkpoints atomically. It is the only module that touches the engine.
"""

from __future__ import annotations

import contextlib
import math
import operator
import os
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from turnover import _core
from turnover._atomic import atomic_write
from turnover._core import CheckpointError, ConfigError
from turnover._progress import RunProgress
from turnover.config import Config
from turnover.observation import Observation
from turnover.state import Forces, State

if TYPE_CHECKING:
    from turnover.writers import Writer

#: Length of a chunk of `Simulation.advance`, in time units: the engine releases the GIL for
#: a chunk, and Ctrl-C, the progress bar and callbacks act between chunks.
CHUNK_TIME = 1.0

#: `Simulation.run`'s `progress`: a bar (True), nothing (False), or a callable called after
#: every chunk with the time reached and the cells present.
Progress = bool | Callable[[float, int], None]


class Simulation:
    """A simulation of the model (docs/model.md), a pure function of (config, seed).

    ``Simulation(cfg, seed)`` holds the random fill at t = -equilibration_time (model
    reference, Initialisation); `run` advances it. `seed` defaults to ``cfg.run["seed"]``.
    """

    __slots__ = ("_engine",)

    def __init__(self, config: Config, seed: int | None = None) -> None:
        config = _as_config(config)
        self._engine = _core.Engine(config.to_dict(), _seed(config, seed))

    @classmethod
    def _wrap(cls, engine: _core.Engine) -> Simulation:
        sim = cls.__new__(cls)
        sim._engine = engine
        return sim

    @classmethod
    def from_state(cls, config: Config, state: State, seed: int | None = None) -> Simulation:
        """Start at ``state.time`` from the given cells (e.g. a configuration built by hand).

        Raises ConfigError when the arrays do not fit the config (e.g. a clone index out of
        range).
        """
        config = _as_config(config)
        if not isinstance(state, State):
            raise TypeError(f"state must be a turnover.State, not {type(state).__name__}")
        engine = _core.Engine.from_state(
            config.to_dict(), _seed(config, seed), state.time, state.cells()
        )
        return cls._wrap(engine)

    @classmethod
    def load_checkpoint(
        cls, path: str | os.PathLike[str], threads: int | None = None
    ) -> Simulation:
        """Restore a checkpoint written by `save_checkpoint`, with its config and seed.

        `threads` (0 = all cores) replaces the checkpoint's thread count; the trajectory does
        not depend on it.

        Raises CheckpointError (naming the file) for a missing, unreadable, truncated,
        corrupted or wrong-version file.
        """
        path = Path(path)
        try:
            data = path.read_bytes()
        except FileNotFoundError:
            raise CheckpointError(f"{path}: checkpoint file not found") from None
        except OSError as e:
            raise CheckpointError(f"{path}: cannot read checkpoint ({e.strerror})") from None
        try:
            engine = _core.Engine.from_checkpoint(data)
        except CheckpointError as e:
            raise CheckpointError(f"{path}: {e}") from None
        if threads is not None:
            engine.set_threads(threads)
        return cls._wrap(engine)

    def save_checkpoint(self, path: str | os.PathLike[str]) -> Path:
        """Write a checkpoint of everything the trajectory depends on, atomically.

        A reader sees the previous file or the complete new one, never a partial write.
        Resuming from it continues the trajectory bit for bit.
        """
        return atomic_write(path, self._engine.checkpoint())

    def run(
        self,
        until: float | None = None,
        progress: Progress = False,
        *,
        writers: Iterable[Writer] = (),
        before_chunk: Callable[[], None] | None = None,
    ) -> None:
        """Advance to time `until` (default: the config's ``run.final_time``).

        Runs in chunks of about `CHUNK_TIME`; with `progress`, a progress bar (time reached,
        cells present, the time left estimated from node-steps) updates between chunks, or a
        plain line about once a minute where stderr is not a terminal; a callable `progress`
        is called instead, after every chunk, with the time reached and the cells present.

        Each of `writers` (`turnover.writers.Writer`) writes, in the order given, after the
        step that reaches each time of its trigger (`turnover.triggers`), up to and including
        `until`; not at the current state. `before_chunk`, if given, is called before every
        chunk: it may raise (e.g. to stop on a signal) and leaves the simulation at a step
        reached, after the writes due there.

        Does nothing if `until` is not later than the current time. Raises ConfigError
        (naming ``run.final_time``) for an `until` the clock cannot reach, as the config
        would, and SimulationError on a blow-up (NaN, or a node moving more than a node radius
        in one step); the message names the step and the cell.
        """
        target = float(self.config.run["final_time"] if until is None else until)
        if self.steps_until(target) <= 0:
            return
        if until is not None:  # the engine's rules for a final time: finite, on the clock
            self.config.with_values({"run.final_time": target})
        writers = list(writers)
        with _progress(self, target, progress) as update:

            def after_chunk(node_steps: int, steps_left: int) -> None:
                update(node_steps)
                if steps_left > 0 and before_chunk is not None:
                    before_chunk()

            while (steps := self.steps_until(target)) > 0:
                due = [(writer, writer.trigger.next_time(self)) for writer in writers]
                for writer, t in due:
                    if math.isfinite(t):
                        ahead = self.steps_until(t)
                        if ahead == 0:
                            raise ValueError(
                                f"{writer.trigger!r}.next_time gave t = {t:g}, not after the "
                                f"current step (t = {self.time:g})"
                            )
                        steps = min(steps, ahead)
                if before_chunk is not None:
                    before_chunk()
                self.advance(steps, after_chunk)
                for writer, t in due:
                    if math.isfinite(t) and self.steps_until(t) == 0:
                        writer.write(self)

    def advance(self, steps: int, callback: Callable[[int, int], None] | None = None) -> None:
        """Take `steps` time steps, in chunks of about `CHUNK_TIME` (the engine releases the
        GIL for a chunk).

        After each chunk, ``callback(node_steps, steps_left)`` is called with the chunk's
        node-steps (2 x cells x steps, the measure of its cost) and the steps still to take;
        an exception in it stops the advance there. Raises SimulationError on a blow-up, as
        `run`.
        """
        steps = operator.index(steps)
        if steps < 0:
            raise ValueError(f"steps = {steps}: must be >= 0")
        engine = self._engine
        chunk = max(1, round(CHUNK_TIME / engine.dt))
        while steps > 0:
            k = min(chunk, steps)
            cells = engine.cell_count
            engine.advance(k)
            steps -= k
            if callback is not None:
                callback(2 * cells * k, steps)

    def steps_until(self, time: float) -> int:
        """Steps from now to reach time `time`: the first step whose time is within 1e-6 dt
        of `time` or past it; 0 once that step is reached."""
        return self._engine.steps_until(time)

    def state(self) -> State:
        """The cells present now (alive, and dead until removal), as numpy arrays."""
        return State(**self._engine.state())

    def degradation_scales(self) -> np.ndarray:
        """S_i of every cell now (model reference, Degradation; 1 while alive), in the order of
        `state`."""
        return self._engine.degradation_scales()

    def forces(self) -> Forces:
        """Forces of the current state, without stepping."""
        return Forces(**self._engine.forces())

    def observe(self) -> Observation:
        """What the paper measures, of the current state, as sums over cells
        (`turnover.Observation`: counts, backbone-force sums, virial tensors and, in the
        disk, sums per annulus); docs/output.md defines the observables that the run
        directory forms from them."""
        return Observation._from_engine(self._engine.observe())

    @property
    def time(self) -> float:
        """t, the simulation time (negative during equilibration)."""
        return self._engine.time

    @property
    def step(self) -> int:
        """Steps taken since the start (the fill)."""
        return self._engine.step

    @property
    def seed(self) -> int:
        """The seed of every random number of this simulation (`seed=` or ``run.seed``)."""
        return self._engine.seed

    @property
    def dt(self) -> float:
        """dt, the time step (``dt`` of the config)."""
        return self._engine.dt

    @property
    def cell_count(self) -> int:
        """Cells present now, alive and dead."""
        return self._engine.cell_count

    @property
    def config(self) -> Config:
        """The resolved config of this simulation."""
        return Config._from_resolved(self._engine.config())

    def __repr__(self) -> str:
        return (
            f"Simulation(t={self.time:g}, step={self.step}, cells={self.cell_count}, "
            f"seed={self.seed}, geometry={self._engine.config()['geometry']!r})"
        )


@contextlib.contextmanager
def _progress(
    sim: Simulation, target: float, progress: Progress
) -> Iterator[Callable[[int], None]]:
    """An update(node_steps) to call after each chunk of a run to `target`: a bar on a
    terminal, a plain line a minute otherwise (`turnover._progress`), with the time left
    estimated from node-steps; a callable `progress` instead."""
    if callable(progress):
        yield lambda node_steps: progress(sim.time, sim.cell_count)
        return
    done = 0
    enabled = bool(progress) and sim.steps_until(target) > 0
    with RunProgress(sim.time, target, enabled=enabled) as bar:

        def update(node_steps: int) -> None:
            nonlocal done
            done += node_steps
            bar.update(sim.time, sim.cell_count, sim.steps_until(target), done)

        yield update


def _as_config(config: Any) -> Config:
    if not isinstance(config, Config):
        raise TypeError(
            f"config must be a turnover.Config, not {type(config).__name__}"
            " (use Config(**fields) or Config.from_toml(path))"
        )
    return config


def _seed(config: Config, seed: int | None) -> int:
    if seed is None:
        return int(config.run["seed"])
    if isinstance(seed, bool):
        raise ConfigError(f"seed = {seed!r}: must be an integer in [0, 2**64)")
    try:
        value = operator.index(seed)
    except TypeError:
        raise ConfigError(f"seed = {seed!r}: must be an integer in [0, 2**64)") from None
    if not 0 <= value < 2**64:
        raise ConfigError(f"seed = {value}: must be an integer in [0, 2**64)")
    return value
