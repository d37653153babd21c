//! Overdamped equations of motion in the generalised coordinates (c, phi, b) of each cell and
//! their explicit Euler step (docs/model.md, Equations of motion): the one place where positions advance.

use std::f64::consts::PI;

use rayon::prelude::*;

use crate::domain::{Domain, Vec2};
use crate::params::ModelParams;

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
    pub fn new(p: &ModelParams) -> Self {
        Mobility {
            parallel: p.mobility_scale * p.mobility_parallel,
            perpendicular: p.mobility_scale * p.mobility_perpendicular,
            separation: p.mobility_scale * p.mobility_separation,
            scale: p.mobility_scale,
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

/// Time derivatives (dc/dt, dphi/dt, db/dt) of one cell from its external node forces F_P, F_N
/// and backbone force f_s:
///   F = F_P + F_N,  tau = (b/2) e_perp . (F_P - F_N),  Q_b = (F_P - F_N) . e / 2 + f_s,
///   dc/dt = mu_par (F.e) e + mu_perp (F.e_perp) e_perp,  dphi/dt = mu_phi(b) tau,  db/dt = mu_b Q_b.
#[inline]
pub fn velocities(m: &Mobility, e: Vec2, b: f64, f_p: Vec2, f_n: Vec2, f_s: f64, one_d: bool) -> (Vec2, f64, f64) {
    let n = [-e[1], e[0]];
    let f = [f_p[0] + f_n[0], f_p[1] + f_n[1]];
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

/// Inputs of one Euler step.
pub struct StepInput<'a> {
    pub mobility: Mobility,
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
                let (v, omega, vb) = velocities(
                    &inp.mobility,
                    e,
                    b[k],
                    inp.node_force[2 * i],
                    inp.node_force[2 * i + 1],
                    inp.backbone[i],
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
