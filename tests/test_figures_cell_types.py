"""`turnover figures` on the cell-type studies (issue 16): a soft confinement beside a rigid disk
(boundary-radial.png), fitness against a swept death rate (sweep-fitness.png) and mixing
against a swept self-propulsion (sweep-mixing.png); fitness and mixing over the competing
clones where a passive clone is present. The studies are tiny versions of
examples/soft-confinement.toml, death-rate.toml and motility.toml: t = -5 to 10, two
realisations each."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
import xarray as xr

import turnover
from turnover.analysis import competing_mixing, is_cell_parameter, late_start
from turnover.figures import make_figures
from turnover.sweep import sweep

PNG = b"\x89PNG\r\n\x1a\n"

_HEAD = """\
dt = 0.001
threads = 1

[study]
name = "{name}"
seed = {seed}
pairs = {pairs}
realisations = 2
homeostasis = false
"""
_TAIL = """
[init]
protocol = "random-labels"
{regions}
[run]
equilibration_time = 5.0
final_time = 10.0

[observe]
every = 1.0
snapshot_every = {snapshots}
annulus_count = 3
{annulus}"""
#: A colony of radius 6 in a ring of passive cells 6 < r < 9 (examples/soft-confinement.toml).
SOFT = (
    _HEAD.format(name="soft", seed=11, pairs="[[2, -20], [0, 0]]")
    + """
[[clones]]
name = "P"
degradation_factor = 0.0
growth_rate = 0.0
death_rate = 0.0

[geometry]
kind = "disk"
radius = 9.0
"""
    + _TAIL.format(
        snapshots=5.0,
        annulus="annulus_radius = 6.0\n",
        regions="""
[[init.regions]]
shape = { kind = "disk", radius = 6.0 }
density = 0.3

[[init.regions]]
shape = { kind = "annulus", inner_radius = 6.0, outer_radius = 9.0 }
clone = "P"
density = 0.3
growth_progress = 0.5
""",
    )
)
#: A rigid disk of radius 5 (a colony radius other than the soft one's: r / R_c must agree).
RIGID = (
    _HEAD.format(name="rigid", seed=12, pairs="[[2, -20]]")
    + '\n[geometry]\nkind = "disk"\nradius = 5.0\n'
    + _TAIL.format(snapshots=5.0, annulus="", regions="")
)


def _box_sweep(name: str, seed: int, axis: str, clones: str = "") -> str:
    return (
        _HEAD.format(name=name, seed=seed, pairs="[[0, 0]]")
        + f"\n[sweep]\n{axis}\n\n{clones}\n"
        + '[geometry]\nkind = "periodic-2d"\nsize = [6.0, 6.0]\n'
        + _TAIL.format(snapshots=0.0, annulus="", regions="")
    )


MOTILITY = _box_sweep(
    "motility",
    13,
    "clones.H.self_propulsion = [0.0, 1.0]",
    '[[clones]]\nname = "H"\nrotational_diffusion = 0.1\n',
)
DEATH = _box_sweep("death-rate", 14, "clones.H.death_rate = [0.01, 0.05]")


@pytest.fixture(scope="module")
def studies(tmp_path_factory):
    root = tmp_path_factory.mktemp("cell-types")
    out = {}
    for name, text in (("soft", SOFT), ("rigid", RIGID), ("motility", MOTILITY), ("death", DEATH)):
        toml = root / f"{name}.toml"
        toml.write_text(text)
        result = sweep(toml, root / name, scheduler="synchronous", progress=False)
        assert not result.failed, result
        out[name] = root / name
    return out


@pytest.fixture(scope="module")
def figures(studies, tmp_path_factory):
    out = tmp_path_factory.mktemp("figures") / "f"
    order = ("rigid", "soft", "motility", "death")
    report = make_figures([studies[k] for k in order], out, pid_permutations=5, movie_frames=3)
    return out, report


def _load(study, kind="competition"):
    return turnover.load_study(study, kind).load()


def _window_means(values: xr.DataArray) -> xr.DataArray:
    """Per run, the mean over the late half t >= t_f / 2 (plain numpy-style, by hand)."""
    t_final = float(values["time"].max())
    return values.where(values["time"] >= t_final / 2).mean("time")


def test_the_cell_type_figures_are_written_and_recorded(figures):
    out, report = figures
    for name in ("boundary-radial", "sweep-fitness", "sweep-mixing"):
        assert (out / f"{name}.png").read_bytes()[:8] == PNG, name
        assert (out / f"{name}.pdf").read_bytes()[:4] == b"%PDF", name
    record = json.loads((out / "figures.json").read_text())
    assert set(record["studies"]) == {"disk", "disk-soft"}
    assert set(record["sweeps"]) == {"motility", "death-rate"}
    skipped = {item for item, _ in report.skipped}
    assert not skipped & {"boundary-radial.png", "sweep-fitness.png", "sweep-mixing.png"}
    # the soft study is drawn beside the rigid one, not dropped as a second disk study
    assert not any("second" in n for n in report.notes)
    assert any("sweeps clones.H.self_propulsion" in n for n in report.notes)
    assert (out / "pairs-disk-soft.csv").exists()
    assert (out / "movie-disk.gif").exists()


def test_the_mixing_table_is_the_late_half_mean_over_realisations(studies, figures):
    out, _ = figures
    ds = _load(studies["motility"])
    table = pd.read_csv(out / "sweep-mixing-motility.csv", index_col="point")
    assert list(table["clones.H.self_propulsion"]) == [0.0, 1.0]
    for name in ("contact_mixing", "interface_per_cell"):
        per_run = _window_means(ds[name])  # (point, realisation)
        expected = per_run.mean("realisation").values
        err = per_run.std("realisation", ddof=1).values / np.sqrt(2)
        np.testing.assert_allclose(table[name].values, expected, rtol=1e-12)
        np.testing.assert_allclose(table[f"{name}_err"].values, err, rtol=1e-10)
    assert list(table["n"]) == [2, 2]


def test_the_sweep_fitness_table_is_over_the_competing_clones(studies, figures):
    out, _ = figures
    ds = _load(studies["death"])
    table = pd.read_csv(out / "sweep-fitness-death-rate.csv", index_col="point")
    assert list(table["clones.H.death_rate"]) == [0.01, 0.05]
    counts = ds["count_total"]
    share = counts.sel(clone="H") / counts.sum("clone")
    per_run = _window_means(share)
    np.testing.assert_allclose(table["fitness"], per_run.mean("realisation"), rtol=1e-12)
    assert late_start(ds) == 5.0


def test_the_boundary_table_compares_annulus_by_annulus_over_r_over_r_c(studies, figures):
    out, _ = figures
    table = pd.read_csv(out / "boundary-radial.csv")
    # only the pair both studies ran; three annuli per boundary
    assert set(zip(table["E_H"], table["E_L"], strict=True)) == {(2.0, -20.0)}
    assert sorted(table["boundary"].unique()) == ["passive tissue", "rigid wall"]
    n_a = 3
    for boundary, r_c in (("rigid wall", 5.0), ("passive tissue", 6.0)):
        rows = table[table["boundary"] == boundary].sort_values("annulus")
        # the equal-area midpoints sqrt((2k + 1) / (2 n_a)) R_c, the same for any R_c
        expected = np.sqrt((2 * np.arange(n_a) + 1) / (2 * n_a))
        np.testing.assert_allclose(rows["relative_radius"], expected, rtol=1e-12)
        np.testing.assert_allclose(rows["colony_radius"], r_c)
    # the soft boundary's local fitness: H's share of H + L in the annulus (P left out)
    soft = _load(studies["soft"]).sel(point="H=2,L=-20")
    total = soft["annulus_total"]
    share = total.sel(clone="H") / total.sel(clone=["H", "L"]).sum("clone")
    expected = _window_means(share).mean("realisation")
    rows = table[table["boundary"] == "passive tissue"].sort_values("annulus")
    np.testing.assert_allclose(rows["fitness"], expected.values, rtol=1e-12)


def test_fitness_over_time_with_a_passive_clone_leaves_it_out(studies, figures):
    out, _ = figures
    soft = _load(studies["soft"])
    pairs = pd.read_csv(out / "pairs-disk-soft.csv", index_col="point")
    counts = soft["count_total"].isel(time=-1)
    share = counts.sel(clone="H") / counts.sel(clone=["H", "L"]).sum("clone")
    np.testing.assert_allclose(pairs["fitness"], share.mean("realisation"), rtol=1e-12)
    with_passive = counts.sel(clone="H") / counts.sum("clone")
    assert not np.allclose(pairs["fitness"], with_passive.mean("realisation"))


def test_competing_mixing_follows_the_stored_definition():
    """By hand: contacts H-H 4, H-L 3, L-L 2 and 5, 1, 0 with a passive P; alive 10, 6, 4.
    Over H and L: unlike 3 of 9 contacts, random 1 - (10/16)^2 - (6/16)^2 = 120/256."""
    clones = ["H", "L", "P"]
    contacts = np.array([[4, 3, 5], [3, 2, 1], [5, 1, 0]])[None]
    ds = xr.Dataset(
        {
            "contacts": (("time", "clone", "clone_other"), contacts),
            "count_alive": (("time", "clone"), np.array([[10, 6, 4]])),
            "interface_per_cell": (("time",), [np.nan]),
            "contact_mixing": (("time",), [np.nan]),
        },
        coords={"time": [1.0], "clone": clones, "clone_other": clones},
    )
    mixing = competing_mixing(ds, ["H", "L"])
    assert float(mixing["interface_per_cell"][0]) == pytest.approx(3 / 16, rel=1e-12)
    assert float(mixing["contact_mixing"][0]) == pytest.approx((3 / 9) / (120 / 256), rel=1e-12)


def test_competing_mixing_over_every_clone_is_the_stored_one(studies):
    ds = _load(studies["motility"])
    mixing = competing_mixing(ds, ["H", "L"])
    for name in ("interface_per_cell", "contact_mixing"):
        np.testing.assert_allclose(mixing[name], ds[name], rtol=1e-12)
    # observables.nc holds them over the competing clones; a passive clone's contacts would
    # count as interfaces
    soft = _load(studies["soft"])
    for name in ("interface_per_cell", "contact_mixing"):
        np.testing.assert_allclose(competing_mixing(soft, ["H", "L"])[name], soft[name], rtol=1e-12)
    every = competing_mixing(soft, ["H", "L", "P"])["interface_per_cell"]
    assert not np.allclose(every, soft["interface_per_cell"], equal_nan=True)


def test_a_sweep_alone_skips_what_it_cannot_draw_and_a_selection_makes_it_a_plain_study(
    studies, tmp_path
):
    report = make_figures([studies["motility"]], tmp_path / "a", movie_frames=3)
    reasons = dict(report.skipped)
    assert "needs a disk study and a soft-confinement study" in reasons["boundary-radial.png"]
    assert reasons["fig2-snapshot-fitness.png"] == "no competition runs"
    assert (tmp_path / "a" / "sweep-mixing.png").exists()
    chosen = make_figures(
        [studies["death"]],
        tmp_path / "b",
        select={"clones.H.death_rate": "0.05"},
        movie_frames=3,
    )
    pairs = pd.read_csv(tmp_path / "b" / "pairs-periodic-2d.csv")
    assert list(pairs["point"]) == ["H=0,L=0,clones.H.death_rate=0.05"]
    assert "cell parameter" in dict(chosen.skipped)["sweep-fitness.png"]


def test_which_sweep_axes_are_cell_parameters():
    assert is_cell_parameter("clones.H.death_rate")
    assert is_cell_parameter("clones.L.self_propulsion")
    assert is_cell_parameter("model.rotational_diffusion")
    assert not is_cell_parameter("model.growth_rate")  # every clone's growth: select a value
    assert not is_cell_parameter("dt")
    assert not is_cell_parameter("geometry.size")


def test_turnover_plot_of_a_soft_run_draws_the_competing_clones(studies, monkeypatch, tmp_path):
    from turnover import plot

    seen = {}

    def fractions(times, counts, names, path, **kw):
        seen.update(counts=np.asarray(counts), names=list(names), **kw)
        return path

    monkeypatch.setattr(plot, "clone_fractions", fractions)
    run = studies["soft"] / "runs" / "H=2,L=-20" / "r0000"
    written = plot.run_figures(run, tmp_path)
    assert seen["names"] == ["H", "L"]
    assert seen["death_rate"] == pytest.approx(0.01)  # H and L share [model]'s
    assert seen["counts"].shape[1] == 2
    assert (tmp_path / "last-frame.png") in written
