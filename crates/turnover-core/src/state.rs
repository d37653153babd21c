//! Structure-of-arrays state, one row per cell (docs/model.md, Cell state; mirrors the InPartS DiskCell
//! fields). Node positions are derived: x_P = c + (b/2) e, x_N = c - (b/2) e.

use serde::{Deserialize, Serialize};

use crate::domain::Vec2;

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Cells {
    /// Stable id, unique over the whole run.
    pub id: Vec<u64>,
    /// Id of the mother, -1 if none.
    pub parent: Vec<i64>,
    /// Index into the config's clones.
    pub clone: Vec<u32>,
    /// c_i
    pub center: Vec<Vec2>,
    /// phi_i, backbone angle w.r.t. the x axis (0 or pi in 1D)
    pub angle: Vec<f64>,
    /// b_i, node separation
    pub separation: Vec<f64>,
    /// g_i, growth progress; rest length b_eq = 2 R g
    pub growth_progress: Vec<f64>,
    /// gamma_i
    pub growth_rate: Vec<f64>,
    pub alive: Vec<bool>,
    /// t_death, NaN while alive
    pub death_time: Vec<f64>,
    /// Time at which the cell will die (an exponential lifetime drawn at birth).
    pub scheduled_death: Vec<f64>,
    /// theta_i, direction of self-propulsion w.r.t. the x axis (docs/model.md, Motility).
    pub polarity: Vec<f64>,
}

/// One cell, for building and appending.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    pub id: u64,
    pub parent: i64,
    pub clone: u32,
    pub center: Vec2,
    pub angle: f64,
    pub separation: f64,
    pub growth_progress: f64,
    pub growth_rate: f64,
    pub alive: bool,
    pub death_time: f64,
    pub scheduled_death: f64,
    pub polarity: f64,
}

impl Cells {
    pub fn len(&self) -> usize {
        self.id.len()
    }

    pub fn is_empty(&self) -> bool {
        self.id.is_empty()
    }

    pub fn push(&mut self, c: Cell) {
        self.id.push(c.id);
        self.parent.push(c.parent);
        self.clone.push(c.clone);
        self.center.push(c.center);
        self.angle.push(c.angle);
        self.separation.push(c.separation);
        self.growth_progress.push(c.growth_progress);
        self.growth_rate.push(c.growth_rate);
        self.alive.push(c.alive);
        self.death_time.push(c.death_time);
        self.scheduled_death.push(c.scheduled_death);
        self.polarity.push(c.polarity);
    }

    pub fn get(&self, i: usize) -> Cell {
        Cell {
            id: self.id[i],
            parent: self.parent[i],
            clone: self.clone[i],
            center: self.center[i],
            angle: self.angle[i],
            separation: self.separation[i],
            growth_progress: self.growth_progress[i],
            growth_rate: self.growth_rate[i],
            alive: self.alive[i],
            death_time: self.death_time[i],
            scheduled_death: self.scheduled_death[i],
            polarity: self.polarity[i],
        }
    }

    pub fn set(&mut self, i: usize, c: Cell) {
        self.id[i] = c.id;
        self.parent[i] = c.parent;
        self.clone[i] = c.clone;
        self.center[i] = c.center;
        self.angle[i] = c.angle;
        self.separation[i] = c.separation;
        self.growth_progress[i] = c.growth_progress;
        self.growth_rate[i] = c.growth_rate;
        self.alive[i] = c.alive;
        self.death_time[i] = c.death_time;
        self.scheduled_death[i] = c.scheduled_death;
        self.polarity[i] = c.polarity;
    }

    /// Keep the cells for which `keep[i]` is true, preserving their order.
    pub fn retain(&mut self, keep: &[bool]) {
        fn filter<T: Copy>(v: &mut Vec<T>, keep: &[bool]) {
            let mut k = keep.iter();
            v.retain(|_| *k.next().unwrap());
        }
        filter(&mut self.id, keep);
        filter(&mut self.parent, keep);
        filter(&mut self.clone, keep);
        filter(&mut self.center, keep);
        filter(&mut self.angle, keep);
        filter(&mut self.separation, keep);
        filter(&mut self.growth_progress, keep);
        filter(&mut self.growth_rate, keep);
        filter(&mut self.alive, keep);
        filter(&mut self.death_time, keep);
        filter(&mut self.scheduled_death, keep);
        filter(&mut self.polarity, keep);
    }

    /// Unit vector e_i along the backbone; exactly (+-1, 0) in 1D.
    #[inline]
    pub fn axis(angle: f64, one_d: bool) -> Vec2 {
        if one_d {
            [if angle.cos() >= 0.0 { 1.0 } else { -1.0 }, 0.0]
        } else {
            let (s, c) = sin_cos(angle);
            [c, s]
        }
    }

    /// (x_P, x_N) of cell i.
    #[inline]
    pub fn nodes_of(&self, i: usize, one_d: bool) -> [Vec2; 2] {
        let e = Self::axis(self.angle[i], one_d);
        let (c, h) = (self.center[i], 0.5 * self.separation[i]);
        [[c[0] + h * e[0], c[1] + h * e[1]], [c[0] - h * e[0], c[1] - h * e[1]]]
    }
}

/// (sin x, cos x) from the `libm` crate (musl's argument reduction and kernels, shared by both):
/// pure Rust, so the same bits on every platform, and no symbol of one C library (glibc's
/// `sincos`). Both are within one ulp of the exact values.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}
