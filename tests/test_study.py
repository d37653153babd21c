"""turnover.study: the study file, its validation before anything runs, pairs, labels and the
seeds of the realisations (issue 4)."""

from __future__ import annotations

import hashlib
import math
from pathlib import Path

import pytest
from click.testing import CliRunner

from turnover import Config, ConfigError, Study, StudyError
from turnover.cli import main
from turnover.study import realisation_seed

STUDIES = Path(__file__).resolve().parent.parent / "python" / "turnover" / "data" / "studies"
VALIDATION = Path(__file__).resolve().parent.parent / "validation" / "studies"
PAPER_E = [-20.0, -10.0, -5.0, -2.0, 0.0, 2.0, 5.0, 10.0, 20.0]

BASE = """\
dt = 0.001

[study]
seed = 7
degradation_factors = [20, 0, -20]
realisations = 2

[geometry]
kind = "periodic-2d"
size = [6.0, 6.0]

[run]
equilibration_time = 2.0
final_time = 3.0
"""


def study(text: str = BASE, **kwargs) -> Study:
    return Study.from_toml_text(text, source="s.toml", **kwargs)


@pytest.mark.parametrize("path", sorted(VALIDATION.glob("*.toml")), ids=lambda p: p.stem)
def test_the_validation_studies_load_with_distinct_seeds(path):
    """Every committed validation study parses and resolves (a typo would otherwise show only
    when its sweep starts), and no two of its runs share a seed."""
    committed = Study.from_toml(path)
    seeds = [r.seed for r in committed.realisations()]
    assert len(seeds) == len(set(seeds)) > 0
    if path.stem.startswith("paper-"):  # docs/validation.md, At the paper's scale
        for point in committed.points:
            cfg = point.config
            assert (cfg.run["equilibration_time"], cfg.run["final_time"]) == (1000.0, 5000.0)
            assert cfg.dt == (1e-3 if path.stem.endswith("dt1e-3") else 2e-3)


def with_study_keys(lines: str) -> str:
    """BASE with extra [study] keys."""
    return BASE.replace("realisations = 2\n", f"realisations = 2\n{lines}\n")


def test_the_paper_studies_at_both_scales():
    for name, realisations in (("periodic-1d", 100), ("periodic-2d", 100), ("disk", 1000)):
        paper = Study.from_toml(STUDIES / f"{name}.toml")
        assert paper.scale == "paper"
        pairs = [p for p in paper.points if p.kind == "competition"]
        homeostasis = [p for p in paper.points if p.kind == "homeostasis"]
        assert len(pairs) == 45  # 36 pairs and the 9 neutral ones
        assert {p.degradation_factors[0] for p in homeostasis} == set(PAPER_E)
        assert all(p.realisations == realisations for p in pairs)
        assert len(paper) == 45 * realisations + 9
        cfg = pairs[0].config
        assert cfg.run["final_time"] == 5000.0
        assert cfg.run["equilibration_time"] == 1000.0
        quick = Study.from_toml(STUDIES / f"{name}.toml", scale="quick")
        assert quick.scale == "quick"
        assert len(quick) == 4 * 2 + 9
        assert [p.label for p in quick.points if p.kind == "competition"] == [
            "H=20,L=0",
            "H=2,L=-20",
            "H=20,L=5",
            "H=0,L=0",
        ]
        assert quick.points[0].config.run["final_time"] == 200.0


def test_all_pairs_put_the_higher_e_first():
    s = study()
    assert [p.degradation_factors for p in s.points] == [(20.0, 0.0), (20.0, -20.0), (0.0, -20.0)]
    assert [p.label for p in s.points] == ["H=20,L=0", "H=20,L=-20", "H=0,L=-20"]
    cfg = s.points[1].config
    assert cfg.clones == [
        {"name": "H", "degradation_factor": 20.0},
        {"name": "L", "degradation_factor": -20.0},
    ]


def test_neutral_pairs_infinite_values_and_homeostasis():
    s = study(with_study_keys("neutral = true\ninfinite = true\nhomeostasis = true"))
    pairs = [p for p in s.points if p.kind == "competition"]
    assert len(pairs) == 5 * 4 // 2 + 5  # E in {inf, 20, 0, -20, -inf}, neutral included
    assert pairs[0].label == "H=inf,L=inf"
    assert pairs[1].label == "H=inf,L=20"
    assert "H=-inf,L=-inf" in [p.label for p in pairs]
    homeostasis = [p for p in s.points if p.kind == "homeostasis"]
    assert [p.label for p in homeostasis] == ["E=20", "E=0", "E=-20", "E=inf", "E=-inf"]
    assert homeostasis[3].config.clones == [{"name": "A", "degradation_factor": math.inf}]
    assert all(p.realisations == 1 for p in homeostasis)


def test_an_explicit_pair_list_is_ordered_h_first():
    s = study(with_study_keys("pairs = [[0, 20], [-5, -5], [-inf, 2]]"))
    assert [p.label for p in s.points] == ["H=20,L=0", "H=-5,L=-5", "H=2,L=-inf"]


def test_sweep_axes_multiply_the_state_points():
    text = BASE + '\n[sweep]\nmodel.growth_rate = [0.05, 0.1]\n"geometry.size" = [[6, 6], [8, 8]]\n'
    s = study(text)
    assert len(s.points) == 3 * 2 * 2
    p = s.points[1]
    assert p.label == "H=20,L=0,model.growth_rate=0.05,geometry.size=8x8"
    assert p.axes == (("model.growth_rate", 0.05), ("geometry.size", [8.0, 8.0]))
    assert p.config.model["growth_rate"] == 0.05
    assert p.config.geometry["size"] == [8.0, 8.0]
    assert len(s) == 12 * 2


def test_scale_presets_override_study_and_config_values():
    text = BASE + (
        "\n[scale.quick]\nstudy.realisations = 1\nstudy.pairs = [[20, 0]]\nrun.final_time = 1.0\n"
    )
    assert len(study(text)) == 3 * 2
    quick = study(text, scale="quick")
    assert [p.label for p in quick.points] == ["H=20,L=0"]
    assert quick.points[0].realisations == 1
    assert quick.points[0].config.run["final_time"] == 1.0
    assert quick.points[0].config.geometry["size"] == [6.0, 6.0]  # the base value stays


def test_seed_derivation_is_stable():
    """The documented formula (docs/sweeps.md, Seeds), with hard-coded values: a change of the
    derivation would silently change every study's results, so it must fail here."""
    assert realisation_seed(2025, "H=20,L=0", 0) == 3623122110867835611
    assert realisation_seed(7, "E=-inf,model.growth_rate=0.05", 3) == 2411884909161818278
    text = "turnover-study-seed-v1\n2025\nH=20,L=0\n0"
    by_hand = int.from_bytes(hashlib.sha256(text.encode()).digest()[:8], "big") >> 1
    assert by_hand == 3623122110867835611
    paper = Study.from_toml(STUDIES / "periodic-2d.toml")
    r = paper.realisation("H=20,L=0", 0)
    assert r.seed == 3623122110867835611
    assert r.config().run["seed"] == r.seed
    assert str(r.run_dir) == "runs/H=20,L=0/r0000"
    seeds = [r.seed for r in paper.realisations()]
    assert len(set(seeds)) == len(seeds)
    assert all(0 <= s < 2**63 for s in seeds)


def test_seeds_do_not_depend_on_the_rest_of_the_study():
    """A realisation's seed is a function of (study seed, state point, index) alone."""
    small = study(with_study_keys("pairs = [[20, 0]]"))
    large = study(BASE.replace("realisations = 2", "realisations = 5"))
    assert small.realisation("H=20,L=0", 1).seed == large.realisation("H=20,L=0", 1).seed
    other = study(BASE.replace("seed = 7", "seed = 8"))
    assert other.realisation("H=20,L=0", 1).seed != large.realisation("H=20,L=0", 1).seed


def test_the_run_order_is_by_point_or_by_share_of_the_ensemble():
    """`schedule` is the order a sweep starts the runs in; "balanced" fills every point at the
    same pace."""
    keys = with_study_keys("homeostasis = true").replace("realisations = 2", "realisations = 4")
    by_point = study(keys)
    assert [r.id for r in by_point.schedule()] == [r.id for r in by_point.realisations()]
    assert [r.id for r in by_point.schedule()][3:5] == ["H=20,L=0/r0003", "H=20,L=-20/r0000"]
    balanced = study(keys.replace("homeostasis = true", 'homeostasis = true\norder = "balanced"'))
    pairs = ["H=20,L=0", "H=20,L=-20", "H=0,L=-20"]
    expected = [(p, "r0000") for p in pairs] + [(p, "r0001") for p in pairs]
    # the homeostasis points (one run each) when the pairs' ensembles are half done
    expected += [("E=20", "r0000"), ("E=0", "r0000"), ("E=-20", "r0000")]
    expected += [(p, "r0002") for p in pairs] + [(p, "r0003") for p in pairs]
    assert [(r.point.label, r.name) for r in balanced.schedule()] == expected
    # the same runs with the same seeds: the order is not part of a run's identity
    assert sorted((r.id, r.seed) for r in balanced.schedule()) == sorted(
        (r.id, r.seed) for r in by_point.schedule()
    )


BAD = [
    ("seed = 7\n", "", "study.seed: required"),
    ("seed = 7\n", "seed = -1\n", "study.seed = -1: allowed an integer in [0, 2^63)"),
    ("seed = 7\n", "seed = 7\ncolour = 1\n", "study.colour: unknown key; allowed: name, seed"),
    ("realisations = 2\n", "realisations = 0\n", "study.realisations = 0: allowed an integer >= 1"),
    ("realisations = 2\n", "", "study.realisations: required"),
    ("[20, 0, -20]", "[20, 0, 20]", "study.degradation_factors: 20 appears twice"),
    ("[20, 0, -20]", "[20, nan]", "nan is not a degradation factor; allowed any number but NaN"),
    ("[20, 0, -20]", '[20, "x"]', "'x' is not a degradation factor"),
    ("[20, 0, -20]", "[]", "study.degradation_factors = []: allowed a non-empty list"),
    (
        "realisations = 2\n",
        'realisations = 2\npairs = "some"\n',
        "study.pairs = 'some': allowed 'all', 'none' or a list of pairs",
    ),
    ("realisations = 2\n", "realisations = 2\npairs = [[1, 2, 3]]\n", "is not a pair"),
    (
        "realisations = 2\n",
        "realisations = 2\npairs = [[1, 2], [2, 1]]\n",
        "the pair [2, 1] appears twice",
    ),
    ("realisations = 2\n", 'realisations = 2\npairs = "none"\n', "the study has no runs"),
    ("realisations = 2\n", 'realisations = 2\nscale = "huge"\n', "study.scale = 'huge'"),
    ("realisations = 2\n", 'realisations = 2\nscale = "quick"\n', "no [scale.quick] table"),
    ("realisations = 2\n", "realisations = 2\nneutral = 1\n", "study.neutral = 1: allowed true"),
    (
        "realisations = 2\n",
        'realisations = 2\norder = "random"\n',
        "study.order = 'random': allowed 'points' or 'balanced'",
    ),
    (
        "[run]\n",
        "[[clones]]\nname = 'X'\ndegradation_factor = 1.0\n[run]\n",
        "clones.X (state point H=20,L=0): an extra clone of a study must be passive",
    ),
    (
        "[run]\n",
        "[[clones]]\nname = 'H'\ndegradation_factor = 1.0\n[run]\n",
        "clones.H.degradation_factor: the E of the study's clone H is set by study.pairs",
    ),
    ("[run]\n", "[run]\nseed = 3\n", "run.seed: derived for every realisation"),
    ("[run]\n", "[scale.medium]\n[run]\n", "[scale.medium]: unknown scale"),
    ("size = [6.0, 6.0]", "size = [2.0, 2.0]", "base config (state point H=20,L=0): "),
    ("[run]\n", "[modle]\ngrowth_rate = 1.0\n[run]\n", "modle"),
    ("final_time = 3.0", "final_time = -5.0", "final_time"),
    (
        "[run]\n",
        "[sweep]\nmodel.growth_rate = [0.1, -1.0]\n[run]\n",
        "sweep.model.growth_rate = -1.0",
    ),
    ("[run]\n", "[sweep]\nmodel.growth_rate = 0.1\n[run]\n", "allowed a non-empty list"),
    ("[run]\n", "[sweep]\nrun.seed = [1, 2]\n[run]\n", "sweep.run.seed: seeds are derived"),
    ("[run]\n", "[sweep]\nclones.0.name = ['a']\n[run]\n", "sweep.clones.0.name: name the clone"),
    ("[run]\n", "[sweep]\nclones.H.name = ['a']\n[run]\n", "sweep.clones.H.name: the names"),
    ("[run]\n", "[sweep]\nmodel.nonsense = [1]\n[run]\n", "nonsense"),
    ("dt = 0.001", "dt = 0.001\n[study", "not valid TOML"),
]


@pytest.mark.parametrize(("old", "new", "message"), BAD)
def test_a_bad_study_file_names_the_field_and_what_is_allowed(old, new, message):
    text = BASE.replace(old, new, 1)
    assert text != BASE
    with pytest.raises(StudyError) as e:
        study(text)
    assert message in str(e.value)
    assert str(e.value).startswith("s.toml: ")
    assert "\n" not in str(e.value)
    assert isinstance(e.value, ConfigError)


def test_every_generated_config_is_validated(tmp_path):
    """A sweep value that only one state point reaches still fails before anything runs."""
    text = BASE + '\n[sweep]\n"geometry.size" = [[6, 6], [6, 1]]\n'
    with pytest.raises(StudyError, match=r"sweep\.geometry\.size = \[6, 1\]: .*geometry\.size"):
        study(text)


def test_a_bad_study_file_fails_before_anything_is_written(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(BASE.replace("realisations = 2", "realisations = -3"))
    out = tmp_path / "study"
    result = CliRunner().invoke(main, ["sweep", str(bad), "--out", str(out), "--quiet"])
    assert result.exit_code == 1
    lines = result.output.strip().splitlines()
    assert lines == [f"Error: {bad}: study.realisations = -3: allowed an integer >= 1"]
    assert not out.exists()


def test_a_missing_study_file():
    with pytest.raises(StudyError, match=r"nope\.toml: study file not found"):
        Study.from_toml("nope.toml")


def test_realisation_names_and_lookup():
    s = study(BASE.replace("realisations = 2", "realisations = 12000"))
    r = s.realisation("H=0,L=-20", 11999)
    assert r.name == "r11999"
    assert s.realisation("H=0,L=-20", 7).name == "r00007"
    assert r.id == "H=0,L=-20/r11999"
    with pytest.raises(StudyError, match="no realisation 12000"):
        s.realisation("H=0,L=-20", 12000)
    with pytest.raises(StudyError, match="no state point"):
        s.realisation("H=1,L=0", 0)


def test_the_config_of_a_realisation_is_a_plain_run_config():
    r = study().realisation("H=20,L=0", 1)
    cfg = r.config()
    assert isinstance(cfg, Config)
    assert Config.from_toml_text(cfg.to_toml()) == cfg
    assert cfg.run["seed"] == realisation_seed(7, "H=20,L=0", 1)


def test_the_format_modules_import_no_workflow_and_stay_light():
    """turnover.io owns the file formats and never imports the workflow (runner, sweep, study,
    cli, figures); the study file and the study directory's names import without xarray,
    dask, h5py or gsd (the command line imports the study module to list its scales)."""
    import ast
    import subprocess
    import sys

    io_dir = Path(__file__).parents[1] / "python" / "turnover" / "io"
    workflow = {"runner", "sweep", "study", "cli", "figures"}
    for path in io_dir.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
            for name in names:
                parts = name.split(".")
                assert not (parts[0] == "turnover" and len(parts) > 1 and parts[1] in workflow), (
                    f"{path.name} imports {name}"
                )
    code = (
        "import sys, turnover.study, turnover.io.study_dir, turnover.io.run_dir\n"
        "print(sorted(m for m in ('xarray', 'dask', 'h5py', 'gsd', 'distributed')"
        " if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
