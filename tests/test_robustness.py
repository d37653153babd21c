"""Bad input at every entry point gets one clear error (field, value, what is allowed), never a
traceback from inside the package, a panic or a hang; the config parser and the checkpoint
reader are fuzzed (hypothesis)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import turnover
from turnover import CheckpointError, ConfigError, Simulation, State, _core

CLONE = '[[clones]]\nname = "A"\ndegradation_factor = 0.0\n'

#: (TOML text, the field the message must name first)
TOML_CASES = [
    (CLONE + "[model]\ngrowth_rte = 0.1", "growth_rte"),
    (CLONE + '[model]\ngrowth_rate = "fast"', "model.growth_rate"),
    (CLONE + "[model]\ngrowth_rate = -0.1", "model.growth_rate"),
    (CLONE + "[model]\ngrowth_rate = nan", "model.growth_rate"),
    (CLONE + "[model]\ndeath_rate = -1.0", "model.death_rate"),
    (CLONE + "[model]\ndeath_rate = inf", "model.death_rate"),
    (CLONE + "[model]\nhertz_stiffness = 0.0", "model.hertz_stiffness"),
    (CLONE + "[model]\nnode_radius = -0.5", "model.node_radius"),
    (CLONE + "[model]\nnode_weight_at_birth = 0.0", "model.node_weight_at_birth"),
    (CLONE + "[model]\nnode_weight_at_birth = 1.5", "model.node_weight_at_birth"),
    (CLONE + "[model]\ndegradation_time = 0.0", "model.degradation_time"),
    (CLONE + "[model]\neffective_removal_threshold = 1.0", "model.effective_removal_threshold"),
    (CLONE + "[model]\ngrowth_rate_noise = 1.0", "model.growth_rate_noise"),
    (CLONE + "[model]\nwall_stiffness = 0.0", "model.wall_stiffness"),
    (CLONE + '[model]\ndead_contact_rule = "max"', "model.dead_contact_rule"),
    (CLONE + "[model]\nlifecycle = 1", "model.lifecycle"),
    (CLONE + "[model]\ndisk_rotational_drag = false", "model.disk_rotational_drag"),
    (CLONE + "dt = 0.0", "dt"),
    (CLONE + "dt = 1.0", "dt"),
    (CLONE + "dt = nan", "dt"),
    (CLONE + 'dt = "small"', "dt"),
    (CLONE + "threads = -1", "threads"),
    (CLONE + "threads = 1.5", "threads"),
    (CLONE + "threads = 5000", "threads"),
    (CLONE + '[geometry]\nkind = "sphere"', "geometry.kind"),
    (CLONE + '[geometry]\nkind = "disk"\nradius = 0.0', "geometry.radius"),
    (CLONE + '[geometry]\nkind = "disk"\nradius = 1.0', "geometry.radius"),
    (CLONE + '[geometry]\nkind = "disk"\nradius = 1e9', "geometry.radius"),
    (CLONE + '[geometry]\nkind = "disk"\nsize = [5.0, 5.0]', "geometry.size"),
    (CLONE + '[geometry]\nkind = "periodic-2d"\nsize = [2.0, 50.0]', "geometry.size[0]"),
    (CLONE + '[geometry]\nkind = "periodic-2d"\nsize = [50.0]', "geometry.size"),
    (CLONE + '[geometry]\nkind = "periodic-2d"\nsize = [50.0, -50.0]', "geometry.size[1]"),
    (CLONE + '[geometry]\nkind = "periodic-1d"\nlength = 2.0', "geometry.length"),
    (CLONE + '[geometry]\nkind = "periodic-1d"\nradius = 2.0', "geometry.radius"),
    (CLONE + "[geometry]\nlength = 20.0", "geometry"),
    ('[geometry]\nkind = "disk"', "clones"),
    ('[[clones]]\nname = ""\ndegradation_factor = 0.0', "clones[0].name"),
    ('[[clones]]\nname = "A"\ndegradation_factor = nan', "clones[0].degradation_factor"),
    ('[[clones]]\nname = "A"', "clones[0]"),
    ("[[clones]]\ndegradation_factor = 0.0", "clones[0]"),
    (CLONE + CLONE, "clones[1].name"),
    (CLONE + '[init]\nprotocol = "magic"', "init.protocol"),
    (CLONE + "[init]\ndensity = 0.0", "init.density"),
    (CLONE + "[run]\nseed = -1", "run.seed"),
    (CLONE + "[run]\nequilibration_time = -1.0", "run.equilibration_time"),
    (CLONE + "[run]\nfinal_time = -5000.0", "run.final_time"),
    (CLONE + "[run]\nmax_cells = 0", "run.max_cells"),
    (CLONE + "[neighbors]\nskin = 0.0", "neighbors.skin"),
    (CLONE + "[observe]\nevery = -1.0", "observe.every"),
    (CLONE + "[observe]\nannulus_count = 0", "observe.annulus_count"),
    (CLONE + "[observe]\nregions = { wall = [10] }", "observe.regions.wall"),
    (CLONE + "[observe]\nregions = { wall = [] }", "observe.regions.wall"),
    (CLONE + "[extra]\nx = 1", "extra"),
    ("dt = = 3", "bad.toml"),
    ("[model\n", "bad.toml"),
]


@pytest.mark.parametrize(("text", "field"), TOML_CASES)
def test_bad_toml_names_the_field(text, field):
    with pytest.raises(ConfigError) as e:
        turnover.Config.from_toml_text(text, source="bad.toml")
    message = str(e.value)
    assert message.startswith(field) or f"`{field}`" in message, message
    assert "\n" not in message.split(":", 1)[0]


KWARG_CASES = [
    ({"clones": [{"name": "A", "degradation_factor": True}]}, "clones[0].degradation_factor"),
    ({"clones": [{"name": "A", "degradation_factor": "0"}]}, "clones[0].degradation_factor"),
    ({"clones": [{"name": "A", "degradation_factor": 0.0}], "dt": float("nan")}, "dt"),
    ({"clones": [{"name": "A", "degradation_factor": 0.0}], "dt": [0.001]}, "dt"),
    ({"clones": [{"name": "A", "degradation_factor": 0.0}], "model": 3}, "model"),
    (
        {"clones": [{"name": "A", "degradation_factor": 0.0}], "model": {"lifecycle": "no"}},
        "model.lifecycle",
    ),
    ({"clones": [{"name": "A", "degradation_factor": 0.0}], "run": {"seed": 2**70}}, "run.seed"),
    (
        {"clones": [{"name": "A", "degradation_factor": 0.0}], "geometry": {"kind": 2}},
        "geometry.kind",
    ),
    ({"clones": {"name": "A"}}, "clones"),
    ({"clones": [{"name": "A", "degradation_factor": 0.0}], "run": {"seed": object()}}, "run.seed"),
]


@pytest.mark.parametrize(("fields", "field"), KWARG_CASES)
def test_bad_keyword_config_names_the_field(fields, field):
    with pytest.raises(ConfigError) as e:
        turnover.Config(**fields)
    assert str(e.value).startswith(field) or f"`{field}`" in str(e.value), str(e.value)


def _cfg(kind="periodic-2d"):
    geometry = {
        "periodic-2d": {"kind": "periodic-2d", "size": [10.0, 10.0]},
        "periodic-1d": {"kind": "periodic-1d", "length": 20.0},
        "disk": {"kind": "disk", "radius": 5.0},
    }[kind]
    return turnover.Config(geometry=geometry, clones=[{"name": "A", "degradation_factor": 0.0}])


def _two_cells(**overrides):
    fields = {
        "time": 0.0,
        "clone": [0, 0],
        "center": [[2.0, 2.0], [5.0, 5.0]],
        "angle": [0.0, 0.0],
        "separation": [0.5, 0.5],
        "growth_progress": [0.5, 0.5],
    }
    fields.update(overrides)
    return fields


STATE_CASES = [
    ("periodic-2d", {"clone": [0, 0, 0]}, "State.center"),
    ("periodic-2d", {"center": [[2.0, 2.0]]}, "center"),
    ("periodic-2d", {"center": [[2.0, 2.0, 0.0], [5.0, 5.0, 0.0]]}, "center"),
    ("periodic-2d", {"center": [[np.nan, 2.0], [5.0, 5.0]]}, "center[0]"),
    ("periodic-2d", {"separation": [-0.5, 0.5]}, "separation[0]"),
    ("periodic-2d", {"growth_progress": [0.5, 1.5]}, "growth_progress[1]"),
    ("periodic-2d", {"clone": [0, 3]}, "clone[1]"),
    ("periodic-2d", {"id": [4, 4]}, "id[1]"),
    ("periodic-2d", {"alive": [True, False]}, "death_time[1]"),
    ("periodic-2d", {"death_time": [1.0, np.nan]}, "death_time[0]"),
    ("periodic-1d", {"center": [[2.0, 1.0], [5.0, 0.0]]}, "center[0]"),
    ("periodic-1d", {"center": [[2.0, 0.0], [5.0, 0.0]], "angle": [0.3, 0.0]}, "angle[0]"),
    ("disk", {"center": [[2.0, 2.0], [9.0, 0.0]]}, "center[1]"),
    ("periodic-2d", {"time": float("inf")}, "time"),
]


@pytest.mark.parametrize(("kind", "overrides", "field"), STATE_CASES)
def test_bad_state_names_the_field(kind, overrides, field):
    with pytest.raises(ConfigError) as e:
        Simulation.from_state(_cfg(kind), State(**_two_cells(**overrides)))
    assert field in str(e.value), str(e.value)


@pytest.fixture(scope="module")
def checkpoint_bytes(tmp_path_factory):
    sim = Simulation(_cfg().with_values({"run.equilibration_time": 1.0}), seed=3)
    sim.run(until=-0.5)
    return sim.save_checkpoint(tmp_path_factory.mktemp("checkpoint") / "run.ckpt").read_bytes()


def _mutations(good: bytes):
    yield "empty", b""
    yield "truncated header", good[:10]
    yield "truncated body", good[: len(good) // 2]
    yield "missing digest", good[:-4]
    yield "trailing byte", good + b"\0"
    yield "wrong magic", b"X" + good[1:]
    yield "other version", good[:8] + (99).to_bytes(4, "little") + good[12:]
    yield "garbage", bytes(range(256)) * 4
    for offset in (20, 40, len(good) // 3, len(good) - 5):
        flipped = bytearray(good)
        flipped[offset] ^= 0x01
        yield f"bit flip at {offset}", bytes(flipped)


def test_bad_checkpoints_are_refused(checkpoint_bytes, tmp_path):
    count = 0
    for name, data in _mutations(checkpoint_bytes):
        path = tmp_path / f"{count}.ckpt"
        path.write_bytes(data)
        with pytest.raises(CheckpointError) as e:
            Simulation.load_checkpoint(path)
        assert str(path) in str(e.value), name
        count += 1
    assert count >= 12
    with pytest.raises(CheckpointError, match="not found"):
        Simulation.load_checkpoint(tmp_path / "missing.ckpt")
    with pytest.raises(CheckpointError):
        Simulation.load_checkpoint(tmp_path)  # a directory


CLI_CASES = [
    ["run", "missing.toml", "--out", "x"],
    ["run", "{config}", "--out", "{out}", "--seed", "-3"],
    ["run", "{config}", "--out", "{out}", "--seed", "abc"],
    ["run", "{config}", "--out", "{out}", "--final-time", "nan"],
    ["run", "{config}", "--out", "{out}", "--frobnicate"],
    ["run", "{config}"],
    ["info", "{tmp}"],
    ["info", "{tmp}/nothing-here"],
    ["no-such-command"],
]


@pytest.mark.parametrize("args", CLI_CASES, ids=lambda a: " ".join(a))
def test_bad_cli_input_exits_non_zero_without_traceback(args, tmp_path):
    config = tmp_path / "c.toml"
    config.write_text(CLONE + '[geometry]\nkind = "periodic-2d"\nsize = [6.0, 6.0]\n')
    filled = [a.format(config=config, out=tmp_path / "out", tmp=tmp_path) for a in args]
    r = subprocess.run(
        [sys.executable, "-m", "turnover", *filled], capture_output=True, text=True, timeout=60
    )
    assert r.returncode != 0
    assert "Traceback" not in r.stderr + r.stdout


# --- fuzzing -----------------------------------------------------------------------------------

SECTIONS = {
    "model": list(_core.default_config()["model"]),
    "run": list(_core.default_config()["run"]),
    "init": list(_core.default_config()["init"]),
    "geometry": ["kind", "length", "size", "radius"],
}
VALUES = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8),
    st.lists(st.floats(min_value=-1e3, max_value=1e3), max_size=3),
    st.sampled_from(["periodic-1d", "periodic-2d", "disk", "random-labels", "relabel"]),
)


@st.composite
def configs(draw):
    data = {"clones": [{"name": "A", "degradation_factor": draw(VALUES)}]}
    for section, keys in SECTIONS.items():
        if draw(st.booleans()):
            chosen = draw(st.lists(st.sampled_from([*keys, "bogus"]), max_size=3))
            data[section] = {k: draw(VALUES) for k in chosen}
    if draw(st.booleans()):
        data["dt"] = draw(VALUES)
    return data


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(configs())
def test_fuzzed_configs_give_a_config_or_a_config_error(data):
    try:
        cfg = turnover.Config(**data)
    except ConfigError:
        return
    # whatever validates must also round-trip through TOML
    assert turnover.Config.from_toml_text(cfg.to_toml()) == cfg


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=512))
def test_fuzzed_bytes_are_refused_as_checkpoints(data):
    with pytest.raises(CheckpointError):
        _core.Engine.from_checkpoint(data)


@settings(
    max_examples=100, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(st.data())
def test_fuzzed_mutations_of_a_checkpoint_are_refused(checkpoint_bytes, data):
    good = bytearray(checkpoint_bytes)
    for _ in range(data.draw(st.integers(min_value=1, max_value=4))):
        k = data.draw(st.integers(min_value=0, max_value=len(good) - 1))
        good[k] ^= data.draw(st.integers(min_value=1, max_value=255))
    assume(bytes(good) != checkpoint_bytes)  # two flips of one byte can cancel
    with pytest.raises(CheckpointError):
        _core.Engine.from_checkpoint(bytes(good))


def test_the_corpus_has_at_least_fifty_inputs(checkpoint_bytes):
    n = len(TOML_CASES) + len(KWARG_CASES) + len(STATE_CASES) + len(CLI_CASES)
    n += sum(1 for _ in _mutations(checkpoint_bytes)) + 2
    assert n >= 50
