//! Reductions of the current state to what the paper measures (docs/output.md, observables.nc): counts per
//! clone, backbone-force pressure, virial tensors, the wall's force, and per equal-area annulus
//! of the disk the area-weighted counts, virial and nematic order.
//!
//! Quantities are returned as sums (not ratios) wherever an ensemble average would want to
//! combine them before dividing.

use crate::domain::{Domain, Vec2};
use crate::forces::{self, ContactContext};
use crate::integrate::{self, Mobility};
use crate::neighbors::NeighborList;
use crate::params::{CellParams, Config};
use crate::shape::{cell_area, cell_area_within};
use crate::state::{sin_cos, Cells};

pub type Tensor = [[f64; 2]; 2];

#[derive(Clone, Debug, PartialEq)]
pub struct Observation {
    pub time: f64,
    /// Per clone.
    pub alive: Vec<u64>,
    pub dead: Vec<u64>,
    /// Alive plus dead with S >= effective_removal_threshold.
    pub interacting: Vec<u64>,
    /// Sum of F_int over the alive cells of each clone.
    pub backbone_force_alive: Vec<f64>,
    /// Sum of F_int over the dead cells of each clone.
    pub backbone_force_dead: Vec<f64>,
    /// Sum over contacting node pairs (each once) of r_ab ⊗ F_ab (F on a from b, r = x_a - x_b).
    pub virial_contact: Tensor,
    /// Sum over cells of b f_s e ⊗ e.
    pub virial_backbone: Tensor,
    /// Sum over nodes of x ⊗ F_wall (disk; zero otherwise).
    pub virial_wall: Tensor,
    /// Sum over nodes of |F_wall| (disk; zero otherwise).
    pub wall_force: f64,
    /// Sum over the alive cells of each clone of the centre speed |dc/dt| (docs/model.md,
    /// Equations of motion and Motility).
    pub speed: Vec<f64>,
    /// Sum over the alive cells of each clone of the polarity p = (cos theta, sin theta); its
    /// length over the count is the polar order.
    pub polarity: Vec<Vec2>,
    /// Contacting node pairs (each once) between two alive cells, by clone: entry
    /// `k * n_clones + l` counts the pairs of a clone-k node and a clone-l node, symmetric.
    pub contacts: Vec<u64>,
    /// Equal-area annuli (disk only).
    pub annuli: Option<Annuli>,
}

/// Per annulus k (rows) and clone (columns, row-major), sums of area weights w_ik.
#[derive(Clone, Debug, PartialEq)]
pub struct Annuli {
    /// r_k = R sqrt(k / n_a), k = 0..n_a, R = observe.annulus_radius (default the wall's R_c);
    /// the last annulus extends past r_{n_a} = R.
    pub edges: Vec<f64>,
    pub alive: Vec<f64>,
    pub dead: Vec<f64>,
    /// Sum of w_ik v_i, v_i the cell's virial share: half of r·F of each of its contacts plus b f_s.
    pub virial: Vec<f64>,
    /// Sum of w_ik F_int,i over alive cells.
    pub backbone_force_alive: Vec<f64>,
    /// Sum of w_ik phi_i, phi_i = 2 (r̂_i · e_i)^2 - 1, and the sum of w_ik over all cells.
    pub nematic: Vec<f64>,
    pub weight: Vec<f64>,
}

/// Everything `collect` reads; forces and the neighbour list must be those of this state.
pub struct ObserveInput<'a> {
    pub config: &'a Config,
    /// The step's contact kernel context (domain, factors): the observables use its force law.
    pub contact: ContactContext<'a>,
    pub time: f64,
    pub cells: &'a Cells,
    pub nodes: &'a [Vec2],
    pub axis: &'a [Vec2],
    pub neighbors: &'a NeighborList,
    pub backbone: &'a [f64],
    /// External force per node (2 per cell), for the velocities.
    pub node_force: &'a [Vec2],
    /// Per clone.
    pub mobility: &'a [Mobility],
    /// The cell parameters per clone (f_a).
    pub params: &'a [CellParams],
}

pub fn collect(inp: &ObserveInput) -> Observation {
    let m = &inp.config.model;
    let n_clones = inp.config.clones.len();
    let c = inp.cells;
    let mut o = Observation {
        time: inp.time,
        alive: vec![0; n_clones],
        dead: vec![0; n_clones],
        interacting: vec![0; n_clones],
        backbone_force_alive: vec![0.0; n_clones],
        backbone_force_dead: vec![0.0; n_clones],
        virial_contact: [[0.0; 2]; 2],
        virial_backbone: [[0.0; 2]; 2],
        virial_wall: [[0.0; 2]; 2],
        wall_force: 0.0,
        speed: vec![0.0; n_clones],
        polarity: vec![[0.0; 2]; n_clones],
        contacts: vec![0; n_clones * n_clones],
        annuli: None,
    };
    let one_d = inp.contact.domain.is_1d();
    for i in 0..c.len() {
        let k = c.clone[i] as usize;
        if c.alive[i] {
            o.alive[k] += 1;
            o.interacting[k] += 1;
            o.backbone_force_alive[k] += inp.backbone[i];
            let propulsion = integrate::propulsion(inp.params[k].self_propulsion, c.polarity[i], true);
            let (f_p, f_n) = (inp.node_force[2 * i], inp.node_force[2 * i + 1]);
            let (v, _, _) = integrate::velocities(
                &inp.mobility[k],
                inp.axis[i],
                c.separation[i],
                f_p,
                f_n,
                inp.backbone[i],
                propulsion,
                one_d,
            );
            o.speed[k] += (v[0] * v[0] + v[1] * v[1]).sqrt();
            let (sin, cos) = sin_cos(c.polarity[i]);
            o.polarity[k] = [o.polarity[k][0] + cos, o.polarity[k][1] + sin];
        } else {
            o.dead[k] += 1;
            o.backbone_force_dead[k] += inp.backbone[i];
            if inp.contact.factors.scale[i] >= m.effective_removal_threshold {
                o.interacting[k] += 1;
            }
        }
        let (e, bf) = (inp.axis[i], c.separation[i] * inp.backbone[i]);
        add_outer(&mut o.virial_backbone, e, e, bf);
    }
    // per-cell virial shares, for the annuli
    let mut share: Vec<f64> = (0..c.len()).map(|i| c.separation[i] * inp.backbone[i]).collect();
    forces::for_each_contact(&inp.contact, inp.nodes, inp.neighbors, |p| {
        let (i, j) = (p.a / 2, p.b / 2);
        if c.alive[i] && c.alive[j] {
            let (k, l) = (c.clone[i] as usize, c.clone[j] as usize);
            o.contacts[k * n_clones + l] += 1;
            if k != l {
                o.contacts[l * n_clones + k] += 1;
            }
        }
        add_outer(&mut o.virial_contact, p.d, p.d, p.magnitude);
        share[i] += 0.5 * p.magnitude * p.r2;
        share[j] += 0.5 * p.magnitude * p.r2;
    });
    if let Domain::Disk { radius } = *inp.contact.domain {
        for (a, &x) in inp.nodes.iter().enumerate() {
            let (magnitude, rho) = forces::wall_force(&inp.contact, x, a);
            if magnitude > 0.0 {
                o.wall_force += magnitude;
                add_outer(&mut o.virial_wall, x, x, -magnitude / rho);
            }
        }
        o.annuli = Some(annuli(inp, radius, &share));
    }
    o
}

fn add_outer(t: &mut Tensor, u: Vec2, v: Vec2, s: f64) {
    for p in 0..2 {
        for q in 0..2 {
            t[p][q] += s * u[p] * v[q];
        }
    }
}

/// Equal-area annulus edges r_k = R_c sqrt(k / n), k = 0..n.
pub fn annulus_edges(radius: f64, n: usize) -> Vec<f64> {
    (0..=n).map(|k| radius * (k as f64 / n as f64).sqrt()).collect()
}

/// Area weights of cell i in each annulus; they sum to 1 when the last annulus is open-ended
/// (the wall's annuli: cell parts pressed past R_c count in the last), and to the share of the
/// cell within the last edge otherwise (annuli of a colony inside passive tissue, `observe.annulus_radius`).
pub fn area_weights(p: Vec2, n: Vec2, node_radius: f64, edges: &[f64], open_ended: bool, out: &mut [f64]) {
    let b = ((p[0] - n[0]).powi(2) + (p[1] - n[1]).powi(2)).sqrt();
    let full = cell_area(node_radius, b);
    let dist = |x: Vec2| (x[0] * x[0] + x[1] * x[1]).sqrt();
    let (near, far) = (dist(p).min(dist(n)) - node_radius, dist(p).max(dist(n)) + node_radius);
    let within = |rho: f64| {
        if rho <= near.max(0.0) {
            0.0
        } else if rho >= far {
            full
        } else {
            cell_area_within(p, n, node_radius, rho)
        }
    };
    let count = out.len();
    let mut below = 0.0;
    for (k, w) in out.iter_mut().enumerate() {
        let upto = if k + 1 == count && open_ended { full } else { within(edges[k + 1]) };
        *w = (upto - below) / full;
        below = upto;
    }
}

/// The annuli of the wall (radius R_c), or of `observe.annulus_radius` when given.
fn annuli(inp: &ObserveInput, wall: f64, share: &[f64]) -> Annuli {
    let n_a = inp.config.observe.annulus_count;
    let n_clones = inp.config.clones.len();
    let c = inp.cells;
    let radius = inp.config.observe.annulus_radius.unwrap_or(wall);
    let open_ended = inp.config.observe.annulus_radius.is_none();
    let edges = annulus_edges(radius, n_a);
    let mut out = Annuli {
        edges: edges.clone(),
        alive: vec![0.0; n_a * n_clones],
        dead: vec![0.0; n_a * n_clones],
        virial: vec![0.0; n_a],
        backbone_force_alive: vec![0.0; n_a],
        nematic: vec![0.0; n_a],
        weight: vec![0.0; n_a],
    };
    let mut w = vec![0.0; n_a];
    for i in 0..c.len() {
        area_weights(inp.nodes[2 * i], inp.nodes[2 * i + 1], inp.config.model.node_radius, &edges, open_ended, &mut w);
        let center = c.center[i];
        let rho = (center[0] * center[0] + center[1] * center[1]).sqrt();
        let e = inp.axis[i];
        let phi = if rho > 0.0 {
            let cos = (center[0] * e[0] + center[1] * e[1]) / rho;
            2.0 * cos * cos - 1.0
        } else {
            0.0
        };
        let k_clone = c.clone[i] as usize;
        for (k, &wk) in w.iter().enumerate() {
            if wk == 0.0 {
                continue;
            }
            if c.alive[i] {
                out.alive[k * n_clones + k_clone] += wk;
                out.backbone_force_alive[k] += wk * inp.backbone[i];
            } else {
                out.dead[k * n_clones + k_clone] += wk;
            }
            out.virial[k] += wk * share[i];
            out.nematic[k] += wk * phi;
            out.weight[k] += wk;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn annuli_have_equal_areas_and_cover_the_disk() {
        let edges = annulus_edges(25.0, 10);
        let area = |k: usize| std::f64::consts::PI * (edges[k + 1].powi(2) - edges[k].powi(2));
        for k in 0..10 {
            assert!((area(k) - std::f64::consts::PI * 625.0 / 10.0).abs() < 1e-9);
        }
        assert_eq!(edges[0], 0.0);
        assert_eq!(edges[10], 25.0);
        assert!((edges[9] - 23.717).abs() < 1e-3, "the paper's outermost annulus [23.72, 25]");
    }

    #[test]
    fn area_weights_sum_to_one_and_follow_the_cell() {
        let edges = annulus_edges(25.0, 10);
        let mut w = vec![0.0; 10];
        // a cell straddling the edge r_9 = 23.717, partly past the wall
        area_weights([23.6, 0.0], [24.9, 0.4], 0.5, &edges, true, &mut w);
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert!(w[8] > 0.0 && w[9] > w[8]);
        assert!(w[..8].iter().all(|&x| x == 0.0));
        // a round cell deep inside annulus 0
        area_weights([1.0, 1.0], [1.0, 1.0], 0.5, &edges, true, &mut w);
        assert_eq!(w[0], 1.0);
        // closed at the last edge: a cell wholly outside counts nowhere, one across it in part
        area_weights([26.0, 0.0], [26.5, 0.0], 0.5, &edges, false, &mut w);
        assert!(w.iter().all(|&x| x == 0.0));
        area_weights([24.8, 0.0], [25.2, 0.0], 0.5, &edges, false, &mut w);
        assert!(w[9] > 0.3 && w[9] < 0.7, "about half inside: {}", w[9]);
    }
}
