"""turnover.analysis.theory against the table of docs/model.md, Degradation, vectorised."""

from __future__ import annotations

import math

import numpy as np
import pytest

import turnover
from spec_values import ACTIVE_FRACTION, HALF_DIGIT, HALF_MILLI, K_DEG, S_HALF, TIME_TO_THRESHOLD, E
from turnover.analysis import (
    active_density,
    active_fraction,
    degradation_rate,
    degradation_scale,
    generations,
    model_parameters,
)


def test_spec_table_vectorised():
    np.testing.assert_allclose(degradation_rate(E), K_DEG, rtol=0, atol=HALF_DIGIT)
    np.testing.assert_allclose(
        1.0 / degradation_rate(E), TIME_TO_THRESHOLD, rtol=0, atol=HALF_MILLI
    )
    np.testing.assert_allclose(active_fraction(E), ACTIVE_FRACTION, rtol=0, atol=HALF_DIGIT)
    np.testing.assert_allclose(degradation_scale(E, 0.5), S_HALF, rtol=0, atol=HALF_DIGIT)


def test_one_implementation_the_engines():
    """Each element is the engine's scalar function, bit for bit."""
    g = np.linspace(0.0, 1.0, 7)
    grid = degradation_scale(E[:, None], g[None, :])
    assert grid.shape == (9, 7)
    for i, e in enumerate(E):
        assert degradation_rate(e) == turnover.degradation_rate(e)
        for j, gj in enumerate(g):
            assert grid[i, j] == turnover.degradation_scale(e, gj)


def test_infinite_degradation_factors():
    """k_deg = inf gives 1, k_deg = 1/T_deg gives 1/1.1 (docs/model.md, Degradation, Limits)."""
    e = np.array([-math.inf, math.inf])
    np.testing.assert_allclose(degradation_rate(e), [0.1, math.inf], rtol=1e-12)
    np.testing.assert_allclose(active_fraction(e), [1 / 1.1, 1.0], rtol=1e-12)
    np.testing.assert_array_equal(degradation_scale(e, 0.5), [1.0, 0.0])
    assert degradation_scale(math.inf, 0.0) == 0.0  # all structure lost at death
    assert degradation_scale(-math.inf, 1.0) == 0.0


def test_limits_of_the_spec():
    """Continuous through E = 0, -> 1/T_deg and E/(T_deg ln 10) (docs/model.md, Degradation)."""
    e = np.array([-1e-6, 1e-6, -100.0, -1000.0, 100.0, 1000.0])
    expected = [0.1111111, 0.1111111, 0.100105, 0.100011, 4.343, 43.43]
    np.testing.assert_allclose(degradation_rate(e), expected, rtol=2e-4)
    assert degradation_rate(1000.0) == pytest.approx(1000.0 / (10.0 * math.log(10.0)), rel=1e-12)


def test_threshold_time_and_end_points():
    """1/k_deg = T_deg g_0.1 and S(E, g_0.1) = 0.1; S(E, 0) = 1, S(E, 1) = 0 (docs/model.md,
    Degradation)."""
    g_01 = 1.0 / (degradation_rate(E) * 10.0)
    np.testing.assert_allclose(degradation_scale(E, g_01), 0.1, rtol=1e-9)
    np.testing.assert_array_equal(degradation_scale(E, 0.0), 1.0)
    np.testing.assert_allclose(degradation_scale(E, 1.0), 0.0, atol=1e-15)


def test_parameters_are_passed_through():
    assert degradation_rate(0.0, degradation_time=20.0) == pytest.approx(1.0 / 18.0)
    assert degradation_rate(0.0, threshold=0.5) == pytest.approx(1.0 / 5.0)
    assert active_fraction(0.0, death_rate=0.0) == 1.0
    # k_death = k_deg gives one dead (interacting) cell per alive cell.
    assert active_fraction(0.0, death_rate=1.0 / 9.0) == pytest.approx(0.5)
    assert active_fraction(0.0, degradation_time=20.0) == pytest.approx(1 / (1 + 0.01 * 18.0))


def test_parameters_left_out_come_from_the_config_or_the_engine():
    """No default is restated in Python: without a config the engine's defaults
    (k_death = 0.01, T_deg = 10, s = 0.1), with one its model parameters."""
    defaults = turnover._core.default_config()["model"]
    assert model_parameters() == defaults
    assert (defaults["death_rate"], defaults["degradation_time"]) == (0.01, 10.0)
    assert defaults["effective_removal_threshold"] == 0.1
    cfg = turnover.Config(
        clones=[{"name": "A", "degradation_factor": 0.0}],
        model={"death_rate": 1.0 / 9.0, "degradation_time": 20.0},
    )
    assert model_parameters(cfg) == cfg.model
    assert degradation_rate(0.0, config=cfg) == pytest.approx(1.0 / 18.0)
    assert active_fraction(0.0, config=cfg) == pytest.approx(1 / (1 + 2.0))
    assert active_fraction(0.0, death_rate=0.0, config=cfg) == 1.0  # an argument wins
    assert active_density(0.0, 3.0, config=cfg) == pytest.approx(1.0)
    assert generations(math.log(2.0) * 9.0, config=cfg) == pytest.approx(1.0)


def test_active_density_is_rho_t_times_the_fraction():
    rho_t = 0.8
    np.testing.assert_allclose(active_density(E, rho_t), rho_t * ACTIVE_FRACTION, atol=HALF_DIGIT)
    per_e = np.linspace(0.7, 0.9, 9)
    np.testing.assert_allclose(active_density(E, per_e), per_e * active_fraction(E), rtol=1e-15)
    assert active_density(math.inf, rho_t) == rho_t
    # The spread the paper relies on: about 8.7% between E = -20 and E = 20 (docs/model.md,
    # Degradation).
    assert active_density(20.0, 1.0) / active_density(-20.0, 1.0) - 1 == pytest.approx(
        0.087, abs=1e-3
    )


def test_generations():
    assert generations(math.log(2.0) / 0.01) == pytest.approx(1.0)
    assert generations(5000.0) == pytest.approx(72.13, abs=5e-3)  # t_f = 72.1 generations
    np.testing.assert_allclose(generations(np.array([0.0, 69.31471805599453]), 0.02), [0.0, 2.0])


def test_scalars_in_scalars_out_arrays_keep_their_shape():
    assert isinstance(degradation_rate(2.0), float)
    assert isinstance(degradation_scale(2, 0.5), float)
    assert isinstance(active_fraction(2.0), float)
    assert isinstance(generations(10.0), float)
    assert degradation_rate(E.reshape(3, 3)).shape == (3, 3)
    assert active_density(E, np.ones((2, 1))).shape == (2, 9)
    assert degradation_scale([0.0, 2.0], [[0.25], [0.5]]).shape == (2, 2)
