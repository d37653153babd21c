"""turnover.io.trajectory: GSD frames that gsd.hoomd (and so OVITO) reads, and read_frame."""

from __future__ import annotations

import gsd.hoomd
import numpy as np
import pytest

from conftest import assert_states_identical, two_clones
from turnover import Config, Simulation, read_frame
from turnover.io.trajectory import TrajectoryWriter, frame_count, frame_steps, keep_frames

GEOMETRIES = {
    "periodic-2d": {"kind": "periodic-2d", "size": [10.0, 9.0]},
    "periodic-1d": {"kind": "periodic-1d", "length": 30.0},
    "disk": {"kind": "disk", "radius": 6.0},
}


def write(path, kind: str, times=(-8.0, -4.0, 0.0)):
    cfg = Config(
        geometry=GEOMETRIES[kind],
        clones=two_clones(),
        run={"equilibration_time": 8.0, "final_time": 0.0, "seed": 5},
        init={"density": 0.3},
    )
    sim = Simulation(cfg)
    states, scales, steps = [], [], []
    with TrajectoryWriter(path, cfg, append=False) as writer:
        for t in times:
            sim.run(until=t)
            writer.append(sim.state(), sim.degradation_scales(), sim.step)
            states.append(sim.state())
            scales.append(sim.degradation_scales())
            steps.append(sim.step)
    return cfg, sim, states, scales, steps


@pytest.mark.parametrize("kind", sorted(GEOMETRIES))
def test_frames_open_with_gsd_hoomd(tmp_path, kind):
    path = tmp_path / "t.gsd"
    _, _, states, scales, steps = write(path, kind)
    with gsd.hoomd.open(path) as traj:
        assert len(traj) == 3
        for frame, st, s, step in zip(traj, states, scales, steps, strict=True):
            n = len(st)
            assert int(frame.particles.N) == 2 * n  # variable N: the nodes of the cells present
            assert frame.configuration.step == step
            assert frame.configuration.dimensions == 2
            assert frame.particles.types == ["H", "L"]
            np.testing.assert_array_equal(frame.particles.typeid, np.repeat(st.clone, 2))
            np.testing.assert_array_equal(frame.particles.diameter, 1.0)
            assert int(frame.bonds.N) == n
            assert frame.bonds.types == ["backbone"]
            np.testing.assert_array_equal(frame.bonds.group, np.arange(2 * n).reshape(n, 2))
            pos = frame.particles.position
            assert (pos[:, 2] == 0).all()
            lx, ly = frame.configuration.box[:2]
            assert frame.configuration.box[2] == 0
            assert ((pos[:, 0] >= -lx / 2) & (pos[:, 0] < lx / 2)).all()
            assert ((pos[:, 1] >= -ly / 2) & (pos[:, 1] < ly / 2)).all()
            log = frame.log
            assert log["time"][0] == st.time
            np.testing.assert_array_equal(log["particles/clone"], np.repeat(st.clone, 2))
            np.testing.assert_array_equal(log["particles/alive"], np.repeat(st.alive, 2))
            np.testing.assert_array_equal(log["particles/cell_id"], np.repeat(st.id, 2))
            np.testing.assert_allclose(log["particles/degradation_scale"], np.repeat(s, 2), 1e-7)
            np.testing.assert_allclose(log["particles/orientation"], np.repeat(st.angle, 2), 1e-6)
            np.testing.assert_allclose(
                log["particles/growth_progress"], np.repeat(st.growth_progress, 2), 1e-6
            )
            if kind == "disk":
                assert lx == ly == 2 * 6.0 + 4
                np.testing.assert_allclose(pos[:, :2], st.nodes.reshape(-1, 2), atol=1e-5)
            else:
                # HOOMD's centred box: x - L/2, wrapped into [-L/2, L/2)
                lengths = np.array(GEOMETRIES[kind].get("size", [30.0, 4.0]))
                d = pos[:, :2] - (st.nodes.reshape(-1, 2) - lengths / 2)
                periodic = 2 if kind == "periodic-2d" else 1
                for a in range(periodic):
                    wrapped = d[:, a] - lengths[a] * np.round(d[:, a] / lengths[a])
                    np.testing.assert_allclose(wrapped, 0.0, atol=1e-5)
                if kind == "periodic-1d":
                    assert (pos[:, 1] == 0).all()
        assert (~states[-1].alive).any(), "no dead cell: the alive property would be all 1"


@pytest.mark.parametrize("kind", sorted(GEOMETRIES))
def test_read_frame_returns_the_state_exactly(tmp_path, kind):
    path = tmp_path / "t.gsd"
    _, _, states, _, _ = write(path, kind)
    for i, st in enumerate(states):
        assert_states_identical(read_frame(path, i), st)
    assert_states_identical(read_frame(path, -1), states[-1])
    with pytest.raises(IndexError, match="frame 3 does not exist"):
        read_frame(path, 3)


def test_a_run_starts_from_a_frame(tmp_path):
    path = tmp_path / "t.gsd"
    cfg, _, states, _, _ = write(path, "periodic-2d")
    restarted = Simulation.from_state(cfg, read_frame(path, 1))
    assert restarted.time == states[1].time
    assert_states_identical(restarted.state(), states[1])
    restarted.run(until=states[1].time + 0.5)
    assert restarted.cell_count > 0


def test_keep_frames_drops_the_later_ones(tmp_path):
    path = tmp_path / "t.gsd"
    _, _, states, _, steps = write(path, "disk", times=(-8.0, -6.0, -4.0, -2.0))
    np.testing.assert_array_equal(frame_steps(path), steps)
    keep_frames(path, 4)  # nothing to drop
    assert frame_count(path) == 4
    keep_frames(path, 2)
    assert frame_count(path) == 2
    np.testing.assert_array_equal(frame_steps(path), steps[:2])
    for i in range(2):
        assert_states_identical(read_frame(path, i), states[i])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.gsd"]
