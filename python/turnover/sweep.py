"""Ensembles on Dask: every realisation of a study is one task that writes one run directory.

    turnover.sweep("python/turnover/data/studies/periodic-2d.toml", "studies/2d")  # LocalCluster
    turnover.sweep(study, "studies/2d", scheduler="tcp://10.0.0.1:8786")   # an existing cluster
    turnover.sweep(study, "studies/2d", resume=True)                       # after a crash

`sweep` validates the whole study first (`turnover.study.Study`), then submits every run that
has not finished to a Dask cluster: by default a `distributed.LocalCluster` with one
single-threaded worker process per core; an address (``tcp://host:port``), a `Client` or a
cluster object (e.g. dask-jobqueue's ``SLURMCluster``, examples/slurm_sweep.py) uses that
cluster instead; ``scheduler="synchronous"`` runs the tasks one after the other in this process.

A task (`run_task`) takes the run's lock, an exclusive `fcntl.flock` on
``attempts/<label>/<r>.jsonl``, appends its owner (pid, host, time, the checkpoint it starts
from) to that file and calls ``turnover.run(config, run_dir, seed, resume=True)``: a fresh run
starts, an interrupted one continues from its checkpoint, a finished one is left as it is. A
worker that outlived a killed driver and still writes a run holds its lock, so the resumed
sweep's task for that run waits for it and then finds the run finished. Tasks whose worker
dies are rescheduled by the scheduler (up to ``distributed.scheduler.allowed-failures`` times;
`ALLOWED_FAILURES` on the local cluster); a task that raises is retried `retries` times. A run
that fails for good (e.g. a `SimulationError`) is recorded as failed and the others go on.

The driver keeps the study index (index.json): every run's state and, once finished, the
SHA-256 of its observables.nc. With ``resume=True`` the finished runs are verified against it
and skipped; a study resumed with a later ``run.final_time`` continues its finished runs from
their ends to the new time (the earlier times stay bit for bit). `turnover.io.study_dir` owns
the study directory's format (its layout, the index, the attempts log and the locks); this
module is the driver and the executors.
docs/sweeps.md describes the directory and its guarantees.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import logging
import math
import os
import resource
import signal
import socket
import sys
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from tqdm import tqdm

from turnover import _progress as progress_lines
from turnover._core import ConfigError, SimulationError
from turnover._progress import is_terminal
from turnover._provenance import __version__, git_commit, now
from turnover._signals import on_stop_signals
from turnover.io.run_dir import OBSERVABLES_FILE, STATUS_FILE, try_read_status
from turnover.io.study_dir import (
    INDEX_FILE,
    STOP_FILE,
    FileLock,
    attempts_path,
    driver_lock,
    open_index,
    read_attempts,
    sha256_file,
    write_index,
)
from turnover.study import Realisation, Study, StudyError

log = logging.getLogger(__name__)

#: Retries of a task that raised (an I/O error, say); worker deaths are counted separately.
DEFAULT_RETRIES = 2
#: Worker deaths a task may suffer on the local cluster before it is given up (Dask's
#: ``distributed.scheduler.allowed-failures``; an external scheduler uses its own setting).
ALLOWED_FAILURES = 3
#: Topic of the events (a run started) that tasks send to the driver's progress bar.
EVENT_TOPIC = "turnover-sweep"
#: Least seconds between two progress events of a task (time reached, nodes).
PROGRESS_EVERY = 2.0
#: The least seconds between two rewrites of index.json.
INDEX_EVERY = 2.0
CONNECT_TIMEOUT = 30


class SweepInterrupted(KeyboardInterrupt):
    """The sweep driver stopped on SIGINT or SIGTERM after its running runs checkpointed and
    were marked interrupted; ``resume=True`` continues the study. `signum`: the signal."""

    def __init__(self, message: str, signum: int) -> None:
        super().__init__(message)
        self.signum = signum


@dataclasses.dataclass(frozen=True)
class SweepResult:
    """What a sweep did: runs in the study, runs finished now (this call and before), runs
    this call computed (to the end, from scratch or from a checkpoint), runs it found finished,
    and the runs that failed (run id -> error)."""

    out: Path
    total: int
    finished: int
    computed: int
    skipped: int
    failed: dict[str, str]
    wall_s: float


def sweep(
    study: Study | str | os.PathLike[str],
    out: str | os.PathLike[str],
    *,
    scheduler: Any = None,
    workers: int | None = None,
    resume: bool = False,
    progress: bool = True,
    scale: str | None = None,
    retries: int = DEFAULT_RETRIES,
) -> SweepResult:
    """Run every realisation of `study` (a `Study` or a study file) into the directory `out`.

    `scheduler`: None for a `LocalCluster` of `workers` processes (default: the machine's
    cores) with one thread each; ``"synchronous"`` to run in this process, one run at a time;
    an address ``"tcp://host:port"``, a `distributed.Client` or a Dask cluster object to use
    that cluster. `resume` continues a study directory: finished runs (verified by the
    SHA-256 in index.json) are skipped, interrupted ones continue from their checkpoints. A
    new `out` must be missing or empty. `scale` overrides the study file's ``study.scale``.

    Raises `StudyError` for a bad study file, or a directory that holds something else or
    another study, before any run starts. Runs that fail are reported in the result (and in
    index.json), not raised.

    SIGINT or SIGTERM to the driver (in the main thread) stops the sweep gracefully: no run
    starts any more, each running run writes a checkpoint after its current chunk and is
    marked interrupted, index.json is written, and `SweepInterrupted` (a `KeyboardInterrupt`)
    is raised. A second signal stops the driver at once.
    """
    began = time.perf_counter()
    if not isinstance(study, Study):
        study = Study.from_toml(study, scale=scale)
    elif scale is not None and scale != study.scale:
        raise StudyError(f"scale = {scale!r}, but the Study was built at scale {study.scale!r}")
    if workers is not None and (isinstance(workers, bool) or workers < 1):
        raise StudyError(f"workers = {workers!r}: allowed an integer >= 1")
    if workers is not None and scheduler is not None:
        raise StudyError(
            "workers: applies to the local cluster only (no --scheduler); with --scheduler the "
            "cluster has its own workers, or none ('synchronous')"
        )
    if retries < 0:
        raise StudyError(f"retries = {retries!r}: allowed an integer >= 0")
    out = Path(out).absolute()
    if out.exists() and not out.is_dir():
        raise StudyError(f"{out}: exists and is not a directory")
    out.mkdir(parents=True, exist_ok=True)

    with driver_lock(out):
        index = open_index(study, out, resume)
        (out / STOP_FILE).unlink(missing_ok=True)
        runs = study.schedule()
        todo = _scan(study, out, runs, index)
        write_index(out, index)
        book = _Book(out, index, total=len(runs), skipped=len(runs) - len(todo))
        book.estimate = Estimate({r.id: _span(r) for r in todo})
        with book.progress_bar(study.name, progress), _stop_signals(out, book):
            try:
                if todo and scheduler == "synchronous":
                    _run_synchronously(out, todo, book)
                elif todo:
                    _run_on_dask(out, todo, book, scheduler, workers, retries)
            finally:
                write_index(out, index)
            if book.stop_signal is not None:
                name = signal.Signals(book.stop_signal).name
                n = book.interrupted_now
                raise SweepInterrupted(
                    f"{out}: stopped by {name}; {n} running run{'' if n == 1 else 's'} "
                    "checkpointed and marked interrupted",
                    book.stop_signal,
                )
    return SweepResult(
        out=out,
        total=len(runs),
        finished=sum(1 for e in index["runs"].values() if e["state"] == "finished"),
        computed=book.computed,
        skipped=book.skipped,
        failed=dict(book.failed),
        wall_s=time.perf_counter() - began,
    )


# --- the task -------------------------------------------------------------------------------


def run_task(out: str, run_id: str, run_dir: str, attempts: str, config: str, seed: int) -> dict:
    """Compute one realisation (runs on a Dask worker): lock it, log the attempt, and run or
    resume it with `turnover.run`. Returns the run's state (finished or failed), the SHA-256
    of its observables.nc, whether this attempt computed anything, where it ran, its wall time
    and the peak resident memory of the worker process so far (``max_rss_mb``).

    A `SimulationError` or a refused run directory is returned as a failure (retrying cannot
    help); a run stopped by the driver's stop file (`STOP_FILE`) or a signal as "interrupted";
    any other exception propagates, so that Dask retries the task.
    """
    from turnover.config import Config
    from turnover.runner import RunInterrupted, run

    root = Path(out)
    path = root / run_dir
    lock = FileLock(root / attempts)
    waited = lock.acquire(on_wait=lambda owner: _event({"run": run_id, "event": "waiting"}))
    began = time.perf_counter()
    stop_file = root / STOP_FILE
    try:
        if stop_file.exists():  # the driver is stopping: start nothing, log no attempt
            return {"state": "not started", "error": "the sweep is stopping"}
        before = try_read_status(path)
        state_before = None if before is None else before.get("state")
        attempt = {
            "pid": os.getpid(),
            "host": socket.gethostname(),
            "from_step": None if before is None else before.get("step"),
            "state_before": state_before,
            "waited_s": round(waited, 3),
        }
        lock.log({"event": "start", "time": now(), **attempt})
        _event({"run": run_id, "event": "start"})
        told = -math.inf

        def tell_progress(t: float, cells: int) -> None:
            nonlocal told
            if time.monotonic() - told >= PROGRESS_EVERY:
                told = time.monotonic()
                _event({"run": run_id, "event": "progress", "time": t, "nodes": 2 * cells})

        try:
            cfg = Config.from_toml_text(config, source=f"{run_id} config")
            final_time = float(cfg.run["final_time"])
            run(
                cfg,
                path,
                seed,
                resume=True,
                final_time=final_time,
                progress=tell_progress,
                stop_when=stop_file.exists,
            )
        except (SimulationError, ConfigError) as e:
            result = {"state": "failed", "error": f"{type(e).__name__}: {e}"}
        except RunInterrupted as e:
            result = {"state": "interrupted", "error": str(e), "signum": e.signum}
        except BaseException as e:
            lock.log({"event": "end", "time": now(), "state": "error", "error": repr(e)})
            raise
        else:
            result = {
                "state": "finished",
                "sha256": sha256_file(path / OBSERVABLES_FILE),
                "computed": state_before != "finished" or float(before["final_time"]) < final_time,
            }
        result.update(
            attempt,
            wall_s=round(time.perf_counter() - began, 3),
            max_rss_mb=round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1),
        )
        lock.log({"event": "end", "time": now(), **result})
        return result
    finally:
        lock.release()


def _event(message: dict[str, Any]) -> None:
    """Tell the driver (progress bar) about a task: through Dask's event log on a worker, to
    `_local_events` in the driver's own process (synchronous), else nowhere."""
    if _local_events is not None:
        _local_events(message)
        return
    try:
        from distributed import get_worker

        get_worker().log_event(EVENT_TOPIC, message)
    except (ImportError, ValueError):
        pass


#: The driver's event handler while it runs tasks in its own process (synchronous).
_local_events: Any = None


# --- the driver -----------------------------------------------------------------------------


def _scan(study: Study, out: Path, runs: list[Realisation], index: dict[str, Any]) -> list:
    """The runs still to compute. Finished runs are verified: their observables.nc must match
    the SHA-256 recorded in the index (or is recorded now, if the driver died before)."""
    todo = []
    for r in runs:
        entry = index["runs"][r.id]
        path = out / r.run_dir
        status = try_read_status(path)
        if status is None:
            if path.is_dir() and any(path.iterdir()):
                raise StudyError(
                    f"{path}: not a turnover run directory (no readable {STATUS_FILE}); move it "
                    "away so that the sweep can compute the run"
                )
            entry["state"] = "pending"
            todo.append(r)
            continue
        if status.get("state") != "finished":
            entry["state"] = str(status.get("state"))
            todo.append(r)
            continue
        extend = float(status["final_time"]) < float(r.point.config.run["final_time"])
        try:
            digest = sha256_file(path / OBSERVABLES_FILE)
        except OSError as e:
            raise StudyError(
                f"{path}: finished, but {OBSERVABLES_FILE} cannot be read ({e.strerror}); move "
                "the run directory away to compute the run again"
            ) from None
        recorded = entry.get("sha256")
        if recorded is not None and recorded != digest:
            raise StudyError(
                f"{path / OBSERVABLES_FILE}: its SHA-256 ({digest[:12]}...) differs from the one "
                f"in {INDEX_FILE} ({recorded[:12]}...): the file changed after the run finished; "
                "move the run directory away to compute the run again"
            )
        if extend:  # the study now runs longer: continue the run from its end
            entry.update(state="extending", sha256=None)
            todo.append(r)
            continue
        entry.update(state="finished", sha256=digest)
    return todo


def _task_arguments(out: Path, r: Realisation) -> dict[str, Any]:
    return {
        "out": str(out),
        "run_id": r.id,
        "run_dir": str(r.run_dir),
        "attempts": attempts_path(r.point.label, r.name),
        "config": r.config().to_toml(),
        "seed": r.seed,
    }


def _span(r: Realisation) -> tuple[float, float]:
    """The simulated times a run goes from and to: its fill at -T_eq, its final time."""
    run = r.point.config.run
    return -float(run["equilibration_time"]), float(run["final_time"])


class Estimate:
    """The sweep's remaining wall time from the runs' own progress, not from the count of
    finished runs (which a bar refreshed every second takes for a run a second).

    The work of a run is its simulated time span weighted by its node count (the cost of a
    step is about proportional to the nodes): done = sum_r n_r (t_r - t0_r) over the span
    total = sum_r n_r (t1_r - t0_r), with n_r the run's last reported node count (for a run
    that has not reported yet, the mean of those that have). The remaining time is the wall
    time since the first progress, times the work left over the work done in it.

    `spans`: run id -> (t0, t1) of the runs to compute; `clock`: seconds (monotonic).
    """

    def __init__(
        self, spans: dict[str, tuple[float, float]], clock: Callable[[], float] = time.monotonic
    ) -> None:
        self.spans = spans
        self.clock = clock
        self.reached: dict[str, float] = {}
        self.nodes: dict[str, float] = {}
        self.began: float | None = None
        self.done_at_start = 0.0

    def update(self, run_id: str, reached: float, nodes: int | None = None) -> None:
        """A run reached simulated time `reached`, with `nodes` nodes."""
        if run_id not in self.spans:
            return
        if self.began is None:
            self.began = self.clock()
            self.done_at_start = self.done()
        self.reached[run_id] = reached
        if nodes:
            self.nodes[run_id] = float(nodes)

    def finish(self, run_id: str) -> None:
        if run_id in self.spans:
            self.update(run_id, self.spans[run_id][1])

    def _weight(self, run_id: str) -> float:
        if run_id in self.nodes:
            return self.nodes[run_id]
        return sum(self.nodes.values()) / len(self.nodes) if self.nodes else 1.0

    def done(self) -> float:
        return sum(
            self._weight(r) * (min(t, self.spans[r][1]) - self.spans[r][0])
            for r, t in self.reached.items()
        )

    def total(self) -> float:
        return sum(self._weight(r) * (t1 - t0) for r, (t0, t1) in self.spans.items())

    def remaining(self) -> float | None:
        """Seconds left, or None before any progress was measured."""
        if self.began is None:
            return None
        done = self.done()
        progress = done - self.done_at_start
        elapsed = self.clock() - self.began
        if progress <= 0 or elapsed <= 0:
            return None
        return elapsed * max(self.total() - done, 0.0) / progress


def _duration(seconds: float | None) -> str:
    """1:40, 2:03:00; '?' when unknown."""
    if seconds is None or not math.isfinite(seconds):
        return "?"
    m, s = divmod(round(seconds), 60)
    h, m = divmod(m, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class _Book:
    """The driver's account of the runs: index entries, counts, the progress bar."""

    def __init__(self, out: Path, index: dict[str, Any], *, total: int, skipped: int) -> None:
        self.out = out
        self.index = index
        self.total = total
        self.skipped = skipped
        self.computed = 0
        self.failed: dict[str, str] = {}
        self.running: set[str] = set()
        self.done: set[str] = set()
        self.lock = threading.Lock()
        self.bar: tqdm | None = None
        self.name = ""
        self.plain = False
        self.finished_now = 0
        # runs that this driver's stop interrupted (not those interrupted before it started)
        self.interrupted_now = 0
        self.began = time.perf_counter()
        self.last_line = self.began
        self.saved = time.perf_counter()
        self.save_every = INDEX_EVERY
        # the signal that asked the driver to stop
        self.stop_signal: int | None = None
        self.estimate = Estimate({})

    @contextlib.contextmanager
    def progress_bar(self, name: str, progress: bool) -> Iterator[None]:
        """A bar on a terminal; where stderr is not one (a batch log), a plain line about
        once a minute and one at the end (`turnover._progress`)."""
        self.name = name
        self.plain = progress and not is_terminal(sys.stderr)
        self.began = self.last_line = time.perf_counter()
        with tqdm(
            total=self.total,
            initial=self.skipped,
            unit="run",
            desc=name,
            disable=not progress or self.plain,
            dynamic_ncols=True,
            smoothing=0.1,
            mininterval=1.0,
            miniters=0,
            bar_format="{l_bar}{bar}| {n_fmt}/{total_fmt} runs{postfix}",
        ) as bar:
            self.bar = bar
            self.refresh()
            try:
                yield
            finally:
                self.refresh()
                if self.plain and time.perf_counter() - self.began >= progress_lines.PROGRESS_DELAY:
                    self.line("done" if sys.exc_info()[0] is None else "stopped")
                self.bar = None
                self.plain = False

    def refresh(self, advance: int = 0) -> None:
        """Update the bar's counts (`advance`: runs finished now); the bar redraws at most
        once a second, a plain line about once a minute."""
        if self.bar is None:
            return
        if self.plain:
            self.finished_now += advance
            if time.perf_counter() - self.last_line >= progress_lines.LINE_INTERVAL:
                self.line()
        elif not self.bar.disable:
            with self.lock:
                running, failed = len(self.running), len(self.failed)
                left = self.estimate.remaining()
            elapsed = _duration(self.bar.format_dict["elapsed"])
            self.bar.set_postfix_str(
                f"running {running}, failed {failed} [{elapsed} < {_duration(left)}]",
                refresh=False,
            )
            self.bar.update(advance)

    def line(self, end: str | None = None) -> None:
        """One plain progress line on stderr; `end` replaces the time left."""
        with self.lock:
            running, failed = len(self.running), len(self.failed)
            left = self.estimate.remaining()
        done = self.skipped + self.finished_now
        elapsed = _duration(time.perf_counter() - self.began)
        sys.stderr.write(
            f"{self.name}: {done}/{self.total} runs, running {running}, failed {failed}, "
            f"{elapsed} elapsed, {end or f'~{_duration(left)} left'}\n"
        )
        sys.stderr.flush()
        self.last_line = time.perf_counter()

    def on_event(self, event: Any) -> None:
        """A task's message (from the scheduler's event log): it started a run."""
        message = event[1] if isinstance(event, tuple) else event
        if not isinstance(message, dict):
            return
        with self.lock:
            if message["run"] in self.done:  # events may arrive after the result
                return
            if message.get("event") == "start":
                self.running.add(message["run"])
            elif message.get("event") == "progress":
                self.estimate.update(message["run"], message["time"], message.get("nodes"))
        self.refresh()

    def started(self, run_id: str) -> None:
        with self.lock:
            self.running.add(run_id)
        self.refresh()

    def record(self, run_id: str, result: dict[str, Any] | None, error: str | None) -> None:
        entry = self.index["runs"][run_id]
        with self.lock:
            self.running.discard(run_id)
            self.done.add(run_id)
            if result is not None and result.get("state") == "finished":
                self.estimate.finish(run_id)
        if result is not None and result.get("state") == "finished":
            entry.update(state="finished", sha256=result["sha256"], error=None)
            entry.update({k: result[k] for k in ("host", "wall_s", "max_rss_mb") if k in result})
            self.computed += bool(result.get("computed"))
        elif result is not None and result.get("state") == "interrupted":
            entry.update(state="interrupted", error=None)
            self.interrupted_now += 1
            if self.stop_signal is None:  # a signal the run got itself (synchronous)
                self.stop_signal = result.get("signum") or signal.SIGINT
        elif result is not None and result.get("state") == "not started":
            pass  # the sweep stopped before the task began: the entry stays as it was
        else:
            message = error if result is None else str(result.get("error"))
            entry.update(state="failed", error=message)
            self.failed[run_id] = message
            log.info("%s failed: %s", run_id, message)
        self.refresh(advance=1 if entry["state"] == "finished" else 0)
        if time.perf_counter() - self.saved > self.save_every:
            began = time.perf_counter()
            write_index(self.out, self.index)
            self.saved = time.perf_counter()
            # a large study's index (about 0.5 kB per run) is not rewritten more often than
            # it takes to write it, times 20
            self.save_every = max(INDEX_EVERY, 20 * (self.saved - began))


def _stop_signals(out: Path, book: _Book) -> contextlib.AbstractContextManager[None]:
    """SIGINT and SIGTERM make the driver create the stop file (the tasks then checkpoint and
    return) and stop once they have; a second one stops it at once. A run in this process
    (synchronous) handles the signals itself while it runs."""

    def stop(signum: int) -> None:
        if book.stop_signal is not None:
            raise KeyboardInterrupt
        book.stop_signal = signum
        (out / STOP_FILE).touch()

    return on_stop_signals(stop)


def _run_synchronously(out: Path, todo: list[Realisation], book: _Book) -> None:
    global _local_events
    _local_events = book.on_event
    try:
        for r in todo:
            if book.stop_signal is not None:
                return
            book.started(r.id)
            try:
                result = run_task(**_task_arguments(out, r))
            except Exception as e:
                book.record(r.id, None, f"{type(e).__name__}: {e}")
            else:
                book.record(r.id, result, None)
    finally:
        _local_events = None


def _run_on_dask(
    out: Path,
    todo: list[Realisation],
    book: _Book,
    scheduler: Any,
    workers: int | None,
    retries: int,
) -> None:
    from distributed import as_completed

    client, owned = _connect(scheduler, workers)
    futures: list[Any] = []
    try:
        _check_workers(client)
        client.subscribe_topic(EVENT_TOPIC, book.on_event)
        token = hashlib.sha256(f"{out}\n{time.time_ns()}".encode()).hexdigest()[:10]
        by_key: dict[str, Realisation] = {}
        for r in todo:
            key = f"turnover-run-{token}-{r.id}"
            by_key[key] = r
            futures.append(
                client.submit(
                    run_task, **_task_arguments(out, r), key=key, pure=False, retries=retries
                )
            )
        completed = as_completed(futures)
        while not completed.is_empty():
            batch = completed.next_batch(block=False)
            if not batch:
                book.refresh()
                time.sleep(0.2)
                continue
            for future in batch:
                r = by_key[future.key]
                if future.status == "finished":
                    book.record(r.id, future.result(), None)
                elif future.status == "error":
                    error = future.exception()
                    book.record(r.id, None, f"{type(error).__name__}: {error}")
                else:
                    book.record(r.id, None, f"the task was {future.status}")
                future.release()
    except BaseException:
        with contextlib.suppress(Exception):
            client.cancel(futures)
        raise
    finally:
        with contextlib.suppress(Exception):
            client.unsubscribe_topic(EVENT_TOPIC)
        for thing in owned:
            with contextlib.suppress(Exception):
                thing.close()


def _connect(scheduler: Any, workers: int | None) -> tuple[Any, list[Any]]:
    """A Client for the cluster that `scheduler` names, and the objects to close after."""
    import dask
    from distributed import Client, LocalCluster

    if scheduler is None:
        n = workers or os.cpu_count() or 1
        # the scheduler's HTTP server binds even without a dashboard: on its default port 8787 a
        # second cluster on the machine (another sweep, a test) makes distributed's fallback
        # leak a socket, so it takes any free port; the dashboard (it needs bokeh) stays off
        with dask.config.set({"distributed.scheduler.allowed-failures": ALLOWED_FAILURES}):
            cluster = LocalCluster(
                n_workers=n,
                threads_per_worker=1,
                processes=True,
                dashboard_address=":0",
                scheduler_kwargs={"dashboard": False},
                silence_logs=logging.ERROR,
            )
        client = Client(cluster)
        return client, [client, cluster]
    if isinstance(scheduler, Client):
        return scheduler, []
    if isinstance(scheduler, str):
        try:
            client = Client(scheduler, timeout=CONNECT_TIMEOUT)
        except (OSError, TimeoutError, ValueError) as e:
            raise StudyError(f"cannot connect to the Dask scheduler at {scheduler} ({e})") from None
        return client, [client]
    if hasattr(scheduler, "scheduler_address"):
        client = Client(scheduler)
        return client, [client]
    raise StudyError(
        f"scheduler = {scheduler!r}: allowed None (a local cluster), 'synchronous', an address "
        "'tcp://host:port', a distributed.Client or a Dask cluster"
    )


def _check_workers(client: Any) -> None:
    """Every connected worker must run this turnover version (a run is a pure function of
    config, seed and code version); another git commit is logged, not refused, since an
    editable install changes commit under a running driver without changing what runs."""
    try:
        identities = client.run(_identity)
    except Exception as e:
        raise StudyError(f"the Dask workers cannot run turnover ({type(e).__name__}: {e})") from e
    mine = _identity()
    for worker, theirs in identities.items():
        if theirs["version"] != mine["version"]:
            raise StudyError(
                f"Dask worker {worker} runs turnover {theirs['version']}, this process "
                f"{mine['version']}: install the same turnover on every worker"
            )
        if theirs["commit"] != mine["commit"]:
            log.warning(
                "Dask worker %s runs turnover from commit %s, this process from %s",
                worker,
                theirs["commit"],
                mine["commit"],
            )


def _identity() -> dict[str, str]:
    return {"version": __version__, "commit": git_commit()}


__all__ = ["SweepInterrupted", "SweepResult", "read_attempts", "run_task", "sweep"]
