//! A small counter-based pseudo-random generator (splitmix64) and a keyed
//! permutation, so that random and Latin-hypercube sweeps give the same points
//! on every platform and every thread count: point `j` of a stream is a pure
//! function of `(seed, stream, j)`, computed on demand without storing the
//! sample.

/// The splitmix64 golden-ratio increment.
const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// The splitmix64 output function (Steele, Lea & Flood 2014).
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The `j`-th output (0-based) of splitmix64 started from state `state`.
#[inline]
pub fn splitmix64_at(state: u64, j: u64) -> u64 {
    mix64(state.wrapping_add(j.wrapping_add(1).wrapping_mul(GOLDEN)))
}

/// Key of an independent stream `stream` under the user's `seed`.
#[inline]
pub fn stream_key(seed: u64, stream: u64) -> u64 {
    mix64(seed ^ mix64(stream.wrapping_add(0x5EED_5EED_5EED_5EED)))
}

/// A uniform number in `[0, 1)` with 53 random bits: entry `j` of stream `key`.
#[inline]
pub fn uniform(key: u64, j: u64) -> f64 {
    (splitmix64_at(key, j) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A pseudo-random permutation of `0..n`, keyed: a balanced Feistel network on
/// the smallest even number of bits covering `n`, with cycle-walking. Costs a
/// few hashes per call, stores nothing.
#[derive(Debug, Clone, Copy)]
pub struct Permutation {
    n: u64,
    half_bits: u32,
    key: u64,
}

impl Permutation {
    /// A permutation of `0..n` (`n >= 1`) keyed by `key`.
    pub fn new(n: u64, key: u64) -> Self {
        let bits = 64 - (n.max(2) - 1).leading_zeros();
        let half_bits = bits.div_ceil(2).max(1);
        Self { n, half_bits, key }
    }

    fn round(&self, x: u64) -> u64 {
        let mask = (1u64 << self.half_bits) - 1;
        let (mut l, mut r) = (x >> self.half_bits, x & mask);
        for k in 0..4u64 {
            let f = mix64(r ^ self.key.wrapping_add(k.wrapping_mul(GOLDEN))) & mask;
            (l, r) = (r, l ^ f);
        }
        (l << self.half_bits) | r
    }

    /// The image of `i < n`.
    pub fn apply(&self, i: u64) -> u64 {
        debug_assert!(i < self.n);
        let mut x = self.round(i);
        while x >= self.n {
            x = self.round(x);
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_reference_values() {
        // Reference outputs of splitmix64 seeded with 0 (the first values of
        // the C reference implementation by S. Vigna).
        assert_eq!(splitmix64_at(0, 0), 0xE220_A839_7B1D_CDAF);
        assert_eq!(splitmix64_at(0, 1), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(splitmix64_at(0, 2), 0x06C4_5D18_8009_454F);
    }

    #[test]
    fn uniform_in_unit_interval_with_right_mean() {
        let key = stream_key(42, 3);
        let n = 100_000;
        let mut s = 0.0;
        for j in 0..n {
            let u = uniform(key, j);
            assert!((0.0..1.0).contains(&u));
            s += u;
        }
        // Mean 1/2 with standard error 1/sqrt(12 n) ~ 9e-4.
        assert!((s / n as f64 - 0.5).abs() < 5e-3);
    }

    #[test]
    fn permutation_is_a_bijection() {
        for n in [1u64, 2, 3, 7, 64, 1000, 4097] {
            let p = Permutation::new(n, stream_key(7, n));
            let mut seen = vec![false; n as usize];
            for i in 0..n {
                let j = p.apply(i);
                assert!(j < n);
                assert!(!seen[j as usize], "n = {n}: {j} hit twice");
                seen[j as usize] = true;
            }
        }
        // Not the identity.
        let p = Permutation::new(1000, 1);
        assert!((0..1000).filter(|&i| p.apply(i) == i).count() < 20);
    }
}
