//! Small 2D vector type and angle helpers (and, in [`eigen`], a symmetric eigen-solver).
//! All trigonometry goes through `libm` so that
//! native and WebAssembly builds produce bit-identical results.

pub mod dense;
pub mod eigen;
pub mod lanes;

pub use lanes::{Every, F64x2, M64x2, Mask, Real, Select};

use core::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A 2D vector (metres, m/s or newtons depending on use). x to the right, y up. Its
/// components are `f64`, or [`F64x2`] for two evaluations side by side ([`lanes`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vec2<T = f64> {
    /// Horizontal component.
    pub x: T,
    /// Vertical component (up is positive).
    pub y: T,
}

impl<T: Real> Vec2<T> {
    /// The zero vector.
    pub const ZERO: Vec2<T> = Vec2 { x: T::ZERO, y: T::ZERO };
    /// A vector from components.
    #[inline(always)]
    pub const fn new(x: T, y: T) -> Self {
        Vec2 { x, y }
    }
    /// Dot product.
    #[inline(always)]
    pub fn dot(self, o: Vec2<T>) -> T {
        self.x * o.x + self.y * o.y
    }
    /// 2D cross product (z component of the 3D cross product).
    #[inline(always)]
    pub fn cross(self, o: Vec2<T>) -> T {
        self.x * o.y - self.y * o.x
    }
    /// Counter-clockwise perpendicular, (−y, x).
    #[inline(always)]
    pub fn perp(self) -> Vec2<T> {
        Vec2 { x: -self.y, y: self.x }
    }
    /// Squared length.
    #[inline(always)]
    pub fn length_squared(self) -> T {
        self.dot(self)
    }
    /// Both components scaled by the same `s` in every lane.
    #[inline(always)]
    pub fn scale(self, s: f64) -> Vec2<T> {
        Vec2 { x: self.x * s, y: self.y * s }
    }
    /// Lane `l` (for `f64`, the vector itself).
    #[inline(always)]
    pub fn lane(self, l: usize) -> Vec2 {
        Vec2 { x: self.x.lane(l), y: self.y.lane(l) }
    }
    /// Set lane `l` to `v`.
    #[inline(always)]
    pub fn set_lane(&mut self, l: usize, v: Vec2) {
        self.x.set_lane(l, v.x);
        self.y.set_lane(l, v.y);
    }
}

impl Vec2 {
    /// Unit vector at angle `a` (radians, counter-clockwise from +x).
    #[inline]
    pub fn from_angle(a: f64) -> Self {
        Vec2 { x: cos(a), y: sin(a) }
    }
    /// Length.
    #[inline]
    pub fn length(self) -> f64 {
        libm::sqrt(self.dot(self))
    }
    /// True when both components are finite.
    #[inline]
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

impl<M: Copy, T: Select<M>> Select<M> for Vec2<T> {
    #[inline(always)]
    fn select(m: M, a: Self, b: Self) -> Self {
        Vec2 { x: T::select(m, a.x, b.x), y: T::select(m, a.y, b.y) }
    }
}

impl<T: Real> Add for Vec2<T> {
    type Output = Vec2<T>;
    #[inline(always)]
    fn add(self, o: Vec2<T>) -> Vec2<T> {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}
impl<T: Real> Sub for Vec2<T> {
    type Output = Vec2<T>;
    #[inline(always)]
    fn sub(self, o: Vec2<T>) -> Vec2<T> {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}
impl<T: Real> Mul<T> for Vec2<T> {
    type Output = Vec2<T>;
    #[inline(always)]
    fn mul(self, s: T) -> Vec2<T> {
        Vec2::new(self.x * s, self.y * s)
    }
}
impl<T: Real> Neg for Vec2<T> {
    type Output = Vec2<T>;
    #[inline(always)]
    fn neg(self) -> Vec2<T> {
        Vec2::new(-self.x, -self.y)
    }
}
impl<T: Real> AddAssign for Vec2<T> {
    #[inline(always)]
    fn add_assign(&mut self, o: Vec2<T>) {
        self.x += o.x;
        self.y += o.y;
    }
}
impl<T: Real> SubAssign for Vec2<T> {
    #[inline(always)]
    fn sub_assign(&mut self, o: Vec2<T>) {
        self.x -= o.x;
        self.y -= o.y;
    }
}

/// Sine through libm (deterministic across platforms).
#[inline]
pub fn sin(a: f64) -> f64 {
    libm::sin(a)
}
/// Cosine through libm (deterministic across platforms).
#[inline]
pub fn cos(a: f64) -> f64 {
    libm::cos(a)
}

/// Wrap an angle to [−π, π).
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    use core::f64::consts::{PI, TAU};
    const INV_TAU: f64 = 1.0 / TAU;
    let w = a - TAU * libm::floor((a + PI) * INV_TAU);
    // Guard the rounding edge where the result lands exactly on +π.
    if w >= PI {
        w - TAU
    } else {
        w
    }
}

/// The larger of `x` and the number `lo` as libm's `fmax(x, lo)` gives it (IEEE 754-2008
/// maxNum): `lo` where x < lo or x is NaN, else x (so −0 stays −0 against +0). Written as a
/// comparison, the same for one lane and two: in WebAssembly `f64::max` is a call to `fmax`,
/// which spills every register around it, and LLVM may hoist it out of a branch.
#[inline(always)]
pub fn at_least<R: Real>(x: R, lo: R) -> R {
    R::select(x.ge(lo), x, lo)
}

/// The smaller of `x` and the number `hi` as libm's `fmin(x, hi)` gives it: x where x < hi,
/// else `hi` (NaN included). See [`at_least`].
#[inline(always)]
pub fn at_most<R: Real>(x: R, hi: R) -> R {
    R::select(x.lt(hi), x, hi)
}

/// Clamp `x` to [lo, hi]; NaN stays NaN so the guards can catch it.
#[inline(always)]
pub fn clamp<R: Real>(x: R, lo: R, hi: R) -> R {
    R::select(x.lt(lo), lo, R::select(x.gt(hi), hi, x))
}

/// A quick hash of the bits of `values`, continuing from `hash` (a multiply per value in
/// four independent chains, so that a genome of hundreds of genes hashes at the multiplier's
/// throughput, not its latency; values with other hashes differ, values with the same hash
/// are compared bit for bit by whoever needs certainty).
pub fn hash_bits(hash: u64, values: &[f64]) -> u64 {
    const K: u64 = 0x9e37_79b9_7f4a_7c15;
    let mix = |h: u64, v: u64| {
        let h = (h ^ v).wrapping_mul(K);
        h ^ (h >> 29)
    };
    let mut h = [hash, hash ^ 0x243f_6a88_85a3_08d3, hash ^ 0x1319_8a2e_0370_7344, hash ^ 0xa409_3822_299f_31d0];
    let mut quads = values.chunks_exact(4);
    for q in &mut quads {
        for (h, v) in h.iter_mut().zip(q) {
            *h = mix(*h, v.to_bits());
        }
    }
    let mut out = mix(mix(mix(h[0], h[1]), h[2]), h[3]);
    for v in quads.remainder() {
        out = mix(out, v.to_bits());
    }
    mix(out, values.len() as u64)
}

/// True when `a` and `b` hold the same values bit for bit (so −0 differs from +0).
pub fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn at_least_and_at_most_give_the_bits_of_fmax_and_fmin() {
        // libm's fmax and fmin are what f64::max and f64::min call in WebAssembly.
        let values = [0.0, -0.0, 1.0, -1.0, 1e-310, -1e-310, 2.5, f64::INFINITY, f64::NEG_INFINITY, f64::NAN];
        for x in values {
            for bound in values.into_iter().filter(|b| !b.is_nan()) {
                assert_eq!(at_least(x, bound).to_bits(), libm::fmax(x, bound).to_bits(), "max({x}, {bound})");
                assert_eq!(at_most(x, bound).to_bits(), libm::fmin(x, bound).to_bits(), "min({x}, {bound})");
                let lanes = at_least(F64x2::new(x, bound), F64x2::splat(bound));
                assert_eq!(lanes.lane(0).to_bits(), at_least(x, bound).to_bits());
            }
        }
    }
    #[test]
    fn hash_bits_sees_every_value_its_place_and_the_length() {
        let genes: Vec<f64> = (0..29).map(|i| i as f64 * 0.25 - 3.0).collect();
        let base = hash_bits(7, &genes);
        let mut seen = vec![base];
        for i in 0..genes.len() {
            // One bit flipped anywhere, or two neighbours swapped, changes the hash.
            let mut flipped = genes.clone();
            flipped[i] = f64::from_bits(flipped[i].to_bits() ^ 1);
            seen.push(hash_bits(7, &flipped));
            if i + 1 < genes.len() {
                let mut swapped = genes.clone();
                swapped.swap(i, i + 1);
                seen.push(hash_bits(7, &swapped));
            }
        }
        seen.push(hash_bits(8, &genes));
        seen.push(hash_bits(7, &genes[..28]));
        seen.push(hash_bits(7, &[genes.as_slice(), &[0.0]].concat()));
        seen.push(hash_bits(7, &[-0.0]));
        seen.push(hash_bits(7, &[0.0]));
        let count = seen.len();
        seen.sort_unstable();
        seen.dedup();
        assert_eq!(seen.len(), count, "every change gives another hash");
        assert_eq!(hash_bits(7, &genes), base, "the same values, the same hash");
    }
    #[test]
    fn wrap_stays_in_range() {
        for i in -1000..1000 {
            let a = i as f64 * 0.0371;
            let w = wrap_angle(a);
            assert!((-core::f64::consts::PI..core::f64::consts::PI).contains(&w));
            assert!((sin(w) - sin(a)).abs() < 1e-9 && (cos(w) - cos(a)).abs() < 1e-9);
        }
    }
}
