"""What a study will cost before it runs: `turnover sweep STUDY --dry-run`.

The cost of a run is node-steps: the engine's work per step is proportional to the number of
nodes (O(N) neighbour search, docs/performance.md). `calibrate` measures, for one geometry, a
small system of the study's model grown from its random fill until it is crowded: the
engine's node-steps per second there (one thread) and the cells per unit length or area it
settles at. `estimate` scales that to every state point:

    nodes = 2 x (cells per unit measure) x (the point's length or area)
    steps = (run.equilibration_time + run.final_time) / dt
    core-hours per run = nodes x steps / (node-steps per second) / 3600

Assumptions, printed with the estimate: the node-steps per second of the small system hold
at every size (true to within the spread of docs/sweeps.md, Throughput: about 0.7 to 1.3);
the density of the crowded small system holds at every size and E (it varies by a few per
cent with E, paper Fig. 3); the whole run is at that density (the fill is sparser, so this
overestimates a little); one thread per run, no other load.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from typing import Any

from turnover.config import Config
from turnover.simulation import Simulation
from turnover.study import StatePoint, Study

#: Wall-clock seconds of the timed part of each calibration run.
CALIBRATION_SECONDS = 3.0
#: Longest simulated time spent growing the calibration system to a crowded state.
CALIBRATION_GROWTH = 300.0
#: The small systems of the calibration, by geometry.
SMALL_GEOMETRY: dict[str, dict[str, Any]] = {
    "periodic-1d": {"kind": "periodic-1d", "length": 60.0},
    "periodic-2d": {"kind": "periodic-2d", "size": [12.0, 12.0]},
    "disk": {"kind": "disk", "radius": 7.0},
}


@dataclasses.dataclass(frozen=True)
class Calibration:
    """One geometry's measurement: node-steps per second and cells per unit measure."""

    geometry: str
    node_steps_per_s: float
    cells_per_measure: float
    nodes: int
    seconds: float
    time: float

    def describe(self) -> str:
        unit = "length" if self.geometry == "periodic-1d" else "area"
        small = SMALL_GEOMETRY[self.geometry]
        size = {
            "periodic-1d": lambda g: f"length {g['length']:g}",
            "periodic-2d": lambda g: f"{g['size'][0]:g} x {g['size'][1]:g}",
            "disk": lambda g: f"radius {g['radius']:g}",
        }[self.geometry](small)
        return (
            f"{self.geometry} ({size}), grown to t = {self.time:g}: "
            f"{self.node_steps_per_s:.3g} node-steps/s at {self.nodes} nodes, "
            f"{self.cells_per_measure:.3g} cells per unit {unit} ({self.seconds:.1f} s timed)"
        )


@dataclasses.dataclass(frozen=True)
class PointCost:
    point: StatePoint
    nodes: float
    steps: int
    core_hours_per_run: float

    @property
    def core_hours(self) -> float:
        return self.core_hours_per_run * self.point.realisations


def calibrate(
    config: Config,
    *,
    seconds: float | None = None,
    clock: Callable[[], float] = time.perf_counter,
) -> Calibration:
    """Time a small system of `config`'s geometry kind and model (`SMALL_GEOMETRY`): grow it
    from its fill until crowded (at most `CALIBRATION_GROWTH` time units, or about `seconds`
    of wall time), then count node-steps over about `seconds` more, on one thread."""
    seconds = CALIBRATION_SECONDS if seconds is None else seconds
    kind = config.geometry["kind"]
    small = config.with_values(
        {
            "geometry": SMALL_GEOMETRY[kind],
            "threads": 1,
            "run.equilibration_time": 0.0,
            "run.final_time": 1e6,
            # a fill by region (e.g. a passive ring) is made for the full-size domain: the
            # small system has the plain fill, whose cells grow to the same crowding
            **({"init.regions": []} if "regions" in config.init else {}),
        }
    )
    sim = Simulation(small, seed=1)
    chunk = max(1, round(1.0 / sim.dt))
    began = clock()
    previous = sim.cell_count
    while sim.time < CALIBRATION_GROWTH and clock() - began < seconds:
        sim.advance(chunk)
        # crowded: the population stopped growing (within 2 % per time unit)
        if sim.time > 20.0 and sim.cell_count < 1.02 * previous:
            break
        previous = sim.cell_count
    node_steps, began = 0, clock()
    while True:
        cells = sim.cell_count
        sim.advance(chunk)
        node_steps += 2 * cells * chunk
        elapsed = clock() - began
        if elapsed >= seconds:
            break
    return Calibration(
        geometry=kind,
        node_steps_per_s=node_steps / elapsed,
        cells_per_measure=sim.cell_count / small.domain.measure,
        nodes=2 * sim.cell_count,
        seconds=elapsed,
        time=sim.time,
    )


def estimate(study: Study, calibrations: dict[str, Calibration]) -> list[PointCost]:
    """The cost of every state point from the calibration of its geometry kind."""
    costs = []
    for point in study.points:
        config = point.config
        c = calibrations[config.geometry["kind"]]
        nodes = 2.0 * c.cells_per_measure * config.domain.measure
        span = float(config.run["equilibration_time"]) + float(config.run["final_time"])
        steps = math.ceil(span / float(config.dt) - 1e-9)
        costs.append(PointCost(point, nodes, steps, nodes * steps / c.node_steps_per_s / 3600))
    return costs


ASSUMPTIONS = (
    "the node-steps/s of the small system hold at every size (the engine is O(N); measured "
    "rates vary by about 0.7 to 1.3 with size, docs/sweeps.md); the crowded small system's "
    "density holds at every size and E; the whole run at that density (the fill is sparser); "
    "one thread per run on an otherwise idle core"
)


def report(study: Study, calibrations: dict[str, Calibration], costs: list[PointCost]) -> str:
    """The text of `turnover sweep --dry-run`."""
    runs = sum(c.point.realisations for c in costs)
    lines = [
        f"{study.name} (scale {study.scale}, seed {study.seed}): {len(costs)} state points, "
        f"{runs} runs; nothing is run or written",
    ]
    lines += [f"measured: {c.describe()}" for c in calibrations.values()]
    width = max([len("state point")] + [len(c.point.label) for c in costs])
    lines.append(
        f"  {'state point':<{width}}  {'kind':<11}  {'runs':>5}  {'nodes':>7}  {'steps':>10}  "
        f"{'core-h/run':>10}  {'core-h':>9}"
    )
    for c in costs:
        lines.append(
            f"  {c.point.label:<{width}}  {c.point.kind:<11}  {c.point.realisations:>5}  "
            f"{c.nodes:>7.0f}  {c.steps:>10}  {c.core_hours_per_run:>10.3g}  {c.core_hours:>9.3g}"
        )
    total = sum(c.core_hours for c in costs)
    lines.append(f"total: {runs} runs, {total:.3g} core-hours ({_wall(total)} on one core)")
    lines.append(f"assumes: {ASSUMPTIONS}")
    return "\n".join(lines)


def _wall(core_hours: float) -> str:
    seconds = core_hours * 3600
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    if seconds < 2 * 86400:
        return f"{seconds / 3600:.1f} h"
    return f"{seconds / 86400:.0f} days"


def dry_run(study: Study, *, seconds: float | None = None) -> str:
    """Calibrate each geometry kind of `study` (with its first point's model) and return
    the report."""
    calibrations: dict[str, Calibration] = {}
    for point in study.points:
        kind = point.config.geometry["kind"]
        if kind not in calibrations:
            calibrations[kind] = calibrate(point.config, seconds=seconds)
    return report(study, calibrations, estimate(study, calibrations))
