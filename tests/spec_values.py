"""Exact values of the table in docs/model.md, Degradation (T_deg = 10, k_death = 0.01,
threshold 0.1), shared by the tests of the engine's functions and of their vectorised analysis
wrappers."""

import numpy as np

#: Columns: E, k_deg (corrected), 1/k_deg, rho_h / rho~_t = 1/(1 + k_death/k_deg), S(E, 1/2).
TABLE = np.array(
    [
        (-20.0, 0.10053, 9.947, 0.90953, 0.99995),
        (-10.0, 0.10106, 9.895, 0.90996, 0.99331),
        (-5.0, 0.10214, 9.791, 0.91082, 0.92414),
        (-2.0, 0.10474, 9.548, 0.91284, 0.73106),
        (0.0, 0.11111, 9.000, 0.91743, 0.50000),
        (2.0, 0.13280, 7.530, 0.92997, 0.26894),
        (5.0, 0.22285, 4.487, 0.95705, 0.07586),
        (10.0, 0.43437, 2.302, 0.97750, 0.00669),
        (20.0, 0.86859, 1.151, 0.98862, 0.00005),
    ]
)
E, K_DEG, TIME_TO_THRESHOLD, ACTIVE_FRACTION, S_HALF = TABLE.T
HALF_DIGIT = 0.5e-5 + 1e-12  # k_deg, rho_h / rho_t and S are rounded to 5 decimals
HALF_MILLI = 0.5e-3 + 1e-12  # 1/k_deg is rounded to 3
K_DEATH = 0.01
