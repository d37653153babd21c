"""Time step study, competition: a pair's fitness N_H/N^t at t_f for each dt against the first.

Reads a study directory with a ``dt`` sweep axis (validation/studies/timestep-competition.toml)
and prints, per pair and dt, the ensemble mean of N_H/N^t at the final time with its standard
error (realisations are independent), the difference to the smallest dt with the combined
error and its z. Unfinished runs are left out (the table says how many runs each mean has).
Usage:

    .venv/bin/turnover sweep validation/studies/timestep-competition.toml \\
        --out validation/data/timestep-competition
    .venv/bin/python benchmarks/timestep_competition.py validation/data/timestep-competition

Results are recorded in docs/performance.md together with the command that made them.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from turnover.analysis import fitness_series
from turnover.io.study_dir import load_study


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("study", help="study directory with a dt sweep axis")
    args = p.parse_args()
    ds = load_study(args.study, "competition", incomplete=True)
    if "dt" not in ds.coords:
        raise SystemExit(f"{args.study}: the study has no dt sweep axis")
    final = ds.isel(time=-1)
    t_f = float(final["time"])
    series = fitness_series(final)
    print(f"N_H/N^t at t_f = {t_f:g}, mean ± standard error over realisations\n")
    print("| pair | dt | n | N_H/N^t | difference to the smallest dt | z |")
    print("| --- | --- | --- | --- | --- | --- |")
    e_high, e_low = ds["E_H"].values, ds["E_L"].values
    pairs = sorted({(float(h), float(low)) for h, low in zip(e_high, e_low, strict=True)})
    for e_h, e_l in pairs:
        points = np.flatnonzero((e_high == e_h) & (e_low == e_l))
        points = points[np.argsort(ds["dt"].values[points])]
        base = None
        for i in points:
            mean, err = float(series["mean"][i]), float(series["err"][i])
            n = int(series["n"][i])
            dt = float(ds["dt"].values[i])
            if n == 0:
                print(f"| {e_h:g} vs {e_l:g} | {dt:g} | 0 | (no finished run) | | |")
                continue
            if base is None:
                base = (mean, err)
                print(f"| {e_h:g} vs {e_l:g} | {dt:g} | {n} | {mean:.3f} ± {err:.3f} | | |")
                continue
            diff, comb = mean - base[0], math.hypot(err, base[1])
            print(
                f"| {e_h:g} vs {e_l:g} | {dt:g} | {n} | {mean:.3f} ± {err:.3f} | "
                f"{diff:+.3f} ± {comb:.3f} | {diff / comb:+.1f} |"
            )


if __name__ == "__main__":
    main()
