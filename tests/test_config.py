"""turnover.Config: defaults from the Rust parameters, TOML <-> kwargs, errors naming the field."""

from __future__ import annotations

import math
import pickle
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import turnover
from conftest import two_clones
from turnover import Config, ConfigError, _core

ROOT = Path(__file__).resolve().parents[1]

TOML = """
dt = 0.002
threads = 2

[geometry]
kind = "disk"
radius = 12.5

[[clones]]
name = "H"
degradation_factor = 2.0

[[clones]]
name = "L"
degradation_factor = -20.0

[model]
growth_rate = 0.2

[run]
seed = 9
final_time = 100.0
"""

KWARGS = dict(
    dt=0.002,
    threads=2,
    geometry={"kind": "disk", "radius": 12.5},
    clones=[{"name": "H", "degradation_factor": 2.0}, {"name": "L", "degradation_factor": -20.0}],
    model={"growth_rate": 0.2},
    run={"seed": 9, "final_time": 100.0},
)


def test_defaults_come_from_the_rust_parameters():
    cfg = Config(clones=two_clones())
    defaults = _core.default_config()
    for section in ("dt", "threads", "init", "run"):
        assert getattr(cfg, section) == defaults[section]
    assert cfg.model == defaults["model"]
    # K_w has no number of its own unless given: the wall follows K
    assert "wall_stiffness" not in cfg.model
    stiff = cfg.with_values({"model.hertz_stiffness": 50.0})
    assert "wall_stiffness" not in stiff.model
    assert cfg.geometry == {"kind": "periodic-2d", "size": [50.0, 50.0]}


def test_the_defaults_are_the_specs():
    """docs/model.md, Parameters, and the issue's config example."""
    cfg = Config(clones=two_clones())
    m = cfg.model
    assert cfg.dt == 2e-3  # the one default that departs from InPartS' 1e-3: decision 0012
    assert m["node_radius"] == 0.5
    assert m["hertz_stiffness"] == 100.0
    assert m["internal_hardness_factor"] == 1.0
    assert m["growth_rate"] == 0.1
    assert m["growth_steepness"] == 5.0
    assert m["stall_force"] == 3.16
    assert m["death_rate"] == 0.01
    assert m["degradation_time"] == 10.0
    assert m["effective_removal_threshold"] == 0.1
    assert m["lifecycle"] is True
    assert cfg.run["final_time"] == 5000.0
    assert Config(clones=two_clones(), geometry={"kind": "periodic-1d"}).geometry["length"] == 1000
    assert Config(clones=two_clones(), geometry={"kind": "disk"}).geometry["radius"] == 25.0


def test_toml_and_kwargs_give_equal_configs(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text(TOML)
    from_file = Config.from_toml(path)
    from_kwargs = Config(**KWARGS)
    assert from_file == from_kwargs
    assert from_file.to_dict() == from_kwargs.to_dict()
    assert hash(from_file) == hash(from_kwargs)
    assert from_file.dt == 0.002
    assert from_file.threads == 2
    assert from_file.model["growth_rate"] == 0.2
    assert from_file.geometry == {"kind": "disk", "radius": 12.5}
    assert [c["name"] for c in from_file.clones] == ["H", "L"]
    assert from_file != Config(**{**KWARGS, "dt": 0.001})


def test_to_toml_round_trips_exactly():
    cfg = Config(**KWARGS).with_values({"model.growth_rate": 0.1 + 0.2})  # not a short decimal
    again = Config.from_toml_text(cfg.to_toml())
    assert again == cfg
    assert again.model["growth_rate"] == 0.1 + 0.2


def test_infinite_degradation_factors_are_accepted():
    clones = [
        {"name": "fast", "degradation_factor": math.inf},
        {"name": "slow", "degradation_factor": -math.inf},
    ]
    cfg = Config(clones=clones)
    assert [c["degradation_factor"] for c in cfg.clones] == [math.inf, -math.inf]
    text = cfg.to_toml()
    assert "inf" in text
    assert Config.from_toml_text(text) == cfg
    toml = '[[clones]]\nname = "a"\ndegradation_factor = inf\n'
    toml += '[[clones]]\nname = "b"\ndegradation_factor = -inf\n'
    assert Config.from_toml_text(toml) == cfg.replace(
        clones=[
            {"name": "a", "degradation_factor": math.inf},
            {"name": "b", "degradation_factor": -math.inf},
        ]
    )


def _toml_error(text: str) -> str:
    with pytest.raises(ConfigError) as info:
        Config.from_toml_text(text, source="bad.toml")
    return str(info.value)


CLONE = '[[clones]]\nname = "H"\ndegradation_factor = 0.0\n'


@pytest.mark.parametrize(
    ("fields", "named"),
    [
        ({"model": {"growth_rte": 0.1}}, "growth_rte"),
        ({"model": {"growth_rate": "fast"}}, "growth_rate"),
        ({"dt": math.nan}, "dt"),
        ({"dt": -1e-3}, "dt"),
        ({"model": {"death_rate": -0.01}}, "death_rate"),
        ({"geometry": {"kind": "torus"}}, "torus"),
        ({"geometry": {"kind": "disk", "radius": 0.0}}, "radius"),
        ({"geometry": {"kind": "periodic-2d", "size": [50.0, -1.0]}}, "size"),
        ({"run": {"seed": -1}}, "seed"),
        ({"colones": []}, "colones"),
    ],
)
def test_bad_values_raise_config_error_naming_the_field(fields, named):
    with pytest.raises(ConfigError, match=named):
        Config(clones=two_clones(), **fields)


def test_no_clones_is_an_error():
    with pytest.raises(ConfigError, match="clones"):
        Config()
    with pytest.raises(ConfigError, match="clones"):
        Config(clones=[])


def test_toml_errors_name_the_field():
    assert "growth_rte" in _toml_error(CLONE + "[model]\ngrowth_rte = 0.1\n")
    assert "growth_rate" in _toml_error(CLONE + '[model]\ngrowth_rate = "fast"\n')
    assert "dt" in _toml_error(CLONE + "dt = nan\n")
    assert "death_rate" in _toml_error(CLONE + "[model]\ndeath_rate = -0.01\n")
    assert "bad.toml" in _toml_error("dt = = 1\n")  # not TOML: the source is named


def test_error_message_names_the_value():
    with pytest.raises(ConfigError, match=r"-0\.5"):
        Config(clones=two_clones(), model={"death_rate": -0.5})


def test_messages_round_derived_numbers_say_a_number_and_suggest_the_close_key():
    """Issue 17, item 9: the binding passes the engine's messages through unchanged."""
    with pytest.raises(ConfigError) as e:
        Config(clones=two_clones(), geometry={"kind": "periodic-2d", "size": [3.0, 50.0]})
    assert str(e.value).endswith("a periodic side must be >= 3 (2R + skin) = 3.9")
    with pytest.raises(ConfigError, match=r"^model\.growth_rate: .*expected a number$"):
        Config(clones=two_clones(), model={"growth_rate": "fast"})
    with pytest.raises(ConfigError) as e:
        Config(clones=two_clones(), model={"growth_rat": 0.2})
    assert str(e.value) == (
        "model.growth_rat: unknown field `growth_rat`: did you mean `growth_rate`?"
    )


@pytest.mark.parametrize(
    ("fields", "named"),
    [
        ({"run": {"equilibration_time": 1e300}}, "run.equilibration_time: got 1e300"),
        ({"run": {"final_time": 1e300}}, "run.final_time: got 1e300"),
        ({"dt": 1e-12}, "run.equilibration_time: got 1000"),
    ],
)
def test_a_run_the_clock_cannot_count_is_refused(fields, named):
    """Issue 17, item 8: t + dt == t at |t| = 1e300, so the run would never end."""
    with pytest.raises(ConfigError, match=rf"^{named}; the clock .* resolves a step"):
        Config(clones=two_clones(), **fields)


def test_missing_file_names_the_path(tmp_path):
    path = tmp_path / "nowhere.toml"
    with pytest.raises(ConfigError, match=r"nowhere\.toml"):
        Config.from_toml(path)


def test_config_is_immutable_and_hands_out_copies():
    cfg = Config(**KWARGS)
    with pytest.raises(AttributeError):
        cfg.dt = 1.0
    model = cfg.model
    model["growth_rate"] = 5.0
    cfg.clones.append({"name": "X", "degradation_factor": 1.0})
    cfg.to_dict()["model"]["growth_rate"] = 7.0
    assert cfg.model["growth_rate"] == 0.2
    assert len(cfg.clones) == 2
    with pytest.raises(AttributeError, match="no entry"):
        _ = cfg.no_such_section


def test_replace_and_with_values_return_new_validated_configs():
    cfg = Config(**KWARGS)
    two = cfg.replace(threads=1, geometry={"kind": "periodic-2d", "size": [20.0, 20.0]})
    assert two.threads == 1
    assert two.geometry == {"kind": "periodic-2d", "size": [20.0, 20.0]}
    assert cfg.threads == 2  # unchanged
    three = two.with_values(
        {
            "model.growth_rate": 0.05,
            "geometry.size": [30.0, 10.0],
            "clones.1.degradation_factor": 5.0,
        }
    )
    assert three.model["growth_rate"] == 0.05
    assert three.model["stall_force"] == cfg.model["stall_force"]
    assert three.geometry["size"] == [30.0, 10.0]
    assert three.clones[1]["degradation_factor"] == 5.0
    assert two.model["growth_rate"] == 0.2
    with pytest.raises(ConfigError, match="growth_rate"):
        cfg.with_values({"model.growth_rate": -1.0})
    with pytest.raises(ConfigError, match="growth_rte"):
        cfg.with_values({"model.growth_rte": 0.1})
    with pytest.raises(ConfigError, match=r"clones\.5"):
        cfg.with_values({"clones.5.name": "X"})


def test_repr_shows_geometry_clones_and_changed_values():
    text = repr(Config(**KWARGS))
    assert text.startswith("Config(")
    assert "disk" in text
    assert "'H'" in text
    assert "growth_rate" in text
    assert "stall_force" not in text  # a default


def test_pickle_round_trip():
    cfg = Config(**KWARGS)
    assert pickle.loads(pickle.dumps(cfg)) == cfg


def test_example_config():
    example = Config.from_toml(ROOT / "examples" / "quick-competition-2d.toml")
    assert example.geometry == {"kind": "periodic-2d", "size": [20.0, 20.0]}
    assert [(c["name"], c["degradation_factor"]) for c in example.clones] == [
        ("H", 20.0),
        ("L", 0.0),
    ]
    assert example.run["equilibration_time"] == 200.0
    assert example.run["final_time"] == 500.0


@given(rate=st.floats(min_value=1e-6, max_value=10.0), seed=st.integers(0, 2**63 - 1))
def test_values_round_trip_through_toml(rate, seed):
    cfg = Config(clones=two_clones(), model={"growth_rate": rate}, run={"seed": seed})
    again = Config.from_toml_text(cfg.to_toml())
    assert again == cfg
    assert again.model["growth_rate"] == rate
    assert again.run["seed"] == seed


def test_public_names():
    assert turnover.ConfigError is _core.ConfigError
    assert issubclass(turnover.ConfigError, ValueError)
    assert turnover.__version__ == _core.__version__
    # `turnover.run` is the function; the module that implements it is turnover.runner
    assert callable(turnover.run)
    assert turnover.run.__module__ == "turnover.runner"
    assert issubclass(turnover.RunDirectoryError, turnover.ConfigError)


def test_differences_name_the_dotted_keys_that_differ():
    cfg = Config(clones=two_clones())
    assert cfg.differences(cfg) == set()
    other = cfg.with_values(
        {"model.growth_rate": 0.5, "clones.1.degradation_factor": 3.0, "threads": 2}
    )
    expected = {"model.growth_rate", "clones.1.degradation_factor", "threads"}
    assert cfg.differences(other) == expected
    assert other.differences(cfg) == expected
    # a list of values is one value; a list of tables is compared entry by entry
    boxed = cfg.replace(geometry={"kind": "periodic-2d", "size": [10.0, 12.0]})
    assert "geometry.size" in cfg.differences(boxed)
    three = cfg.replace(clones=[*two_clones(), {"name": "C", "degradation_factor": 1.0}])
    assert {"clones.2.name", "clones.2.degradation_factor"} <= cfg.differences(three)


@pytest.mark.parametrize(
    ("geometry", "dimension", "measure", "periodic", "wall"),
    [
        ({"kind": "periodic-1d", "length": 300.0}, 1, 300.0, (True, False), None),
        ({"kind": "periodic-2d", "size": [20.0, 30.0]}, 2, 600.0, (True, True), None),
        ({"kind": "disk", "radius": 10.0}, 2, math.pi * 100.0, (False, False), 10.0),
    ],
)
def test_the_domain_comes_from_the_engine(geometry, dimension, measure, periodic, wall):
    cfg = Config(geometry=geometry, clones=[{"name": "A", "degradation_factor": 0.0}])
    d = cfg.domain
    assert d.kind == geometry["kind"]
    assert (d.dimension, d.periodic, d.wall_radius) == (dimension, periodic, wall)
    assert d.measure == pytest.approx(measure, rel=1e-15)
    x = np.array([[-1.0, 31.0], [5.0, 0.0]])
    wrapped = d.wrap(x)
    for a, p in enumerate(d.periods):
        expected = np.mod(x[:, a], p) if p > 0 else x[:, a]
        np.testing.assert_array_equal(wrapped[:, a], expected)


def test_a_geometry_refuses_the_size_field_of_another_kind():
    with pytest.raises(ConfigError, match=r"geometry.size: is not a parameter of kind \"disk\""):
        Config(
            geometry={"kind": "disk", "size": [5.0, 5.0]},
            clones=[{"name": "A", "degradation_factor": 0.0}],
        )
