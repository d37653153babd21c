//! Whole steps: the engine against the reference step, thread-count and checkpoint
//! bit-identity, division continuity (docs/model.md, Contact force), blow-up detection, the
//! label symmetry of neutral pairs.

mod common;

use common::*;
use turnover_core::domain::Domain;
use turnover_core::params::DeadContactRule;
use turnover_core::{checkpoint, Simulation};

#[test]
fn engine_steps_match_the_reference_step_with_lifecycle() {
    // degrade_backbone = true only in the box: the dead cells' springs are geometry-blind.
    for (geometry, size, n, degrade_backbone) in [
        (GeometryKind::Periodic2d, 10.0, 110, false),
        (GeometryKind::Periodic2d, 10.0, 110, true),
        (GeometryKind::Disk, 6.0, 90, false),
        (GeometryKind::Periodic1d, 50.0, 45, false),
    ] {
        let what = format!("{geometry:?}, degrade_backbone = {degrade_backbone}");
        let mut cfg = config(geometry, size, &[-2.0, 5.0]);
        cfg.model.degrade_backbone = degrade_backbone;
        cfg.model.death_rate = 0.0; // the reference draws no random numbers
        cfg.model.growth_rate = 20.0; // fast growth: divisions happen within the test
        cfg.dt = 2e-4;
        let cfg = cfg.resolve().unwrap();
        let domain = Domain::from_geometry(&cfg.geometry);
        let cells = random_cells(&domain, n, 5, 0.0, 2);
        let mut sim = Simulation::from_cells(cfg.clone(), 3, 0.0, cells).unwrap();
        let mut reference = sim.cells().clone();
        let mut next_id = n as u64;
        for step in 0..400 {
            reference_step(&cfg, &mut reference, &mut next_id, step as f64 * cfg.dt);
        }
        sim.advance(400).unwrap();
        let c = sim.cells();
        assert_eq!(c.id, reference.id, "{what}: same cells (births and removals)");
        assert!(c.id.len() > n, "{what}: divisions happened");
        assert!(reference.alive.iter().filter(|a| !**a).count() < n / 5, "{what}: removals happened");
        let dc = max_abs_diff(&c.center, &reference.center);
        assert!(dc < 1e-9, "{what}: centres differ by {dc}");
        for i in 0..c.len() {
            assert!((c.separation[i] - reference.separation[i]).abs() < 1e-9);
            assert!((c.growth_progress[i] - reference.growth_progress[i]).abs() < 1e-9);
            let da = (c.angle[i] - reference.angle[i] + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            assert!(da.abs() < 1e-7, "{what}: angle of cell {i} differs by {da}");
        }
    }
}

/// Bit-identical cell tables (NaN death times compare equal), with a short message if not.
fn assert_same_cells(a: &turnover_core::Cells, b: &turnover_core::Cells) {
    assert_eq!(a.id, b.id, "cell ids differ");
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let first = |x: &[u64], y: &[u64]| x.iter().zip(y).position(|(p, q)| p != q);
    for (name, x, y) in [
        ("separation", &a.separation, &b.separation),
        ("angle", &a.angle, &b.angle),
        ("growth_progress", &a.growth_progress, &b.growth_progress),
        ("death_time", &a.death_time, &b.death_time),
    ] {
        assert_eq!(first(&bits(x), &bits(y)), None, "{name} differs");
    }
    let flat = |c: &turnover_core::Cells| c.center.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(first(&flat(a), &flat(b)), None, "center differs");
    assert_eq!(a.clone, b.clone);
    assert_eq!(a.alive, b.alive);
}

fn busy_simulation(threads: usize) -> Simulation {
    let mut cfg = config(GeometryKind::Periodic2d, 12.0, &[0.0, 20.0]);
    cfg.threads = threads;
    cfg.run.equilibration_time = 5.0;
    cfg.model.death_rate = 0.2; // many deaths and divisions in a short test
    cfg.model.growth_rate = 1.0;
    cfg.init.density = 0.3;
    Simulation::new(cfg, 42).unwrap()
}

#[test]
fn one_and_two_threads_are_bit_identical() {
    let mut a = busy_simulation(1);
    let mut b = busy_simulation(2);
    a.advance(8000).unwrap();
    b.advance(8000).unwrap();
    assert!(a.cells().len() > 100);
    assert!(a.cells().alive.iter().any(|x| !x), "dead cells present");
    assert_same_cells(a.cells(), b.cells());
}

#[test]
fn checkpoint_resume_is_bit_identical() {
    let mut straight = busy_simulation(1);
    straight.advance(6000).unwrap();
    let mut first = busy_simulation(1);
    first.advance(3000).unwrap();
    let bytes = checkpoint::encode(&first);
    drop(first);
    let mut resumed = checkpoint::decode(&bytes).unwrap();
    resumed.advance(3000).unwrap();
    assert_eq!(straight.time(), resumed.time());
    assert_same_cells(straight.cells(), resumed.cells());
}

#[test]
fn corrupted_checkpoints_are_refused_with_reasons() {
    let sim = busy_simulation(1);
    let good = checkpoint::encode(&sim);
    let msg = |b: &[u8]| checkpoint::decode(b).err().expect("must fail").to_string();
    assert!(msg(&good[..good.len() / 2]).contains("truncated"));
    assert!(msg(&good[..10]).contains("truncated"));
    assert!(msg(b"hello world, not a checkpoint").contains("not a turnover checkpoint"));
    let mut flipped = good.clone();
    flipped[good.len() / 3] ^= 0x10;
    assert!(msg(&flipped).contains("corrupted"));
    let mut other = good.clone();
    other[8] = 99;
    assert!(msg(&other).contains("schema version 99"));
    let mut longer = good.clone();
    longer.push(0);
    assert!(msg(&longer).contains("trailing"));
    assert!(checkpoint::decode(&good).is_ok());
}

/// A checkpoint of schema version 1 (written by the engine before the polarity existed, by
/// this config and seed at step 2500) still loads, and holds the very cells this engine
/// computes for that step; only the polarity is new.
#[test]
fn a_version_1_checkpoint_loads_with_the_same_cells() {
    let text = "dt = 0.002\n[geometry]\nkind = \"periodic-2d\"\nsize = [8.0, 8.0]\n[[clones]]\nname = \"A\"\n\
                degradation_factor = 2.0\n[[clones]]\nname = \"B\"\ndegradation_factor = -2.0\n[run]\n\
                equilibration_time = 10.0\n";
    let mut fresh = Simulation::new(turnover_core::Config::from_toml(text, "v1").unwrap(), 11).unwrap();
    fresh.advance(2500).unwrap();
    let old = checkpoint::decode(include_bytes!("data/checkpoint-v1.ckpt")).expect("version 1 is read");
    assert_eq!(old.step_count(), 2500);
    assert_eq!(old.time(), fresh.time());
    assert_same_cells(old.cells(), fresh.cells());
    // daughters inherit the polarity; a version-1 cell gets the fill's draw for its id instead
    assert!(old.cells().polarity.iter().all(|t| (-std::f64::consts::PI..std::f64::consts::PI).contains(t)));
    assert!(old.cells().len() > 6, "divisions happened");
}

/// docs/model.md, Division: across a division the force on a neighbour's node and the sister-sister force equal
/// the values before it (to O(dt)); with node weight w = 1 the neighbour's force would double.
#[test]
fn forces_are_continuous_across_division() {
    for (w0, expected_ratio) in [(0.5, 1.0), (1.0, 2.0)] {
        let mut cfg = config(GeometryKind::Periodic2d, 10.0, &[0.0]);
        cfg.dt = 1e-6;
        cfg.run.final_time = 1.0; // within the clock's 2^32 steps at this dt
        cfg.model.node_weight_at_birth = w0;
        cfg.model.death_rate = 0.0;
        cfg.model.growth_rate = 1.0;
        let cfg = cfg.resolve().unwrap();
        // mother along x, compressed (b = 0.9 < b_eq = 1); neighbour touching node P from the right
        let mother = cell(0, [5.0, 5.0], 0.0, 0.9, 1.0 - 1e-9);
        let neighbour = cell(1, [5.45 + 0.9, 5.0], std::f64::consts::FRAC_PI_2, 0.0, 0.5);
        let mut sim = Simulation::from_cells(cfg, 1, 0.0, vec![mother, neighbour]).unwrap();
        let before = sim.forces();
        sim.advance(1).unwrap();
        assert_eq!(sim.cells().len(), 3, "the mother divided");
        let after = sim.forces();
        let neighbour_index = sim.cells().id.iter().position(|&id| id == 1).unwrap();
        let f_before = before.node_forces[1][0][0];
        let f_after = after.node_forces[neighbour_index][0][0];
        assert!(f_before > 1.0);
        assert!((f_after / f_before - expected_ratio).abs() < 1e-3, "w0 = {w0}: {f_before} -> {f_after}");
        if w0 == 0.5 {
            // sister-sister push on daughter P (nodes at the mother's P) equals the old backbone force
            let p = sim.cells().id.iter().position(|&id| id == 2).unwrap();
            let push = after.node_forces[p][0][0] + after.node_forces[p][1][0];
            // each of daughter P's two nodes feels both neighbour nodes: -f_after each
            let on_p_from_neighbour = -2.0 * f_after;
            let sister = push - on_p_from_neighbour;
            assert!((sister / before.backbone_force[0] - 1.0).abs() < 1e-3, "{sister} vs {}", before.backbone_force[0]);
        }
    }
}

#[test]
fn blow_up_names_step_cell_and_cause() {
    let mut cfg = config(GeometryKind::Periodic2d, 10.0, &[0.0]);
    cfg.dt = 0.05;
    let cfg = cfg.resolve().unwrap();
    // two cells almost on top of each other: a huge Hertz force and a huge first step
    let cells = vec![cell(0, [5.0, 5.0], 0.0, 0.0, 1.0), cell(1, [5.05, 5.0], 0.0, 0.0, 1.0)];
    let mut sim = Simulation::from_cells(cfg, 1, 0.0, cells).unwrap();
    let err = sim.advance(10).unwrap_err().to_string();
    assert!(err.contains("step 0") && err.contains("cell id") && err.contains("dt = 0.05"), "{err}");
}

#[test]
fn one_dimensional_runs_stay_on_the_line() {
    let mut cfg = config(GeometryKind::Periodic1d, 60.0, &[0.0, 5.0]);
    cfg.run.equilibration_time = 30.0;
    cfg.model.growth_rate = 1.0;
    cfg.model.death_rate = 0.05;
    let mut sim = Simulation::new(cfg, 9).unwrap();
    sim.advance(30_000).unwrap();
    let c = sim.cells();
    assert!(c.len() > 40);
    assert!(c.center.iter().all(|x| x[1] == 0.0));
    assert!(c.angle.iter().all(|&a| a == 0.0 || a == std::f64::consts::PI));
}

/// Constant death rate after a restart from a state, with the run's own seed: the surviving
/// fraction over 9 time units is e^{-9 k} (memoryless), not biased by the cells' birth draws.
#[test]
fn restart_from_state_keeps_the_death_rate() {
    let mut cfg = config(GeometryKind::Periodic1d, 1000.0, &[0.0]);
    cfg.model.growth_rate = 0.0;
    cfg.model.death_rate = 0.05;
    cfg.run.equilibration_time = 0.0;
    cfg.init.density = 0.5;
    let mut sim = Simulation::new(cfg.clone(), 7).unwrap();
    sim.advance(20_000).unwrap();
    let c = sim.cells();
    let alive_ids: Vec<u64> = (0..c.len()).filter(|&i| c.alive[i]).map(|i| c.id[i]).collect();
    let cells: Vec<_> = (0..c.len()).map(|i| c.get(i)).collect();
    let mut restarted = Simulation::from_cells(cfg, 7, sim.time(), cells).unwrap();
    restarted.advance(9_000).unwrap();
    let r = restarted.cells();
    let survivors =
        alive_ids.iter().filter(|id| r.id.iter().position(|x| x == *id).is_some_and(|i| r.alive[i])).count();
    let n = alive_ids.len() as f64;
    let p = (-9.0f64 * 0.05).exp();
    let sigma = (n * p * (1.0 - p)).sqrt();
    assert!(n > 150.0);
    assert!((survivors as f64 - n * p).abs() < 4.0 * sigma, "{survivors} of {n} survived, expected {}", n * p);
}

#[test]
fn runaway_population_is_stopped_with_a_clear_error() {
    let mut cfg = config(GeometryKind::Periodic2d, 10.0, &[0.0]);
    cfg.run.max_cells = 30;
    cfg.run.equilibration_time = 0.0;
    cfg.model.growth_rate = 2.0;
    let mut sim = Simulation::new(cfg, 1).unwrap();
    let err = sim.advance(20_000).unwrap_err().to_string();
    assert!(err.contains("run.max_cells = 30") && err.contains("step "), "{err}");
    assert!(sim.cells().len() > 30);
}

/// A neutral pair (two clones with the same parameters) is the drift control of every
/// competition study, which reads its N_H / N^t against exactly 1/2: that needs the dynamics to
/// see a clone only through its parameters. Swapping the labels of every cell must give the very
/// same trajectory, bit for bit, with the labels swapped (births, deaths and degradation included).
#[test]
fn neutral_pairs_do_not_depend_on_the_labels() {
    // The model variants of the paper-scale studies (docs/validation.md) each run a neutral pair.
    for (rule, degrade_backbone) in
        [(DeadContactRule::Product, false), (DeadContactRule::Min, false), (DeadContactRule::Product, true)]
    {
        let mut cfg = config(GeometryKind::Periodic2d, 12.0, &[2.0, 2.0]);
        cfg.model.death_rate = 0.2;
        cfg.model.growth_rate = 1.0;
        cfg.model.dead_contact_rule = rule;
        cfg.model.degrade_backbone = degrade_backbone;
        let cfg = cfg.resolve().unwrap();
        let domain = Domain::from_geometry(&cfg.geometry);
        let cells = random_cells(&domain, 160, 3, 0.0, 2);
        let swapped: Vec<_> = cells
            .iter()
            .cloned()
            .map(|mut c| {
                c.clone = 1 - c.clone;
                c
            })
            .collect();
        let mut a = Simulation::from_cells(cfg.clone(), 7, 0.0, cells).unwrap();
        let mut b = Simulation::from_cells(cfg, 7, 0.0, swapped).unwrap();
        a.advance(6000).unwrap();
        b.advance(6000).unwrap();
        let (ca, cb) = (a.cells(), b.cells());
        assert!(ca.id.iter().filter(|&&id| id >= 160).count() > 40, "divisions happened");
        assert!(ca.alive.iter().any(|x| !x), "dead cells present");
        assert!(ca.clone.contains(&0) && ca.clone.contains(&1), "both clones present");
        let unswapped = {
            let mut c = cb.clone();
            c.clone.iter_mut().for_each(|k| *k = 1 - *k);
            c
        };
        assert_same_cells(ca, &unswapped);
    }
}
