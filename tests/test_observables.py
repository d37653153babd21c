"""turnover.io.observables: the Dataset built from observe() sums, its formulas, the netCDF
round trip.

Formulas (docs/output.md, observables.nc): fitness N_clone / N^t; active density alive / A;
virial pressure P = tr(sum r (x) F + sum b f_s e (x) e) / (D A); stress sigma = -(1/A) sum r (x)
F; per annulus k the area-weighted sums, local pressure = virial share / (2 A_k); per region the
sums over its annuli, divided after summing.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from conftest import assert_datasets_equal, two_clones
from turnover import Config, Simulation, State, __version__
from turnover._provenance import git_commit
from turnover.io.observables import (
    SCHEMA_VERSION,
    append_observations,
    observations_to_dataset,
    read_observables,
    write_observables,
)

K = 100.0  # Hertz prefactor, docs/model.md, Contact force


def disk(radius: float = 8.0, **fields) -> Config:
    base = dict(
        geometry={"kind": "disk", "radius": radius},
        clones=two_clones(),
        run={"equilibration_time": 12.0, "final_time": 0.0, "seed": 2},
        init={"density": 0.3},
    )
    base.update(fields)
    return Config(**base)


@pytest.fixture(scope="module")
def disk_run():
    """Observations and states of a crowded disk, every 2 time units from the fill."""
    cfg = disk(observe={"regions": {"outer": [8, 9], "bulk": [0], "middle": [4, 5, 4]}})
    sim = Simulation(cfg)
    obs, states, scales = [], [], []
    for t in np.arange(-12.0, 0.1, 2.0):
        sim.run(until=t)
        obs.append(sim.observe())
        states.append(sim.state())
        scales.append(sim.degradation_scales())
    return cfg, obs, states, scales


def test_dimensions_coordinates_and_attributes(disk_run):
    cfg, obs, _, _ = disk_run
    ds = observations_to_dataset(obs, cfg, seed=2, created="2026-01-01T00:00:00+00:00")
    assert dict(ds.sizes) == {
        "time": 7,
        "clone": 2,
        "clone_other": 2,
        "i": 2,
        "j": 2,
        "annulus": 10,
        "region": 3,
    }
    np.testing.assert_array_equal(ds.time, [o.time for o in obs])
    np.testing.assert_array_equal(ds.step, [o.step for o in obs])
    assert list(ds.clone.values) == ["H", "L"]
    np.testing.assert_array_equal(ds.degradation_factor, [20.0, 0.0])
    assert list(ds.region.values) == ["bulk", "middle", "outer"]  # as resolved (sorted)
    assert list(ds.i.values) == list(ds.j.values) == ["x", "y"]
    edges = 8.0 * np.sqrt(np.arange(11) / 10)
    np.testing.assert_allclose(ds.annulus_inner_radius, edges[:-1], rtol=1e-15)
    np.testing.assert_allclose(ds.annulus_outer_radius, edges[1:], rtol=1e-15)
    np.testing.assert_allclose(ds.annulus_area, math.pi * 64 / 10, rtol=1e-12)  # equal areas
    assert ds.region_annuli.sel(region="middle").values.nonzero()[0].tolist() == [4, 5]
    np.testing.assert_allclose(ds.region_area, [1, 2, 2] * np.asarray(math.pi * 6.4))
    for name, var in ds.variables.items():
        if name not in ("clone", "clone_other", "i", "j", "region", "region_annuli", "annulus"):
            assert var.attrs.get("units"), name
        assert var.attrs.get("long_name"), name
    assert ds.active_density.attrs["units"] == "1/node diameter^2"
    assert ds.virial_pressure.attrs["units"] == "force unit/node diameter"
    assert ds.attrs["config"] == cfg.to_toml()
    assert Config.from_toml_text(ds.attrs["config"]) == cfg
    assert ds.attrs["seed"] == 2
    assert ds.attrs["turnover_version"] == __version__
    assert ds.attrs["git_commit"] == git_commit()
    assert ds.attrs["schema_version"] == SCHEMA_VERSION == 1
    assert ds.attrs["geometry"] == "disk"
    assert ds.attrs["created"] == "2026-01-01T00:00:00+00:00"


def test_netcdf_round_trip_keeps_values_and_attributes(disk_run, tmp_path):
    cfg, obs, _, _ = disk_run
    ds = observations_to_dataset(obs, cfg, seed=2**64 - 1)
    path = write_observables(ds, tmp_path / "observables.nc")
    assert [p.name for p in tmp_path.iterdir()] == ["observables.nc"]  # no temporary left
    back = read_observables(path)
    xr.testing.assert_identical(back, ds)  # values, dims, coordinates, every attribute
    assert back.attrs == ds.attrs
    assert back.attrs["seed"] == 2**64 - 1
    for name, var in ds.variables.items():
        assert back[name].dtype.kind == var.dtype.kind, name
    # also with xarray alone, as a user opens it
    with xr.open_dataset(path, engine="h5netcdf") as opened:
        assert int(opened.count_total.isel(time=-1).sum()) == int(ds.count_total[-1].sum())


def test_counts_equal_a_direct_count_of_the_state(disk_run):
    cfg, obs, states, scales = disk_run
    ds = observations_to_dataset(obs, cfg, seed=2)
    threshold = cfg.model["effective_removal_threshold"]
    assert int(ds.count_dead.sum()) > 0, "no dead cells: the test would not cover them"
    for k, (st, s) in enumerate(zip(states, scales, strict=True)):
        alive = np.bincount(st.clone[st.alive], minlength=2)
        dead = np.bincount(st.clone[~st.alive], minlength=2)
        interacting = np.bincount(st.clone[st.alive | (s >= threshold)], minlength=2)
        np.testing.assert_array_equal(ds.count_alive[k], alive)
        np.testing.assert_array_equal(ds.count_dead[k], dead)
        np.testing.assert_array_equal(ds.count_total[k], alive + dead)
        np.testing.assert_array_equal(ds.count_interacting[k], interacting)
        np.testing.assert_allclose(ds.fitness[k], (alive + dead) / len(st), rtol=1e-15)
        assert ds.active_density[k] == pytest.approx(alive.sum() / (math.pi * 64), rel=1e-15)
        # the area weights of every cell sum to 1
        assert float(ds.annulus_total[k].sum()) == pytest.approx(len(st), rel=1e-12)
        np.testing.assert_allclose(ds.annulus_alive[k].sum("annulus"), alive, rtol=1e-12)


def test_pressures_and_local_quantities_follow_the_formulas(disk_run):
    cfg, obs, _, _ = disk_run
    ds = observations_to_dataset(obs, cfg, seed=2)
    area = math.pi * 64
    a_k = math.pi * 64 / 10
    regions = {"bulk": [0], "middle": [4, 5], "outer": [8, 9]}
    for k, o in enumerate(obs):
        vc, vb = o.virial_contact, o.virial_backbone
        assert ds.virial_pressure[k] == pytest.approx(np.trace(vc + vb) / (2 * area), rel=1e-14)
        np.testing.assert_allclose(ds.stress_contact[k], -vc / area, rtol=1e-15)
        np.testing.assert_allclose(ds.stress_backbone[k], -vb / area, rtol=1e-15)
        np.testing.assert_allclose(ds.stress_total[k], -(vc + vb) / area, rtol=1e-14)
        np.testing.assert_array_equal(ds.virial_wall[k], o.virial_wall)
        assert ds.wall_force_per_length[k] == pytest.approx(
            o.wall_force / (2 * math.pi * 8.0), rel=1e-15
        )
        n_alive, n_all = o.alive.sum(), o.alive.sum() + o.dead.sum()
        f_alive = o.backbone_force_alive.sum()
        assert ds.backbone_force_alive_mean[k] == pytest.approx(f_alive / n_alive, rel=1e-14)
        assert ds.backbone_force_all_mean[k] == pytest.approx(
            (f_alive + o.backbone_force_dead.sum()) / n_all, rel=1e-14
        )
        with np.errstate(invalid="ignore"):
            per_clone = o.backbone_force_alive / o.alive
        np.testing.assert_allclose(ds.backbone_force_alive_mean_per_clone[k], per_clone)
        # per annulus
        w_alive, w_dead = o.annuli.alive, o.annuli.dead
        np.testing.assert_allclose(ds.annulus_virial_pressure[k], o.annuli.virial / (2 * a_k))
        np.testing.assert_allclose(ds.annulus_active_density[k], w_alive.sum(1) / a_k)
        with np.errstate(invalid="ignore", divide="ignore"):
            np.testing.assert_allclose(
                ds.annulus_fitness[k], (w_alive + w_dead) / (w_alive + w_dead).sum(1)[:, None]
            )
            np.testing.assert_allclose(
                ds.annulus_nematic_order[k], o.annuli.nematic / o.annuli.weight
            )
            np.testing.assert_allclose(
                ds.annulus_backbone_force_alive_mean[k],
                o.annuli.backbone_force_alive / w_alive.sum(1),
            )
        # per region: sum over its annuli first, then divide
        for name, annuli in regions.items():
            r = ds.sel(region=name).isel(time=k)
            total = (w_alive + w_dead)[annuli].sum(0)
            assert float(r.region_virial_pressure) == pytest.approx(
                o.annuli.virial[annuli].sum() / (2 * a_k * len(annuli)), rel=1e-13
            )
            np.testing.assert_allclose(r.region_fitness, total / total.sum(), rtol=1e-13)
            np.testing.assert_allclose(r.region_alive, w_alive[annuli].sum(0), rtol=1e-13)
            assert float(r.region_active_density) == pytest.approx(
                w_alive[annuli].sum() / (a_k * len(annuli)), rel=1e-13
            )
            assert float(r.region_nematic_order) == pytest.approx(
                o.annuli.nematic[annuli].sum() / o.annuli.weight[annuli].sum(), rel=1e-12
            )
            assert float(r.region_backbone_force_alive_mean) == pytest.approx(
                o.annuli.backbone_force_alive[annuli].sum() / w_alive[annuli].sum(),
                rel=1e-12,
            )


def hand_cells(config: Config) -> Simulation:
    """Cells A and B, round (b = 0, g = 0: w = 1/2) at distance 0.9, so their 2 x 2 node
    pairs overlap by delta = 0.1 with W = 1/4; cell C far away with g = 1/2, b = 0.3 along x,
    so its backbone is compressed by 2R g - b = 0.2."""
    state = State(
        time=0.0,
        clone=[0, 0, 1],
        center=[[2.0, 2.0], [2.9, 2.0], [6.0, 6.0]],
        angle=[0.0, 0.0, 0.0],
        separation=[0.0, 0.0, 0.3],
        growth_progress=[0.0, 0.0, 0.5],
    )
    if config.geometry["kind"] == "periodic-1d":
        state = State(
            time=0.0,
            clone=[0, 0, 1],
            center=[[2.0, 0.0], [2.9, 0.0], [6.0, 0.0]],
            angle=[0.0, 0.0, 0.0],
            separation=[0.0, 0.0, 0.3],
            growth_progress=[0.0, 0.0, 0.5],
        )
    return Simulation.from_state(config, state)


@pytest.mark.parametrize(
    ("geometry", "d", "area"),
    [
        ({"kind": "periodic-2d", "size": [10.0, 10.0]}, 2, 100.0),
        ({"kind": "periodic-1d", "length": 10.0}, 1, 10.0),
    ],
)
def test_virial_pressure_of_hand_computed_cells(geometry, d, area):
    cfg = Config(geometry=geometry, clones=two_clones(), model={"lifecycle": False})
    sim = hand_cells(cfg)
    # contacts A-B: 4 pairs of r . F = r K W delta^{3/2}, r = 0.9, W = 1/4, delta = 0.1
    contact = 4 * 0.9 * K * 0.25 * 0.1**1.5
    # backbone of C: b f_s with f_s = K_int (2R g - b)^{3/2} = 100 * 0.2^{3/2}
    f_s = K * 0.2**1.5
    backbone = 0.3 * f_s
    ds = observations_to_dataset([sim.observe()], cfg, seed=1)
    assert float(ds.virial_pressure[0]) == pytest.approx((contact + backbone) / (d * area))
    np.testing.assert_allclose(
        ds.stress_contact[0], [[-contact / area, 0.0], [0.0, 0.0]], atol=1e-12
    )
    np.testing.assert_allclose(
        ds.stress_backbone[0], [[-backbone / area, 0.0], [0.0, 0.0]], atol=1e-12
    )
    np.testing.assert_allclose(ds.backbone_force_alive_mean_per_clone[0], [0.0, f_s])
    assert float(ds.backbone_force_alive_mean[0]) == pytest.approx(f_s / 3)
    np.testing.assert_allclose(ds.fitness[0], [2 / 3, 1 / 3])
    assert float(ds.active_density[0]) == pytest.approx(3 / area)
    if d == 1:
        assert ds.active_density.attrs["units"] == "1/node diameter"
        assert ds.virial_pressure.attrs["units"] == "force unit"
    assert "annulus" not in ds.dims
    assert "wall_force_per_length" not in ds


@pytest.mark.parametrize(("offset", "phi"), [(math.pi / 2, -1.0), (0.0, 1.0)])
def test_nematic_order_of_tangential_and_radial_cells(offset, phi):
    """Phi = -1 for a ring of tangential cells, +1 for radial ones (paper Eq. (7))."""
    cfg = Config(
        geometry={"kind": "disk", "radius": 25.0},
        clones=two_clones(),
        model={"lifecycle": False},
        observe={"regions": {"ring": [2]}},
    )
    theta = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    rho = 12.4  # annulus 2 is [11.18, 13.69]
    state = State(
        clone=[0] * 8,
        center=np.stack([rho * np.cos(theta), rho * np.sin(theta)], axis=1),
        angle=np.angle(np.exp(1j * (theta + offset))),
        separation=[0.5] * 8,
        growth_progress=[0.5] * 8,
    )
    ds = observations_to_dataset([Simulation.from_state(cfg, state).observe()], cfg, seed=1)
    order = ds.annulus_nematic_order[0].values
    assert order[2] == pytest.approx(phi, abs=1e-12)
    assert np.isnan(np.delete(order, 2)).all()  # empty annuli
    assert float(ds.region_nematic_order[0, 0]) == pytest.approx(phi, abs=1e-12)
    np.testing.assert_allclose(ds.annulus_alive[0, 2], [8.0, 0.0], rtol=1e-12)


def test_a_clone_without_cells_gives_nan_means_and_zero_fitness():
    cfg = Config(
        geometry={"kind": "periodic-2d", "size": [10.0, 10.0]},
        clones=two_clones(),
        model={"lifecycle": False},
    )
    state = State(
        clone=[0], center=[[5.0, 5.0]], angle=[0.0], separation=[0.0], growth_progress=[0.0]
    )
    ds = observations_to_dataset([Simulation.from_state(cfg, state).observe()], cfg, seed=1)
    np.testing.assert_array_equal(ds.fitness[0], [1.0, 0.0])
    assert ds.backbone_force_alive_mean_per_clone[0, 0] == 0.0
    assert np.isnan(ds.backbone_force_alive_mean_per_clone[0, 1])


def test_appending_equals_building_at_once(disk_run):
    cfg, obs, _, _ = disk_run
    whole = observations_to_dataset(obs, cfg, seed=2)
    first = observations_to_dataset(obs[:3], cfg, seed=2, created="first")
    joined = append_observations(first, observations_to_dataset(obs[3:], cfg, seed=2))
    assert_datasets_equal(joined, whole)
    assert joined.attrs["created"] == "first"


def test_no_observations_is_an_error(disk_run):
    with pytest.raises(ValueError, match="at least one"):
        observations_to_dataset([], disk_run[0], seed=1)


def test_interface_and_mixing_follow_the_contact_counts(disk_run):
    cfg, obs, _, _ = disk_run
    ds = observations_to_dataset(obs, cfg, seed=2)
    for k, o in enumerate(obs):
        c = np.asarray(o.contacts)
        np.testing.assert_array_equal(c, c.T)
        alive = np.asarray(o.alive, dtype=float)
        x = alive / alive.sum()
        unlike = c[0, 1]
        assert ds.interface_per_cell[k] == pytest.approx(unlike / alive.sum(), rel=1e-12)
        total = c[0, 0] + c[1, 1] + unlike
        if total == 0:
            assert np.isnan(ds.contact_mixing[k])
            continue
        mixing = unlike / total / (1 - (x**2).sum())
        assert ds.contact_mixing[k] == pytest.approx(mixing, rel=1e-12)
    # labels are drawn independently of position (protocol random-labels): mixed clones,
    # contact_mixing = 1 up to the sampling error of the few hundred contacts
    total = int(np.triu(obs[-1].contacts).sum())
    assert total > 200
    assert float(ds.contact_mixing[-1]) == pytest.approx(1.0, abs=4 / np.sqrt(total))


def test_motile_cells_give_their_speed_and_polar_order_and_passive_cells_no_fitness():
    """Three isolated cells: two of a motile clone with f_a = 0.4 at isotropic mobilities
    mu_par = mu_perp = 1/2 (speed mu0 f_a / 2 = 0.2 whatever the polarity), their polarities
    at 0 and pi/2 (polar order |(1, 1)| / 2 = 1/sqrt 2); one of a passive clone, which has no
    share of the fitness (docs/model.md, Cell types and Motility)."""
    cfg = Config(
        geometry={"kind": "periodic-2d", "size": [20.0, 20.0]},
        clones=[
            {"name": "M", "degradation_factor": 0.0, "self_propulsion": 0.4},
            {"name": "P", "degradation_factor": 0.0, "growth_rate": 0.0, "death_rate": 0.0},
        ],
        model={"lifecycle": False},
    )
    state = State(
        clone=[0, 0, 1],
        center=[[3.0, 3.0], [10.0, 10.0], [16.0, 4.0]],
        angle=[0.3, 1.0, 0.0],
        separation=[0.5, 0.5, 0.5],
        growth_progress=[0.5, 0.5, 0.5],
        polarity=[0.0, math.pi / 2, 1.0],
    )
    ds = observations_to_dataset([Simulation.from_state(cfg, state).observe()], cfg, seed=1)
    assert float(ds.mean_speed[0, 0]) == pytest.approx(0.2, rel=1e-12)
    assert float(ds.mean_speed[0, 1]) == 0.0
    assert float(ds.polar_order[0, 0]) == pytest.approx(1 / math.sqrt(2), rel=1e-12)
    assert float(ds.polar_order[0, 1]) == pytest.approx(1.0, rel=1e-12)
    assert float(ds.fitness[0, 0]) == 1.0
    assert np.isnan(ds.fitness[0, 1])
