"""The `turnover` command: --version, `demo` and `figures` end to end on tiny studies, `run`
and `info`."""

from __future__ import annotations

import csv
import io
import json
import re
import runpy
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from click.testing import CliRunner

import turnover
from conftest import BLOWING_UP, TINY_STUDY, TINY_TOML, assert_datasets_equal, tiny_study
from turnover import cli
from turnover.cli import main
from turnover.io.observables import read_observables

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def tiny_demo(tmp_path_factory):
    """The demo's whole chain on two tiny studies (2D box and disk, t = -10 to 20)."""
    root = tmp_path_factory.mktemp("demo")
    studies = [tiny_study(root, "periodic-2d"), tiny_study(root, "disk")]
    out = root / "out"
    args = ["demo", "--out", str(out), "--scheduler", "synchronous"]
    for s in studies:
        args += ["--study", str(s)]
    result = CliRunner().invoke(main, args)
    return out, args, result


def test_version():
    result = CliRunner().invoke(main, ["--version"])
    assert result.exit_code == 0
    assert turnover.__version__ in result.output


def test_the_options_that_commands_share_are_the_same_option():
    """--scale takes the study module's scales; --scheduler, --workers, --out and --overwrite
    mean the same in each command that has them."""
    from turnover.study import SCALES

    params = {name: {p.name: p for p in command.params} for name, command in main.commands.items()}
    for name in ("sweep", "demo"):
        assert tuple(params[name]["scale"].type.choices) == SCALES
        for option in ("scheduler", "workers"):
            assert params[name][option].help == params["sweep"][option].help
    assert params["demo"]["scale"].default == "quick"
    assert params["sweep"]["scale"].default is None
    assert not params["sweep"]["out"].required
    assert all(params[name]["out"].required for name in ("run", "demo", "figures"))
    assert all(params[name]["overwrite"].is_flag for name in ("run", "demo", "figures"))


def test_python_dash_m_turnover():
    done = subprocess.run(
        [sys.executable, "-m", "turnover", "--version"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert f"turnover, version {turnover.__version__}" in done.stdout


FIGURES = (
    "fig1-model-functions",
    "fig2-snapshot-fitness",
    "fig3-homeostasis-competition",
    "alive-fraction",
    "fig4-confinement-fitness",
    "fig5-disk-structure",
    "fig6-pid",
    "coarsening",
)
CELL_TYPE_FIGURES = ("boundary-radial.png", "sweep-fitness.png", "sweep-mixing.png")


def test_demo_runs_the_studies_and_draws_every_figure(tiny_demo):
    out, _, result = tiny_demo
    assert result.exit_code == 0, result.output
    assert (out / "periodic-2d" / "index.json").exists()
    assert (out / "disk" / "index.json").exists()
    figures = out / "figures"
    for name in FIGURES:
        assert (figures / f"{name}.png").read_bytes()[:8] == PNG, name
        assert (figures / f"{name}.pdf").read_bytes()[:4] == b"%PDF", name
        assert f"{name}.png" in result.output
    movie = next(figures.glob("movie-periodic-2d.*"))
    assert movie.stat().st_size > 10_000
    record = json.loads((figures / "figures.json").read_text())
    # only the figures of the cell-type studies (soft confinement, parameter sweeps) are skipped
    assert {s["item"] for s in record["skipped"]} == set(CELL_TYPE_FIGURES)
    assert record["turnover_version"] == turnover.__version__
    assert {Path(w["file"]).name for w in record["written"]} >= {f"{n}.png" for n in FIGURES}
    assert "not for quantitative claims" in result.output


def test_demo_tables_follow_from_the_runs(tiny_demo):
    out, _, _ = tiny_demo
    pairs = list(
        csv.DictReader(io.StringIO((out / "figures" / "pairs-periodic-2d.csv").read_text()))
    )
    assert [(float(r["E_H"]), float(r["E_L"])) for r in pairs] == [
        (20.0, 0.0),
        (2.0, -20.0),
        (20.0, 5.0),
        (0.0, 0.0),
    ]
    run = read_observables(out / "periodic-2d" / "runs" / "H=20,L=0" / "r0000" / "observables.nc")
    assert float(pairs[0]["fitness"]) == pytest.approx(float(run.fitness.sel(clone="H")[-1]))
    text = (out / "figures" / "homeostasis-periodic-2d.csv").read_text()
    homeostasis = list(csv.DictReader(io.StringIO(text)))
    assert [float(r["E"]) for r in homeostasis] == [-20.0, 0.0, 2.0, 5.0, 20.0]
    for r in homeostasis:  # the theory column is 1 / (1 + k_death / k_deg(E))
        expected = turnover.analysis.active_fraction(float(r["E"]))
        assert float(r["alive_fraction_theory"]) == pytest.approx(expected, rel=1e-12)


def test_demo_rerun_continues_and_redraws(tiny_demo):
    out, args, _ = tiny_demo
    before = (out / "figures" / "pairs-disk.csv").read_bytes()
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, result.output
    # every run of both studies finished the first time: nothing is computed again
    assert result.output.count("(0 computed now, 9 already finished)") == 2
    assert (out / "figures" / "pairs-disk.csv").read_bytes() == before


def test_figures_reports_what_a_partial_study_cannot_support(tiny_demo, tmp_path):
    out, _, _ = tiny_demo
    partial = tmp_path / "partial"
    shutil.copytree(out / "periodic-2d", partial)
    (partial / "runs" / "H=20,L=5" / "r0000" / "status.json").unlink()
    result = CliRunner().invoke(main, ["figures", str(partial), "--out", str(tmp_path / "f")])
    assert result.exit_code == 0, result.output
    assert "1 of 4 competition runs have not finished" in result.output
    assert "skipped fig4-confinement-fitness.png: needs a disk study" in result.output
    assert "skipped fig5-disk-structure.png: needs a disk study" in result.output
    assert (tmp_path / "f" / "fig3-homeostasis-competition.png").exists()
    record = json.loads((tmp_path / "f" / "figures.json").read_text())
    assert {s["item"] for s in record["skipped"]} >= {"fig4-confinement-fitness.png"}


def test_figures_refuse_a_full_folder_and_overwrite_removes_the_earlier_figures(
    tiny_demo, tmp_path
):
    """Issue 17, item 3: a 2D-only call into the folder of a 2D + disk call must not leave the
    disk's figures and tables beside the new ones, nor a figures.json that omits them."""
    out, _, _ = tiny_demo
    folder = tmp_path / "f"
    shutil.copytree(out / "figures", folder)
    (folder / "notes.txt").write_text("mine")
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    assert {"pairs-disk.csv", "fig5-disk-structure.png"} <= before.keys()
    args = ["figures", str(out / "periodic-2d"), "--out", str(folder), "--pid-permutations", "5"]
    refused = CliRunner().invoke(main, args)
    assert refused.exit_code == 1
    assert "exists and is not empty; pass --overwrite" in refused.output
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == before
    replaced = CliRunner().invoke(main, [*args, "--overwrite"])
    assert replaced.exit_code == 0, replaced.output
    record = json.loads((folder / "figures.json").read_text())
    listed = {Path(w["file"]).name for w in record["written"]}
    present = {p.name for p in folder.iterdir()}
    assert present == listed | {"figures.json", "notes.txt"}
    assert not any("disk" in name for name in present)
    assert (folder / "notes.txt").read_text() == "mine"  # not a file of turnover figures


def test_figures_shows_a_bar_with_a_total(tiny_demo, tmp_path, monkeypatch):
    """Issue 17, item 2: on a terminal the figures' bar counts steps out of a total and
    reaches it; elsewhere (a log file) there is no carriage return, only plain lines."""
    out, _, _ = tiny_demo
    studies = [str(out / "periodic-2d"), str(out / "disk")]
    args = ["figures", *studies, "--pid-permutations", "5", "--out"]
    monkeypatch.setattr(cli, "is_terminal", lambda file: True)
    result = CliRunner().invoke(main, [*args, str(tmp_path / "f")])
    assert result.exit_code == 0, result.output
    # 2 loads, 2 analyses, 12 figure steps, the PID of 2D and of the disk (whole, wall, bulk)
    assert "figures: 100%" in result.output
    assert "20/20 steps" in result.output
    assert not re.search(r"(?<![/\d])\d+ steps? \[", result.output)  # a count without a total
    monkeypatch.setattr(cli, "is_terminal", lambda file: False)
    result = CliRunner().invoke(main, [*args, str(tmp_path / "g")])
    assert result.exit_code == 0, result.output
    assert "\r" not in result.output
    assert "figures: 20 steps done in" in result.output


def test_figures_of_a_directory_that_is_no_study(tmp_path):
    result = CliRunner().invoke(main, ["figures", str(tmp_path), "--out", str(tmp_path / "f")])
    assert result.exit_code == 1
    assert "not a turnover study directory" in result.output
    assert "Traceback" not in result.output


def test_figures_of_a_directory_that_does_not_exist(tmp_path):
    missing = tmp_path / "nosuch"
    result = CliRunner().invoke(main, ["figures", str(missing), "--out", str(tmp_path / "f")])
    assert result.exit_code == 1
    assert f"{missing}: no such directory" in result.output
    assert "index.json" not in result.output


def test_demo_study_error_is_one_line_without_traceback(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[study]\nname = "x"\nseed = 1\ndegradation_factors = [0]\nrealisatons = 2\n')
    result = CliRunner().invoke(
        main, ["demo", "--study", str(bad), "--scale", "paper", "--out", str(tmp_path / "o")]
    )
    assert result.exit_code == 1
    assert "realisatons" in result.output
    assert "Traceback" not in result.output
    assert len(result.output.strip().splitlines()) == 1


def test_installed_command_reports_errors_without_traceback(tmp_path):
    """The real process: exit status and stderr, as a user sees them."""
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "x").write_text("keep")
    (tmp_path / "c.toml").write_text(TINY_TOML)
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "turnover",
            "run",
            str(tmp_path / "c.toml"),
            "--out",
            str(tmp_path / "full"),
        ],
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


def test_resume_of_a_missing_directory_says_it_starts_a_new_run(cli_run):
    """Issue 17, item 7: a mistyped DIR with --resume must not start a whole run unnoticed."""
    root, out, _ = cli_run
    typo = root / "rnu"
    args = ["run", str(root / "tiny.toml"), "--out", str(typo), "--resume", "--quiet"]
    args += ["--final-time", "-9"]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, result.output
    assert result.stderr == f"nothing to resume in {typo} (no such directory): starting a new run\n"
    assert json.loads((typo / "status.json").read_text())["state"] == "finished"
    # a directory with a run to resume: no such line
    resumed = CliRunner().invoke(
        main, ["run", str(root / "tiny.toml"), "--out", str(out), "--resume"]
    )
    assert resumed.exit_code == 0, resumed.output
    assert "nothing to resume" not in resumed.output


def test_info_describes_the_run_directory(cli_run):
    _, out, _ = cli_run
    result = CliRunner().invoke(main, ["info", str(out)])
    assert result.exit_code == 0, result.output
    text = result.output
    assert f"{out}: turnover run directory" in text
    for line in [
        "status          finished",
        "geometry        periodic-2d, 8 x 8 (area 64)",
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


@pytest.mark.parametrize(
    ("geometry", "text"),
    [
        ({"kind": "periodic-1d", "length": 120.0}, "periodic-1d, length 120"),
        ({"kind": "periodic-2d", "size": [8.0, 12.5]}, "periodic-2d, 8 x 12.5 (area 100)"),
        ({"kind": "disk", "radius": 25.0}, "disk, radius 25 (area 1963.5)"),
    ],
)
def test_info_describes_the_geometry_as_the_engine_does(geometry, text):
    """The geometry line is the engine's description of the domain (Config.domain), not a
    second one derived from the geometry's fields."""
    from turnover.cli import format_info

    cfg = turnover.Config(geometry=geometry, clones=[{"name": "A", "degradation_factor": 0.0}])
    assert repr(cfg.domain).startswith(f"Domain({text.split(' (')[0]})")
    status = {"state": "finished", "time": 10.0, "seed": 1, "start_time": -10.0}
    status |= {"final_time": 10.0, "turnover_version": "x", "git_commit": "y"}
    info = {"status": status, "config": cfg, "in_use": False, "observations": None}
    info |= {"frames": None, "problems": [], "files": {}}
    assert f"  geometry        {text}\n" in format_info(Path("out"), info)


#: One clone in the BLOWING_UP box with dt = 0.1: it fails within its two time units.
FAILING_RUN = f"""\
dt = 0.1
{BLOWING_UP}final_time = 2.0
[[clones]]
name = "A"
degradation_factor = 0.0
[observe]
every = 1.0
"""


def test_info_on_a_failed_run_says_what_will_help(tmp_path):
    """Issue 17, item 6: not 'continue it with --resume' (which fails at the same step) but a
    smaller dt; with it the run recovers, and info lists the change."""
    config = tmp_path / "b.toml"
    config.write_text(FAILING_RUN)
    out = tmp_path / "b"
    failed = CliRunner().invoke(main, ["run", str(config), "--out", str(out), "--quiet"])
    assert failed.exit_code == 1
    assert "dt = 0.1 is too large" in failed.output
    assert "Traceback" not in failed.output
    text = CliRunner().invoke(main, ["info", str(out)]).output
    assert "status          failed\n" in text
    assert "continue it with --resume" not in text
    assert "to continue     resume with a smaller dt (now 0.1): --resume --set dt=0.05 " in text
    args = ["run", str(config), "--out", str(out), "--resume", "--quiet", "--set", "dt=0.005"]
    assert CliRunner().invoke(main, args).exit_code == 0
    text = CliRunner().invoke(main, ["info", str(out)]).output
    assert "status          finished" in text
    assert "resumed         at t = 0 with dt 0.1 -> 0.005" in text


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


def test_figures_pid_samples_per_realisation(tiny_demo, tmp_path):
    out, _, _ = tiny_demo
    result = CliRunner().invoke(
        main,
        [
            "figures",
            str(out / "periodic-2d"),
            "--out",
            str(tmp_path / "f"),
            "--pid-samples",
            "realisation",
            "--pid-times",
            "2",
            "--pid-permutations",
            "5",
        ],
    )
    assert result.exit_code == 0, result.output
    # 3 non-neutral pairs x 1 realisation each: n = 3, and the definition is recorded
    record = json.loads((tmp_path / "f" / "figures.json").read_text())
    pid = record["pid"]["2D periodic"]
    assert pid["n"] == 3
    assert pid["definition"].startswith("one per realisation")
    table = pd.read_csv(tmp_path / "f" / "pid-2D-periodic.csv")
    assert len(table) == 2
    for atom in ("redundancy", "unique1", "unique2", "synergy"):
        assert (table[f"{atom}_null_lo"] <= table[f"{atom}_null_hi"]).all()
        assert table[[atom, f"{atom}_null_mean"]].notna().all().all()
    assert json.loads((out / "figures" / "figures.json").read_text())["pid"]["2D periodic"][
        "definition"
    ].startswith("one per non-neutral pair")


def test_validation_report_reads_the_figure_tables(tiny_demo, capsys):
    """validation/report.py (the numbers of docs/validation.md) on the demo's tables."""
    out, _, _ = tiny_demo
    script = Path(__file__).resolve().parent.parent / "validation" / "report.py"
    sys.argv = ["report.py", str(out / "figures")]
    try:
        runpy.run_path(str(script), run_name="__main__")
    finally:
        sys.argv = sys.argv[:1]
    text = capsys.readouterr().out
    assert "Little's law:" in text
    assert "### periodic-2d" in text
    assert "### disk" in text
    assert "| 20 | 0 |" in text  # the pair 20 vs 0 in the competition table


def test_figures_of_a_study_with_a_sweep_axis_need_a_selection(tmp_path):
    study = tmp_path / "sweep.toml"
    study.write_text(
        TINY_STUDY.format(kind="swept", geometry='kind = "periodic-2d"\nsize = [6.0, 6.0]')
        .replace("pairs = [[20, 0], [2, -20], [20, 5], [0, 0]]", "pairs = [[20, 0]]")
        .replace("homeostasis = true", "homeostasis = false")
        .replace("final_time = 100.0", "final_time = 4.0")
        + "\n[sweep]\nmodel.growth_rate = [0.1, 0.2]\n"
    )
    out = tmp_path / "study"
    swept = CliRunner().invoke(
        main, ["sweep", str(study), "--out", str(out), "--scheduler", "synchronous"]
    )
    assert swept.exit_code == 0, swept.output

    def figures(*extra):
        return CliRunner().invoke(main, ["figures", str(out), "--out", str(tmp_path / "f"), *extra])

    refused = figures()
    assert refused.exit_code == 1
    assert "sweeps model.growth_rate (0.1, 0.2)" in refused.output
    assert "--select model.growth_rate=0.1" in refused.output
    assert "Traceback" not in refused.output
    for extra, message in (
        (["--select", "model.growth_rate=0.3"], "no state point has model.growth_rate=0.3"),
        (["--select", "dt=0.001"], "select dt: the study sweeps model.growth_rate"),
        (["--select", "model.growth_rate"], "allowed KEY=VALUE"),
    ):
        result = figures(*extra)
        assert result.exit_code != 0
        assert message in result.output, result.output
    chosen = figures("--select", "model.growth_rate=0.2")
    assert chosen.exit_code == 0, chosen.output
    assert "the state points with model.growth_rate = 0.2" in chosen.output
    pairs = pd.read_csv(tmp_path / "f" / "pairs-periodic-2d.csv")
    assert list(pairs["point"]) == ["H=20,L=0,model.growth_rate=0.2"]


def test_the_selection_hint_names_axis_values_as_the_coordinates_hold_them():
    from turnover.figures.make import _sweep_axes

    index = {
        "points": [
            {"axes": {"geometry.size": [16.0, 16.0], "dt": 0.002}},
            {"axes": {"geometry.size": [20.0, 20.0], "dt": 0.002}},
        ]
    }
    assert _sweep_axes(index) == {"geometry.size": ["16x16", "20x20"], "dt": ["0.002"]}


def test_run_set_overrides_the_config_and_records_it(tmp_path):
    """`--set KEY=VALUE`: validated like the file, written into the resolved config.toml."""
    config = tmp_path / "tiny.toml"
    config.write_text(TINY_TOML)
    out = tmp_path / "run"
    args = ["run", str(config), "--out", str(out), "--quiet", "--set", "model.growth_rate=0.2"]
    args += ["--set", "run.final_time=-8", "--set", "geometry.size=[9.0, 9.0]"]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, result.output
    resolved = turnover.Config.from_toml(out / "config.toml")
    assert resolved.model["growth_rate"] == 0.2
    assert resolved.run["final_time"] == -8.0
    assert resolved.geometry["size"] == [9.0, 9.0]
    # resuming with the same overrides is the same run; without them the config differs
    again = CliRunner().invoke(main, [*args, "--resume"])
    assert again.exit_code == 0, again.output
    plain = CliRunner().invoke(main, ["run", str(config), "--out", str(out), "--resume"])
    assert plain.exit_code == 1
    assert "differs from the run's config.toml in geometry.size, model.growth_rate" in plain.output
    for bad, expected in [
        (
            "model.growth_rat=0.2",
            "Error: --set model.growth_rat: unknown field `growth_rat`: "
            "did you mean `growth_rate`?\n",
        ),
        ("model.growth_rate=fast", 'Error: --set model.growth_rate: invalid type: string "fast"'),
        ("growth_rate", "Error: --set 'growth_rate': allowed KEY=VALUE"),
        ("clones.5.degradation_factor=1", "Error: --set clones.5: no list entry '5'"),
    ]:
        result = CliRunner().invoke(
            main, ["run", str(config), "--out", str(tmp_path / "bad"), "--set", bad]
        )
        assert result.exit_code == 1, bad
        assert result.output.startswith(expected), result.output
        assert "Traceback" not in result.output
        assert len(result.output.splitlines()) == 1
        assert not (tmp_path / "bad").exists()


def test_sweep_set_overrides_the_study(tmp_path):
    study = tiny_study(tmp_path, "periodic-2d")
    out = tmp_path / "s"
    args = ["sweep", str(study), "--out", str(out), "--scheduler", "synchronous", "--quiet"]
    args += [
        "--scale",
        "quick",
        "--set",
        "study.homeostasis=false",
        "--set",
        "study.pairs=[[20, 0]]",
    ]
    args += ["--set", "model.growth_rate=0.2", "--set", "run.final_time=-5"]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, result.output
    index = json.loads((out / "index.json").read_text())
    assert list(index["runs"]) == ["H=20,L=0/r0000"]
    assert index["set"]["model.growth_rate"] == 0.2
    cfg = turnover.Config.from_toml(out / "runs" / "H=20,L=0" / "r0000" / "config.toml")
    assert cfg.model["growth_rate"] == 0.2
    assert cfg.run["final_time"] == -5.0
    without = args[: args.index("model.growth_rate=0.2") - 1] + args[-2:]
    refused = CliRunner().invoke(main, [*without, "--resume"])
    assert refused.exit_code == 1
    assert "model.growth_rate" in refused.output
    bad = CliRunner().invoke(main, [*args[:-2], "--set", "model.growth_rat=0.2", "--resume"])
    assert bad.exit_code == 1
    assert "with --set" in bad.output
    assert "model.growth_rat: unknown field" in bad.output
    assert "did you mean `growth_rate`?" in bad.output


def test_plot_writes_the_pngs_and_says_when_it_cannot_show(tmp_path, monkeypatch):
    config = tmp_path / "tiny.toml"
    config.write_text(TINY_TOML)
    turnover.run(config, tmp_path / "run", final_time=-6.0, progress=False)
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(sys, "platform", "linux")
    result = CliRunner().invoke(main, ["plot", str(tmp_path / "run"), "--show"])
    assert result.exit_code == 0, result.output
    plots = tmp_path / "run" / "plots"
    assert result.stdout.splitlines() == [
        str(plots / name) for name in ("fitness.png", "counts.png", "last-frame.png")
    ]
    assert result.stderr == "--show: no display (DISPLAY is not set); the PNGs above are written\n"
    for name in ("fitness.png", "counts.png", "last-frame.png"):
        assert (plots / name).read_bytes().startswith(PNG)
    missing = CliRunner().invoke(main, ["plot", str(tmp_path / "nosuch")])
    assert missing.exit_code == 1
    assert missing.output == f"Error: {tmp_path / 'nosuch'}: no such directory\n"


def test_run_from_a_frame_of_another_run(cli_run, tmp_path):
    """`turnover run NEW.toml --from RUN_DIR/trajectory.gsd:FRAME`: a full run directory,
    whose provenance (and `turnover info`) names where it started."""
    root, source, _ = cli_run
    frame = f"{source / 'trajectory.gsd'}:2"
    out = tmp_path / "new"
    args = ["run", str(root / "tiny.toml"), "--out", str(out), "--from", frame, "--quiet"]
    args += ["--set", "model.growth_rate=0.2", "--seed", "8"]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, result.output
    assert {p.name for p in out.iterdir()} >= {
        "config.toml",
        "observables.nc",
        "trajectory.gsd",
        "checkpoint.ckpt",
        "status.json",
    }
    status = json.loads((out / "status.json").read_text())
    assert status["started_from"]["source"] == frame
    assert status["start_time"] == -6.0
    text = CliRunner().invoke(main, ["info", str(out)]).output
    assert f"started from    {frame}, frame 2 (t = -6)" in text
    assert "time            from -6 to 10" in text
    bad = CliRunner().invoke(main, [*args[:4], "--from", str(tmp_path / "none.gsd:1")])
    assert bad.exit_code == 1
    assert bad.output == f"Error: --from {tmp_path / 'none.gsd:1'}: no such file or directory\n"
