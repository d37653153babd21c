"""The model's functions against exact values (docs/model.md: Degradation, Growth, Units)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from spec_values import HALF_DIGIT, K_DEATH, TABLE
from turnover import degradation_rate, degradation_scale, growth_regulation, node_weight

ROWS = [(row[0], row[1], row[3], row[4]) for row in TABLE.tolist()]


@pytest.mark.parametrize(("e", "k_deg", "active_fraction", "s_half"), ROWS)
def test_spec_table(e, k_deg, active_fraction, s_half):
    assert degradation_rate(e) == pytest.approx(k_deg, abs=HALF_DIGIT)
    assert 1.0 / (1.0 + K_DEATH / degradation_rate(e)) == pytest.approx(
        active_fraction, abs=HALF_DIGIT
    )
    assert degradation_scale(e, 0.5) == pytest.approx(s_half, abs=HALF_DIGIT)


@pytest.mark.parametrize("e", [row[0] for row in ROWS] + [1e-6, -1e-6, 100.0, -100.0])
def test_degradation_scale_end_points_and_threshold(e):
    """S(E, 0) = 1, S(E, 1) = 0, and S = 0.1 at g_0.1 = 1/(k_deg T_deg) (docs/model.md,
    Degradation)."""
    assert degradation_scale(e, 0.0) == 1.0
    assert degradation_scale(e, 1.0) == pytest.approx(0.0, abs=1e-15)
    g_01 = 1.0 / (degradation_rate(e) * 10.0)
    assert 0.0 < g_01 <= 1.0
    assert degradation_scale(e, g_01) == pytest.approx(0.1, rel=1e-9)


def test_degradation_rate_limits():
    """Continuous through 0, 1/T_deg at -inf, E/(T_deg ln 10) at +inf (docs/model.md,
    Degradation)."""
    assert degradation_rate(1e-6) == pytest.approx(0.1111111, abs=1e-7)
    assert degradation_rate(-1e-6) == pytest.approx(0.1111111, abs=1e-7)
    assert degradation_rate(0.0) == pytest.approx(1.0 / 9.0, rel=1e-12)
    assert degradation_rate(-100.0) == pytest.approx(0.100105, abs=1e-6)
    assert degradation_rate(-1000.0) == pytest.approx(0.100011, abs=1e-6)
    assert degradation_rate(100.0) == pytest.approx(4.343, abs=1e-3)
    assert degradation_rate(1000.0) == pytest.approx(43.43, abs=1e-2)
    assert degradation_rate(math.inf) == math.inf
    assert degradation_rate(-math.inf) == pytest.approx(0.1, rel=1e-12)
    assert 1.0 / (1.0 + K_DEATH / degradation_rate(-math.inf)) == pytest.approx(1 / 1.1)
    assert degradation_rate(0.0, degradation_time=20.0) == pytest.approx(1.0 / 18.0)
    assert degradation_rate(0.0, threshold=0.5) == pytest.approx(1.0 / 5.0)


def test_degradation_scale_infinite_limits():
    """E = +inf: all structure lost at death; E = -inf: intact until T_deg (docs/model.md,
    Degradation)."""
    for g in (1e-9, 0.3, 0.999):
        assert degradation_scale(math.inf, g) == 0.0
        assert degradation_scale(-math.inf, g) == 1.0
    assert degradation_scale(0.0, 0.25) == pytest.approx(0.75)


@given(
    e=st.floats(-50, 50, allow_nan=False),
    g1=st.floats(0, 1),
    g2=st.floats(0, 1),
)
def test_degradation_scale_decreases_from_one_to_zero(e, g1, g2):
    lo, hi = sorted((g1, g2))
    s_lo, s_hi = degradation_scale(e, lo), degradation_scale(e, hi)
    assert s_hi <= s_lo + 1e-12  # non-increasing, to rounding
    assert s_hi >= 0.0
    assert s_lo <= 1.0 + 1e-15


@given(e1=st.floats(-50, 50), e2=st.floats(-50, 50))
def test_degradation_rate_increases_with_e(e1, e2):
    lo, hi = sorted((e1, e2))
    assert 0.1 <= degradation_rate(lo) <= degradation_rate(hi) * (1 + 1e-12)


@pytest.mark.parametrize("steepness", [2.0, 5.0, 10.0])
def test_growth_regulation_is_one_half_at_the_stall_force(steepness):
    """G(F_stall) = 1/2 exactly for any lambda (paper Eq. (2); docs/model.md, Growth)."""
    assert growth_regulation(3.16, steepness=steepness) == 0.5
    assert growth_regulation(3.16) == 0.5
    assert growth_regulation(7.0, stall_force=7.0, steepness=steepness) == 0.5


def test_growth_regulation_values():
    """docs/model.md, Growth, at lambda = 5: G(0.8 F_s) = 0.921, G(0.9 F_s) = 0.760,
    G(1.1 F_s) = 0.240, G(1.2 F_s) = 0.079, G(0) = 1 - 8e-13."""
    for ratio, value in [(0.8, 0.921), (0.9, 0.760), (1.1, 0.240), (1.2, 0.079)]:
        assert growth_regulation(ratio * 3.16) == pytest.approx(value, abs=5e-4)
    assert 1.0 - growth_regulation(0.0) == pytest.approx(7.7e-13, rel=0.1)
    f = 0.37
    assert growth_regulation(f, 1.0, 3.0) == pytest.approx(
        0.5 * (1.0 - math.erf(3.0 * (f - 1.0))), rel=1e-14
    )


def test_homeostatic_force():
    """gamma G(F_h) = k_death / ln 2 at gamma = 0.1, lambda = 5: F_h = 3.63 (docs/model.md,
    Growth)."""
    lo, hi = 3.16, 5.0
    target = K_DEATH / math.log(2.0) / 0.1
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if growth_regulation(mid) > target else (lo, mid)
    assert lo == pytest.approx(3.63, abs=5e-3)


def test_node_weight():
    """w(g) = (1 + g)/2 by default (docs/model.md, Contact force): 1/2 at birth, 1 at division."""
    assert node_weight(0.0) == 0.5
    assert node_weight(1.0) == 1.0
    assert node_weight(0.5) == 0.75
    assert node_weight(0.5, weight_at_birth=1.0) == 1.0
    assert node_weight(0.0, weight_at_birth=0.3) == pytest.approx(0.3)


def test_one_generation():
    """1 generation = ln 2 / k_death = 69.31; t_f = 5000 is 72.13 generations (docs/model.md,
    Units)."""
    assert math.log(2.0) / K_DEATH == pytest.approx(69.31, abs=5e-3)
    assert 5000.0 * K_DEATH / math.log(2.0) == pytest.approx(72.13, abs=5e-3)
