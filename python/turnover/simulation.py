"""One simulation: a Python handle on the Rust engine (`turnover._core.Engine`).

The engine owns the state and the physics; this class converts arguments and results, runs in
chunks so that Ctrl-C and a progress bar work, and writes checkpoints atomically.
"""

from __future__ import annotations

import operator
import os
from pathlib import Path
from typing import Any

import numpy as np

from turnover import _core
from turnover._atomic import atomic_write
from turnover._core import CheckpointError, ConfigError
from turnover._progress import RunProgress
from turnover.config import Config
from turnover.state import Forces, State

#: Steps per chunk of `run`, in time units: the engine releases the GIL for a chunk, and
#: Ctrl-C and the progress bar act between chunks.
CHUNK_TIME = 1.0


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

    def run(self, until: float | None = None, progress: bool = False) -> None:
        """Advance to time `until` (default: the config's ``run.final_time``).

        Runs in chunks of about one time unit; with `progress`, a progress bar (time reached,
        cells present, the time left estimated from node-steps) updates between chunks, or a
        plain line about once a minute where stderr is not a terminal. Does nothing if
        `until` is not later than the current time. Raises ConfigError (naming
        ``run.final_time``) for an `until` the clock cannot reach, as the config would, and
        SimulationError on a blow-up (NaN, or a node moving more than a node radius in one
        step); the message names the step and the cell.
        """
        engine = self._engine
        target = float(self.config.run["final_time"] if until is None else until)
        total = engine.steps_until(target)
        if total <= 0:
            return
        if until is not None:  # the engine's rules for a final time: finite, on the clock
            self.config.with_values({"run.final_time": target})
        chunk = max(1, round(CHUNK_TIME / engine.dt))
        node_steps = 0
        with RunProgress(engine.time, target, enabled=progress) as bar:
            done = 0
            while done < total:
                k = min(chunk, total - done)
                cells = engine.cell_count
                engine.advance(k)
                done += k
                node_steps += 2 * cells * k
                bar.update(engine.time, engine.cell_count, total - done, node_steps)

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

    def observe(self) -> dict[str, Any]:
        """What the paper measures, of the current state, as a dict of sums.

        The counts ``alive``, ``dead`` and ``interacting`` (alive plus dead with
        S >= effective_removal_threshold) are arrays of shape ``(n_clones,)``, one entry per
        clone. The other keys (backbone-force sums, virial tensors, and per-annulus sums in the
        disk) are listed in `turnover._core.Engine.observe`; docs/output.md defines the
        observables the run directory derives from them."""
        return self._engine.observe()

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
