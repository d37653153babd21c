"""Progress of one run on stderr: a bar on a terminal, a plain line about once a minute
otherwise (a batch log gets no carriage-return updates).

The time left is estimated from node-steps, not from time units: the engine's cost is
proportional to node-steps (O(N) neighbour search), and the population changes over a run
(the random fill is sparse, so its time units are cheap). The estimate is the node-steps
still to do at the present size (steps left x 2 x cells present) over the node-steps per
second measured so far.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import IO, Any

from tqdm import tqdm

#: The bar appears, and plain lines are written, only for runs longer than this (seconds).
PROGRESS_DELAY = 3.0
#: Seconds between two plain lines when stderr is not a terminal.
LINE_INTERVAL = 60.0


def remaining_seconds(
    elapsed: float, node_steps_done: float, node_steps_left: float
) -> float | None:
    """Seconds left at the measured rate: elapsed x left / done; None before any progress."""
    if elapsed <= 0 or node_steps_done <= 0:
        return None
    return elapsed * max(node_steps_left, 0.0) / node_steps_done


def duration(seconds: float | None) -> str:
    """1:40, 2:03:00; '?' when unknown."""
    if seconds is None or seconds != seconds or seconds in (float("inf"), float("-inf")):
        return "?"
    m, s = divmod(round(seconds), 60)
    h, m = divmod(m, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


def is_terminal(file: Any) -> bool:
    """Whether `file` shows carriage-return updates: a terminal, or a Jupyter kernel's
    stderr (not a tty, but it redraws the bar in place)."""
    if type(file).__module__.startswith("ipykernel."):  # ipykernel.iostream.OutStream
        return True
    try:
        return bool(file.isatty())
    except (AttributeError, ValueError):
        return False


class _Bar(tqdm):
    """tqdm with our own text and time left in its format (tqdm's postfix starts with ', '
    and its time left comes from the rate of time units)."""

    what = ""
    left: float | None = None

    @property
    def format_dict(self) -> dict[str, Any]:
        d = super().format_dict
        d.update(what=self.what, left=duration(self.left))
        return d


class RunProgress:
    """The progress display of one run from `start` to `final` (time units).

    Call `update` after every chunk with the time reached, the cells present, the steps
    left and the node-steps this process has done; `close` at the end. On a terminal it
    draws a bar (after `delay` seconds); otherwise it writes a plain line every `interval`
    seconds and one at the end. `clock` is injectable for tests.
    """

    def __init__(
        self,
        start: float,
        final: float,
        *,
        enabled: bool = True,
        desc: str = "turnover",
        file: IO[str] | None = None,
        clock: Callable[[], float] = time.perf_counter,
        delay: float | None = None,
        interval: float | None = None,
    ) -> None:
        self.start = start
        self.final = final
        self.enabled = enabled
        self.desc = desc
        self.file = sys.stderr if file is None else file
        self.clock = clock
        self.delay = PROGRESS_DELAY if delay is None else delay
        self.interval = LINE_INTERVAL if interval is None else interval
        self.began = clock()
        self.last_line = self.began
        self.lines = 0
        self.what = ""
        self.left: float | None = None
        self.bar: _Bar | None = None
        if enabled and is_terminal(self.file):
            self.bar = _Bar(
                total=round(final - start, 6),
                delay=self.delay,
                unit="t",
                desc=desc,
                file=self.file,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {what} [{elapsed}<{left}]",
                dynamic_ncols=True,
            )

    def update(self, t: float, cells: int, steps_left: int, node_steps: int) -> None:
        if not self.enabled:
            return
        elapsed = self.clock() - self.began
        self.left = remaining_seconds(elapsed, node_steps, 2 * cells * steps_left)
        speed = node_steps / elapsed if elapsed > 0 else 0.0
        self.what = f"t = {t:.1f} / {self.final:g}, {cells} cells, {speed:.3g} node-steps/s"
        if self.bar is not None:
            self.bar.what, self.bar.left = self.what, self.left
            self.bar.update(round(t - self.start, 6) - self.bar.n)
        elif elapsed >= self.delay and self.clock() - self.last_line >= self.interval:
            self.line(elapsed)

    def line(self, elapsed: float, end: str | None = None) -> None:
        rest = f"~{duration(self.left)} left" if end is None else end
        self.file.write(f"{self.desc}: {self.what}, {duration(elapsed)} elapsed, {rest}\n")
        self.file.flush()
        self.last_line = self.clock()
        self.lines += 1

    def close(self, finished: bool = True) -> None:
        if self.bar is not None:
            self.bar.close()
        elif self.enabled and self.what and self.clock() - self.began >= self.delay:
            self.line(self.clock() - self.began, "done" if finished else "stopped")

    def __enter__(self) -> RunProgress:
        return self

    def __exit__(self, kind: object, *exc: object) -> None:
        self.close(finished=kind is None)
