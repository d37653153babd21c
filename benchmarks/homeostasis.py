"""Throughput of the full model (growth, division, death, degradation) near homeostasis.

Prints node-steps per second and wall time for each geometry and thread count, after a warm-up
that grows the random fill to a crowded state. Usage:

    .venv/bin/python benchmarks/homeostasis.py [--geometry periodic-2d] [--threads 1 2]
        [--warmup 150] [--measure 10] [--dead-contact-rule product]

Results are recorded in docs/performance.md together with the command that made them.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # idle BLAS threads would steal a core

from _machine import cpu_name

import turnover

GEOMETRIES = {
    "periodic-1d": {"kind": "periodic-1d", "length": 1000.0},
    "periodic-2d": {"kind": "periodic-2d", "size": [50.0, 50.0]},
    "disk": {"kind": "disk", "radius": 25.0},
}


def measure(geometry: str, threads: int, warmup: float, span: float, rule: str) -> dict[str, float]:
    cfg = turnover.Config(
        geometry=GEOMETRIES[geometry],
        clones=[{"name": "A", "degradation_factor": 0.0}],
        threads=threads,
        dt=1e-3,  # the paper's studies' step, as the recorded results (the default is 2e-3)
        model={"dead_contact_rule": rule},
        init={"density": 0.3},
        run={"equilibration_time": 0.0, "seed": 1},
    )
    sim = turnover.Simulation(cfg)
    sim.run(until=warmup)
    cells = sim.cell_count
    steps = sim.steps_until(warmup + span)
    start = time.perf_counter()
    sim.run(until=warmup + span)
    wall = time.perf_counter() - start
    nodes = 0.5 * (cells + sim.cell_count) * 2
    return {"nodes": nodes, "steps": steps, "wall": wall, "rate": nodes * steps / wall}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--geometry", nargs="+", default=list(GEOMETRIES), choices=list(GEOMETRIES))
    p.add_argument("--threads", nargs="+", type=int, default=[1, 2])
    p.add_argument("--warmup", type=float, default=150.0, help="time units grown before timing")
    p.add_argument("--measure", type=float, default=10.0, help="time units timed")
    p.add_argument("--dead-contact-rule", default="product", choices=["product", "min"])
    a = p.parse_args()
    print(
        f"turnover {turnover.__version__} on {cpu_name()}, {os.cpu_count()} cores, "
        f"dead_contact_rule = {a.dead_contact_rule!r}"
    )
    print(
        f"{'geometry':<12} {'threads':>7} {'nodes':>7} {'steps':>7} {'wall s':>8} "
        f"{'node-steps/s':>13} {'s per 1000 t':>13}"
    )
    for g in a.geometry:
        for t in a.threads:
            r = measure(g, t, a.warmup, a.measure, a.dead_contact_rule)
            per_1000 = r["wall"] / a.measure * 1000.0
            print(
                f"{g:<12} {t:>7} {r['nodes']:>7.0f} {r['steps']:>7} {r['wall']:>8.2f} "
                f"{r['rate']:>13.3e} {per_1000:>13.0f}"
            )


if __name__ == "__main__":
    main()
