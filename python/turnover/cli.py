"""The `turnover` command line.

    turnover --version
    turnover run CONFIG.toml --out DIR [--seed N] [--resume] [--overwrite] [--final-time T]
                 [--quiet]
    turnover info DIR
    turnover sweep STUDY.toml --out DIR [--scheduler ADDRESS] [--workers N] [--scale S]
                   [--resume] [--quiet]
    turnover demo --out DIR [--quick] [--overwrite] [--seed N] [--config FILE]

Errors in the input (a bad config, an existing output directory, a checkpoint that cannot be
read) print one line and exit with status 1, without a traceback; Ctrl-C exits with 130.
"""

from __future__ import annotations

import csv
import io
import math
import time
from importlib import resources
from pathlib import Path
from typing import Any

import click
import numpy as np
from tqdm import tqdm

from turnover import __version__
from turnover._atomic import atomic_write
from turnover._core import CheckpointError, ConfigError, SimulationError
from turnover.config import Config
from turnover.simulation import Simulation

#: Time between two samples of the clone counts, in time units.
DEMO_SAMPLE_EVERY = 5.0
#: What `--quick` changes in the demo config (used by the tests; about a second of compute).
QUICK = {
    "geometry.size": [10.0, 10.0],
    "run.equilibration_time": 20.0,
    "run.final_time": 20.0,
}


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, "--version", "-V", prog_name="turnover")
def main() -> None:
    """turnover: competition of growing, dividing and dying dumbbell cells.

    \b
    turnover demo --out demo-output --quick   try it (seconds)
    turnover run CONFIG.toml --out DIR        one realisation into a run directory
    turnover info DIR                         what a run or study directory holds
    turnover sweep STUDY.toml --out DIR       every realisation of a study, on Dask

    Errors in the input print one line and exit with status 1; Ctrl-C exits with 130 and
    leaves DIR resumable with --resume. Documentation: bash scripts/docs.sh
    (docs/_build/html).
    """


@main.command("run", short_help="Run one realisation into a run directory.")
@click.argument("config_path", metavar="CONFIG.toml", type=click.Path(path_type=Path))
@click.option(
    "--out",
    "out",
    required=True,
    type=click.Path(file_okay=False, path_type=Path),
    help="Run directory: config.toml, observables.nc, trajectory.gsd, checkpoint.ckpt.",
)
@click.option("--seed", type=click.IntRange(min=0), default=None, help="Override run.seed.")
@click.option("--resume", is_flag=True, help="Continue the run in DIR from its checkpoint.")
@click.option("--overwrite", is_flag=True, help="Replace the run in an existing DIR.")
@click.option(
    "--final-time",
    "final_time",
    type=float,
    default=None,
    help="Override run.final_time; with --resume, extend a finished run to this time.",
)
@click.option("--quiet", "-q", is_flag=True, help="No progress bar and no summary.")
def run_command(
    config_path: Path,
    out: Path,
    seed: int | None,
    resume: bool,
    overwrite: bool,
    final_time: float | None,
    quiet: bool,
) -> None:
    """Run one realisation of CONFIG.toml into the directory DIR.

    Observes every observe.every time units (from the random fill at t = -T_eq), writes GSD
    snapshots every observe.snapshot_every (if > 0) and a checkpoint every
    observe.checkpoint_every. A killed run continues with --resume; its files then hold the
    same values as an uninterrupted run's.
    """
    from turnover.runner import describe, run

    began = time.perf_counter()
    with _one_line_errors(out):
        run(
            config_path,
            out,
            seed,
            resume=resume,
            overwrite=overwrite,
            final_time=final_time,
            progress=not quiet,
        )
        if not quiet:
            info = describe(out)
            status = info["status"]
            frames = "" if info["frames"] is None else f", {info['frames']} frames"
            click.echo(
                f"{out}: {status['state']} at t = {status['time']:g}, "
                f"{info['observations']} observations{frames}, "
                f"{time.perf_counter() - began:.1f} s"
            )


@main.command(short_help="Describe a run or study directory.")
@click.argument("out", metavar="DIR", type=click.Path(path_type=Path))
def info(out: Path) -> None:
    """What the run directory DIR holds: config, progress, observations, frames, files.

    For a study directory (turnover sweep): the study and how many runs are in each state.
    """
    from turnover.io.study_dir import INDEX_FILE, describe_study
    from turnover.runner import describe

    with _one_line_errors(out):
        if (out / INDEX_FILE).exists():
            click.echo(format_study_info(out, describe_study(out)))
        else:
            click.echo(format_info(out, describe(out)))


@main.command("sweep", short_help="Run every realisation of a study on Dask.")
@click.argument("study_path", metavar="STUDY.toml", type=click.Path(path_type=Path))
@click.option(
    "--out",
    "out",
    required=True,
    type=click.Path(file_okay=False, path_type=Path),
    help="Study directory: study.toml, index.json, runs/<point>/<realisation>/.",
)
@click.option(
    "--scheduler",
    default=None,
    metavar="ADDRESS",
    help="A running Dask scheduler (tcp://host:port); 'synchronous' runs one run at a time "
    "in this process. Default: a local cluster.",
)
@click.option(
    "--workers",
    type=click.IntRange(min=1),
    default=None,
    help="Worker processes of the local cluster, one thread each (default: the cores).",
)
@click.option(
    "--scale",
    type=click.Choice(["quick", "paper"]),
    default=None,
    help="Override study.scale: the study's [scale.quick] or [scale.paper] values.",
)
@click.option(
    "--resume", is_flag=True, help="Continue the study in DIR: finished runs are skipped."
)
@click.option("--quiet", "-q", is_flag=True, help="No progress bar and no summary.")
def sweep_command(
    study_path: Path,
    out: Path,
    scheduler: str | None,
    workers: int | None,
    scale: str | None,
    resume: bool,
    quiet: bool,
) -> None:
    """Run every realisation of the study STUDY.toml, each a Dask task, into DIR.

    The whole study is validated before any run starts. Each realisation gets its own run
    directory (as turnover run) and a seed derived from study.seed; a killed sweep continues
    with --resume, which skips finished runs and resumes interrupted ones from their
    checkpoints. See docs/sweeps.md.
    """
    from turnover.sweep import sweep

    hint = f"continue with: turnover sweep {study_path} --out {out} --resume"
    with _one_line_errors(out, hint=hint):
        result = sweep(
            study_path,
            out,
            scheduler=scheduler,
            workers=workers,
            resume=resume,
            progress=not quiet,
            scale=scale,
        )
    if not quiet:
        click.echo(
            f"{out}: {result.finished} of {result.total} runs finished ({result.computed} "
            f"computed now, {result.skipped} already finished), {len(result.failed)} failed, "
            f"{result.wall_s:.1f} s"
        )
    if result.failed:
        run_id, error = next(iter(result.failed.items()))
        raise click.ClickException(
            f"{len(result.failed)} of {result.total} runs failed (first: {run_id}: {error}); "
            f"details in {out}/index.json; after a fix, {hint}"
        )


def format_study_info(out: Path, info: dict[str, Any]) -> str:
    """The text of `turnover info` for a study directory."""
    lines = [
        f"{out}: turnover study directory",
        f"  study           {info['name']} (scale {info['scale']}, seed {info['seed']})",
    ]
    for kind, count in info["points"].items():
        lines.append(f"  {kind:<16}{count} state points")
    states = ", ".join(f"{n} {state}" for state, n in info["states"].items())
    lines.append(f"  runs            {info['runs']}: {states}")
    lines.append(f"  disk            {_size(info['bytes'])}")
    return "\n".join(lines)


def format_info(out: Path, info: dict[str, Any]) -> str:
    """The text of `turnover info`."""
    status, cfg = info["status"], info["config"]
    g = cfg.geometry
    if g["kind"] == "periodic-1d":
        geometry = f"periodic-1d, length {g['length']:g}"
    elif g["kind"] == "periodic-2d":
        geometry = f"periodic-2d, {g['size'][0]:g} x {g['size'][1]:g}"
    else:
        geometry = f"disk, radius {g['radius']:g}"
    clones = ", ".join(f"{c['name']} (E = {c['degradation_factor']:g})" for c in cfg.clones)
    state = status["state"]
    if state == "running" and not info["in_use"]:
        state = "stopped before the end (killed?); continue it with --resume"
    elif state == "running":
        state = f"running (pid {status['pid']})"
    elif state in ("interrupted", "failed"):
        state += "; continue it with --resume"
    reached = "none yet" if status["time"] is None else f"t = {status['time']:g}"
    o = cfg.observe
    lines = [
        f"{out}: turnover run directory",
        f"  status          {state}",
        f"  geometry        {geometry}",
        f"  clones          {clones}",
        f"  seed            {status['seed']}",
        f"  time            from {status['start_time']:g} to {status['final_time']:g}, "
        f"checkpoint at {reached}",
    ]
    if status.get("error"):
        lines.append(f"  error           {status['error']}")
    observations = info["observations"]
    if observations is not None:
        span = info.get("observed_times")
        where = f", t = {span[0]:g} to {span[1]:g}" if span else ""
        lines.append(f"  observations    {observations} (every {o['every']:g}){where}")
    if info["frames"] is not None:
        lines.append(f"  frames          {info['frames']} (every {o['snapshot_every']:g})")
    for problem in info["problems"]:
        lines.append(f"  problem         {problem}")
    for name, size in info["files"].items():
        lines.append(f"  {name:<16}{_size(size)}")
    lines.append(
        f"  written by      turnover {status['turnover_version']} ({status['git_commit']})"
    )
    return "\n".join(lines)


def _size(n: int) -> str:
    for unit in ("B", "kB", "MB", "GB"):
        if n < 1000 or unit == "GB":
            return f"{n} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1000
    raise AssertionError("unreachable")


class _one_line_errors:
    """Turn the errors a user can cause into one line on stderr and exit status 1 (130 for
    Ctrl-C), never a traceback."""

    def __init__(self, out: Path, hint: str | None = None) -> None:
        self.out = out
        self.hint = hint or f"continue with: turnover run ... --out {out} --resume"

    def __enter__(self) -> None:
        return None

    def __exit__(self, kind: type[BaseException] | None, error: Any, tb: Any) -> bool:
        if kind is None or issubclass(kind, click.exceptions.Exit):
            return False
        if issubclass(kind, KeyboardInterrupt):
            click.echo(f"interrupted; {self.hint}", err=True)
            raise SystemExit(130)
        if issubclass(kind, (ConfigError, CheckpointError, SimulationError, OSError)):
            raise click.ClickException(str(error)) from None
        if issubclass(kind, Exception):
            raise click.ClickException(f"unexpected {kind.__name__}: {error}") from None
        return False


def demo_config() -> Config:
    """The demo config shipped with the package (= examples/quick-competition-2d.toml)."""
    text = resources.files("turnover").joinpath("data", "demo.toml").read_text(encoding="utf-8")
    return Config.from_toml_text(text, source="turnover/data/demo.toml")


@main.command(short_help="The demo: H (E = 20) against L (E = 0), with figures.")
@click.option(
    "--out",
    "out",
    required=True,
    type=click.Path(file_okay=False, path_type=Path),
    help="Directory for snapshot.png, fractions.png, fractions.csv and config.toml.",
)
@click.option("--quick", is_flag=True, help="A 10 x 10 box from t = -20 to 20 (seconds).")
@click.option("--overwrite", is_flag=True, help="Write into an existing non-empty directory.")
@click.option("--seed", type=click.IntRange(min=0), default=None, help="Override run.seed.")
@click.option(
    "--config",
    "config_path",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Run this TOML config instead of the built-in demo config.",
)
def demo(
    out: Path, quick: bool, overwrite: bool, seed: int | None, config_path: Path | None
) -> None:
    """H (E = 20) against L (E = 0) in a 20 x 20 periodic box from t = -200 to 500
    (examples/quick-competition-2d.toml), or the config of --config.

    Samples the clone counts every 5 time units from the random fill at t = -T_eq to t_f and
    writes a snapshot of the final state, the clone fractions over time (PNG and CSV) and the
    resolved config.
    """
    try:
        _demo(out, quick=quick, overwrite=overwrite, seed=seed, config_path=config_path)
    except (ConfigError, CheckpointError, SimulationError, OSError) as e:
        raise click.ClickException(str(e)) from None


def _demo(
    out: Path, *, quick: bool, overwrite: bool, seed: int | None, config_path: Path | None
) -> None:
    from turnover import plot  # matplotlib is slow to import; only the demo needs it

    began = time.perf_counter()
    cfg = demo_config() if config_path is None else Config.from_toml(config_path)
    if quick:
        cfg = cfg.with_values(QUICK)
    if seed is not None:
        cfg = cfg.with_values({"run.seed": seed})
    if out.exists() and any(out.iterdir()) and not overwrite:
        raise click.ClickException(
            f"{out} exists and is not empty; pass --overwrite to write into it"
        )
    out.mkdir(parents=True, exist_ok=True)

    sim = Simulation(cfg)
    clone_names = [c["name"] for c in cfg.clones]
    start, final = sim.time, float(cfg.run["final_time"])
    samples = math.floor((final - start) / DEMO_SAMPLE_EVERY + 1e-9)
    sample_times = [start + k * DEMO_SAMPLE_EVERY for k in range(samples + 1)]
    if sample_times[-1] < final - 1e-9:
        sample_times.append(final)

    rows = []
    node_steps = 0
    wall = time.perf_counter()
    with tqdm(total=final - start, unit="t", desc="demo", dynamic_ncols=True) as bar:
        for t in sample_times:
            steps_before, nodes = sim.step, 2 * sim.cell_count
            sim.run(until=t)
            node_steps += nodes * (sim.step - steps_before)
            counts = sim.observe()
            rows.append((sim.time, counts["alive"], counts["dead"]))
            bar.update(sim.time - start - bar.n)
            bar.set_postfix_str(f"t = {sim.time:.0f}, {sim.cell_count} cells", refresh=False)
    wall = time.perf_counter() - wall

    times = np.array([r[0] for r in rows])
    alive = np.array([r[1] for r in rows], dtype=np.int64)
    dead = np.array([r[2] for r in rows], dtype=np.int64)
    present = alive + dead
    header = "# turnover " + __version__ + ", seed " + str(sim.seed) + "\n"
    atomic_write(out / "config.toml", (header + cfg.to_toml()).encode())
    atomic_write(out / "fractions.csv", _fractions_csv(times, alive, dead, clone_names).encode())
    plot.clone_fractions(
        times,
        present,
        clone_names,
        out / "fractions.png",
        death_rate=float(cfg.model["death_rate"]),
    )
    plot.snapshot(sim.state(), cfg, out / "snapshot.png")

    final_counts = dict(zip(clone_names, present[-1].tolist(), strict=True))
    click.echo(
        f"t = {start:g} to {sim.time:g}: {sim.step} steps, {sim.cell_count} cells at the end "
        f"({', '.join(f'{k} {v}' for k, v in final_counts.items())})"
    )
    click.echo(
        f"simulation wall time {wall:.1f} s, {node_steps / wall:.3g} node-steps/s on "
        f"{cfg.threads} thread(s); demo wall time {time.perf_counter() - began:.1f} s"
    )
    click.echo(f"wrote {out}/snapshot.png, fractions.png, fractions.csv, config.toml")


def _fractions_csv(
    times: np.ndarray, alive: np.ndarray, dead: np.ndarray, clone_names: list[str]
) -> str:
    """One row per sample: time, present (alive + dead), alive and fraction per clone."""
    present = alive + dead
    total = present.sum(axis=1)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(
        ["time", "total"]
        + [f"count_{name}" for name in clone_names]
        + [f"alive_{name}" for name in clone_names]
        + [f"fraction_{name}" for name in clone_names]
    )
    for i, t in enumerate(times):
        fractions = present[i] / total[i] if total[i] > 0 else [math.nan] * len(clone_names)
        writer.writerow(
            [f"{t:.6g}", int(total[i])]
            + [int(v) for v in present[i]]
            + [int(v) for v in alive[i]]
            + [f"{f:.6f}" for f in fractions]
        )
    return buffer.getvalue()
