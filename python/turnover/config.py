"""The configuration of one simulation: a validated, immutable view of the Rust config.

Defaults and validation live in one place, the Rust parameters (crates/turnover-core,
`params.rs`); this module only carries the resolved nested dict that the binding returns, so no
default or rule is restated here. The structure is the same in TOML and as keyword arguments::

    dt = 0.001                   # Config(dt=1e-3,
    threads = 1                  #        threads=1,
    [geometry]                   #        geometry={"kind": "periodic-2d", "size": [50.0, 50.0]},
    kind = "periodic-2d"         #        clones=[{"name": "H", "degradation_factor": 2.0}],
    size = [50.0, 50.0]          #        model={"growth_rate": 0.1},
    [[clones]]                   #        run={"seed": 1, "final_time": 5000.0})
    name = "H"
    degradation_factor = 2.0
    [model]
    growth_rate = 0.1
    [run]
    seed = 1
    final_time = 5000.0

Omitted values take the defaults of `turnover._core.default_config()`.
"""

from __future__ import annotations

import copy
import os
import sys
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path
from typing import Any

from turnover import _core
from turnover._core import ConfigError
from turnover._files import read_text

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib


class Config:
    """A resolved, validated configuration (immutable).

    Top-level sections are attributes: ``cfg.dt``, ``cfg.threads``, ``cfg.geometry``,
    ``cfg.clones``, ``cfg.model["growth_rate"]``, ``cfg.run["seed"]``, ... Each returns a copy,
    so changing it does not change the config; use `replace` or `with_values` for a changed one.

    Raises `ConfigError` naming the field, the value and what is allowed for a bad value, an
    unknown key or a missing clone list.
    """

    __slots__ = ("_data",)
    _data: dict[str, Any]

    def __init__(self, **fields: Any) -> None:
        object.__setattr__(self, "_data", _core.resolve_config(fields))

    @classmethod
    def _from_resolved(cls, data: dict[str, Any]) -> Config:
        """Wrap a dict the binding has already resolved (no second validation)."""
        cfg = cls.__new__(cls)
        object.__setattr__(cfg, "_data", data)
        return cfg

    @classmethod
    def from_toml(cls, path: str | os.PathLike[str]) -> Config:
        """Read and validate a TOML file; errors name the file and the field."""
        path = Path(path)
        text = read_text(path, ConfigError, "config file")
        return cls.from_toml_text(text, source=str(path))

    @classmethod
    def from_toml_text(cls, text: str, source: str = "<string>") -> Config:
        """Parse and validate TOML text; `source` names it in error messages."""
        return cls._from_resolved(_core.parse_config_toml(text, source))

    def to_toml(self) -> str:
        """The resolved config as TOML (every value explicit; inf written as TOML inf)."""
        return _core.config_to_toml(self._data)

    def to_dict(self) -> dict[str, Any]:
        """The resolved config as a nested dict (a deep copy)."""
        return copy.deepcopy(self._data)

    def replace(self, **top_level: Any) -> Config:
        """A new validated Config with whole top-level entries replaced.

        A replaced section is taken as given and its omitted keys take their defaults, e.g.
        ``cfg.replace(threads=2, geometry={"kind": "disk", "radius": 10.0})``. To change single
        values inside a section use `with_values`.
        """
        data = self.to_dict()
        data.update(copy.deepcopy(top_level))
        return Config(**data)

    def with_values(self, values: Mapping[str, Any]) -> Config:
        """A new validated Config with values set by dotted path.

        ``cfg.with_values({"model.growth_rate": 0.2, "geometry.size": [20.0, 20.0],
        "clones.0.degradation_factor": 5.0, "clones.H.death_rate": 0.02})``; an integer
        segment indexes a list, and a clone is named by its index or its name (an unknown
        name raises ConfigError naming the clones).
        """
        data = self.to_dict()
        for dotted, value in values.items():
            _set_path(data, dotted, copy.deepcopy(value))
        return Config(**data)

    def differences(self, other: Config) -> set[str]:
        """Dotted keys (``model.growth_rate``, ``clones.1.degradation_factor``) whose values
        differ between this config and `other`, including keys present in only one."""
        mine, theirs = dict(_flatten(self._data)), dict(_flatten(other._data))
        keys = mine.keys() | theirs.keys()
        return {k for k in keys if mine.get(k, _MISSING) != theirs.get(k, _MISSING)}

    @property
    def domain(self) -> _core.Domain:
        """The simulation domain as the engine sees it: ``kind``, ``dimension`` (1 or 2),
        ``measure`` (length or area), ``periods`` and ``periodic`` per axis, ``wall_radius``
        (disk only) and ``wrap(positions)``."""
        return _core.Domain(self._data)

    def clone_parameters(self) -> list[dict[str, float]]:
        """The resolved cell parameters of each clone, in the order of ``clones``: the
        clone's own value where its table gives one, ``[model]``'s otherwise
        (docs/model.md, Cell types). Keys: growth_rate, growth_steepness, stall_force,
        growth_rate_noise, death_rate, degradation_time, mobility_scale, self_propulsion,
        rotational_diffusion, and ``passive`` (growth_rate and death_rate both 0)."""
        return _core.clone_parameters(self._data)

    def competing_clones(self) -> list[str]:
        """The names of the competing clones, in the order of ``clones``: every clone but the
        passive ones, whose resolved growth_rate and death_rate are both 0 (docs/model.md,
        Cell types; the engine's `CellParams::is_passive`). Population fractions such as the
        fitness N_H / N^t are taken over these."""
        return [
            clone["name"]
            for clone, params in zip(self._data["clones"], self.clone_parameters(), strict=True)
            if not params["passive"]
        ]

    def clone_index(self, name: str) -> int:
        """The index of the clone called `name`; ConfigError naming the clones if none is."""
        names = [c["name"] for c in self._data["clones"]]
        if name not in names:
            raise ConfigError(f"clone {name!r} does not exist; the clones are {', '.join(names)}")
        return names.index(name)

    def __getattr__(self, name: str) -> Any:
        # Only called for names that are not slots or methods: the config's top-level entries.
        if name.startswith("__") or name == "_data":
            raise AttributeError(name)
        try:
            return copy.deepcopy(self._data[name])
        except KeyError:
            raise AttributeError(
                f"Config has no entry {name!r}; entries: {', '.join(self._data)}"
            ) from None

    def __dir__(self) -> list[str]:
        return sorted(set(super().__dir__()) | set(self._data))

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("Config is immutable; use replace() or with_values()")

    def __delattr__(self, name: str) -> None:
        raise AttributeError("Config is immutable")

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Config):
            return NotImplemented
        return self._data == other._data

    def __hash__(self) -> int:
        return hash(self.to_toml())

    def __reduce__(self) -> tuple[Any, ...]:
        return (_config_from_dict, (self._data,))

    def __repr__(self) -> str:
        """The geometry and clones in full, and of the other entries only what differs from
        the defaults."""
        defaults = _core.resolve_config({"clones": self._data["clones"]})
        parts = []
        for key, value in self._data.items():
            if key in ("geometry", "clones"):
                parts.append(f"{key}={value!r}")
            elif isinstance(value, dict):
                changed = {
                    k: v for k, v in value.items() if defaults.get(key, {}).get(k, _MISSING) != v
                }
                if changed:
                    parts.append(f"{key}={changed!r}")
            elif defaults.get(key, _MISSING) != value:
                parts.append(f"{key}={value!r}")
        return f"Config({', '.join(parts)})"


_MISSING = object()


def _flatten(value: Any, prefix: str = "") -> Iterator[tuple[str, Any]]:
    """The leaves of a nested config dict as (dotted key, value): lists of tables by index
    (``clones.1.name``), other lists as values (``geometry.size``)."""
    if isinstance(value, dict):
        for k, v in value.items():
            yield from _flatten(v, f"{prefix}{k}.")
    elif isinstance(value, list) and any(isinstance(v, dict) for v in value):
        for k, v in enumerate(value):
            yield from _flatten(v, f"{prefix}{k}.")
    else:
        yield prefix[:-1], value


def parse_overrides(items: Iterable[str]) -> dict[str, Any]:
    """``KEY=VALUE`` strings (``turnover run --set``) as a dict of dotted keys and values.

    VALUE is read as a TOML value (``0.2``, ``1e3``, ``true``, ``[20.0, 20.0]``,
    ``"disk"``); what is not one is taken as a string (``geometry.kind=disk``). The values
    are validated where they are used (`Config.with_values`), like the file's. Raises
    ConfigError for an item without ``=`` or with an empty key, or a key given twice.
    """
    out: dict[str, Any] = {}
    for item in items:
        key, sep, text = item.partition("=")
        key, text = key.strip(), text.strip()
        if not sep or not key or not text:
            raise ConfigError(
                f"--set {item!r}: allowed KEY=VALUE with a dotted key, e.g. model.growth_rate=0.2"
            )
        if key in out:
            raise ConfigError(f"--set {key}: given twice")
        try:
            out[key] = tomllib.loads(f"v = {text}")["v"]
        except tomllib.TOMLDecodeError:
            out[key] = text
    return out


def _config_from_dict(data: dict[str, Any]) -> Config:
    """Unpickling: validate again, so a pickle from another code version is checked."""
    return Config(**data)


def _set_path(data: dict[str, Any], dotted: str, value: Any) -> None:
    """Set ``data[a][b]... = value`` for the path "a.b..."; missing tables are created. In a
    list an integer segment is an index and, in a list of named tables (the clones), a name
    picks the table of that name: ``clones.H.death_rate``."""
    keys = dotted.split(".")
    if not all(keys):
        raise ConfigError(f"{dotted!r}: not a dotted path such as 'model.growth_rate'")
    node: Any = data
    for depth, key in enumerate(keys):
        last = depth == len(keys) - 1
        where = ".".join(keys[: depth + 1])
        if isinstance(node, list):
            index = _list_index(node, key, where, dotted)
            if last:
                node[index] = value
            else:
                node = node[index]
        elif isinstance(node, dict):
            if last:
                node[key] = value
            else:
                node = node.setdefault(key, {})
        else:
            parent = ".".join(keys[:depth])
            raise ConfigError(f"{dotted}: {parent} is a value, not a table or list")


def _list_index(entries: list[Any], key: str, where: str, dotted: str) -> int:
    """The index in `entries` named by the path segment `key` (the path up to it is `where`,
    the whole path `dotted`): an integer, or the name of a table in a list of named tables
    (``clones.H``)."""
    names = [e["name"] for e in entries if isinstance(e, dict) and "name" in e]
    try:
        index = int(key)
    except ValueError:
        if key in names:
            return names.index(key)
        if names:
            what = (
                ("clone", "clones")
                if where.rpartition(".")[0] == "clones"
                else ("entry", "entries")
            )
            raise ConfigError(
                f"{dotted}: no {what[0]} named {key!r}; the {what[1]} are {', '.join(names)}"
            ) from None
        index = len(entries)  # not an index: the error below
    if not -len(entries) <= index < len(entries):
        raise ConfigError(f"{where}: no list entry {key!r} (the list has {len(entries)} entries)")
    return index
