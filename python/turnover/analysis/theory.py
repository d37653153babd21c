"""The model's closed-form predictions, vectorised over arrays of degradation factors E.

The physics lives in the engine: `degradation_scale` and `degradation_rate` call the compiled
functions `turnover.degradation_scale` and `turnover.degradation_rate` (crates/turnover-core,
`lifecycle.rs`) element by element, so there is one implementation of each formula. This module
adds only what follows from them by arithmetic.

The model parameters (k_death = `model.death_rate`, T_deg = `model.degradation_time`, s =
`model.effective_removal_threshold`) are not restated here: a parameter left out is taken from
`config` (the `turnover.Config` of the run, e.g. the one stored with its observables), and
without a config from the engine's defaults (`turnover._core.default_config()`, docs/model.md,
Parameters); `model_parameters` gives them. A clone may have its own k_death and T_deg
(docs/model.md, Cell types): ``clone=`` takes that clone's; without it the value shared by the
competing clones is used, and a ValueError asks for ``clone=`` where they differ.

Units: time in the unit where k_death = 0.01 and T_deg = 10 (docs/model.md, Units); densities in
cells per unit length (1D) or per unit area (2D), the unit length being the node diameter.
E = +inf and E = -inf are allowed everywhere (model reference, Degradation: the paper's SM runs
them).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from turnover._core import default_config
from turnover._core import degradation_rate as _degradation_rate
from turnover._core import degradation_scale as _degradation_scale

if TYPE_CHECKING:
    from turnover.config import Config

__all__ = [
    "active_density",
    "active_fraction",
    "degradation_rate",
    "degradation_scale",
    "generations",
    "model_parameters",
]

_scale = np.vectorize(_degradation_scale, otypes=[np.float64])
_rate = np.vectorize(_degradation_rate, otypes=[np.float64])


def model_parameters(
    config: Config | None = None, clone: str | int | None = None
) -> dict[str, Any]:
    """The model parameters (the ``[model]`` table, docs/model.md, Parameters) of `config`, or
    the engine's defaults (`turnover._core.default_config()`) when `config` is None.

    A clone may have its own cell parameters (docs/model.md, Cell types;
    `Config.clone_parameters`). With `clone` (a name or an index) those of that clone replace
    ``[model]``'s. Without it each cell parameter is the value the competing clones share
    (`Config.competing_clones`; ``[model]``'s when no clone overrides it), and NaN where they
    differ: then pass `clone`."""
    if config is None:
        if clone is not None:
            raise ValueError(f"clone={clone!r} needs config= (the config that has the clone)")
        return default_config()["model"]
    model = config.model
    per_clone = config.clone_parameters()
    for params in per_clone:
        del params["passive"]  # a property of the clone, not a model parameter
    if clone is not None:
        index = clone if isinstance(clone, int) else config.clone_index(clone)
        model.update(per_clone[index])
        return model
    names = [c["name"] for c in config.clones]
    competing = [per_clone[names.index(n)] for n in config.competing_clones()]
    for key in per_clone[0]:
        values = {params[key] for params in competing}
        model[key] = values.pop() if len(values) == 1 else math.nan
    return model


def _parameter(
    value: float | None, name: str, config: Config | None, clone: str | int | None = None
) -> float:
    """`value`, or when it is None the model parameter `name` of `config` (of its clone
    `clone`, or the value its competing clones share; without a config the engine's
    default)."""
    if value is not None:
        return float(value)
    resolved = float(model_parameters(config, clone)[name])
    if math.isnan(resolved) and config is not None:
        values = ", ".join(
            f"{c['name']} {p[name]:g}"
            for c, p in zip(config.clones, config.clone_parameters(), strict=True)
            if c["name"] in config.competing_clones()
        )
        raise ValueError(
            f"the competing clones have different {name} ({values}); pass clone= (the clone "
            f"whose value to use) or {name}="
        )
    return resolved


def _result(values: np.ndarray) -> np.ndarray | float:
    """A 0-d result as a Python float, anything else as the array."""
    return float(values) if values.ndim == 0 else values


def degradation_scale(degradation_factor: ArrayLike, g: ArrayLike) -> np.ndarray | float:
    r"""Degradation profile S(E, g) of a dead cell, broadcast over E and g.

    .. math::

        S(E, g) = \frac{e^{-E g} - e^{-E}}{1 - e^{-E}}, \qquad S(0, g) = 1 - g,

    with g = g_deg = (t - t_death)/T_deg in [0, 1] (dimensionless); S = 1 for g <= 0 and S = 0
    for g >= 1. E = +inf gives S = 0 from the moment of death, g = 0 included; E = -inf gives
    S = 1 for g < 1.

    Source: paper Eq. (3) with the corrected denominator 1 - e^{-E} (Erratum 1 in docs/model.md,
    Degradation); evaluated by the engine (`lifecycle.rs`, `degradation_scale`).

    Args:
        degradation_factor: E (dimensionless), any values except NaN.
        g: degradation progress g_deg (dimensionless).

    Returns:
        S (dimensionless, in [0, 1]), shaped like ``np.broadcast(E, g)``; a float for scalars.
    """
    e = np.asarray(degradation_factor, dtype=np.float64)
    return _result(_scale(e, np.asarray(g, dtype=np.float64)))


def degradation_rate(
    degradation_factor: ArrayLike,
    degradation_time: float | None = None,
    threshold: float | None = None,
    *,
    config: Config | None = None,
    clone: str | int | None = None,
) -> np.ndarray | float:
    r"""Effective degradation rate k_deg(E), elementwise.

    .. math::

        k_\mathrm{deg}(E) = \frac{1}{t|_{S=s} - t|_{S=1}}
        = -\frac{E}{T_\mathrm{deg}\,\ln\left(s + (1 - s)\,e^{-E}\right)},

    the inverse time from death to S = s. Limits: 1/((1 - s) T_deg) at E = 0 (0.1111 at the
    defaults), 1/T_deg at E = -inf, +inf at E = +inf.

    Source: paper Eq. (4) with the corrected sign (Erratum 2 in docs/model.md, Degradation);
    evaluated by the engine (`lifecycle.rs`, `degradation_rate`).

    Args:
        degradation_factor: E (dimensionless), any values except NaN.
        degradation_time: T_deg (time); None: `model.degradation_time` of `config`.
        threshold: s, the S below which a dead cell counts as effectively removed; None:
            `model.effective_removal_threshold` of `config`.
        config: the config whose model parameters fill in those left out (None: the engine's
            defaults).
        clone: the clone (name or index) of `config` whose own T_deg to use; None: the value
            the competing clones share (`model_parameters`).

    Returns:
        k_deg (1/time), shaped like E; a float for a scalar E.
    """
    e = np.asarray(degradation_factor, dtype=np.float64)
    t_deg = _parameter(degradation_time, "degradation_time", config, clone)
    s = _parameter(threshold, "effective_removal_threshold", config)
    return _result(_rate(e, t_deg, s))


def active_fraction(
    degradation_factor: ArrayLike,
    death_rate: float | None = None,
    degradation_time: float | None = None,
    threshold: float | None = None,
    *,
    config: Config | None = None,
    clone: str | int | None = None,
) -> np.ndarray | float:
    r"""Predicted fraction of the interacting cells that are alive, rho_h / rho~_t.

    .. math::

        \frac{\rho^h}{\tilde\rho^t} = \frac{1}{1 + k_\mathrm{death}/k_\mathrm{deg}(E)} .

    Little's law: a dead cell interacts (S >= s) for 1/k_deg on average, so in steady state
    N_dead,eff = N_alive k_death/k_deg. Values at the defaults: 0.90953 (E = -20), 0.91743 (E = 0),
    0.98862 (E = 20); 1/1.1 at E = -inf and 1 at E = +inf.

    Source: paper Eq. (activedensity); rho~_t = alive plus dead with S >= s (docs/output.md);
    the table of docs/model.md, Degradation.

    Args:
        degradation_factor: E (dimensionless).
        death_rate: k_death (1/time); None: `model.death_rate` of `config`.
        degradation_time: T_deg (time); None: `model.degradation_time` of `config`.
        threshold: s, the S that defines k_deg and the interacting cells; None:
            `model.effective_removal_threshold` of `config`.
        config: the config whose model parameters fill in those left out (None: the engine's
            defaults).
        clone: the clone (name or index) of `config` whose own cell parameters (k_death,
            T_deg) to use; None: the values the competing clones share (`model_parameters`).

    Returns:
        rho_h / rho~_t (dimensionless), shaped like E; a float for a scalar E.
    """
    k_deg = np.asarray(
        degradation_rate(
            degradation_factor, degradation_time, threshold, config=config, clone=clone
        )
    )
    k_death = _parameter(death_rate, "death_rate", config, clone)
    return _result(1.0 / (1.0 + k_death / k_deg))


def active_density(
    degradation_factor: ArrayLike,
    interacting_density: ArrayLike,
    death_rate: float | None = None,
    degradation_time: float | None = None,
    threshold: float | None = None,
    *,
    config: Config | None = None,
    clone: str | int | None = None,
) -> np.ndarray | float:
    r"""Predicted homeostatic active density rho_h(E) from the interacting density rho~_t.

    .. math::

        \rho^h(E) = \frac{\tilde\rho^t}{1 + k_\mathrm{death}/k_\mathrm{deg}(E)} .

    With one rho~_t for all E (e.g. the mean interacting density over the homeostasis runs) this
    is a prediction of how rho_h varies with E (paper Fig. 3c); with each run's own rho~_t it is a
    check of `active_fraction`.

    Source: paper Eq. (activedensity); docs/output.md and the table of docs/model.md, Degradation.

    Args:
        degradation_factor: E (dimensionless).
        interacting_density: rho~_t, alive cells plus dead cells with S >= s, per unit length
            (1D) or area (2D); broadcast against E.
        death_rate: k_death (1/time); None: `model.death_rate` of `config`.
        degradation_time: T_deg (time); None: `model.degradation_time` of `config`.
        threshold: s; None: `model.effective_removal_threshold` of `config`.
        config: the config whose model parameters fill in those left out (None: the engine's
            defaults).
        clone: the clone (name or index) of `config` whose own cell parameters (k_death,
            T_deg) to use; None: the values the competing clones share (`model_parameters`).

    Returns:
        rho_h in the unit of ``interacting_density``, shaped like ``np.broadcast(E, rho~_t)``.
    """
    fraction = active_fraction(
        degradation_factor, death_rate, degradation_time, threshold, config=config, clone=clone
    )
    return _result(np.asarray(interacting_density, dtype=np.float64) * fraction)


def generations(
    t: ArrayLike,
    death_rate: float | None = None,
    *,
    config: Config | None = None,
    clone: str | int | None = None,
) -> np.ndarray | float:
    r"""Time in generations, t k_death / ln 2.

    One generation is ln 2 / k_death, the mean time over which a homeostatic population (births
    balance deaths at rate k_death) replaces half of its cells: 69.31 time units at the default
    k_death = 0.01, so the paper's t_f = 5000 is 72.1 generations.

    Source: docs/model.md, Units.

    Args:
        t: time (time units).
        death_rate: k_death (1/time); None: `model.death_rate` of `config`.
        config: the config whose model parameters fill in those left out (None: the engine's
            defaults).
        clone: the clone (name or index) of `config` whose own k_death to use; None: the
            value the competing clones share (`model_parameters`).

    Returns:
        t in generations (dimensionless), shaped like t; a float for a scalar t.
    """
    k_death = _parameter(death_rate, "death_rate", config, clone)
    return _result(np.asarray(t, dtype=np.float64) * k_death / math.log(2.0))
