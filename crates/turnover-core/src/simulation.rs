//! The simulation: state, clock and the order of operations of one step (docs/model.md, Order of operations per step):
//! forces, move, growth, death, division, removal, t += dt.

use std::collections::HashSet;
use std::sync::Arc;

use crate::domain::{Domain, Vec2};
use crate::error::{ConfigError, SimulationError};
use crate::forces::{self, ContactContext, ContactFactors, KernelPath};
use crate::init;
use crate::integrate::{self, Mobility, StepInput};
use crate::lifecycle::{self, node_weight, Degradations, Draws};
use rayon::prelude::*;

use crate::neighbors::NeighborList;
use crate::observe::{self, Observation, ObserveInput};
use crate::params::{CellParams, Config, InitProtocol};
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
    /// The resolved cell parameters of each clone, and what follows from them.
    clone_params: Vec<CellParams>,
    competing: Vec<u32>,
    mobility: Vec<Mobility>,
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
    /// Random fill at t = -equilibration_time (docs/model.md, Initialisation).
    pub fn new(config: Config, seed: u64) -> Result<Self, ConfigError> {
        let mut sim = Self::empty(config, seed, 0.0)?;
        sim.origin = -sim.config.run.equilibration_time;
        let draws = sim.draws();
        sim.cells = init::random_fill(draws, &sim.domain, sim.origin)?;
        sim.next_id = sim.cells.len() as u64;
        Ok(sim)
    }

    /// Start from given cells at `time`. Lifetimes are drawn afresh (death is memoryless); a NaN
    /// polarity is replaced by a uniform random one.
    pub fn from_cells(config: Config, seed: u64, time: f64, cells: Vec<Cell>) -> Result<Self, ConfigError> {
        if !time.is_finite() {
            return Err(ConfigError::value("time", time, "must be finite"));
        }
        let mut sim = Self::empty(config, seed, time)?;
        let mut seen = HashSet::new();
        for (k, mut c) in cells.into_iter().enumerate() {
            if c.polarity.is_nan() {
                c.polarity = sim.draws().random_polarity(c.id);
            }
            init::check_cell(&sim.config, &sim.domain, k, &mut c, time)?;
            if !seen.insert(c.id) {
                return Err(ConfigError::new(
                    format!("id[{k}]"),
                    format!("{} appears twice; ids must be unique", c.id),
                ));
            }
            // fresh draws, independent of those at the cells' births (which would make old
            // cells outlive their expected remaining lifetime when the run's own seed is reused)
            c.growth_rate = sim.draws().newborn_growth_rate(c.id, c.clone);
            c.scheduled_death = sim.draws().remaining_lifetime_end(c.id, time, c.clone);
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
        let clone_params = config.clone_params();
        let competing = (0..clone_params.len() as u32).filter(|&k| !clone_params[k as usize].is_passive()).collect();
        Ok(Simulation {
            domain: Domain::from_geometry(&config.geometry),
            mobility: clone_params.iter().map(|p| Mobility::with_scale(&config.model, p.mobility_scale)).collect(),
            degradation: Degradations::of(&config, &clone_params),
            clone_params,
            competing,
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

    /// What the paper measures, of the current state (docs/output.md).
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
            node_force: &w.node_force,
            mobility: &self.mobility,
            params: &self.clone_params,
        })
    }

    /// S_i of every cell at the current time (1 while alive).
    pub fn degradation_scales(&self) -> Vec<f64> {
        let t = self.time();
        (0..self.cells.len()).map(|i| self.degradation.scale_at(&self.config, &self.cells, i, t)).collect()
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
                    scale[k] = degradation.scale_at(cfg, cells, i, t);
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

    fn draws(&self) -> Draws<'_> {
        Draws { config: &self.config, params: &self.clone_params, competing: &self.competing, seed: self.seed }
    }

    /// The resolved cell parameters of each clone (`Config::clone_params`).
    pub fn clone_params(&self) -> &[CellParams] {
        &self.clone_params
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
            mobility: &self.mobility,
            params: &self.clone_params,
            clone: &self.cells.clone,
            alive: &self.cells.alive,
            polarity: &self.cells.polarity,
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
        integrate::diffuse_polarity(&self.clone_params, self.config.dt, self.seed, self.step, &mut self.cells);
        self.check_displacements()?;
        // the largest per-cell bound of this step's node displacements (NaN propagates)
        let moved = self.work.displacement.iter().fold(0.0, |m: f64, &x| if x > m || x.is_nan() { x } else { m });
        self.work.neighbors.note_moved(moved);
        let draws =
            Draws { config: &self.config, params: &self.clone_params, competing: &self.competing, seed: self.seed };
        let changed = if self.config.model.lifecycle {
            let t_next = self.time_at(self.step + 1);
            lifecycle::end_of_step(&mut self.cells, &self.work.backbone, draws, &self.domain, &mut self.next_id, t_next)
        } else {
            None
        };
        if self.config.init.protocol == InitProtocol::Relabel && self.time() < 0.0 && self.time_at(self.step + 1) >= 0.0
        {
            lifecycle::relabel_all(&mut self.cells, draws);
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
}

fn build_pool(threads: usize) -> Result<rayon::ThreadPool, ConfigError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| ConfigError::new("threads", format!("cannot start {threads} threads: {e}")))
}
