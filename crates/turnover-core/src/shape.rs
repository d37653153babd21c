//! Exact geometry of the cell shape, the union of two disks of radius R (docs/model.md, Cell state): its area
//! and the area of its intersection with a disk about the origin, from which the equal-area
//! annulus weights w_ik = |cell_i ∩ annulus_k| / |cell_i| follow.
//!
//! The intersection area uses Green's theorem: the boundary of (D_P ∪ D_N) ∩ D_rho is made of
//! counter-clockwise arcs of the three circles, and an arc of the circle (c, r) from angle t1
//! to t2 contributes (1/2)[r^2 (t2 - t1) + r (c_x (sin t2 - sin t1) - c_y (cos t2 - cos t1))].

use std::f64::consts::{PI, TAU};

use crate::domain::Vec2;

/// Area of the union of two disks of radius r whose centres are b apart: 2 pi r^2 - lens(b).
pub fn cell_area(r: f64, b: f64) -> f64 {
    2.0 * PI * r * r - lens_area(r, b)
}

/// Area of the lens where two disks of radius r at distance b overlap.
pub fn lens_area(r: f64, b: f64) -> f64 {
    if b >= 2.0 * r {
        return 0.0;
    }
    2.0 * r * r * (b / (2.0 * r)).acos() - 0.5 * b * (4.0 * r * r - b * b).sqrt()
}

/// Angular intervals in [0, 2 pi), sorted and disjoint.
type Arcs = Vec<(f64, f64)>;

/// The angles t at which the point c + r e(t) of circle (c, r) lies inside disk (d, s).
fn arcs_inside(c: Vec2, r: f64, d: Vec2, s: f64) -> Arcs {
    let v = [d[0] - c[0], d[1] - c[1]];
    let dist = (v[0] * v[0] + v[1] * v[1]).sqrt();
    if dist == 0.0 {
        return if r <= s { vec![(0.0, TAU)] } else { Vec::new() };
    }
    let kappa = (r * r + dist * dist - s * s) / (2.0 * r * dist);
    if kappa <= -1.0 {
        return vec![(0.0, TAU)];
    }
    if kappa >= 1.0 {
        return Vec::new();
    }
    let half = kappa.acos();
    let mid = v[1].atan2(v[0]);
    let lo = (mid - half).rem_euclid(TAU);
    let hi = lo + 2.0 * half;
    if hi <= TAU {
        vec![(lo, hi)]
    } else {
        vec![(0.0, hi - TAU), (lo, TAU)]
    }
}

fn complement(a: &Arcs) -> Arcs {
    let mut out = Vec::new();
    let mut t = 0.0;
    for &(lo, hi) in a {
        if lo > t {
            out.push((t, lo));
        }
        t = hi;
    }
    if t < TAU {
        out.push((t, TAU));
    }
    out
}

fn intersect(a: &Arcs, b: &Arcs) -> Arcs {
    let mut out = Vec::new();
    for &(p, q) in a {
        for &(r, s) in b {
            let (lo, hi) = (p.max(r), q.min(s));
            if hi > lo {
                out.push((lo, hi));
            }
        }
    }
    out.sort_by(|x, y| x.0.total_cmp(&y.0));
    out
}

fn union(a: &Arcs, b: &Arcs) -> Arcs {
    let mut all: Arcs = a.iter().chain(b).copied().collect();
    all.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut out: Arcs = Vec::new();
    for (lo, hi) in all {
        match out.last_mut() {
            Some(last) if lo <= last.1 => last.1 = last.1.max(hi),
            _ => out.push((lo, hi)),
        }
    }
    out
}

/// Green's-theorem contribution of the arcs of circle (c, r).
fn arc_integral(c: Vec2, r: f64, arcs: &Arcs) -> f64 {
    arcs.iter()
        .map(|&(t1, t2)| 0.5 * (r * r * (t2 - t1) + r * (c[0] * (t2.sin() - t1.sin()) - c[1] * (t2.cos() - t1.cos()))))
        .sum()
}

/// Area of (disk(p, r) ∪ disk(n, r)) ∩ disk(0, rho).
pub fn cell_area_within(p: Vec2, n: Vec2, r: f64, rho: f64) -> f64 {
    let origin = [0.0, 0.0];
    let b = ((p[0] - n[0]).powi(2) + (p[1] - n[1]).powi(2)).sqrt();
    let reach = (p[0] * p[0] + p[1] * p[1]).sqrt().max((n[0] * n[0] + n[1] * n[1]).sqrt()) + r;
    if rho >= reach {
        return cell_area(r, b);
    }
    if rho <= 0.0 {
        return 0.0;
    }
    if b == 0.0 {
        // one disk: its arcs inside the big disk, and the big circle's arcs inside it
        let own = arcs_inside(p, r, origin, rho);
        let big = arcs_inside(origin, rho, p, r);
        return arc_integral(p, r, &own) + arc_integral(origin, rho, &big);
    }
    let in_rho_p = arcs_inside(p, r, origin, rho);
    let in_rho_n = arcs_inside(n, r, origin, rho);
    let p_arcs = intersect(&in_rho_p, &complement(&arcs_inside(p, r, n, r)));
    let n_arcs = intersect(&in_rho_n, &complement(&arcs_inside(n, r, p, r)));
    let big = union(&arcs_inside(origin, rho, p, r), &arcs_inside(origin, rho, n, r));
    arc_integral(p, r, &p_arcs) + arc_integral(n, r, &n_arcs) + arc_integral(origin, rho, &big)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn areas_of_the_model_reference() {
        // docs/model.md, Cell state: A(0) = 0.785, A(0.5) = 1.264, A(1) = 1.571
        assert!((cell_area(0.5, 0.0) - PI / 4.0).abs() < 1e-12);
        assert!((cell_area(0.5, 0.5) - 1.264).abs() < 5e-4);
        assert!((cell_area(0.5, 1.0) - PI / 2.0).abs() < 1e-12);
    }

    #[test]
    fn intersection_limits() {
        let (p, n) = ([3.0, 1.0], [3.6, 1.2]);
        let b = ((0.6f64).powi(2) + 0.04).sqrt();
        assert!((cell_area_within(p, n, 0.5, 100.0) - cell_area(0.5, b)).abs() < 1e-12);
        assert_eq!(cell_area_within(p, n, 0.5, 0.0), 0.0);
        // a big disk that swallows the cell except for nothing: same as the full area
        assert!((cell_area_within(p, n, 0.5, 4.5) - cell_area(0.5, b)).abs() < 1e-12);
        // a disk well inside the cell's node: its own area
        assert!((cell_area_within([0.1, 0.0], [0.1, 0.0], 0.5, 0.2) - PI * 0.04).abs() < 1e-12);
    }

    /// Against a count of grid points at spacing h = 2.5e-4: about 2e4 boundary pixels with an
    /// error of order h^2 each give a noise of about sqrt(2e4) h^2 = 1e-5.
    #[test]
    fn intersection_matches_grid_count() {
        let r = 0.5;
        let cases: [(Vec2, Vec2, f64); 4] = [
            ([2.0, 0.3], [2.7, 0.1], 2.4),
            ([0.2, 0.1], [-0.3, 0.4], 0.35),
            ([1.0, 1.0], [1.0, 1.0], 1.5),
            ([3.0, 0.0], [3.0, 1.2], 3.3),
        ];
        for (p, n, rho) in cases {
            let h = 2.5e-4;
            let mut count = 0u64;
            let (x0, y0) = (p[0].min(n[0]) - r, p[1].min(n[1]) - r);
            let (nx, ny) = (((p[0].max(n[0]) + r - x0) / h) as i64 + 1, ((p[1].max(n[1]) + r - y0) / h) as i64 + 1);
            for i in 0..nx {
                for j in 0..ny {
                    let (x, y) = (x0 + (i as f64 + 0.5) * h, y0 + (j as f64 + 0.5) * h);
                    let in_cell = (x - p[0]).powi(2) + (y - p[1]).powi(2) <= r * r
                        || (x - n[0]).powi(2) + (y - n[1]).powi(2) <= r * r;
                    if in_cell && x * x + y * y <= rho * rho {
                        count += 1;
                    }
                }
            }
            let grid = count as f64 * h * h;
            let exact = cell_area_within(p, n, r, rho);
            assert!((grid - exact).abs() < 2e-5, "{p:?} {n:?} {rho}: grid {grid} exact {exact}");
        }
    }
}
