"""turnover.dryrun: the cost of a study before it runs (`turnover sweep --dry-run`)."""

from __future__ import annotations

import pytest
from click.testing import CliRunner

from conftest import tiny_study
from turnover import dryrun
from turnover.cli import main
from turnover.dryrun import Calibration, calibrate, estimate, report
from turnover.study import Study


def test_the_estimate_is_nodes_times_steps_over_the_measured_rate(tmp_path):
    """Tiny 2D study (6 x 6 box, t = -10 to 20 at the quick scale, dt = 2e-3): at 1.5 cells
    per unit area a point has 2 x 1.5 x 36 = 108 nodes and 30 / 0.002 = 15000 steps; at
    1e6 node-steps/s a run takes 1.62 s = 4.5e-4 core-hours."""
    study = Study.from_toml(tiny_study(tmp_path, "periodic-2d"), scale="quick")
    measured = {"periodic-2d": Calibration("periodic-2d", 1e6, 1.5, 300, 3.0, 100.0)}
    costs = estimate(study, measured)
    assert len(costs) == 9
    for cost in costs:
        assert cost.nodes == pytest.approx(108.0)
        assert cost.steps == 15000
        assert cost.core_hours_per_run == pytest.approx(108 * 15000 / 1e6 / 3600)
    text = report(study, measured, costs)
    assert text.splitlines()[0] == (
        "tiny-periodic-2d (scale quick, seed 3): 9 state points, 9 runs; nothing is run or written"
    )
    assert "1e+06 node-steps/s at 300 nodes, 1.5 cells per unit area" in text
    assert "  H=20,L=0     competition      1      108       15000" in text
    assert "total: 9 runs, 0.00405 core-hours (15 s on one core)" in text
    assert "assumes: the node-steps/s of the small system hold at every size" in text


def test_calibration_measures_a_crowded_small_system(tmp_path):
    study = Study.from_toml(tiny_study(tmp_path, "disk"), scale="quick")
    measured = calibrate(study.points[0].config, seconds=0.3)
    assert measured.geometry == "disk"
    assert measured.seconds >= 0.3
    assert measured.node_steps_per_s > 1e5
    assert 0.3 < measured.cells_per_measure < 2.0  # about 1 cell per unit area when crowded
    assert measured.nodes == pytest.approx(2 * measured.cells_per_measure * 3.14159 * 49, rel=1e-3)


def test_sweep_dry_run_lists_the_runs_and_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.setattr(dryrun, "CALIBRATION_SECONDS", 0.2)
    study = tiny_study(tmp_path, "periodic-2d")
    out = tmp_path / "s"
    args = ["sweep", str(study), "--dry-run", "--scale", "quick", "--out", str(out)]
    result = CliRunner().invoke(main, [*args, "--set", "study.realisations=3"])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0].endswith("9 state points, 17 runs; nothing is run or written")
    assert lines[1].startswith("measured: periodic-2d (12 x 12), grown to t = ")
    assert sum(" competition " in line for line in lines) == 4
    assert sum(" homeostasis " in line for line in lines) == 5
    assert lines[-2].startswith("total: 17 runs, ")
    assert not out.exists()
    bad = CliRunner().invoke(main, [*args, "--set", "study.realisations=-1"])
    assert bad.exit_code == 1
    assert "study.realisations" in bad.output
    assert len(bad.output.splitlines()) == 1
    missing = CliRunner().invoke(main, ["sweep", str(study)])
    assert missing.exit_code == 2
    assert "Missing option '--out'" in missing.output
