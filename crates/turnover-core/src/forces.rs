//! Forces (spec section 3): Hertz contact between nodes of different cells scaled by the pair
//! weight W_ij, the wall of the disk, and the non-linear backbone spring.

use rayon::prelude::*;

use crate::domain::{Domain, Vec2};
use crate::neighbors::NeighborList;
use crate::params::{DeadContactRule, ModelParams};
use crate::rng::{self, Purpose};

/// Nodes per parallel force task (fixed, so results never depend on thread count).
const CHUNK: usize = 512;

/// Per-cell factors entering the contact law: node weight w(g_i) and degradation scale S_i.
#[derive(Clone, Debug, Default)]
pub struct ContactFactors {
    pub weight: Vec<f64>,
    pub scale: Vec<f64>,
    /// w_i S_i: W_ij = product_i product_j under the product rule, and the wall's factor.
    pub product: Vec<f64>,
}

impl ContactFactors {
    /// W_ij = w_i w_j S_i S_j (spec 3.1), or w_i w_j min(S_i, S_j) under the "min" rule.
    #[inline]
    pub fn pair_weight(&self, i: usize, j: usize, rule: DeadContactRule) -> f64 {
        let s = match rule {
            DeadContactRule::Product => self.scale[i] * self.scale[j],
            DeadContactRule::Min => self.scale[i].min(self.scale[j]),
        };
        self.weight[i] * self.weight[j] * s
    }

    /// w_i S_i: the factor of a cell's wall force.
    #[inline]
    pub fn wall_weight(&self, i: usize) -> f64 {
        self.product[i]
    }
}

/// Hertz force magnitude K W delta^{3/2} at overlap delta > 0.
#[inline]
pub fn hertz(k: f64, w: f64, delta: f64) -> f64 {
    k * w * delta * delta.sqrt()
}

/// Backbone force f_s = K_int sgn(D) |D|^{3/2}, D = b_eq - b (spec 3.3); positive pushes the
/// nodes apart. Without `extension` a stretched backbone exerts no force.
#[inline]
pub fn backbone_force(k_int: f64, rest_length: f64, separation: f64, extension: bool) -> f64 {
    let d = rest_length - separation;
    if d >= 0.0 {
        hertz(k_int, 1.0, d)
    } else if extension {
        -hertz(k_int, 1.0, -d)
    } else {
        0.0
    }
}

/// Unit vector for two coincident nodes of different cells (spec 3.1: a random direction):
/// keyed by the two node labels so that the pair gets one direction, with opposite signs.
fn coincident_direction(seed: u64, step: u64, a: u64, b: u64, one_d: bool) -> Vec2 {
    let (lo, hi, sign) = if a < b { (a, b, 1.0) } else { (b, a, -1.0) };
    let u = rng::uniform(seed, step, Purpose::ContactDirection, lo.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ hi);
    if one_d {
        [sign * if u < 0.5 { 1.0 } else { -1.0 }, 0.0]
    } else {
        let phi = std::f64::consts::TAU * u;
        [sign * phi.cos(), sign * phi.sin()]
    }
}

/// Everything the contact kernel needs besides positions.
pub struct ContactContext<'a> {
    pub params: &'a ModelParams,
    pub domain: &'a Domain,
    pub factors: &'a ContactFactors,
    /// Stable cell ids, used only to orient coincident node pairs.
    pub ids: &'a [u64],
    pub seed: u64,
    pub step: u64,
}

/// External force (contacts + wall) on every node into `out` (len = nodes.len()).
///
/// The contact test is branch-free (a non-contact adds exactly +-0): with about ten listed
/// neighbours per node of which half touch, a branch would be mispredicted half of the time.
pub fn node_forces(ctx: &ContactContext, nodes: &[Vec2], neighbors: &NeighborList, out: &mut [Vec2]) {
    let p = ctx.params;
    let contact = 2.0 * p.node_radius;
    let k = p.hertz_stiffness;
    let k_wall = p.wall_k();
    let one_d = ctx.domain.is_1d();
    let product = p.dead_contact_rule == DeadContactRule::Product;
    let a = &ctx.factors.product;
    out.par_chunks_mut(CHUNK).enumerate().for_each(|(chunk, forces)| {
        for (offset, f_out) in forces.iter_mut().enumerate() {
            let node = chunk * CHUNK + offset;
            let i = node / 2;
            let x = nodes[node];
            let mut f = [0.0, 0.0];
            for &other in neighbors.of(node) {
                let other = other as usize;
                let y = nodes[other];
                let d = ctx.domain.min_image([x[0] - y[0], x[1] - y[1]]);
                let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
                let w = if product {
                    a[i] * a[other / 2]
                } else {
                    ctx.factors.pair_weight(i, other / 2, p.dead_contact_rule)
                };
                if r == 0.0 {
                    let label = |n: usize| 2 * ctx.ids[n / 2] + (n % 2) as u64;
                    let u = coincident_direction(ctx.seed, ctx.step, label(node), label(other), one_d);
                    let m = hertz(k, w, contact);
                    f[0] += m * u[0];
                    f[1] += m * u[1];
                    continue;
                }
                let delta = (contact - r).max(0.0);
                let m = k * w * delta * delta.sqrt() / r;
                f[0] += m * d[0];
                f[1] += m * d[1];
            }
            if let Domain::Disk { radius } = *ctx.domain {
                let rho = (x[0] * x[0] + x[1] * x[1]).sqrt();
                let delta = rho + p.node_radius - radius;
                if delta > 0.0 {
                    let m = hertz(k_wall, a[i], delta) / rho;
                    f[0] -= m * x[0];
                    f[1] -= m * x[1];
                }
            }
            *f_out = f;
        }
    });
}
