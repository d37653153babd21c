//! Counter-based random numbers (Philox4x32-10, Salmon et al., SC'11): every draw is a pure
//! function of (seed, counter, purpose, cell id), so results do not depend on thread count,
//! on the order in which cells are visited, or on checkpoint/resume.

const M0: u32 = 0xD251_1F53;
const M1: u32 = 0xCD9E_8D57;
const W0: u32 = 0x9E37_79B9;
const W1: u32 = 0xBB67_AE85;

/// Philox4x32 with 10 rounds.
pub fn philox4x32(counter: [u32; 4], key: [u32; 2]) -> [u32; 4] {
    let (mut c, mut k) = (counter, key);
    for _ in 0..10 {
        let p0 = (M0 as u64) * (c[0] as u64);
        let p1 = (M1 as u64) * (c[2] as u64);
        c = [((p1 >> 32) as u32) ^ c[1] ^ k[0], p1 as u32, ((p0 >> 32) as u32) ^ c[3] ^ k[1], p0 as u32];
        k = [k[0].wrapping_add(W0), k[1].wrapping_add(W1)];
    }
    c
}

/// What a draw is for; part of the counter, so streams for different purposes never overlap.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Purpose {
    FillPosition = 1,
    FillShape = 2,
    Label = 3,
    Lifetime = 4,
    GrowthRate = 5,
    DivisionAngle = 6,
    ContactDirection = 7,
    Relabel = 8,
    /// Lifetimes of cells given to `from_cells`, keyed by the start time.
    RestartLifetime = 9,
    /// A polarity drawn at the fill or at division (division_polarity = "random").
    Polarity = 10,
    /// Rotational diffusion of the polarity, keyed by the step.
    PolarityNoise = 11,
}

/// Two independent uniforms in [0, 1) for (seed, counter, purpose, id); only the low 56 bits
/// of id are used (the top byte of the counter holds the purpose).
pub fn uniform2(seed: u64, counter: u64, purpose: Purpose, id: u64) -> [f64; 2] {
    let id = id & ((1 << 56) - 1);
    let ctr = [counter as u32, (counter >> 32) as u32, id as u32, ((id >> 32) as u32) << 8 | purpose as u32];
    let r = philox4x32(ctr, [seed as u32, (seed >> 32) as u32]);
    let to_unit = |hi: u32, lo: u32| ((((hi as u64) << 32) | lo as u64) >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
    [to_unit(r[0], r[1]), to_unit(r[2], r[3])]
}

/// A standard normal deviate (Box-Muller on one pair of uniforms).
pub fn normal(seed: u64, counter: u64, purpose: Purpose, id: u64) -> f64 {
    let [u1, u2] = uniform2(seed, counter, purpose, id);
    // 1 - u1 lies in (0, 1]: the logarithm is finite
    (-2.0 * (1.0 - u1).ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// A uniform in [0, 1).
pub fn uniform(seed: u64, counter: u64, purpose: Purpose, id: u64) -> f64 {
    uniform2(seed, counter, purpose, id)[0]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Known-answer vectors of the Random123 distribution (kat_vectors, philox4x32_10).
    #[test]
    fn philox_known_answers() {
        assert_eq!(philox4x32([0; 4], [0; 2]), [0x6627_e8d5, 0xe169_c58d, 0xbc57_ac4c, 0x9b00_dbd8]);
        assert_eq!(philox4x32([u32::MAX; 4], [u32::MAX; 2]), [0x408f_276d, 0x41c8_3b0e, 0xa20b_c7c6, 0x6d54_51fd]);
    }

    #[test]
    fn uniforms_are_in_unit_interval_with_mean_one_half() {
        let n = 100_000;
        let mut sum = 0.0;
        for i in 0..n {
            let u = uniform(7, i, Purpose::Lifetime, 3);
            assert!((0.0..1.0).contains(&u));
            sum += u;
        }
        // standard error of the mean of U(0,1) is 1/sqrt(12 n) = 9.1e-4; allow 5 sigma
        assert!((sum / n as f64 - 0.5).abs() < 5.0 * (1.0 / (12.0 * n as f64)).sqrt());
    }

    #[test]
    fn normals_have_mean_zero_and_unit_variance() {
        let n = 100_000;
        let (mut sum, mut sum2) = (0.0, 0.0);
        for i in 0..n {
            let x = normal(7, i, Purpose::PolarityNoise, 3);
            sum += x;
            sum2 += x * x;
        }
        let (mean, var) = (sum / n as f64, sum2 / n as f64 - (sum / n as f64).powi(2));
        // standard errors: 1/sqrt(n) = 3.2e-3 for the mean, sqrt(2/n) = 4.5e-3 for the variance; 5 sigma
        assert!(mean.abs() < 5.0 / (n as f64).sqrt(), "mean {mean}");
        assert!((var - 1.0).abs() < 5.0 * (2.0 / n as f64).sqrt(), "variance {var}");
    }

    #[test]
    fn purposes_and_ids_give_different_streams() {
        let a = uniform(1, 5, Purpose::Lifetime, 9);
        assert_ne!(a, uniform(1, 5, Purpose::Label, 9));
        assert_ne!(a, uniform(1, 5, Purpose::Lifetime, 10));
        assert_ne!(a, uniform(2, 5, Purpose::Lifetime, 9));
        assert_ne!(a, uniform(1, 6, Purpose::Lifetime, 9));
    }
}
