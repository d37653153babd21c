"""Little's law in a homeostatic run (paper Eq. (5); docs/model.md, Degradation): the lifecycle
end to end.

In a homogeneous steady state every dead cell stays "interacting" (S >= 0.1) for 1/k_deg(E) on
average, so <N_alive> / <N_alive + N_dead(S >= 0.1)> = 1/(1 + k_death/k_deg(E)), whatever the
mechanics. The error bar comes from block averages (blocks of 50 time units, much longer than
the correlation time of the counts, about 1/k_deg + 1/k_death).
"""

from __future__ import annotations

import numpy as np
import pytest

from turnover import Config, Simulation, degradation_rate


def homeostasis(e: float, length: float, samples: int, seed: int) -> dict[str, np.ndarray]:
    """A 1D ring with one clone: equilibrate for 200, then observe every time unit."""
    cfg = Config(
        geometry={"kind": "periodic-1d", "length": length},
        clones=[{"name": "only", "degradation_factor": e}],
        dt=1e-3,
        run={"equilibration_time": 200.0, "final_time": float(samples)},
    )
    sim = Simulation(cfg, seed=seed)
    sim.run(until=0.0)
    alive, interacting = np.empty(samples), np.empty(samples)
    for k in range(samples):
        sim.run(until=float(k + 1))
        counts = sim.observe()
        alive[k] = counts.alive.sum()
        interacting[k] = counts.interacting.sum()
    return {"alive": alive, "interacting": interacting}


def active_fraction(counts: dict[str, np.ndarray], block: int) -> tuple[float, float]:
    """<alive>/<interacting> and its standard error from blocks of `block` samples."""
    n = counts["alive"].size // block * block
    a = counts["alive"][:n].reshape(-1, block).mean(axis=1)
    i = counts["interacting"][:n].reshape(-1, block).mean(axis=1)
    ratio = a.sum() / i.sum()
    per_block = a / i
    return ratio, per_block.std(ddof=1) / np.sqrt(per_block.size)


def assert_littles_law(e: float, length: float, samples: int, seed: int) -> None:
    counts = homeostasis(e, length, samples, seed)
    ratio, error = active_fraction(counts, block=50)
    theory = 1.0 / (1.0 + 0.01 / degradation_rate(e))
    assert (counts["interacting"] > counts["alive"]).mean() > 0.5, "hardly any dead cells"
    assert error < 0.01, f"error bar {error:.4f} too wide for a meaningful test"
    assert abs(ratio - theory) < 3 * error, (
        f"E = {e}: alive/(alive + interacting dead) = {ratio:.5f} +- {error:.5f}, "
        f"theory 1/(1 + k_death/k_deg) = {theory:.5f}"
    )
    # the homeostatic 1D ring holds 0.71 to 0.78 alive cells per unit length (docs/validation.md,
    # claim 1); a broad check that the run is homeostatic, not the target
    density = counts["alive"].mean() / length
    assert 0.6 < density < 0.85, f"alive per length {density:.3f}"


def test_littles_law_e0():
    """E = 0: theory 1/(1 + 0.01/0.11111) = 0.91743 (docs/model.md, Degradation, table)."""
    assert 1.0 / (1.0 + 0.01 / degradation_rate(0.0)) == pytest.approx(0.91743, abs=5e-6)
    assert_littles_law(0.0, length=100.0, samples=1500, seed=1)


@pytest.mark.slow
@pytest.mark.parametrize(("e", "theory"), [(-20.0, 0.90953), (20.0, 0.98862)])
def test_littles_law_slow(e, theory):
    assert 1.0 / (1.0 + 0.01 / degradation_rate(e)) == pytest.approx(theory, abs=5e-6)
    assert_littles_law(e, length=400.0, samples=3000, seed=2)


# docs/validation.md, claims 1 and 2 (2D box 20 x 20, one homeostasis run per E, t = 0..1000
# after 500 of equilibration, dt = 1e-3): rho_h (alive cells per area) and P_h = <F_int> of
# the alive cells, each +- its standard error (blocks of 50 time units).
VALIDATED_2D = {
    -20.0: ((0.9223, 0.0024), (4.010, 0.011)),
    0.0: ((0.935, 0.0019), (3.951, 0.011)),
    20.0: ((0.9994, 0.0016), (4.019, 0.010)),
}


@pytest.mark.slow
@pytest.mark.parametrize("e", sorted(VALIDATED_2D))
def test_homeostatic_density_and_pressure_match_the_validated_values(e):
    """The engine of today against the validated values of an earlier engine: a new realisation
    (another seed, the trajectories differ) must agree within two combined standard errors."""
    size = 20.0
    cfg = Config(
        geometry={"kind": "periodic-2d", "size": [size, size]},
        clones=[{"name": "only", "degradation_factor": e}],
        dt=1e-3,
        run={"equilibration_time": 500.0, "final_time": 1000.0},
    )
    sim = Simulation(cfg, seed=7)
    sim.run(until=0.0)
    every, block = 5.0, 10
    density, pressure = [], []
    for k in range(200):
        sim.run(until=(k + 1) * every)
        o = sim.observe()
        alive = o.alive.sum()
        density.append(alive / size**2)
        pressure.append(o.backbone_force_alive.sum() / alive)
    for name, values, (reference, reference_error) in zip(
        ("rho_h", "P_h"), (density, pressure), VALIDATED_2D[e], strict=True
    ):
        blocks = np.asarray(values).reshape(-1, block).mean(axis=1)
        mean, error = blocks.mean(), blocks.std(ddof=1) / np.sqrt(blocks.size)
        z = (mean - reference) / np.hypot(error, reference_error)
        found = f"{name} = {mean:.4f} +- {error:.4f}, validated {reference}"
        assert abs(z) < 2.0, f"E = {e}: {found} (z = {z:+.2f})"


def clone_counts(cfg: Config, seed: int, start: float, samples: int) -> dict[str, np.ndarray]:
    """Per-clone alive and interacting counts, once per time unit from `start` on."""
    sim = Simulation(cfg, seed=seed)
    sim.run(until=start)
    n_clones = len(cfg.clones)
    alive, interacting = np.empty((samples, n_clones)), np.empty((samples, n_clones))
    for k in range(samples):
        sim.run(until=start + k + 1)
        counts = sim.observe()
        alive[k], interacting[k] = counts.alive, counts.interacting
    return {"alive": alive, "interacting": interacting}


def test_each_clone_obeys_littles_law_with_its_own_death_rate():
    """Two clones with death rates 0.01 and 0.03 in one ring, observed during t < 0, where
    every newborn gets a random label so that both persist: each clone's alive/interacting
    ratio is 1/(1 + k_death/k_deg(E)) with its own k_death (Little's law per clone: its
    dead cells are its death flux k_death N_alive times their interacting time 1/k_deg)."""
    cfg = Config(
        geometry={"kind": "periodic-1d", "length": 200.0},
        clones=[
            {"name": "slow", "degradation_factor": 0.0},
            {"name": "fast", "degradation_factor": 0.0, "death_rate": 0.03},
        ],
        dt=2e-3,
        run={"equilibration_time": 1700.0, "final_time": 0.0},
    )
    rates = [p["death_rate"] for p in cfg.clone_parameters()]
    assert rates == [0.01, 0.03]
    counts = clone_counts(cfg, seed=3, start=-1500.0, samples=1500)
    for k, rate in enumerate(rates):
        per_clone = {key: v[:, k] for key, v in counts.items()}
        ratio, error = active_fraction(per_clone, block=50)
        theory = 1.0 / (1.0 + rate / degradation_rate(0.0))
        assert error < 0.01, f"clone {k}: error bar {error:.4f} too wide"
        assert abs(ratio - theory) < 3 * error, (
            f"clone {k} (k_death = {rate}): {ratio:.5f} +- {error:.5f}, theory {theory:.5f}"
        )
    # the clones differ: 0.9174 against 0.7874 is many error bars apart
    assert 1.0 / (1.0 + 0.01 / 0.1111) - 1.0 / (1.0 + 0.03 / 0.1111) > 0.1
