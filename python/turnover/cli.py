"""The `turnover` command line.

    turnover --version
    turnover demo --out DIR [--quick] [--overwrite] [--seed N] [--config FILE]

Errors in the input (a bad config, an existing output directory, a checkpoint that cannot be
read) print one line and exit with status 1, without a traceback.
"""

from __future__ import annotations

import csv
import io
import math
import time
from importlib import resources
from pathlib import Path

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
    """turnover: competition of growing, dividing and dying dumbbell cells."""


def demo_config() -> Config:
    """The demo config shipped with the package (= examples/quick-competition-2d.toml)."""
    text = resources.files("turnover").joinpath("data", "demo.toml").read_text(encoding="utf-8")
    return Config.from_toml_text(text, source="turnover/data/demo.toml")


@main.command()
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
    """One competition run in the 2D periodic box: H (E = 20) against L (E = 0).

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
