"""Measured results of the cell-type extensions (docs/validation.md, "Beyond the paper").

Two checks, each at a scale this machine runs in well under an hour:

* motility: contact_mixing of a neutral pair (E = 0 vs 0) in a 20 x 20 box for
  self_propulsion f_a = 0, 0.5, 1, 3 (the homeostatic backbone force is about 3.6) at
  rotational_diffusion D_r = 0.1, three seeds each;
* soft against rigid confinement: E = 2 vs -20 in a colony of radius 15, bounded by a rigid
  wall (disk R = 15) or by a ring of passive cells 15 < r < 20 inside a rigid disk R = 20;
  the colony's outermost equal-area annulus (annulus_radius = 15) gives the wall fitness
  (N_H / N^t there) and the nematic order (negative = tangential); three seeds each.

Run directories go to validation/data/cell-types/ (resumable: a finished run is skipped);
the summary is printed and written to validation/results-cell-types.md.

    .venv/bin/python validation/cell_types.py
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import xarray as xr

import turnover
from turnover import Config

ROOT = Path(__file__).resolve().parent
DATA = ROOT / "data" / "cell-types"
RESULTS = ROOT / "results-cell-types.md"

BOX = {"kind": "periodic-2d", "size": [20.0, 20.0]}
MOTILITY = [0.0, 0.5, 1.0, 3.0]
SEEDS = [1, 2, 3]
CONFINEMENT_SEEDS = [3, 4, 5]
MIXING_WINDOW = (300.0, 600.0)
COLONY = 15.0
WALL_WINDOW = (500.0, 1000.0)


def motility_config(f_a: float, seed: int) -> Config:
    return Config(
        geometry=BOX,
        clones=[
            {"name": "H", "degradation_factor": 0.0},
            {"name": "L", "degradation_factor": 0.0},
        ],
        model={"self_propulsion": f_a, "rotational_diffusion": 0.1},
        run={"seed": seed, "equilibration_time": 200.0, "final_time": MIXING_WINDOW[1]},
        observe={"every": 5.0, "checkpoint_every": 100.0},
    )


def confinement_config(soft: bool, seed: int) -> Config:
    clones = [
        {"name": "H", "degradation_factor": 2.0},
        {"name": "L", "degradation_factor": -20.0},
    ]
    init: dict = {}
    observe = {"every": 5.0, "checkpoint_every": 100.0, "annulus_radius": COLONY}
    if soft:
        clones.append(
            {"name": "P", "degradation_factor": 0.0, "growth_rate": 0.0, "death_rate": 0.0}
        )
        init["regions"] = [
            {"shape": {"kind": "disk", "radius": COLONY}, "density": 0.1},
            {
                "shape": {"kind": "annulus", "inner_radius": COLONY, "outer_radius": COLONY + 5},
                "clone": "P",
                "density": 0.3,
                "growth_progress": 0.5,
            },
        ]
    radius = COLONY + 5 if soft else COLONY
    return Config(
        geometry={"kind": "disk", "radius": radius},
        clones=clones,
        init=init,
        run={"seed": seed, "equilibration_time": 300.0, "final_time": WALL_WINDOW[1]},
        observe=observe,
    )


def run(name: str, cfg: Config) -> xr.Dataset:
    out = DATA / name
    status = out / "status.json"
    if not (status.exists() and '"finished"' in status.read_text()):
        turnover.run(cfg, out, resume=True, progress=sys.stderr.isatty())
    return xr.open_dataset(out / "observables.nc")


def window_mean(series: xr.DataArray, window: tuple[float, float]) -> float:
    return float(series.sel(time=slice(*window)).mean())


def mean_and_error(values: list[float]) -> str:
    """Mean +- standard error over realisations."""
    v = np.asarray(values)
    return f"{v.mean():.3f} +- {v.std(ddof=1) / np.sqrt(v.size):.3f}"


def main() -> None:
    lines = ["# Cell types: measured results", "", "Written by `validation/cell_types.py`.", ""]
    lines += [
        "## Motility and mixing (neutral pair E = 0 vs 0, 20 x 20 box, D_r = 0.1)",
        "",
        f"contact_mixing averaged over t = {MIXING_WINDOW[0]:g}..{MIXING_WINDOW[1]:g}, per seed "
        "and the mean (1 = randomly mixed, 0 = segregated).",
        "",
        "| f_a | " + " | ".join(f"seed {s}" for s in SEEDS) + " | mean +- s.e. |",
        "| --- | " + " | ".join("---" for _ in SEEDS) + " | --- |",
    ]
    for f_a in MOTILITY:
        values = []
        for seed in SEEDS:
            ds = run(f"motility-fa{f_a:g}-s{seed}", motility_config(f_a, seed))
            values.append(window_mean(ds["contact_mixing"], MIXING_WINDOW))
        cells = " | ".join(f"{v:.3f}" for v in values)
        lines.append(f"| {f_a:g} | {cells} | {mean_and_error(values)} |")
    lines += [
        "",
        f"## Soft against rigid confinement (E = 2 vs -20, colony radius {COLONY:g})",
        "",
        f"Outermost annulus of the colony, averaged over t = {WALL_WINDOW[0]:g}.."
        f"{WALL_WINDOW[1]:g}: the fitness N_H / (N_H + N_L) and the nematic order "
        "(area-weighted mean of 2 (r.e)^2 - 1; negative = tangential), mean +- standard "
        f"error over seeds {', '.join(map(str, CONFINEMENT_SEEDS))}.",
        "",
        "| boundary | wall fitness of E = 2 | bulk fitness of E = 2 | wall nematic order |",
        "| --- | --- | --- | --- |",
    ]
    for soft in (False, True):
        wall_fit, bulk_fit, order = [], [], []
        for seed in CONFINEMENT_SEEDS:
            name = f"{'soft' if soft else 'rigid'}-s{seed}"
            ds = run(name, confinement_config(soft, seed))
            alive = ds["annulus_alive"]  # (time, annulus, clone)
            for out, a in ((wall_fit, alive.isel(annulus=-1)), (bulk_fit, alive.isel(annulus=0))):
                share = a.sel(clone="H") / (a.sel(clone="H") + a.sel(clone="L"))
                out.append(window_mean(share, WALL_WINDOW))
            order.append(window_mean(ds["annulus_nematic_order"].isel(annulus=-1), WALL_WINDOW))
        label = "passive ring (soft)" if soft else "rigid wall"
        columns = " | ".join(mean_and_error(v) for v in (wall_fit, bulk_fit, order))
        lines.append(f"| {label} | {columns} |")
    text = "\n".join(lines) + "\n"
    RESULTS.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
