//! Overdamped equations of motion in the generalised coordinates (c, phi, b) of each cell and
//! their explicit Euler step (docs/model.md, Equations of motion): the one place where positions advance.

use std::f64::consts::PI;

use rayon::prelude::*;

use crate::domain::{Domain, Vec2};
use crate::params::{CellParams, ModelParams};

const CHUNK: usize = 512;

/// Mobilities (docs/model.md, Equations of motion): mu_par, mu_perp, mu_b and mu_phi(b).
#[derive(Clone, Copy, Debug)]
pub struct Mobility {
    pub parallel: f64,
    pub perpendicular: f64,
    pub separation: f64,
    scale: f64,
    radius2: f64,
    disk_rotational_drag: bool,
}

impl Mobility {
    /// The mobilities of `[model]`.
    pub fn new(p: &ModelParams) -> Self {
        Self::with_scale(p, p.mobility_scale)
    }

    /// The mobilities of `[model]` with mu0 = `scale` (a clone's own mobility_scale).
    pub fn with_scale(p: &ModelParams, scale: f64) -> Self {
        Mobility {
            parallel: scale * p.mobility_parallel,
            perpendicular: scale * p.mobility_perpendicular,
            separation: scale * p.mobility_separation,
            scale,
            radius2: p.node_radius * p.node_radius,
            disk_rotational_drag: p.disk_rotational_drag,
        }
    }

    /// mu_phi(b) = mu0 / (b^2/2 + R^2), or the node-only 2 mu0 / b^2.
    #[inline]
    pub fn rotation(&self, b: f64) -> f64 {
        if self.disk_rotational_drag {
            self.scale / (0.5 * b * b + self.radius2)
        } else {
            2.0 * self.scale / (b * b)
        }
    }
}

/// Time derivatives (dc/dt, dphi/dt, db/dt) of one cell from its external node forces F_P, F_N,
/// its backbone force f_s and the self-propulsion f_a p on its centre (docs/model.md, Motility):
///   F = F_P + F_N + f_a p,  tau = (b/2) e_perp . (F_P - F_N),  Q_b = (F_P - F_N) . e / 2 + f_s,
///   dc/dt = mu_par (F.e) e + mu_perp (F.e_perp) e_perp,  dphi/dt = mu_phi(b) tau,  db/dt = mu_b Q_b.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn velocities(
    m: &Mobility,
    e: Vec2,
    b: f64,
    f_p: Vec2,
    f_n: Vec2,
    f_s: f64,
    propulsion: Vec2,
    one_d: bool,
) -> (Vec2, f64, f64) {
    let n = [-e[1], e[0]];
    let mut f = [f_p[0] + f_n[0], f_p[1] + f_n[1]];
    if propulsion != [0.0, 0.0] {
        f = [f[0] + propulsion[0], f[1] + propulsion[1]];
    }
    let df = [f_p[0] - f_n[0], f_p[1] - f_n[1]];
    let q_b = 0.5 * (df[0] * e[0] + df[1] * e[1]) + f_s;
    let f_par = m.parallel * (f[0] * e[0] + f[1] * e[1]);
    if one_d {
        return ([f_par * e[0], 0.0], 0.0, m.separation * q_b);
    }
    let f_perp = m.perpendicular * (f[0] * n[0] + f[1] * n[1]);
    let torque = 0.5 * b * (n[0] * df[0] + n[1] * df[1]);
    let omega = if torque == 0.0 { 0.0 } else { m.rotation(b) * torque };
    ([f_par * e[0] + f_perp * n[0], f_par * e[1] + f_perp * n[1]], omega, m.separation * q_b)
}

/// The self-propulsion force f_a p of a cell, zero for a dead cell (docs/model.md, Motility).
#[inline]
pub fn propulsion(self_propulsion: f64, polarity: f64, alive: bool) -> Vec2 {
    if self_propulsion == 0.0 || !alive {
        return [0.0, 0.0];
    }
    let (s, c) = crate::state::sin_cos(polarity);
    [self_propulsion * c, self_propulsion * s]
}

/// Inputs of one Euler step.
pub struct StepInput<'a> {
    /// Per clone.
    pub mobility: &'a [Mobility],
    /// The cell parameters per clone (f_a).
    pub params: &'a [CellParams],
    pub clone: &'a [u32],
    pub alive: &'a [bool],
    /// theta_i per cell.
    pub polarity: &'a [f64],
    pub domain: &'a Domain,
    pub dt: f64,
    /// e_i of every cell at the start of the step.
    pub axis: &'a [Vec2],
    /// External force per node (2 per cell).
    pub node_force: &'a [Vec2],
    /// f_s per cell.
    pub backbone: &'a [f64],
}

/// Advance (c, phi, b) of every cell by one Euler step. `displacement` receives, per cell, an
/// upper bound of how far either node moved: |dc| + |db|/2 + (b'/2)|dphi|.
pub fn euler_step(
    inp: &StepInput,
    center: &mut [Vec2],
    angle: &mut [f64],
    separation: &mut [f64],
    displacement: &mut [f64],
) {
    let one_d = inp.domain.is_1d();
    center
        .par_chunks_mut(CHUNK)
        .zip(angle.par_chunks_mut(CHUNK))
        .zip(separation.par_chunks_mut(CHUNK))
        .zip(displacement.par_chunks_mut(CHUNK))
        .enumerate()
        .for_each(|(chunk, (((c, phi), b), disp))| {
            for k in 0..c.len() {
                let i = chunk * CHUNK + k;
                let e = inp.axis[i];
                let clone = inp.clone[i] as usize;
                let (v, omega, vb) = velocities(
                    &inp.mobility[clone],
                    e,
                    b[k],
                    inp.node_force[2 * i],
                    inp.node_force[2 * i + 1],
                    inp.backbone[i],
                    propulsion(inp.params[clone].self_propulsion, inp.polarity[i], inp.alive[i]),
                    one_d,
                );
                let dc = [inp.dt * v[0], inp.dt * v[1]];
                let dphi = inp.dt * omega;
                let db = inp.dt * vb;
                c[k] = inp.domain.wrap([c[k][0] + dc[0], c[k][1] + dc[1]]);
                let mut new_b = b[k] + db;
                let mut new_phi = phi[k] + dphi;
                if new_b < 0.0 {
                    // b >= 0: the same configuration with the node labels swapped
                    new_b = -new_b;
                    new_phi += PI;
                }
                if one_d {
                    new_phi = if (new_phi.cos()) >= 0.0 { 0.0 } else { PI };
                } else if new_phi > PI {
                    new_phi -= 2.0 * PI;
                } else if new_phi <= -PI {
                    new_phi += 2.0 * PI;
                }
                phi[k] = new_phi;
                b[k] = new_b;
                disp[k] = (dc[0] * dc[0] + dc[1] * dc[1]).sqrt() + 0.5 * db.abs() + 0.5 * new_b * dphi.abs();
            }
        });
}

/// Rotational diffusion of the polarity of alive cells, d theta = sqrt(2 D_r dt) xi with xi
/// standard normal keyed by (seed, step, cell id), wrapped into [-pi, pi) (docs/model.md,
/// Motility), with D_r of each clone's `params`.
pub fn diffuse_polarity(params: &[CellParams], dt: f64, seed: u64, step: u64, cells: &mut crate::state::Cells) {
    if params.iter().all(|p| p.rotational_diffusion == 0.0) {
        return;
    }
    let amplitude: Vec<f64> = params.iter().map(|p| (2.0 * p.rotational_diffusion * dt).sqrt()).collect();
    let (clone, alive, id) = (&cells.clone, &cells.alive, &cells.id);
    cells.polarity.par_chunks_mut(CHUNK).enumerate().for_each(|(chunk, theta)| {
        for (k, t) in theta.iter_mut().enumerate() {
            let i = chunk * CHUNK + k;
            let a = amplitude[clone[i] as usize];
            if a == 0.0 || !alive[i] {
                continue;
            }
            let mut next = *t + a * crate::rng::normal(seed, step, crate::rng::Purpose::PolarityNoise, id[i]);
            if !(-PI..PI).contains(&next) {
                next = (next + PI).rem_euclid(2.0 * PI) - PI;
            }
            *t = next;
        }
    });
}
