"""What observing and writing cost: file sizes of a paper-length run, and the time of one
observation relative to one time unit of stepping.

Grows the random fill of each geometry to a crowded state (as benchmarks/homeostasis.py), then

* times `observe()` (the engine's reduction, forces included), a snapshot (state, S and one
  GSD frame), the work of the last checkpoint of a run (the Dataset of all observations, the
  observables.nc rewrite, the engine checkpoint) and one time unit of stepping;
* writes observables.nc with as many observations as a run from t = -T_eq to t_f holds at
  ``observe.every`` (the values repeated: the file is uncompressed, so its size does not
  depend on them) and GSD frames of the crowded state, and extrapolates the trajectory to
  the run's length at ``observe.snapshot_every``.

Usage:

    .venv/bin/python benchmarks/output_cost.py [--geometry periodic-2d disk] [--warmup 150]
        [--every 5] [--snapshot-every 50] [--final-time 5000] [--equilibration-time 1000]
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import turnover
from turnover.io import observables, trajectory

GEOMETRIES = {
    "periodic-2d": {"kind": "periodic-2d", "size": [50.0, 50.0]},
    "disk": {"kind": "disk", "radius": 25.0},
}


def crowded(geometry: str, warmup: float) -> turnover.Simulation:
    cfg = turnover.Config(
        dt=1e-3,  # the paper's studies' step, as the recorded results
        geometry=GEOMETRIES[geometry],
        clones=[
            {"name": "H", "degradation_factor": 20.0},
            {"name": "L", "degradation_factor": 0.0},
        ],
        init={"density": 0.3},
        run={"equilibration_time": 0.0, "seed": 1},
    )
    sim = turnover.Simulation(cfg)
    sim.run(until=warmup)
    return sim


def mean_time(repeats: int, fn) -> float:
    start = time.perf_counter()
    for _ in range(repeats):
        fn()
    return (time.perf_counter() - start) / repeats


def report(geometry: str, a: argparse.Namespace) -> None:
    span = a.final_time + a.equilibration_time
    n_obs = int(span // a.every) + 1
    n_frames = int(span // a.snapshot_every) + 1
    sim = crowded(geometry, a.warmup)
    cfg = sim.config
    cells = sim.cell_count
    t0 = sim.time
    step_unit = mean_time(1, lambda: sim.run(until=t0 + 1.0))
    observe = mean_time(20, sim.observe)
    row = sim.observe()
    with tempfile.TemporaryDirectory() as tmp:
        gsd_path = Path(tmp) / "t.gsd"
        with trajectory.TrajectoryWriter(gsd_path, cfg, append=False) as writer:
            snap = mean_time(
                5, lambda: writer.append(sim.state(), sim.degradation_scales(), sim.step)
            )
        per_frame = gsd_path.stat().st_size / 5
        many = [dataclasses.replace(row, time=float(k), step=k) for k in range(n_obs)]
        build = mean_time(1, lambda: observables.observations_to_dataset(many, cfg, seed=1))
        ds = observables.observations_to_dataset(many, cfg, seed=1)
        nc_path = Path(tmp) / "observables.nc"
        rewrite = mean_time(1, lambda: observables.write_observables(ds, nc_path))
        nc_size = nc_path.stat().st_size
        save = mean_time(3, lambda: sim.save_checkpoint(Path(tmp) / "c.ckpt"))
    print(f"\n{geometry}: {cells} cells after {a.warmup:g} time units")
    print(f"  one time unit of stepping      {step_unit * 1e3:9.1f} ms")
    print(
        f"  observe() (engine)             {observe * 1e3:9.2f} ms"
        f" = {observe / step_unit:.2%} of one time unit"
    )
    print(f"  snapshot (state, S, GSD frame) {snap * 1e3:9.2f} ms")
    print(
        f"  checkpoint at the end: Dataset of {n_obs} observations built in "
        f"{build * 1e3:.0f} ms, observables.nc written in {rewrite * 1e3:.0f} ms, "
        f"engine checkpoint in {save * 1e3:.1f} ms"
    )
    print(f"  observables.nc, {n_obs} observations (every {a.every:g}): {nc_size / 1e6:.2f} MB")
    print(
        f"  trajectory.gsd: {per_frame / 1e3:.0f} kB per frame, {n_frames} frames "
        f"(every {a.snapshot_every:g}): {per_frame * n_frames / 1e6:.0f} MB"
    )


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--geometry", nargs="+", default=list(GEOMETRIES), choices=list(GEOMETRIES))
    p.add_argument("--warmup", type=float, default=150.0)
    p.add_argument("--every", type=float, default=5.0)
    p.add_argument("--snapshot-every", type=float, default=50.0)
    p.add_argument("--final-time", type=float, default=5000.0)
    p.add_argument("--equilibration-time", type=float, default=1000.0)
    a = p.parse_args()
    print(f"turnover {turnover.__version__}, {os.cpu_count()} cores, 1 thread")
    for geometry in a.geometry:
        report(geometry, a)


if __name__ == "__main__":
    main()
