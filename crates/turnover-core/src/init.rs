//! Initial states (docs/model.md, Initialisation): the random fill of a run, and the checks of
//! user-given cells (`Simulation::from_cells`).

use std::f64::consts::{PI, TAU};

use crate::domain::{Domain, Vec2};
use crate::error::ConfigError;
use crate::lifecycle::Draws;
use crate::neighbors::Grid;
use crate::params::{Config, RegionShape};
use crate::rng::{self, Purpose};
use crate::state::{Cell, Cells};

/// Random sequential addition of non-overlapping cells with random angle and g, b = 2R g, at
/// time t0 (decision 0007), region by region (`init.regions`; none = the whole domain at
/// `init.density` with random labels); ids 0 .. the returned count.
pub(crate) fn random_fill(draws: Draws, domain: &Domain, t0: f64) -> Result<Cells, ConfigError> {
    let cfg = draws.config;
    let mut occupied = Occupancy::new(domain, 2.0 * cfg.model.node_radius);
    let mut cells = Cells::default();
    if cfg.init.regions.is_empty() {
        let target = ((cfg.init.density * domain.measure()).round() as u64).max(1);
        let everywhere = FillRegion { shape: None, others: &[], clone: None, growth_progress: None };
        fill_region(draws, domain, t0, &everywhere, target, &mut occupied, &mut cells)
            .map_err(|(placed, target)| too_dense("init.density", cfg.init.density, placed, target))?;
        return Ok(cells);
    }
    let shapes: Vec<RegionShape> = cfg.init.regions.iter().map(|r| r.shape).collect();
    let listed: f64 = shapes.iter().filter_map(RegionShape::area).sum();
    for (k, region) in cfg.init.regions.iter().enumerate() {
        let area = region.shape.area().unwrap_or((domain.measure() - listed).max(0.0));
        let target = (region.density * area).round() as u64;
        let clone = region.clone.as_ref().map(|name| {
            cfg.clones.iter().position(|c| &c.name == name).expect("validated: the region's clone exists") as u32
        });
        let fill =
            FillRegion { shape: Some(region.shape), others: &shapes, clone, growth_progress: region.growth_progress };
        fill_region(draws, domain, t0, &fill, target, &mut occupied, &mut cells).map_err(|(placed, target)| {
            too_dense(&format!("init.regions[{k}].density"), region.density, placed, target)
        })?;
    }
    Ok(cells)
}

/// What `fill_region` places: centres in `shape` (None: anywhere; `Rest`: in none of `others`).
struct FillRegion<'a> {
    shape: Option<RegionShape>,
    others: &'a [RegionShape],
    clone: Option<u32>,
    growth_progress: Option<f64>,
}

fn too_dense(field: &str, density: f64, placed: u64, target: u64) -> ConfigError {
    ConfigError::value(
        field,
        density,
        &format!("is too high: placed only {placed} of {target} non-overlapping cells; use a lower density"),
    )
}

/// Place `target` more cells into `cells`; Err((cells of this region placed, target)) when a
/// cell finds no free spot in 1000 tries.
fn fill_region(
    draws: Draws,
    domain: &Domain,
    t0: f64,
    region: &FillRegion,
    target: u64,
    occupied: &mut Occupancy,
    cells: &mut Cells,
) -> Result<(), (u64, u64)> {
    const TRIES: u64 = 1000;
    let r = draws.config.model.node_radius;
    let one_d = domain.is_1d();
    let first = cells.len() as u64;
    for id in first..first + target {
        let mut found = None;
        for attempt in 0..TRIES {
            let [u1, u2] = rng::uniform2(draws.seed, attempt, Purpose::FillPosition, id);
            let [u3, u4] = rng::uniform2(draws.seed, attempt, Purpose::FillShape, id);
            let center = match region.shape {
                None | Some(RegionShape::Rest) => match *domain {
                    Domain::Periodic1D { length } => [u1 * length, 0.0],
                    Domain::Periodic2D { size } => [u1 * size[0], u2 * size[1]],
                    Domain::Disk { radius } => {
                        let (rho, th) = ((radius - 2.0 * r) * u1.sqrt(), TAU * u2);
                        [rho * th.cos(), rho * th.sin()]
                    }
                },
                Some(RegionShape::Disk { radius, center }) => polar(center, 0.0, radius, u1, u2),
                Some(RegionShape::Annulus { inner_radius, outer_radius, center }) => {
                    polar(center, inner_radius, outer_radius, u1, u2)
                }
                Some(RegionShape::Rectangle { lower, upper }) => {
                    [lower[0] + u1 * (upper[0] - lower[0]), lower[1] + u2 * (upper[1] - lower[1])]
                }
            };
            if region.shape == Some(RegionShape::Rest) && region.others.iter().any(|s| s.contains(center)) {
                continue;
            }
            let g = region.growth_progress.unwrap_or(u4);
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
            let nodes = [[center[0] + h * e[0], center[1] + h * e[1]], [center[0] - h * e[0], center[1] - h * e[1]]];
            let inside = match *domain {
                Domain::Disk { radius } => nodes.iter().all(|x| (x[0] * x[0] + x[1] * x[1]).sqrt() + r <= radius),
                _ => true,
            };
            if inside && nodes.iter().all(|&x| occupied.is_free(x)) {
                found = Some((center, angle, g, nodes));
                break;
            }
        }
        let Some((center, angle, g, nodes)) = found else {
            return Err((id - first, target));
        };
        nodes.iter().for_each(|&x| occupied.insert(x));
        let clone = region.clone.unwrap_or_else(|| draws.random_clone(Purpose::Label, id));
        cells.push(Cell {
            id,
            parent: -1,
            clone,
            center: domain.wrap(center),
            angle,
            separation: 2.0 * r * g,
            growth_progress: g,
            growth_rate: draws.newborn_growth_rate(id, clone),
            alive: true,
            death_time: f64::NAN,
            scheduled_death: draws.lifetime_end(id, t0, clone),
            polarity: draws.random_polarity(id),
        });
    }
    Ok(())
}

/// A point uniform in the annulus inner <= rho < outer around `center`.
fn polar(center: Vec2, inner: f64, outer: f64, u1: f64, u2: f64) -> Vec2 {
    let rho = (inner * inner + u1 * (outer * outer - inner * inner)).sqrt();
    let th = TAU * u2;
    [center[0] + rho * th.cos(), center[1] + rho * th.sin()]
}

/// Validate one user-given cell (from_state), naming the offending field and row; snaps a 1D
/// angle to 0 or pi and wraps the centre.
pub(crate) fn check_cell(cfg: &Config, domain: &Domain, k: usize, c: &mut Cell, time: f64) -> Result<(), ConfigError> {
    let bad = |field: &str, msg: String| ConfigError::new(format!("{field}[{k}]"), msg);
    if c.clone as usize >= cfg.clones.len() {
        return Err(bad(
            "clone",
            format!("{} is not a clone index (the config has {} clones)", c.clone, cfg.clones.len()),
        ));
    }
    if !(c.center[0].is_finite() && c.center[1].is_finite()) {
        return Err(bad("center", format!("{:?} must be finite", c.center)));
    }
    if !c.angle.is_finite() {
        return Err(bad("angle", format!("{} must be finite", c.angle)));
    }
    if !c.polarity.is_finite() {
        return Err(bad("polarity", format!("{} must be finite", c.polarity)));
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
    match *domain {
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
    c.center = domain.wrap(c.center);
    Ok(())
}

/// Node positions placed so far, in the bins of the neighbour list's grid (side >= one node
/// diameter), so that the fill tests each trial against its neighbourhood only.
struct Occupancy<'a> {
    domain: &'a Domain,
    diameter: f64,
    grid: Grid,
    bins: Vec<Vec<Vec2>>,
    adjacent: Vec<usize>,
}

impl<'a> Occupancy<'a> {
    fn new(domain: &'a Domain, diameter: f64) -> Self {
        let grid = Grid::new(domain, diameter);
        let bins = vec![Vec::new(); grid.len()];
        Occupancy { domain, diameter, grid, bins, adjacent: Vec::with_capacity(9) }
    }

    fn is_free(&mut self, x: Vec2) -> bool {
        let x = self.domain.wrap(x);
        let d2 = self.diameter * self.diameter;
        self.grid.adjacent(self.grid.cell_of(x), &mut self.adjacent);
        self.adjacent.iter().all(|&b| {
            self.bins[b].iter().all(|y| {
                let d = self.domain.min_image([x[0] - y[0], x[1] - y[1]]);
                d[0] * d[0] + d[1] * d[1] >= d2
            })
        })
    }

    fn insert(&mut self, x: Vec2) {
        let x = self.domain.wrap(x);
        let b = self.grid.flat(self.grid.cell_of(x));
        self.bins[b].push(x);
    }
}
