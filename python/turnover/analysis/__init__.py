"""Analyses of saved data: pure functions from arrays to arrays or result objects.

Nothing here runs a simulation. Each function documents its units, its formula and where the
formula comes from (the paper, the model reference docs/model.md, or for the PID functions the
PID reference docs/pid.md).

* `theory`: the model's closed-form predictions, S(E, g), k_deg(E), the active fraction and
  density, time in generations; their model parameters come from a `turnover.Config` (the one
  stored with a dataset: `stored_config`, `point_config`; a clone's own values with
  ``clone=``) or the engine's defaults.
* `discretize`: binning with the conventions of InformationMeasures.jl.
* `pid`: partial information decomposition (Williams-Beer I_min), from samples or a table.
* `pid_baselines`: permutation null, cluster bootstrap and bin sweep for a PID.
* `homeostasis`: block averages, plateau detection, homeostatic rho_h and P_h with errors.
* `competition`: ensemble fitness over time, final fitness, competition matrix, quadrants;
  population shares and mixing over the competing clones (`competing_clones`,
  `competing_share`, `competing_mixing`).
* `ensemble`: ensemble mean and error, time averages of runs.
* `tables`: per-E homeostatic values and per-pair fitness with the predictor differences.
* `confinement`: radial profiles over the annuli, wall and bulk series, radial fitness; the
  profiles of a rigid wall and of passive tissue over r / R_c (`boundary_profiles`).
* `sweeps`: competition against a swept cell parameter (a clone's death rate, f_a, D_r): the
  late-half fitness and mixing per state point.
* `pid_time`: the PID samples of a study and the PID over time with null band and bin sweep.
"""

from turnover.analysis.competition import (
    coarsening_series,
    competing_mixing,
    competing_share,
    competition_matrix,
    final_fitness,
    fitness_series,
    quadrant_counts,
)
from turnover.analysis.confinement import (
    annulus_radius,
    boundary_profiles,
    colony_radius,
    most_paired_factors,
    radial_fitness_against_all,
    radial_profiles,
    radial_profiles_by_factor,
    radial_table,
    region_fitness_series,
)
from turnover.analysis.discretize import bayesian_blocks_edges, discretize
from turnover.analysis.ensemble import ensemble, time_average
from turnover.analysis.homeostasis import (
    block_average,
    competing_clones,
    homeostatic_values,
    plateau_start,
    stored_config,
)
from turnover.analysis.pid import PIDResult, pid, pid_from_pmf
from turnover.analysis.pid_baselines import (
    PIDNull,
    PIDResampling,
    neighbouring_bins,
    pid_bin_sweep,
    pid_bootstrap,
    pid_permutation_null,
)
from turnover.analysis.pid_time import pid_over_time, pid_samples
from turnover.analysis.sweeps import (
    is_cell_parameter,
    late_start,
    mixing_table,
    motility_axes,
    parameter_axes,
    sweep_fitness_table,
)
from turnover.analysis.tables import (
    homeostasis_table,
    pair_table,
    pid_table,
    point_config,
    regional_columns,
)
from turnover.analysis.theory import (
    active_density,
    active_fraction,
    degradation_rate,
    degradation_scale,
    generations,
    model_parameters,
)

__all__ = [
    "PIDNull",
    "PIDResampling",
    "PIDResult",
    "active_density",
    "active_fraction",
    "annulus_radius",
    "bayesian_blocks_edges",
    "block_average",
    "boundary_profiles",
    "coarsening_series",
    "colony_radius",
    "competing_clones",
    "competing_mixing",
    "competing_share",
    "competition_matrix",
    "degradation_rate",
    "degradation_scale",
    "discretize",
    "ensemble",
    "final_fitness",
    "fitness_series",
    "generations",
    "homeostasis_table",
    "homeostatic_values",
    "is_cell_parameter",
    "late_start",
    "mixing_table",
    "model_parameters",
    "most_paired_factors",
    "motility_axes",
    "neighbouring_bins",
    "pair_table",
    "parameter_axes",
    "pid",
    "pid_bin_sweep",
    "pid_bootstrap",
    "pid_from_pmf",
    "pid_over_time",
    "pid_permutation_null",
    "pid_samples",
    "pid_table",
    "plateau_start",
    "point_config",
    "quadrant_counts",
    "radial_fitness_against_all",
    "radial_profiles",
    "radial_profiles_by_factor",
    "radial_table",
    "region_fitness_series",
    "regional_columns",
    "stored_config",
    "sweep_fitness_table",
    "time_average",
]
