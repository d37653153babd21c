//! Shared test helpers: configs, hand-built cells, and the slow, obviously correct reference
//! path of the forces and of one step (all pairs, no neighbour list, no parallelism), which the
//! fast engine must match.
#![allow(dead_code)]

use turnover_core::domain::{Domain, Vec2};
use turnover_core::lifecycle::{degradation_scale, growth_regulation, node_weight};
use turnover_core::params::{CloneSpec, Config, DeadContactRule, Geometry};
use turnover_core::{Cell, Cells};

/// The three kinds of geometry, for tests that loop over them with one size number each.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GeometryKind {
    Periodic1d,
    Periodic2d,
    Disk,
}

pub fn config(kind: GeometryKind, size: f64, clones: &[f64]) -> Config {
    let geometry = match kind {
        GeometryKind::Periodic1d => Geometry::Periodic1d { length: size },
        GeometryKind::Periodic2d => Geometry::Periodic2d { size: [size, size] },
        GeometryKind::Disk => Geometry::Disk { radius: size },
    };
    let clones = clones.iter().enumerate().map(|(k, &e)| CloneSpec::new(format!("c{k}"), e)).collect();
    // the tests count steps at the reference's dt = 1e-3 (the default is 2e-3, decision 0012)
    Config { geometry, clones, dt: 1e-3, ..Config::default() }
}

pub fn cell(id: u64, center: Vec2, angle: f64, separation: f64, g: f64) -> Cell {
    Cell {
        id,
        parent: -1,
        clone: 0,
        center,
        angle,
        separation,
        growth_progress: g,
        growth_rate: 0.0,
        alive: true,
        death_time: f64::NAN,
        scheduled_death: 0.0,
        polarity: 0.0,
    }
}

/// A dense random configuration (overlapping cells, some dead) from a simple LCG.
pub fn random_cells(domain: &Domain, n: usize, seed: u64, time: f64, n_clones: u32) -> Vec<Cell> {
    let mut s = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    let mut u = move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|k| {
            let center = match *domain {
                Domain::Periodic1D { length } => [u() * length, 0.0],
                Domain::Periodic2D { size } => [u() * size[0], u() * size[1]],
                Domain::Disk { radius } => {
                    let (r, t) = ((radius - 0.3) * u().sqrt(), std::f64::consts::TAU * u());
                    [r * t.cos(), r * t.sin()]
                }
            };
            let angle = if domain.is_1d() {
                if u() < 0.5 {
                    0.0
                } else {
                    std::f64::consts::PI
                }
            } else {
                std::f64::consts::TAU * u() - std::f64::consts::PI
            };
            let g = 0.98 * u();
            let b = (g + 0.2 * (u() - 0.5)).max(0.0);
            let mut c = cell(k as u64, center, angle, b, g);
            c.clone = (u() * n_clones as f64) as u32 % n_clones;
            if u() < 0.2 {
                c.alive = false;
                c.death_time = time - 9.0 * u();
            }
            c
        })
        .collect()
}

pub fn nodes(cells: &Cells, one_d: bool) -> Vec<Vec2> {
    (0..cells.len()).flat_map(|i| cells.nodes_of(i, one_d)).collect()
}

/// Reference external node forces and backbone forces: every pair of nodes of different cells,
/// straight from docs/model.md, Contact force to Dead-cell softening (either dead_contact_rule,
/// either degrade_backbone).
pub fn reference_forces(cfg: &Config, cells: &Cells, time: f64) -> (Vec<Vec2>, Vec<f64>) {
    let m = &cfg.model;
    let domain = Domain::from_geometry(&cfg.geometry);
    let one_d = domain.is_1d();
    let x = nodes(cells, one_d);
    let n = cells.len();
    let w: Vec<f64> = (0..n).map(|i| node_weight(cells.growth_progress[i], m.node_weight_at_birth)).collect();
    let s: Vec<f64> = (0..n)
        .map(|i| {
            if cells.alive[i] {
                1.0
            } else {
                let e = cfg.clones[cells.clone[i] as usize].degradation_factor;
                degradation_scale(e, (time - cells.death_time[i]) / m.degradation_time)
            }
        })
        .collect();
    let mut f = vec![[0.0, 0.0]; 2 * n];
    for a in 0..2 * n {
        for b in 0..2 * n {
            if a / 2 == b / 2 {
                continue;
            }
            let d = domain.min_image([x[a][0] - x[b][0], x[a][1] - x[b][1]]);
            let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
            let delta = 2.0 * m.node_radius - r;
            if delta > 0.0 && r > 0.0 {
                let dead = match m.dead_contact_rule {
                    DeadContactRule::Product => s[a / 2] * s[b / 2],
                    DeadContactRule::Min => s[a / 2].min(s[b / 2]),
                };
                let mag = m.hertz_stiffness * w[a / 2] * w[b / 2] * dead * delta.powf(1.5);
                f[a][0] += mag * d[0] / r;
                f[a][1] += mag * d[1] / r;
            }
        }
        if let Domain::Disk { radius } = domain {
            let rho = (x[a][0].powi(2) + x[a][1].powi(2)).sqrt();
            let delta = rho + m.node_radius - radius;
            if delta > 0.0 {
                let mag = m.wall_k() * w[a / 2] * s[a / 2] * delta.powf(1.5);
                f[a][0] -= mag * x[a][0] / rho;
                f[a][1] -= mag * x[a][1] / rho;
            }
        }
    }
    let k_int = m.internal_hardness_factor * m.hertz_stiffness;
    let fs = (0..n)
        .map(|i| {
            let d = 2.0 * m.node_radius * cells.growth_progress[i] - cells.separation[i];
            let f_s = k_int * d.signum() * d.abs().powf(1.5);
            // Backbone spring: a dead cell's own spring softens with S only under degrade_backbone.
            if m.degrade_backbone {
                f_s * s[i]
            } else {
                f_s
            }
        })
        .collect();
    (f, fs)
}

/// One reference step with death_rate = 0 (so no random numbers): Euler move of (c, phi, b),
/// growth, division, removal, in the order of docs/model.md, Order of operations per step.
pub fn reference_step(cfg: &Config, cells: &mut Cells, next_id: &mut u64, time: f64) {
    let m = &cfg.model;
    let domain = Domain::from_geometry(&cfg.geometry);
    let one_d = domain.is_1d();
    let dt = cfg.dt;
    let (f, fs) = reference_forces(cfg, cells, time);
    for i in 0..cells.len() {
        let (fp, fn_) = (f[2 * i], f[2 * i + 1]);
        let phi = cells.angle[i];
        let e = if one_d { [phi.cos().signum(), 0.0] } else { [phi.cos(), phi.sin()] };
        let en = [-e[1], e[0]];
        let b = cells.separation[i];
        let ft = [fp[0] + fn_[0], fp[1] + fn_[1]];
        let df = [fp[0] - fn_[0], fp[1] - fn_[1]];
        let par = 0.5 * (ft[0] * e[0] + ft[1] * e[1]);
        let perp = if one_d { 0.0 } else { 0.5 * (ft[0] * en[0] + ft[1] * en[1]) };
        let c = cells.center[i];
        cells.center[i] =
            domain.wrap([c[0] + dt * (par * e[0] + perp * en[0]), c[1] + dt * (par * e[1] + perp * en[1])]);
        let torque = 0.5 * b * (en[0] * df[0] + en[1] * df[1]);
        let mut new_phi = if one_d { phi } else { phi + dt * torque / (0.5 * b * b + 0.25) };
        let mut new_b = b + dt * 2.0 * (0.5 * (df[0] * e[0] + df[1] * e[1]) + fs[i]);
        if new_b < 0.0 {
            new_b = -new_b;
            new_phi += std::f64::consts::PI;
        }
        if one_d {
            new_phi = if new_phi.cos() >= 0.0 { 0.0 } else { std::f64::consts::PI };
        } else {
            new_phi = (new_phi + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
        }
        cells.angle[i] = new_phi;
        cells.separation[i] = new_b;
        if cells.alive[i] {
            cells.growth_progress[i] +=
                dt * m.growth_rate * growth_regulation(fs[i], m.stall_force, m.growth_steepness);
        }
    }
    let t_next = time + dt;
    for i in 0..cells.len() {
        if cells.alive[i] && cells.growth_progress[i] >= 1.0 {
            let mother = cells.get(i);
            let nodes = cells.nodes_of(i, one_d);
            for (k, x) in nodes.into_iter().enumerate() {
                let mut d = mother.clone();
                d.id = *next_id;
                *next_id += 1;
                d.parent = mother.id as i64;
                d.center = domain.wrap(x);
                d.separation = 0.0;
                d.growth_progress = mother.growth_progress - 1.0;
                d.scheduled_death = f64::INFINITY;
                if k == 0 {
                    cells.set(i, d);
                } else {
                    cells.push(d);
                }
            }
        }
    }
    let keep: Vec<bool> = (0..cells.len())
        .map(|i| cells.alive[i] || t_next - cells.death_time[i] < m.degradation_time - 0.5 * dt)
        .collect();
    cells.retain(&keep);
}

pub fn max_abs_diff(a: &[Vec2], b: &[Vec2]) -> f64 {
    a.iter().zip(b).map(|(p, q)| (p[0] - q[0]).abs().max((p[1] - q[1]).abs())).fold(0.0, f64::max)
}
