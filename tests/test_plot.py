"""turnover.plot: snapshots in every geometry and the clone-fraction plot."""

from __future__ import annotations

import math

import numpy as np
import pytest
from matplotlib.image import imread

from conftest import two_clones
from turnover import Config, Simulation, State
from turnover.plot import _periodic_images, clone_color, clone_fractions, save_figure, snapshot

GEOMETRIES = {
    "periodic-2d": {"kind": "periodic-2d", "size": [10.0, 10.0]},
    "disk": {"kind": "disk", "radius": 6.0},
    "periodic-1d": {"kind": "periodic-1d", "length": 250.0},
}


def some_cells(geometry: str) -> State:
    rng = np.random.default_rng(1)
    n = 60
    if geometry == "periodic-1d":
        center = np.stack([rng.uniform(0, 250, n), np.zeros(n)], axis=1)
        angle = rng.choice([0.0, math.pi], n)
    elif geometry == "disk":
        r, t = 5.0 * np.sqrt(rng.uniform(0, 1, n)), rng.uniform(0, 2 * math.pi, n)
        center = np.stack([r * np.cos(t), r * np.sin(t)], axis=1)
        angle = rng.uniform(-math.pi, math.pi, n)
    else:
        center = rng.uniform(0, 10, (n, 2))
        angle = rng.uniform(-math.pi, math.pi, n)
    alive = rng.uniform(0, 1, n) < 0.8
    return State(
        time=12.5,
        clone=rng.integers(0, 2, n),
        center=center,
        angle=angle,
        separation=rng.uniform(0, 1, n),
        growth_progress=rng.uniform(0, 1, n),
        alive=alive,
        death_time=np.where(alive, np.nan, 10.0),
    )


def pixels_near(image: np.ndarray, color: tuple[float, float, float]) -> int:
    return int((np.abs(image[..., :3] - np.array(color)).max(axis=-1) < 0.02).sum())


@pytest.mark.parametrize("geometry", list(GEOMETRIES))
def test_snapshot_draws_each_geometry(tmp_path, geometry):
    cfg = Config(geometry=GEOMETRIES[geometry], clones=two_clones())
    path = snapshot(some_cells(geometry), cfg, tmp_path / "s.png")
    assert path == tmp_path / "s.png"
    image = imread(path)
    assert image.shape[0] > 100
    assert image.shape[1] > 100
    assert pixels_near(image, clone_color(0)) > 50  # alive cells of clone 0 ...
    assert pixels_near(image, clone_color(1)) > 50  # ... and of clone 1


def test_snapshot_of_no_cells(tmp_path):
    cfg = Config(geometry=GEOMETRIES["disk"], clones=two_clones())
    empty = State(clone=[], center=np.zeros((0, 2)), angle=[], separation=[], growth_progress=[])
    assert imread(snapshot(empty, cfg, tmp_path / "e.png")).shape[0] > 100


def test_snapshot_refuses_clone_indices_outside_the_config(tmp_path):
    cfg = Config(geometry=GEOMETRIES["disk"], clones=two_clones())
    st = State(clone=[3], center=[[0.0, 0.0]], angle=[0.0], separation=[0.0], growth_progress=[0.0])
    with pytest.raises(ValueError, match="clone"):
        snapshot(st, cfg, tmp_path / "x.png")


def test_periodic_images_duplicate_disks_cut_by_an_edge():
    xy = np.array([[5.0, 5.0], [0.2, 5.0], [0.2, 9.9]])
    points, index = _periodic_images(xy, np.array([10.0, 10.0]), 0.5)
    images = {tuple(np.round(p, 9)) for p in points[index == 1]}
    assert images == {(0.2, 5.0), (10.2, 5.0)}
    corner = {tuple(np.round(p, 9)) for p in points[index == 2]}
    assert corner == {(0.2, 9.9), (10.2, 9.9), (0.2, -0.1), (10.2, -0.1)}
    assert (index == 0).sum() == 1


def test_clone_fractions(tmp_path):
    times = np.arange(-20.0, 40.1, 5.0)
    counts = np.stack([np.linspace(10, 60, times.size), np.full(times.size, 40.0)], axis=1)
    path = clone_fractions(times, counts, ["H", "L"], tmp_path / "f.png", death_rate=0.01)
    image = imread(path)
    assert pixels_near(image, clone_color(0)) > 50
    assert pixels_near(image, clone_color(1)) > 50
    with pytest.raises(ValueError, match="counts has shape"):
        clone_fractions(times, counts[:, :1], ["H", "L"], tmp_path / "g.png")
    # all cells gone at one time: that point is left out, no error
    counts[3] = 0
    clone_fractions(times, counts, ["H", "L"], tmp_path / "h.png")


def test_snapshot_by_orientation_with_a_wall_zoom(tmp_path):
    cfg = Config(
        geometry={"kind": "disk", "radius": 6.0},
        clones=[{"name": "H", "degradation_factor": 20.0}],
        run={"equilibration_time": 5.0},
    )
    sim = Simulation(cfg, seed=2)
    sim.run(until=0.0)
    path = snapshot(sim.state(), cfg, tmp_path / "o.png", color_by="orientation", zoom_wall=True)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError, match="color_by"):
        snapshot(sim.state(), cfg, tmp_path / "x.png", color_by="clones")


def test_save_figure_writes_png_and_pdf(tmp_path):
    from matplotlib.figure import Figure

    fig = Figure()
    fig.add_subplot().plot([0, 1], [1, 0])
    path = save_figure(fig, tmp_path / "f.png", pdf=True)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (tmp_path / "f.pdf").read_bytes()[:4] == b"%PDF"


def test_clone_counts(tmp_path):
    from turnover.plot import clone_counts

    times = np.linspace(-10, 20, 31)
    alive = np.stack([np.full(31, 40.0), np.linspace(10, 30, 31)], axis=1)
    dead = alive * 0.1
    path = clone_counts(times, alive, dead, ["H", "L"], tmp_path / "counts.png")
    image = imread(path)
    assert pixels_near(image, clone_color(0)) > 50
    assert pixels_near(image, clone_color(1)) > 50


def test_run_figures_draw_one_run_directory(tmp_path):
    """`turnover plot`: fitness, counts and the last frame of a run, from its files; without
    a trajectory the last frame is the last checkpoint's."""
    import turnover
    from conftest import TINY_TOML
    from turnover.plot import run_figures

    config = tmp_path / "tiny.toml"
    config.write_text(TINY_TOML)
    run = turnover.run(config, tmp_path / "run", final_time=-6.0, progress=False)
    written = run_figures(run)
    assert [p.name for p in written] == ["fitness.png", "counts.png", "last-frame.png"]
    assert all(p.parent == run / "plots" for p in written)
    for p in written:
        assert imread(p).shape[0] > 300
    bare = Config.from_toml(config).with_values({"observe.snapshot_every": 0.0})
    other = turnover.run(bare, tmp_path / "bare", final_time=-8.0, progress=False)
    written = run_figures(other, tmp_path / "figs")
    assert [p.name for p in written] == ["fitness.png", "counts.png", "last-frame.png"]
    assert all(p.parent == tmp_path / "figs" for p in written)
    with pytest.raises(turnover.RunDirectoryError, match="not a turnover run directory"):
        run_figures(tmp_path / "figs")
