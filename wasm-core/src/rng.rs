//! The one random-number type of the core, seeded explicitly, plus stream derivation.
//!
//! Every random draw in a run comes from an [`Rng`] built from a `u64` seed, so a
//! configuration plus a seed reproduces a run bit for bit on every platform. Normal and
//! Poisson variates are computed here with `libm` rather than taken from `rand_distr`,
//! whose transcendental calls go through the platform's libm and may differ in the last
//! bit between native and WebAssembly.

use rand::{RngCore, SeedableRng};
use rand_pcg::Pcg64;

/// Seeded, portable pseudo-random generator (PCG XSL RR 128/64).
#[derive(Clone, Debug)]
pub struct Rng {
    inner: Pcg64,
}

/// SplitMix64 finaliser: a bijective mix used to derive independent stream seeds.
pub fn mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Derive the seed of a sub-stream (a run, a deme, a slice) from a base seed.
/// Different `(base, stream)` pairs give statistically independent generators.
pub fn derive_seed(base: u64, stream: u64) -> u64 {
    mix64(mix64(base) ^ mix64(stream.wrapping_add(0x5851_F42D_4C95_7F2D)))
}

impl Rng {
    /// A generator from a 64-bit seed.
    pub fn new(seed: u64) -> Self {
        Rng { inner: Pcg64::seed_from_u64(seed) }
    }

    /// A generator for sub-stream `stream` of `base` (see [`derive_seed`]).
    pub fn stream(base: u64, stream: u64) -> Self {
        Rng::new(derive_seed(base, stream))
    }

    /// Next raw 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.inner.next_u64()
    }

    /// Uniform in [0, 1) with 53 random bits.
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    #[inline]
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Uniform integer in [0, n); `n` must be > 0. Multiply-shift (Lemire) without
    /// rejection: the bias is below 2^-32 for every n used here.
    #[inline]
    pub fn below(&mut self, n: usize) -> usize {
        debug_assert!(n > 0);
        ((self.next_u64() as u128 * n as u128) >> 64) as usize
    }

    /// True with probability `p`.
    #[inline]
    pub fn chance(&mut self, p: f64) -> bool {
        self.uniform() < p
    }

    /// Standard normal variate (Box–Muller through libm, one value per call).
    pub fn normal(&mut self) -> f64 {
        // 1 - u lies in (0, 1], so the logarithm is finite.
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        libm::sqrt(-2.0 * libm::log(u1)) * libm::cos(core::f64::consts::TAU * u2)
    }

    /// Poisson variate with mean `lambda` (Knuth's product method; fine for small means).
    pub fn poisson(&mut self, lambda: f64) -> u32 {
        let limit = libm::exp(-lambda);
        let mut k = 0u32;
        let mut p = self.uniform();
        while p > limit && k < 1000 {
            k += 1;
            p *= self.uniform();
        }
        k
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_stream() {
        let mut a = Rng::new(7);
        let mut b = Rng::new(7);
        for _ in 0..100 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
        assert_ne!(Rng::stream(7, 0).next_u64(), Rng::stream(7, 1).next_u64());
    }

    #[test]
    fn distributions_have_expected_moments() {
        let mut r = Rng::new(1);
        let n = 200_000;
        let (mut s, mut s2, mut p) = (0.0, 0.0, 0.0);
        for _ in 0..n {
            let x = r.normal();
            s += x;
            s2 += x * x;
            p += r.poisson(1.0) as f64;
        }
        let mean = s / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!(mean.abs() < 0.01, "normal mean {mean}");
        assert!((var - 1.0).abs() < 0.02, "normal variance {var}");
        assert!((p / n as f64 - 1.0).abs() < 0.01, "poisson mean");
        for _ in 0..1000 {
            assert!(r.below(3) < 3);
        }
    }
}
