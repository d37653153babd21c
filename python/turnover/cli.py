"""The `turnover` command line.

    turnover --version
    turnover run CONFIG.toml --out DIR [--seed N] [--resume] [--overwrite] [--final-time T]
                 [--set KEY=VALUE]... [--from RUN_DIR | FILE.gsd[:FRAME]] [--quiet]
    turnover info DIR
    turnover plot RUN_DIR [--out DIR] [--show]
    turnover sweep STUDY.toml --out DIR [--scheduler ADDRESS] [--workers N] [--scale S]
                   [--resume] [--set KEY=VALUE]... [--quiet]
    turnover sweep STUDY.toml --dry-run [--scale S] [--set KEY=VALUE]...
    turnover demo --out DIR [--study FILE]... [--scale S] [--workers N] [--overwrite]
    turnover figures STUDY_DIR... --out DIR [--select KEY=VALUE]... [--pid-permutations N]
                     [--pid-times N] [--overwrite]

Errors in the input (a bad config, an existing output directory, a checkpoint that cannot be
read) print one line and exit with status 1, without a traceback. Ctrl-C (SIGINT) and SIGTERM
stop a run or sweep after the current chunk, with a checkpoint, and exit with 130 and 143.
"""

from __future__ import annotations

import shutil
import signal
import sys
import time
from importlib import resources
from pathlib import Path
from typing import Any

import click
from tqdm import tqdm

from turnover import __version__
from turnover._core import CheckpointError, ConfigError, SimulationError
from turnover._progress import LINE_INTERVAL, duration, is_terminal
from turnover.study import SCALES

# --- options that several commands share, declared once ---------------------------------


def _out_option(help: str, *, required: bool = True) -> Any:
    """--out DIR: the directory a command writes (`help` says what goes into it)."""
    return click.option(
        "--out",
        "out",
        required=required,
        default=None,
        type=click.Path(file_okay=False, path_type=Path),
        help=help,
    )


def _cluster_options(command: Any) -> Any:
    """--scheduler and --workers: where the runs of `sweep` and `demo` go."""
    command = click.option(
        "--workers",
        type=click.IntRange(min=1),
        default=None,
        help="Worker processes of the local cluster, one thread each (default: the cores).",
    )(command)
    return click.option(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="A running Dask scheduler (tcp://host:port); 'synchronous' runs one run at a time "
        "in this process. Default: a local cluster.",
    )(command)


def _scale_option(default: str | None, help: str) -> Any:
    """--scale: a study's scale, one of `turnover.study.SCALES`."""
    return click.option(
        "--scale",
        type=click.Choice(SCALES),
        default=default,
        show_default=default is not None,
        help=help,
    )


def _overwrite_option(help: str) -> Any:
    """--overwrite: replace what an earlier call wrote into the directory."""
    return click.option("--overwrite", is_flag=True, help=help)


def _set_option(help: str) -> Any:
    """--set KEY=VALUE (repeatable): override one value of the config or study file."""
    return click.option("--set", "overrides", metavar="KEY=VALUE", multiple=True, help=help)


_QUIET_OPTION = click.option("--quiet", "-q", is_flag=True, help="No progress bar and no summary.")

#: The PID options of `figures`: name, type, default (as in `make_figures`) and help.
_PID_OPTIONS = (
    ("--pid-permutations", click.IntRange(min=1), 200, "Permutations of each PID null band."),
    (
        "--pid-times",
        click.IntRange(min=1),
        40,
        "Times at which the PID is computed (evenly spread over t >= 0).",
    ),
    (
        "--pid-samples",
        click.Choice(["pair-mean", "realisation"]),
        "pair-mean",
        "One PID sample per non-neutral pair (its ensemble-mean fitness) or per realisation.",
    ),
)


def _pid_options(command: Any) -> Any:
    """The options of `_PID_OPTIONS`, in that order."""
    for name, kind, default, help in reversed(_PID_OPTIONS):
        command = click.option(name, type=kind, default=default, show_default=True, help=help)(
            command
        )
    return command


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, "--version", "-V", prog_name="turnover")
def main() -> None:
    """turnover: competition of growing, dividing and dying dumbbell cells.

    \b
    turnover demo --out demo-output          the whole chain at quick scale (minutes)
    turnover run CONFIG.toml --out DIR        one realisation into a run directory
    turnover info DIR                         what a run or study directory holds
    turnover plot RUN_DIR                     fitness, counts and the last frame (PNG)
    turnover sweep STUDY.toml --out DIR       every realisation of a study, on Dask
    turnover figures STUDY_DIR... --out DIR   the paper's figures from saved studies

    Errors in the input print one line and exit with status 1; Ctrl-C and SIGTERM write a
    checkpoint, exit with 130 and 143 and leave DIR resumable with --resume. Documentation:
    bash scripts/docs.sh (docs/_build/html).
    """


@main.command("run", short_help="Run one realisation into a run directory.")
@click.argument("config_path", metavar="CONFIG.toml", type=click.Path(path_type=Path))
@_out_option("Run directory: config.toml, observables.nc, trajectory.gsd, checkpoint.ckpt.")
@click.option("--seed", type=click.IntRange(min=0), default=None, help="Override run.seed.")
@click.option("--resume", is_flag=True, help="Continue the run in DIR from its checkpoint.")
@_overwrite_option("Replace the run in an existing DIR.")
@click.option(
    "--final-time",
    "final_time",
    type=float,
    default=None,
    help="Override run.final_time; with --resume, extend a finished run to this time.",
)
@_set_option(
    "Override a config value, e.g. --set model.growth_rate=0.2 (repeatable; VALUE as in "
    "TOML); validated like the file and written into DIR/config.toml."
)
@click.option(
    "--from",
    "start_from",
    metavar="RUN_DIR | FILE.gsd[:FRAME]",
    default=None,
    help="Start from a saved state instead of the random fill: a run directory's last "
    "checkpoint, or a trajectory frame (PATH.gsd:FRAME; the last frame without :FRAME).",
)
@_QUIET_OPTION
def run_command(
    config_path: Path,
    out: Path,
    seed: int | None,
    resume: bool,
    overwrite: bool,
    final_time: float | None,
    overrides: tuple[str, ...],
    start_from: str | None,
    quiet: bool,
) -> None:
    """Run one realisation of CONFIG.toml into the directory DIR.

    Observes every observe.every time units (from the random fill at t = -T_eq), writes GSD
    snapshots every observe.snapshot_every (if > 0) and a checkpoint every
    observe.checkpoint_every. A killed run continues with --resume; its files then hold the
    same values as an uninterrupted run's. --resume on a missing or empty DIR says so and
    starts a new run (a batch script may always pass --resume).

    --from RUN_DIR starts from the last checkpoint of another run, --from PATH.gsd:FRAME from
    a trajectory frame, with CONFIG.toml's parameters, at that state's time, up to
    run.final_time; status.json and observables.nc name the source (started_from).
    """
    from turnover.config import Config, parse_overrides
    from turnover.io.run_dir import STATUS_FILE, describe
    from turnover.runner import run

    began = time.perf_counter()
    if resume and not (out / STATUS_FILE).exists() and not (out.is_dir() and any(out.iterdir())):
        # said even with --quiet: a mistyped DIR would otherwise cost a whole run unnoticed
        what = "no such directory" if not out.exists() else "the directory is empty"
        click.echo(f"nothing to resume in {out} ({what}): starting a new run", err=True)
    origin = [] if start_from is None else [f"--from {start_from}"]
    with _one_line_errors(out, hint=_resume_hint("run", config_path, overrides, origin, out)):
        config: Any = config_path
        if overrides:
            base = Config.from_toml(config_path)
            try:
                config = base.with_values(parse_overrides(overrides))
            except ConfigError as e:
                message = str(e)
                raise ConfigError(
                    message if message.startswith("--set") else f"--set {e}"
                ) from None
        run(
            config,
            out,
            seed,
            resume=resume,
            overwrite=overwrite,
            final_time=final_time,
            progress=not quiet,
            start_from=start_from,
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
    from turnover.io.run_dir import describe
    from turnover.io.study_dir import INDEX_FILE, describe_study

    with _one_line_errors(out):
        if (out / INDEX_FILE).exists():
            click.echo(format_study_info(out, describe_study(out)))
        else:
            click.echo(format_info(out, describe(out)))


@main.command("plot", short_help="Draw fitness, counts and the last frame of one run.")
@click.argument("run_dir", metavar="RUN_DIR", type=click.Path(path_type=Path))
@_out_option("Directory for the PNGs (default: RUN_DIR/plots).", required=False)
@click.option("--show", is_flag=True, help="Also open the figures in a window (needs a display).")
def plot_command(run_dir: Path, out: Path | None, show: bool) -> None:
    """A quick look at the run directory RUN_DIR: fitness.png (each clone's share over time),
    counts.png (alive and dead cells per clone over time) and last-frame.png (the last
    trajectory frame, or the last checkpoint), into RUN_DIR/plots or --out DIR. Each call
    redraws those files. Works on a running run too (it reads the last checkpoint's files).
    """
    from turnover.plot import run_figures

    with _one_line_errors(run_dir):
        written = run_figures(run_dir, out)
    for path in written:
        click.echo(str(path))
    if show:
        _show(written)


def _has_display() -> bool:
    """Whether a window can open: always on macOS and Windows; on other systems an X11 or
    Wayland display must be set."""
    import os

    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def _show(paths: list[Path]) -> None:
    """Open the PNGs in matplotlib windows, or say why not (the files are written either
    way)."""
    if not _has_display():
        click.echo("--show: no display (DISPLAY is not set); the PNGs above are written", err=True)
        return
    import matplotlib.pyplot as plt

    if plt.get_backend().lower() in ("agg", "pdf", "svg", "ps", "cairo", "template"):
        click.echo(
            f"--show: matplotlib's backend {plt.get_backend()!r} cannot open a window; the "
            "PNGs above are written (set MPLBACKEND, e.g. to TkAgg or QtAgg)",
            err=True,
        )
        return
    for path in paths:
        image = plt.imread(path)
        height, width = image.shape[:2]
        fig = plt.figure(path.name, figsize=(width / 110, height / 110))
        ax = fig.add_axes((0, 0, 1, 1))
        ax.imshow(image)
        ax.set_axis_off()
    plt.show()


@main.command("sweep", short_help="Run every realisation of a study on Dask.")
@click.argument("study_path", metavar="STUDY.toml", type=click.Path(path_type=Path))
@_out_option(
    "Study directory: study.toml, index.json, runs/<point>/<realisation>/ "
    "(not needed with --dry-run).",
    required=False,
)
@_cluster_options
@_scale_option(None, "Override study.scale: the study's [scale.quick] or [scale.paper] values.")
@click.option(
    "--resume", is_flag=True, help="Continue the study in DIR: finished runs are skipped."
)
@_set_option(
    "Override a value of the study file after its scale, e.g. --set model.growth_rate=0.2 "
    "or --set study.realisations=4 (repeatable); recorded in every run's config.toml."
)
@click.option(
    "--dry-run",
    "dry_run",
    is_flag=True,
    help="Validate the study, list its state points and runs and estimate the core-hours "
    "from a short timed run of a small system; run and write nothing.",
)
@_QUIET_OPTION
def sweep_command(
    study_path: Path,
    out: Path | None,
    scheduler: str | None,
    workers: int | None,
    scale: str | None,
    resume: bool,
    overrides: tuple[str, ...],
    dry_run: bool,
    quiet: bool,
) -> None:
    """Run every realisation of the study STUDY.toml, each a Dask task, into DIR.

    The whole study is validated before any run starts. Each realisation gets its own run
    directory (as turnover run) and a seed derived from study.seed; a killed sweep continues
    with --resume, which skips finished runs and resumes interrupted ones from their
    checkpoints. See docs/sweeps.md.
    """
    from turnover.config import parse_overrides
    from turnover.study import Study
    from turnover.sweep import sweep

    if dry_run:
        from turnover.dryrun import dry_run as plan

        with _one_line_errors(Path("."), hint="check the study file"):
            study = Study.from_toml(study_path, scale=scale, overrides=parse_overrides(overrides))
            click.echo(plan(study))
        return
    if out is None:
        raise click.UsageError("Missing option '--out' (needed except with --dry-run).")
    hint = _resume_hint(
        "sweep", study_path, overrides, [] if scale is None else [f"--scale {scale}"], out
    )
    with _one_line_errors(out, hint=hint):
        study: Any = study_path
        if overrides:
            study = Study.from_toml(study_path, scale=scale, overrides=parse_overrides(overrides))
            scale = None
        result = sweep(
            study,
            out,
            scheduler=scheduler,
            workers=workers,
            resume=resume,
            progress=not quiet,
            scale=scale,
        )
    if not quiet:
        click.echo(_sweep_summary(out, result))
    if result.failed:
        run_id, error = next(iter(result.failed.items()))
        raise click.ClickException(
            f"{len(result.failed)} of {result.total} runs failed (first: {run_id}: {error}); "
            f"details in {out}/index.json; after a fix, {hint}"
        )


def _sweep_summary(out: Path, result: Any) -> str:
    """One line on a finished sweep: runs finished, computed now, skipped, failed, wall time."""
    return (
        f"{out}: {result.finished} of {result.total} runs finished ({result.computed} "
        f"computed now, {result.skipped} already finished), {len(result.failed)} failed, "
        f"{result.wall_s:.1f} s"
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
    geometry = _describe_domain(cfg.domain)
    clones = ", ".join(f"{c['name']} (E = {c['degradation_factor']:g})" for c in cfg.clones)
    state = status["state"]
    if state == "running" and not info["in_use"]:
        state = "stopped before the end (killed?); continue it with --resume"
    elif state == "running":
        state = f"running (pid {status['pid']})"
    elif state == "interrupted":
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
    origin = status.get("started_from")
    if origin:
        frame = f", frame {origin['frame']}" if origin.get("frame") is not None else ""
        lines.append(f"  started from    {origin['source']}{frame} (t = {origin['time']:g})")
    if status.get("error"):
        lines.append(f"  error           {status['error']}")
    if info.get("recovery"):
        lines.append(f"  to continue     {info['recovery']}")
    for change in status.get("resumes", []):
        changed = ", ".join(f"{k} {a} -> {b}" for k, (a, b) in change["changed"].items())
        lines.append(f"  resumed         at t = {change['time']:g} with {changed}")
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


def _describe_domain(domain: Any) -> str:
    """The engine's own description of a domain (``repr``: ``Domain(disk, radius 25)``)
    without its wrapper, and a 2D domain's area: ``disk, radius 25 (area 1963.5)``."""
    text = repr(domain).removeprefix("Domain(").removesuffix(")")
    return text if domain.dimension == 1 else f"{text} (area {domain.measure:g})"


def _size(n: int) -> str:
    for unit in ("B", "kB", "MB", "GB"):
        if n < 1000 or unit == "GB":
            return f"{n} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1000
    raise AssertionError("unreachable")


def _resume_hint(
    command: str, source: Path, overrides: tuple[str, ...], options: list[str], out: Path
) -> str:
    """The command line that continues an interrupted `turnover run` or `turnover sweep`:
    the same source file, --set values and `options`, with --resume."""
    words = ["turnover", command, str(source), *(f"--set {item}" for item in overrides)]
    return f"continue with: {' '.join([*words, *options])} --out {out} --resume"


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
            # a graceful stop says where it stopped; the exit status is 128 + the signal's
            # number, as for a process the signal killed (130 Ctrl-C, 143 SIGTERM)
            signum = getattr(error, "signum", None) or signal.SIGINT
            what = str(error) if str(error) else "interrupted"
            click.echo(f"{what}; {self.hint}", err=True)
            raise SystemExit(128 + signum)
        if issubclass(kind, (ConfigError, CheckpointError, SimulationError, OSError)):
            raise click.ClickException(str(error)) from None
        if issubclass(kind, Exception):
            raise click.ClickException(f"unexpected {kind.__name__}: {error}") from None
        return False


#: The studies of `turnover demo`, shipped in the package (python/turnover/data/studies).
DEMO_STUDIES = ("periodic-1d", "periodic-2d", "disk")


def packaged_study(name: str) -> Path:
    """The path of one of the paper's study files shipped with the package."""
    path = Path(str(resources.files("turnover").joinpath("data", "studies", f"{name}.toml")))
    if not path.is_file():
        raise click.ClickException(f"no packaged study {name!r}; allowed {', '.join(DEMO_STUDIES)}")
    return path


@main.command(short_help="The demo: quick studies in 1D, 2D and the disk, and every figure.")
@_out_option("Directory: one study directory per geometry, and figures/.")
@click.option(
    "--study",
    "studies",
    multiple=True,
    type=click.Path(dir_okay=False, path_type=Path),
    help="Run this study file instead of the packaged ones (repeatable).",
)
@_scale_option(
    "quick", "The studies' [scale.quick] values, or the paper's (days to months of compute)."
)
@_cluster_options
@_overwrite_option("Delete the demo's study directories first.")
def demo(
    out: Path,
    studies: tuple[Path, ...],
    scale: str,
    scheduler: str | None,
    workers: int | None,
    overwrite: bool,
) -> None:
    """Run the quick studies and draw every figure: the whole chain, in minutes.

    \b
    Runs the paper's three studies (python/turnover/data/studies: 1D ring, 2D periodic box,
    disk) at their quick scale: homeostasis for every E and four informative pairs (20 vs 0,
    2 vs -20, 20 vs 5, 0 vs 0), 2 realisations each, in small domains from t = -100 to 200;
    then `turnover figures` on them. A rerun continues: finished runs are skipped.

    The quick scale is for seeing the pipeline work, not for quantitative claims: the domains
    are small, the runs short and the ensembles tiny.
    """
    from turnover.figures import make_figures
    from turnover.io.study_dir import INDEX_FILE
    from turnover.study import Study
    from turnover.sweep import sweep

    began = time.perf_counter()
    files = list(studies) or [packaged_study(name) for name in DEMO_STUDIES]
    out.mkdir(parents=True, exist_ok=True)
    dirs = []
    with _one_line_errors(out, hint=f"continue with: turnover demo --out {out}"):
        for path in files:
            study = Study.from_toml(path, scale=scale)
            target = out / path.stem
            if overwrite and (target / INDEX_FILE).exists():
                shutil.rmtree(target)
            click.echo(f"{study.name}: {len(study)} runs at the {scale} scale into {target}")
            result = sweep(
                study,
                target,
                scheduler=scheduler,
                workers=workers,
                resume=(target / INDEX_FILE).exists(),
            )
            if result.failed:
                run_id, error = next(iter(result.failed.items()))
                raise click.ClickException(f"{target}: run {run_id} failed: {error}")
            click.echo(_sweep_summary(target, result))
            dirs.append(target)
        simulated = time.perf_counter() - began
        click.echo("analysing and drawing the figures")
        # the demo's own figure folder: each rerun redraws it
        report = make_figures(dirs, out / "figures", progress=None, overwrite=True)
    _print_report(report)
    click.echo(
        f"demo wall time {time.perf_counter() - began:.0f} s ({simulated:.0f} s of studies). "
        f"Quick scale: for seeing the pipeline work, not for quantitative claims."
    )


@main.command(short_help="Draw every figure a set of studies supports.")
@click.argument(
    "studies", metavar="STUDY_DIR...", nargs=-1, required=True, type=click.Path(path_type=Path)
)
@_out_option("Directory for the figures (PNG and PDF), tables (CSV), movie and figures.json.")
@_pid_options
@click.option(
    "--select",
    "select",
    metavar="KEY=VALUE",
    multiple=True,
    help="For a study with sweep axes: the value of a swept parameter to show, e.g. "
    "--select dt=0.002 (repeatable, one per axis).",
)
@_overwrite_option(
    "Replace the figures in a non-empty DIR (the files its figures.json lists are removed)."
)
def figures(
    studies: tuple[Path, ...],
    out: Path,
    pid_permutations: int,
    pid_times: int,
    pid_samples: str,
    select: tuple[str, ...],
    overwrite: bool,
) -> None:
    """Analyse the studies in STUDY_DIR... (one per geometry, from turnover sweep) and write
    the paper's figures into DIR, saying what was skipped and why.

    Only saved data is read: observables.nc of every finished run and, for snapshots and the
    movie, trajectory.gsd. See docs/howto/figures.md for the list of figures.
    """
    from turnover.figures import make_figures

    chosen: dict[str, str] = {}
    for item in select:
        key, sep, value = item.partition("=")
        if not sep or not key or not value:
            raise click.BadParameter(
                f"{item!r}: allowed KEY=VALUE, e.g. dt=0.002", param_hint="--select"
            )
        chosen[key.strip()] = value.strip()
    terminal = is_terminal(sys.stderr)
    started = time.monotonic()
    last_line = started
    with (
        _one_line_errors(out, hint="check the study directories"),
        tqdm(
            desc="figures",
            unit=" step",
            dynamic_ncols=True,
            disable=not terminal,
            bar_format="{l_bar}{bar}| {n_fmt}/{total_fmt} steps [{elapsed}<{remaining}{postfix}]",
        ) as bar,
    ):
        begun = 0

        def step(text: str, planned: int) -> None:
            # called as a step begins: the bar counts the steps before it; where stderr is no
            # terminal (a log file), a plain line a minute instead of carriage returns
            nonlocal begun, last_line
            bar.total = planned
            bar.set_postfix_str(text, refresh=False)
            bar.update(begun - bar.n)
            now = time.monotonic()
            if not terminal and now - last_line >= LINE_INTERVAL:
                elapsed = duration(now - started)
                click.echo(
                    f"figures: step {begun + 1} of {planned}, {text}, {elapsed} elapsed", err=True
                )
                last_line = now
            begun += 1

        report = make_figures(
            studies,
            out,
            pid_permutations=pid_permutations,
            pid_times=pid_times,
            pid_definition=pid_samples,
            select=chosen,
            progress=step,
            overwrite=overwrite,
        )
        bar.set_postfix_str("done", refresh=False)
        bar.update(bar.total - bar.n)
    if not terminal:
        elapsed = duration(time.monotonic() - started)
        click.echo(f"figures: {begun} steps done in {elapsed}", err=True)
    _print_report(report)


def _print_report(report: Any) -> None:
    for note in report.notes:
        click.echo(f"note: {note}")
    click.echo(f"wrote {len(report.written)} files into {report.out}:")
    for path, seconds in report.written:
        click.echo(f"  {path.name}" + (f"  ({seconds:.1f} s)" if seconds else ""))
    for item, reason in report.skipped:
        click.echo(f"skipped {item}: {reason}")
