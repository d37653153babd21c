"""turnover: growing, dividing and dying dumbbell cells (Zimmer, Bittihn & Pollack 2025).

The engine is the compiled module `turnover._core` (Rust, crates/turnover-core); this package is
the Python workflow around it::

    import turnover
    cfg = turnover.Config.from_toml("examples/quick-competition-2d.toml")
    sim = turnover.Simulation(cfg, seed=7)
    sim.run(until=100.0, progress=True)
    st = sim.state()
"""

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
from turnover.simulation import Simulation
from turnover.state import Forces, State

__all__ = [
    "CheckpointError",
    "Config",
    "ConfigError",
    "Forces",
    "Simulation",
    "SimulationError",
    "State",
    "__version__",
    "degradation_rate",
    "degradation_scale",
    "growth_regulation",
    "node_weight",
]
