"""turnover: growing, dividing and dying dumbbell cells (Zimmer, Bittihn & Pollack 2025).

The engine is the compiled module `turnover._core` (Rust, crates/turnover-core); this package is
the Python workflow around it::

    import turnover
    cfg = turnover.Config.from_toml("examples/quick-competition-2d.toml")
    sim = turnover.Simulation(cfg, seed=7)
    sim.run(until=100.0, progress=True)
    st = sim.state()

    turnover.run(cfg, out="runs/h-vs-l", seed=7)   # a run directory: observables.nc, ...

    from turnover.sweep import sweep               # a study: every realisation a Dask task
    sweep("python/turnover/data/studies/periodic-2d.toml", "studies/2d", scale="quick")
    ds = turnover.load_study("studies/2d")         # one lazy Dataset over (point, realisation)
"""

import importlib
from typing import TYPE_CHECKING, Any

from turnover import triggers
from turnover._core import (
    CheckpointError,
    ConfigError,
    SimulationError,
    __version__,
    degradation_rate,
    degradation_scale,
    growth_regulation,
    node_weight,
)
from turnover.config import Config
from turnover.observation import Observation
from turnover.simulation import Simulation
from turnover.state import Forces, State

if TYPE_CHECKING:
    from turnover import writers
    from turnover.io.run_dir import RunDirectoryError
    from turnover.io.study_dir import StudyError, load_study
    from turnover.io.trajectory import read_frame
    from turnover.runner import run
    from turnover.study import Study
    from turnover.writers import PopulationWarning

#: Names imported on first use: the run workflow needs xarray and gsd, which take longer to
#: import than the rest of the package (`turnover --version` should not wait for them).
_LAZY = {
    "run": "turnover.runner",
    "RunDirectoryError": "turnover.io.run_dir",
    "PopulationWarning": "turnover.writers",
    "read_frame": "turnover.io.trajectory",
    "load_study": "turnover.io.study_dir",
    "Study": "turnover.study",
    "StudyError": "turnover.io.study_dir",
}


def __getattr__(name: str) -> Any:
    if name == "writers":  # the submodule (it imports xarray and gsd)
        return importlib.import_module("turnover.writers")
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'turnover' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


__all__ = [
    "CheckpointError",
    "Config",
    "ConfigError",
    "Forces",
    "Observation",
    "PopulationWarning",
    "RunDirectoryError",
    "Simulation",
    "SimulationError",
    "State",
    "Study",
    "StudyError",
    "__version__",
    "degradation_rate",
    "degradation_scale",
    "growth_regulation",
    "load_study",
    "node_weight",
    "read_frame",
    "run",
    "triggers",
    "writers",
]
