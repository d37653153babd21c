//! The simulation: state, clock and the order of operations of one step (spec section 4):
//! forces, move, growth, death, division, removal, t += dt.

use std::collections::{HashMap, HashSet};
use std::f64::consts::{PI, TAU};
use std::sync::Arc;

use crate::domain::{Domain, Vec2};
use crate::error::{ConfigError, SimulationError};
use crate::forces::{self, ContactContext, ContactFactors, KernelPath};
use crate::integrate::{self, Mobility, StepInput};
use crate::lifecycle::{growth_regulation, node_weight, Degradation};
use rayon::prelude::*;

use crate::neighbors::NeighborList;
use crate::observe::{self, Observation, ObserveInput};
use crate::params::{Config, InitProtocol};
use crate::rng::{self, Purpose};
use crate::state::{Cell, Cells};

/// Forces of the current state, as reported to users.
#[derive(Clone, Debug, PartialEq)]
pub struct ForceReport {
    /// External (contact + wall) force on each node, [P, N] per cell.
    pub node_forces: Vec<[Vec2; 2]>,
    /// F_int = f_s per cell, positive under compression.
    pub backbone_force: Vec<f64>,
}

/// Cells per parallel task (fixed, so that results never depend on thread count).
const CHUNK: usize = 512;

/// One realisation of the model.
pub struct Simulation {
    config: Config,
    domain: Domain,
    mobility: Mobility,
    degradation: Degradations,
    seed: u64,
    /// Time at step 0; t = origin + step dt.
    origin: f64,
    step: u64,
    next_id: u64,
    cells: Cells,
    work: Work,
    pool: Arc<rayon::ThreadPool>,
}

/// Buffers reused every step; none of this is state (it is recomputed from `cells`).
struct Work {
    axis: Vec<Vec2>,
    nodes: Vec<Vec2>,
    node_force: Vec<Vec2>,
    backbone: Vec<f64>,
    factors: ContactFactors,
    displacement: Vec<f64>,
    neighbors: NeighborList,
    kernel: KernelPath,
}

impl Simulation {
    /// Random fill at t = -equilibration_time (spec 8, step 1).
    pub fn new(config: Config, seed: u64) -> Result<Self, ConfigError> {
        let mut sim = Self::empty(config, seed, 0.0)?;
        sim.origin = -sim.config.run.equilibration_time;
        sim.fill()?;
        Ok(sim)
    }

    /// Start from given cells at `time`. Lifetimes are drawn afresh (death is memoryless).
    pub fn from_cells(config: Config, seed: u64, time: f64, cells: Vec<Cell>) -> Result<Self, ConfigError> {
        if !time.is_finite() {
            return Err(ConfigError::value("time", time, "must be finite"));
        }
        let mut sim = Self::empty(config, seed, time)?;
        let mut seen = HashSet::new();
        for (k, mut c) in cells.into_iter().enumerate() {
            sim.check_cell(k, &mut c, time)?;
            if !seen.insert(c.id) {
                return Err(ConfigError::new(
                    format!("id[{k}]"),
                    format!("{} appears twice; ids must be unique", c.id),
                ));
            }
            // fresh draws, independent of those at the cells' births (which would make old
            // cells outlive their expected remaining lifetime when the run's own seed is reused)
            c.growth_rate = sim.newborn_growth_rate(c.id);
            c.scheduled_death = sim.remaining_lifetime_end(c.id, time);
            sim.next_id = sim.next_id.max(c.id + 1);
            sim.cells.push(c);
        }
        Ok(sim)
    }

    /// Restore from checkpoint parts (see `checkpoint`).
    pub(crate) fn restore(
        config: Config,
        seed: u64,
        origin: f64,
        step: u64,
        next_id: u64,
        cells: Cells,
    ) -> Result<Self, ConfigError> {
        let mut sim = Self::empty(config, seed, origin)?;
        sim.step = step;
        sim.next_id = next_id;
        sim.cells = cells;
        Ok(sim)
    }

    fn empty(config: Config, seed: u64, origin: f64) -> Result<Self, ConfigError> {
        let config = config.resolve()?;
        let pool = build_pool(config.threads)?;
        let contact = 2.0 * config.model.node_radius;
        Ok(Simulation {
            domain: Domain::from_geometry(&config.geometry),
            mobility: Mobility::new(&config.model),
            degradation: Degradations::of(&config),
            seed,
            origin,
            step: 0,
            next_id: 0,
            cells: Cells::default(),
            work: Work {
                axis: Vec::new(),
                nodes: Vec::new(),
                node_force: Vec::new(),
                backbone: Vec::new(),
                factors: ContactFactors::default(),
                displacement: Vec::new(),
                neighbors: NeighborList::new(contact, config.neighbors.skin),
                kernel: KernelPath::detect(),
            },
            pool: Arc::new(pool),
            config,
        })
    }

    /// Change the worker-thread count (results do not depend on it).
    pub fn set_threads(&mut self, threads: usize) -> Result<(), ConfigError> {
        self.config.threads = threads;
        self.pool = Arc::new(build_pool(threads)?);
        Ok(())
    }

    pub fn config(&self) -> &Config {
        &self.config
    }
    pub fn domain(&self) -> &Domain {
        &self.domain
    }
    pub fn seed(&self) -> u64 {
        self.seed
    }
    pub fn step_count(&self) -> u64 {
        self.step
    }
    pub(crate) fn origin(&self) -> f64 {
        self.origin
    }
    pub(crate) fn next_id(&self) -> u64 {
        self.next_id
    }
    pub fn cells(&self) -> &Cells {
        &self.cells
    }
    /// Choose the evaluation of the contact kernel (default: the fastest this CPU has). Every
    /// path gives the same bits; this exists to test that.
    pub fn set_kernel_path(&mut self, path: KernelPath) -> Result<(), ConfigError> {
        if !path.is_supported() {
            return Err(ConfigError::new("kernel", format!("{path:?} is not supported by this CPU")));
        }
        self.work.kernel = path;
        Ok(())
    }

    /// Neighbour-list builds so far (a performance diagnostic).
    pub fn neighbor_builds(&self) -> u64 {
        self.work.neighbors.builds()
    }

    /// Neighbour lists carried over a division or removal instead of rebuilt (a diagnostic).
    pub fn neighbor_carries(&self) -> u64 {
        self.work.neighbors.carries()
    }

    pub fn time(&self) -> f64 {
        self.time_at(self.step)
    }

    fn time_at(&self, step: u64) -> f64 {
        self.origin + step as f64 * self.config.dt
    }

    /// Steps needed to reach `t` from now (0 if reached); tolerant to round-off in t / dt.
    pub fn steps_until(&self, t: f64) -> u64 {
        let n = ((t - self.origin) / self.config.dt - 1e-6).ceil();
        if n <= self.step as f64 {
            0
        } else {
            n as u64 - self.step
        }
    }

    /// Take `steps` steps on this simulation's thread pool.
    pub fn advance(&mut self, steps: u64) -> Result<(), SimulationError> {
        let pool = Arc::clone(&self.pool);
        pool.install(|| (0..steps).try_for_each(|_| self.step_once()))
    }

    /// Forces of the current state, without stepping.
    pub fn forces(&mut self) -> ForceReport {
        let pool = Arc::clone(&self.pool);
        pool.install(|| self.compute_forces());
        let w = &self.work;
        ForceReport {
            node_forces: (0..self.cells.len()).map(|i| [w.node_force[2 * i], w.node_force[2 * i + 1]]).collect(),
            backbone_force: w.backbone.clone(),
        }
    }

    /// What the paper measures, of the current state (spec section 9).
    pub fn observe(&mut self) -> Observation {
        let pool = Arc::clone(&self.pool);
        pool.install(|| self.compute_forces());
        let w = &self.work;
        observe::collect(&ObserveInput {
            config: &self.config,
            contact: self.contact_context(),
            time: self.time(),
            cells: &self.cells,
            nodes: &w.nodes,
            axis: &w.axis,
            neighbors: &w.neighbors,
            backbone: &w.backbone,
        })
    }

    /// S_i of every cell at the current time (1 while alive).
    pub fn degradation_scales(&self) -> Vec<f64> {
        let t = self.time();
        (0..self.cells.len()).map(|i| scale_at(&self.config, &self.degradation, &self.cells, i, t)).collect()
    }

    /// Forces of the current state into the work buffers: per cell (parallel) e_i, the node
    /// positions, w(g_i), S_i and f_s,i; then the neighbour list and the node forces.
    fn compute_forces(&mut self) {
        let t = self.time();
        let n = self.cells.len();
        let one_d = self.domain.is_1d();
        let (cfg, degradation, cells, w) = (&self.config, &self.degradation, &self.cells, &mut self.work);
        let m = &cfg.model;
        let k_int = m.internal_hardness_factor * m.hertz_stiffness;
        w.axis.resize(n, [0.0, 0.0]);
        w.nodes.resize(2 * n, [0.0, 0.0]);
        w.node_force.resize(2 * n, [0.0, 0.0]);
        w.backbone.resize(n, 0.0);
        let f = &mut w.factors;
        f.resize(n);
        w.axis
            .par_chunks_mut(CHUNK)
            .zip(w.nodes.par_chunks_mut(2 * CHUNK))
            .zip(f.weight.par_chunks_mut(CHUNK))
            .zip(f.scale.par_chunks_mut(CHUNK))
            .zip(f.node_product.par_chunks_mut(2 * CHUNK))
            .zip(w.backbone.par_chunks_mut(CHUNK))
            .enumerate()
            .for_each(|(chunk, (((((axis, nodes), weight), scale), product), backbone))| {
                for k in 0..axis.len() {
                    let i = chunk * CHUNK + k;
                    let e = Cells::axis(cells.angle[i], one_d);
                    let (c, h) = (cells.center[i], 0.5 * cells.separation[i]);
                    axis[k] = e;
                    nodes[2 * k] = [c[0] + h * e[0], c[1] + h * e[1]];
                    nodes[2 * k + 1] = [c[0] - h * e[0], c[1] - h * e[1]];
                    weight[k] = node_weight(cells.growth_progress[i], m.node_weight_at_birth);
                    scale[k] = scale_at(cfg, degradation, cells, i, t);
                    product[2 * k] = weight[k] * scale[k];
                    product[2 * k + 1] = product[2 * k];
                    let rest = 2.0 * m.node_radius * cells.growth_progress[i];
                    let f_s = forces::backbone_force(k_int, rest, cells.separation[i], m.backbone_extension);
                    backbone[k] = if m.degrade_backbone { f_s * scale[k] } else { f_s };
                }
            });
        w.neighbors.ensure(&w.nodes, &self.domain);
        let mut out = std::mem::take(&mut self.work.node_force);
        forces::node_forces(&self.contact_context(), &self.work.nodes, &self.work.neighbors, &mut out);
        self.work.node_force = out;
    }

    fn contact_context(&self) -> ContactContext<'_> {
        ContactContext {
            params: &self.config.model,
            domain: &self.domain,
            factors: &self.work.factors,
            ids: &self.cells.id,
            seed: self.seed,
            step: self.step,
            path: self.work.kernel,
        }
    }

    fn step_once(&mut self) -> Result<(), SimulationError> {
        self.compute_forces();
        let n = self.cells.len();
        self.work.displacement.resize(n, 0.0);
        let w = &mut self.work;
        let inp = StepInput {
            mobility: self.mobility,
            domain: &self.domain,
            dt: self.config.dt,
            axis: &w.axis,
            node_force: &w.node_force,
            backbone: &w.backbone,
        };
        integrate::euler_step(
            &inp,
            &mut self.cells.center,
            &mut self.cells.angle,
            &mut self.cells.separation,
            &mut w.displacement,
        );
        self.check_displacements()?;
        // the largest per-cell bound of this step's node displacements (NaN propagates)
        let moved = self.work.displacement.iter().fold(0.0, |m: f64, &x| if x > m || x.is_nan() { x } else { m });
        self.work.neighbors.note_moved(moved);
        let changed = if self.config.model.lifecycle { self.lifecycle() } else { None };
        if self.config.init.protocol == InitProtocol::Relabel && self.time() < 0.0 && self.time_at(self.step + 1) >= 0.0
        {
            self.relabel_all();
        }
        self.step += 1;
        if let Some(source) = changed {
            self.work.neighbors.carry_over(&source);
            let limit = self.config.run.max_cells;
            if self.cells.len() as u64 > limit {
                return Err(SimulationError(format!(
                    "step {} (t = {:.6}): {} cells exceed run.max_cells = {limit}; the population is growing without \
                     bound. Likely cause: growth not stalled by pressure (check model.stall_force, growth_steepness, \
                     hertz_stiffness) or a domain larger than intended; raise run.max_cells if this size is wanted.",
                    self.step,
                    self.time(),
                    self.cells.len()
                )));
            }
        }
        Ok(())
    }

    /// A NaN, or a node that moved more than a node radius in one step, stops the run.
    fn check_displacements(&self) -> Result<(), SimulationError> {
        let limit = self.config.model.node_radius;
        let one_d = self.domain.is_1d();
        for (i, &bound) in self.work.displacement.iter().enumerate() {
            if bound <= limit {
                continue;
            }
            // the bound is conservative: measure the real node displacement before failing
            let new = self.cells.nodes_of(i, one_d);
            let moved = (0..2)
                .map(|k| {
                    let old = self.work.nodes[2 * i + k];
                    let d = self.domain.min_image([new[k][0] - old[0], new[k][1] - old[1]]);
                    (d[0] * d[0] + d[1] * d[1]).sqrt()
                })
                .fold(0.0, |m: f64, x| if m.is_nan() || x.is_nan() { f64::NAN } else { m.max(x) });
            if moved <= limit {
                continue;
            }
            let f = [self.work.node_force[2 * i], self.work.node_force[2 * i + 1]];
            let fmax = f.iter().map(|v| (v[0] * v[0] + v[1] * v[1]).sqrt()).fold(0.0, f64::max);
            let what = if moved.is_nan() {
                "got a non-finite position (NaN)".to_string()
            } else {
                format!("moved a node by {moved:.3} > node radius {limit} in one step")
            };
            return Err(SimulationError(format!(
                "step {} (t = {:.6}): cell id {} (index {i}) {what}; its largest node force is {fmax:.4e} and its backbone force {:.4e}. Likely cause: the time step dt = {} is too large for these forces (reduce dt), or the initial cells overlap too much.",
                self.step,
                self.time(),
                self.cells.id[i],
                self.work.backbone[i],
                self.config.dt
            )));
        }
        Ok(())
    }

    /// Growth, death, division and removal at the end of a step; if cells were added or removed,
    /// the node each new node comes from.
    fn lifecycle(&mut self) -> Option<Vec<u32>> {
        let m = &self.config.model;
        let dt = self.config.dt;
        let t_next = self.time_at(self.step + 1);
        let c = &mut self.cells;
        let (rate, scheduled, backbone) = (&c.growth_rate, &c.scheduled_death, &self.work.backbone);
        c.growth_progress
            .par_chunks_mut(CHUNK)
            .zip(c.alive.par_chunks_mut(CHUNK))
            .zip(c.death_time.par_chunks_mut(CHUNK))
            .enumerate()
            .for_each(|(chunk, ((g, alive), death))| {
                for k in 0..g.len() {
                    let i = chunk * CHUNK + k;
                    if alive[k] {
                        g[k] += dt * rate[i] * growth_regulation(backbone[i], m.stall_force, m.growth_steepness);
                        if scheduled[i] <= t_next {
                            alive[k] = false;
                            death[k] = t_next;
                        }
                    }
                }
            });
        let n0 = self.cells.len();
        let mut mothers = Vec::new();
        for i in 0..n0 {
            if self.cells.alive[i] && self.cells.growth_progress[i] >= 1.0 {
                self.divide(i, t_next);
                mothers.push(i);
            }
        }
        let limit = self.config.model.degradation_time - 0.5 * dt;
        let c = &self.cells;
        let expired = |i: usize| !c.alive[i] && t_next - c.death_time[i] >= limit;
        let keep: Option<Vec<bool>> = (0..c.len()).any(expired).then(|| (0..c.len()).map(|i| !expired(i)).collect());
        if mothers.is_empty() && keep.is_none() {
            return None;
        }
        // the node each node of the new population comes from (NeighborList::carry_over):
        // daughter P of mother i has both nodes at the mother's node P (2i), daughter N at 2i + 1
        let mut source: Vec<u32> = (0..2 * n0 as u32).collect();
        for &i in &mothers {
            source[2 * i + 1] = 2 * i as u32;
        }
        source.extend(mothers.iter().flat_map(|&i| [2 * i as u32 + 1; 2]));
        if let Some(keep) = keep {
            self.cells.retain(&keep);
            let mut k = keep.iter().flat_map(|&x| [x, x]);
            source.retain(|_| k.next().unwrap());
        }
        Some(source)
    }

    /// Division at g >= 1 (spec 5): two daughters at the mother's node positions, b = 0,
    /// g = g_mother - 1, the mother's orientation; daughter P takes the mother's slot.
    fn divide(&mut self, i: usize, t: f64) {
        let one_d = self.domain.is_1d();
        let mother = self.cells.get(i);
        let nodes = self.cells.nodes_of(i, one_d);
        let inherit = t >= 0.0 || self.config.init.protocol == InitProtocol::Relabel;
        for (k, x) in nodes.into_iter().enumerate() {
            let id = self.next_id;
            self.next_id += 1;
            let m = &self.config.model;
            let mut angle = mother.angle;
            if m.division_angle_noise > 0.0 && !one_d {
                angle += m.division_angle_noise * (2.0 * rng::uniform(self.seed, 0, Purpose::DivisionAngle, id) - 1.0);
            }
            let daughter = Cell {
                id,
                parent: mother.id as i64,
                clone: if inherit { mother.clone } else { self.random_clone(Purpose::Label, id) },
                center: self.domain.wrap(x),
                angle,
                separation: 0.0,
                growth_progress: mother.growth_progress - 1.0,
                growth_rate: self.newborn_growth_rate(id),
                alive: true,
                death_time: f64::NAN,
                scheduled_death: self.lifetime_end(id, t),
            };
            if k == 0 {
                self.cells.set(i, daughter);
            } else {
                self.cells.push(daughter);
            }
        }
    }

    fn relabel_all(&mut self) {
        for i in 0..self.cells.len() {
            self.cells.clone[i] = self.random_clone(Purpose::Relabel, self.cells.id[i]);
        }
    }

    fn random_clone(&self, purpose: Purpose, id: u64) -> u32 {
        let n = self.config.clones.len();
        ((rng::uniform(self.seed, 0, purpose, id) * n as f64) as usize).min(n - 1) as u32
    }

    fn newborn_growth_rate(&self, id: u64) -> f64 {
        let m = &self.config.model;
        if m.growth_rate_noise == 0.0 {
            return m.growth_rate;
        }
        m.growth_rate * (1.0 + m.growth_rate_noise * (2.0 * rng::uniform(self.seed, 0, Purpose::GrowthRate, id) - 1.0))
    }

    /// Constant death rate k_death as an exponential lifetime drawn at birth: the first step
    /// end at or after it is the death step, which has the per-step probability 1 - e^{-k dt}.
    fn lifetime_end(&self, id: u64, birth: f64) -> f64 {
        let k = self.config.model.death_rate;
        if k == 0.0 {
            return f64::INFINITY;
        }
        let u = rng::uniform(self.seed, 0, Purpose::Lifetime, id);
        birth - (1.0 - u).ln() / k
    }

    /// Death time of a cell alive at `t` whose birth is unknown (death is memoryless).
    fn remaining_lifetime_end(&self, id: u64, t: f64) -> f64 {
        let k = self.config.model.death_rate;
        if k == 0.0 {
            return f64::INFINITY;
        }
        let u = rng::uniform(self.seed, t.to_bits(), Purpose::RestartLifetime, id);
        t - (1.0 - u).ln() / k
    }

    /// Random sequential addition of non-overlapping cells with random angle and g, b = 2R g.
    fn fill(&mut self) -> Result<(), ConfigError> {
        const TRIES: u64 = 1000;
        let target = ((self.config.init.density * self.domain.measure()).round() as u64).max(1);
        let r = self.config.model.node_radius;
        let one_d = self.domain.is_1d();
        let t0 = self.origin;
        let mut occupied = Occupancy::new(&self.domain, 2.0 * r);
        for id in 0..target {
            let mut found = None;
            for attempt in 0..TRIES {
                let [u1, u2] = rng::uniform2(self.seed, attempt, Purpose::FillPosition, id);
                let [u3, g] = rng::uniform2(self.seed, attempt, Purpose::FillShape, id);
                let center = match self.domain {
                    Domain::Periodic1D { length } => [u1 * length, 0.0],
                    Domain::Periodic2D { size } => [u1 * size[0], u2 * size[1]],
                    Domain::Disk { radius } => {
                        let (rho, th) = ((radius - 2.0 * r) * u1.sqrt(), TAU * u2);
                        [rho * th.cos(), rho * th.sin()]
                    }
                };
                let angle = if one_d {
                    if u3 < 0.5 {
                        0.0
                    } else {
                        PI
                    }
                } else {
                    TAU * u3 - PI
                };
                let e = Cells::axis(angle, one_d);
                let h = r * g;
                let nodes =
                    [[center[0] + h * e[0], center[1] + h * e[1]], [center[0] - h * e[0], center[1] - h * e[1]]];
                let inside = match self.domain {
                    Domain::Disk { radius } => nodes.iter().all(|x| (x[0] * x[0] + x[1] * x[1]).sqrt() + r <= radius),
                    _ => true,
                };
                if inside && nodes.iter().all(|&x| occupied.is_free(&self.domain, x)) {
                    found = Some((center, angle, g, nodes));
                    break;
                }
            }
            let Some((center, angle, g, nodes)) = found else {
                return Err(ConfigError::value(
                    "init.density",
                    self.config.init.density,
                    &format!("is too high: placed only {id} of {target} non-overlapping cells; use a lower density"),
                ));
            };
            nodes.iter().for_each(|&x| occupied.insert(&self.domain, x));
            let cell = Cell {
                id,
                parent: -1,
                clone: self.random_clone(Purpose::Label, id),
                center: self.domain.wrap(center),
                angle,
                separation: 2.0 * r * g,
                growth_progress: g,
                growth_rate: self.newborn_growth_rate(id),
                alive: true,
                death_time: f64::NAN,
                scheduled_death: self.lifetime_end(id, t0),
            };
            self.cells.push(cell);
        }
        self.next_id = target;
        Ok(())
    }

    /// Validate one user-given cell (from_state), naming the offending field and row.
    fn check_cell(&self, k: usize, c: &mut Cell, time: f64) -> Result<(), ConfigError> {
        let bad = |field: &str, msg: String| ConfigError::new(format!("{field}[{k}]"), msg);
        if c.clone as usize >= self.config.clones.len() {
            return Err(bad(
                "clone",
                format!("{} is not a clone index (the config has {} clones)", c.clone, self.config.clones.len()),
            ));
        }
        if !(c.center[0].is_finite() && c.center[1].is_finite()) {
            return Err(bad("center", format!("{:?} must be finite", c.center)));
        }
        if !c.angle.is_finite() {
            return Err(bad("angle", format!("{} must be finite", c.angle)));
        }
        if !(c.separation.is_finite() && c.separation >= 0.0) {
            return Err(bad("separation", format!("{} must be finite and >= 0", c.separation)));
        }
        if !(c.growth_progress.is_finite() && (0.0..=1.0).contains(&c.growth_progress)) {
            return Err(bad("growth_progress", format!("{} must lie in [0, 1]", c.growth_progress)));
        }
        if c.alive {
            if !c.death_time.is_nan() {
                return Err(bad("death_time", format!("{} must be NaN for an alive cell", c.death_time)));
            }
        } else if !(c.death_time.is_finite() && c.death_time <= time) {
            return Err(bad(
                "death_time",
                format!("{} must be finite and <= the state's time {time} for a dead cell", c.death_time),
            ));
        }
        match self.domain {
            Domain::Periodic1D { .. } => {
                if c.center[1] != 0.0 {
                    return Err(bad("center", format!("y = {} must be 0 in geometry periodic-1d", c.center[1])));
                }
                if c.angle.sin().abs() > 1e-9 {
                    return Err(bad("angle", format!("{} must be 0 or pi in geometry periodic-1d", c.angle)));
                }
                c.angle = if c.angle.cos() > 0.0 { 0.0 } else { PI };
            }
            Domain::Disk { radius } => {
                let rho = (c.center[0].powi(2) + c.center[1].powi(2)).sqrt();
                if rho > radius {
                    return Err(bad("center", format!("{:?} lies outside the disk of radius {radius}", c.center)));
                }
            }
            Domain::Periodic2D { .. } => {}
        }
        c.center = self.domain.wrap(c.center);
        Ok(())
    }
}

/// S(E, .) of each clone (by index) and of the equilibration's E.
#[derive(Clone, Debug)]
struct Degradations {
    clone: Vec<Degradation>,
    equilibration: Degradation,
}

impl Degradations {
    fn of(cfg: &Config) -> Self {
        Degradations {
            clone: cfg.clones.iter().map(|c| Degradation::new(c.degradation_factor)).collect(),
            equilibration: Degradation::new(cfg.init.equilibration_degradation_factor),
        }
    }
}

/// S_i at time t (1 while alive); under protocol "relabel" every cell has E =
/// init.equilibration_degradation_factor during t < 0.
fn scale_at(cfg: &Config, degradation: &Degradations, cells: &Cells, i: usize, t: f64) -> f64 {
    if cells.alive[i] {
        return 1.0;
    }
    let d = if cfg.init.protocol == InitProtocol::Relabel && t < 0.0 {
        &degradation.equilibration
    } else {
        &degradation.clone[cells.clone[i] as usize]
    };
    d.scale((t - cells.death_time[i]) / cfg.model.degradation_time)
}

fn build_pool(threads: usize) -> Result<rayon::ThreadPool, ConfigError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| ConfigError::new("threads", format!("cannot start {threads} threads: {e}")))
}

/// Node positions placed so far, hashed into squares of side >= one node diameter, so that
/// the random fill tests each trial against its neighbourhood only.
struct Occupancy {
    diameter: f64,
    width: Vec2,
    /// Squares per periodic axis (0 = not periodic).
    count: [i64; 2],
    squares: HashMap<(i64, i64), Vec<Vec2>>,
}

impl Occupancy {
    fn new(domain: &Domain, diameter: f64) -> Self {
        let per = domain.periods();
        let mut width = [diameter; 2];
        let mut count = [0; 2];
        for a in 0..2 {
            if per[a] > 0.0 {
                count[a] = ((per[a] / diameter).floor() as i64).max(1);
                width[a] = per[a] / count[a] as f64;
            }
        }
        Occupancy { diameter, width, count, squares: HashMap::new() }
    }

    fn square(&self, x: Vec2, offset: [i64; 2]) -> (i64, i64) {
        let k = |a: usize| {
            let v = (x[a] / self.width[a]).floor() as i64 + offset[a];
            if self.count[a] > 0 {
                v.rem_euclid(self.count[a])
            } else {
                v
            }
        };
        (k(0), k(1))
    }

    fn is_free(&self, domain: &Domain, x: Vec2) -> bool {
        let x = domain.wrap(x);
        let d2 = self.diameter * self.diameter;
        (-1..=1).all(|dx| {
            (-1..=1).all(|dy| {
                self.squares.get(&self.square(x, [dx, dy])).is_none_or(|list| {
                    list.iter().all(|y| {
                        let d = domain.min_image([x[0] - y[0], x[1] - y[1]]);
                        d[0] * d[0] + d[1] * d[1] >= d2
                    })
                })
            })
        })
    }

    fn insert(&mut self, domain: &Domain, x: Vec2) {
        let x = domain.wrap(x);
        self.squares.entry(self.square(x, [0, 0])).or_default().push(x);
    }
}
