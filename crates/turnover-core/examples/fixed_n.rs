//! The fixed-N system of the LAMMPS side-by-side benchmark (`benchmarks/lammps_side_by_side.py`),
//! in pure Rust, for profiling and for checking that an optimisation keeps results bit for bit:
//!
//! `cargo run --release --example fixed_n -p turnover-core -- DATA [STEPS] [THREADS...]`
//!
//! DATA is a LAMMPS atom_style bond data file (each bond one cell), e.g.
//! `../shared/bench/lammps/equil_hz100_3600.data`, a start packing of the LAMMPS reference
//! benchmark, which lies beside the repository and is not distributed with it (docs/performance.md,
//! Side by side with LAMMPS). Cells are frozen at g = 1
//! (`model.lifecycle = false`) with the node-only rotational mobility. For each thread count it
//! prints node-steps/s and a hash of the bits of the final state (equal hashes = bit-identical),
//! then, with `PHASES=1`, the time per step of each phase of a step, measured by calling the
//! engine's public phase functions one by one on the same state. `TILE=k` repeats the packing
//! k x k times (a k-fold larger periodic box, the same local structure) and prints the resident
//! memory the simulation added, per node and per cell.
use std::collections::HashMap;
use std::time::Instant;

use turnover_core::domain::{Domain, Vec2};
use turnover_core::forces::{self, ContactContext, ContactFactors, KernelPath};
use turnover_core::integrate::{self, Mobility, StepInput};
use turnover_core::lifecycle::node_weight;
use turnover_core::neighbors::NeighborList;
use turnover_core::params::{CloneSpec, Config, Geometry};
use turnover_core::{Cell, Cells, Simulation};

/// Box size and one cell per bond: centre, angle, separation (minimum image across the box).
fn read_lammps(path: &str) -> ([f64; 2], Vec<Cell>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut size = [0.0; 2];
    let mut atoms: HashMap<u64, Vec2> = HashMap::new();
    let mut bonds = Vec::new();
    let mut section = "";
    for line in text.lines() {
        let s = line.trim();
        let w: Vec<&str> = s.split_whitespace().collect();
        if s.ends_with("xlo xhi") {
            size[0] = w[1].parse::<f64>().unwrap() - w[0].parse::<f64>().unwrap();
        } else if s.ends_with("ylo yhi") {
            size[1] = w[1].parse::<f64>().unwrap() - w[0].parse::<f64>().unwrap();
        } else if s.starts_with("Atoms") || s.starts_with("Bonds") || s.starts_with("Velocities") {
            section = w[0];
        } else if !s.is_empty() && section == "Atoms" {
            atoms.insert(w[0].parse().unwrap(), [w[3].parse().unwrap(), w[4].parse().unwrap()]);
        } else if !s.is_empty() && section == "Bonds" {
            bonds.push((w[2].parse::<u64>().unwrap(), w[3].parse::<u64>().unwrap()));
        }
    }
    let domain = Domain::Periodic2D { size };
    let cells = bonds
        .iter()
        .enumerate()
        .map(|(k, (a, b))| {
            let (p, n) = (atoms[a], atoms[b]);
            let d = domain.min_image([p[0] - n[0], p[1] - n[1]]);
            Cell {
                id: k as u64,
                parent: -1,
                clone: 0,
                center: domain.wrap([n[0] + 0.5 * d[0], n[1] + 0.5 * d[1]]),
                angle: d[1].atan2(d[0]),
                separation: (d[0] * d[0] + d[1] * d[1]).sqrt(),
                growth_progress: 1.0,
                growth_rate: 0.0,
                alive: true,
                death_time: f64::NAN,
                scheduled_death: f64::INFINITY,
                polarity: 0.0,
            }
        })
        .collect();
    (size, cells)
}

fn config(size: [f64; 2], threads: usize) -> Config {
    let mut cfg = Config {
        geometry: Geometry::Periodic2d { size },
        clones: vec![CloneSpec::new("A", 0.0)],
        threads,
        dt: 1e-3, // LAMMPS' timestep in ../shared/bench/lammps
        ..Config::default()
    };
    cfg.model.lifecycle = false;
    cfg.model.disk_rotational_drag = false;
    cfg
}

/// The packing repeated k x k times in a box k times larger (cells keep their order per copy).
fn tiled(size: [f64; 2], cells: Vec<Cell>, k: usize) -> ([f64; 2], Vec<Cell>) {
    let mut out = Vec::with_capacity(cells.len() * k * k);
    for (ty, tx) in (0..k).flat_map(|ty| (0..k).map(move |tx| (ty, tx))) {
        for c in &cells {
            let mut c = c.clone();
            c.id = out.len() as u64;
            c.center = [c.center[0] + tx as f64 * size[0], c.center[1] + ty as f64 * size[1]];
            out.push(c);
        }
    }
    ([k as f64 * size[0], k as f64 * size[1]], out)
}

/// VmRSS of this process in bytes (Linux /proc; 0 elsewhere).
fn resident_bytes() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let kb = status.lines().find_map(|l| l.strip_prefix("VmRSS:")?.split_whitespace().next()?.parse::<f64>().ok());
    kb.unwrap_or(0.0) * 1024.0
}

/// CPU time of all threads of this process so far (Linux /proc; 0 elsewhere). Unlike the wall
/// time it does not count time slices taken by other processes, so A/B comparisons on a shared
/// machine are steadier.
fn cpu_seconds() -> f64 {
    let Ok(tasks) = std::fs::read_dir("/proc/self/task") else { return 0.0 };
    tasks
        .filter_map(|t| std::fs::read_to_string(t.ok()?.path().join("schedstat")).ok())
        .filter_map(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .sum::<f64>()
        * 1e-9
}

/// FNV-1a over the bits of centres, angles and separations.
fn state_hash(c: &Cells) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let words = c.center.iter().flatten().chain(&c.angle).chain(&c.separation);
    for x in words {
        for byte in x.to_bits().to_le_bytes() {
            h = (h ^ byte as u64).wrapping_mul(0x100_0000_01b3);
        }
    }
    h
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = args.first().expect("usage: fixed_n DATA [STEPS] [THREADS...]");
    let steps: u64 = args.get(1).map_or(20_000, |s| s.parse().unwrap());
    let threads: Vec<usize> = args.iter().skip(2).map(|s| s.parse().unwrap()).collect();
    let (size, cells) = read_lammps(path);
    let tile: usize = std::env::var("TILE").map_or(1, |s| s.parse().unwrap());
    let (size, cells) = tiled(size, cells, tile);
    let nodes = 2 * cells.len();
    for t in if threads.is_empty() { vec![1] } else { threads } {
        let rss0 = resident_bytes();
        let mut sim = Simulation::from_cells(config(size, t), 1, 0.0, cells.clone()).unwrap();
        sim.advance(200).unwrap();
        if tile > 1 {
            let added = resident_bytes() - rss0;
            println!(
                "memory: {nodes} nodes, the simulation added {:.1} MB resident: {:.0} bytes per node, {:.0} per cell",
                added / 1e6,
                added / nodes as f64,
                2.0 * added / nodes as f64
            );
        }
        let (start, cpu0) = (Instant::now(), cpu_seconds());
        sim.advance(steps).unwrap();
        let (wall, cpu) = (start.elapsed().as_secs_f64(), cpu_seconds() - cpu0);
        println!(
            "threads {t}: {nodes} nodes, {steps} steps, {wall:.3} s ({cpu:.3} s CPU), {:.3e} node-steps/s \
             ({:.3e} per CPU second), {} list builds, state hash {:016x}",
            nodes as f64 * steps as f64 / wall,
            nodes as f64 * steps as f64 / cpu,
            sim.neighbor_builds(),
            state_hash(sim.cells())
        );
    }
    if std::env::var("PHASES").is_ok() {
        phases(size, &cells);
    }
}

/// Time per step of each phase, single thread, on the start state (the packing barely moves,
/// so the state is representative of the whole run).
fn phases(size: [f64; 2], cells: &[Cell]) {
    let cfg = config(size, 1).resolve().unwrap();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    pool.install(|| {
        let m = &cfg.model;
        let domain = Domain::Periodic2D { size };
        let mut c = Cells::default();
        for cell in cells {
            c.push(cell.clone());
        }
        let n = c.len();
        let reps = 2000;
        let (mut axis, mut nodes) = (vec![[0.0; 2]; n], vec![[0.0; 2]; 2 * n]);
        let mut factors = ContactFactors::default();
        factors.resize(n);
        let mut backbone = vec![0.0; n];
        let time = |name: &str, f: &mut dyn FnMut()| {
            let start = Instant::now();
            for _ in 0..reps {
                f();
            }
            let us = start.elapsed().as_secs_f64() / reps as f64 * 1e6;
            println!("  {name:<44} {us:8.1} us per step, {:6.2} ns per node", us * 1e3 / (2 * n) as f64);
        };
        println!("phases (1 thread, {} nodes):", 2 * n);
        time("per-cell pass (sin/cos, nodes, w, S, f_s)", &mut || {
            for i in 0..n {
                let e = Cells::axis(c.angle[i], false);
                let (x, h) = (c.center[i], 0.5 * c.separation[i]);
                axis[i] = e;
                nodes[2 * i] = [x[0] + h * e[0], x[1] + h * e[1]];
                nodes[2 * i + 1] = [x[0] - h * e[0], x[1] - h * e[1]];
                factors.weight[i] = node_weight(c.growth_progress[i], m.node_weight_at_birth);
                factors.scale[i] = 1.0;
                factors.node_product[2 * i] = factors.weight[i];
                factors.node_product[2 * i + 1] = factors.weight[i];
                backbone[i] = forces::backbone_force(m.hertz_stiffness, 1.0, c.separation[i], true);
            }
            std::hint::black_box(&nodes);
        });
        let mut list = NeighborList::new(1.0, cfg.neighbors.skin);
        list.ensure(&nodes, &domain);
        time("neighbour-list displacement test (no rebuild)", &mut || {
            list.note_moved(1.0); // forces the per-node test, which the engine skips most steps
            std::hint::black_box(list.ensure(&nodes, &domain));
        });
        let mut fresh = NeighborList::new(1.0, cfg.neighbors.skin);
        let start = Instant::now();
        for _ in 0..50 {
            fresh.invalidate();
            fresh.ensure(&nodes, &domain);
        }
        println!("  {:<44} {:8.1} us per build", "neighbour-list build", start.elapsed().as_secs_f64() / 50.0 * 1e6);
        let pairs: usize = (0..2 * n).map(|a| list.of(a).len()).sum();
        let ids: Vec<u64> = (0..n as u64).collect();
        let path = std::env::var("KERNEL_PATH").map_or(KernelPath::detect(), |p| {
            if p == "portable" {
                KernelPath::Portable
            } else {
                KernelPath::Avx2
            }
        });
        println!("  kernel path {path:?}");
        let ctx = ContactContext { params: m, domain: &domain, factors: &factors, ids: &ids, seed: 1, step: 0, path };
        let mut force = vec![[0.0; 2]; 2 * n];
        time("contact kernel", &mut || {
            forces::node_forces(&ctx, &nodes, &list, &mut force);
            std::hint::black_box(&force);
        });
        let touching = (0..2 * n)
            .map(|a| {
                list.of(a)
                    .iter()
                    .filter(|&&b| {
                        let (x, y) = (nodes[a], nodes[b as usize]);
                        let d = domain.min_image([x[0] - y[0], x[1] - y[1]]);
                        d[0] * d[0] + d[1] * d[1] < 1.0
                    })
                    .count()
            })
            .sum::<usize>();
        println!(
            "  listed neighbours per node {:.2}, touching {:.2}",
            pairs as f64 / (2 * n) as f64,
            touching as f64 / (2 * n) as f64
        );
        let mut disp = vec![0.0; n];
        let (mut center, mut angle, mut sep) = (c.center.clone(), c.angle.clone(), c.separation.clone());
        let mobility = [Mobility::new(m)];
        let inp = StepInput {
            mobility: &mobility,
            params: &cfg.clone_params(),
            clone: &c.clone,
            alive: &c.alive,
            polarity: &c.polarity,
            domain: &domain,
            dt: cfg.dt,
            axis: &axis,
            node_force: &force,
            backbone: &backbone,
        };
        time("Euler step of (c, phi, b)", &mut || {
            integrate::euler_step(&inp, &mut center, &mut angle, &mut sep, &mut disp);
            std::hint::black_box(&center);
        });
        let mut sim = Simulation::from_cells(cfg.clone(), 1, 0.0, cells.to_vec()).unwrap();
        sim.advance(10).unwrap();
        time("whole step (Simulation::advance(1))", &mut || sim.advance(1).unwrap());
    });
}
