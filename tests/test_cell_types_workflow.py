"""The Python workflow of clones as cell types (issue 16): a clone's parameter named in sweep
axes, --set and with_values; analyses that read each clone's own rates; fitness over the
competing clones; studies with a passive clone, a fill by region and annulus_radius.

Model: docs/model.md, Cell types, Initialisation (fill by region); docs/sweeps.md."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner

import turnover
from turnover import ConfigError
from turnover.analysis import (
    active_density,
    active_fraction,
    competing_clones,
    competing_share,
    degradation_rate,
    final_fitness,
    fitness_series,
    generations,
    homeostatic_values,
    model_parameters,
    point_config,
    region_fitness_series,
)
from turnover.cli import main
from turnover.dryrun import calibrate
from turnover.study import Study, StudyError
from turnover.sweep import sweep

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
PASSIVE = {"name": "P", "degradation_factor": 0.0, "growth_rate": 0.0, "death_rate": 0.0}


def pair(**h_values: float) -> turnover.Config:
    return turnover.Config(
        clones=[
            {"name": "H", "degradation_factor": 2.0, **h_values},
            {"name": "L", "degradation_factor": -20.0},
        ]
    )


# --- 1. a clone's parameter by name ---------------------------------------------------------


def test_with_values_names_a_clone_by_name():
    cfg = pair().with_values({"clones.H.death_rate": 0.02, "clones.L.self_propulsion": 0.5})
    h, low = cfg.clone_parameters()
    assert (h["death_rate"], low["death_rate"]) == (0.02, cfg.model["death_rate"])
    assert (h["self_propulsion"], low["self_propulsion"]) == (0.0, 0.5)
    # the index still works and names the same table
    assert (
        cfg.with_values({"clones.0.death_rate": 0.03}).clone_parameters()[0]["death_rate"] == 0.03
    )


def test_an_unknown_clone_is_refused_by_name():
    with pytest.raises(ConfigError) as e:
        pair().with_values({"clones.Q.death_rate": 0.02})
    assert str(e.value) == "clones.Q.death_rate: no clone named 'Q'; the clones are H, L"


def test_a_clone_value_out_of_range_names_the_field():
    with pytest.raises(ConfigError, match=r"death_rate: got -1; must be a finite number >= 0"):
        pair().with_values({"clones.H.death_rate": -1.0})


def test_turnover_run_set_names_a_clone(tmp_path):
    config = tmp_path / "c.toml"
    config.write_text(pair().to_toml())
    result = CliRunner().invoke(
        main, ["run", str(config), "--out", str(tmp_path / "r"), "--set", "clones.Q.death_rate=1"]
    )
    assert result.exit_code != 0
    assert "clones.Q.death_rate: no clone named 'Q'; the clones are H, L" in result.output


STUDY = """\
[study]
seed = 5
pairs = [[2, -20]]
realisations = 2
{study}

[sweep]
{sweep}

{clones}

[geometry]
kind = "disk"
radius = 8.0

[run]
equilibration_time = 2.0
final_time = 2.0

[observe]
every = 1.0
annulus_count = 2
"""


def study(sweep: str = "", clones: str = "", extra: str = "", **kw: object) -> Study:
    return Study.from_toml_text(
        STUDY.format(study=extra, sweep=sweep, clones=clones), source="s.toml", **kw
    )


def test_a_sweep_axis_names_a_clone_parameter():
    s = study(sweep="clones.H.death_rate = [0.005, 0.02]")
    assert [p.label for p in s.points] == [
        "H=2,L=-20,clones.H.death_rate=0.005",
        "H=2,L=-20,clones.H.death_rate=0.02",
    ]
    for point, k in zip(s.points, (0.005, 0.02), strict=True):
        h, low = point.config.clone_parameters()
        assert (h["death_rate"], low["death_rate"]) == (k, point.config.model["death_rate"])
        assert point.axes == (("clones.H.death_rate", k),)


def test_a_sweep_axis_with_an_unknown_clone_is_refused_by_name():
    with pytest.raises(StudyError) as e:
        study(sweep="clones.Q.death_rate = [0.005]")
    assert "clones.Q.death_rate: no clone named 'Q'; the clones are H, L" in str(e.value)
    with pytest.raises(StudyError, match=r"sweep\.clones\.0\.death_rate: name the clone"):
        study(sweep="clones.0.death_rate = [0.005]")
    with pytest.raises(StudyError, match="the E of the study's clones are set by the study"):
        study(sweep="clones.H.degradation_factor = [1.0]")


def test_a_clone_axis_in_homeostasis_runs_names_their_clone():
    with pytest.raises(StudyError, match=r"no clone named 'H'; the clones are A"):
        study(
            sweep="clones.H.death_rate = [0.005]",
            extra="degradation_factors = [0]\nhomeostasis = true",
        )


def test_sweep_set_names_a_clone():
    s = study(overrides={"clones.L.death_rate": 0.02})
    assert [p["death_rate"] for p in s.points[0].config.clone_parameters()] == [0.01, 0.02]
    with pytest.raises(StudyError, match=r"clones.Q.death_rate: no clone named 'Q'"):
        study(overrides={"clones.Q.death_rate": 0.02})


# --- 4. studies with extra clones -----------------------------------------------------------

P_TABLE = """\
[[clones]]
name = "P"
degradation_factor = 0.0
growth_rate = 0.0
death_rate = 0.0
"""


def test_a_study_holds_a_passive_clone_and_own_values_of_its_clones():
    s = study(clones=P_TABLE + '[[clones]]\nname = "H"\nself_propulsion = 0.5\n')
    cfg = s.points[0].config
    assert [c["name"] for c in cfg.clones] == ["H", "L", "P"]
    assert [c["degradation_factor"] for c in cfg.clones] == [2.0, -20.0, 0.0]
    assert [p["self_propulsion"] for p in cfg.clone_parameters()] == [0.5, 0.0, 0.0]
    assert cfg.competing_clones() == ["H", "L"]


def test_an_extra_clone_must_be_passive_and_the_pair_must_compete():
    competing_extra = P_TABLE.replace("growth_rate = 0.0\n", "")
    with pytest.raises(StudyError, match=r"clones.P \(state point H=2,L=-20\): an extra clone"):
        study(clones=competing_extra)
    with pytest.raises(StudyError, match=r"clones.H \(state point .*\): is passive"):
        study(clones='[[clones]]\nname = "H"\ngrowth_rate = 0.0\ndeath_rate = 0.0\n')
    with pytest.raises(StudyError, match=r"clones.H.degradation_factor: the E of the study"):
        study(clones='[[clones]]\nname = "H"\ndegradation_factor = 1.0\n')


@pytest.mark.parametrize("name", ["soft-confinement", "death-rate", "motility"])
@pytest.mark.parametrize("scale", ["paper", "quick"])
def test_the_example_studies_validate(name, scale):
    s = Study.from_toml(EXAMPLES / f"{name}.toml", scale=scale)
    assert len(s) >= 2
    for point in s.points:
        assert point.config.competing_clones() == ["H", "L"]


def test_the_soft_confinement_fill_places_its_passive_ring():
    """Fill by region: round(rho A) passive cells with centres in the ring, half grown; the
    colony (random labels) holds H and L only; the annuli are measured to R_c = 25."""
    cfg = Study.from_toml(EXAMPLES / "soft-confinement.toml").points[0].config
    assert cfg.observe["annulus_radius"] == 25.0
    assert cfg.geometry["radius"] == 30.0
    st = turnover.Simulation(cfg, seed=1).state()
    r = np.hypot(st.center[:, 0], st.center[:, 1])
    ring = st.clone == cfg.clone_index("P")
    assert ring.sum() == round(0.3 * math.pi * (30.0**2 - 25.0**2))
    assert r[ring].min() >= 25.0
    assert r[~ring].max() <= 25.0
    assert np.allclose(st.growth_progress[ring], 0.5)
    assert (~ring).sum() == round(0.3 * math.pi * 25.0**2)


def test_the_cost_estimate_of_a_study_with_regions():
    cfg = Study.from_toml(EXAMPLES / "soft-confinement.toml").points[0].config
    assert calibrate(cfg, seconds=0.05).node_steps_per_s > 0


@pytest.fixture(scope="module")
def soft_study(tmp_path_factory):
    """A tiny soft-confinement study, swept: a pair in a passive ring, t = -2 to 2."""
    root = tmp_path_factory.mktemp("soft")
    text = STUDY.format(study="", sweep="", clones=P_TABLE) + (
        "annulus_radius = 5.0\n\n[init]\n"
        "regions = [\n"
        '  { shape = { kind = "disk", radius = 5.0 }, density = 0.3 },\n'
        '  { shape = { kind = "annulus", inner_radius = 5.0, outer_radius = 8.0 }, '
        'clone = "P", density = 0.3, growth_progress = 0.5 },\n]\n'
    )
    path = root / "soft.toml"
    path.write_text(text)
    sweep(path, root / "out", scheduler="synchronous", progress=False)
    return turnover.load_study(root / "out")


def test_a_study_with_a_passive_clone_loads_with_every_clone(soft_study):
    ds = soft_study
    assert list(ds["clone"].values) == ["H", "L", "P"]
    assert ds["degradation_factor"].values.tolist() == [[2.0, -20.0, 0.0]]
    assert competing_clones(ds) == ["H", "L"]
    # passive cells never divide or die: their count stays that of the fill
    p = ds["count_total"].sel(clone="P").values
    assert (p == round(0.3 * math.pi * (8.0**2 - 5.0**2))).all()


# --- 3. fitness over the competing clones ---------------------------------------------------


def test_fitness_is_taken_over_the_competing_clones(soft_study):
    ds = soft_study
    n = ds["count_total"]
    expected = n.sel(clone="H") / (n.sel(clone="H") + n.sel(clone="L"))
    np.testing.assert_allclose(
        fitness_series(ds)["mean"].values, expected.mean("realisation").values
    )
    share = competing_share(ds)
    assert np.isnan(share.sel(clone="P")).all()
    np.testing.assert_allclose(share.sel(clone=["H", "L"]).sum("clone"), 1.0)
    final = final_fitness(ds)["mean"].values
    np.testing.assert_allclose(final, expected.isel(time=-1).mean("realisation").values)
    # the local fitness too: H and L's shares of the region's competing cells sum to 1
    local = region_fitness_series(ds, "H")["mean"] + region_fitness_series(ds, "L")["mean"]
    np.testing.assert_allclose(local.where(local.notnull(), 1.0), 1.0)


def counts_dataset(total: dict[str, list[float]], config: turnover.Config | None) -> xr.Dataset:
    names = list(total)
    n = np.array([total[c] for c in names], dtype=float).T
    ds = xr.Dataset(
        {
            "count_total": (("time", "clone"), n),
            "fitness": (("time", "clone"), n / n.sum(axis=1, keepdims=True)),
        },
        coords={"time": np.arange(n.shape[0], dtype=float), "clone": names},
    )
    if config is not None:
        ds.attrs["config"] = config.to_toml()
    return ds


def test_without_a_passive_clone_the_fitness_is_the_stored_one():
    ds = counts_dataset({"H": [3, 5], "L": [7, 5]}, pair())
    xr.testing.assert_identical(competing_share(ds), ds["fitness"])
    three = turnover.Config(clones=[*pair().clones, {**PASSIVE, "name": "X", "growth_rate": 0.1}])
    ds3 = counts_dataset({"H": [3, 5], "L": [7, 5], "X": [10, 10]}, three)
    xr.testing.assert_identical(competing_share(ds3), ds3["fitness"])  # X competes


# --- 2. analyses that use a rate -------------------------------------------------------------


def test_the_theory_reads_a_clones_own_rates():
    cfg = pair(death_rate=0.02, degradation_time=5.0)
    k_deg = degradation_rate(2.0, 5.0)
    assert degradation_rate(2.0, config=cfg, clone="H") == k_deg
    assert active_fraction(2.0, config=cfg, clone="H") == 1.0 / (1.0 + 0.02 / k_deg)
    assert active_fraction(-20.0, config=cfg, clone="L") == active_fraction(-20.0)
    assert active_density(2.0, 1.0, config=cfg, clone=0) == active_fraction(2.0, 0.02, 5.0)
    assert generations(100.0, config=cfg, clone="H") == 100.0 * 0.02 / math.log(2.0)
    assert model_parameters(cfg, "H")["death_rate"] == 0.02
    with pytest.raises(ValueError, match=r"different death_rate \(H 0.02, L 0.01\)"):
        generations(100.0, config=cfg)


def test_the_theory_without_overrides_is_unchanged():
    cfg = pair()
    for clone in (None, "H", "L"):
        assert active_fraction(0.0, config=cfg, clone=clone) == active_fraction(0.0)
        assert generations(50.0, config=cfg, clone=clone) == generations(50.0)
    assert model_parameters(cfg) == cfg.model


def test_a_passive_clone_does_not_make_the_rates_ambiguous():
    cfg = turnover.Config(clones=[{"name": "A", "degradation_factor": 0.0}, PASSIVE])
    assert generations(69.0, config=cfg) == generations(69.0)
    assert active_fraction(0.0, config=cfg, clone="P") == 1.0  # never dies


def test_the_alive_fraction_uses_the_competing_clones_and_their_own_rates():
    """Little's law per clone: 1 / (1 + k_death / k_deg(E)) with the clone's own k_death;
    the alive fraction is that of the competing clone, not of the never-dying tissue."""
    cfg = turnover.Config(
        clones=[{"name": "A", "degradation_factor": 0.0, "death_rate": 0.02}, PASSIVE]
    )
    time = np.arange(40, dtype=float)
    alive = {"A": np.full(40, 90.0), "P": np.full(40, 50.0)}
    interacting = {"A": np.full(40, 100.0), "P": np.full(40, 50.0)}
    ds = xr.Dataset(
        {
            "count_total": (("time", "clone"), np.stack([interacting["A"], interacting["P"]], 1)),
            "count_alive": (("time", "clone"), np.stack([alive["A"], alive["P"]], 1)),
            "count_interacting": (
                ("time", "clone"),
                np.stack([interacting["A"], interacting["P"]], 1),
            ),
            "active_density": ("time", np.full(40, 0.5)),
            "backbone_force_alive_mean": ("time", np.full(40, 3.0)),
            "virial_pressure": ("time", np.full(40, 1.0)),
        },
        coords={
            "time": time,
            "clone": ["A", "P"],
            "degradation_factor": ("clone", [0.0, 0.0]),
        },
        attrs={"config": cfg.to_toml()},
    )
    values = homeostatic_values(ds, t_start=0.0, block=5)
    assert float(values["alive_fraction"]) == pytest.approx(0.9)
    theory = values["alive_fraction_theory"]
    assert float(theory.sel(clone="A")) == pytest.approx(1.0 / (1.0 + 0.02 / degradation_rate(0.0)))
    assert float(theory.sel(clone="P")) == 1.0


def test_point_config_carries_a_swept_clone_parameter():
    cfg = pair()
    ds = xr.Dataset(
        coords={"point": ["a", "b"], "clones.H.death_rate": ("point", [0.005, 0.02])},
        attrs={"config": cfg.to_toml()},
    )
    assert point_config(ds, 1).clone_parameters()[0]["death_rate"] == 0.02
    assert point_config(ds, 0).clone_parameters()[1]["death_rate"] == 0.01
