"""A study: the ensembles of the paper as one TOML file, validated before anything runs.

A study names a clone set (degradation factors E), which pairs of clones compete, the
single-clone homeostasis runs, the realisations per state point, the base config of every run,
a study seed and further sweep axes over any config value. `Study.from_toml` reads it, builds
the config of every state point and validates each with `turnover.Config`, so a bad file fails
with one message (field, value, what is allowed) before a single run starts.

A state point is a pair (clones H and L, H the clone with the higher E, i.e. the higher active
density rho_h) or a homeostasis run (one clone, named A), times one value of each sweep axis. Its
label is canonical, e.g. ``H=20,L=0`` or ``E=-inf,model.growth_rate=0.05``, and names its
directory. ``[[clones]]`` tables named H, L or A give those clones their own cell parameters,
a table of another name adds a passive clone to every state point, and a sweep axis or
``--set`` names a clone's parameter by the clone's name (``clones.H.death_rate``).
The seed of realisation r of a state point is

    seed = int.from_bytes(sha256(f"turnover-study-seed-v1\\n{study_seed}\\n{label}\\n{r}")[:8],
                          "big") >> 1

(the first 8 bytes of the SHA-256 of that UTF-8 text, big-endian, shifted right by one bit so
that it lies in [0, 2^63) and fits TOML's ``run.seed``), so any realisation can be recomputed
alone: `Study.run_one` or ``turnover run DIR/runs/<label>/<r>/config.toml``. docs/sweeps.md is
the reference of the file format.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import itertools
import math
import os
import sys
from collections.abc import Iterator, Mapping
from pathlib import Path, PurePosixPath
from typing import Any, Literal

from turnover._core import ConfigError
from turnover._files import read_text
from turnover.config import Config, _list_index, _set_path
from turnover.io.study_dir import StudyError, label_value, run_path

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

#: Prefix of the text hashed into a realisation's seed; bumped only if the formula changes.
SEED_DOMAIN = "turnover-study-seed-v1"
SCALES = ("quick", "paper")
PAIRS_CHOICES = ("all", "none")
#: The orders in which a sweep starts a study's runs (`Study.schedule`).
ORDER_CHOICES = ("points", "balanced")
#: Names of the clones of a pair (H has the higher E) and of the one clone of a homeostasis run.
PAIR_CLONES = ("H", "L")
HOMEOSTASIS_CLONE = "A"
#: Keys of the [study] table, with their defaults (None: required or computed).
STUDY_KEYS: dict[str, Any] = {
    "name": None,
    "seed": None,
    "scale": "paper",
    "degradation_factors": None,
    "infinite": False,
    "pairs": "all",
    "neutral": False,
    "realisations": None,
    "homeostasis": False,
    "homeostasis_realisations": 1,
    "order": "points",
}
#: Top-level tables of a study file that are not part of the base config.
STUDY_TABLES = ("study", "sweep", "scale")
_SEED_LIMIT = 2**63

Kind = Literal["competition", "homeostasis"]


@dataclasses.dataclass(frozen=True)
class StatePoint:
    """One state point: a pair of clones (or one clone), one value of each sweep axis, and
    the validated config of its runs (without their seed)."""

    label: str
    kind: Kind
    #: (E_H, E_L) for a pair, (E,) for a homeostasis run.
    degradation_factors: tuple[float, ...]
    #: The sweep axes' values at this point, by dotted path, as resolved by the config.
    axes: tuple[tuple[str, Any], ...]
    config: Config
    realisations: int

    @property
    def clone_names(self) -> tuple[str, ...]:
        return PAIR_CLONES if self.kind == "competition" else (HOMEOSTASIS_CLONE,)


@dataclasses.dataclass(frozen=True)
class Realisation:
    """One run of a study: realisation `index` of a state point, with its derived seed."""

    point: StatePoint
    index: int
    seed: int

    @property
    def name(self) -> str:
        """``r0000``, ``r0001``, ... (four digits or more, enough for every realisation)."""
        width = max(4, len(str(self.point.realisations - 1)))
        return f"r{self.index:0{width}d}"

    @property
    def run_dir(self) -> PurePosixPath:
        """The run directory relative to the study directory: runs/<label>/<name>."""
        return run_path(self.point.label, self.name)

    @property
    def id(self) -> str:
        """``<label>/<name>``: the run's key in the study index."""
        return f"{self.point.label}/{self.name}"

    def config(self) -> Config:
        """The config of this run, its seed included (as written to its config.toml)."""
        return self.point.config.with_values({"run.seed": self.seed})


def realisation_seed(study_seed: int, label: str, realisation: int) -> int:
    """The seed of realisation `realisation` (0-based) of the state point `label`:
    the first 8 bytes of SHA-256("turnover-study-seed-v1\\n{study_seed}\\n{label}\\n{r}"),
    big-endian, shifted right by one bit (so in [0, 2^63))."""
    text = f"{SEED_DOMAIN}\n{study_seed}\n{label}\n{realisation}"
    digest = hashlib.sha256(text.encode("utf-8")).digest()
    return int.from_bytes(digest[:8], "big") >> 1


class Study:
    """A validated study: its state points, their configs, and the seeds of every run.

    Build it with `Study.from_toml(path)` or `Study.from_toml_text(text)`; ``scale=`` overrides
    the file's ``study.scale``. Raises `StudyError` (a `ConfigError`) for a bad file.
    """

    def __init__(
        self,
        *,
        name: str,
        seed: int,
        scale: str,
        text: str,
        source: str,
        points: tuple[StatePoint, ...],
        order: str = STUDY_KEYS["order"],
    ) -> None:
        self.name = name
        self.seed = seed
        self.scale = scale
        #: The study file's text, as given (a sweep keeps a copy in its directory).
        self.text = text
        self.source = source
        self.points = points
        #: ``study.order``: the order in which a sweep starts the runs (`schedule`).
        self.order = order
        #: The ``--set`` values applied on top of the file (key: value), for provenance.
        self.overrides: dict[str, Any] = {}

    @classmethod
    def from_toml(
        cls,
        path: str | os.PathLike[str],
        *,
        scale: str | None = None,
        overrides: Mapping[str, Any] | None = None,
    ) -> Study:
        path = Path(path)
        text = read_text(path, StudyError, "study file")
        return cls.from_toml_text(
            text, source=str(path), scale=scale, default_name=path.stem, overrides=overrides
        )

    @classmethod
    def from_toml_text(
        cls,
        text: str,
        source: str = "<study>",
        *,
        scale: str | None = None,
        default_name: str = "study",
        overrides: Mapping[str, Any] | None = None,
    ) -> Study:
        """`overrides` (``turnover sweep --set``): dotted keys of the study file and their
        values, set after the scale's values (``model.growth_rate``, ``study.realisations``)
        and validated as the file's."""
        try:
            document = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise StudyError(f"{source}: not valid TOML ({e})") from None
        return _build(
            document,
            text=text,
            source=source,
            scale=scale,
            default_name=default_name,
            overrides=dict(overrides or {}),
        )

    # --- the runs --------------------------------------------------------------------------

    def realisations(self, kind: Kind | None = None) -> Iterator[Realisation]:
        """Every run of the study (or of one kind), state point by state point."""
        for point in self.points:
            if kind is not None and point.kind != kind:
                continue
            for index in range(point.realisations):
                yield Realisation(point, index, realisation_seed(self.seed, point.label, index))

    def schedule(self) -> list[Realisation]:
        """Every run, in the order a sweep starts them. ``study.order = "points"``: state point
        by state point. ``"balanced"``: by the share of its point's ensemble that a run
        completes, so that all points fill at the same pace (r0000 of every pair, then r0001,
        ...; a point of fewer realisations, e.g. one homeostasis run, when the others are half
        done) and a study stopped part-way holds comparable ensembles, the neutral control's
        included. The order decides which runs exist first, never what a run computes."""
        runs = list(self.realisations())
        if self.order == "balanced":
            # stable: at equal shares the points keep the study's order
            runs.sort(key=lambda r: (r.index + 0.5) / r.point.realisations)
        return runs

    def point(self, label: str) -> StatePoint:
        for point in self.points:
            if point.label == label:
                return point
        raise StudyError(f"{self.source}: no state point {label!r} in the study")

    def realisation(self, label: str, index: int) -> Realisation:
        point = self.point(label)
        if not 0 <= index < point.realisations:
            raise StudyError(
                f"{label}: no realisation {index} (the point has {point.realisations}: "
                f"0 to {point.realisations - 1})"
            )
        return Realisation(point, index, realisation_seed(self.seed, label, index))

    def run_one(
        self, label: str, index: int, out: str | os.PathLike[str], *, progress: bool = False
    ) -> Path:
        """Recompute one realisation alone into the run directory `out` (`turnover.run`);
        it gives the same values as the same run in a sweep."""
        from turnover.runner import run

        r = self.realisation(label, index)
        return run(r.config(), out, r.seed, progress=progress)

    def kinds(self) -> tuple[Kind, ...]:
        """The kinds of state point the study has, competition first."""
        present = {p.kind for p in self.points}
        return tuple(k for k in ("competition", "homeostasis") if k in present)

    def __len__(self) -> int:
        return sum(p.realisations for p in self.points)

    def __repr__(self) -> str:
        counts = ", ".join(
            f"{sum(1 for p in self.points if p.kind == k)} {k} points" for k in self.kinds()
        )
        return f"Study({self.name!r}, scale={self.scale!r}, {counts}, {len(self)} runs)"


# --- building ---------------------------------------------------------------------------------


def _build(
    document: dict[str, Any],
    *,
    text: str,
    source: str,
    scale: str | None,
    default_name: str,
    overrides: dict[str, Any] | None = None,
) -> Study:
    def fail(message: str) -> StudyError:
        where = f"{source} with --set {', '.join(overrides)}" if overrides else source
        return StudyError(f"{where}: {message}")

    study_table = document.get("study")
    if not isinstance(study_table, dict):
        raise fail(
            "no [study] table; a study file needs at least [study] seed = ... and a clone set"
        )
    chosen = study_table.get("scale", STUDY_KEYS["scale"]) if scale is None else scale
    if chosen not in SCALES:
        raise fail(f"study.scale = {chosen!r}: allowed {' or '.join(map(repr, SCALES))}")
    document = _apply_scale(document, chosen, fail)
    clone_values: dict[str, Any] = {}
    for dotted, value in (overrides or {}).items():
        if dotted.split(".")[0] == "scale":
            raise fail(f"{dotted}: the scale is chosen with --scale, not --set")
        if dotted.split(".")[0] == "clones":
            # a clone's value is set in each state point's config, where its clones exist
            _check_clone_path(dotted, "--set ", fail)
            clone_values[dotted] = value
            continue
        try:
            _set_path(document, dotted, copy.deepcopy(value))
        except ConfigError as e:
            raise fail(str(e)) from None

    study = document["study"]
    unknown = sorted(set(study) - set(STUDY_KEYS))
    if unknown:
        raise fail(f"study.{unknown[0]}: unknown key; allowed: {', '.join(STUDY_KEYS)}")
    seed = study.get("seed")
    if seed is None:
        raise fail("study.seed: required (an integer in [0, 2^63): the seed of the whole study)")
    if not _is_int(seed) or not 0 <= seed < _SEED_LIMIT:
        raise fail(f"study.seed = {seed!r}: allowed an integer in [0, 2^63)")
    name = study.get("name", default_name)
    if not isinstance(name, str) or not name:
        raise fail(f"study.name = {name!r}: allowed a non-empty string")
    order = study.get("order", STUDY_KEYS["order"])
    if order not in ORDER_CHOICES:
        raise fail(f"study.order = {order!r}: allowed {' or '.join(map(repr, ORDER_CHOICES))}")
    for key in ("infinite", "neutral", "homeostasis"):
        if not isinstance(study.get(key, STUDY_KEYS[key]), bool):
            raise fail(f"study.{key} = {study[key]!r}: allowed true or false")

    factors = _clone_set(study, fail)
    pairs = _pairs(study, factors, fail)
    homeostasis = bool(study.get("homeostasis", False))
    if not pairs and not homeostasis:
        raise fail(
            "the study has no runs: study.pairs = 'none' and study.homeostasis = false; "
            "choose pairs or homeostasis runs"
        )
    if homeostasis and factors is None:
        raise fail("study.homeostasis = true needs study.degradation_factors (one run per E)")
    realisations = _count(study, "realisations", fail, required=bool(pairs))
    homeostasis_realisations = _count(study, "homeostasis_realisations", fail, required=False)

    base = _base_config(document, fail)
    own, extra = _clone_tables(base.pop("clones", None), fail)
    axes = _axes(document.get("sweep", {}), fail)

    points: list[StatePoint] = []
    specs: list[tuple[Kind, tuple[float, ...], int]] = [
        ("competition", pair, realisations) for pair in pairs
    ]
    if homeostasis:
        specs += [("homeostasis", (e,), homeostasis_realisations) for e in factors or ()]
    for kind, es, count in specs:
        names = PAIR_CLONES if kind == "competition" else (HOMEOSTASIS_CLONE,)
        data = copy.deepcopy(base)
        data["clones"] = [
            {**own.get(n, {}), "name": n, "degradation_factor": e}
            for n, e in zip(names, es, strict=True)
        ] + copy.deepcopy(extra)
        head = (
            f"H={label_value(es[0])},L={label_value(es[1])}"
            if kind == "competition"
            else f"E={label_value(es[0])}"
        )
        try:
            config = Config(**data)
            if clone_values:
                config = config.with_values(clone_values)
        except ConfigError as e:
            raise fail(f"base config (state point {head}): {e}") from None
        for combo in itertools.product(*(values for _, values in axes)):
            values = {path: v for (path, _), v in zip(axes, combo, strict=True)}
            try:
                point_config = config.with_values(values) if values else config
            except ConfigError as e:
                shown = ", ".join(f"sweep.{k} = {v!r}" for k, v in values.items())
                raise fail(f"{shown}: {e}") from None
            where = f"state point {head}" + "".join(
                f", sweep.{k} = {v!r}" for k, v in values.items()
            )
            _check_competing(point_config, names, where, fail)
            resolved = tuple((path, _get_path(point_config.to_dict(), path)) for path in values)
            label = head + "".join(f",{path}={label_value(v, path, fail)}" for path, v in resolved)
            points.append(StatePoint(label, kind, es, resolved, point_config, count))
    labels = [p.label for p in points]
    if len(set(labels)) != len(labels):
        duplicate = next(label for label in labels if labels.count(label) > 1)
        raise fail(
            f"two state points have the label {duplicate!r}: a sweep axis has two values that "
            "the config resolves to the same value"
        )
    result = Study(
        name=name,
        seed=int(seed),
        scale=chosen,
        text=text,
        source=source,
        points=tuple(points),
        order=order,
    )
    result.overrides = dict(overrides or {})
    return result


def _apply_scale(document: dict[str, Any], scale: str, fail: Any) -> dict[str, Any]:
    """The document with the [scale.<scale>] overrides merged in (tables merge key by key,
    every other value is replaced)."""
    presets = document.get("scale", {})
    if not isinstance(presets, dict):
        raise fail(f"scale = {presets!r}: allowed tables [scale.quick] and [scale.paper]")
    unknown = sorted(set(presets) - set(SCALES))
    if unknown:
        raise fail(f"[scale.{unknown[0]}]: unknown scale; allowed [scale.quick], [scale.paper]")
    if scale == "quick" and "quick" not in presets:
        raise fail(
            'study.scale = "quick", but the study has no [scale.quick] table of the values '
            "that make it quick (e.g. study.realisations, geometry.size, run.final_time)"
        )
    override = presets.get(scale, {})
    if not isinstance(override, dict):
        raise fail(f"scale.{scale} = {override!r}: allowed a table of values to override")
    if "scale" in override or "scale" in override.get("study", {}):
        raise fail(f"[scale.{scale}]: cannot set the scale itself")
    merged = {k: v for k, v in document.items() if k != "scale"}
    return _merge(merged, override)


def _merge(base: dict[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    out = copy.deepcopy(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _clone_set(study: dict[str, Any], fail: Any) -> tuple[float, ...] | None:
    """study.degradation_factors (+ inf and -inf with study.infinite), in the given order."""
    values = study.get("degradation_factors")
    if values is None:
        return None
    if not isinstance(values, list) or not values:
        raise fail(
            f"study.degradation_factors = {values!r}: allowed a non-empty list of numbers "
            "(inf and -inf included)"
        )
    factors = [_factor(v, "study.degradation_factors", fail) for v in values]
    if study.get("infinite", False):
        factors += [e for e in (math.inf, -math.inf) if e not in factors]
    seen: set[float] = set()
    for e in factors:
        if e in seen:
            raise fail(f"study.degradation_factors: {label_value(e)} appears twice")
        seen.add(e)
    return tuple(factors)


def _factor(value: Any, where: str, fail: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or math.isnan(value):
        raise fail(f"{where}: {value!r} is not a degradation factor; allowed any number but NaN")
    return float(value)


def _pairs(
    study: dict[str, Any], factors: tuple[float, ...] | None, fail: Any
) -> list[tuple[float, float]]:
    """The pairs (E_H, E_L), E_H >= E_L."""
    spec = study.get("pairs", STUDY_KEYS["pairs"])
    neutral = bool(study.get("neutral", False))
    if spec == "none":
        return []
    if spec == "all":
        if factors is None:
            raise fail('study.pairs = "all" needs study.degradation_factors (the clone set)')
        ordered = sorted(factors, reverse=True)
        pairs = [
            (h, low) for i, h in enumerate(ordered) for low in ordered[i + (0 if neutral else 1) :]
        ]
        if not pairs:
            raise fail(
                "study.pairs = 'all' with one degradation factor and study.neutral = false "
                "gives no pairs"
            )
        return pairs
    if not isinstance(spec, list) or not spec:
        raise fail(
            f"study.pairs = {spec!r}: allowed 'all', 'none' or a list of pairs [[E_a, E_b], ...]"
        )
    pairs = []
    for entry in spec:
        if not isinstance(entry, list) or len(entry) != 2:
            raise fail(f"study.pairs: {entry!r} is not a pair; allowed [E_a, E_b]")
        a, b = (_factor(v, "study.pairs", fail) for v in entry)
        pair = (max(a, b), min(a, b))
        if pair in pairs:
            raise fail(f"study.pairs: the pair [{label_value(a)}, {label_value(b)}] appears twice")
        pairs.append(pair)
    return pairs


def _count(study: dict[str, Any], key: str, fail: Any, *, required: bool) -> int:
    value = study.get(key, STUDY_KEYS[key])
    if value is None:
        if required:
            raise fail(f"study.{key}: required (the number of realisations per pair, >= 1)")
        return 1
    if not _is_int(value) or value < 1:
        raise fail(f"study.{key} = {value!r}: allowed an integer >= 1")
    return int(value)


def _base_config(document: dict[str, Any], fail: Any) -> dict[str, Any]:
    base = {k: v for k, v in document.items() if k not in STUDY_TABLES}
    run = base.get("run", {})
    if isinstance(run, dict) and "seed" in run:
        raise fail(
            "run.seed: derived for every realisation from study.seed (docs/sweeps.md, Seeds); "
            "remove it and set study.seed"
        )
    return base


def _clone_tables(tables: Any, fail: Any) -> tuple[dict[str, dict[str, Any]], list[dict[str, Any]]]:
    """The study file's ``[[clones]]`` tables: (values of the study's own clones by name, the
    extra clones). A table named H, L (the clones of a pair) or A (the clone of a homeostasis
    run) gives that clone its own cell parameters (its E comes from the study); any other
    table is an extra clone, with its own E, added to every state point after the study's
    clones. An extra clone must be passive (growth_rate = 0 and death_rate = 0, e.g. a tissue
    that confines the colony; docs/model.md, Cell types), which `_check_competing` checks."""
    if tables is None:
        return {}, []
    if not isinstance(tables, list) or not all(isinstance(t, dict) for t in tables):
        raise fail(f"clones = {tables!r}: allowed [[clones]] tables")
    own: dict[str, dict[str, Any]] = {}
    extra: list[dict[str, Any]] = []
    seen: set[str] = set()
    for k, table in enumerate(tables):
        name = table.get("name")
        if not isinstance(name, str) or not name:
            raise fail(f"clones[{k}].name = {name!r}: required, a non-empty string")
        if name in seen:
            raise fail(f"clones: the name {name!r} appears twice")
        seen.add(name)
        if name in (*PAIR_CLONES, HOMEOSTASIS_CLONE):
            if "degradation_factor" in table:
                raise fail(
                    f"clones.{name}.degradation_factor: the E of the study's clone {name} is set "
                    "by study.pairs and study.degradation_factors; remove it (the table may "
                    "give the clone's other cell parameters)"
                )
            own[name] = {key: value for key, value in table.items() if key != "name"}
        else:
            extra.append(copy.deepcopy(table))
    return own, extra


def _check_competing(config: Config, names: tuple[str, ...], where: str, fail: Any) -> None:
    """The study's own clones (H and L, or A) compete and every extra clone is passive: the
    fitness of a pair is taken over its two clones (docs/sweeps.md, Extra clones)."""
    competing = set(config.competing_clones())
    for name in names:
        if name not in competing:
            raise fail(
                f"clones.{name} ({where}): is passive (growth_rate = 0 and death_rate = 0); "
                "the study's own clones must compete"
            )
    extra = [c["name"] for c in config.clones[len(names) :] if c["name"] in competing]
    if extra:
        params = config.clone_parameters()[config.clone_index(extra[0])]
        raise fail(
            f"clones.{extra[0]} ({where}): an extra clone of a study must be passive "
            f"(growth_rate = 0 and death_rate = 0), it has growth_rate = {params['growth_rate']:g} "
            f"and death_rate = {params['death_rate']:g}; the competing clones are the study's "
            f"({', '.join(names)})"
        )


def _check_clone_path(path: str, where: str, fail: Any) -> None:
    """A clone's value to sweep or set: ``clones.<name>.<key>``, the clone by name, and not
    the name or the E of the study's own clones (set by the study)."""
    parts = path.split(".")
    if len(parts) != 3 or not all(parts):
        raise fail(
            f"{where}{path}: allowed clones.<name>.<key>, a clone by its name, e.g. "
            "clones.H.death_rate"
        )
    _, name, key = parts
    if name.lstrip("-").isdigit():
        raise fail(
            f"{where}{path}: name the clone (clones.H.{key}, clones.L.{key}, clones.A.{key} or an "
            "extra clone's name), not its index"
        )
    if key == "name" or (key == "degradation_factor" and name in (*PAIR_CLONES, HOMEOSTASIS_CLONE)):
        raise fail(
            f"{where}{path}: the {'names' if key == 'name' else 'E'} of the study's clones are "
            "set by the study (study.pairs, study.degradation_factors)"
        )


def _axes(sweep: Any, fail: Any) -> list[tuple[str, list[Any]]]:
    """The sweep axes: [(dotted path, values)], from [sweep] (nested or dotted keys)."""
    if not isinstance(sweep, dict):
        raise fail(f"sweep = {sweep!r}: allowed a table of config paths and lists of values")
    axes = []
    for path, values in _leaves(sweep):
        head = path.split(".")[0]
        if head == "clones":
            _check_clone_path(path, "sweep.", fail)
        if path == "run.seed":
            raise fail("sweep.run.seed: seeds are derived from study.seed, not swept")
        if head in STUDY_TABLES:
            raise fail(f"sweep.{path}: only config values can be swept")
        if not isinstance(values, list) or not values:
            raise fail(
                f"sweep.{path} = {values!r}: allowed a non-empty list of values, e.g. "
                "model.growth_rate = [0.05, 0.1]"
            )
        axes.append((path, values))
    return axes


def _leaves(table: dict[str, Any], prefix: str = "") -> Iterator[tuple[str, Any]]:
    for key, value in table.items():
        if isinstance(value, dict):
            yield from _leaves(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}", value


def _get_path(data: Any, dotted: str) -> Any:
    for key in dotted.split("."):
        data = data[_list_index(data, key, key, dotted)] if isinstance(data, list) else data[key]
    return data


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


__all__ = [
    "Realisation",
    "StatePoint",
    "Study",
    "StudyError",
    "label_value",
    "realisation_seed",
]
