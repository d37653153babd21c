"""turnover.plot_analysis: each figure function writes a non-empty PNG."""

from __future__ import annotations

import math

import numpy as np

from turnover import Config
from turnover.analysis.competition import competition_matrix
from turnover.plot_analysis import plot_competition_matrix, plot_fitness_series, plot_homeostasis

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _is_png(path) -> bool:
    data = path.read_bytes()
    return len(data) > 1000 and data.startswith(PNG_MAGIC)


def test_plot_competition_matrix(tmp_path):
    matrix = competition_matrix(
        [0.8, 0.5, 0.3, 0.95], [20.0, 0.0, 2.0, math.inf], [0.0, 0.0, -20.0, 0.0]
    )
    path = plot_competition_matrix(matrix, tmp_path / "matrix.png")
    assert path == tmp_path / "matrix.png"
    assert _is_png(path)


def test_plot_homeostasis_with_theory_and_infinities(tmp_path):
    e = np.array([-math.inf, -20.0, 0.0, 20.0, math.inf])
    rho = np.array([0.60, 0.61, 0.62, 0.65, 0.66])
    err = np.full(5, 0.01)
    path = plot_homeostasis(e, rho, err, tmp_path / "rho.png", theory_rho_t=0.67)
    assert _is_png(path)
    plain = plot_homeostasis(e[1:4], rho[1:4], err[1:4], tmp_path / "plain.png")
    assert _is_png(plain)
    # the theory of another model: k_death, T_deg and s from its config
    other = Config(clones=[{"name": "A", "degradation_factor": 0.0}], model={"death_rate": 0.02})
    again = plot_homeostasis(e, rho, err, tmp_path / "other.png", theory_rho_t=0.67, config=other)
    assert _is_png(again)


def test_plot_fitness_series(tmp_path):
    t = np.linspace(0.0, 100.0, 21)
    mean = 0.5 + 0.003 * t
    err = np.full_like(t, 0.02)
    path = plot_fitness_series(t, mean, err, tmp_path / "fitness.png", "E_H = 20, E_L = 0")
    assert _is_png(path)
