"""Study-level analyses on synthetic data with known answers and on an engine state:
homeostasis and pair tables, radial profiles, region series, PID over time."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from turnover import Config, Simulation, State
from turnover.analysis.confinement import annulus_radius, radial_profiles
from turnover.analysis.pid_time import pid_over_time, pid_samples
from turnover.analysis.tables import homeostasis_table, pair_table, point_config
from turnover.analysis.theory import active_fraction
from turnover.io.observables import observations_to_dataset


def homeostasis_study(levels: dict[float, list[float]], n_time: int = 60) -> xr.Dataset:
    """Homeostasis runs whose series are constant: rho_h = level, P_h = 2 level, virial =
    3 level, alive fraction 0.9 (90 of 100 interacting cells), in a domain of area 100; the
    config stored with them (as `load_study` does) has the engine's default model."""
    config = Config(clones=[{"name": "A", "degradation_factor": 0.0}])
    e_values = list(levels)
    n_real = max(len(v) for v in levels.values())
    shape = (len(e_values), n_real, n_time)
    level = np.full(shape, np.nan)
    finished = np.zeros(shape[:2], dtype=bool)
    for p, e in enumerate(e_values):
        for r, value in enumerate(levels[e]):
            level[p, r] = value
            finished[p, r] = True
    ones = np.ones((*shape, 1))
    return xr.Dataset(
        {
            "count_total": (("point", "realisation", "time", "clone"), 100 * ones),
            "count_alive": (("point", "realisation", "time", "clone"), 90 * ones),
            "count_interacting": (("point", "realisation", "time", "clone"), 100 * ones),
            "active_density": (("point", "realisation", "time"), level),
            "backbone_force_alive_mean": (("point", "realisation", "time"), 2 * level),
            "virial_pressure": (("point", "realisation", "time"), 3 * level),
        },
        coords={
            "point": [f"E={e:g}" for e in e_values],
            "realisation": np.arange(n_real),
            "time": np.arange(n_time, dtype=float) * 5.0,
            "clone": ["A"],
            "E": ("point", e_values),
            "degradation_factor": (("point", "clone"), np.array(e_values)[:, None]),
            "finished": (("point", "realisation"), finished),
            "measure": ("point", np.full(len(e_values), 100.0)),
        },
        attrs={"config": config.to_toml()},
    )


def test_homeostasis_table_of_constant_series():
    table = homeostasis_table(homeostasis_study({0.0: [1.0, 1.2], 20.0: [1.5], -20.0: [0.8]}))
    assert table["E"].values.tolist() == [-20.0, 0.0, 20.0]
    np.testing.assert_allclose(table["rho_h"], [0.8, 1.1, 1.5], rtol=1e-12)
    np.testing.assert_allclose(table["P_h"], [1.6, 2.2, 3.0], rtol=1e-12)
    np.testing.assert_allclose(table["virial_pressure"], [2.4, 3.3, 4.5], rtol=1e-12)
    # two realisations: the standard error over them, s / sqrt(2) = 0.1; one: its block error
    assert float(table["rho_h_err"].sel(E=0.0)) == pytest.approx(0.1, rel=1e-12)
    assert float(table["rho_h_err"].sel(E=20.0)) == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(table["alive_fraction"], 0.9, rtol=1e-12)
    np.testing.assert_allclose(table["rho_t"], 1.0, rtol=1e-12)  # 100 cells / area 100
    np.testing.assert_allclose(
        table["alive_fraction_theory"], active_fraction(np.array([-20.0, 0.0, 20.0])), rtol=1e-12
    )
    assert table["realisations"].values.tolist() == [1, 2, 1]


def test_the_theory_of_each_state_point_takes_its_swept_model_parameters():
    """A study that sweeps model.death_rate: each point's alive_fraction_theory has its own
    k_death (`point_config`); the table keeps the first point's config for its curves."""
    study = homeostasis_study({0.0: [1.0], 20.0: [1.5]})
    study = study.assign_coords({"model.death_rate": ("point", [0.01, 0.02])})
    assert point_config(study, 1).model["death_rate"] == 0.02
    assert point_config(study, 1).model["degradation_time"] == 10.0
    table = homeostasis_table(study)
    np.testing.assert_allclose(
        table["alive_fraction_theory"],
        [active_fraction(0.0, 0.01), active_fraction(20.0, 0.02)],
        rtol=1e-12,
    )
    assert Config.from_toml_text(table.attrs["config"]).model["death_rate"] == 0.01
    bare = study.copy()
    bare.attrs = {}
    with pytest.raises(ValueError, match="no stored config"):
        homeostasis_table(bare)
    given = homeostasis_table(bare, config=point_config(study, 1))
    np.testing.assert_allclose(
        given["alive_fraction_theory"], active_fraction([0.0, 20.0], 0.02), rtol=1e-12
    )


def test_pair_table_differences_follow_the_homeostasis_table():
    homeo = homeostasis_table(homeostasis_study({0.0: [1.0], 2.0: [1.25], 20.0: [1.5]}))
    fitness = np.array([0.7, 0.4, 0.5])[:, None, None, None] * np.ones((3, 2, 4, 1))
    h = np.concatenate([fitness, 1 - fitness], axis=-1)
    competition = xr.Dataset(
        {"fitness": (("point", "realisation", "time", "clone"), h)},
        coords={
            "point": ["H=20,L=0", "H=2,L=0", "H=0,L=0"],
            "E_H": ("point", [20.0, 2.0, 0.0]),
            "E_L": ("point", [0.0, 0.0, 0.0]),
            "realisation": [0, 1],
            "time": [0.0, 1.0, 2.0, 3.0],
            "clone": ["H", "L"],
        },
    )
    table = pair_table(competition, homeo)
    np.testing.assert_allclose(table["fitness"], [0.7, 0.4, 0.5], rtol=1e-12)
    np.testing.assert_allclose(table["d_rho"], [0.5, 0.25, 0.0], rtol=1e-12)
    np.testing.assert_allclose(table["d_p"], [1.0, 0.5, 0.0], rtol=1e-12)
    assert table["neutral"].values.tolist() == [False, False, True]
    samples = pid_samples(competition, homeo)
    assert samples.attrs["n"] == 2  # the neutral pair is no sample
    np.testing.assert_allclose(samples["d_rho"], [0.5, 0.25])
    per_run = pid_samples(competition, homeo, definition="realisation")
    assert per_run.attrs["n"] == 4
    with pytest.raises(ValueError, match="definition"):
        pid_samples(competition, homeo, definition="pairs")


def test_radial_profiles_of_a_uniform_isotropic_state_are_flat():
    """Cell centres uniform in the disk with random orientations: every annulus has the same
    density up to Poisson noise and Phi = 0 up to its sampling error."""
    radius, n_cells, n_annuli = 30.0, 8000, 8
    rng = np.random.default_rng(4)
    r = radius * np.sqrt(rng.uniform(size=n_cells))
    theta = rng.uniform(0, 2 * math.pi, n_cells)
    center = np.stack([r * np.cos(theta), r * np.sin(theta)], axis=1)
    state = State(
        clone=rng.integers(0, 2, n_cells),
        center=center,
        angle=rng.uniform(0, 2 * math.pi, n_cells),
        separation=np.full(n_cells, 0.5),
        growth_progress=np.full(n_cells, 0.5),
    )
    cfg = Config(
        geometry={"kind": "disk", "radius": radius},
        clones=[
            {"name": "H", "degradation_factor": 20.0},
            {"name": "L", "degradation_factor": 0.0},
        ],
        observe={"annulus_count": n_annuli},
    )
    ds = observations_to_dataset([Simulation.from_state(cfg, state).observe()], cfg, seed=1)
    profiles = radial_profiles(ds)
    per_annulus = n_cells / n_annuli
    density = profiles["active_density"].values
    mean = n_cells / (math.pi * radius**2)
    # 1000 cells per annulus: Poisson error 3.2 %; 4 sigma
    np.testing.assert_allclose(density, mean, rtol=4 / math.sqrt(per_annulus))
    # Phi = <cos 2 theta>: standard deviation 0.71 / sqrt(1000) = 0.022 per annulus
    assert np.max(np.abs(profiles["nematic_order"].values)) < 4 * 0.71 / math.sqrt(per_annulus)
    # random labels: local fitness of H = 1/2 within its binomial error 0.016
    np.testing.assert_allclose(
        profiles["fitness"].values, 0.5, atol=4 * 0.5 / math.sqrt(per_annulus)
    )
    radii = annulus_radius(ds).values
    edges = radius * np.sqrt(np.arange(n_annuli + 1) / n_annuli)
    assert np.all((radii > edges[:-1]) & (radii < edges[1:]))


def test_pid_over_time_finds_the_predictor_that_decides_late():
    """36 pairs; the target is noise before t = 50 and equals Delta rho_h after: the unique
    information of Delta rho_h leaves the permutation null late, and only then."""
    rng = np.random.default_rng(7)
    n, times = 36, np.arange(0.0, 101.0, 10.0)
    d_rho, d_p = rng.normal(size=n), rng.normal(size=n)
    target = np.where(times[None, :] >= 50, d_rho[:, None], rng.normal(size=(n, times.size)))
    samples = xr.Dataset(
        {
            "target": (("sample", "time"), target),
            "d_rho": ("sample", d_rho),
            "d_p": ("sample", d_p),
        },
        coords={"time": times},
        attrs={"definition": "synthetic", "n": n, "region": "global"},
    )
    result = pid_over_time(samples, times=None, n_perm=100, seed=1)
    assert result.attrs["bins"] == 6  # round(sqrt(36))
    assert result["bins"].values.tolist() == [5, 6, 7]
    late = result.sel(time=slice(50, None), atom="unique1")
    assert np.all(late["value"] > late["null_hi"])
    early = result.sel(time=slice(None, 40), atom="unique1")
    assert np.mean(early["value"].values > early["null_hi"].values) <= 0.4
    # the target equals Delta rho_h: I(S1;T) = H(T), all of the target's entropy
    assert np.all(result.sel(time=slice(50, None), atom="mi_joint")["value"] > 2.0)


def test_pid_over_time_with_bayesian_blocks_has_no_bin_sweep():
    rng = np.random.default_rng(3)
    n, times = 20, np.array([0.0, 10.0])
    samples = xr.Dataset(
        {
            "target": (("sample", "time"), rng.normal(size=(n, 2))),
            "d_rho": ("sample", rng.normal(size=n)),
            "d_p": ("sample", rng.normal(size=n)),
        },
        coords={"time": times},
        attrs={"definition": "synthetic", "n": n, "region": "global"},
    )
    result = pid_over_time(samples, times=None, n_perm=10, mode="bayesian_blocks")
    assert result.sizes["bins"] == 0
    assert result.attrs["mode"] == "bayesian_blocks"
    assert np.all(result["null_lo"] <= result["null_hi"])
