"""turnover.State and turnover.Forces built by hand: derived nodes, defaults, shape errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from turnover import ConfigError, Forces, State


def three_cells(**overrides):
    fields = dict(
        time=1.5,
        clone=[0, 1, 0],
        center=[[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]],
        angle=[0.0, math.pi / 2, math.pi / 6],
        separation=[0.5, 1.0, 0.0],
        growth_progress=[0.25, 0.5, 0.0],
    )
    fields.update(overrides)
    return State(**fields)


def test_nodes_are_derived_from_center_angle_and_separation():
    """x_P = c + (b/2) e, x_N = c - (b/2) e, e = (cos phi, sin phi) (docs/model.md, Cell state)."""
    st_ = three_cells()
    assert st_.nodes.shape == (3, 2, 2)
    np.testing.assert_allclose(st_.nodes[0], [[1.25, 2.0], [0.75, 2.0]], atol=1e-15)
    np.testing.assert_allclose(st_.nodes[1], [[3.0, 4.5], [3.0, 3.5]], atol=1e-15)
    np.testing.assert_allclose(st_.nodes[2], [[5.0, 6.0], [5.0, 6.0]], atol=1e-15)


def test_optional_fields_take_their_defaults():
    st_ = three_cells()
    assert len(st_) == 3
    assert st_.time == 1.5
    np.testing.assert_array_equal(st_.id, [0, 1, 2])
    np.testing.assert_array_equal(st_.parent, [-1, -1, -1])
    assert np.isnan(st_.death_time).all()
    assert st_.alive.all()
    assert st_.id.dtype == np.int64
    assert st_.clone.dtype == np.int64
    assert st_.parent.dtype == np.int64
    assert st_.center.dtype == np.float64
    assert st_.alive.dtype == np.bool_


def test_given_optional_fields_are_kept():
    st_ = three_cells(
        id=[7, 8, 9],
        parent=[3, -1, 3],
        alive=[True, False, True],
        death_time=[math.nan, 1.0, math.nan],
    )
    np.testing.assert_array_equal(st_.id, [7, 8, 9])
    np.testing.assert_array_equal(st_.parent, [3, -1, 3])
    np.testing.assert_array_equal(st_.alive, [True, False, True])
    assert st_.death_time[1] == 1.0


def test_empty_state():
    st_ = State(clone=[], center=np.zeros((0, 2)), angle=[], separation=[], growth_progress=[])
    assert len(st_) == 0
    assert st_.nodes.shape == (0, 2, 2)


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("center", [[1.0, 2.0, 0.0]] * 3, r"State.center has shape \(3, 3\); expected \(n, 2\)"),
        (
            "center",
            [[1.0, 2.0]] * 2,
            r"State.center has shape \(2, 2\); expected \(n, 2\) = \(3, 2\)",
        ),
        ("angle", [0.0, 1.0], r"State.angle has shape \(2,\); expected \(n,\) = \(3,\)"),
        ("separation", [[0.0, 1.0, 2.0]], r"State.separation has shape \(1, 3\)"),
        ("growth_progress", 0.5, r"State.growth_progress has shape \(\)"),
        ("id", [1, 2], r"State.id has shape \(2,\)"),
        ("alive", [True], r"State.alive has shape \(1,\)"),
        ("death_time", [1.0, 2.0, 3.0, 4.0], r"State.death_time has shape \(4,\)"),
        ("parent", [[1], [2], [3]], r"State.parent has shape \(3, 1\)"),
        ("nodes", np.zeros((3, 2)), r"State.nodes has shape \(3, 2\); expected \(n, 2, 2\)"),
        ("clone", [[0, 1, 0]], r"State.clone has shape \(1, 3\); expected \(n,\)"),
        ("clone", [0.5, 1.0, 0.0], r"State.clone must hold integers"),
        ("center", [[1.0], [2.0, 3.0], [4.0, 5.0]], r"State.center"),
    ],
)
def test_shape_errors_name_the_field_and_both_shapes(field, value, message):
    with pytest.raises(ConfigError, match=message):
        three_cells(**{field: value})


def test_forces_shapes_are_checked():
    forces = Forces(node_forces=np.zeros((4, 2, 2)), backbone_force=np.zeros(4))
    assert len(forces) == 4
    with pytest.raises(ConfigError, match=r"Forces.node_forces has shape \(4, 2\)"):
        Forces(node_forces=np.zeros((4, 2)), backbone_force=np.zeros(4))


def test_cells_holds_the_arrays_from_state_needs():
    cells = three_cells().cells()
    assert set(cells) == {
        "id",
        "clone",
        "parent",
        "center",
        "angle",
        "separation",
        "growth_progress",
        "death_time",
        "alive",
        "polarity",
    }


@given(
    center=hnp.arrays(np.float64, (5, 2), elements=st.floats(-100, 100)),
    angle=hnp.arrays(np.float64, 5, elements=st.floats(-10, 10)),
    separation=hnp.arrays(np.float64, 5, elements=st.floats(0, 1.5)),
)
def test_node_midpoint_is_the_center_and_distance_the_separation(center, angle, separation):
    st_ = State(
        clone=np.zeros(5, np.int64),
        center=center,
        angle=angle,
        separation=separation,
        growth_progress=np.zeros(5),
    )
    p, n = st_.nodes[:, 0], st_.nodes[:, 1]
    np.testing.assert_allclose((p + n) / 2, center, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(p - n, axis=1), separation, atol=1e-12)
    e = np.stack([np.cos(angle), np.sin(angle)], axis=1)
    np.testing.assert_allclose(np.einsum("ij,ij->i", p - n, e), separation, atol=1e-12)
