"""When a writer writes (`turnover.writers`): triggers on the simulation's time grid.

A trigger names the next time at which it fires; `Simulation.run` advances to the earliest
such time of its writers (or its end) and calls the writers whose time it reached. Times are
met at the step that reaches them (`Simulation.steps_until`), so a trigger fires once per
time, whatever dt. As HOOMD-blue's ``hoomd.trigger.Periodic``, but on time rather than steps::

    turnover.triggers.Periodic(5.0)          # t = ..., -5, 0, 5, 10, ...
    turnover.triggers.Periodic(5.0, 1.0)     # t = ..., -4, 1, 6, 11, ...
"""

from __future__ import annotations

import abc
import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from turnover.simulation import Simulation


class Trigger(abc.ABC):
    """The times at which a writer writes. Subclass it and define `next_time`."""

    @abc.abstractmethod
    def next_time(self, sim: Simulation) -> float:
        """The first time at which the trigger fires that lies after the current step of
        `sim` (``sim.steps_until(t) >= 1``); ``math.inf`` if it never fires again."""


class Periodic(Trigger):
    """Fires on the grid t = phase + k period, k any integer (negative times included).

    `period` (time units) must be positive and finite. A run's observations, snapshots and
    checkpoints are taken on ``Periodic(observe.every)``, ``Periodic(observe.snapshot_every)``
    and ``Periodic(observe.checkpoint_every)`` (docs/output.md).
    """

    def __init__(self, period: float, phase: float = 0.0) -> None:
        period, phase = float(period), float(phase)
        if not (math.isfinite(period) and period > 0):
            raise ValueError(f"Periodic: period = {period!r}; must be positive and finite")
        if not math.isfinite(phase):
            raise ValueError(f"Periodic: phase = {phase!r}; must be finite")
        self.period = period
        """The time between two firings, in time units."""
        self.phase = phase
        """A time at which it fires, in time units."""

    def next_time(self, sim: Simulation) -> float:
        k = math.floor((sim.time - self.phase) / self.period) - 1
        while sim.steps_until(self.phase + k * self.period) == 0:
            k += 1
        return self.phase + k * self.period

    def __repr__(self) -> str:
        return f"Periodic(period={self.period:g}, phase={self.phase:g})"


__all__ = ["Periodic", "Trigger"]
