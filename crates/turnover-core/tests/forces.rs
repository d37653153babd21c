//! Force law, Newton's third law, wall, minimum image, dead-cell scaling, and the fast
//! (neighbour-list, parallel) forces against the all-pairs reference.

mod common;

use common::*;
use turnover_core::domain::Domain;
use turnover_core::lifecycle::degradation_scale;
use turnover_core::params::DeadContactRule;
use turnover_core::Simulation;

fn norm(v: [f64; 2]) -> f64 {
    (v[0] * v[0] + v[1] * v[1]).sqrt()
}

/// Each geometry (kind, size, cell count) of the kernel tests under each dead-pair rule.
fn geometries_and_rules() -> impl Iterator<Item = (GeometryKind, f64, usize, DeadContactRule)> {
    [(GeometryKind::Periodic2d, 12.0, 220), (GeometryKind::Disk, 7.0, 200), (GeometryKind::Periodic1d, 60.0, 70)]
        .into_iter()
        .flat_map(|(kind, size, n)| [DeadContactRule::Product, DeadContactRule::Min].map(|rule| (kind, size, n, rule)))
}

#[test]
fn fast_forces_match_all_pairs_reference_in_every_geometry() {
    for (kind, size, n, rule) in geometries_and_rules() {
        let mut cfg = config(kind, size, &[-5.0, 3.0]);
        cfg.model.dead_contact_rule = rule;
        let cfg = cfg.resolve().unwrap();
        let domain = Domain::from_geometry(&cfg.geometry);
        let cells = random_cells(&domain, n, 11, 0.0, 2);
        let mut sim = Simulation::from_cells(cfg.clone(), 1, 0.0, cells).unwrap();
        let fast = sim.forces();
        let (f_ref, fs_ref) = reference_forces(&cfg, sim.cells(), 0.0);
        let fast_nodes: Vec<_> = fast.node_forces.iter().flatten().copied().collect();
        let scale = f_ref.iter().map(|v| norm(*v)).fold(0.0, f64::max);
        assert!(scale > 1.0, "{kind:?}: the random configuration should have contacts");
        assert!(max_abs_diff(&fast_nodes, &f_ref) < 1e-12 * scale, "{kind:?} {rule:?}");
        for (a, b) in fast.backbone_force.iter().zip(&fs_ref) {
            assert!((a - b).abs() < 1e-12 * (1.0 + b.abs()));
        }
    }
}

#[test]
fn newtons_third_law_in_periodic_boxes() {
    for (kind, size, n) in [(GeometryKind::Periodic2d, 10.0, 200), (GeometryKind::Periodic1d, 40.0, 60)] {
        for seed in 0..5 {
            let cfg = config(kind, size, &[0.0]).resolve().unwrap();
            let domain = Domain::from_geometry(&cfg.geometry);
            let mut sim = Simulation::from_cells(cfg, 1, 0.0, random_cells(&domain, n, seed, 0.0, 1)).unwrap();
            let f = sim.forces();
            let total = f.node_forces.iter().flatten().fold([0.0, 0.0], |s, v| [s[0] + v[0], s[1] + v[1]]);
            let magnitude: f64 = f.node_forces.iter().flatten().map(|v| norm(*v)).sum();
            assert!(magnitude > 10.0);
            assert!(norm(total) < 1e-12 * magnitude, "total force {total:?} of {magnitude}");
        }
    }
}

#[test]
fn hertz_law_between_two_cells_with_node_weights() {
    // two round cells (b = 0) at distance 0.9: overlap 0.1 between each of the 2 x 2 node pairs
    let cfg = config(GeometryKind::Periodic2d, 10.0, &[0.0]).resolve().unwrap();
    let (g1, g2) = (0.2, 0.6);
    let cells = vec![cell(0, [5.0, 5.0], 0.0, 0.0, g1), cell(1, [5.9, 5.0], 0.0, 0.0, g2)];
    let mut sim = Simulation::from_cells(cfg, 1, 0.0, cells).unwrap();
    let f = sim.forces();
    let expected = 100.0 * (0.5 + 0.5 * g1) * (0.5 + 0.5 * g2) * 0.1f64.powf(1.5) * 2.0;
    for k in 0..2 {
        assert!((f.node_forces[0][k][0] + expected).abs() < 1e-12, "{:?}", f.node_forces[0][k]);
        assert!((f.node_forces[1][k][0] - expected).abs() < 1e-12);
        assert_eq!(f.node_forces[0][k][1], 0.0);
    }
    // backbone: rest length 2R g = g, separation 0, compression D = g: f_s = K_int g^1.5
    assert!((f.backbone_force[0] - 100.0 * g1.powf(1.5)).abs() < 1e-12);
}

#[test]
fn minimum_image_across_the_periodic_boundary() {
    let cfg = config(GeometryKind::Periodic2d, 10.0, &[0.0]).resolve().unwrap();
    let cells = vec![cell(0, [0.05, 5.0], 0.0, 0.0, 1.0), cell(1, [9.15, 5.0], 0.0, 0.0, 1.0)];
    let mut sim = Simulation::from_cells(cfg, 1, 0.0, cells).unwrap();
    let f = sim.forces();
    // distance across the boundary 0.9; both nodes of each (round) cell overlap both of the other's
    let expected = 2.0 * 100.0 * 0.1f64.powf(1.5);
    assert!((f.node_forces[0][0][0] - expected).abs() < 1e-12, "cell 0 is pushed to +x");
    assert!((f.node_forces[1][0][0] + expected).abs() < 1e-12, "cell 1 is pushed to -x");
    // the same in 1D
    let cfg = config(GeometryKind::Periodic1d, 20.0, &[0.0]).resolve().unwrap();
    let cells = vec![cell(0, [19.8, 0.0], 0.0, 0.0, 1.0), cell(1, [0.5, 0.0], 0.0, 0.0, 1.0)];
    let mut sim = Simulation::from_cells(cfg, 1, 0.0, cells).unwrap();
    let f = sim.forces();
    assert!((f.node_forces[0][0][0] + 2.0 * 100.0 * 0.3f64.powf(1.5)).abs() < 1e-12);
}

#[test]
fn wall_force_points_inward_with_hertz_magnitude() {
    let cfg = config(GeometryKind::Disk, 5.0, &[0.0]).resolve().unwrap();
    let (theta, g) = (0.7f64, 0.4);
    // a round cell whose centre sits 0.1 past the wall contact: rho + R - R_c = 0.1
    let rho = 5.0 - 0.5 + 0.1;
    let cells = vec![cell(0, [rho * theta.cos(), rho * theta.sin()], 0.0, 0.0, g)];
    let mut sim = Simulation::from_cells(cfg, 1, 0.0, cells).unwrap();
    let f = sim.forces();
    let mag = 100.0 * (0.5 + 0.5 * g) * 0.1f64.powf(1.5);
    for k in 0..2 {
        let v = f.node_forces[0][k];
        assert!((v[0] + mag * theta.cos()).abs() < 1e-12 && (v[1] + mag * theta.sin()).abs() < 1e-12, "{v:?}");
    }
}

#[test]
fn dead_cell_forces_scale_with_degradation() {
    for e in [-20.0, 0.0, 2.0, 20.0] {
        let cfg = config(GeometryKind::Periodic2d, 10.0, &[e]).resolve().unwrap();
        let mut dead = cell(0, [5.0, 5.0], 0.0, 0.0, 1.0);
        dead.alive = false;
        dead.death_time = -3.0; // g_deg = 0.3 at t = 0
        let cells = vec![dead, cell(1, [5.9, 5.0], 0.0, 0.0, 1.0)];
        let mut sim = Simulation::from_cells(cfg, 1, 0.0, cells).unwrap();
        let f = sim.forces();
        let s = turnover_core::lifecycle::degradation_scale(e, 0.3);
        let expected = 2.0 * 100.0 * s * 0.1f64.powf(1.5);
        assert!((f.node_forces[1][0][0] - expected).abs() < 1e-12, "E = {e}");
    }
}

/// Two dead cells in contact: under the "min" rule W = min(S_1, S_2), under "product" S_1 S_2
/// (docs/model.md, Pair weight), so the "min" force is the product one divided by the larger S.
#[test]
fn dead_pairs_follow_the_chosen_contact_rule() {
    let e = 2.0;
    let (s0, s1) = (degradation_scale(e, 0.3), degradation_scale(e, 0.6));
    for (rule, w) in [(DeadContactRule::Product, s0 * s1), (DeadContactRule::Min, s0.min(s1))] {
        let mut cfg = config(GeometryKind::Periodic2d, 10.0, &[e]);
        cfg.model.dead_contact_rule = rule;
        let cfg = cfg.resolve().unwrap();
        let mut cells = vec![cell(0, [5.0, 5.0], 0.0, 0.0, 1.0), cell(1, [5.9, 5.0], 0.0, 0.0, 1.0)];
        for (c, g_deg) in cells.iter_mut().zip([0.3, 0.6]) {
            c.alive = false;
            c.death_time = -g_deg * cfg.model.degradation_time;
        }
        let mut sim = Simulation::from_cells(cfg, 1, 0.0, cells).unwrap();
        let f = sim.forces();
        // both nodes of each round cell overlap both of the other's by 0.1
        let expected = 2.0 * 100.0 * w * 0.1f64.powf(1.5);
        assert!((f.node_forces[1][0][0] - expected).abs() < 1e-12, "{rule:?}");
    }
    assert!(s0 > s1 && s1 > 0.0 && s0 < 1.0, "both cells partly degraded: {s0}, {s1}");
}

/// The AVX2 kernel and the portable one do the same IEEE operations in the same order: their
/// forces, and whole trajectories with growth, division, death and degradation, agree bit for
/// bit in every geometry and under both dead-pair rules (decision 0013). On a CPU without AVX2
/// only the portable path runs.
#[test]
fn every_kernel_path_gives_the_same_bits() {
    use turnover_core::forces::KernelPath;
    if !KernelPath::Avx2.is_supported() {
        eprintln!("this CPU has no AVX2: only the portable kernel runs here");
        return;
    }
    for (kind, size, n, rule) in geometries_and_rules() {
        let mut cfg = config(kind, size, &[-5.0, 3.0]);
        cfg.model.dead_contact_rule = rule;
        let cfg = cfg.resolve().unwrap();
        let domain = Domain::from_geometry(&cfg.geometry);
        let mut cells = random_cells(&domain, n, 11, 0.0, 2);
        // two coincident nodes of different cells: the kernel's scalar branch
        cells[1].center = cells[0].center;
        cells[1].angle = cells[0].angle;
        cells[1].separation = cells[0].separation;
        let run = |path: KernelPath| {
            let mut sim = Simulation::from_cells(cfg.clone(), 1, 0.0, cells.clone()).unwrap();
            sim.set_kernel_path(path).unwrap();
            let first = sim.forces();
            sim.advance(3000).unwrap();
            (first, sim.forces(), sim.cells().clone())
        };
        let (f_portable, g_portable, c_portable) = run(KernelPath::Portable);
        let (f_avx2, g_avx2, c_avx2) = run(KernelPath::Avx2);
        let bits = |f: &turnover_core::ForceReport| -> Vec<u64> {
            f.node_forces.iter().flatten().flatten().map(|x| x.to_bits()).collect()
        };
        assert_eq!(bits(&f_portable), bits(&f_avx2), "{kind:?} {rule:?}: forces of the start state");
        assert_eq!(bits(&g_portable), bits(&g_avx2), "{kind:?} {rule:?}: forces after 3000 steps");
        // Debug prints every f64 to its shortest round-trip form (NaN included, which == is not)
        assert_eq!(format!("{c_portable:?}"), format!("{c_avx2:?}"), "{kind:?} {rule:?}: cells after 3000 steps");
        assert!(c_portable.alive.iter().any(|a| !a), "{kind:?} {rule:?}: the run should have dead cells");
    }
}

/// Divisions and removals carry the neighbour list over instead of rebuilding it
/// (`NeighborList::carry_over`); the forces must still include every contact: a growing,
/// dying population checked against the all-pairs reference.
#[test]
fn forces_stay_exact_while_lists_are_carried_over_divisions_and_removals() {
    let mut cfg = config(GeometryKind::Periodic2d, 10.0, &[2.0]);
    cfg.model.growth_rate = 1.0;
    cfg.model.death_rate = 0.2;
    cfg.model.degradation_time = 1.0;
    let cfg = cfg.resolve().unwrap();
    let domain = Domain::from_geometry(&cfg.geometry);
    let cells = random_cells(&domain, 60, 5, 0.0, 1);
    let mut sim = Simulation::from_cells(cfg.clone(), 1, 0.0, cells).unwrap();
    let steps = (4.0 / cfg.dt) as u64;
    for step in 0..steps {
        if step % 97 == 0 {
            let fast = sim.forces();
            let (f_ref, _) = reference_forces(&cfg, sim.cells(), sim.time());
            let fast_nodes: Vec<_> = fast.node_forces.iter().flatten().copied().collect();
            let scale = f_ref.iter().map(|v| norm(*v)).fold(0.0, f64::max);
            assert!(max_abs_diff(&fast_nodes, &f_ref) <= 1e-12 * scale.max(1.0), "step {step}");
        }
        sim.advance(1).unwrap();
    }
    assert!(sim.neighbor_carries() > 20, "divisions and removals happened: {}", sim.neighbor_carries());
    assert!(sim.cells().len() > 80, "the population grew: {}", sim.cells().len());
}
