//! The cell cycle as functions of the model (docs/model.md: Contact force, Growth, Death, Degradation): node weight w(g), growth
//! regulation G(F), degradation scale S(E, g_deg) and effective degradation rate k_deg(E),
//! with the two errata of the paper corrected (docs/model.md, Degradation); and the events of
//! the cell cycle at the end of a step: growth, death, division, removal, relabelling.

use rayon::prelude::*;

use crate::domain::Domain;
use crate::params::{CellParams, Config, DivisionPolarity, InitProtocol};
use crate::rng::{self, Purpose};
use crate::state::{Cell, Cells};

/// Node weight ("softness factor") w(g) = w0 + (1 - w0) g, docs/model.md, Contact force \[PROPOSED\]. With w0 = 1/2 a
/// dividing cell's neighbours and its two daughters feel continuous forces (docs/model.md, Contact force).
#[inline]
pub fn node_weight(g: f64, weight_at_birth: f64) -> f64 {
    weight_at_birth + (1.0 - weight_at_birth) * g
}

/// G(F) = 1/2 [1 - erf(lambda (F / F_stall - 1))], paper Eq. (2); G(F_stall) = 1/2.
#[inline]
pub fn growth_regulation(force: f64, stall_force: f64, steepness: f64) -> f64 {
    0.5 * (1.0 - libm::erf(steepness * (force / stall_force - 1.0)))
}

/// S(E, g) = (e^{-E g} - e^{-E}) / (1 - e^{-E}) for g = g_deg in [0, 1], docs/model.md
/// (Degradation): the paper's Eq. (3) prints the denominator 1 + e^{-E}, which does not reach 0
/// at g = 1 (erratum). Limits: S(0, g) = 1 - g; E = -inf: 1 for g < 1; E = +inf: 0 from the
/// moment of death (g = 0 included: "instant loss of all structure at death", paper l.141).
pub fn degradation_scale(e: f64, g: f64) -> f64 {
    Degradation::new(e).scale(g)
}

/// S(E, .) of one degradation factor E, with what does not depend on g computed once (the
/// step evaluates it for every dead cell).
#[derive(Clone, Copy, Debug)]
pub struct Degradation {
    e: f64,
    /// e^E - 1, the denominator of the form used for |E| < 700.
    denominator: f64,
}

impl Degradation {
    pub fn new(e: f64) -> Self {
        Degradation { e, denominator: e.exp_m1() }
    }

    /// S(E, g).
    #[inline]
    pub fn scale(&self, g: f64) -> f64 {
        let e = self.e;
        if e == f64::INFINITY {
            return 0.0;
        }
        if g <= 0.0 {
            return 1.0;
        }
        if g >= 1.0 {
            return 0.0;
        }
        if e == f64::NEG_INFINITY {
            1.0
        } else if e.abs() < 1e-8 {
            1.0 - g
        } else if e < 700.0 {
            // (e^{E(1-g)} - 1) / (e^E - 1): the same formula, free of cancellation for small |E|
            (e * (1.0 - g)).exp_m1() / self.denominator
        } else {
            ((-e * g).exp() - (-e).exp()) / -(-e).exp_m1()
        }
    }
}

/// k_deg(E) = -E / (T_deg ln(s + (1 - s) e^{-E})), docs/model.md (Degradation) with threshold s = 0.1: the inverse
/// time from death to S = s. The paper's Eq. (4) lacks the minus sign (erratum: it would be
/// negative for every E != 0). Limits: 1/((1 - s) T_deg) at E = 0, 1/T_deg at E = -inf,
/// +inf at E = +inf.
pub fn degradation_rate(e: f64, degradation_time: f64, threshold: f64) -> f64 {
    let s = threshold;
    if e == f64::INFINITY {
        return f64::INFINITY;
    }
    if e == f64::NEG_INFINITY {
        return 1.0 / degradation_time;
    }
    if e.abs() < 1e-8 {
        return 1.0 / ((1.0 - s) * degradation_time);
    }
    // ln(s + (1 - s) e^{-E}), written so that it neither overflows (E << 0) nor cancels (E ~ 0)
    let log_term = if e > -30.0 { ((1.0 - s) * (-e).exp_m1()).ln_1p() } else { -e + ((1.0 - s) + s * e.exp()).ln() };
    -e / (degradation_time * log_term)
}

/// The random draws of the cell cycle, each keyed by (seed, purpose, cell id) (decision 0003): a
/// cell's draws do not depend on anything else that happens in the run. Rates are those of the
/// cell's clone (`params`, by clone index).
#[derive(Clone, Copy)]
pub(crate) struct Draws<'a> {
    pub config: &'a Config,
    pub params: &'a [CellParams],
    /// The competing (not passive) clones, by index: the labels a random draw can give.
    pub competing: &'a [u32],
    pub seed: u64,
}

impl Draws<'_> {
    /// A clone index, uniform over the competing clones.
    pub fn random_clone(&self, purpose: Purpose, id: u64) -> u32 {
        let n = self.competing.len();
        self.competing[((rng::uniform(self.seed, 0, purpose, id) * n as f64) as usize).min(n - 1)]
    }

    /// gamma_i of a newborn of `clone`: growth_rate (1 + noise u), u uniform in [-1, 1].
    pub fn newborn_growth_rate(&self, id: u64, clone: u32) -> f64 {
        let p = &self.params[clone as usize];
        if p.growth_rate_noise == 0.0 {
            return p.growth_rate;
        }
        p.growth_rate * (1.0 + p.growth_rate_noise * (2.0 * rng::uniform(self.seed, 0, Purpose::GrowthRate, id) - 1.0))
    }

    /// Constant death rate k_death as an exponential lifetime drawn at birth: the first step
    /// end at or after it is the death step, which has the per-step probability 1 - e^{-k dt}.
    pub fn lifetime_end(&self, id: u64, birth: f64, clone: u32) -> f64 {
        let k = self.params[clone as usize].death_rate;
        if k == 0.0 {
            return f64::INFINITY;
        }
        let u = rng::uniform(self.seed, 0, Purpose::Lifetime, id);
        birth - (1.0 - u).ln() / k
    }

    /// Death time of a cell alive at `t` whose birth is unknown (death is memoryless).
    pub fn remaining_lifetime_end(&self, id: u64, t: f64, clone: u32) -> f64 {
        let k = self.params[clone as usize].death_rate;
        if k == 0.0 {
            return f64::INFINITY;
        }
        let u = rng::uniform(self.seed, t.to_bits(), Purpose::RestartLifetime, id);
        t - (1.0 - u).ln() / k
    }

    /// A uniform polarity theta in [-pi, pi).
    pub fn random_polarity(&self, id: u64) -> f64 {
        random_polarity(self.seed, id)
    }
}

/// The uniform polarity theta in [-pi, pi) of cell `id` at the fill (or at its birth).
pub(crate) fn random_polarity(seed: u64, id: u64) -> f64 {
    std::f64::consts::TAU * rng::uniform(seed, 0, Purpose::Polarity, id) - std::f64::consts::PI
}

/// Cells per parallel task (fixed, so that results never depend on thread count).
const CHUNK: usize = 512;

/// Growth, death, division and removal at the end of a step (docs/model.md, Order of
/// operations), given each cell's backbone force of the step; if cells were added or removed,
/// the node each new node comes from (`NeighborList::carry_over`).
pub(crate) fn end_of_step(
    cells: &mut Cells,
    backbone: &[f64],
    draws: Draws,
    domain: &Domain,
    next_id: &mut u64,
    t_next: f64,
) -> Option<Vec<u32>> {
    let dt = draws.config.dt;
    let params = draws.params;
    let c = &mut *cells;
    let (rate, scheduled, clone) = (&c.growth_rate, &c.scheduled_death, &c.clone);
    c.growth_progress
        .par_chunks_mut(CHUNK)
        .zip(c.alive.par_chunks_mut(CHUNK))
        .zip(c.death_time.par_chunks_mut(CHUNK))
        .enumerate()
        .for_each(|(chunk, ((g, alive), death))| {
            for k in 0..g.len() {
                let i = chunk * CHUNK + k;
                if alive[k] {
                    let p = &params[clone[i] as usize];
                    g[k] += dt * rate[i] * growth_regulation(backbone[i], p.stall_force, p.growth_steepness);
                    if scheduled[i] <= t_next {
                        alive[k] = false;
                        death[k] = t_next;
                    }
                }
            }
        });
    let n0 = cells.len();
    let mut mothers = Vec::new();
    for i in 0..n0 {
        if cells.alive[i] && cells.growth_progress[i] >= 1.0 {
            divide(cells, i, t_next, draws, domain, next_id);
            mothers.push(i);
        }
    }
    let c = &*cells;
    let expired =
        |i: usize| !c.alive[i] && t_next - c.death_time[i] >= params[c.clone[i] as usize].degradation_time - 0.5 * dt;
    let keep: Option<Vec<bool>> = (0..c.len()).any(expired).then(|| (0..c.len()).map(|i| !expired(i)).collect());
    if mothers.is_empty() && keep.is_none() {
        return None;
    }
    // daughter P of mother i has both nodes at the mother's node P (2i), daughter N at 2i + 1
    let mut source: Vec<u32> = (0..2 * n0 as u32).collect();
    for &i in &mothers {
        source[2 * i + 1] = 2 * i as u32;
    }
    source.extend(mothers.iter().flat_map(|&i| [2 * i as u32 + 1; 2]));
    if let Some(keep) = keep {
        cells.retain(&keep);
        let mut k = keep.iter().flat_map(|&x| [x, x]);
        source.retain(|_| k.next().unwrap());
    }
    Some(source)
}

/// Division at g >= 1 (docs/model.md, Division): two daughters at the mother's node positions,
/// b = 0, g = g_mother - 1, the mother's orientation; daughter P takes the mother's slot.
fn divide(cells: &mut Cells, i: usize, t: f64, draws: Draws, domain: &Domain, next_id: &mut u64) {
    let one_d = domain.is_1d();
    let cfg = draws.config;
    let mother = cells.get(i);
    let nodes = cells.nodes_of(i, one_d);
    let inherit = t >= 0.0 || cfg.init.protocol == InitProtocol::Relabel;
    for (k, x) in nodes.into_iter().enumerate() {
        let id = *next_id;
        *next_id += 1;
        let m = &cfg.model;
        let mut angle = mother.angle;
        if m.division_angle_noise > 0.0 && !one_d {
            angle += m.division_angle_noise * (2.0 * rng::uniform(draws.seed, 0, Purpose::DivisionAngle, id) - 1.0);
        }
        let clone = if inherit { mother.clone } else { draws.random_clone(Purpose::Label, id) };
        let polarity = match m.division_polarity {
            DivisionPolarity::Inherit => mother.polarity,
            DivisionPolarity::Random => draws.random_polarity(id),
        };
        let daughter = Cell {
            id,
            parent: mother.id as i64,
            clone,
            center: domain.wrap(x),
            angle,
            separation: 0.0,
            growth_progress: mother.growth_progress - 1.0,
            growth_rate: draws.newborn_growth_rate(id, clone),
            alive: true,
            death_time: f64::NAN,
            scheduled_death: draws.lifetime_end(id, t, clone),
            polarity,
        };
        if k == 0 {
            cells.set(i, daughter);
        } else {
            cells.push(daughter);
        }
    }
}

/// Protocol "relabel": every cell of a competing clone gets a random competing clone at t = 0
/// (passive cells keep theirs).
pub(crate) fn relabel_all(cells: &mut Cells, draws: Draws) {
    for i in 0..cells.len() {
        if draws.competing.contains(&cells.clone[i]) {
            cells.clone[i] = draws.random_clone(Purpose::Relabel, cells.id[i]);
        }
    }
}

/// S(E, .) and T_deg of each clone (by index), and S of the equilibration's E.
#[derive(Clone, Debug)]
pub(crate) struct Degradations {
    clone: Vec<Degradation>,
    time: Vec<f64>,
    equilibration: Degradation,
}

impl Degradations {
    pub fn of(cfg: &Config, params: &[CellParams]) -> Self {
        Degradations {
            clone: cfg.clones.iter().map(|c| Degradation::new(c.degradation_factor)).collect(),
            time: params.iter().map(|p| p.degradation_time).collect(),
            equilibration: Degradation::new(cfg.init.equilibration_degradation_factor),
        }
    }

    /// S_i at time t (1 while alive); under protocol "relabel" every cell has E =
    /// init.equilibration_degradation_factor during t < 0.
    pub fn scale_at(&self, cfg: &Config, cells: &Cells, i: usize, t: f64) -> f64 {
        if cells.alive[i] {
            return 1.0;
        }
        let k = cells.clone[i] as usize;
        let d =
            if cfg.init.protocol == InitProtocol::Relabel && t < 0.0 { &self.equilibration } else { &self.clone[k] };
        d.scale((t - cells.death_time[i]) / self.time[k])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table of docs/model.md, Degradation: (E, k_deg corrected, rho_h / rho_t, S(E, 1/2)).
    const TABLE: [(f64, f64, f64, f64); 9] = [
        (-20.0, 0.10053, 0.90953, 0.99995),
        (-10.0, 0.10106, 0.90996, 0.99331),
        (-5.0, 0.10214, 0.91082, 0.92414),
        (-2.0, 0.10474, 0.91284, 0.73106),
        (0.0, 0.11111, 0.91743, 0.50000),
        (2.0, 0.13280, 0.92997, 0.26894),
        (5.0, 0.22285, 0.95705, 0.07586),
        (10.0, 0.43437, 0.97750, 0.00669),
        (20.0, 0.86859, 0.98862, 0.00005),
    ];

    #[test]
    fn degradation_matches_spec_table() {
        for (e, k, frac, s_half) in TABLE {
            let kd = degradation_rate(e, 10.0, 0.1);
            assert!((kd - k).abs() < 5e-6, "k_deg({e}) = {kd}, table {k}");
            let f = 1.0 / (1.0 + 0.01 / kd);
            assert!((f - frac).abs() < 5e-6, "rho_h/rho_t({e}) = {f}, table {frac}");
            let s = degradation_scale(e, 0.5);
            assert!((s - s_half).abs() < 5e-6, "S({e}, 1/2) = {s}, table {s_half}");
            assert_eq!(degradation_scale(e, 0.0), 1.0);
            assert_eq!(degradation_scale(e, 1.0), 0.0);
            // k_deg is defined by S reaching the threshold at t - t_death = 1/k_deg
            let g01 = 1.0 / (kd * 10.0);
            assert!((degradation_scale(e, g01) - 0.1).abs() < 1e-9, "S(E, g_0.1) != 0.1 for E = {e}");
        }
    }

    #[test]
    fn degradation_limits() {
        assert!((degradation_rate(1e-6, 10.0, 0.1) - 0.1111111).abs() < 1e-7);
        assert!((degradation_rate(-1e-6, 10.0, 0.1) - 0.1111111).abs() < 1e-7);
        assert!((degradation_rate(-100.0, 10.0, 0.1) - 0.100105).abs() < 1e-6);
        assert!((degradation_rate(-1000.0, 10.0, 0.1) - 0.100011).abs() < 1e-6);
        assert!((degradation_rate(100.0, 10.0, 0.1) - 4.343).abs() < 1e-3);
        assert!((degradation_rate(1000.0, 10.0, 0.1) - 43.43).abs() < 1e-2);
        assert_eq!(degradation_rate(f64::INFINITY, 10.0, 0.1), f64::INFINITY);
        assert_eq!(degradation_rate(f64::NEG_INFINITY, 10.0, 0.1), 0.1);
        assert_eq!(degradation_scale(f64::INFINITY, 1e-9), 0.0);
        assert_eq!(degradation_scale(f64::NEG_INFINITY, 1.0 - 1e-9), 1.0);
        // continuous through E = 0 and monotone decreasing in g
        assert!((degradation_scale(1e-7, 0.3) - 0.7).abs() < 1e-7);
        for e in [-20.0, -1.0, 0.0, 3.0, 20.0] {
            let mut last = 1.0;
            for k in 1..=100 {
                let s = degradation_scale(e, k as f64 / 100.0);
                assert!(s <= last && s >= 0.0);
                last = s;
            }
        }
    }

    #[test]
    fn growth_regulation_values() {
        assert_eq!(growth_regulation(3.16, 3.16, 5.0), 0.5);
        // docs/model.md, Growth: G(0.8 F_s) = 0.921, G(0.9 F_s) = 0.760, G(1.1 F_s) = 0.240, G(1.2 F_s) = 0.079
        for (x, g) in [(0.8, 0.921), (0.9, 0.760), (1.1, 0.240), (1.2, 0.079)] {
            assert!((growth_regulation(x * 3.16, 3.16, 5.0) - g).abs() < 5e-4, "G({x} F_s)");
        }
        assert!(1.0 - growth_regulation(0.0, 3.16, 5.0) < 1e-12);
    }

    #[test]
    fn node_weight_values() {
        assert_eq!(node_weight(0.0, 0.5), 0.5);
        assert_eq!(node_weight(1.0, 0.5), 1.0);
        assert_eq!(node_weight(0.5, 0.5), 0.75);
        assert_eq!(node_weight(0.3, 1.0), 1.0);
    }
}
