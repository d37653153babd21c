"""Time step study: homeostatic rho_h and P_h of the full model at several dt against 1e-3.

For each dt, one homeostasis run (a single clone) from the random fill, in a 2D periodic box or a
disk of the same area (or a ring as long as the box's area):
`--equilibrate` time units, then `--measure` time units observed every 5. Prints rho_h and P_h
with block-average standard errors (blocks of 10 samples), their relative difference to the
first dt with its combined error, the wall time and the node-steps per second. A run that blows
up (the engine's SimulationError) is reported as unstable. Usage:

    .venv/bin/python benchmarks/timestep.py [--dt 1e-3 2e-3 5e-3 1e-2 2e-2] [--size 16]
        [--geometry periodic-2d|disk|periodic-1d]
        [--equilibrate 300] [--measure 2000] [--degradation-factor 0]

Results are recorded in docs/performance.md together with the command that made them.
"""

from __future__ import annotations

import argparse
import math
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np
from _machine import cpu_name

import turnover
from turnover.analysis import block_average

EVERY = 5.0


def domain(kind: str, size: float) -> tuple[dict, float]:
    """The geometry with the area (1D: length) of a size x size box, and that measure."""
    if kind == "periodic-2d":
        return {"kind": kind, "size": [size, size]}, size * size
    if kind == "disk":
        return {"kind": kind, "radius": size / math.sqrt(math.pi)}, size * size
    return {"kind": kind, "length": size * size}, size * size


def homeostasis(
    dt: float, kind: str, size: float, e: float, equilibrate: float, span: float, seed: int
):
    geometry, area = domain(kind, size)
    cfg = turnover.Config(
        dt=dt,
        geometry=geometry,
        clones=[{"name": "A", "degradation_factor": e}],
        run={"equilibration_time": 0.0, "seed": seed},
    )
    sim = turnover.Simulation(cfg)
    rho, pressure, node_steps = [], [], 0
    start = time.perf_counter()
    t = 0.0
    while t < equilibrate + span - 1e-9:
        t += EVERY
        steps, nodes = sim.step, 2 * sim.cell_count
        sim.run(until=t)
        node_steps += nodes * (sim.step - steps)
        if t > equilibrate:
            o = sim.observe()
            alive = float(np.sum(o.alive))
            rho.append(alive / area)
            pressure.append(float(np.sum(o.backbone_force_alive)) / alive)
    wall = time.perf_counter() - start
    return block_average(np.array(rho), 10), block_average(np.array(pressure), 10), wall, node_steps


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--dt", nargs="+", type=float, default=[1e-3, 2e-3, 5e-3, 1e-2, 2e-2])
    p.add_argument(
        "--geometry", default="periodic-2d", choices=["periodic-2d", "disk", "periodic-1d"]
    )
    p.add_argument("--size", type=float, default=16.0, help="box side (the disk: same area)")
    p.add_argument("--equilibrate", type=float, default=300.0)
    p.add_argument("--measure", type=float, default=2000.0)
    p.add_argument("--degradation-factor", type=float, default=0.0)
    p.add_argument("--seed", type=int, default=1)
    a = p.parse_args()
    print(f"turnover {turnover.__version__} on {cpu_name()}, 1 thread")
    print(
        f"{a.geometry} of the area of a {a.size:g} x {a.size:g} box, "
        f"E = {a.degradation_factor:g}, {a.equilibrate:g} + {a.measure:g} time units, "
        f"samples every {EVERY:g}, errors from blocks of 10"
    )
    print(
        f"{'dt':>8} {'rho_h':>18} {'rel. diff':>16} {'P_h':>18} {'rel. diff':>16} "
        f"{'wall s':>8} {'node-steps/s':>13}"
    )
    reference = None
    for dt in a.dt:
        try:
            (rho, rho_err), (ph, ph_err), wall, node_steps = homeostasis(
                dt, a.geometry, a.size, a.degradation_factor, a.equilibrate, a.measure, a.seed
            )
        except turnover.SimulationError as e:
            print(f"{dt:>8g} unstable: {e}")
            continue
        if reference is None:
            reference = (rho, rho_err, ph, ph_err)

        def diff(value: float, err: float, ref: float, ref_err: float) -> str:
            if (value, err) == (ref, ref_err):
                return "reference"
            rel = value / ref - 1
            rel_err = abs(value / ref) * math.hypot(err / value, ref_err / ref)
            return f"{100 * rel:+.2f} ± {100 * rel_err:.2f} %"

        print(
            f"{dt:>8g} {rho:>9.5f} ± {rho_err:<6.4f} {diff(rho, rho_err, *reference[:2]):>16} "
            f"{ph:>9.4f} ± {ph_err:<6.4f} {diff(ph, ph_err, *reference[2:]):>16} "
            f"{wall:>8.1f} {node_steps / wall:>13.3g}",
            flush=True,
        )


if __name__ == "__main__":
    main()
