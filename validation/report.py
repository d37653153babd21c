"""The numbers of docs/validation.md, from the tables of `turnover figures`.

    turnover figures validation/data/periodic-1d validation/data/periodic-2d \\
        validation/data/disk --out validation/figures
    python validation/report.py validation/figures > validation/results.md

Each section is one claim of the validation issue; every number is printed with its standard
error (ensemble or block average, as the tables give it).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd

GEOMETRIES = ("periodic-1d", "periodic-2d", "disk")


def load(figures: Path, name: str) -> pd.DataFrame | None:
    path = figures / name
    return pd.read_csv(path) if path.exists() else None


def spearman(x: np.ndarray, y: np.ndarray) -> float:
    rx, ry = pd.Series(x).rank().to_numpy(), pd.Series(y).rank().to_numpy()
    return float(np.corrcoef(rx, ry)[0, 1])


def fmt(value: float, err: float) -> str:
    return f"{value:.4g} ± {err:.2g}" if np.isfinite(err) else f"{value:.4g}"


def homeostasis_rows(h: pd.DataFrame) -> pd.Series:
    """Print the homeostasis table of one domain (one row per E, the columns of
    `turnover.analysis.homeostasis_table`) against the theory rho~_t / (1 + k_d / k_deg(E)) with
    one rho~_t for all E, and return Little's-law z per E."""
    h = h.reset_index(drop=True)
    rho_t = h["rho_t"].mean()
    theory = rho_t * h["alive_fraction_theory"]
    z_alive = (h["alive_fraction"] - h["alive_fraction_theory"]) / h["alive_fraction_err"]
    print(f"one rho~_t for all E (mean interacting density): {rho_t:.4g}\n")
    print(
        "| E | n | rho_h | theory rho~_t/(1+k_d/k_deg) | alive fraction | Little's law | z | "
        "P_h (backbone) | virial pressure |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for i, row in h.iterrows():
        print(
            f"| {row['E']:g} | {int(row['realisations'])} | "
            f"{fmt(row['rho_h'], row['rho_h_err'])} | {theory[i]:.4g} | "
            f"{fmt(row['alive_fraction'], row['alive_fraction_err'])} | "
            f"{row['alive_fraction_theory']:.4f} | {z_alive[i]:+.1f} | "
            f"{fmt(row['P_h'], row['P_h_err'])} | "
            f"{fmt(row['virial_pressure'], row['virial_pressure_err'])} |"
        )
    print()
    return z_alive


def homeostasis(figures: Path) -> None:
    print("## Claims 1 and 2: homeostatic density and pressure\n")
    tables = {g: load(figures, f"homeostasis-{g}.csv") for g in GEOMETRIES}
    for g, h in tables.items():
        if h is None:
            continue
        print(f"### {g}\n")
        z_alive = homeostasis_rows(h)
        e = h["E"].to_numpy()
        print(
            f"Spearman rank correlation with E: rho_h {spearman(e, h['rho_h'].to_numpy()):+.2f}; "
            f"alive fraction {spearman(e, h['alive_fraction'].to_numpy()):+.2f}. "
            f"Little's law: {int((np.abs(z_alive) <= 2).sum())} of {len(h)} E within 2 standard "
            f"errors, max |z| = {np.abs(z_alive).max():.1f}. "
            f"P_h vs virial pressure over E: Spearman "
            f"{spearman(h['P_h'].to_numpy(), h['virial_pressure'].to_numpy()):+.2f}.\n"
        )
        ends = h[h["E"].abs() == 20]["P_h"].mean()
        middle = h[h["E"] == 0]["P_h"].mean()
        print(f"P_h at |E| = 20 (mean of both) {ends:.4g}, at E = 0 {middle:.4g}.\n")
    if tables["periodic-1d"] is not None and tables["periodic-2d"] is not None:
        p1, p2 = tables["periodic-1d"]["P_h"], tables["periodic-2d"]["P_h"]
        print(
            f"mean P_h over E: 1D {p1.mean():.4g}, 2D {p2.mean():.4g} (force; the 1D ring and "
            f"the 2D box have the same backbone force law, so P_h compares directly).\n"
        )


def competition(figures: Path) -> None:
    print("## Claims 3 and 4: competition\n")
    for g in GEOMETRIES:
        pairs = load(figures, f"pairs-{g}.csv")
        if pairs is None:
            continue
        # with a few realisations the per-pair error is itself noisy: also give z with the
        # realisation spread pooled over the neutral pairs (pure drift) of this geometry
        neutral = pairs[pairs["E_H"] == pairs["E_L"]]
        pooled = float(np.sqrt(np.mean((neutral["fitness_err"] ** 2) * neutral["n"])))
        print(f"### {g}\n")
        print(f"realisation spread of the neutral pairs at t_f (pooled sd): {pooled:.3f}\n")
        print(
            "| E_H | E_L | N_H/N^t at t_f | z vs 1/2 | z (pooled neutral spread) | n | "
            "Delta rho_h | Delta P_h |"
        )
        print("| --- | --- | --- | --- | --- | --- | --- | --- |")
        for _, row in pairs.iterrows():
            if row["n"] == 0:
                print(f"| {row['E_H']:g} | {row['E_L']:g} | (no finished run) | | | 0 | | |")
                continue
            z = (row["fitness"] - 0.5) / row["fitness_err"]
            z_pooled = (row["fitness"] - 0.5) / (pooled / np.sqrt(row["n"]))
            print(
                f"| {row['E_H']:g} | {row['E_L']:g} | {fmt(row['fitness'], row['fitness_err'])} |"
                f" {z:+.1f} | {z_pooled:+.1f} | {int(row['n'])} | "
                f"{row.get('d_rho', np.nan):+.4f} | {row.get('d_p', np.nan):+.4f} |"
            )
        non_neutral = pairs[pairs["E_H"] != pairs["E_L"]]
        # the sign test drops ties and pairs without a finished run
        decided = non_neutral[np.isfinite(non_neutral["fitness"]) & (non_neutral["fitness"] != 0.5)]
        n = len(decided)
        wins = int((decided["fitness"] > 0.5).sum())
        significant = int(((decided["fitness"] - 0.5) / decided["fitness_err"] > 2).sum())
        z_pooled = (decided["fitness"] - 0.5) / (pooled / np.sqrt(decided["n"]))
        print(
            f"\nhigher E ahead at t_f in {wins} of {n} non-neutral pairs "
            f"({significant} by more than 2 standard errors; with the pooled neutral spread "
            f"{int((z_pooled > 2).sum())} ahead and {int((z_pooled < -2).sum())} behind by more "
            f"than 2 sigma); sign test, one-sided p = {sign_test(wins, n):.2g} (the pairs "
            "share clones, so they are not independent).\n"
        )
        if n >= 5 and {"d_rho", "d_p"} <= set(decided):
            fitness = decided["fitness"].to_numpy()
            d_e = (decided["E_H"] - decided["E_L"]).to_numpy()
            print(
                f"Spearman rank correlation of N_H/N^t at t_f over the non-neutral pairs with "
                f"E_H - E_L {spearman(d_e, fitness):+.2f}, with Delta rho_h "
                f"{spearman(decided['d_rho'].to_numpy(), fitness):+.2f}, with Delta P_h "
                f"{spearman(decided['d_p'].to_numpy(), fitness):+.2f}; mean N_H/N^t "
                f"{fitness.mean():.3f} ± {fitness.std(ddof=1) / np.sqrt(n):.3f}.\n"
            )


def sign_test(wins: int, n: int) -> float:
    """P(at least `wins` of `n` fair coin flips come up heads)."""
    return sum(math.comb(n, k) for k in range(wins, n + 1)) / 2**n if n else float("nan")


def pid(figures: Path) -> None:
    print("## Claim 6: PID over time\n")
    print(
        "Times with the atom above the 95 % line of its permutation null (5 % expected by "
        "chance), and the atom at the last time against its null band.\n"
    )
    print("| sample set | atom | above null | at the last time | null band (5-95 %) |")
    print("| --- | --- | --- | --- | --- |")
    for path in sorted(figures.glob("pid-*.csv")):
        table = pd.read_csv(path)
        if "unique1_null_hi" not in table:
            print(f"| {path.stem[4:]} | (a table without its null band: rerun turnover figures) |")
            continue
        for atom in ("unique1", "unique2", "redundancy", "synergy"):
            above = int((table[atom] > table[f"{atom}_null_hi"]).sum())
            last = table.iloc[-1]
            print(
                f"| {path.stem[4:]} | {ATOM_NAMES[atom]} | {above} of {len(table)} | "
                f"{last[atom]:.3f} | {last[f'{atom}_null_lo']:.3f}-{last[f'{atom}_null_hi']:.3f} |"
            )
    print()


ATOM_NAMES = {
    "unique1": "unique Delta rho_h",
    "unique2": "unique Delta P_h",
    "redundancy": "redundancy",
    "synergy": "synergy",
}


def disk(figures: Path) -> None:
    print("## Claim 5: the disk\n")
    radial = load(figures, "radial-disk.csv")
    if radial is not None:
        print("| E | Phi innermost annulus | Phi outermost annulus | P_h(r) per annulus |")
        print("| --- | --- | --- | --- |")
        for e, rows in radial.groupby("E"):
            rows = rows.sort_values("annulus")
            inner, outer = rows.iloc[0], rows.iloc[-1]
            profile = ", ".join(f"{v:.3g}" for v in rows["backbone_force"])
            print(
                f"| {e:g} | {fmt(inner['nematic_order'], inner['nematic_order_err'])} | "
                f"{fmt(outer['nematic_order'], outer['nematic_order_err'])} | {profile} |"
            )
        print()
    regions = load(figures, "regions-final-disk.csv")
    if regions is not None:
        print("| pair | wall N_H/N^t at t_f | bulk N_H/N^t at t_f |")
        print("| --- | --- | --- |")
        for point, rows in regions.groupby("point", sort=False):
            by = {r["region"]: r for _, r in rows.iterrows()}
            print(
                f"| {point} | {fmt(by['wall']['mean'], by['wall']['err'])} | "
                f"{fmt(by['bulk']['mean'], by['bulk']['err'])} |"
            )
        print()


def main() -> None:
    figures = Path(sys.argv[1] if len(sys.argv) > 1 else "validation/figures")
    print(f"# Validation results (generated by validation/report.py from {figures})\n")
    homeostasis(figures)
    competition(figures)
    disk(figures)
    pid(figures)


if __name__ == "__main__":
    main()
