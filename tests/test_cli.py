"""The `turnover` command: --version, `demo` end to end at the quick scale, `run` and `info`."""

from __future__ import annotations

import csv
import re
import subprocess
import sys

import numpy as np
import pytest
from click.testing import CliRunner

import turnover
from conftest import TINY_TOML, assert_datasets_equal
from turnover import Config
from turnover.cli import QUICK, demo_config, main
from turnover.io.observables import read_observables

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def quick_demo(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo") / "out"
    result = CliRunner().invoke(main, ["demo", "--quick", "--out", str(out)])
    return out, result


def test_version():
    result = CliRunner().invoke(main, ["--version"])
    assert result.exit_code == 0
    assert turnover.__version__ in result.output


def test_python_dash_m_turnover():
    done = subprocess.run(
        [sys.executable, "-m", "turnover", "--version"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert f"turnover, version {turnover.__version__}" in done.stdout


def test_quick_demo_writes_its_outputs(quick_demo):
    out, result = quick_demo
    assert result.exit_code == 0, result.output
    assert {p.name for p in out.iterdir()} == {
        "snapshot.png",
        "fractions.png",
        "fractions.csv",
        "config.toml",
    }
    for name in ("snapshot.png", "fractions.png"):
        assert (out / name).read_bytes()[:8] == PNG
    assert "node-steps/s" in result.output
    assert "wall time" in result.output


def test_quick_demo_csv_samples_every_5_time_units(quick_demo):
    out, _ = quick_demo
    with (out / "fractions.csv").open() as f:
        rows = list(csv.DictReader(f))
    times = [float(r["time"]) for r in rows]
    assert times == pytest.approx(np.arange(-20.0, 20.1, 5.0))  # also during t < 0
    for r in rows:
        counts = int(r["count_H"]), int(r["count_L"])
        assert int(r["total"]) == sum(counts) > 0
        assert int(r["alive_H"]) <= counts[0]
        assert int(r["alive_L"]) <= counts[1]
        assert float(r["fraction_H"]) + float(r["fraction_L"]) == pytest.approx(1.0, abs=2e-6)
        assert float(r["fraction_H"]) == pytest.approx(counts[0] / sum(counts), abs=1e-6)
    # the population grows from the sparse fill (density 0.1: 10 cells in the 10 x 10 box)
    assert int(rows[0]["total"]) == 10
    assert int(rows[-1]["total"]) > 30


def test_quick_demo_config_is_the_resolved_quick_config(quick_demo):
    out, _ = quick_demo
    written = Config.from_toml(out / "config.toml")
    assert written == demo_config().with_values(QUICK)
    assert (out / "config.toml").read_text().startswith(f"# turnover {turnover.__version__}")


def test_existing_directory_is_refused_without_overwrite(quick_demo):
    out, _ = quick_demo
    before = (out / "fractions.csv").read_bytes()
    result = CliRunner().invoke(main, ["demo", "--quick", "--out", str(out)])
    assert result.exit_code != 0
    assert "--overwrite" in result.output
    assert "Traceback" not in result.output
    assert isinstance(result.exception, SystemExit)
    assert (out / "fractions.csv").read_bytes() == before


def test_overwrite_reruns_identically(quick_demo):
    out, _ = quick_demo
    before = (out / "fractions.csv").read_bytes()
    result = CliRunner().invoke(main, ["demo", "--quick", "--overwrite", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert (out / "fractions.csv").read_bytes() == before  # deterministic


def test_config_error_is_one_line_without_traceback(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[[clones]]\nname = "H"\ndegradation_factor = 0.0\n[model]\ngrowth_rte = 1\n')
    result = CliRunner().invoke(main, ["demo", "--config", str(bad), "--out", str(tmp_path / "o")])
    assert result.exit_code == 1
    assert "growth_rte" in result.output
    assert "Traceback" not in result.output
    assert len(result.output.strip().splitlines()) == 1
    missing = CliRunner().invoke(
        main, ["demo", "--config", str(tmp_path / "none.toml"), "--out", str(tmp_path / "o")]
    )
    assert missing.exit_code == 1
    assert "none.toml" in missing.output


def test_installed_command_reports_errors_without_traceback(tmp_path):
    """The real process: exit status and stderr, as a user sees them."""
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "x").write_text("keep")
    done = subprocess.run(
        [sys.executable, "-m", "turnover", "demo", "--quick", "--out", str(tmp_path / "full")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 1
    assert "Traceback" not in done.stderr
    assert "not empty" in done.stderr
    assert (tmp_path / "full" / "x").read_text() == "keep"


# --- turnover run and turnover info --------------------------------------------------------


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    root = tmp_path_factory.mktemp("cli")
    (root / "tiny.toml").write_text(TINY_TOML)
    out = root / "run"
    result = CliRunner().invoke(main, ["run", str(root / "tiny.toml"), "--out", str(out)])
    return root, out, result


def test_run_writes_a_run_directory(cli_run):
    root, out, result = cli_run
    assert result.exit_code == 0, result.output
    assert {p.name for p in out.iterdir()} == {
        "config.toml",
        "observables.nc",
        "trajectory.gsd",
        "checkpoint.ckpt",
        "status.json",
    }
    assert f"{out}: finished at t = 10, 21 observations, 11 frames" in result.output
    # the same values as turnover.run from Python, seed and final time from the options
    again = turnover.run(
        root / "tiny.toml", root / "python", seed=9, final_time=2.0, progress=False
    )
    args = ["run", str(root / "tiny.toml"), "--out", str(root / "cli2")]
    quiet = CliRunner().invoke(main, [*args, "--seed", "9", "--final-time", "2", "--quiet"])
    assert quiet.exit_code == 0, quiet.output
    assert quiet.output == ""
    assert_datasets_equal(
        read_observables(again / "observables.nc"),
        read_observables(root / "cli2" / "observables.nc"),
    )


def test_info_describes_the_run_directory(cli_run):
    _, out, _ = cli_run
    result = CliRunner().invoke(main, ["info", str(out)])
    assert result.exit_code == 0, result.output
    text = result.output
    assert f"{out}: turnover run directory" in text
    for line in [
        "status          finished",
        "geometry        periodic-2d, 8 x 8",
        "clones          H (E = 20), L (E = 0)",
        "seed            4",
        "time            from -10 to 10, checkpoint at t = 10",
        "observations    21 (every 1), t = -10 to 10",
        "frames          11 (every 2)",
        f"written by      turnover {turnover.__version__}",
    ]:
        assert line in text, line
    for name in ("config.toml", "observables.nc", "trajectory.gsd", "checkpoint.ckpt"):
        assert re.search(rf"{re.escape(name)} +\d+(\.\d)? k?B", text), name


def test_run_errors_are_one_line_without_traceback(cli_run, tmp_path):
    root, out, _ = cli_run
    tiny = str(root / "tiny.toml")
    for args, expected in [
        (["run", tiny, "--out", str(out)], "--overwrite"),
        (["run", str(tmp_path / "none.toml"), "--out", str(tmp_path / "o")], "none.toml"),
        (["run", tiny, "--out", str(out), "--resume", "--seed", "3"], "seed 4, not 3"),
        (["info", str(tmp_path)], "not a turnover run directory"),
        (["info", str(tmp_path / "missing")], "no such directory"),
    ]:
        result = CliRunner().invoke(main, args)
        assert result.exit_code == 1, args
        assert expected in result.output, (args, result.output)
        assert "Traceback" not in result.output
        assert len(result.output.strip().splitlines()) == 1, result.output
