//! Clones as cell types (docs/model.md, Cell types and Motility): self-propulsion, rotational
//! diffusion, passive cells, the fill by region and the per-clone parameters' validation.

mod common;

use std::f64::consts::PI;

use common::*;
use turnover_core::{Config, Simulation};

fn from_toml(text: &str) -> Config {
    Config::from_toml(text, "test").unwrap()
}

const TWO_D: &str = "[geometry]\nkind = \"periodic-2d\"\nsize = [60.0, 60.0]\n";

/// An isolated cell with f_a > 0 and D_r = 0 moves in a straight line: with p at angle a to the
/// backbone e, dc/dt = mu_par f_a cos(a) e + mu_perp f_a sin(a) e_perp (docs/model.md, Motility),
/// mu_par = mu0 mobility_parallel and mu_perp = mu0 mobility_perpendicular of the clone's mu0.
#[test]
fn an_isolated_motile_cell_moves_at_the_speed_its_mobility_gives() {
    let text = format!(
        "dt = 0.001\n{TWO_D}[[clones]]\nname = \"M\"\ndegradation_factor = 0.0\nself_propulsion = 0.4\n\
         mobility_scale = 1.5\n[model]\nlifecycle = false\ndisk_rotational_drag = false\nmobility_parallel = 0.8\n\
         mobility_perpendicular = 0.2\n"
    );
    let cfg = from_toml(&text);
    let (phi, theta) = (0.3, 1.2); // backbone and polarity angles
    let mut c = cell(0, [30.0, 30.0], phi, 1.0, 0.5);
    c.polarity = theta;
    let mut sim = Simulation::from_cells(cfg, 1, 0.0, vec![c]).unwrap();
    let steps = 2000;
    sim.advance(steps).unwrap();
    let a = theta - phi;
    let (mu_par, mu_perp) = (1.5 * 0.8, 1.5 * 0.2);
    let (v_e, v_n) = (mu_par * 0.4 * a.cos(), mu_perp * 0.4 * a.sin());
    let v = [v_e * phi.cos() - v_n * phi.sin(), v_e * phi.sin() + v_n * phi.cos()];
    let t = steps as f64 * 0.001;
    let moved = sim.cells().center[0];
    for k in 0..2 {
        let expected = 30.0 + v[k] * t;
        assert!((moved[k] - expected).abs() < 1e-9, "axis {k}: {} against {expected}", moved[k]);
    }
    // no torque: the backbone keeps its angle, and the polarity is fixed at D_r = 0
    assert!((sim.cells().angle[0] - phi).abs() < 1e-12);
    assert_eq!(sim.cells().polarity[0], theta);
    let o = sim.observe();
    assert!((o.speed[0] - (v[0].hypot(v[1]))).abs() < 1e-12, "observed speed {}", o.speed[0]);
    assert!((o.polarity[0][0] - theta.cos()).abs() < 1e-15);
}

/// With D_r > 0, theta performs a random walk: <cos(theta(t) - theta(0))> = exp(-D_r t).
/// 2000 independent cells give a standard error of at most sqrt(1/2 / 2000) = 0.016 at
/// t = 2 (var cos <= 1/2); the tolerance is 4 standard errors.
#[test]
fn the_polarity_decorrelates_as_exp_of_minus_d_r_t() {
    let d_r: f64 = 0.5;
    let text = format!(
        "dt = 0.002\n[geometry]\nkind = \"periodic-2d\"\nsize = [200.0, 200.0]\n[[clones]]\nname = \"M\"\n\
         degradation_factor = 0.0\nrotational_diffusion = {d_r}\n[model]\nlifecycle = false\n\
         disk_rotational_drag = false\n"
    );
    let cfg = from_toml(&text);
    let cells: Vec<_> = (0..2000)
        .map(|k| {
            let mut c = cell(k, [4.0 * (k % 50) as f64 + 1.0, 4.0 * (k / 50) as f64 + 1.0], 0.0, 0.0, 0.0);
            c.polarity = 0.1 * (k % 7) as f64;
            c
        })
        .collect();
    let start: Vec<f64> = cells.iter().map(|c| c.polarity).collect();
    let mut sim = Simulation::from_cells(cfg, 5, 0.0, cells).unwrap();
    for t in [1.0, 2.0] {
        sim.advance(500).unwrap();
        let mean = sim.cells().polarity.iter().zip(&start).map(|(a, b)| (a - b).cos()).sum::<f64>() / 2000.0;
        let expected = (-d_r * t).exp();
        assert!((mean - expected).abs() < 4.0 * (0.5f64 / 2000.0).sqrt(), "t = {t}: {mean} against {expected}");
    }
    assert!(sim.cells().polarity.iter().all(|t| (-PI..PI).contains(t)));
}

/// A passive clone (growth_rate = 0, death_rate = 0) placed by region never grows, divides or
/// dies while a competing clone turns over next to it; the fill places round(density x area)
/// cells in each region.
#[test]
fn passive_cells_keep_their_ids_and_regions_get_their_counts() {
    let text = "dt = 0.002\n[geometry]\nkind = \"disk\"\nradius = 15.0\n\
        [[clones]]\nname = \"A\"\ndegradation_factor = 0.0\n\
        [[clones]]\nname = \"P\"\ndegradation_factor = 0.0\ngrowth_rate = 0.0\ndeath_rate = 0.0\n\
        [run]\nequilibration_time = 300.0\n\
        [[init.regions]]\nshape = { kind = \"disk\", radius = 10.0 }\ndensity = 0.1\n\
        [[init.regions]]\nshape = { kind = \"annulus\", inner_radius = 11.0, outer_radius = 15.0 }\nclone = \"P\"\n\
        density = 0.3\ngrowth_progress = 0.5\n";
    let cfg = from_toml(text);
    let mut sim = Simulation::new(cfg, 9).unwrap();
    let c = sim.cells();
    let inner = (0.1 * PI * 100.0f64).round() as usize;
    let outer = (0.3 * PI * (225.0 - 121.0f64)).round() as usize;
    assert_eq!(c.len(), inner + outer);
    let radius = |i: usize| c.center[i][0].hypot(c.center[i][1]);
    assert!((0..inner).all(|i| radius(i) < 10.0 && c.clone[i] == 0), "competing cells in the inner disk");
    assert!((inner..c.len()).all(|i| (11.0..15.0).contains(&radius(i)) && c.clone[i] == 1));
    assert!((inner..c.len()).all(|i| c.growth_progress[i] == 0.5));
    let passive: Vec<u64> = (inner..c.len()).map(|i| c.id[i]).collect();
    sim.advance(150_000).unwrap(); // 300 time units: about 3 lifetimes of the competing clone
    let c = sim.cells();
    let mut still: Vec<u64> = (0..c.len()).filter(|&i| c.clone[i] == 1).map(|i| c.id[i]).collect();
    still.sort_unstable();
    assert_eq!(still, passive, "no passive cell died, divided or was born");
    assert!((0..c.len()).filter(|&i| c.clone[i] == 1).all(|i| c.alive[i] && c.growth_progress[i] == 0.5));
    let turned_over = (0..c.len()).filter(|&i| c.clone[i] == 0).all(|i| c.id[i] >= (inner + outer) as u64);
    assert!(turned_over, "every competing cell of the fill has been replaced");
}

fn error(text: &str) -> String {
    Config::from_toml(text, "bad.toml").unwrap_err().to_string()
}

#[test]
fn a_clones_own_parameters_are_validated_like_the_models() {
    let clone = "[[clones]]\nname = \"A\"\ndegradation_factor = 0.0\n";
    assert_eq!(
        error(&format!("{clone}death_rate = -0.1\n")),
        "clones[0].death_rate: got -0.1; must be a finite number >= 0"
    );
    assert_eq!(
        error(&format!("{clone}[[clones]]\nname = \"B\"\ndegradation_factor = 1.0\ngrowth_rate_noise = 1.0\n")),
        "clones[1].growth_rate_noise: got 1; must lie in [0, 1)"
    );
    assert!(error(&format!("{clone}death_rte = 0.1\n")).starts_with("clones[0].death_rte: unknown field"));
    assert!(error(&format!("{clone}growth_rate = 0.0\ndeath_rate = 0.0\n")).contains("every clone is passive"));
    let region = "[[init.regions]]\nshape = { kind = \"rest\" }\ndensity = 0.1\nclone = \"Q\"\n";
    assert_eq!(error(&format!("{clone}{region}")), "init.regions[0].clone: \"Q\" is not a clone (the clones are A)");
    let outside = "[[init.regions]]\nshape = { kind = \"disk\", radius = 30.0 }\ndensity = 0.1\n";
    assert!(error(&format!("{clone}{outside}")).starts_with("init.regions[0].shape: must lie inside the domain"));
    // omitted values follow [model], including a [model] value set after the clone was written
    let cfg = from_toml(&format!("{clone}mobility_scale = 2.0\n[model]\ndeath_rate = 0.02\n"));
    let p = cfg.clone_params()[0];
    assert_eq!((p.death_rate, p.mobility_scale, p.growth_rate), (0.02, 2.0, 0.1));
    assert!(!cfg.to_toml().contains("clones]]\nname = \"A\"\ndegradation_factor = 0.0\ndeath_rate"));
}
