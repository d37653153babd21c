//! Forces (docs/model.md, Contact force, Wall, Backbone spring): Hertz contact between nodes of different cells scaled by the
//! pair weight W_ij, the wall of the disk, and the non-linear backbone spring.
//!
//! The contact law is written once (`pair_magnitude`, `wall_magnitude`). The kernel that applies
//! it to the neighbour list has a portable evaluation and, on x86-64 CPUs with AVX2 (chosen at
//! run time), a vector one (module `avx2`) that transcribes `pair_magnitude` operation by
//! operation; both give the same bits (decision 0013). Each node's force is the sum of its
//! pair forces in ascending neighbour order; a listed pair out of contact adds exactly zero, so
//! the sum does not depend on when the list was built (decision 0004) nor on the thread count.

use rayon::prelude::*;

use crate::domain::{min_image_1, Domain, Vec2};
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
    /// w_i S_i per node (two entries per cell): W_ab = node_product\[a\] node_product\[b\] under the
    /// product rule, and the factor of a node's wall force.
    pub node_product: Vec<f64>,
}

impl ContactFactors {
    /// Resize to n cells.
    pub fn resize(&mut self, n: usize) {
        self.weight.resize(n, 0.0);
        self.scale.resize(n, 0.0);
        self.node_product.resize(2 * n, 0.0);
    }

    /// W_ab of nodes a and b = w_i w_j S_i S_j (docs/model.md, Contact), or w_i w_j
    /// min(S_i, S_j) under the "min" rule.
    #[inline]
    pub fn pair_weight(&self, a: usize, b: usize, rule: DeadContactRule) -> f64 {
        match rule {
            DeadContactRule::Product => self.node_product[a] * self.node_product[b],
            DeadContactRule::Min => {
                let (i, j) = (a / 2, b / 2);
                self.weight[i] * self.weight[j] * self.scale[i].min(self.scale[j])
            }
        }
    }
}

/// Hertz force magnitude K W delta^{3/2} at overlap delta > 0.
#[inline]
pub fn hertz(k: f64, w: f64, delta: f64) -> f64 {
    k * w * delta * delta.sqrt()
}

/// The contact law of one pair at squared distance r2 > 0: the force on a from b is m d, with
/// m = K W delta^{3/2} / r, delta = max(2R - r, 0), r = |d|; exactly 0 out of contact. The
/// AVX2 kernel (`avx2::chunk`) repeats these operations in this order, four pairs at a time.
#[inline(always)]
pub fn pair_magnitude(k: f64, w: f64, contact: f64, r2: f64) -> f64 {
    let r = r2.sqrt();
    let delta = (contact - r).max(0.0);
    k * w * delta * delta.sqrt() / r
}

/// |F| of the wall of the disk on a node at distance rho from the centre: K_wall w S
/// delta^{3/2}, delta = rho + R - R_c, directed to the centre; 0 inside.
#[inline(always)]
pub fn wall_magnitude(k_wall: f64, w: f64, node_radius: f64, radius: f64, rho: f64) -> f64 {
    let delta = rho + node_radius - radius;
    if delta > 0.0 {
        hertz(k_wall, w, delta)
    } else {
        0.0
    }
}

/// Backbone force f_s = K_int sgn(D) |D|^{3/2}, D = b_eq - b (docs/model.md, Backbone); positive
/// pushes the nodes apart. Without `extension` a stretched backbone exerts no force.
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

/// Unit vector for two coincident nodes of different cells (docs/model.md, Contact: a random
/// direction): keyed by the two node labels so that the pair gets one direction, with opposite
/// signs.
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

/// Which evaluation of the kernel runs; both give the same bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KernelPath {
    /// Scalar code for any CPU.
    Portable,
    /// Four pairs per instruction (x86-64 with AVX2).
    Avx2,
}

impl KernelPath {
    /// The fastest path this CPU supports.
    pub fn detect() -> KernelPath {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            return KernelPath::Avx2;
        }
        KernelPath::Portable
    }

    /// Whether this CPU can run the path.
    pub fn is_supported(self) -> bool {
        match self {
            KernelPath::Portable => true,
            KernelPath::Avx2 => Self::detect() == KernelPath::Avx2,
        }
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
    pub path: KernelPath,
}

/// The geometry as the kernel sees it: periods per axis (0 = open) and the wall.
#[derive(Clone, Copy)]
struct Space {
    period: Vec2,
    /// Disk radius; the wall acts only if `WALL`.
    radius: f64,
    /// Whether one shift by a period is the minimum image of any two nodes: |d| < 3L/2, which
    /// holds for L >= 4 because nodes lie within a backbone of the box.
    one_shift: bool,
}

impl Space {
    fn of(domain: &Domain) -> Space {
        let radius = if let Domain::Disk { radius } = *domain { radius } else { 0.0 };
        let period = domain.periods();
        Space { period, radius, one_shift: period.iter().all(|&l| l == 0.0 || l >= 4.0) }
    }

    /// Minimum image with the axes' periodicity fixed at compile time.
    #[inline(always)]
    fn image<const PX: bool, const PY: bool>(&self, d: Vec2) -> Vec2 {
        [
            if PX { self.image_1(d[0], self.period[0]) } else { d[0] },
            if PY { self.image_1(d[1], self.period[1]) } else { d[1] },
        ]
    }

    /// `min_image_1` without branches where one shift suffices (the same value, up to the sign
    /// of a zero, which no sum can tell).
    #[inline(always)]
    fn image_1(&self, d: f64, period: f64) -> f64 {
        if !self.one_shift {
            return min_image_1(d, period);
        }
        let half = 0.5 * period;
        let above = if d > half { period } else { 0.0 };
        let below = if d < -half { period } else { 0.0 };
        d - above + below
    }
}

/// Constants of the force law.
#[derive(Clone, Copy)]
struct Law {
    k: f64,
    contact: f64,
    k_wall: f64,
    node_radius: f64,
}

/// External force (contacts + wall) on every node into `out` (len = nodes.len()).
pub fn node_forces(ctx: &ContactContext, nodes: &[Vec2], neighbors: &NeighborList, out: &mut [Vec2]) {
    let p = ctx.params;
    let law =
        Law { k: p.hertz_stiffness, contact: 2.0 * p.node_radius, k_wall: p.wall_k(), node_radius: p.node_radius };
    let space = Space::of(ctx.domain);
    let vector = ctx.path == KernelPath::Avx2 && ctx.path.is_supported();
    let job = Job { ctx, law, space, nodes, neighbors };
    out.par_chunks_mut(CHUNK).enumerate().for_each(|(chunk, forces)| {
        let first = chunk * CHUNK;
        match *ctx.domain {
            Domain::Periodic1D { .. } => run::<true, false, false>(&job, first, forces, vector),
            Domain::Periodic2D { .. } => run::<true, true, false>(&job, first, forces, vector),
            Domain::Disk { .. } => run::<false, false, true>(&job, first, forces, vector),
        }
    });
}

/// What every part of the kernel reads.
struct Job<'a> {
    ctx: &'a ContactContext<'a>,
    law: Law,
    space: Space,
    nodes: &'a [Vec2],
    neighbors: &'a NeighborList,
}

/// Forces of nodes first .. first + out.len() on the chosen evaluation.
#[inline(always)]
fn run<const PX: bool, const PY: bool, const WALL: bool>(job: &Job, first: usize, out: &mut [Vec2], vector: bool) {
    #[cfg(target_arch = "x86_64")]
    if vector {
        // SAFETY: `vector` implies that this CPU has AVX2 (checked in `node_forces`).
        unsafe { avx2::chunk::<PX, PY, WALL>(job, first, out) };
        return;
    }
    let _ = vector;
    chunk::<PX, PY, WALL>(job, first, out);
}

/// Forces of nodes first .. first + out.len(), one scalar pair at a time.
#[inline(always)]
fn chunk<const PX: bool, const PY: bool, const WALL: bool>(job: &Job, first: usize, out: &mut [Vec2]) {
    for (offset, f_out) in out.iter_mut().enumerate() {
        let a = first + offset;
        let mut f = [0.0, 0.0];
        for &b in job.neighbors.of(a) {
            let p = pair_force::<PX, PY>(job, a, b as usize);
            f[0] += p[0];
            f[1] += p[1];
        }
        *f_out = finish::<WALL>(job, a, f);
    }
}

/// The force on node a from node b.
#[inline(always)]
fn pair_force<const PX: bool, const PY: bool>(job: &Job, a: usize, b: usize) -> Vec2 {
    let (ctx, law) = (job.ctx, &job.law);
    let (x, y) = (job.nodes[a], job.nodes[b]);
    let d = job.space.image::<PX, PY>([x[0] - y[0], x[1] - y[1]]);
    let r2 = d[0] * d[0] + d[1] * d[1];
    let w = ctx.factors.pair_weight(a, b, ctx.params.dead_contact_rule);
    if r2 == 0.0 {
        return coincident_force(ctx, law, a, b, w);
    }
    let m = pair_magnitude(law.k, w, law.contact, r2);
    [m * d[0], m * d[1]]
}

/// The force on node a from node b at the same position: K W (2R)^{3/2} along a random
/// direction.
#[cold]
fn coincident_force(ctx: &ContactContext, law: &Law, a: usize, b: usize, w: f64) -> Vec2 {
    let label = |n: usize| 2 * ctx.ids[n / 2] + (n % 2) as u64;
    let u = coincident_direction(ctx.seed, ctx.step, label(a), label(b), ctx.domain.is_1d());
    let m = hertz(law.k, w, law.contact);
    [m * u[0], m * u[1]]
}

/// The contact sum f of node a plus its wall force.
#[inline(always)]
fn finish<const WALL: bool>(job: &Job, a: usize, mut f: Vec2) -> Vec2 {
    let (ctx, law, space, x) = (job.ctx, &job.law, &job.space, job.nodes[a]);
    if WALL {
        let rho = (x[0] * x[0] + x[1] * x[1]).sqrt();
        let magnitude = wall_magnitude(law.k_wall, ctx.factors.node_product[a], law.node_radius, space.radius, rho);
        if magnitude != 0.0 {
            let m = magnitude / rho;
            f[0] -= m * x[0];
            f[1] -= m * x[1];
        }
    }
    f
}

/// One contacting pair, as `for_each_contact` reports it.
pub struct Contact {
    pub a: usize,
    pub b: usize,
    /// x_a - x_b, minimum image.
    pub d: Vec2,
    pub r2: f64,
    /// m of `pair_magnitude` (force on a = m d); 0 for coincident nodes, whose direction is
    /// random and whose virial r F is 0.
    pub magnitude: f64,
}

/// Every listed pair in contact (r < 2R), each once (a < b), in ascending order: the same law
/// as the step, for the observables (virial, contacts).
pub fn for_each_contact(
    ctx: &ContactContext,
    nodes: &[Vec2],
    neighbors: &NeighborList,
    mut visit: impl FnMut(Contact),
) {
    let p = ctx.params;
    let contact = 2.0 * p.node_radius;
    for a in 0..nodes.len() {
        for &b in neighbors.of(a) {
            let b = b as usize;
            if b < a {
                continue;
            }
            let (x, y) = (nodes[a], nodes[b]);
            let d = ctx.domain.min_image([x[0] - y[0], x[1] - y[1]]);
            let r2 = d[0] * d[0] + d[1] * d[1];
            if r2 >= contact * contact {
                continue;
            }
            let magnitude = if r2 == 0.0 {
                0.0
            } else {
                pair_magnitude(p.hertz_stiffness, ctx.factors.pair_weight(a, b, p.dead_contact_rule), contact, r2)
            };
            visit(Contact { a, b, d, r2, magnitude });
        }
    }
}

/// |F_wall| on node a at x and its distance rho from the centre (F_wall = -|F| x / rho); 0
/// outside a disk.
pub fn wall_force(ctx: &ContactContext, x: Vec2, a: usize) -> (f64, f64) {
    let Domain::Disk { radius } = *ctx.domain else { return (0.0, 0.0) };
    let p = ctx.params;
    let rho = (x[0] * x[0] + x[1] * x[1]).sqrt();
    (wall_magnitude(p.wall_k(), ctx.factors.node_product[a], p.node_radius, radius, rho), rho)
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    //! The kernel with four listed pairs of a node per AVX2 instruction: the IEEE operations of
    //! `pair_magnitude` in its order (no fused multiply-add), and the four pair forces added to
    //! the node's sum one by one in list order, so the result has the bits of `chunk`.

    use std::arch::x86_64::*;

    use super::{finish, pair_force, DeadContactRule, Job, Vec2};

    /// Forces of nodes first .. first + out.len().
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn chunk<const PX: bool, const PY: bool, const WALL: bool>(
        job: &Job,
        first: usize,
        out: &mut [Vec2],
    ) {
        let (factors, nodes) = (&job.ctx.factors, job.nodes);
        // the list's entries are below its node count (`NeighborList::build`), which makes
        // every load in `quads` in bounds
        assert!(factors.node_product.len() == nodes.len() && job.neighbors.node_count() == nodes.len());
        assert!(2 * factors.weight.len() == nodes.len() && 2 * factors.scale.len() == nodes.len());
        if !job.space.one_shift {
            return super::chunk::<PX, PY, WALL>(job, first, out);
        }
        // the rule as a compile-time parameter, so that each rule's quad loop has no branch on it
        match job.ctx.params.dead_contact_rule {
            DeadContactRule::Product => quads::<PX, PY, WALL, false>(job, first, out),
            DeadContactRule::Min => quads::<PX, PY, WALL, true>(job, first, out),
        }
    }

    /// `chunk` with the pair weight of the "min" rule (MIN) or of the "product" rule.
    ///
    /// # Safety
    /// The CPU must support AVX2, and `chunk`'s assertions must hold.
    #[target_feature(enable = "avx2")]
    unsafe fn quads<const PX: bool, const PY: bool, const WALL: bool, const MIN: bool>(
        job: &Job,
        first: usize,
        out: &mut [Vec2],
    ) {
        let (ctx, law, space, nodes, neighbors) = (job.ctx, &job.law, &job.space, job.nodes, job.neighbors);
        let weight = &ctx.factors.node_product;
        let (cell_weight, cell_scale) = (&ctx.factors.weight, &ctx.factors.scale);
        let base = nodes.as_ptr() as *const f64;
        let k = _mm256_set1_pd(law.k);
        let contact = _mm256_set1_pd(law.contact);
        let zero = _mm256_setzero_pd();
        let (lx, hx) = (_mm256_set1_pd(space.period[0]), _mm256_set1_pd(0.5 * space.period[0]));
        let (ly, hy) = (_mm256_set1_pd(space.period[1]), _mm256_set1_pd(0.5 * space.period[1]));
        for (offset, f_out) in out.iter_mut().enumerate() {
            let a = first + offset;
            let x = nodes[a];
            let (xa, ya) = (_mm256_set1_pd(x[0]), _mm256_set1_pd(x[1]));
            let wa = _mm256_set1_pd(weight[a]);
            let (wa_cell, sa) =
                if MIN { (_mm256_set1_pd(cell_weight[a / 2]), _mm256_set1_pd(cell_scale[a / 2])) } else { (wa, wa) };
            let mut f = _mm_setzero_pd();
            for q in neighbors.of(a).chunks(4) {
                if q.len() <= 2 {
                    // one or two pairs left: cheaper in scalar code, with the same bits
                    for &b in q {
                        let p = pair_force::<PX, PY>(job, a, b as usize);
                        f = _mm_add_pd(f, _mm_loadu_pd(p.as_ptr()));
                    }
                    continue;
                }
                // a partial quad repeats its first pair in the unused lanes, which are not added
                let j = |l: usize| *q.get(l).unwrap_or(&q[0]) as usize;
                let (j0, j1, j2, j3) = (j(0), j(1), j(2), j(3));
                let lo = _mm256_insertf128_pd::<1>(
                    _mm256_castpd128_pd256(_mm_loadu_pd(base.add(2 * j0))),
                    _mm_loadu_pd(base.add(2 * j2)),
                ); // x0 y0 x2 y2
                let hi = _mm256_insertf128_pd::<1>(
                    _mm256_castpd128_pd256(_mm_loadu_pd(base.add(2 * j1))),
                    _mm_loadu_pd(base.add(2 * j3)),
                ); // x1 y1 x3 y3
                let mut dx = _mm256_sub_pd(xa, _mm256_unpacklo_pd(lo, hi)); // lanes: pairs 0 1 2 3
                let mut dy = _mm256_sub_pd(ya, _mm256_unpackhi_pd(lo, hi));
                if PX {
                    dx = image(dx, lx, hx, zero);
                }
                if PY {
                    dy = image(dy, ly, hy, zero);
                }
                let r2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
                if _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_EQ_OQ>(r2, zero)) != 0 {
                    // coincident nodes (rare): their random direction is drawn by the scalar code
                    let mut acc = [0.0; 2];
                    _mm_storeu_pd(acc.as_mut_ptr(), f);
                    for &b in q {
                        let p = pair_force::<PX, PY>(job, a, b as usize);
                        acc = [acc[0] + p[0], acc[1] + p[1]];
                    }
                    f = _mm_loadu_pd(acc.as_ptr());
                    continue;
                }
                let w = if MIN {
                    // `pair_weight`'s (w_i w_j) min(S_i, S_j); minpd equals f64::min on the
                    // finite scales
                    let cells = [j0 / 2, j1 / 2, j2 / 2, j3 / 2];
                    let (wb, sb) = (gather(cell_weight, cells), gather(cell_scale, cells));
                    _mm256_mul_pd(_mm256_mul_pd(wa_cell, wb), _mm256_min_pd(sa, sb))
                } else {
                    _mm256_mul_pd(wa, gather(weight, [j0, j1, j2, j3]))
                };
                // `pair_magnitude` with that w, operation by operation
                let r = _mm256_sqrt_pd(r2);
                let delta = _mm256_max_pd(_mm256_sub_pd(contact, r), zero);
                let kwd = _mm256_mul_pd(_mm256_mul_pd(k, w), delta);
                let m = _mm256_div_pd(_mm256_mul_pd(kwd, _mm256_sqrt_pd(delta)), r);
                let (fx, fy) = (_mm256_mul_pd(m, dx), _mm256_mul_pd(m, dy));
                // (fx, fy) of each pair as one 128-bit value, added in list order
                let even = _mm256_unpacklo_pd(fx, fy); // pairs 0 and 2
                let odd = _mm256_unpackhi_pd(fx, fy); // pairs 1 and 3
                f = _mm_add_pd(f, _mm256_castpd256_pd128(even));
                if q.len() > 1 {
                    f = _mm_add_pd(f, _mm256_castpd256_pd128(odd));
                }
                if q.len() > 2 {
                    f = _mm_add_pd(f, _mm256_extractf128_pd::<1>(even));
                }
                if q.len() > 3 {
                    f = _mm_add_pd(f, _mm256_extractf128_pd::<1>(odd));
                }
            }
            let mut sum = [0.0; 2];
            _mm_storeu_pd(sum.as_mut_ptr(), f);
            *f_out = finish::<WALL>(job, a, sum);
        }
    }

    /// values[i] for the four indices, lane l holding index l.
    ///
    /// # Safety
    /// Every index must be below values.len().
    #[target_feature(enable = "avx2")]
    #[inline]
    unsafe fn gather(values: &[f64], i: [usize; 4]) -> __m256d {
        _mm256_set_pd(
            *values.get_unchecked(i[3]),
            *values.get_unchecked(i[2]),
            *values.get_unchecked(i[1]),
            *values.get_unchecked(i[0]),
        )
    }

    /// `Space::image_1` of four separations: d - L where d > L/2, d + L where d < -L/2.
    #[target_feature(enable = "avx2")]
    #[inline]
    unsafe fn image(d: __m256d, l: __m256d, half: __m256d, zero: __m256d) -> __m256d {
        let above = _mm256_and_pd(_mm256_cmp_pd::<_CMP_GT_OQ>(d, half), l);
        let below = _mm256_and_pd(_mm256_cmp_pd::<_CMP_LT_OQ>(d, _mm256_sub_pd(zero, half)), l);
        _mm256_add_pd(_mm256_sub_pd(d, above), below)
    }
}
