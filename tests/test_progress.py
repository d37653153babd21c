"""turnover._progress: the run's progress display (issue 17, item 2)."""

from __future__ import annotations

import io

import pytest

import turnover
from conftest import TINY_TOML
from turnover import _progress
from turnover._progress import RunProgress, duration, remaining_seconds


class FakeClock:
    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_remaining_time_comes_from_node_steps_not_time_units():
    """A run from t = -100 to 100 (dt = 0.01): the first 10 time units (1000 steps) with 10
    cells took 1 s on the fake clock; 1000 cells are present now. At the measured rate of
    2e4 node-steps/s the 19000 steps left at 1000 cells take 1900 s; the time units' rate
    (10 per second) would say 19 s."""
    clock = FakeClock()
    progress = RunProgress(-100.0, 100.0, clock=clock, file=io.StringIO(), delay=0.0)
    clock.now = 1.0
    progress.update(-90.0, 1000, 19_000, 2 * 10 * 1000)
    assert progress.left == pytest.approx(1900.0)
    assert remaining_seconds(1.0, 0, 10) is None
    assert duration(1900.0) == "31:40"
    assert duration(7380) == "2:03:00"
    assert duration(None) == "?"


def test_the_bar_on_a_terminal_has_no_stray_comma_and_shows_the_estimate():
    clock, term = FakeClock(), Terminal()
    with RunProgress(-100.0, 100.0, clock=clock, file=term, delay=0.0) as progress:
        clock.now = 1.0
        progress.update(-90.0, 1000, 19_000, 2 * 10 * 1000)
    text = term.getvalue()
    assert "| t = -90.0 / 100, 1000 cells, 2e+04 node-steps/s [" in text
    assert "<31:40]" in text
    assert "| ," not in text


def test_a_log_gets_a_plain_line_about_once_a_minute():
    """Not a terminal (a batch log): no carriage returns, one line per minute and one at the
    end, for 10 minutes of updates every 10 s."""
    clock, log = FakeClock(), io.StringIO()
    with RunProgress(0.0, 600.0, clock=clock, file=log) as progress:
        for second in range(10, 601, 10):
            clock.now = float(second)
            progress.update(float(second), 50, 600 - second, 100 * second)
    text = log.getvalue()
    assert "\r" not in text
    lines = text.splitlines()
    assert len(lines) == 11
    assert lines[0] == (
        "turnover: t = 60.0 / 600, 50 cells, 100 node-steps/s, 1:00 elapsed, ~9:00 left"
    )
    assert lines[-1].endswith("10:00 elapsed, done")


def test_a_short_run_writes_nothing_to_a_log():
    clock, log = FakeClock(), io.StringIO()
    with RunProgress(0.0, 1.0, clock=clock, file=log) as progress:
        clock.now = 1.0
        progress.update(1.0, 5, 0, 10)
    assert log.getvalue() == ""


def test_a_run_into_a_log_writes_plain_lines(tmp_path, capsys, monkeypatch):
    """turnover.run with stderr captured (not a terminal): plain lines, no carriage-return
    updates, no postfix comma."""
    config = tmp_path / "tiny.toml"
    config.write_text(TINY_TOML)
    monkeypatch.setattr(_progress, "PROGRESS_DELAY", 0.0)
    monkeypatch.setattr(_progress, "LINE_INTERVAL", 0.0)
    turnover.run(config, tmp_path / "run", progress=True)
    err = capsys.readouterr().err
    assert "\r" not in err
    assert ", t =" not in err
    lines = err.splitlines()
    assert len(lines) > 10
    assert lines[0].startswith("turnover: t = -")
    assert " cells, " in lines[0]
    assert " left" in lines[0]
    assert lines[-1].startswith("turnover: t = 10.0 / 10, ")
    assert lines[-1].endswith(", done")
