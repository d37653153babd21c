"""Shared helpers of the Python tests."""

from __future__ import annotations

import dataclasses

import numpy as np

import turnover


def assert_states_identical(a: turnover.State, b: turnover.State) -> None:
    """Every field equal bit for bit (NaN death times compare equal to NaN)."""
    assert a.time == b.time
    for field in dataclasses.fields(turnover.State):
        if field.name == "time":
            continue
        x, y = getattr(a, field.name), getattr(b, field.name)
        assert x.dtype == y.dtype, field.name
        assert x.shape == y.shape, field.name
        equal_nan = x.dtype.kind == "f"
        assert np.array_equal(x, y, equal_nan=equal_nan), f"State.{field.name} differs"


def two_clones(e_high: float = 20.0, e_low: float = 0.0) -> list[dict[str, object]]:
    return [
        {"name": "H", "degradation_factor": e_high},
        {"name": "L", "degradation_factor": e_low},
    ]


def assert_datasets_equal(a, b) -> None:
    """Every variable and coordinate identical (values, dims, attributes), and the dataset
    attributes too, except when the file was created."""
    import xarray as xr

    bare_a, bare_b = a.copy(), b.copy()
    bare_a.attrs, bare_b.attrs = {}, {}
    xr.testing.assert_identical(bare_a, bare_b)
    skip = {"created"}
    assert {k: v for k, v in a.attrs.items() if k not in skip} == {
        k: v for k, v in b.attrs.items() if k not in skip
    }


def assert_trajectories_equal(path_a, path_b) -> None:
    """The same frames: step, box, particles, bonds and every log array."""
    import gsd.hoomd

    with gsd.hoomd.open(path_a) as fa, gsd.hoomd.open(path_b) as fb:
        assert len(fa) == len(fb)
        for i, (x, y) in enumerate(zip(fa, fb, strict=True)):
            assert x.configuration.step == y.configuration.step, i
            np.testing.assert_array_equal(x.configuration.box, y.configuration.box)
            assert x.particles.N == y.particles.N, i
            assert x.particles.types == y.particles.types
            for name in ("typeid", "position", "diameter"):
                np.testing.assert_array_equal(
                    getattr(x.particles, name), getattr(y.particles, name), err_msg=name
                )
            assert x.bonds.N == y.bonds.N
            np.testing.assert_array_equal(x.bonds.group, y.bonds.group)
            assert x.log.keys() == y.log.keys()
            for key in x.log:
                assert np.array_equal(x.log[key], y.log[key], equal_nan=True), (i, key)


TINY_TOML = """\
# A run of about half a second: 8 x 8 box, t = -10 to 10.
[geometry]
kind = "periodic-2d"
size = [8.0, 8.0]

[[clones]]
name = "H"
degradation_factor = 20.0

[[clones]]
name = "L"
degradation_factor = 0.0

[run]
seed = 4
equilibration_time = 10.0
final_time = 10.0

[observe]
every = 1.0
snapshot_every = 2.0
checkpoint_every = 4.0
"""


#: The tests' study (CLI, figures, dry run): five E with homeostasis, four pairs, one
#: realisation each; t = -10 to 20 at the quick scale. `tiny_study` fills in the geometry.
TINY_STUDY = """\
[study]
name = "tiny-{kind}"
seed = 3
degradation_factors = [-20, 0, 2, 5, 20]
pairs = [[20, 0], [2, -20], [20, 5], [0, 0]]
realisations = 1
homeostasis = true

[scale.quick]
run.final_time = 20.0

[geometry]
{geometry}

[run]
equilibration_time = 10.0
final_time = 100.0

[observe]
every = 1.0
snapshot_every = 5.0
annulus_count = 3
"""


#: A crowded 6 x 6 box growing fast: with dt = 0.1 the first crowded step moves nodes by more
#: than a radius, and the run fails (SimulationError) within a few time units. Tests put
#: `dt` before it, and `final_time` (its [run] table is last) and further tables after it.
BLOWING_UP = """\
[geometry]
kind = "periodic-2d"
size = [6.0, 6.0]

[init]
density = 0.3

[model]
growth_rate = 1.0

[run]
equilibration_time = 0.0
"""


def tiny_study(directory, kind: str):
    """TINY_STUDY in the geometry `kind` (a 6 x 6 box, a disk of radius 4 or a ring of length
    30), written to directory/KIND.toml; returns its path."""
    geometry = {
        "periodic-1d": 'kind = "periodic-1d"\nlength = 30.0',
        "periodic-2d": 'kind = "periodic-2d"\nsize = [6.0, 6.0]',
        "disk": 'kind = "disk"\nradius = 4.0',
    }[kind]
    path = directory / f"{kind}.toml"
    path.write_text(TINY_STUDY.format(kind=kind, geometry=geometry))
    return path
