"""turnover.run: the run directory, the observation grid, refusals, and resume after a kill
giving the same values as an uninterrupted run (issue 3, Files)."""

from __future__ import annotations

import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import gsd.hoomd
import numpy as np
import pytest

import turnover
from conftest import TINY_TOML, assert_datasets_equal, assert_trajectories_equal
from turnover import Config, RunDirectoryError, read_frame
from turnover.io.observables import read_observables
from turnover.io.trajectory import frame_steps

FILES = {"config.toml", "observables.nc", "trajectory.gsd", "checkpoint.ckpt", "status.json"}


@pytest.fixture(scope="module")
def tiny_toml(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("config") / "tiny.toml"
    path.write_text(TINY_TOML)
    return path


@pytest.fixture(scope="module")
def reference(tmp_path_factory, tiny_toml) -> Path:
    """The tiny run, uninterrupted."""
    out = tmp_path_factory.mktemp("reference") / "run"
    assert turnover.run(tiny_toml, out, progress=False) == out
    return out


def assert_runs_equal(a: Path, b: Path) -> None:
    assert_datasets_equal(
        read_observables(a / "observables.nc"), read_observables(b / "observables.nc")
    )
    assert_trajectories_equal(a / "trajectory.gsd", b / "trajectory.gsd")
    assert Config.from_toml(a / "config.toml") == Config.from_toml(b / "config.toml")
    status = json.loads((b / "status.json").read_text())
    assert status["state"] == "finished"
    assert status == {**json.loads((a / "status.json").read_text()), **_volatile(status)}


def _volatile(status: dict) -> dict:
    return {k: status[k] for k in ("updated", "pid", "host")}


def test_run_directory_layout(reference):
    assert {p.name for p in reference.iterdir()} == FILES
    cfg = Config.from_toml(reference / "config.toml")
    assert cfg == Config.from_toml_text(TINY_TOML)
    status = json.loads((reference / "status.json").read_text())
    assert status["format"] == "turnover-run"
    assert status["state"] == "finished"
    assert status["time"] == pytest.approx(10.0)
    assert status["step"] == round(20.0 / cfg.dt)  # t = -10 to 10
    assert status["start_time"] == -10.0
    assert status["final_time"] == 10.0
    assert status["seed"] == 4
    assert status["observations"] == 21
    assert status["frames"] == 11
    assert status["turnover_version"] == turnover.__version__
    sim = turnover.Simulation.load_checkpoint(reference / "checkpoint.ckpt")
    assert sim.step == status["step"]
    assert sim.seed == 4


def test_observations_and_frames_lie_on_the_grid(reference):
    """t = k every from the fill at t = -10 (t < 0 included), frames every 2."""
    ds = read_observables(reference / "observables.nc")
    per_unit = round(1.0 / Config.from_toml(reference / "config.toml").dt)
    np.testing.assert_allclose(ds.time, np.arange(-10.0, 10.1, 1.0), atol=1e-9)
    np.testing.assert_array_equal(ds.step, np.arange(0, 20 * per_unit + 1, per_unit))
    np.testing.assert_array_equal(
        frame_steps(reference / "trajectory.gsd"), np.arange(0, 20 * per_unit + 1, 2 * per_unit)
    )
    assert ds.attrs["seed"] == 4
    assert Config.from_toml_text(ds.attrs["config"]) == Config.from_toml(reference / "config.toml")


def test_counts_in_the_file_equal_the_cells_of_the_frames(reference):
    ds = read_observables(reference / "observables.nc")
    with gsd.hoomd.open(reference / "trajectory.gsd") as traj:
        count = len(traj)
    for i in range(count):
        st = read_frame(reference / "trajectory.gsd", i)
        at = ds.sel(time=st.time)
        np.testing.assert_array_equal(at.count_alive, np.bincount(st.clone[st.alive], minlength=2))
        np.testing.assert_array_equal(at.count_dead, np.bincount(st.clone[~st.alive], minlength=2))
        assert int(at.count_total.sum()) == len(st)


def test_an_existing_directory_is_refused_and_overwrite_reruns_identically(
    tmp_path, tiny_toml, reference, capsys, monkeypatch
):
    out = tmp_path / "run"
    out.mkdir()
    (out / "notes.txt").write_text("keep")
    with pytest.raises(RunDirectoryError, match=r"not empty.*--overwrite"):
        turnover.run(tiny_toml, out)
    assert [p.name for p in out.iterdir()] == ["notes.txt"]
    shutil.copytree(reference, out, dirs_exist_ok=True)
    (out / "observables.nc").write_bytes(b"junk")
    with pytest.raises(RunDirectoryError, match="not empty"):
        turnover.run(tiny_toml, out)
    # overwrite replaces the run files (and leaves others); the progress bar shows
    monkeypatch.setattr(turnover._progress, "PROGRESS_DELAY", 0.0)
    turnover.run(tiny_toml, out, overwrite=True, progress=True)
    assert "cells" in capsys.readouterr().err
    assert (out / "notes.txt").read_text() == "keep"
    assert_runs_equal(reference, out)
    # a config that cannot start deletes nothing
    crowded = Config.from_toml(tiny_toml).with_values({"init.density": 0.9})
    with pytest.raises(turnover.ConfigError, match=r"init\.density"):
        turnover.run(crowded, out, overwrite=True)
    assert_runs_equal(reference, out)


def test_resume_refuses_another_config_seed_or_directory(tmp_path, tiny_toml, reference):
    out = tmp_path / "run"
    shutil.copytree(reference, out)
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    other = Config.from_toml(tiny_toml).with_values(
        {"model.growth_rate": 0.2, "clones.1.degradation_factor": 5.0, "threads": 2}
    )
    with pytest.raises(RunDirectoryError) as e:
        turnover.run(other, out, resume=True)
    assert "clones.1.degradation_factor, model.growth_rate;" in str(e.value)
    assert "threads" not in str(e.value)  # the thread count may differ
    with pytest.raises(RunDirectoryError, match="seed 4, not 5"):
        turnover.run(tiny_toml, out, seed=5, resume=True)
    with pytest.raises(RunDirectoryError, match="before the time the run has reached"):
        turnover.run(tiny_toml, out, resume=True, final_time=5.0)
    with pytest.raises(turnover.ConfigError, match="exclude each other"):
        turnover.run(tiny_toml, out, resume=True, overwrite=True)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    (out / "trajectory.gsd").write_bytes(before["trajectory.gsd"][:1000])  # damaged
    with pytest.raises(RunDirectoryError, match=r"trajectory.gsd: cannot be read"):
        turnover.run(tiny_toml, out, resume=True, final_time=12.0)
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "data.csv").write_text("1,2\n")
    with pytest.raises(RunDirectoryError, match="not a turnover run directory"):
        turnover.run(tiny_toml, foreign, resume=True)
    (foreign / "status.json").write_text('{"state": "finished"}')
    with pytest.raises(RunDirectoryError, match="not a turnover run directory"):
        turnover.run(tiny_toml, foreign, resume=True)


def test_resume_of_a_finished_run_changes_nothing(tmp_path, reference):
    out = tmp_path / "run"
    shutil.copytree(reference, out)
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    turnover.run(None, out, resume=True, progress=False)  # config None: the run's own
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_resume_drops_what_is_newer_than_the_checkpoint(tmp_path, tiny_toml, reference):
    """A kill after the GSD flush and the observables rewrite, before the checkpoint: the
    files hold more than the checkpoint; resume drops it and recomputes it identically."""
    early = tmp_path / "early"
    turnover.run(tiny_toml, early, final_time=-2.0, progress=False)
    out = tmp_path / "run"
    shutil.copytree(reference, out)
    shutil.copy(early / "checkpoint.ckpt", out / "checkpoint.ckpt")
    status = json.loads((out / "status.json").read_text())
    (out / "status.json").write_text(json.dumps({**status, "state": "running", "pid": -1}))
    (out / ".observables.nc.abc.tmp").write_bytes(b"partial")  # a write cut short
    turnover.run(tiny_toml, out, resume=True, progress=False)
    assert {p.name for p in out.iterdir()} == FILES
    assert_runs_equal(reference, out)


def test_extending_a_finished_run_equals_running_to_the_later_time(tmp_path, tiny_toml, reference):
    longer = tmp_path / "longer"
    turnover.run(tiny_toml, longer, final_time=13.0, progress=False)
    out = tmp_path / "run"
    shutil.copytree(reference, out)
    turnover.run(tiny_toml, out, resume=True, final_time=13.0, progress=False)
    assert Config.from_toml(out / "config.toml").run["final_time"] == 13.0
    assert_runs_equal(longer, out)
    assert read_observables(out / "observables.nc").sizes["time"] == 24


class Recorder:
    """A user's writer: the times it wrote at, and the calls to flush and close."""

    def __init__(self, period: float) -> None:
        self.trigger = turnover.triggers.Periodic(period)
        self.calls: list[tuple[str, float]] = []

    def write(self, sim: turnover.Simulation) -> None:
        self.calls.append(("write", round(sim.time, 6)))

    def flush(self) -> None:
        self.calls.append(("flush", 0.0))

    def close(self) -> None:
        self.calls.append(("close", 0.0))


def test_a_users_writer_runs_with_the_run_and_leaves_its_files_alone(
    tmp_path, tiny_toml, reference
):
    recorder = Recorder(5.0)
    out = turnover.run(tiny_toml, tmp_path / "run", progress=False, writers=[recorder])
    assert_runs_equal(reference, out)
    writes = [t for what, t in recorder.calls if what == "write"]
    assert writes == [-10.0, -5.0, 0.0, 5.0, 10.0]  # the first state, then its grid
    # flushed before each checkpoint (the first state, t = -8, -4, ..., 8, the end)
    assert [what for what, _ in recorder.calls].count("flush") == 7
    assert recorder.calls[-1] == ("close", 0.0)


def test_interrupt_then_resume_equals_an_uninterrupted_run(
    tmp_path, tiny_toml, reference, monkeypatch
):
    calls = 0
    observe = turnover.Simulation.observe

    def interrupt_at_the_ninth(self):
        nonlocal calls
        calls += 1
        if calls == 9:
            raise KeyboardInterrupt
        return observe(self)

    out = tmp_path / "run"
    monkeypatch.setattr(turnover.Simulation, "observe", interrupt_at_the_ninth)
    with pytest.raises(KeyboardInterrupt):
        turnover.run(tiny_toml, out, progress=False)
    status = json.loads((out / "status.json").read_text())
    assert status["state"] == "interrupted"
    assert status["time"] == pytest.approx(-4.0)  # the last checkpoint
    monkeypatch.setattr(turnover.Simulation, "observe", observe)
    turnover.run(tiny_toml, out, resume=True, progress=False)
    assert_runs_equal(reference, out)


def test_a_disk_run_writes_annuli_and_a_centred_box(tmp_path):
    cfg = Config(
        geometry={"kind": "disk", "radius": 5.0},
        clones=[{"name": "H", "degradation_factor": 2.0}],
        run={"equilibration_time": 4.0, "final_time": 0.0},
        observe={"every": 2.0, "snapshot_every": 4.0, "annulus_count": 4},
    )
    out = turnover.run(cfg, tmp_path / "disk", progress=False)
    ds = read_observables(out / "observables.nc")
    assert dict(ds.sizes) == {
        "time": 3,
        "clone": 1,
        "clone_other": 1,
        "i": 2,
        "j": 2,
        "annulus": 4,
        "region": 2,
    }
    assert list(ds.region.values) == ["bulk", "wall"]
    with gsd.hoomd.open(out / "trajectory.gsd") as traj:
        assert len(traj) == 2
        np.testing.assert_array_equal(traj[0].configuration.box, [14.0, 14.0, 0, 0, 0, 0])


def start_killable(tiny_toml: Path, out: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "turnover", "run", str(tiny_toml), "--out", str(out), "--quiet"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )


def kill(process: subprocess.Popen) -> None:
    process.send_signal(signal.SIGKILL)
    process.wait(timeout=30)


def test_sigkill_then_resume_gives_the_files_of_an_uninterrupted_run(
    tmp_path, tiny_toml, reference
):
    out = tmp_path / "run"
    process = start_killable(tiny_toml, out)
    deadline = time.monotonic() + 60
    status = {}
    while time.monotonic() < deadline:  # until two checkpoints past the start
        try:
            status = json.loads((out / "status.json").read_text())
        except (FileNotFoundError, json.JSONDecodeError):
            status = {}
        if (status.get("time") or -99) >= -4.0 or process.poll() is not None:
            break
        time.sleep(0.005)
    time.sleep(0.05)
    assert process.poll() is None, "the run ended before it could be killed"
    kill(process)
    assert process.returncode == -signal.SIGKILL
    # what the killed run left is readable
    killed = json.loads((out / "status.json").read_text())
    assert killed["state"] == "running"
    assert killed["time"] < 10.0
    kept = read_observables(out / "observables.nc")
    assert kept.step.values[-1] >= killed["step"]
    assert frame_steps(out / "trajectory.gsd")[-1] >= 0
    turnover.run(None, out, resume=True, progress=False)
    assert_runs_equal(reference, out)


def _default_stop_signals() -> None:
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, signal.SIG_DFL)


@pytest.mark.parametrize(("signum", "code"), [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_sigterm_and_sigint_checkpoint_mark_interrupted_and_say_how_to_continue(
    tmp_path, tiny_toml, reference, signum, code
):
    """Issue 17, item 5: a real process gets the signal (Slurm's time limit sends SIGTERM):
    it finishes its chunk, writes a checkpoint of the state it reached, marks the run
    interrupted, says how to continue and exits 128 + the signal's number."""
    out = tmp_path / "run"
    args = [sys.executable, "-m", "turnover", "run", str(tiny_toml), "--out", str(out)]
    process = subprocess.Popen(
        [*args, "--quiet", "--final-time", "1000"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        # as from a terminal: a shell starts background jobs (a CI script run with &) with
        # SIGINT ignored, and a run leaves an ignored signal ignored (nohup)
        preexec_fn=_default_stop_signals,
    )
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and process.poll() is None:
        try:
            if json.loads((out / "status.json").read_text())["time"] >= -6.0:
                break
        except (FileNotFoundError, json.JSONDecodeError, TypeError):
            pass
        time.sleep(0.005)
    assert process.poll() is None, "the run ended before it got the signal"
    process.send_signal(signum)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == code, stderr
    status = json.loads((out / "status.json").read_text())
    assert status["state"] == "interrupted"
    assert status["stopped_by"] == signal.Signals(signum).name
    assert -6.0 <= status["time"] < 10.0
    sim = turnover.Simulation.load_checkpoint(out / "checkpoint.ckpt")
    assert sim.step == status["step"]  # the checkpoint of the state the run reached
    assert read_observables(out / "observables.nc").step.values[-1] <= sim.step
    assert f"stopped by {signal.Signals(signum).name} at t = " in stderr
    assert f"continue with: turnover run {tiny_toml} --out {out} --resume" in stderr
    assert "Traceback" not in stderr
    turnover.run(None, out, resume=True, final_time=10.0, progress=False)
    assert_runs_equal(reference, out)


@pytest.mark.slow
def test_sigkill_at_twenty_random_moments(tmp_path, tiny_toml, reference):
    rng = random.Random(3)
    for k in range(20):
        out = tmp_path / f"run{k}"
        process = start_killable(tiny_toml, out)
        time.sleep(rng.uniform(0.2, 2.0))
        kill(process)
        turnover.run(tiny_toml, out, resume=True, progress=False)
        assert_runs_equal(reference, out)
    assert not any(p.name.startswith(".") for d in tmp_path.iterdir() for p in d.iterdir())


def test_concurrent_resume_is_refused(tmp_path, reference):
    out = tmp_path / "run"
    shutil.copytree(reference, out)
    status = json.loads((out / "status.json").read_text())
    sleeper = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        status.update(state="running", pid=sleeper.pid)
        (out / "status.json").write_text(json.dumps(status))
        with pytest.raises(RunDirectoryError, match=f"pid {sleeper.pid}"):
            turnover.run(None, out, resume=True)
    finally:
        sleeper.kill()
        sleeper.wait()
    assert os.path.exists(out / "checkpoint.ckpt")


#: Resumes the run directory argv[1] with the first chunk of steps held back by 60 s.
SLOW_RESUME = """\
import sys, time
import turnover
advance = turnover.Simulation.advance
def slow(self, steps, callback=None):
    time.sleep(60)
    advance(self, steps, callback)
turnover.Simulation.advance = slow
turnover.run(None, sys.argv[1], resume=True, final_time=12.0, progress=False)
"""


def test_a_resumed_run_is_marked_in_use_before_its_first_step(tmp_path, reference):
    """Issue 17, item 4: status.json names the resuming process at once, so a second
    --resume of the same directory is refused while the first has not yet checkpointed."""
    out = tmp_path / "run"
    shutil.copytree(reference, out)
    before = json.loads((out / "status.json").read_text())
    (out / "status.json").write_text(json.dumps({**before, "state": "interrupted", "pid": -1}))
    child = subprocess.Popen([sys.executable, "-c", SLOW_RESUME, str(out)])
    try:
        deadline = time.monotonic() + 30
        status = {}
        while time.monotonic() < deadline and child.poll() is None:
            status = json.loads((out / "status.json").read_text())
            if status["pid"] == child.pid:
                break
            time.sleep(0.02)
        assert status["pid"] == child.pid, "the resumed run never marked the directory"
        assert status["state"] == "running"
        assert status["step"] == before["step"]  # no step taken yet
        with pytest.raises(
            RunDirectoryError, match=f"in use by a running turnover process \\(pid {child.pid}\\)"
        ):
            turnover.run(None, out, resume=True, final_time=12.0)
    finally:
        child.kill()
        child.wait()


def test_a_blow_up_saves_the_failing_state_and_says_where(tmp_path):
    import turnover
    from turnover import SimulationError

    cfg = turnover.Config(
        geometry={"kind": "periodic-2d", "size": [6.0, 6.0]},
        clones=[{"name": "A", "degradation_factor": 0.0}],
        dt=0.1,  # far too large: the first crowded step moves nodes by more than a radius
        init={"density": 0.3},
        run={"equilibration_time": 0.0, "final_time": 200.0},
        model={"growth_rate": 1.0},
    )
    with pytest.raises(SimulationError, match=r"failure\.ckpt") as e:
        turnover.run(cfg, tmp_path / "run", progress=False)
    assert "dt = 0.1" in str(e.value)
    failed = turnover.Simulation.load_checkpoint(tmp_path / "run" / "failure.ckpt")
    assert failed.time > 0.0
    status = json.loads((tmp_path / "run" / "status.json").read_text())
    assert status["state"] == "failed"
    assert status["failure_state"] == "failure.ckpt"


def test_extinction_is_reported_once(tmp_path):
    import turnover

    cfg = turnover.Config(
        geometry={"kind": "periodic-1d", "length": 20.0},
        clones=[{"name": "A", "degradation_factor": 0.0}],
        model={"growth_rate": 0.0, "death_rate": 2.0},
        run={"equilibration_time": 0.0, "final_time": 10.0},
        observe={"every": 1.0},
    )
    with pytest.warns(turnover.PopulationWarning, match="died out") as record:
        turnover.run(cfg, tmp_path / "run", progress=False)
    assert len([w for w in record if issubclass(w.category, turnover.PopulationWarning)]) == 1


def _blowing_up(final_time: float = 4.0) -> Config:
    """dt = 0.1 is far too large: the run fails at step 2 (t = 0.2), after its first
    checkpoint (t = 0); dt = 0.005 runs through."""
    return Config(
        geometry={"kind": "periodic-2d", "size": [6.0, 6.0]},
        clones=[{"name": "A", "degradation_factor": 0.0}],
        dt=0.1,
        init={"density": 0.3},
        run={"equilibration_time": 0.0, "final_time": final_time},
        model={"growth_rate": 1.0},
        observe={"every": 1.0, "snapshot_every": 1.0, "checkpoint_every": 2.0},
    )


def test_a_failed_run_resumes_with_a_smaller_dt_from_its_last_good_checkpoint(tmp_path):
    """Issue 17, item 6: resuming a failed run as it is fails at the same step; `describe`
    says what helps; with a smaller dt it continues from the last good checkpoint, and
    status.json and observables.nc record the change."""
    from turnover.runner import describe

    out, cfg = tmp_path / "run", _blowing_up()
    with pytest.raises(turnover.SimulationError, match=r"^step 2 \(t = 0\.200000\)"):
        turnover.run(cfg, out, progress=False)
    with pytest.raises(turnover.SimulationError, match=r"^step 2 \(t = 0\.200000\)"):
        turnover.run(cfg, out, resume=True, progress=False)
    info = describe(out)
    assert info["status"]["state"] == "failed"
    assert info["recovery"].startswith("resume with a smaller dt (now 0.1): --resume --set dt=0.05")
    turnover.run(cfg.with_values({"dt": 0.005}), out, resume=True, progress=False)
    status = json.loads((out / "status.json").read_text())
    assert status["state"] == "finished"
    assert status["time"] == pytest.approx(4.0)
    assert status["step"] == 800  # 4 / 0.005 after the checkpoint at step 0
    [change] = status["resumes"]
    assert change["changed"] == {"dt": [0.1, 0.005]}
    assert change["after"] == "failed"
    assert change["error"].startswith("step 2 (t = 0.200000)")
    assert change["time"] == 0.0
    assert Config.from_toml(out / "config.toml").dt == 0.005
    ds = read_observables(out / "observables.nc")
    np.testing.assert_allclose(ds["time"].values, [0.0, 1.0, 2.0, 3.0, 4.0])
    np.testing.assert_array_equal(ds["step"].values, [0, 200, 400, 600, 800])
    assert json.loads(ds.attrs["resumes"]) == status["resumes"]
    np.testing.assert_array_equal(frame_steps(out / "trajectory.gsd"), [0, 200, 400, 600, 800])
    # a later resume with the new dt needs no change: it continues the restarted engine
    turnover.run(cfg.with_values({"dt": 0.005}), out, resume=True, final_time=5.0, progress=False)
    again = json.loads((out / "status.json").read_text())
    assert again["step"] == 1000
    assert again["resumes"] == status["resumes"]


def test_a_resume_changes_only_the_listed_keys(tmp_path):
    out, cfg = tmp_path / "run", _blowing_up()
    with pytest.raises(turnover.SimulationError):
        turnover.run(cfg, out, progress=False)
    other = cfg.with_values({"dt": 0.005, "model.growth_rate": 0.5})
    with pytest.raises(RunDirectoryError) as e:
        turnover.run(other, out, resume=True, progress=False)
    assert "differs from the run's config.toml in model.growth_rate; " in str(e.value)
    assert "(only dt, neighbors.skin, observe.checkpoint_every, run.max_cells may change)" in str(
        e.value
    )
    assert json.loads((out / "status.json").read_text())["state"] == "failed"


def test_a_run_over_max_cells_resumes_with_a_higher_limit(tmp_path, tiny_toml):
    """The tiny run has 14 cells at t = 4 and 16 at t = 6: with run.max_cells = 15 it fails
    between, after its checkpoint at t = 4; `describe` says to raise the limit."""
    from turnover.runner import describe

    out = tmp_path / "run"
    cfg = Config.from_toml(tiny_toml).with_values({"run.max_cells": 15})
    with pytest.raises(turnover.SimulationError, match=r"exceed run\.max_cells = 15"):
        turnover.run(cfg, out, progress=False)
    assert describe(out)["recovery"].startswith("raise run.max_cells (now 15)")
    turnover.run(cfg.with_values({"run.max_cells": 1000}), out, resume=True, progress=False)
    status = json.loads((out / "status.json").read_text())
    assert status["state"] == "finished"
    assert status["resumes"][0]["changed"] == {"run.max_cells": [15, 1000]}
    assert status["resumes"][0]["time"] == pytest.approx(4.0)
    ds = read_observables(out / "observables.nc")
    np.testing.assert_allclose(ds["time"].values, np.arange(-10.0, 10.5, 1.0))
    assert np.all(np.diff(ds["step"].values) == 500)


def test_a_run_from_a_checkpoint_or_a_frame_of_another_run(tmp_path, tiny_toml, reference):
    """`start_from` (`turnover run NEW.toml --from ...`): a full run directory that starts
    at the saved state with the new parameters and names its source."""
    new = Config.from_toml(tiny_toml).with_values(
        {"model.growth_rate": 0.2, "run.final_time": 16.0, "run.seed": 9}
    )
    # the reference run's last checkpoint (t = 10)
    out = turnover.run(new, tmp_path / "from-ckpt", start_from=reference, progress=False)
    status = json.loads((out / "status.json").read_text())
    assert status["state"] == "finished"
    assert status["start_time"] == pytest.approx(10.0)
    origin = status["started_from"]
    assert origin["source"] == str(reference)
    assert origin["file"] == str((reference / "checkpoint.ckpt").resolve())
    assert origin["time"] == pytest.approx(10.0)
    assert origin["seed"] == 4
    ds = read_observables(out / "observables.nc")
    np.testing.assert_allclose(ds["time"].values, np.arange(10.0, 16.5, 1.0))
    assert json.loads(ds.attrs["started_from"]) == origin
    assert Config.from_toml(out / "config.toml").model["growth_rate"] == 0.2
    first = read_frame(out / "trajectory.gsd", 0)
    source = turnover.Simulation.load_checkpoint(reference / "checkpoint.ckpt").state()
    np.testing.assert_array_equal(first.center, source.center)
    np.testing.assert_array_equal(first.id, source.id)
    # frame 3 of its trajectory (t = -4)
    gsd_path = reference / "trajectory.gsd"
    framed = turnover.run(new, tmp_path / "from-frame", start_from=f"{gsd_path}:3", progress=False)
    origin = json.loads((framed / "status.json").read_text())["started_from"]
    assert origin["frame"] == 3
    assert origin["time"] == pytest.approx(-4.0)
    np.testing.assert_array_equal(
        read_frame(framed / "trajectory.gsd", 0).center, read_frame(gsd_path, 3).center
    )
    # resuming names the same source, or none; another source is refused
    turnover.run(
        new, framed, resume=True, final_time=17.0, start_from=f"{gsd_path}:3", progress=False
    )
    assert json.loads((framed / "status.json").read_text())["started_from"] == origin
    with pytest.raises(RunDirectoryError, match="did not start from"):
        turnover.run(new, framed, resume=True, start_from=f"{gsd_path}:2", progress=False)
    for bad, message in [
        (f"{gsd_path}:x", "the frame must be an integer"),
        (f"{gsd_path}:99", "cannot be read"),
        (tmp_path / "nowhere", "no such file or directory"),
        (tmp_path, "no checkpoint.ckpt in that directory"),
    ]:
        with pytest.raises(RunDirectoryError, match=message):
            turnover.run(new, tmp_path / "bad", start_from=bad, progress=False)
    with pytest.raises(turnover.ConfigError, match="needs a later final time"):
        turnover.run(new, tmp_path / "bad", start_from=reference, final_time=8.0, progress=False)
    assert not (tmp_path / "bad").exists()
