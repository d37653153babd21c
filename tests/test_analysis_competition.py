"""turnover.analysis.competition on synthetic datasets with known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from turnover.analysis.competition import (
    competition_matrix,
    final_fitness,
    fitness_series,
    quadrant_counts,
)


def _study() -> xr.Dataset:
    """3 pairs x 4 realisations x 3 times; H fitness = 0.5 + offset(point) + noise(r)."""
    offsets = np.array([0.3, 0.0, -0.2])
    noise = np.array([-0.03, -0.01, 0.01, 0.03])
    times = np.array([0.0, 5.0, 10.0])
    growth = times / 10.0
    h = 0.5 + offsets[:, None, None] * growth[None, None, :] + noise[None, :, None]
    fitness = np.stack([h, 1.0 - h], axis=-1)
    return xr.Dataset(
        {"fitness": (("point", "realisation", "time", "clone"), fitness)},
        coords={
            "point": ["H=20,L=0", "H=0,L=0", "H=2,L=-20"],
            "E_H": ("point", [20.0, 0.0, 2.0]),
            "E_L": ("point", [0.0, 0.0, -20.0]),
            "realisation": np.arange(4),
            "time": times,
            "clone": ["H", "L"],
        },
    )


def test_fitness_series_mean_and_error():
    series = fitness_series(_study())
    assert series["mean"].dims == ("point", "time")
    np.testing.assert_allclose(series["mean"].sel(time=10.0).values, [0.8, 0.5, 0.3])
    expected_err = np.std([-0.03, -0.01, 0.01, 0.03], ddof=1) / 2.0
    np.testing.assert_allclose(series["err"].values, expected_err)
    assert (series["n"] == 4).all()


def test_fitness_series_skips_nan_and_single_run():
    ds = _study()
    ds["fitness"][0, 0, :, :] = np.nan
    series = fitness_series(ds)
    assert int(series["n"].sel(point="H=20,L=0", time=0.0)) == 3
    one = fitness_series(ds.isel(realisation=1))
    assert float(one["mean"].isel(point=1, time=0)) == pytest.approx(0.49)
    assert np.isnan(one["err"]).all()


def test_final_fitness_last_and_selected_time():
    final = final_fitness(_study())
    assert "time" not in final["mean"].dims
    np.testing.assert_allclose(final["mean"].values, [0.8, 0.5, 0.3])
    middle = final_fitness(_study(), time=5.2)
    np.testing.assert_allclose(middle["mean"].values, [0.65, 0.5, 0.4])


def test_final_fitness_nan_padded_time_uses_own_last_value():
    ds = _study()
    ds["fitness"][2, :, -1, :] = np.nan  # point 2 ended at t = 5
    final = final_fitness(ds)
    assert float(final["mean"].isel(point=2)) == pytest.approx(0.4)


def test_competition_matrix_placement():
    values = [0.8, 0.5, 0.3]
    matrix = competition_matrix(values, [20.0, 0.0, 2.0], [0.0, 0.0, -20.0])
    assert matrix.dims == ("E_H", "E_L")
    assert list(matrix["E_H"].values) == [0.0, 2.0, 20.0]
    assert list(matrix["E_L"].values) == [-20.0, 0.0]
    assert float(matrix.sel(E_H=20.0, E_L=0.0)) == 0.8
    assert float(matrix.sel(E_H=0.0, E_L=0.0)) == 0.5
    assert float(matrix.sel(E_H=2.0, E_L=-20.0)) == 0.3
    assert int(matrix.isnull().sum()) == 3


def test_competition_matrix_from_final_fitness_and_infinities():
    matrix = competition_matrix(final_fitness(_study())["mean"])
    assert float(matrix.sel(E_H=20.0, E_L=0.0)) == pytest.approx(0.8)
    inf = competition_matrix([0.9, 0.6], [math.inf, math.inf], [-math.inf, 0.0])
    assert float(inf.sel(E_H=math.inf, E_L=-math.inf)) == 0.9
    with pytest.raises(ValueError, match="more than once"):
        competition_matrix([0.1, 0.2], [1.0, 1.0], [0.0, 0.0])
    with pytest.raises(ValueError, match="lengths"):
        competition_matrix([0.1], [1.0, 2.0], [0.0, 0.0])


def test_quadrant_counts_hand_made():
    fitness = [0.9, 0.8, 0.7, 0.2, 0.1, 0.5, 0.6, np.nan]
    d_rho = [1.0, 2.0, -1.0, -3.0, 1.0, 1.0, 0.0, 1.0]
    d_p = [-1.0, -1.0, -1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    counts = quadrant_counts(fitness, d_rho, d_p)
    rho = counts.sel(predictor="d_rho")
    assert int(rho.sel(fitness="above", sign="positive")) == 2
    assert int(rho.sel(fitness="above", sign="negative")) == 1
    assert int(rho.sel(fitness="below", sign="positive")) == 1
    assert int(rho.sel(fitness="below", sign="negative")) == 1
    p = counts.sel(predictor="d_p")
    assert int(p.sel(fitness="above", sign="positive")) == 1
    assert int(p.sel(fitness="above", sign="negative")) == 3
    assert int(p.sel(fitness="below", sign="positive")) == 2
    assert int(p.sel(fitness="below", sign="negative")) == 0
    assert counts.attrs["n"] == 8
