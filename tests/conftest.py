"""Shared helpers of the Python tests."""

from __future__ import annotations

import dataclasses

import numpy as np

import turnover


def assert_states_identical(a: turnover.State, b: turnover.State) -> None:
    """Every field equal bit for bit (NaN death times compare equal to NaN)."""
    assert a.time == b.time
    for field in dataclasses.fields(turnover.State):
        if field.name == "time":
            continue
        x, y = getattr(a, field.name), getattr(b, field.name)
        assert x.dtype == y.dtype, field.name
        assert x.shape == y.shape, field.name
        equal_nan = x.dtype.kind == "f"
        assert np.array_equal(x, y, equal_nan=equal_nan), f"State.{field.name} differs"


def two_clones(e_high: float = 20.0, e_low: float = 0.0) -> list[dict[str, object]]:
    return [
        {"name": "H", "degradation_factor": e_high},
        {"name": "L", "degradation_factor": e_low},
    ]
