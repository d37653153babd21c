//! The fixed-N mechanics of the LAMMPS side-by-side benchmark: the rotational mobility option
//! (`model.disk_rotational_drag`), frozen cells (`model.lifecycle = false`), and the two
//! speed-ups that must not change a bit (neighbour-list checks skipped while the summed step
//! displacements stay below skin/2), and the accuracy of the cell axis' sin and cos.

mod common;

use common::*;
use turnover_core::domain::Domain;
use turnover_core::integrate::{velocities, Mobility};
use turnover_core::params::ModelParams;
use turnover_core::state::sin_cos;
use turnover_core::Simulation;

/// docs/model.md, Equations of motion: dphi/dt = mu_phi(b) tau with tau = (b/2) e_perp . (F_P - F_N); mu_phi = mu0/(b^2/2 + R^2)
/// with the disks' own drag, 2 mu0/b^2 without.
#[test]
fn angular_velocity_under_a_known_torque_for_both_rotational_mobilities() {
    // cell along x, b = 0.8; F_P = (0, 1.5), F_N = (0, -1.5): tau = 0.4 * 3 = 1.2
    let (b, torque) = (0.8, 1.2);
    for (drag, mu0, expected) in [
        (true, 1.0, 1.2 / (0.32 + 0.25)), // 2.105263...
        (false, 1.0, 2.0 * 1.2 / 0.64),   // 3.75
        (true, 2.0, 2.0 * 1.2 / 0.57),
        (false, 2.0, 2.0 * 2.0 * 1.2 / 0.64),
    ] {
        let p = ModelParams { disk_rotational_drag: drag, mobility_scale: mu0, ..ModelParams::default() };
        let m = Mobility::new(&p);
        let (v, omega, vb) = velocities(&m, [1.0, 0.0], b, [0.0, 1.5], [0.0, -1.5], 0.0, [0.0, 0.0], false);
        assert!((omega - expected).abs() < 1e-14 * expected, "drag {drag}, mu0 {mu0}: {omega} vs {expected}");
        assert!((m.rotation(b) * torque - expected).abs() < 1e-14 * expected);
        assert_eq!((v, vb), ([0.0, 0.0], 0.0), "a pure torque neither moves nor stretches the cell");
    }
    // at b = 1 (a grown cell at rest length) the node-only value is 2, the disk-drag value 4/3
    let node_only = Mobility::new(&ModelParams { disk_rotational_drag: false, ..ModelParams::default() });
    let disk = Mobility::new(&ModelParams::default());
    assert_eq!(node_only.rotation(1.0), 2.0);
    assert!((disk.rotation(1.0) - 4.0 / 3.0).abs() < 1e-15);
}

/// The same through a whole simulation step: a round cell (b = 0, g = 0, so w = 1/2 and no
/// backbone force) touches node P of a cell along x from above at distance 0.9; both of its
/// nodes push P down by K w_A w_B 0.1^{3/2} each, node N is out of reach. One Euler step turns
/// the cell by dt mu_phi(b) tau.
#[test]
fn one_step_turns_a_cell_by_dt_mu_phi_tau() {
    for drag in [true, false] {
        let mut cfg = config(GeometryKind::Periodic2d, 10.0, &[0.0]);
        cfg.model.lifecycle = false;
        cfg.model.disk_rotational_drag = drag;
        let cfg = cfg.resolve().unwrap();
        let (b, dt) = (0.8, cfg.dt);
        let target = cell(0, [5.0, 5.0], 0.0, b, 1.0);
        let probe = cell(1, [5.4, 5.9], 0.0, 0.0, 0.0);
        let mut sim = Simulation::from_cells(cfg, 1, 0.0, vec![target, probe]).unwrap();
        let f_p = 2.0 * 100.0 * 1.0 * 0.5 * 0.1f64.powf(1.5); // 3.1623
        let forces = sim.forces();
        assert!((forces.node_forces[0][0][1] + f_p).abs() < 1e-12, "{:?}", forces.node_forces[0]);
        assert_eq!(forces.node_forces[0][1], [0.0, 0.0], "node N has no contact");
        let torque = 0.5 * b * -f_p;
        let mu_phi = if drag { 1.0 / (0.5 * b * b + 0.25) } else { 2.0 / (b * b) };
        sim.advance(1).unwrap();
        let turned = sim.cells().angle[0];
        let expected = dt * mu_phi * torque; // -2.2192e-3 with the disk drag, -3.9528e-3 without
        assert!((turned - expected).abs() < 1e-12 * expected.abs(), "drag {drag}: {turned} vs {expected}");
    }
}

/// model.lifecycle = false: no growth, division, death or removal, whatever the rates; g = 1
/// gives the rest length 2R and node weight 1 of a grown cell, and the mechanics still runs.
#[test]
fn frozen_cells_keep_their_cycle_state_while_they_move() {
    let mut cfg = config(GeometryKind::Periodic2d, 10.0, &[0.0, 5.0]);
    cfg.model.lifecycle = false;
    cfg.model.growth_rate = 50.0; // g would pass 1 within 0.02 time units
    cfg.model.death_rate = 100.0; // every cell would die within the first steps
    cfg.model.degradation_time = 0.5; // dead cells would be removed after 0.5
    let cfg = cfg.resolve().unwrap();
    let domain = Domain::from_geometry(&cfg.geometry);
    let mut cells = random_cells(&domain, 90, 4, 0.0, 2);
    for c in cells.iter_mut().take(20) {
        c.growth_progress = 1.0; // full grown: would divide at the end of the first step
        c.separation = 0.9;
    }
    let mut sim = Simulation::from_cells(cfg, 5, 0.0, cells).unwrap();
    let before = sim.cells().clone();
    let f = sim.forces();
    // g = 1: b_eq = 2R = 1, so b = 0.9 is compressed by 0.1: f_s = K_int 0.1^{3/2}
    assert!((f.backbone_force[0] - 100.0 * 0.1f64.powf(1.5)).abs() < 1e-12);
    sim.advance(2000).unwrap();
    let after = sim.cells();
    assert_eq!(after.id, before.id, "no division, death or removal");
    assert_eq!(after.alive, before.alive);
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&after.growth_progress), bits(&before.growth_progress), "no growth");
    assert_eq!(bits(&after.death_time), bits(&before.death_time));
    assert!(max_abs_diff(&after.center, &before.center) > 1e-3, "the mechanics ran");
}

/// `sin_cos` (libm's, the same bits on every platform) is within one ulp of the platform's sin
/// and cos, themselves within one ulp of the exact values, over the angles a cell can have and
/// far beyond.
#[test]
fn sin_cos_is_within_one_ulp_of_sin_and_cos() {
    let mut s = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let ulps = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
    let special = [0.0, -0.0, 1e-300, -1e-300, 1e-9, 0.855469, 2.426265, std::f64::consts::PI, -std::f64::consts::PI];
    let random = (0..1_000_000).map(|k| {
        let u = 2.0 * next() - 1.0;
        if k % 10 == 0 {
            u * 1e6 // large arguments take another range reduction
        } else {
            u * std::f64::consts::PI
        }
    });
    for x in special.into_iter().chain(random) {
        let (sin, cos) = sin_cos(x);
        assert!(ulps(sin, x.sin()) <= 1 && ulps(cos, x.cos()) <= 1, "x = {x:e}: {sin:e} {cos:e}");
    }
}

/// The neighbour list skips its per-node displacement test while the summed largest step
/// displacements stay below skin/2; the forces must still include every contact. A compressed
/// random packing relaxes fast (rebuilds happen), checked against the all-pairs reference.
#[test]
fn forces_stay_exact_while_neighbour_checks_are_skipped() {
    let mut cfg = config(GeometryKind::Periodic2d, 10.0, &[0.0]);
    cfg.model.lifecycle = false;
    cfg.dt = 2e-3;
    let cfg = cfg.resolve().unwrap();
    let domain = Domain::from_geometry(&cfg.geometry);
    let cells = random_cells(&domain, 110, 8, 0.0, 1);
    let mut sim = Simulation::from_cells(cfg.clone(), 1, 0.0, cells).unwrap();
    for step in 0..1500 {
        if step % 25 == 0 {
            let fast = sim.forces();
            let (f_ref, _) = reference_forces(&cfg, sim.cells(), sim.time());
            let fast_nodes: Vec<_> = fast.node_forces.iter().flatten().copied().collect();
            let scale = f_ref.iter().map(|v| (v[0] * v[0] + v[1] * v[1]).sqrt()).fold(0.0, f64::max);
            assert!(max_abs_diff(&fast_nodes, &f_ref) <= 1e-12 * scale.max(1.0), "step {step}");
        }
        sim.advance(1).unwrap();
    }
    assert!(sim.neighbor_builds() > 3, "the packing moved enough to rebuild: {}", sim.neighbor_builds());
}
