"""Throughput of a sweep: realisations per hour, run one after the other and on a local cluster.

Runs a study (default: the quick 2D preset of python/turnover/data/studies/periodic-2d.toml)
once with ``scheduler="synchronous"`` (one run at a time, in this process) and once on a
LocalCluster of each given worker count, and prints for each: wall time, realisations per hour,
node-steps per second of the whole sweep (from the cells present at each observation), the mean
wall time of a run, the peak memory of a worker process and the disk of a run directory.
``--probe`` runs a paper-size probe instead: two realisations of the 50 x 50 box grown from
density 0.3 for 150 time units and then run for 10 more, the node-steps/s and memory of a
full-size run. ``--memory`` measures the memory of one paper-size 2D run in one process: after
the imports of a worker, with the engine at homeostasis, and with the 1201 observations of a
full run turned into a Dataset and written.

    .venv/bin/python benchmarks/sweep_throughput.py [--study FILE] [--scale quick]
        [--workers 2] [--probe] [--memory]

Results are recorded in docs/sweeps.md together with the command that made them.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

from turnover.io.observables import read_observables
from turnover.io.study_dir import read_index
from turnover.study import Study
from turnover.sweep import sweep

ROOT = Path(__file__).resolve().parent.parent
PROBE = """\
dt = 0.001
[study]
name = "probe-50x50"
seed = 1
pairs = [[20, 0]]
realisations = 2
[geometry]
kind = "periodic-2d"
size = [50.0, 50.0]
[init]
density = 0.3
[run]
equilibration_time = 150.0
final_time = 10.0
"""


def node_steps(run_dir: Path) -> float:
    """2 x cells present x steps, integrated between observations (trapezoid rule)."""
    ds = read_observables(run_dir / "observables.nc")
    nodes = 2.0 * ds.count_total.sum("clone").values
    steps = np.diff(ds.step.values)
    return float(np.sum(0.5 * (nodes[1:] + nodes[:-1]) * steps))


def measure(study: Study, scheduler: str | None, workers: int | None) -> dict[str, float]:
    with tempfile.TemporaryDirectory(prefix="sweep-throughput-") as tmp:
        out = Path(tmp) / "study"
        began = time.perf_counter()
        result = sweep(study, out, scheduler=scheduler, workers=workers, progress=False)
        wall = time.perf_counter() - began
        assert not result.failed, result.failed
        runs = list(read_index(out)["runs"].values())
        work = sum(node_steps(out / r["dir"]) for r in runs)
        sizes = [sum(f.stat().st_size for f in (out / r["dir"]).iterdir()) for r in runs]
        return {
            "runs": len(runs),
            "wall_s": wall,
            "runs_per_hour": len(runs) / wall * 3600,
            "node_steps_per_s": work / wall,
            "run_wall_s": float(np.mean([r["wall_s"] for r in runs])),
            "worker_rss_mb": max(r["max_rss_mb"] for r in runs),
            "run_dir_kb": float(np.mean(sizes)) / 1000,
        }


def resident_mb(key: str = "VmRSS") -> float:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(key):
                return int(line.split()[1]) / 1024
    raise RuntimeError(f"no {key} in /proc/self/status")


def memory() -> None:
    import distributed  # noqa: F401  (what a worker process has loaded)

    import turnover
    from turnover.io import observables

    base = resident_mb()
    cfg = turnover.Config(
        dt=1e-3,  # the paper's studies' step, as the recorded results
        geometry={"kind": "periodic-2d", "size": [50.0, 50.0]},
        clones=[
            {"name": "H", "degradation_factor": 20.0},
            {"name": "L", "degradation_factor": 0.0},
        ],
        init={"density": 0.3},
        run={"equilibration_time": 150.0, "final_time": 0.0},
    )
    sim = turnover.Simulation(cfg, seed=1)
    sim.run(until=0.0)
    engine = resident_mb()
    observations = [sim.observe() for _ in range(1201)]
    with tempfile.TemporaryDirectory() as tmp:
        ds = observables.observations_to_dataset(observations, cfg, seed=1)
        observables.write_observables(ds, Path(tmp) / "observables.nc")
        sim.save_checkpoint(Path(tmp) / "checkpoint.ckpt")
        sizes = {p.name: p.stat().st_size / 1000 for p in Path(tmp).iterdir()}
    print(
        f"{sim.cell_count} cells: {base:.0f} MB after the imports, {engine:.0f} MB with the "
        f"engine (+{engine - base:.1f} MB), {resident_mb():.0f} MB with 1201 observations "
        f"written (peak {resident_mb('VmHWM'):.0f} MB); observables.nc "
        f"{sizes['observables.nc']:.0f} kB, checkpoint.ckpt {sizes['checkpoint.ckpt']:.0f} kB"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    studies = ROOT / "python" / "turnover" / "data" / "studies"
    parser.add_argument("--study", default=str(studies / "periodic-2d.toml"))
    parser.add_argument("--scale", default="quick")
    parser.add_argument("--workers", type=int, nargs="+", default=[2])
    parser.add_argument("--probe", action="store_true", help="the 50 x 50 probe instead")
    parser.add_argument("--memory", action="store_true", help="the memory of one 2D run")
    args = parser.parse_args()
    if args.memory:
        memory()
        return
    if args.probe:
        study = Study.from_toml_text(PROBE, source="probe")
    else:
        study = Study.from_toml(args.study, scale=args.scale)
    print(f"{study!r}, {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f}")
    modes = [("synchronous", None)] + [(None, n) for n in args.workers]
    for scheduler, workers in modes:
        m = measure(study, scheduler, workers)
        name = "sequential" if scheduler else f"LocalCluster, {workers} workers"
        print(
            f"{name:<28} {m['runs']} runs in {m['wall_s']:.1f} s: {m['runs_per_hour']:.0f} "
            f"runs/h, {m['node_steps_per_s']:.3g} node-steps/s, {m['run_wall_s']:.1f} s per "
            f"run, worker peak {m['worker_rss_mb']:.0f} MB, run directory {m['run_dir_kb']:.0f} kB"
        )


if __name__ == "__main__":
    main()
