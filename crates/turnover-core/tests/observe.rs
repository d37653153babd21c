//! Observables against hand-computed values: virial of small configurations, counts, nematic
//! order of rings, annulus weights.

mod common;

use common::*;
use turnover_core::domain::Domain;
use turnover_core::lifecycle::degradation_scale;
use turnover_core::Simulation;

/// Hertz force at overlap 0.1 between full-grown nodes (w = 1): 100 * 0.1^1.5.
fn f01() -> f64 {
    100.0 * 0.1f64.powf(1.5)
}

#[test]
fn virial_of_two_round_cells() {
    let cfg = config(GeometryKind::Periodic2d, 10.0, &[0.0]).resolve().unwrap();
    let cells = vec![cell(0, [5.0, 5.0], 0.0, 0.0, 1.0), cell(1, [5.9, 5.0], 0.0, 0.0, 1.0)];
    let o = Simulation::from_cells(cfg, 1, 0.0, cells).unwrap().observe();
    // 2 x 2 node pairs at r = 0.9, each r F = 0.9 f01; b = 0 so the backbones add nothing
    assert!((o.virial_contact[0][0] - 4.0 * 0.9 * f01()).abs() < 1e-12);
    assert!(o.virial_contact[1][1].abs() < 1e-12 && o.virial_contact[0][1].abs() < 1e-12);
    assert_eq!(o.virial_backbone, [[0.0; 2]; 2]);
}

#[test]
fn virial_of_three_cells_with_a_compressed_backbone() {
    let cfg = config(GeometryKind::Periodic2d, 10.0, &[0.0]).resolve().unwrap();
    // A and B touch along x. C is a dumbbell along y above B, b = 0.8 at rest length 0.9
    // (f_s = 100 * 0.1^1.5 = f01), nodes at y = 5.5 and 6.3: its lower node is 0.5 from B's
    // nodes and 1.03 from A's, its upper node 1.3 from B's: only B-C (lower) touch.
    let cells = vec![
        cell(0, [5.0, 5.0], 0.0, 0.0, 1.0),
        cell(1, [5.9, 5.0], 0.0, 0.0, 1.0),
        cell(2, [5.9, 5.9], std::f64::consts::FRAC_PI_2, 0.8, 0.9),
    ];
    let o = Simulation::from_cells(cfg, 1, 0.0, cells).unwrap().observe();
    let w_c = 0.5 + 0.5 * 0.9;
    // B's two nodes each meet C's lower node at r = 0.5, overlap 0.5: r F = 0.5 K w_c 0.5^1.5
    let bc = 2.0 * 0.5 * 100.0 * w_c * 0.5f64.powf(1.5);
    assert!((o.virial_contact[0][0] - 4.0 * 0.9 * f01()).abs() < 1e-9, "A-B along x");
    assert!((o.virial_contact[1][1] - bc).abs() < 1e-9, "B-C along y");
    assert!(o.virial_contact[0][1].abs() < 1e-12);
    assert!((o.virial_backbone[1][1] - 0.8 * f01()).abs() < 1e-9);
    assert!(o.virial_backbone[0][0].abs() < 1e-12);
}

#[test]
fn counts_equal_a_direct_count() {
    let cfg = config(GeometryKind::Disk, 8.0, &[-5.0, 2.0, 20.0]).resolve().unwrap();
    let domain = Domain::from_geometry(&cfg.geometry);
    let cells = random_cells(&domain, 150, 3, 0.0, 3);
    let mut sim = Simulation::from_cells(cfg.clone(), 1, 0.0, cells).unwrap();
    let o = sim.observe();
    let c = sim.cells();
    for k in 0..3 {
        let of_k = |i: &usize| c.clone[*i] as usize == k;
        let alive = (0..c.len()).filter(of_k).filter(|&i| c.alive[i]).count() as u64;
        let dead = (0..c.len()).filter(of_k).filter(|&i| !c.alive[i]).count() as u64;
        let e = cfg.clones[k].degradation_factor;
        let strong = (0..c.len())
            .filter(of_k)
            .filter(|&i| !c.alive[i] && degradation_scale(e, (0.0 - c.death_time[i]) / 10.0) >= 0.1)
            .count() as u64;
        assert_eq!((o.alive[k], o.dead[k], o.interacting[k]), (alive, dead, alive + strong));
        let a = o.annuli.as_ref().unwrap();
        let weighted: f64 = (0..10).map(|r| a.alive[r * 3 + k]).sum();
        assert!((weighted - alive as f64).abs() < 1e-9, "area weights of each cell sum to 1");
    }
}

#[test]
fn nematic_order_of_tangential_and_radial_rings() {
    for (turn, expected) in [(std::f64::consts::FRAC_PI_2, -1.0), (0.0, 1.0)] {
        let cfg = config(GeometryKind::Disk, 25.0, &[0.0]).resolve().unwrap();
        let r = 12.0; // inside annulus 2: [11.18, 13.69]
        let cells: Vec<_> = (0..40)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / 40.0;
                cell(k, [r * t.cos(), r * t.sin()], t + turn, 0.5, 0.5)
            })
            .collect();
        let o = Simulation::from_cells(cfg, 1, 0.0, cells).unwrap().observe();
        let a = o.annuli.unwrap();
        let phi = a.nematic[2] / a.weight[2];
        assert!((phi - expected).abs() < 1e-12, "Phi = {phi}");
        assert!((a.weight[2] - 40.0).abs() < 1e-9);
    }
}

#[test]
fn wall_force_and_its_virial() {
    let cfg = config(GeometryKind::Disk, 5.0, &[0.0]).resolve().unwrap();
    let rho = 5.0 - 0.5 + 0.1;
    let o = Simulation::from_cells(cfg, 1, 0.0, vec![cell(0, [rho, 0.0], 0.0, 0.0, 1.0)]).unwrap().observe();
    assert!((o.wall_force - 2.0 * f01()).abs() < 1e-12);
    assert!((o.virial_wall[0][0] + 2.0 * rho * f01()).abs() < 1e-12, "x F_wall = -rho |F|");
}

#[test]
fn contacts_equal_an_all_pairs_count() {
    for (kind, size) in [(GeometryKind::Periodic2d, 12.0), (GeometryKind::Disk, 8.0), (GeometryKind::Periodic1d, 60.0)]
    {
        let cfg = config(kind, size, &[-5.0, 2.0, 20.0]).resolve().unwrap();
        let domain = Domain::from_geometry(&cfg.geometry);
        let cells = random_cells(&domain, 150, 5, 0.0, 3);
        let mut sim = Simulation::from_cells(cfg.clone(), 1, 0.0, cells).unwrap();
        let o = sim.observe();
        let c = sim.cells();
        let x = nodes(c, kind == GeometryKind::Periodic1d);
        let mut expected = [0u64; 9];
        for a in 0..x.len() {
            for b in a + 1..x.len() {
                let (i, j) = (a / 2, b / 2);
                let d = domain.min_image([x[a][0] - x[b][0], x[a][1] - x[b][1]]);
                if i != j && c.alive[i] && c.alive[j] && d[0] * d[0] + d[1] * d[1] < 1.0 {
                    let (k, l) = (c.clone[i] as usize, c.clone[j] as usize);
                    expected[k * 3 + l] += 1;
                    if k != l {
                        expected[l * 3 + k] += 1;
                    }
                }
            }
        }
        assert!(expected.iter().sum::<u64>() > 50, "{kind:?}: a dense enough state");
        assert_eq!(o.contacts, expected, "{kind:?}");
    }
}
