"""turnover.analysis.homeostasis on synthetic series with known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from turnover import Config
from turnover.analysis import active_fraction
from turnover.analysis.homeostasis import block_average, homeostatic_values, plateau_start


def test_block_average_iid_noise():
    rng = np.random.default_rng(1)
    sigma, n = 2.0, 20_000
    x = 5.0 + sigma * rng.standard_normal(n)
    mean, err = block_average(x, 20)
    expected = sigma / math.sqrt(n)
    assert abs(mean - 5.0) < 4 * expected
    assert err == pytest.approx(expected, rel=0.15)


def test_block_average_constant_has_zero_error():
    mean, err = block_average(np.full(100, 3.5), 10)
    assert mean == 3.5
    assert err == 0.0


def test_block_average_drops_leading_remainder_and_exact_values():
    # the leading sample is dropped; blocks [0, 2], [4, 6] -> means 1 and 5.
    x = np.array([100.0, 0.0, 2.0, 4.0, 6.0])
    mean, err = block_average(x, 2)
    assert mean == pytest.approx(3.0)
    # block means 1, 5: std (ddof 1) = 2 sqrt(2), over sqrt(2) -> 2.
    assert err == pytest.approx(2.0)


def test_block_average_too_few_blocks_and_bad_block():
    mean, err = block_average(np.arange(5.0), 3)
    assert mean == pytest.approx(3.0)
    assert math.isnan(err)
    with pytest.raises(ValueError, match="block"):
        block_average(np.arange(5.0), 0)


def test_block_average_dataarray_keeps_other_dims():
    x = xr.DataArray(
        np.stack([np.full(40, 1.0), np.arange(40.0)]),
        dims=("point", "time"),
        coords={"point": ["a", "b"], "time": np.arange(40.0)},
    )
    mean, err = block_average(x, 10)
    assert mean.dims == ("point",)
    np.testing.assert_allclose(mean.values, [1.0, 19.5])
    assert err.sel(point="a") == 0.0
    assert float(err.sel(point="b")) > 0.0


def test_plateau_start_after_transient():
    t = np.arange(0.0, 1000.0, 5.0)
    series = np.where(t < 200.0, t / 200.0 * 100.0, 100.0)
    start = plateau_start(series, t, tolerance=0.02, window=1)
    # sampled every 5: t = 195 gives 97.5 (outside 2 % of 100), t = 200 gives 100.
    assert start == 200.0
    assert plateau_start(np.full(10, 4.0)) == 0.0


def test_plateau_start_never_settles_is_nan():
    series = np.concatenate([np.full(50, 1.0), np.full(49, 10.0), [1.0]])
    assert math.isnan(plateau_start(series, tolerance=0.01, window=1))


def _run(n_time: int = 240, e: float = 20.0, **model: float) -> xr.Dataset:
    """A synthetic run of one clone with the config of `model` stored with it, as in
    observables.nc."""
    t = np.arange(-100.0, -100.0 + 5.0 * n_time, 5.0)
    ramp = np.clip((t + 100.0) / 300.0, 0.0, 1.0)
    alive = 90.0 * ramp + 1.0
    interacting = alive / 0.9
    total = interacting + 5.0
    coords = {"time": t, "clone": ["A"], "degradation_factor": ("clone", [e])}
    return xr.Dataset(
        {
            "count_total": (("time", "clone"), total[:, None]),
            "count_alive": (("time", "clone"), alive[:, None]),
            "count_interacting": (("time", "clone"), interacting[:, None]),
            "active_density": ("time", alive / 100.0),
            "backbone_force_alive_mean": ("time", 2.0 * ramp),
            "virial_pressure": ("time", 3.0 * ramp),
        },
        coords=coords,
        attrs={"config": _config(e, **model).to_toml()},
    )


def _config(e: float, **model: float) -> Config:
    return Config(clones=[{"name": "A", "degradation_factor": e}], model=model)


def test_homeostatic_values_of_a_synthetic_run():
    out = homeostatic_values(_run(), block=10)
    assert out.attrs["plateau_detected"] == 1
    # the ramp ends at t = 200; the trailing running mean (11 samples) lags by a few samples.
    assert 190.0 <= out.attrs["t_start"] <= 240.0
    assert float(out.rho_h) == pytest.approx(0.91)
    assert float(out.rho_h_err) == pytest.approx(0.0, abs=1e-12)
    assert float(out.P_h) == pytest.approx(2.0)
    assert float(out.virial_pressure) == pytest.approx(3.0)
    assert float(out.alive_fraction) == pytest.approx(0.9)
    assert float(out.alive_fraction_theory.sel(clone="A")) == pytest.approx(active_fraction(20.0))


def test_the_theory_value_takes_the_model_parameters_of_the_run():
    """k_death, T_deg and s come from the config stored with the run, or from `config`;
    without either there is no theory value to give."""
    model = {"death_rate": 0.02, "degradation_time": 5.0, "effective_removal_threshold": 0.2}
    expected = 1.0 / (1.0 + 0.02 * 5.0 * math.log(0.2 + 0.8 * math.exp(-20.0)) / -20.0)
    assert active_fraction(20.0, 0.02, 5.0, 0.2) == pytest.approx(expected, rel=1e-12)
    stored = homeostatic_values(_run(**model), block=10)
    assert float(stored.alive_fraction_theory.sel(clone="A")) == pytest.approx(expected)
    bare = _run()
    bare.attrs = {}
    given = homeostatic_values(bare, block=10, config=_config(20.0, **model))
    assert float(given.alive_fraction_theory.sel(clone="A")) == pytest.approx(expected)
    with pytest.raises(ValueError, match="no stored config"):
        homeostatic_values(bare, block=10)


def test_homeostatic_values_given_start():
    out = homeostatic_values(_run(), t_start=500.0, block=5)
    assert out.attrs["t_start"] == 500.0
    assert out.attrs["n_samples"] == 120
    assert float(out.P_h) == pytest.approx(2.0)
