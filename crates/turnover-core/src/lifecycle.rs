//! The cell cycle as functions of the model (spec sections 3.2, 5, 6): node weight w(g), growth
//! regulation G(F), degradation scale S(E, g_deg) and effective degradation rate k_deg(E),
//! with the two errata of the paper corrected (spec 6.2, 6.3).

/// Node weight ("softness factor") w(g) = w0 + (1 - w0) g, spec 3.2 \[PROPOSED\]. With w0 = 1/2 a
/// dividing cell's neighbours and its two daughters feel continuous forces (spec Q4).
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

/// k_deg(E) = -E / (T_deg ln(s + (1 - s) e^{-E})), spec 6.3 with threshold s = 0.1: the inverse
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Spec section 11: (E, k_deg corrected, rho_h / rho_t, S(E, 1/2)).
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
        // spec 5.1: G(0.8 F_s) = 0.921, G(0.9 F_s) = 0.760, G(1.1 F_s) = 0.240, G(1.2 F_s) = 0.079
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
