"""The `turnover` command: --version, and `demo` end to end at the quick scale."""

from __future__ import annotations

import csv
import subprocess
import sys

import numpy as np
import pytest
from click.testing import CliRunner

import turnover
from turnover import Config
from turnover.cli import QUICK, demo_config, main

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
