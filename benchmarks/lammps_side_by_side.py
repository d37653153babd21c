"""turnover and LAMMPS side by side on the identical fixed-N system, on this machine, in one run.

The system is the project's LAMMPS reference benchmark in ../shared/bench/lammps/ (its README.md
and RESULTS.md), a folder beside the repository that is not distributed with it (--lammps-dir
names another copy); it holds the LAMMPS input, tables, run.sh and start files this script
needs. 2D periodic box, cells frozen at full growth (g = 1), Hertz contacts K = 100 between
nodes of different cells, a Hertz-like backbone K_int = 100 inside each cell, overdamped motion
with mobility 1 per node, explicit Euler, dt = 1e-3. Both programs start from the same LAMMPS
data files (equil_hz100_3600.data, equil_hz100_14400.data; atom_style bond, each bond is one
cell). LAMMPS is the PyPI wheel lammps==2025.7.22.4.0 with mpich==5.0.2, installed into the same
cache venv as that folder's run.sh if it is missing, run on its in.bench with the same variables
and table files (1 MPI rank, 1 OpenMP thread).

Prints, per size: node-steps/s and wall time of each program (turnover on each thread count),
whether the thread counts gave bit-identical states, the ratio turnover / LAMMPS, and then the
trajectory check: max and rms deviation of the node positions after a few hundred steps, against
a tolerance derived from the scheme and table errors, and PASS or FAIL.

    .venv/bin/python benchmarks/lammps_side_by_side.py [--nodes 3600 14400] [--steps 20000]
        [--threads 1 2] [--reps 3] [--check-steps 300] [--no-timing] [--no-check]
        [--autogroup-nice N]

On Linux with autogroup scheduling (/proc/sys/kernel/sched_autogroup_enabled = 1) every session
gets an equal share of the CPUs whatever the nice value of its processes, so a background job
in another session, even under nice 19, holds a two-thread run to about one core.
``--autogroup-nice -10`` (root) runs this benchmark in a new session whose autogroup has that
nice value, which gives it the machine as a normal-priority process would have it without
autogroups; the line "scheduling:" of the output says what was in effect.

Results are recorded in docs/performance.md together with the command that made them.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # idle BLAS threads would steal a core

import numpy as np
from _machine import cpu_name
from scipy.spatial import cKDTree

import turnover

ROOT = Path(__file__).resolve().parent.parent
LAMMPS_DIR = ROOT.parent / "shared" / "bench" / "lammps"
DATA = {3600: "equil_hz100_3600.data", 14400: "equil_hz100_14400.data"}
# The same venv and pins as ../shared/bench/lammps/run.sh (numpy and scipy serve its checks).
VENV = (
    Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
    / "turnover-bench"
    / "lammps-pypi-venv"
)
PINS = ["lammps==2025.7.22.4.0", "mpich==5.0.2", "numpy==2.4.6", "scipy==1.17.1"]
# in.bench variables of the hertz100 model (its defaults, spelled out): the benchmark tables,
# the ghost cutoff, warm-up 200 steps, skin 0.3 with "check yes", and "redlocal yes", which
# LAMMPS >= 2023 needs for its monitors (run.sh passes it to this build too).
LAMMPS_VARS = {
    "model": "hertz100",
    "table": "hertz_k100_rsq.table",
    "tablen": "20000",
    "btable": "backbone_k100.table",
    "btablen": "16001",
    "dt": "0.001",
    "commcut": "1.8",
    "skin": "0.3",
    "warm": "200",
    "redlocal": "yes",
}
DT = 1e-3
WARM = 200

# ---------------------------------------------------------------------------------------------
# The mapping of every LAMMPS parameter of in.bench (model hertz100) onto turnover's model:
#
#   LAMMPS                                         turnover
#   dimension 2, boundary p p p, box 0..L x 0..L   geometry periodic-2d, size [L, L]
#   pair table HERTZ: F = 100 (1 - r)^1.5, r < 1   model.hertz_stiffness K = 100 with
#                                                  model.node_radius R = 0.5 (contact at r < 2R);
#                                                  pair weight W_ij = w(1)^2 S_i S_j = 1 (g = 1,
#                                                  all cells alive), for any node_weight_at_birth
#   special_bonds lj 0 0 0 (no pair force inside   the two nodes of one cell never touch by
#     a cell)                                      contact in turnover (only the backbone)
#   bond table BACKBONE: r0 = 1,                   f_s = K_int sgn(D) |D|^1.5 with D = 2R g - b
#     F = 100 |1 - b|^1.5 sign(1 - b) (pushes      = 1 - b at g = 1: K_int =
#     apart when compressed, pulls when            internal_hardness_factor (1) x K = 100;
#     stretched)                                   model.backbone_extension = true (the pull)
#   mass dt/2, fix nve + temp/rescale to 0:        per node x' = F with friction 1: in turnover's
#     exactly x += dt F per node (mobility 1)      coordinates (c, phi, b) of two independent
#                                                  nodes: mobility_scale 1, mobility_parallel =
#                                                  mobility_perpendicular = 1/2,
#                                                  mobility_separation = 2, and the node-only
#                                                  rotational mobility 2/b^2
#                                                  (model.disk_rotational_drag = false)
#   timestep 0.001                                 dt = 1e-3, explicit Euler of (c, phi, b)
#   neighbor 0.3 bin, neigh_modify check yes       neighbors.skin = 0.3 (never changes results)
#   frozen cells (no growth, division, death)      model.lifecycle = false, growth_progress = 1
#   fix enforce2d                                  2D by construction
#
# Every force law is expressible exactly; the only differences are LAMMPS' linear table
# interpolation and the integration variables (node positions vs (c, phi, b)), both bounded in
# the trajectory check below. The speed comparison uses the same settings.
# ---------------------------------------------------------------------------------------------


@dataclass
class System:
    """A LAMMPS data file as cells: node P = first atom of the bond, N = the second."""

    path: Path
    size: tuple[float, float]
    atoms_p: np.ndarray  # atom id of node P of each cell
    atoms_n: np.ndarray
    positions: dict[int, tuple[float, float]]

    @property
    def nodes(self) -> int:
        return 2 * len(self.atoms_p)


def read_data(path: Path) -> System:
    lines = path.read_text().splitlines()
    size = [0.0, 0.0]
    positions: dict[int, tuple[float, float]] = {}
    bonds: list[tuple[int, int]] = []
    section = ""
    for line in lines:
        s = line.strip()
        w = s.split()
        if s.endswith("xlo xhi"):
            size[0] = float(w[1]) - float(w[0])
        elif s.endswith("ylo yhi"):
            size[1] = float(w[1]) - float(w[0])
        elif w and w[0] in ("Atoms", "Velocities", "Bonds", "Masses"):
            section = w[0]
        elif w and section == "Atoms":  # id mol type x y z ix iy iz
            positions[int(w[0])] = (float(w[3]), float(w[4]))
        elif w and section == "Bonds":  # id type atom1 atom2
            bonds.append((int(w[2]), int(w[3])))
    b = np.array(bonds, dtype=np.int64)
    return System(path, (size[0], size[1]), b[:, 0], b[:, 1], positions)


def min_image(d: np.ndarray, size: np.ndarray) -> np.ndarray:
    return d - size * np.round(d / size)


def initial_state(system: System) -> turnover.State:
    """One cell per bond: c = midpoint, b = |x_P - x_N|, phi = angle of x_P - x_N (min image)."""
    size = np.array(system.size)
    xp = np.array([system.positions[a] for a in system.atoms_p])
    xn = np.array([system.positions[a] for a in system.atoms_n])
    d = min_image(xp - xn, size)
    angle = np.arctan2(d[:, 1], d[:, 0])
    angle[angle <= -np.pi] = np.pi  # turnover's range is (-pi, pi]
    n = len(d)
    return turnover.State(
        time=0.0,
        clone=np.zeros(n, dtype=np.int64),
        center=np.mod(xn + 0.5 * d, size),
        angle=angle,
        separation=np.hypot(d[:, 0], d[:, 1]),
        growth_progress=np.ones(n),
    )


def config(system: System, threads: int, disk_rotational_drag: bool = False) -> turnover.Config:
    return turnover.Config(
        geometry={"kind": "periodic-2d", "size": list(system.size)},
        clones=[{"name": "A", "degradation_factor": 0.0}],
        dt=DT,
        threads=threads,
        model={
            "node_radius": 0.5,
            "hertz_stiffness": 100.0,
            "internal_hardness_factor": 1.0,
            "backbone_extension": True,
            "mobility_scale": 1.0,
            "mobility_parallel": 0.5,
            "mobility_perpendicular": 0.5,
            "mobility_separation": 2.0,
            "disk_rotational_drag": disk_rotational_drag,
            "lifecycle": False,
        },
        neighbors={"skin": 0.3},
    )


# --------------------------------------------------------------------------------- LAMMPS ---


def lammps_binary() -> Path:
    """The PyPI build's lmp in the cache venv of run.sh; installed there if missing."""
    found = sorted(VENV.glob("lib/python3*/site-packages/lammps/lmp"))
    if found:
        return found[0]
    print(f"installing LAMMPS into {VENV} ({' '.join(PINS)}) ...", flush=True)
    python = shutil.which("python3") or sys.executable
    subprocess.run([python, "-m", "venv", str(VENV)], check=True)
    subprocess.run([str(VENV / "bin" / "pip"), "install", "-q", *PINS], check=True)
    found = sorted(VENV.glob("lib/python3*/site-packages/lammps/lmp"))
    if not found:
        sys.exit(f"no lmp executable in {VENV} after installing {PINS}")
    return found[0]


def run_lammps(
    lmp: Path, system: System, steps: int, workdir: Path, **extra: str
) -> dict[str, float]:
    """Run in.bench from the LAMMPS folder; returns the timed loop of the last `run`."""
    log = workdir / f"lammps_{system.nodes}_{os.getpid()}.log"
    variables = {**LAMMPS_VARS, "data": system.path.name, "steps": str(steps), **extra}
    cmd = [str(lmp), "-nocite", "-in", "in.bench", "-log", str(log), "-screen", "none"]
    for k, v in variables.items():
        cmd += ["-var", k, v]
    env = {**os.environ, "LD_LIBRARY_PATH": str(VENV / "lib"), "OMP_NUM_THREADS": "1"}
    start = time.perf_counter()
    subprocess.run(cmd, cwd=system.path.parent, env=env, check=True)
    process_wall = time.perf_counter() - start
    text = log.read_text()
    loops = re.findall(r"Loop time of ([0-9.eE+-]+) on 1 procs for (\d+) steps", text)
    builds = re.findall(r"Neighbor list builds = (\d+)", text)
    wall, n = float(loops[-1][0]), int(loops[-1][1])
    assert n == steps, f"LAMMPS ran {n} steps, expected {steps}"
    return {"wall": wall, "rate": system.nodes * steps / wall, "builds": int(builds[-1]),
            "process_wall": process_wall}  # fmt: skip


def lammps_positions(lmp: Path, system: System, steps: int, workdir: Path) -> np.ndarray:
    """Unwrapped node positions (by atom id - 1) after `steps` steps from the data file."""
    dump = workdir / f"check_{system.nodes}.dump"
    run_lammps(lmp, system, steps, workdir, warm="0", dumpevery=str(steps), dump=str(dump))
    lines = dump.read_text().splitlines()
    starts = [k for k, s in enumerate(lines) if s.startswith("ITEM: TIMESTEP")]
    k = starts[-1]
    assert int(lines[k + 1]) == steps
    n = int(lines[k + 3])
    rows = np.array([s.split() for s in lines[k + 9 : k + 9 + n]], dtype=float)
    out = np.empty((n, 2))
    out[rows[:, 0].astype(int) - 1] = rows[:, 1:3]
    return out


# ------------------------------------------------------------------------------- turnover ---


def run_turnover(system: System, state: turnover.State, threads: int, steps: int) -> dict:
    sim = turnover.Simulation.from_state(config(system, threads), state, seed=1)
    sim.run(until=WARM * DT)  # the same warm-up as LAMMPS' "run ${warm}"
    start = time.perf_counter()
    sim.run(until=(WARM + steps) * DT)
    wall = time.perf_counter() - start
    assert sim.step == WARM + steps, sim.step
    final = sim.state()
    return {"wall": wall, "rate": system.nodes * steps / wall, "state": final}


def same_bits(a: turnover.State, b: turnover.State) -> bool:
    return all(
        np.array_equal(getattr(a, k).view(np.uint64), getattr(b, k).view(np.uint64))
        for k in ("center", "angle", "separation")
    )


# ---------------------------------------------------------------------- trajectory check ---


def table_errors(folder: Path) -> tuple[float, float]:
    """Largest force error of LAMMPS' linear tables against the analytic laws, evaluated the way
    LAMMPS evaluates them (pair_table.cpp / bond_table.cpp, style linear, tables on LAMMPS' own
    grid so that no spline step intervenes): the pair table stores f/r on N points equally
    spaced in r^2 and interpolates it linearly in r^2; the bond table stores F on N points
    equally spaced in r and interpolates linearly in r. Sampled densely (many points per table
    interval) over the ranges the packings reach: r in [0.55, 1), b in [0.7, 1.45]."""
    pair = np.loadtxt(folder / LAMMPS_VARS["table"], skiprows=5)
    head = (folder / LAMMPS_VARS["table"]).read_text().splitlines()[4].split()
    n, r_lo, r_hi = int(head[1]), float(head[3]), float(head[4])
    inner, delta = r_lo * r_lo, (r_hi * r_hi - r_lo * r_lo) / (n - 1)
    rsq_knots = inner + np.arange(n) * delta
    f_over_r = pair[:, 3] / np.sqrt(rsq_knots)
    r = np.linspace(0.55, 1.0, 4_000_001)[:-1]
    s = r * r
    i = ((s - inner) / delta).astype(np.int64)
    frac = (s - rsq_knots[i]) / delta
    table = (f_over_r[i] + frac * (f_over_r[i + 1] - f_over_r[i])) * r
    pair_err = float(np.abs(table - 100.0 * (1.0 - r) ** 1.5).max())

    bond = np.loadtxt(folder / LAMMPS_VARS["btable"], skiprows=5)
    h = (bond[-1, 1] - bond[0, 1]) / (len(bond) - 1)
    b = np.linspace(0.7, 1.45, 4_000_001)
    i = ((b - bond[0, 1]) / h).astype(np.int64)
    frac = (b - bond[i, 1]) / h
    table = bond[i, 3] + frac * (bond[i + 1, 3] - bond[i, 3])
    exact = 100.0 * np.abs(1.0 - b) ** 1.5 * np.sign(1.0 - b)
    return pair_err, float(np.abs(table - exact).max())


def max_contacts(state: turnover.State, size: tuple[float, float]) -> int:
    """Most contacts (other cells' nodes within 2R = 1) of any node."""
    x = np.mod(state.nodes.reshape(-1, 2), np.array(size))
    tree = cKDTree(x, boxsize=np.array(size))
    pairs = tree.query_pairs(1.0, output_type="ndarray")
    pairs = pairs[pairs[:, 0] // 2 != pairs[:, 1] // 2]
    return int(np.bincount(pairs.ravel(), minlength=len(x)).max())


def scheme_difference(prev: turnover.State, cur: turnover.State) -> np.ndarray:
    """Per cell, |x_P(turnover step) - x_P(Euler step of the node)| for the step prev -> cur.

    Both steps use the same forces: with the node-only mobilities, turnover's velocities
    (c', phi', b') are exactly the node velocities v_P = c' + (b'/2) e + (b/2) phi' e_perp, so
    per-node Euler gives x_P + dc + (db/2) e + (b/2) dphi e_perp, while turnover gives
    c + dc + ((b + db)/2) e(phi + dphi). The difference is
    ((b + db)/2) (e(phi + dphi) - e) - (b/2) dphi e_perp
      = (db/2) dphi e_perp - (b/4) dphi^2 e + O(dphi^3)   (the same, negated, for x_N):
    O(dt^2) per step, from the rotation of the axis and its product with the stretch."""
    b0, b1 = prev.separation, cur.separation
    dphi = np.mod(cur.angle - prev.angle + np.pi, 2 * np.pi) - np.pi
    e0 = np.stack([np.cos(prev.angle), np.sin(prev.angle)], axis=1)
    e1 = np.stack([np.cos(cur.angle), np.sin(cur.angle)], axis=1)
    perp = np.stack([-e0[:, 1], e0[:, 0]], axis=1)
    diff = 0.5 * b1[:, None] * (e1 - e0) - 0.5 * (b0 * dphi)[:, None] * perp
    return np.hypot(diff[:, 0], diff[:, 1])


def turnover_trajectory(
    system: System, state: turnover.State, steps: int, drag: bool
) -> tuple[np.ndarray, float]:
    """Node positions (cell, P/N, xy) after `steps` steps and, summed over the steps, the
    largest per-step scheme difference of any node."""
    sim = turnover.Simulation.from_state(config(system, 1, drag), state, seed=1)
    prev, total = sim.state(), 0.0
    for k in range(1, steps + 1):
        sim.run(until=k * DT)
        cur = sim.state()
        total += float(scheme_difference(prev, cur).max())
        prev = cur
    assert sim.step == steps
    return prev.nodes, total


def perturbed(state: turnover.State, eta: float, seed: int = 1) -> turnover.State:
    """The state with every centre moved by eta in a random direction."""
    rng = np.random.default_rng(seed)
    theta = rng.uniform(0.0, 2 * np.pi, len(state))
    center = state.center + eta * np.stack([np.cos(theta), np.sin(theta)], axis=1)
    return turnover.State(
        time=state.time,
        clone=state.clone,
        center=center,
        angle=state.angle,
        separation=state.separation,
        growth_progress=state.growth_progress,
    )


def deviations(nodes: np.ndarray, lammps: np.ndarray, system: System) -> np.ndarray:
    """|x_turnover - x_LAMMPS| per node (minimum image)."""
    size = np.array(system.size)
    d = np.concatenate(
        [nodes[:, 0] - lammps[system.atoms_p - 1], nodes[:, 1] - lammps[system.atoms_n - 1]]
    )
    d = min_image(d, size)
    return np.hypot(d[:, 0], d[:, 1])


def check(lmp: Path, system: System, steps: int, workdir: Path) -> bool:
    """Trajectory agreement after `steps` steps, node-only rotational mobility.

    Tolerance: each step, the two programs differ by (a) the scheme difference above, at most
    s_k at any node in step k (measured on turnover's own trajectory), and (b) LAMMPS' table
    error: a force error of at most eps_F = eps_bond + z_max eps_pair on a node (z_max = most
    contacts of a node), i.e. a position error of at most dt eps_F per step. Injected errors
    are then carried by the dynamics; their growth over the window is bounded by the measured
    amplification A of a random perturbation of size eta (a relaxed packing is near an energy
    minimum, where errors decay, A <= 1; rearranging regions can grow them, A > 1). Hence

        tol = 2 max(1, A) (sum_k s_k + n dt eps_F + n 1e-13),

    with a safety factor 2 for the linearisation, and 1e-13 per step for round-off in
    positions up to 100 (ulp 1.4e-14, a few operations per step in each program).
    A control run with turnover's default rotational mobility (disk drag on) must fail it."""
    state = initial_state(system)
    x_lammps = lammps_positions(lmp, system, steps, workdir)
    nodes, scheme_sum = turnover_trajectory(system, state, steps, drag=False)
    pair_err, bond_err = table_errors(system.path.parent)
    z = max_contacts(state, system.size)
    eps_f = bond_err + z * pair_err
    eta = 1e-8
    moved, _ = turnover_trajectory(system, perturbed(state, eta), steps, drag=False)
    spread = min_image((moved - nodes).reshape(-1, 2), np.array(system.size))
    amplification = float(np.hypot(spread[:, 0], spread[:, 1]).max() / eta)
    table_part = steps * DT * eps_f
    tol = 2.0 * max(1.0, amplification) * (scheme_sum + table_part + steps * 1e-13)
    dev = deviations(nodes, x_lammps, system)
    ok = bool(dev.max() <= tol)
    control, _ = turnover_trajectory(system, state, steps, drag=True)
    dev_control = deviations(control, x_lammps, system)
    start = np.array([system.positions[a] for a in range(1, system.nodes + 1)])
    moved_by = deviations(nodes, start, system)
    verdict = "fails the tolerance, as it must" if dev_control.max() > tol else "WITHIN it"

    def stats(d: np.ndarray) -> str:
        return f"max {d.max():.3e}, rms {np.sqrt(np.mean(d**2)):.3e}"

    print(f"  trajectory check, {system.nodes} nodes, {steps} steps from {system.path.name}:")
    print(f"    nodes moved: {stats(moved_by)}")
    print(
        f"    table errors: pair {pair_err:.2e}, bond {bond_err:.2e}; z_max = {z}; "
        f"eps_F = {eps_f:.2e}; n dt eps_F = {table_part:.2e}"
    )
    print(
        f"    scheme difference summed over steps: {scheme_sum:.2e}; "
        f"amplification A = {amplification:.3f}; tolerance {tol:.2e}"
    )
    print(f"    turnover vs LAMMPS: {stats(dev)}  {'PASS' if ok else 'FAIL'}")
    print(f"    control, disk_rotational_drag = true: {stats(dev_control)} ({verdict})")
    return ok


# --------------------------------------------------------------------------------- timing ---


def timing(
    lmp: Path, system: System, steps: int, threads: list[int], reps: int, work: Path
) -> bool:
    """Interleaved repetitions (LAMMPS, then turnover on each thread count); prints medians and
    the ratios; returns whether the thread counts gave bit-identical states."""
    state = initial_state(system)
    lam: list[dict] = []
    tur: dict[int, list[dict]] = {t: [] for t in threads}
    for _ in range(reps):
        lam.append(run_lammps(lmp, system, steps, work))
        for t in threads:
            tur[t].append(run_turnover(system, state, t, steps))

    def line(name: str, t: int, runs: list[dict]) -> float:
        rates = [r["rate"] for r in runs]
        wall = statistics.median(r["wall"] for r in runs)
        print(
            f"  {name:<8} N = {system.nodes:>5}, {t} thread(s): "
            f"{statistics.median(rates):.3e} node-steps/s ({min(rates):.2e}..{max(rates):.2e}),"
            f" wall {wall:.2f} s"
        )
        return statistics.median(rates)

    lam_rate = line("LAMMPS", 1, lam)
    print(f"  {'':<8} LAMMPS neighbour-list builds: {lam[0]['builds']}")
    first = None
    for t in threads:
        rate = line("turnover", t, tur[t])
        paired = [x["rate"] / y["rate"] for x, y in zip(tur[t], lam, strict=True)]
        print(
            f"  {'':<8} ratio turnover ({t} thread(s)) / LAMMPS (1): {rate / lam_rate:.2f}"
            f" (per repetition {min(paired):.2f}..{max(paired):.2f})"
        )
        if first is None:
            first = (t, rate)
        else:
            print(f"  {'':<8} speed-up {t} vs {first[0]} thread(s): {rate / first[1]:.2f}")
    states = [tur[t][0]["state"] for t in threads]
    same = all(same_bits(states[0], s) for s in states[1:])
    if len(threads) > 1:
        print(f"  {'':<8} thread counts {threads} bit-identical: {same}")
    return same


# ----------------------------------------------------------------------------------- main ---


def scheduling(nice: int | None) -> str:
    """With `nice`, move into a new session (own autogroup) and set its nice; describe it."""
    group = Path("/proc/self/autogroup")
    if nice is not None:
        with contextlib.suppress(OSError):  # already a session leader
            os.setsid()
        try:
            group.write_text(str(nice))
        except OSError as e:
            return f"could not set the autogroup nice to {nice} ({e.strerror})"
    enabled = Path("/proc/sys/kernel/sched_autogroup_enabled")
    on = enabled.exists() and enabled.read_text().strip() == "1"
    if not on or not group.exists():
        return "no autogroups (nice values compete directly)"
    return f"autogroups on, this benchmark in {group.read_text().strip()}"


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--nodes", nargs="+", type=int, default=list(DATA), choices=list(DATA))
    p.add_argument("--steps", type=int, default=20000, help="timed steps (after 200 warm-up)")
    p.add_argument("--threads", nargs="+", type=int, default=[1, 2])
    p.add_argument("--reps", type=int, default=3, help="repetitions, interleaved; medians shown")
    p.add_argument("--check-steps", type=int, default=300)
    p.add_argument("--lammps-dir", type=Path, default=LAMMPS_DIR)
    p.add_argument("--no-timing", action="store_true")
    p.add_argument("--no-check", action="store_true")
    p.add_argument(
        "--autogroup-nice",
        type=int,
        default=None,
        help="run in a new session whose autogroup has this nice (see above)",
    )
    a = p.parse_args()
    sched = scheduling(a.autogroup_nice)
    lmp = lammps_binary()
    systems = {n: read_data(a.lammps_dir / DATA[n]) for n in a.nodes}
    version = subprocess.run(
        [str(lmp), "-h"],
        env={**os.environ, "LD_LIBRARY_PATH": str(VENV / "lib")},
        capture_output=True,
        text=True,
    ).stdout.splitlines()
    lammps_version = next((s.strip() for s in version if s.startswith("Large-scale")), "")
    print(f"machine: {cpu_name()}, {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f}")
    print(f"scheduling: {sched}")
    print(f"turnover {turnover.__version__}; LAMMPS {PINS[0]} ({lammps_version or lmp})")
    ok = True
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        if not a.no_timing:
            print(
                f"timing: {a.steps} steps after {WARM} warm-up steps, {a.reps} interleaved"
                " repetitions, medians (min..max); LAMMPS: 1 MPI rank x 1 OpenMP thread"
            )
            for system in systems.values():
                ok &= timing(lmp, system, a.steps, a.threads, a.reps, work)
        if not a.no_check:
            for system in systems.values():
                ok &= check(lmp, system, a.check_steps, work)
    print("ALL PASS" if ok else "SOME FAIL")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
