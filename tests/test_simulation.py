"""turnover.Simulation: state, determinism, checkpoints, and forces derived by hand.

Force numbers follow docs/model.md (Contact force, Wall, Backbone spring): F = K W delta^{3/2}
with K = 100, W = w(g_i) w(g_j) S_i S_j, w(g) = (1 + g)/2, delta = 2R - r, R = 0.5; wall
F = K_w w S delta_w^{3/2}, K_w = K; backbone f_s = K_int sgn(D) |D|^{3/2}, D = 2R g - b,
K_int = K.
"""

from __future__ import annotations

import dataclasses
import math
import os
import re
from pathlib import Path

import numpy as np
import pytest

import turnover
from conftest import assert_states_identical, two_clones
from turnover import (
    CheckpointError,
    Config,
    ConfigError,
    Observation,
    Simulation,
    SimulationError,
    State,
    triggers,
)
from turnover.simulation import CHUNK_TIME

K = 100.0  # Hertz prefactor, docs/model.md, Contact force [INFERRED]


def w(g: float) -> float:
    """Node weight w(g) = (1 + g)/2, docs/model.md, Contact force."""
    return (1.0 + g) / 2.0


def s(e: float, g: float) -> float:
    """Degradation scale S(E, g_deg) by hand: docs/model.md, Degradation (paper Eq. (3),
    corrected)."""
    if e == math.inf:
        return 0.0 if g > 0 else 1.0
    if e == -math.inf:
        return 1.0 if g < 1 else 0.0
    if e == 0:
        return 1.0 - g
    return (math.exp(-e * g) - math.exp(-e)) / (1.0 - math.exp(-e))


def box(size: float = 12.0, **fields) -> Config:
    base = dict(
        geometry={"kind": "periodic-2d", "size": [size, size]},
        clones=two_clones(),
        run={"equilibration_time": 20.0, "final_time": 0.0, "seed": 3},
    )
    base.update(fields)
    return Config(**base)


def ring(length: float = 40.0, **fields) -> Config:
    return box(geometry={"kind": "periodic-1d", "length": length}, **fields)


def assert_nodes_match_cells(st: State) -> None:
    e = np.stack([np.cos(st.angle), np.sin(st.angle)], axis=1)
    half = 0.5 * st.separation[:, None] * e
    np.testing.assert_allclose(st.nodes[:, 0], st.center + half, rtol=0, atol=1e-12)
    np.testing.assert_allclose(st.nodes[:, 1], st.center - half, rtol=0, atol=1e-12)


# --- state -------------------------------------------------------------------------------------


def test_new_simulation_holds_the_fill_at_minus_equilibration_time():
    cfg = box()
    sim = Simulation(cfg)
    assert sim.time == -20.0
    assert sim.step == 0
    assert sim.seed == 3  # from run.seed
    assert Simulation(cfg, seed=11).seed == 11
    assert sim.config == cfg
    assert sim.dt == cfg.dt
    st = sim.state()
    assert st.time == -20.0
    # the random fill: round(density * area) cells, all alive, b = 2R g (docs/model.md,
    # Initialisation)
    assert len(st) == sim.cell_count == round(cfg.init["density"] * 12.0 * 12.0)
    assert st.alive.all()
    np.testing.assert_allclose(st.separation, st.growth_progress, atol=1e-15)


def test_state_arrays_and_node_geometry_2d():
    sim = Simulation(box())
    sim.run(until=-10.0)
    st = sim.state()
    n = len(st)
    assert n == sim.cell_count > 0
    for name, shape, kind in [
        ("id", (n,), "i"),
        ("clone", (n,), "i"),
        ("parent", (n,), "i"),
        ("center", (n, 2), "f"),
        ("angle", (n,), "f"),
        ("separation", (n,), "f"),
        ("growth_progress", (n,), "f"),
        ("death_time", (n,), "f"),
        ("alive", (n,), "b"),
        ("nodes", (n, 2, 2), "f"),
    ]:
        value = getattr(st, name)
        assert value.shape == shape, name
        assert value.dtype.kind == kind, name
    assert_nodes_match_cells(st)
    assert ((st.center >= 0) & (st.center < 12.0)).all()  # wrapped into the box [0, L)
    assert (st.separation >= 0).all()
    assert ((st.growth_progress >= 0) & (st.growth_progress < 1)).all()
    assert set(np.unique(st.clone)) <= {0, 1}
    assert len(np.unique(st.id)) == n
    assert np.isnan(st.death_time[st.alive]).all()
    dead = ~st.alive
    assert (st.death_time[dead] <= st.time).all()
    assert (st.time - st.death_time[dead] < cfg_degradation_time(sim)).all()
    # the fill has no parents; cells born since name a mother that existed
    assert (st.parent[st.id < round(0.1 * 144)] == -1).all()
    assert (st.parent[st.parent >= 0] < st.id[st.parent >= 0]).all()


def cfg_degradation_time(sim: Simulation) -> float:
    return sim.config.model["degradation_time"]


def test_1d_cells_lie_on_the_x_axis_with_angle_0_or_pi():
    sim = Simulation(ring())
    sim.run(until=-5.0)
    st = sim.state()
    assert len(st) > 0
    assert (st.center[:, 1] == 0).all()
    assert (st.nodes[:, :, 1] == 0).all()
    assert np.all(np.isclose(st.angle, 0.0, atol=1e-12) | np.isclose(st.angle, np.pi, atol=1e-12))
    assert ((st.center[:, 0] >= 0) & (st.center[:, 0] < 40.0)).all()
    assert_nodes_match_cells(st)


# --- determinism -------------------------------------------------------------------------------


def test_same_seed_gives_identical_state_and_different_seeds_differ():
    cfg = box()
    a, b, c = Simulation(cfg, seed=5), Simulation(cfg, seed=5), Simulation(cfg, seed=6)
    for sim in (a, b, c):
        sim.run(until=-15.0)
    assert_states_identical(a.state(), b.state())
    sa, sc = a.state(), c.state()
    assert len(sa) != len(sc) or not np.array_equal(sa.center, sc.center)


def test_one_and_two_threads_are_bit_identical():
    # more than one force task of 512 nodes, so that two threads share the work
    cfg = box(size=30.0, init={"density": 0.35})
    one = Simulation(cfg.replace(threads=1), seed=8)
    two = Simulation(cfg.replace(threads=2), seed=8)
    for sim in (one, two):
        sim.run(until=-12.0)
    st = one.state()
    assert (~st.alive).any(), "no death happened: the test would not cover it"
    assert (st.parent >= 0).any(), "no division happened: the test would not cover it"
    assert_states_identical(st, two.state())
    np.testing.assert_array_equal(one.forces().node_forces, two.forces().node_forces)


def test_run_in_small_chunks_equals_one_run():
    """Observation cadence does not change the trajectory (architecture, Contracts)."""
    cfg = box()
    whole, pieces = Simulation(cfg), Simulation(cfg)
    whole.run(until=-16.0)
    t = -20.0
    while t < -16.0:
        t = round(t + 0.37, 10)
        pieces.run(until=min(t, -16.0))
    assert whole.step == pieces.step == round(4.0 / cfg.dt)  # t = -20 to -16
    assert_states_identical(whole.state(), pieces.state())


def test_run_defaults_to_final_time_and_never_goes_back():
    sim = Simulation(box(run={"equilibration_time": 1.0, "final_time": 0.5}))
    sim.run()
    assert sim.time == pytest.approx(0.5, abs=1e-9)
    steps = round(1.5 / sim.config.dt)  # t = -1 to 0.5
    assert sim.step == steps
    sim.run(until=0.0)  # already past: nothing happens
    assert sim.step == steps


def test_run_until_a_time_the_clock_cannot_reach_is_refused():
    """Issue 17, item 8: from t = -20 the steps to t = 1e300 cannot be counted (t + dt == t
    long before), so the run would never end; it is refused as the config would refuse it."""
    sim = Simulation(box())
    with pytest.raises(ConfigError, match=r"^run\.final_time: got 1e300; the clock"):
        sim.run(until=1e300)
    with pytest.raises(ConfigError, match=r"^run\.final_time: got inf"):
        sim.run(until=math.inf)
    assert sim.step == 0


def test_progress_bar_runs(capsys, monkeypatch):
    from turnover import _progress

    monkeypatch.setattr(_progress, "PROGRESS_DELAY", 0.0)
    sim = Simulation(box(run={"equilibration_time": 2.0, "final_time": 0.0}))
    sim.run(progress=True)
    assert sim.time == pytest.approx(0.0, abs=1e-9)
    assert "cells" in capsys.readouterr().err


# --- checkpoints -------------------------------------------------------------------------------


def test_checkpoint_resume_is_bit_identical(tmp_path):
    """Run to 2T == run to T, save, load, run to 2T (issue 2, Checkpoints)."""
    cfg = box()
    straight = Simulation(cfg, seed=21)
    straight.run(until=-10.0)
    first = Simulation(cfg, seed=21)
    first.run(until=-15.0)
    path = first.save_checkpoint(tmp_path / "run.ckpt")
    assert path == tmp_path / "run.ckpt"
    resumed = Simulation.load_checkpoint(path)
    assert resumed.step == first.step
    assert resumed.seed == 21
    assert resumed.config == cfg
    assert_states_identical(resumed.state(), first.state())
    resumed.run(until=-10.0)
    assert resumed.step == straight.step
    assert_states_identical(resumed.state(), straight.state())
    f1, f2 = resumed.forces(), straight.forces()
    np.testing.assert_array_equal(f1.node_forces, f2.node_forces)
    np.testing.assert_array_equal(f1.backbone_force, f2.backbone_force)
    expected, got = straight.observe(), resumed.observe()
    assert expected.annuli is None  # a periodic box
    for field in dataclasses.fields(expected):
        np.testing.assert_array_equal(getattr(got, field.name), getattr(expected, field.name))


def test_checkpoint_resumes_on_another_thread_count(tmp_path):
    cfg = box()
    straight = Simulation(cfg, seed=22)
    straight.run(until=-10.0)
    first = Simulation(cfg, seed=22)
    first.run(until=-15.0)
    resumed = Simulation.load_checkpoint(first.save_checkpoint(tmp_path / "run.ckpt"), threads=2)
    assert resumed.config.threads == 2
    resumed.run(until=-10.0)
    assert_states_identical(resumed.state(), straight.state())


def test_checkpoint_write_is_atomic_and_replaces(tmp_path):
    sim = Simulation(box())
    path = tmp_path / "run.ckpt"
    path.write_bytes(b"old")
    sim.save_checkpoint(path)
    assert path.read_bytes() != b"old"
    assert os.listdir(tmp_path) == ["run.ckpt"]  # no temporary file left behind
    sim.save_checkpoint(str(path))  # str paths too
    assert Simulation.load_checkpoint(str(path)).step == 0


def _flip_bit(data: bytes, offset: int) -> bytes:
    changed = bytearray(data)
    changed[offset] ^= 0x10
    return bytes(changed)


def test_damaged_checkpoints_are_refused(tmp_path):
    sim = Simulation(box())
    sim.run(until=-19.0)
    good = sim.save_checkpoint(tmp_path / "good.ckpt").read_bytes()
    n = len(good)
    damaged = {
        "empty": b"",
        "truncated-header": good[:12],
        "truncated-half": good[: n // 2],
        "truncated-by-one": good[:-1],
        "extended": good + b"\0",
        "garbage": bytes(range(256)) * 8,
        "text": b"dt = 0.001\n",
    }
    for offset in (0, 9, 16, 30, n // 3, n // 2, n - 5, n - 1):
        damaged[f"bit-{offset}"] = _flip_bit(good, offset)
    for name, data in damaged.items():
        path = tmp_path / f"{name}.ckpt"
        path.write_bytes(data)
        with pytest.raises(CheckpointError, match=re.escape(f"{name}.ckpt")):
            Simulation.load_checkpoint(path)


def test_missing_checkpoint_names_the_path(tmp_path):
    with pytest.raises(CheckpointError, match=r"absent\.ckpt"):
        Simulation.load_checkpoint(tmp_path / "absent.ckpt")
    (tmp_path / "a-directory").mkdir()
    with pytest.raises(CheckpointError, match="a-directory"):
        Simulation.load_checkpoint(tmp_path / "a-directory")


# --- from_state and forces, by hand ------------------------------------------------------------


def cells(time=0.0, **arrays) -> State:
    n = len(arrays["center"])
    arrays.setdefault("clone", [0] * n)
    return State(time=time, **arrays)


def unit(phi: float) -> np.ndarray:
    return np.array([math.cos(phi), math.sin(phi)])


def test_from_state_round_trips_a_state():
    sim = Simulation(box())
    sim.run(until=-14.0)
    st = sim.state()
    again = Simulation.from_state(sim.config, st, seed=sim.seed)
    assert again.time == st.time
    assert_states_identical(again.state(), st)


def test_forces_do_not_step():
    sim = Simulation(box())
    sim.run(until=-19.0)
    before = sim.state()
    forces = sim.forces()
    assert len(forces) == len(before)
    assert forces.node_forces.shape == (len(before), 2, 2)
    assert sim.step == round(1.0 / sim.config.dt)  # t = -20 to -19
    assert_states_identical(sim.state(), before)


def contact_pair(phi: float, delta: float, ga: float, gb: float, ba: float, bb: float):
    """Cells A and B along the direction phi with A's node P touching B's node N (overlap
    delta); no other node pair touches."""
    u = unit(phi)
    center_a = np.array([3.0, 3.0])
    p_a = center_a + 0.5 * ba * u
    n_b = p_a + (1.0 - delta) * u
    center_b = n_b + 0.5 * bb * u
    return dict(
        center=[center_a, center_b],
        angle=[phi, phi],
        separation=[ba, bb],
        growth_progress=[ga, gb],
    ), u


def test_contact_force_is_hertz_with_node_weights_and_opposite():
    arrays, u = contact_pair(phi=0.4, delta=0.1, ga=0.5, gb=0.8, ba=0.4, bb=0.8)
    sim = Simulation.from_state(box(), cells(**arrays))
    f = sim.forces()
    magnitude = K * w(0.5) * w(0.8) * 0.1**1.5  # = 2.1345
    np.testing.assert_allclose(
        f.node_forces[0, 0], -magnitude * u, rtol=1e-9, atol=1e-12
    )  # A.P pushed back
    np.testing.assert_allclose(
        f.node_forces[1, 1], magnitude * u, rtol=1e-9, atol=1e-12
    )  # B.N pushed on
    np.testing.assert_array_equal(f.node_forces[0, 1], [0.0, 0.0])  # A.N touches nothing
    np.testing.assert_array_equal(f.node_forces[1, 0], [0.0, 0.0])
    # backbone: A is compressed by D = 2R g - b = 0.1, B is at rest
    np.testing.assert_allclose(f.backbone_force, [K * 0.1**1.5, 0.0], rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize(
    ("p", "phi"),
    [((0.3, 5.0), 0.0), ((5.0, 0.3), math.pi / 2), ((0.2, 0.25), math.pi / 4)],
    ids=["x-edge", "y-edge", "corner"],
)
def test_contact_across_the_periodic_boundary_uses_the_minimum_image(p, phi):
    """A's node N at p touches B's node P at p - 0.9 u, which lies outside the box [0, 10)
    and is given wrapped; overlap 0.1 through the boundary."""
    u = unit(phi)
    p = np.array(p)
    b = 0.4
    center_a = p + 0.5 * b * u
    center_b = np.mod(p - 0.9 * u - 0.5 * b * u, 10.0)
    st = cells(
        center=[center_a, center_b], angle=[phi, phi], separation=[b, b], growth_progress=[0.4, 0.4]
    )
    f = Simulation.from_state(box(size=10.0), st).forces()
    magnitude = K * w(0.4) ** 2 * 0.1**1.5
    np.testing.assert_allclose(f.node_forces[0, 1], magnitude * u, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(f.node_forces[1, 0], -magnitude * u, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(f.node_forces[0, 0], [0, 0], atol=1e-12)
    np.testing.assert_allclose(f.node_forces[1, 1], [0, 0], atol=1e-12)


def test_contact_across_the_ring_boundary():
    st = cells(
        center=[[0.5, 0.0], [19.2, 0.0]],
        angle=[0.0, 0.0],
        separation=[0.4, 0.4],
        growth_progress=[0.4, 0.4],
    )
    f = Simulation.from_state(ring(length=20.0), st).forces()
    magnitude = K * w(0.4) ** 2 * 0.1**1.5
    np.testing.assert_allclose(f.node_forces[0, 1], [magnitude, 0.0], rtol=1e-9)
    np.testing.assert_allclose(f.node_forces[1, 0], [-magnitude, 0.0], rtol=1e-9)


def test_wall_pushes_a_node_inward():
    """Node past the disk wall: F = -K_w w(g) S delta_w^{3/2} x/|x| (docs/model.md, Wall), S = 1
    alive."""
    cfg = box(geometry={"kind": "disk", "radius": 25.0})
    st = cells(
        center=[[0.0, 24.6], [0.0, 0.0]],
        angle=[0.0, 0.0],
        separation=[0.4, 0.4],
        growth_progress=[0.4, 0.4],
    )
    f = Simulation.from_state(cfg, st).forces()
    for k, x in enumerate([np.array([0.2, 24.6]), np.array([-0.2, 24.6])]):
        rho = np.linalg.norm(x)
        delta = rho + 0.5 - 25.0  # = 0.1008
        np.testing.assert_allclose(
            f.node_forces[0, k], -K * w(0.4) * delta**1.5 * x / rho, rtol=1e-9
        )
    np.testing.assert_array_equal(f.node_forces[1], np.zeros((2, 2)))


@pytest.mark.parametrize("e", [2.0, -5.0, 0.0, math.inf, -math.inf])
def test_dead_cell_contact_and_wall_forces_are_scaled_by_s(e):
    """A dead cell's contacts carry S(E, g_deg), g_deg = (t - t_death)/T_deg (docs/model.md,
    Dead-cell softening)."""
    clones = [{"name": "D", "degradation_factor": e}, {"name": "A", "degradation_factor": 0.0}]
    arrays, u = contact_pair(phi=1.1, delta=0.12, ga=0.6, gb=0.3, ba=0.6, bb=0.3)
    st = cells(time=5.0, clone=[1, 0], alive=[True, False], death_time=[math.nan, 2.0], **arrays)
    f = Simulation.from_state(box(clones=clones), st).forces()
    scale = s(e, 0.3)
    magnitude = K * w(0.6) * w(0.3) * scale * 0.12**1.5
    np.testing.assert_allclose(f.node_forces[0, 0], -magnitude * u, rtol=1e-9, atol=1e-300)
    np.testing.assert_allclose(f.node_forces[1, 1], magnitude * u, rtol=1e-9, atol=1e-300)
    # a dead cell's backbone is not scaled (docs/model.md, Backbone spring): B is at rest, A is at
    # rest
    np.testing.assert_allclose(f.backbone_force, [0.0, 0.0], atol=1e-12)

    # and against the disk wall, S multiplies the wall force as well
    disk = box(geometry={"kind": "disk", "radius": 25.0}, clones=clones)
    wall = cells(
        time=5.0,
        clone=[0],
        alive=[False],
        death_time=[1.0],
        center=[[24.7, 0.0]],
        angle=[0.0],
        separation=[0.0],
        growth_progress=[0.2],
    )
    fw = Simulation.from_state(disk, wall).forces()
    delta = 24.7 + 0.5 - 25.0
    expected = -K * w(0.2) * s(e, 0.4) * delta**1.5
    np.testing.assert_allclose(
        fw.node_forces[0, :, 0], [expected, expected], rtol=1e-9, atol=1e-300
    )


def test_dead_dead_contact_is_scaled_by_both_scales():
    clones = [{"name": "H", "degradation_factor": 2.0}, {"name": "L", "degradation_factor": -5.0}]
    arrays, u = contact_pair(phi=-0.7, delta=0.08, ga=0.2, gb=0.9, ba=0.4, bb=1.8)
    st = cells(time=0.0, clone=[0, 1], alive=[False, False], death_time=[-1.0, -6.5], **arrays)
    f = Simulation.from_state(box(clones=clones), st).forces()
    magnitude = K * w(0.2) * w(0.9) * s(2.0, 0.1) * s(-5.0, 0.65) * 0.08**1.5
    np.testing.assert_allclose(f.node_forces[0, 0], -magnitude * u, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(f.node_forces[1, 1], magnitude * u, rtol=1e-9, atol=1e-12)


def random_cells(rng: np.random.Generator, n: int, size: float, one_d: bool) -> State:
    center = rng.uniform(0, size, (n, 2))
    angle = rng.choice([0.0, math.pi], n) if one_d else rng.uniform(-math.pi, math.pi, n)
    if one_d:
        center[:, 1] = 0.0
    g = rng.uniform(0, 1, n)
    return cells(
        center=center,
        angle=angle,
        separation=rng.uniform(0, 1.3, n),
        growth_progress=g,
        clone=rng.integers(0, 2, n),
    )


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("geometry", ["periodic-2d", "periodic-1d"])
def test_total_force_vanishes_in_periodic_domains(seed, geometry):
    """Newton's third law: sum of all external node forces is 0 (no wall)."""
    rng = np.random.default_rng(seed)
    if geometry == "periodic-2d":
        cfg, st = box(size=6.0), random_cells(rng, 40, 6.0, one_d=False)
    else:
        cfg, st = ring(length=12.0), random_cells(rng, 14, 12.0, one_d=True)
    f = Simulation.from_state(cfg, st).forces().node_forces
    scale = np.abs(f).sum()
    assert scale > 100.0  # the cells do overlap
    np.testing.assert_allclose(f.reshape(-1, 2).sum(axis=0), [0.0, 0.0], atol=1e-12 * scale)


def test_forces_are_permutation_invariant():
    rng = np.random.default_rng(7)
    st = random_cells(rng, 30, 6.0, one_d=False)
    order = rng.permutation(len(st))
    permuted = State(time=st.time, **{k: v[order] for k, v in st.cells().items()})
    cfg = box(size=6.0)
    f = Simulation.from_state(cfg, st).forces()
    fp = Simulation.from_state(cfg, permuted).forces()
    np.testing.assert_allclose(fp.node_forces, f.node_forces[order], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(fp.backbone_force, f.backbone_force[order], rtol=1e-12)


def test_force_on_a_neighbour_is_continuous_across_a_division():
    """docs/model.md, Division: a mother node (g = 1, w = 1) becomes two coincident daughter
    nodes (g = 0, w = 1/2 each); a neighbour touching it feels the same total force, to O(dt)."""
    st = cells(
        center=[[5.0, 5.0], [6.4, 5.0]],
        angle=[0.0, 0.0],
        separation=[1.0, 0.0],
        growth_progress=[1.0 - 5e-7, 0.0],
    )
    sim = Simulation.from_state(box(dt=1e-5), st)
    before = sim.forces().node_forces[1].sum(axis=0)
    np.testing.assert_allclose(before, [2 * K * w(1.0) * w(0.0) * 0.1**1.5, 0.0], rtol=1e-4)
    sim.run(until=1e-5)
    after_state = sim.state()
    assert len(after_state) == 3, "the mother did not divide"
    np.testing.assert_array_equal(after_state.parent, [0, -1, 0])
    after = sim.forces().node_forces[1].sum(axis=0)
    np.testing.assert_allclose(after, before, rtol=1e-3, atol=1e-9)


def test_from_state_errors_name_the_field():
    bad_clone = cells(
        center=[[1.0, 1.0]], angle=[0.0], separation=[0.0], growth_progress=[0.0], clone=[2]
    )
    with pytest.raises(ConfigError, match="clone"):
        Simulation.from_state(box(), bad_clone)
    off_axis = cells(center=[[1.0, 0.5]], angle=[0.0], separation=[0.0], growth_progress=[0.0])
    with pytest.raises(ConfigError, match="center"):
        Simulation.from_state(ring(), off_axis)
    with pytest.raises(TypeError, match="State"):
        Simulation.from_state(box(), {"center": []})


def test_seed_must_be_a_non_negative_integer():
    for seed in (-1, 2**64, 1.5, True):
        with pytest.raises(ConfigError, match="seed"):
            Simulation(box(), seed=seed)


def test_blow_up_names_the_step_cell_and_dt():
    """Two nodes overlapping by 0.9 at dt = 0.1 move by ~4 > R in one step."""
    st = cells(
        center=[[3.0, 3.0], [3.1, 3.0]],
        angle=[0.0, 0.0],
        separation=[0.0, 0.0],
        growth_progress=[0.0, 0.0],
    )
    sim = Simulation.from_state(box(dt=0.1), st)
    with pytest.raises(SimulationError, match=r"(?s)step 0.*cell.*dt"):
        sim.run(until=1.0)


def test_advance_calls_back_after_every_chunk():
    sim = Simulation(box(run={"equilibration_time": 4.0, "final_time": 0.0}))
    chunk = round(CHUNK_TIME / sim.dt)
    calls = []
    sim.advance(2 * chunk + 3, lambda node_steps, left: calls.append((node_steps, left)))
    assert [left for _, left in calls] == [chunk + 3, 3, 0]
    assert all(n > 0 and n % 2 == 0 for n, _ in calls)
    assert sim.step == 2 * chunk + 3


def test_writers_write_at_the_steps_that_reach_their_trigger_times():
    class Times:
        def __init__(self, trigger):
            self.trigger = trigger
            self.times = []

        def write(self, sim):
            self.times.append(sim.time)

    sim = Simulation(box(run={"equilibration_time": 2.0, "final_time": 0.0}))
    shifted, whole = Times(triggers.Periodic(0.5, phase=0.25)), Times(triggers.Periodic(1.0))
    chunks = []
    sim.run(writers=[shifted, whole], before_chunk=lambda: chunks.append(sim.time))
    # not at the start (t = -2), up to and including the end
    np.testing.assert_allclose(shifted.times, [-1.75, -1.25, -0.75, -0.25], atol=1e-9)
    np.testing.assert_allclose(whole.times, [-1.0, 0.0], atol=1e-9)
    assert chunks[0] == pytest.approx(-2.0)
    assert sim.time == pytest.approx(0.0, abs=1e-9)
    with pytest.raises(ValueError, match="positive"):
        triggers.Periodic(0.0)


def test_observe_returns_a_frozen_observation_with_per_clone_shapes():
    sim = Simulation(box())
    o = sim.observe()
    assert isinstance(o, Observation)
    assert (o.time, o.step) == (sim.time, sim.step)
    assert o.alive.shape == o.dead.shape == o.speed.shape == (2,)
    assert o.polarity.shape == (2, 2)
    assert o.contacts.shape == o.virial_contact.shape == (2, 2)
    assert o.annuli is None
    assert int(o.alive.sum() + o.dead.sum()) == sim.cell_count
    with pytest.raises(dataclasses.FrozenInstanceError):
        o.time = 1.0  # type: ignore[misc]


def test_only_the_simulation_module_touches_the_engine():
    package = Path(turnover.__file__).parent
    touching = [
        str(path.relative_to(package))
        for path in package.rglob("*.py")
        if "._engine" in path.read_text() and path.name != "simulation.py"
    ]
    assert touching == []
