"""turnover.sweep and turnover.load_study: a study on Dask gives the same runs as run one after
the other, the index and its digests, resume after a killed driver or a killed worker, the run
locks, and the stacked lazy Dataset (issue 4)."""

from __future__ import annotations

import contextlib
import json
import os
import random
import re
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
import warnings
from pathlib import Path

import dask.array
import numpy as np
import pytest
from click.testing import CliRunner

import turnover
from conftest import BLOWING_UP
from turnover import Study, StudyError
from turnover.cli import main
from turnover.io.observables import read_observables
from turnover.io.study_dir import FileLock, read_attempts, read_index, sha256_file
from turnover.study import realisation_seed
from turnover.sweep import Estimate, sweep

#: Two pairs x 2 realisations and two homeostasis runs in a 6 x 6 box, t = -2 to 3: about
#: 0.3 s per run.
TINY_STUDY = """\
dt = 0.001

[study]
name = "tiny"
seed = 11
degradation_factors = [20, 0]
pairs = [[20, 0], [0, 0]]
realisations = 2
homeostasis = true

[geometry]
kind = "periodic-2d"
size = [6.0, 6.0]

[run]
equilibration_time = 2.0
final_time = 3.0

[observe]
every = 1.0
checkpoint_every = 2.0
"""

#: Runs of a few seconds with a checkpoint every time unit, so that a kill lands mid-run:
#: 3 pairs x 2 realisations in an 8 x 8 box, t = -4 to 8.
KILL_STUDY = """\
dt = 0.001

[study]
name = "kill"
seed = 5
pairs = [[20, 0], [2, -20], [0, 0]]
realisations = 2

[geometry]
kind = "periodic-2d"
size = [8.0, 8.0]

[run]
equilibration_time = 4.0
final_time = 8.0

[observe]
every = 1.0
checkpoint_every = 1.0
"""


#: One pair, a sweep over dt: the run at dt = 0.1 blows up (SimulationError).
#: The BLOWING_UP box at dt = 0.001 (finishes) and 0.1 (fails).
FAILING_STUDY = f"""\
[study]
seed = 3
pairs = [[20, 0]]
realisations = 1

[sweep]
dt = [0.001, 0.1]

{BLOWING_UP}final_time = 5.0
"""


def write(tmp_path_factory, name: str, text: str) -> Path:
    path = tmp_path_factory.mktemp("studies") / f"{name}.toml"
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def tiny_toml(tmp_path_factory) -> Path:
    return write(tmp_path_factory, "tiny", TINY_STUDY)


@pytest.fixture(scope="module")
def sequential(tmp_path_factory, tiny_toml) -> Path:
    """The tiny study run one realisation after the other, in this process."""
    out = tmp_path_factory.mktemp("sequential") / "study"
    result = sweep(tiny_toml, out, scheduler="synchronous", progress=False)
    assert result.failed == {}
    assert (result.total, result.finished, result.computed, result.skipped) == (6, 6, 6, 0)
    return out


@pytest.fixture(scope="module")
def local_cluster(tmp_path_factory, tiny_toml) -> Path:
    """The tiny study on a LocalCluster of 2 worker processes."""
    out = tmp_path_factory.mktemp("local") / "study"
    result = sweep(tiny_toml, out, workers=2, progress=False)
    assert result.failed == {}
    assert result.computed == 6
    return out


def identical(x: np.ndarray, y: np.ndarray) -> bool:
    """Bit for bit, NaN equal to NaN."""
    return np.array_equal(x, y, equal_nan=x.dtype.kind in "fc")


def assert_same_runs(a: Path, b: Path, study: Study) -> None:
    """Every variable and coordinate of every run's observables.nc identical bit for bit."""
    for r in study.realisations():
        x = read_observables(a / r.run_dir / "observables.nc")
        y = read_observables(b / r.run_dir / "observables.nc")
        assert set(x.variables) == set(y.variables)
        for name in x.variables:
            assert identical(x[name].values, y[name].values), (r.id, name)
        assert x.attrs["seed"] == y.attrs["seed"] == r.seed
        assert x.attrs["config"] == y.attrs["config"]


def test_a_local_cluster_gives_the_same_runs_as_sequential(sequential, local_cluster, tiny_toml):
    assert_same_runs(sequential, local_cluster, Study.from_toml(tiny_toml))


def test_a_local_cluster_takes_a_free_http_port_beside_one_on_8787():
    """A sweep's local cluster binds its scheduler's HTTP server to a free port, with no dashboard
    and no warning, also while another process holds Dask's default port 8787."""
    from turnover.sweep import _connect

    with contextlib.ExitStack() as stack:
        blocker = stack.enter_context(socket.socket(socket.AF_INET, socket.SOCK_STREAM))
        with contextlib.suppress(OSError):  # taken already: then something else holds it
            blocker.bind(("", 8787))
            blocker.listen()
        stack.enter_context(warnings.catch_warnings())
        warnings.simplefilter("error")
        client, owned = _connect(None, 1)
        for thing in reversed(owned):
            stack.callback(thing.close)
        port = owned[1].scheduler.http_server.port
        assert port not in (0, 8787)
        base = f"http://127.0.0.1:{port}"
        direct = urllib.request.build_opener(urllib.request.ProxyHandler({}))  # no proxy from env
        assert direct.open(f"{base}/health", timeout=10).read() == b"ok"
        with pytest.raises(urllib.error.HTTPError, match="404"):
            direct.open(f"{base}/status", timeout=10)  # the dashboard's page
        assert client.submit(sum, [1, 2]).result() == 3


def test_a_realisation_recomputed_alone_is_the_same(sequential, tiny_toml, tmp_path):
    study = Study.from_toml(tiny_toml)
    study.run_one("H=20,L=0", 1, tmp_path / "alone")
    r = study.realisation("H=20,L=0", 1)
    x = read_observables(sequential / r.run_dir / "observables.nc")
    y = read_observables(tmp_path / "alone" / "observables.nc")
    for name in x.variables:
        assert identical(x[name].values, y[name].values), name
    # and by the command line, from the run directory's own config.toml
    result = CliRunner().invoke(
        main, ["run", str(sequential / r.run_dir / "config.toml"), "--out", str(tmp_path / "cli")]
    )
    assert result.exit_code == 0, result.output
    z = read_observables(tmp_path / "cli" / "observables.nc")
    assert identical(x.fitness.values, z.fitness.values)


def test_the_study_directory_and_its_index(local_cluster, tiny_toml):
    out = local_cluster
    assert (out / "study.toml").read_text() == TINY_STUDY
    index = read_index(out)
    assert index["format"] == "turnover-study"
    assert (index["name"], index["seed"], index["scale"]) == ("tiny", 11, "paper")
    labels = [p["label"] for p in index["points"]]
    assert labels == ["H=20,L=0", "H=0,L=0", "E=20", "E=0"]
    assert len(index["runs"]) == 6
    for run_id, entry in index["runs"].items():
        label, name = run_id.split("/")
        assert entry["dir"] == f"runs/{run_id}"
        assert entry["state"] == "finished"
        assert entry["seed"] == realisation_seed(11, label, int(name[1:]))
        assert entry["sha256"] == sha256_file(out / entry["dir"] / "observables.nc")
        status = json.loads((out / entry["dir"] / "status.json").read_text())
        assert status["state"] == "finished"
        assert status["seed"] == entry["seed"]
        records = read_attempts(out / entry["attempts"])
        assert [r["event"] for r in records] == ["start", "end"]
        assert records[0]["from_step"] is None
        assert records[1]["computed"] is True


def test_resume_skips_finished_runs(local_cluster, tmp_path, tiny_toml):
    out = tmp_path / "study"
    shutil.copytree(local_cluster, out)
    before = {p: p.read_text() for p in (out / "attempts").rglob("*.jsonl")}
    result = sweep(tiny_toml, out, resume=True, scheduler="synchronous", progress=False)
    assert (result.finished, result.computed, result.skipped) == (6, 0, 6)
    assert {p: p.read_text() for p in (out / "attempts").rglob("*.jsonl")} == before


def test_resume_continues_interrupted_and_starts_missing_runs(sequential, tmp_path, tiny_toml):
    """A run without its status (never started) and one stopped at its first checkpoint."""
    out = tmp_path / "study"
    shutil.copytree(sequential, out)
    study = Study.from_toml(tiny_toml)
    missing = study.realisation("H=0,L=0", 0)
    shutil.rmtree(out / missing.run_dir)
    stopped = study.realisation("E=20", 0)
    early = stopped.config().with_values({"run.final_time": 0.0})
    turnover.run(early, out / "x", stopped.seed, progress=False)
    shutil.rmtree(out / stopped.run_dir)
    shutil.move(out / "x", out / stopped.run_dir)
    status = json.loads((out / stopped.run_dir / "status.json").read_text())
    status.update(state="interrupted", final_time=3.0)
    (out / stopped.run_dir / "status.json").write_text(json.dumps(status))
    result = sweep(tiny_toml, out, resume=True, scheduler="synchronous", progress=False)
    assert (result.finished, result.computed, result.skipped) == (6, 2, 4)
    assert_same_runs(sequential, out, study)
    starts = [r for r in read_attempts(out / "attempts/E=20/r0000.jsonl") if r["event"] == "start"]
    assert starts[-1]["from_step"] == 2000  # continued from its checkpoint at t = 0


def test_a_new_study_needs_an_empty_directory(local_cluster, tiny_toml, tmp_path):
    with pytest.raises(StudyError, match=r"holds a study already.*--resume"):
        sweep(tiny_toml, local_cluster, scheduler="synchronous", progress=False)
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "notes.txt").write_text("mine")
    for resume in (False, True):
        with pytest.raises(StudyError, match=r"is not empty .*notes\.txt.* holds no study"):
            sweep(tiny_toml, tmp_path / "other", resume=resume, progress=False)


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("seed = 11", "seed = 12", "study.seed = 11, not 12"),
        ("final_time = 3.0", "final_time = 2.0", "runs to t = 3; a study resumed with run."),
        ("size = [6.0, 6.0]", "size = [7.0, 7.0]", "differs in geometry.size"),
        ("pairs = [[20, 0], [0, 0]]", "pairs = [[20, 0]]", "state point H=0,L=0, which this"),
        (
            "[geometry]",
            "[scale.quick]\nrun.final_time = 3.0\n\n[geometry]\n",
            "at scale 'paper', not 'quick'; resume with --scale paper",
        ),
    ],
)
def test_resume_refuses_another_study(local_cluster, tmp_path, old, new, message):
    other = tmp_path / "other.toml"
    other.write_text(TINY_STUDY.replace(old, new))
    scale = "quick" if "[scale.quick]" in new else None
    with pytest.raises(StudyError, match=re.escape(message)):
        sweep(other, local_cluster, resume=True, scheduler="synchronous", scale=scale)


def test_a_balanced_study_starts_its_runs_round_by_round(tmp_path, tiny_toml, monkeypatch):
    started = []

    def record(*, run_id: str, **_: object) -> dict:
        started.append(run_id)
        raise RuntimeError("not run")

    monkeypatch.setattr(sys.modules["turnover.sweep"], "run_task", record)
    balanced = tmp_path / "balanced.toml"
    balanced.write_text(
        TINY_STUDY.replace("homeostasis = true\n", 'homeostasis = true\norder = "balanced"\n')
    )
    sweep(balanced, tmp_path / "study", scheduler="synchronous", progress=False)
    assert started == [
        "H=20,L=0/r0000",
        "H=0,L=0/r0000",
        "E=20/r0000",
        "E=0/r0000",
        "H=20,L=0/r0001",
        "H=0,L=0/r0001",
    ]


def test_resume_may_add_realisations(sequential, tmp_path, tiny_toml):
    out = tmp_path / "study"
    shutil.copytree(sequential, out)
    more = tmp_path / "more.toml"
    more.write_text(TINY_STUDY.replace("realisations = 2", "realisations = 3"))
    result = sweep(more, out, resume=True, scheduler="synchronous", progress=False)
    assert (result.total, result.computed, result.skipped) == (8, 2, 6)
    assert read_index(out)["runs"]["H=0,L=0/r0002"]["state"] == "finished"
    assert (out / "study.toml").read_text() == more.read_text()


def test_a_changed_result_is_not_taken_as_finished(local_cluster, tmp_path, tiny_toml):
    out = tmp_path / "study"
    shutil.copytree(local_cluster, out)
    with open(out / "runs/E=0/r0000/observables.nc", "ab") as f:
        f.write(b"\0")
    with pytest.raises(StudyError, match=r"E=0/r0000/observables\.nc: its SHA-256"):
        sweep(tiny_toml, out, resume=True, scheduler="synchronous", progress=False)


def test_one_driver_per_study_directory(local_cluster, tiny_toml):
    lock = FileLock(local_cluster / ".sweep.lock")
    lock.acquire()
    try:
        lock.log({"event": "start", "pid": 4242, "host": "elsewhere", "time": "now"})
        with pytest.raises(StudyError, match=r"another sweep is running in it \(pid 4242"):
            sweep(tiny_toml, local_cluster, resume=True, progress=False)
    finally:
        lock.release()


def test_a_locked_run_waits_for_its_holder(sequential, tmp_path, tiny_toml):
    """A task whose run another process still writes (e.g. a worker that outlived a killed
    driver) waits until the lock is released, then computes the run once."""
    out = tmp_path / "study"
    shutil.copytree(sequential, out)
    shutil.rmtree(out / "runs/H=20,L=0/r0000")
    (out / "attempts/H=20,L=0/r0000.jsonl").unlink()
    lock = FileLock(out / "attempts/H=20,L=0/r0000.jsonl")
    lock.acquire()
    results = {}
    thread = threading.Thread(
        target=lambda: results.setdefault(
            "r", sweep(tiny_toml, out, resume=True, scheduler="synchronous", progress=False)
        )
    )
    thread.start()
    time.sleep(1.5)
    assert thread.is_alive()
    assert not (out / "runs/H=20,L=0/r0000").exists()  # the first run waits for the lock
    lock.release()
    thread.join(60)
    assert (results["r"].computed, results["r"].skipped) == (1, 5)
    records = read_attempts(out / "attempts/H=20,L=0/r0000.jsonl")
    assert [r["event"] for r in records] == ["start", "end"]
    assert records[0]["waited_s"] > 1.0


def test_a_failing_run_is_recorded_and_the_others_go_on(tmp_path):
    """dt = 0.1 blows up at the first crowded step (as in test_runner); dt = 0.001 does not."""
    path = tmp_path / "failing.toml"
    path.write_text(FAILING_STUDY)
    out = tmp_path / "study"
    result = CliRunner().invoke(
        main, ["sweep", str(path), "--out", str(out), "--scheduler", "synchronous", "--quiet"]
    )
    assert result.exit_code == 1
    lines = result.output.strip().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("Error: 1 of 2 runs failed (first: H=20,L=0,dt=0.1/r0000: ")
    assert "SimulationError" in lines[0]
    assert "--resume" in lines[0]
    index = read_index(out)
    assert index["runs"]["H=20,L=0,dt=0.001/r0000"]["state"] == "finished"
    failed = index["runs"]["H=20,L=0,dt=0.1/r0000"]
    assert failed["state"] == "failed"
    assert "SimulationError" in failed["error"]


def test_load_study_stacks_runs_lazily(local_cluster, tiny_toml):
    study = Study.from_toml(tiny_toml)
    ds = turnover.load_study(local_cluster)
    assert ds.attrs["kind"] == "competition"
    assert ds.attrs["study"] == "tiny"
    assert dict(ds.sizes) == {
        "point": 2,
        "realisation": 2,
        "time": 6,
        "clone": 2,
        "clone_other": 2,
        "i": 2,
        "j": 2,
    }
    assert ds.fitness.dims == ("point", "realisation", "time", "clone")
    assert isinstance(ds.fitness.data, dask.array.Array)
    assert isinstance(ds.count_total.data, dask.array.Array)
    assert list(ds.point.values) == ["H=20,L=0", "H=0,L=0"]
    assert list(ds.E_H.values) == [20.0, 0.0]
    assert list(ds.E_L.values) == [0.0, 0.0]
    assert ds.degradation_factor.sel(point="H=20,L=0").values.tolist() == [20.0, 0.0]
    assert ds.finished.values.all()
    r = study.realisation("H=0,L=0", 1)
    assert ds.seed.sel(point=r.point.label, realisation=1) == r.seed
    one = read_observables(local_cluster / r.run_dir / "observables.nc")
    loaded = ds.sel(point=r.point.label, realisation=1).compute()
    for name in one.data_vars:
        assert identical(loaded[name].values, one[name].values), name
    mean = ds.fitness.sel(clone="H").isel(time=-1).mean("realisation").compute()
    assert mean.dims == ("point",)

    h = turnover.load_study(local_cluster, "homeostasis")
    assert dict(h.sizes)["point"] == 2
    assert dict(h.sizes)["clone"] == 1
    assert list(h.E.values) == [20.0, 0.0]
    assert list(h.clone.values) == ["A"]


def test_load_study_of_an_incomplete_study(local_cluster, tmp_path):
    out = tmp_path / "study"
    shutil.copytree(local_cluster, out)
    shutil.rmtree(out / "runs/H=0,L=0/r0001")
    with pytest.raises(StudyError, match="1 of 4 competition runs have not finished"):
        turnover.load_study(out)
    ds = turnover.load_study(out, incomplete=True)
    assert ds.finished.values.tolist() == [[True, True], [True, False]]
    assert np.isnan(ds.count_total.sel(point="H=0,L=0", realisation=1).values).all()
    assert not np.isnan(ds.count_total.sel(point="H=0,L=0", realisation=0).values).any()
    with pytest.raises(StudyError, match="kind = 'pairs'"):
        turnover.load_study(out, "pairs")
    with pytest.raises(StudyError, match="not a turnover study directory"):
        turnover.load_study(tmp_path)


def test_load_study_aligns_state_points_of_different_lengths(tmp_path):
    text = (
        TINY_STUDY.replace("homeostasis = true", "homeostasis = false")
        .replace("realisations = 2", "realisations = 1")
        .replace("[geometry]", "[sweep]\nrun.final_time = [3.0, 1.0]\n\n[geometry]")
    )
    path = tmp_path / "lengths.toml"
    path.write_text(text)
    out = tmp_path / "study"
    assert sweep(path, out, scheduler="synchronous", progress=False).failed == {}
    ds = turnover.load_study(out)
    assert ds.sizes["point"] == 4
    assert ds.time.values.tolist() == [-2.0, -1.0, 0.0, 1.0, 2.0, 3.0]
    assert ds["run.final_time"].values.tolist() == [3.0, 1.0, 3.0, 1.0]
    short = ds.count_total.sel(point="H=20,L=0,run.final_time=1").compute()
    assert np.isnan(short.sel(time=[2.0, 3.0])).all()
    assert not np.isnan(short.sel(time=[-2.0, 1.0])).any()
    run = read_observables(out / "runs/H=20,L=0,run.final_time=1/r0000/observables.nc")
    assert identical(short.isel(realisation=0, time=slice(0, 4)).values, run.count_total.values)
    assert ds.step.dims == ("point", "time")
    assert ds.step.sel(point="H=20,L=0,run.final_time=1").values.tolist()[-1] == -1


def test_load_study_of_runs_from_versions_with_other_observables(local_cluster, tmp_path):
    """A study grown over versions: runs without a (newer) observable stack with NaN there,
    also when the first state point is the older one (the coordinates come from all)."""
    out = tmp_path / "study"
    shutil.copytree(local_cluster, out)
    older = [out / f"runs/H=20,L=0/r000{r}/observables.nc" for r in (0, 1)]
    for path in older:
        ds = read_observables(path).drop_vars(["contacts", "interface_per_cell", "clone_other"])
        path.unlink()
        ds.to_netcdf(path, engine="h5netcdf")
    ds = turnover.load_study(out)
    assert ds.point.values.tolist()[0] == "H=20,L=0"
    old, new = ds.sel(point="H=20,L=0"), ds.sel(point="H=0,L=0")
    assert np.isnan(old.interface_per_cell.values).all()
    assert np.isnan(old.contacts.values).all()
    assert not np.isnan(new.interface_per_cell.values).any()
    assert ds.contacts.dtype == np.float64
    assert "turnover version" in ds.contacts.attrs["missing"]
    assert ds.clone_other.values.tolist() == ["H", "L"]
    assert identical(
        new.count_total.values,
        turnover.load_study(local_cluster).count_total.sel(point="H=0,L=0").values,
    )
    # within one state point, a run without an integer variable the others have is refused
    mixed = read_observables(out / "runs/H=0,L=0/r0000/observables.nc").drop_vars("count_total")
    target = out / "runs/H=0,L=0/r0001/observables.nc"
    target.unlink()
    mixed.to_netcdf(target, engine="h5netcdf")
    with pytest.raises(StudyError, match="has no count_total, which other runs"):
        turnover.load_study(out).count_total.compute()


def test_a_study_resumed_with_a_later_final_time_extends_its_runs(tmp_path):
    short, long = tmp_path / "short.toml", tmp_path / "long.toml"
    short.write_text(TINY_STUDY)
    long.write_text(TINY_STUDY.replace("final_time = 3.0", "final_time = 5.0"))
    out = tmp_path / "study"
    assert sweep(short, out, scheduler="synchronous", progress=False).failed == {}
    before = turnover.load_study(out).count_total.compute()
    result = sweep(long, out, resume=True, scheduler="synchronous", progress=False)
    assert (result.total, result.computed, result.failed) == (6, 6, {})
    ds = turnover.load_study(out)
    assert float(ds.time[-1]) == 5.0
    assert identical(ds.count_total.sel(time=before.time).values, before.values)
    # the same as a study run to t = 5 from the start
    direct = tmp_path / "direct"
    assert sweep(long, direct, scheduler="synchronous", progress=False).failed == {}
    assert identical(ds.count_total.values, turnover.load_study(direct).count_total.values)
    index = json.loads((out / "index.json").read_text())
    assert {e["state"] for e in index["runs"].values()} == {"finished"}
    again = sweep(long, out, resume=True, scheduler="synchronous", progress=False)
    assert (again.computed, again.skipped) == (0, 6)
    with pytest.raises(StudyError, match="would shorten it"):
        sweep(short, out, resume=True, scheduler="synchronous", progress=False)


def test_the_remaining_time_follows_the_runs_progress_on_a_fake_clock():
    """Issue 17, item 1: the estimate comes from the simulated time the runs have done,
    weighted by their node counts, not from the count of finished runs. Three runs from
    t = -100 to 200 (300 time units each); A and B have 1000 nodes, C 3000."""
    now = 0.0
    estimate = Estimate({r: (-100.0, 200.0) for r in "ABC"}, clock=lambda: now)
    assert estimate.remaining() is None  # nothing measured yet
    estimate.update("A", -100.0, 1000)  # the first report starts the clock
    estimate.update("B", -100.0, 1000)
    now = 30.0
    estimate.update("A", 50.0, 1000)  # 150 of 300 time units
    estimate.update("B", 50.0, 1000)
    # done 2 x 1000 x 150 = 3e5 in 30 s; total 1000 x 300 x 2 + 1000 (mean, C unknown) x 300
    assert estimate.remaining() == pytest.approx(30.0 * (9e5 - 3e5) / 3e5)
    now = 60.0
    estimate.finish("A")
    estimate.finish("B")
    estimate.update("C", -100.0, 3000)  # C is three times the work of A
    # done 6e5 in 60 s; left C's 3000 x 300 = 9e5: 90 s, where counting runs (2 of 3
    # finished in 60 s) would say 30 s
    assert estimate.remaining() == pytest.approx(90.0)
    now = 105.0
    estimate.update("C", 50.0, 3000)
    assert estimate.remaining() == pytest.approx(105.0 * 4.5e5 / 1.05e6)
    estimate.finish("C")
    assert estimate.remaining() == 0.0


def test_a_sweep_into_a_log_writes_plain_lines(tiny_toml, tmp_path, capsys, monkeypatch):
    """Issue 17, item 2, for the sweep driver: where stderr is not a terminal, plain lines
    (here one per event, the interval set to 0), never carriage-return updates."""
    from turnover import _progress

    monkeypatch.setattr(_progress, "LINE_INTERVAL", 0.0)
    monkeypatch.setattr(_progress, "PROGRESS_DELAY", 0.0)
    sweep(tiny_toml, tmp_path / "s", scheduler="synchronous", progress=True)
    err = capsys.readouterr().err
    assert "\r" not in err
    lines = err.splitlines()
    assert lines[0].startswith("tiny: 0/6 runs, running 0, failed 0, ")
    assert lines[-1].startswith("tiny: 6/6 runs, running 0, failed 0, ")
    assert lines[-1].endswith(" elapsed, done")


def test_the_command_line(tiny_toml, tmp_path, monkeypatch):
    monkeypatch.setattr("turnover.sweep.CONNECT_TIMEOUT", 1)
    out = tmp_path / "study"
    runner = CliRunner()
    result = runner.invoke(
        main, ["sweep", str(tiny_toml), "--out", str(out), "--scheduler", "synchronous"]
    )
    assert result.exit_code == 0, result.output
    summary = result.stdout.strip().splitlines()[-1]
    assert summary.startswith(f"{out}: 6 of 6 runs finished (6 computed now, 0 already finished)")
    again = runner.invoke(main, ["sweep", str(tiny_toml), "--out", str(out), "--quiet"])
    assert again.exit_code == 1
    assert again.output.count("\n") == 1
    assert "--resume" in again.output
    resumed = runner.invoke(main, ["sweep", str(tiny_toml), "--out", str(out), "--resume"])
    assert resumed.exit_code == 0, resumed.output
    assert "(0 computed now, 6 already finished)" in resumed.output
    info = runner.invoke(main, ["info", str(out)])
    assert info.exit_code == 0, info.output
    assert "tiny (scale paper, seed 11)" in info.output
    assert "6: 6 finished" in info.output
    both = runner.invoke(
        main, ["sweep", str(tiny_toml), "--out", str(out), "--workers", "2", "--scheduler", "x"]
    )
    assert both.exit_code == 1
    assert "workers: applies to the local cluster only" in both.output
    nowhere = runner.invoke(
        main,
        ["sweep", str(tiny_toml), "--out", str(tmp_path / "n"), "--scheduler", "tcp://127.0.0.1:9"],
    )
    assert nowhere.exit_code == 1
    assert "cannot connect to the Dask scheduler at tcp://127.0.0.1:9" in nowhere.output


# --- kills --------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def kill_toml(tmp_path_factory) -> Path:
    return write(tmp_path_factory, "kill", KILL_STUDY)


@pytest.fixture(scope="module")
def kill_reference(tmp_path_factory, kill_toml) -> Path:
    out = tmp_path_factory.mktemp("kill-reference") / "study"
    assert sweep(kill_toml, out, scheduler="synchronous", progress=False).failed == {}
    return out


def attempts_of(out: Path) -> dict[str, list[dict]]:
    return {
        str(p.relative_to(out / "attempts"))[: -len(".jsonl")]: read_attempts(p)
        for p in (out / "attempts").rglob("*.jsonl")
    }


def wait_until_mid_study(out: Path, proc: subprocess.Popen, timeout: float = 120) -> dict:
    """Wait until one run has finished and another has passed its first checkpoint after
    the start; returns the attempt record of that running run."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        assert proc.poll() is None, "the sweep ended before it could be killed"
        if (out / "attempts").exists():
            attempts = attempts_of(out)
            finished = [k for k, v in attempts.items() if v and v[-1]["event"] == "end"]
            for run_id, records in attempts.items():
                if not records or records[-1]["event"] != "start" or not finished:
                    continue
                status = _status(out / "runs" / run_id)
                if status and status.get("step") and status["step"] >= 2000:
                    return {"run": run_id, **records[-1]}
        time.sleep(0.05)
    raise AssertionError("the sweep did not get mid-way in time")


def _status(run_dir: Path) -> dict | None:
    try:
        return json.loads((run_dir / "status.json").read_text())
    except (OSError, json.JSONDecodeError):
        return None


def assert_each_run_computed_once(out: Path) -> None:
    """One attempt per run computed it to the end, and no attempt started behind the
    checkpoint that an earlier attempt had reached (nothing recomputed from scratch)."""
    for run_id, records in attempts_of(out).items():
        ends = [r for r in records if r["event"] == "end" and r.get("computed")]
        assert len(ends) == 1, (run_id, records)
        starts = [r for r in records if r["event"] == "start"]
        steps = [-1 if r["from_step"] is None else r["from_step"] for r in starts]
        assert steps == sorted(steps), (run_id, records)


def _sweep_command(*args: str) -> list[str]:
    return [sys.executable, "-m", "turnover", "sweep", *args, "--quiet"]


@pytest.mark.slow
def test_resume_after_the_driver_is_killed(kill_toml, kill_reference, tmp_path):
    out = tmp_path / "study"
    driver = subprocess.Popen(
        _sweep_command(str(kill_toml), "--out", str(out), "--workers", "2"),
        start_new_session=True,
    )
    try:
        wait_until_mid_study(out, driver)
        os.kill(driver.pid, signal.SIGKILL)
        driver.wait()
        # its workers may still be running a task; the locks keep the resumed sweep off
        result = sweep(kill_toml, out, resume=True, workers=2, progress=False)
    finally:
        _kill_group(driver)
    assert result.failed == {}
    assert result.finished == 6
    assert result.skipped >= 1
    assert_same_runs(kill_reference, out, Study.from_toml(kill_toml))
    assert_each_run_computed_once(out)
    resumed = [k for k, v in attempts_of(out).items() if sum(r["event"] == "start" for r in v) > 1]
    assert resumed, "no run was interrupted and continued"


def test_sigterm_to_the_driver_checkpoints_the_running_runs_and_exits_143(kill_toml, tmp_path):
    """Issue 17, item 5: the driver on a local cluster gets SIGTERM mid-study; the running
    run checkpoints and is marked interrupted, no run is failed, the driver says how to
    continue and exits 143; the resumed study computes every run to its end once."""
    out = tmp_path / "study"
    driver = subprocess.Popen(
        [*_sweep_command(str(kill_toml), "--out", str(out), "--workers", "1")],
        start_new_session=True,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        running = wait_until_mid_study(out, driver)
        driver.send_signal(signal.SIGTERM)
        _, stderr = driver.communicate(timeout=120)
    finally:
        _kill_group(driver)
    assert driver.returncode == 143, stderr
    assert "stopped by SIGTERM; 1 running run checkpointed and marked interrupted" in stderr
    assert f"continue with: turnover sweep {kill_toml} --out {out} --resume" in stderr
    states = {run_id: e["state"] for run_id, e in read_index(out)["runs"].items()}
    assert states[running["run"]] == "interrupted"
    assert "failed" not in states.values()
    status = _status(out / "runs" / running["run"])
    assert status["state"] == "interrupted"
    assert status["stopped_by"] == "stop_when"
    # the tasks still queued at the stop log no attempt: they never started
    logged = {run_id for run_id, records in attempts_of(out).items() if records}
    assert logged == {k for k, s in states.items() if s != "pending"}, attempts_of(out)
    result = sweep(kill_toml, out, resume=True, scheduler="synchronous", progress=False)
    assert result.failed == {}
    assert result.finished == 6
    assert not (out / "stop").exists()
    assert_each_run_computed_once(out)


@pytest.mark.slow
def test_twenty_random_driver_kills_lose_and_duplicate_nothing(kill_toml, kill_reference, tmp_path):
    """SIGKILL the sweep driver at 20 random moments (each time resuming the same directory),
    then resume to the end: the same data as an uninterrupted sweep, every run computed to its
    end exactly once."""
    out = tmp_path / "study"
    rng = random.Random(20261214)
    kills = 0
    for _ in range(20):
        driver = subprocess.Popen(
            [*_sweep_command(str(kill_toml), "--out", str(out), "--workers", "2"), "--resume"],
            start_new_session=True,
        )
        try:
            time.sleep(rng.uniform(0.5, 4.0))
            if driver.poll() is not None:
                break  # the study finished before this kill
            os.kill(driver.pid, signal.SIGKILL)
            driver.wait()
            kills += 1
        finally:
            _kill_group(driver)
    assert kills == 20, f"the study finished after {kills} kills"
    result = sweep(kill_toml, out, resume=True, workers=2, progress=False)
    assert result.failed == {}
    assert_same_runs(kill_reference, out, Study.from_toml(kill_toml))
    assert_each_run_computed_once(out)
    resumed = [k for k, v in attempts_of(out).items() if sum(r["event"] == "start" for r in v) > 1]
    assert resumed, "no run was interrupted and continued"


@pytest.mark.slow
def test_a_real_cluster_survives_a_killed_worker(kill_toml, kill_reference, tmp_path):
    """`dask scheduler` and two `dask worker` processes on 127.0.0.1; one worker is killed
    with SIGKILL while it runs a realisation; the study completes with the same results."""
    scheduler_file = tmp_path / "scheduler.json"
    processes = []
    try:
        options = "--host 127.0.0.1 --port 0 --no-dashboard --scheduler-file"
        processes.append(_start("scheduler", *options.split(), str(scheduler_file)))
        deadline = time.monotonic() + 60
        while not scheduler_file.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        address = json.loads(scheduler_file.read_text())["address"]
        options = "--nthreads 1 --no-nanny --no-dashboard --host 127.0.0.1 --death-timeout 60"
        workers = [_start("worker", address, *options.split()) for _ in range(2)]
        processes += workers
        out = tmp_path / "study"
        driver = subprocess.Popen(
            _sweep_command(str(kill_toml), "--out", str(out), "--scheduler", address)
        )
        processes.append(driver)
        running = wait_until_mid_study(out, driver)
        victim = next(w for w in workers if w.pid == running["pid"])
        victim.send_signal(signal.SIGKILL)
        assert driver.wait(timeout=180) == 0
    finally:
        for p in processes:
            if p.poll() is None:
                p.kill()
            p.wait()
    assert_same_runs(kill_reference, out, Study.from_toml(kill_toml))
    assert_each_run_computed_once(out)
    killed = attempts_of(out)[running["run"]]
    assert [r["event"] for r in killed][:2] == ["start", "start"]  # no end: killed
    assert killed[1]["from_step"] >= 2000  # continued from a checkpoint, not from scratch
    assert all(r["state"] == "finished" for r in read_index(out)["runs"].values())


def _start(command: str, *args: str) -> subprocess.Popen:
    """`dask scheduler ...` or `dask worker ...` of this environment."""
    return subprocess.Popen(
        [sys.executable, "-m", f"distributed.cli.dask_{command}", *args],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )


def _kill_group(proc: subprocess.Popen) -> None:
    """End what is left of a killed driver's session: its local cluster's processes."""
    if proc.poll() is None:
        proc.kill()
    proc.wait()
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGKILL)
