"""A/B throughput of the full model (growth, division, death, degradation): an earlier commit
against the current working tree's build, from the same crowded start state.

The earlier commit (``--baseline``, default a6f57a0) is checked out with ``git worktree add
--detach`` and built with ``maturin develop --release`` into its own virtual environment under
~/.cache/turnover-bench/ab-<commit>/ (reused while it imports). For each geometry at the paper's
size, the baseline build grows one start state (a random fill at density 0.3, one clone with
degradation_factor 0, dt = 1e-3, seed 1) for ``--warmup`` time units and saves its arrays as
.npz in that cache folder; both builds then start from that file. Each timed run is its own
subprocess, run by the respective venv's python, baseline and current interleaved ``--repeat``
times; each advances ``--measure`` time units. Usage:

    .venv/bin/python benchmarks/ab_full_model.py [--baseline a6f57a0]
        [--geometry periodic-2d disk periodic-1d] [--warmup 150] [--measure 5] [--repeat 3]
        [--threads 1] [--current-python .venv/bin/python] [--build-jobs N]

A quick check (the first call builds the baseline, about 3 minutes on 2 cores):

    .venv/bin/python benchmarks/ab_full_model.py --geometry periodic-2d --warmup 20 \\
        --measure 1 --repeat 1

Prints each run, then per geometry the median node-steps/s of each build and the ratios
current / baseline, and a markdown table for docs/performance.md. Only public API that both
commits have is used: Config, Simulation(cfg), Simulation.from_state, Simulation.state(),
State, sim.run(until=...), sim.step, sim.cell_count.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parent.parent
CACHE = Path.home() / ".cache" / "turnover-bench"
CURRENT_PYTHON = REPO / ".venv" / "bin" / "python"
DT = 1e-3  # the paper's studies' step, as the recorded results (the default is 2e-3)
SEED = 1

GEOMETRIES: dict[str, dict[str, Any]] = {
    "periodic-2d": {"kind": "periodic-2d", "size": [50.0, 50.0]},
    "disk": {"kind": "disk", "radius": 25.0},
    "periodic-1d": {"kind": "periodic-1d", "length": 1000.0},
}

#: Keys of the .npz start state besides the cell arrays of `State.cells()`.
META_KEYS = ("time", "geometry", "warmup", "commit")


class BenchError(RuntimeError):
    """A failure with a message for the user (the build, a worker, git)."""


# --- the workers: run by either build's python, import turnover ------------------------------


def _config(geometry: str, threads: int) -> Any:
    import turnover

    return turnover.Config(
        geometry=GEOMETRIES[geometry],
        clones=[{"name": "A", "degradation_factor": 0.0}],
        threads=threads,
        dt=DT,
        init={"density": 0.3},
        run={"equilibration_time": 0.0, "seed": SEED},
    )


def worker_info() -> dict[str, Any]:
    """Which turnover this python imports."""
    import turnover
    from turnover import _core

    return {
        "version": turnover.__version__,
        "file": str(Path(turnover.__file__).resolve().parent),
        "build_commit": getattr(_core, "build_commit", "unknown"),
    }


def worker_grow(geometry: str, warmup: float, out: Path, commit: str) -> dict[str, Any]:
    """Grow the random fill for `warmup` time units; save the state's arrays to `out`."""
    import numpy as np

    import turnover

    sim = turnover.Simulation(_config(geometry, threads=1))
    start = time.perf_counter()
    sim.run(until=warmup)
    wall = time.perf_counter() - start
    state = sim.state()
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".tmp.npz")
    np.savez(
        tmp,
        time=np.float64(state.time),
        geometry=np.str_(geometry),
        warmup=np.float64(warmup),
        commit=np.str_(commit),
        **state.cells(),
    )
    tmp.replace(out)
    return {"cells": len(state), "time": state.time, "wall": wall}


def worker_measure(state_file: Path, span: float, threads: int) -> dict[str, Any]:
    """Time `span` time units from the saved state; nodes are the mean of start and end."""
    import numpy as np

    import turnover

    with np.load(state_file, allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files}
    geometry = str(arrays["geometry"])
    state = turnover.State(
        time=float(arrays["time"]), **{k: v for k, v in arrays.items() if k not in META_KEYS}
    )
    sim = turnover.Simulation.from_state(_config(geometry, threads), state)
    cells, step = sim.cell_count, sim.step
    start = time.perf_counter()
    sim.run(until=state.time + span)
    wall = time.perf_counter() - start
    steps = sim.step - step
    nodes = 0.5 * (cells + sim.cell_count) * 2  # two nodes per cell
    return {
        "nodes": nodes,
        "cells_start": cells,
        "cells_end": sim.cell_count,
        "steps": steps,
        "wall": wall,
        "rate": nodes * steps / wall,
    }


def worker_main(a: argparse.Namespace) -> None:
    if a.worker == "info":
        result = worker_info()
    elif a.worker == "grow":
        result = worker_grow(a.geometry[0], a.warmup, Path(a.state), a.baseline)
    else:
        result = worker_measure(Path(a.state), a.measure, a.threads)
    print(json.dumps(result))


# --- the driver: plain Python, no turnover import -------------------------------------------


def log(message: str) -> None:
    print(f"[{time.strftime('%H:%M:%S')}] {message}", flush=True)


def git(*args: str, cwd: Path = REPO) -> str:
    """Output of a git command in `cwd` (never rewrites the index)."""
    out = subprocess.run(
        ["git", "--no-optional-locks", "-C", str(cwd), *args],
        capture_output=True,
        text=True,
    )
    if out.returncode != 0:
        raise BenchError(f"git {' '.join(args)} failed: {out.stderr.strip()}")
    return out.stdout.strip()


def current_commit() -> str:
    """`git rev-parse --short HEAD`, with +dirty when tracked files differ from it."""
    head = git("rev-parse", "--short", "HEAD")
    dirty = git("status", "--porcelain", "--untracked-files=no")
    return f"{head}+dirty" if dirty else head


def build_label(build_commit: str) -> str:
    """A build's commit as `current_commit` writes one (e.g. a6f57a0+dirty)."""
    if build_commit == "unknown":
        return "unknown"
    dirty = "+dirty" if build_commit.endswith("-dirty") else ""
    commit = build_commit.removesuffix("-dirty")
    try:
        return git("rev-parse", "--short", commit) + dirty
    except BenchError:  # a commit this repository does not have
        return commit[:7] + dirty


def worker_env() -> dict[str, str]:
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)
    env.pop("VIRTUAL_ENV", None)
    env["OPENBLAS_NUM_THREADS"] = "1"  # idle BLAS threads would steal a core
    return env


def run_worker(python: Path, *args: str) -> dict[str, Any]:
    """Run this file as a worker with `python`; its last stdout line is a JSON result."""
    cmd = [str(python), str(Path(__file__).resolve()), *args]
    out = subprocess.run(cmd, capture_output=True, text=True, env=worker_env(), cwd=CACHE)
    if out.returncode != 0:
        raise BenchError(
            f"worker failed (exit {out.returncode}): {' '.join(cmd)}\n{out.stdout}{out.stderr}"
        )
    return json.loads(out.stdout.strip().splitlines()[-1])


def importable(python: Path) -> dict[str, Any] | None:
    """turnover's version and location under `python`, or None if it does not import."""
    if not python.exists():
        return None
    try:
        return run_worker(python, "--worker", "info")
    except (BenchError, json.JSONDecodeError, IndexError):
        return None


def build_baseline(commit: str, python: Path, jobs: int) -> tuple[Path, Path]:
    """The baseline's cache folder and venv python: checkout and build unless importable."""
    full = git("rev-parse", "--verify", f"{commit}^{{commit}}")
    root = CACHE / f"ab-{full[:7]}"
    src, venv = root / "src", root / "venv"
    venv_python = venv / "bin" / "python"
    info = importable(venv_python)
    if info is not None and info["file"].startswith(str(src.resolve())):
        log(f"baseline {full[:7]}: reusing the build in {venv} ({info['build_commit'][:12]})")
        return root, venv_python

    root.mkdir(parents=True, exist_ok=True)
    build_log = root / "build.log"
    if not (src.exists() and _checkout_head(src) == full):
        if src.exists():
            log(f"baseline: removing the stale checkout {src}")
            shutil.rmtree(src)
        git("worktree", "prune")
        log(f"baseline: git worktree add --detach {src} {full[:7]}")
        git("worktree", "add", "--detach", str(src), full)
    if not venv_python.exists():
        log(f"baseline: creating {venv} with {python}")
        _step([str(python), "-m", "venv", str(venv)], src, build_log, os.environ)
    log('baseline: pip install "maturin>=1.5,<2"')
    _step(
        [str(venv_python), "-m", "pip", "install", "--quiet", "maturin>=1.5,<2"],
        src,
        build_log,
        os.environ,
    )
    log(
        f"baseline: maturin develop --release in {src} ({jobs} cargo job(s); "
        f"about 3 minutes on 2 cores; log: {build_log})"
    )
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)
    env.update(
        VIRTUAL_ENV=str(venv),
        PATH=f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '')}",
        CARGO_BUILD_JOBS=str(jobs),
    )
    env.pop("CARGO_TARGET_DIR", None)  # the checkout's own target/, kept with the cache
    start = time.perf_counter()
    _step([str(venv / "bin" / "maturin"), "develop", "--release"], src, build_log, env, nice=True)
    log(f"baseline: built in {time.perf_counter() - start:.0f} s")
    info = importable(venv_python)
    if info is None:
        raise BenchError(f"the baseline build in {venv} does not import turnover ({build_log})")
    return root, venv_python


def _checkout_head(src: Path) -> str | None:
    try:
        return git("rev-parse", "HEAD", cwd=src)
    except BenchError:
        return None


def _step(cmd: list[str], cwd: Path, build_log: Path, env: Any, nice: bool = False) -> None:
    """Run one build step, its output appended to `build_log`; on failure show the log."""
    with build_log.open("a") as f:
        f.write(f"\n$ {' '.join(cmd)}\n")
        f.flush()
        rc = subprocess.run(
            cmd,
            cwd=cwd,
            env=env,
            stdout=f,
            stderr=subprocess.STDOUT,
            preexec_fn=(lambda: os.nice(10)) if nice else None,  # leave the cores to others
        ).returncode
    if rc != 0:
        sys.stderr.write(build_log.read_text())
        raise BenchError(
            f"baseline build failed: {' '.join(cmd)} exited {rc} (log above, in {build_log})"
        )


def start_state(root: Path, python: Path, geometry: str, warmup: float, commit: str) -> Path:
    """The cached start state of `geometry`, grown by the baseline build if missing."""
    path = root / f"state-{geometry}-warmup{warmup:g}.npz"
    if path.exists():
        log(f"{geometry}: reusing the start state {path}")
        return path
    log(f"{geometry}: growing the start state with the baseline build to t = {warmup:g}")
    r = run_worker(
        python,
        "--worker",
        "grow",
        "--geometry",
        geometry,
        "--warmup",
        repr(warmup),
        "--state",
        str(path),
        "--baseline",
        commit,
    )
    log(f"{geometry}: {r['cells']} cells at t = {r['time']:g} ({r['wall']:.0f} s), {path}")
    return path


def fmt_rate(x: float) -> str:
    return f"{x:.3e}"


def main() -> None:
    p = argparse.ArgumentParser(
        description=__doc__.splitlines()[0], formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("--baseline", default="a6f57a0", metavar="COMMIT", help="earlier commit")
    p.add_argument("--geometry", nargs="+", default=list(GEOMETRIES), choices=list(GEOMETRIES))
    p.add_argument("--warmup", type=float, default=150.0, help="time units grown before timing")
    p.add_argument("--measure", type=float, default=5.0, help="time units timed per run")
    p.add_argument("--repeat", type=int, default=3, help="interleaved runs of each build")
    p.add_argument("--threads", type=int, default=1, help="engine threads of the timed runs")
    p.add_argument(
        "--current-python",
        type=Path,
        default=CURRENT_PYTHON,
        metavar="PATH",
        help="python of the current build (default: the repository's .venv)",
    )
    p.add_argument(
        "--build-jobs",
        type=int,
        default=max(1, (os.cpu_count() or 2) // 2),
        metavar="N",
        help="cargo jobs for the baseline build (default: half the cores)",
    )
    p.add_argument("--worker", choices=["info", "grow", "measure"], help=argparse.SUPPRESS)
    p.add_argument("--state", help=argparse.SUPPRESS)
    a = p.parse_args()
    if a.worker:
        worker_main(a)
        return
    if a.repeat < 1 or a.measure <= 0 or a.warmup < 0 or a.threads < 0:
        p.error("--repeat must be >= 1, --measure > 0, --warmup >= 0, --threads >= 0")
    try:
        run_ab(a)
    except BenchError as e:
        print(f"ab_full_model: {e}", file=sys.stderr)
        sys.exit(1)


def run_ab(a: argparse.Namespace) -> None:
    from _machine import cpu_name

    CACHE.mkdir(parents=True, exist_ok=True)
    baseline_full = git("rev-parse", "--verify", f"{a.baseline}^{{commit}}")
    baseline = baseline_full[:7]
    tree = current_commit()
    current_python = a.current_python.absolute()
    root, baseline_python = build_baseline(a.baseline, Path(sys.executable), a.build_jobs)
    baseline_info = importable(baseline_python)
    if baseline_info is None:
        raise BenchError(f"`import turnover` fails with the baseline's {baseline_python}")
    current_info = importable(current_python)
    if current_info is None:
        raise BenchError(
            f"`import turnover` fails with {current_python} (a build in progress?); "
            "rebuild it (bash scripts/setup.sh) or pass --current-python PATH"
        )
    # the working tree's commit names the default build; another --current-python its own
    built = build_label(current_info["build_commit"])
    current = tree if current_python == CURRENT_PYTHON.absolute() else built
    builds = {
        "baseline": (baseline_python, baseline_info),
        "current": (current_python, current_info),
    }

    print()
    print(f"CPU: {cpu_name()}, {os.cpu_count()} cores")
    print(f"baseline: {baseline} ({baseline_python}; turnover {baseline_info['version']})")
    print(f"current:  {current} ({current_python}; turnover {current_info['version']})")
    for name, (_, info) in builds.items():
        print(f"  {name} imports {info['file']}, built from {info['build_commit']}")
    if current == tree and built != tree:
        print(
            f"  note: the working tree is {tree}, its .venv extension was built from {built}: "
            "rebuild it (bash scripts/setup.sh) to measure the tree"
        )
    print(
        f"dt = {DT:g}, threads = {a.threads}, warmup = {a.warmup:g}, "
        f"measure = {a.measure:g} time units, repeat = {a.repeat}"
    )

    summary = []
    for geometry in a.geometry:
        state = start_state(root, baseline_python, geometry, a.warmup, baseline)
        print()
        print(f"== {geometry} ({GEOMETRIES[geometry]}) ==")
        print(
            f"{'rep':>3} {'build':<9} {'nodes':>7} {'steps':>6} {'wall s':>8} {'node-steps/s':>13}"
        )
        runs: dict[str, list[dict[str, Any]]] = {"baseline": [], "current": []}
        for rep in range(1, a.repeat + 1):
            for name, (python, _) in builds.items():
                r = run_worker(
                    python,
                    "--worker",
                    "measure",
                    "--state",
                    str(state),
                    "--measure",
                    repr(a.measure),
                    "--threads",
                    str(a.threads),
                )
                runs[name].append(r)
                print(
                    f"{rep:>3} {name:<9} {r['nodes']:>7.0f} {r['steps']:>6} {r['wall']:>8.2f} "
                    f"{fmt_rate(r['rate']):>13}",
                    flush=True,
                )
        ratios = [
            c["rate"] / b["rate"] for b, c in zip(runs["baseline"], runs["current"], strict=True)
        ]
        med = {name: statistics.median(r["rate"] for r in rs) for name, rs in runs.items()}
        nodes = statistics.median(r["nodes"] for rs in runs.values() for r in rs)
        print(f"median node-steps/s: baseline {fmt_rate(med['baseline'])}, ", end="")
        print(f"current {fmt_rate(med['current'])}")
        print(
            "current / baseline per repetition: "
            + ", ".join(f"{x:.3f}" for x in ratios)
            + f"; median {statistics.median(ratios):.3f}"
        )
        summary.append((geometry, nodes, med, ratios))

    print()
    print(
        f"Markdown (docs/performance.md); {cpu_name()}, threads = {a.threads}, dt = {DT:g}, "
        f"start state grown to t = {a.warmup:g} by {baseline}, {a.measure:g} time units "
        f"timed, {a.repeat} interleaved repetition(s):"
    )
    print()
    print(
        f"| geometry | nodes | {baseline} node-steps/s | {current} node-steps/s "
        "| current / baseline (median) | per repetition |"
    )
    print("| --- | ---: | ---: | ---: | ---: | --- |")
    for geometry, nodes, med, ratios in summary:
        print(
            f"| {geometry} | {nodes:.0f} | {fmt_rate(med['baseline'])} "
            f"| {fmt_rate(med['current'])} | {statistics.median(ratios):.3f} "
            f"| {', '.join(f'{x:.3f}' for x in ratios)} |"
        )
    print()
    command = " ".join(["benchmarks/ab_full_model.py", *sys.argv[1:]])
    print(f"Command: `.venv/bin/python {command}`")


if __name__ == "__main__":
    main()
