//! The three geometries of the paper (docs/model.md, Parameters: `[geometry]`): minimum image, wrapping, and the wall.

use crate::params::Geometry;

pub type Vec2 = [f64; 2];

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Domain {
    /// Ring of length L on the x axis; y is always 0.
    Periodic1D { length: f64 },
    /// Box [0, Lx) x [0, Ly), periodic in both directions.
    Periodic2D { size: Vec2 },
    /// Disk of radius R_c centred at the origin with a rigid wall.
    Disk { radius: f64 },
}

impl Domain {
    pub fn from_geometry(g: &Geometry) -> Domain {
        match *g {
            Geometry::Periodic1d { length } => Domain::Periodic1D { length },
            Geometry::Periodic2d { size } => Domain::Periodic2D { size },
            Geometry::Disk { radius } => Domain::Disk { radius },
        }
    }

    pub fn is_1d(&self) -> bool {
        matches!(self, Domain::Periodic1D { .. })
    }

    /// Length (1D) or area (2D) of the domain.
    pub fn measure(&self) -> f64 {
        match *self {
            Domain::Periodic1D { length } => length,
            Domain::Periodic2D { size } => size[0] * size[1],
            Domain::Disk { radius } => std::f64::consts::PI * radius * radius,
        }
    }

    /// Periods per axis (0 = not periodic).
    pub fn periods(&self) -> Vec2 {
        match *self {
            Domain::Periodic1D { length } => [length, 0.0],
            Domain::Periodic2D { size } => size,
            Domain::Disk { .. } => [0.0, 0.0],
        }
    }

    /// The shortest image of a separation vector.
    #[inline]
    pub fn min_image(&self, d: Vec2) -> Vec2 {
        match *self {
            Domain::Periodic1D { length } => [min_image_1(d[0], length), d[1]],
            Domain::Periodic2D { size } => [min_image_1(d[0], size[0]), min_image_1(d[1], size[1])],
            Domain::Disk { .. } => d,
        }
    }

    /// A position mapped into the primary box (identity in the disk).
    #[inline]
    pub fn wrap(&self, x: Vec2) -> Vec2 {
        match *self {
            Domain::Periodic1D { length } => [wrap_1(x[0], length), x[1]],
            Domain::Periodic2D { size } => [wrap_1(x[0], size[0]), wrap_1(x[1], size[1])],
            Domain::Disk { .. } => x,
        }
    }
}

/// Minimum image along one periodic axis. Separations of nodes are almost always within one
/// period, so two comparisons replace a division and a rounding (a libm call on baseline x86-64).
#[inline]
pub(crate) fn min_image_1(d: f64, period: f64) -> f64 {
    let half = 0.5 * period;
    let x = if d > half {
        d - period
    } else if d < -half {
        d + period
    } else {
        return d;
    };
    if x.abs() > half {
        d - period * (d / period).round()
    } else {
        x
    }
}

/// x mapped into [0, period).
#[inline]
fn wrap_1(x: f64, period: f64) -> f64 {
    if (0.0..period).contains(&x) {
        return x;
    }
    let y = x.rem_euclid(period);
    // rem_euclid may round up to `period` itself for tiny negative x
    if y < period {
        y
    } else {
        0.0
    }
}
