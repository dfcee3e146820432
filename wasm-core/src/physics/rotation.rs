//! Incremental rotation of unit direction vectors.
//!
//! Each step turns every rod by a small angle. Rotating the stored (cos, sin) pair by a
//! Taylor-series rotation costs a few multiplications instead of two libm calls per rod
//! per step, which is most of the per-step work otherwise. Pure + and × keep it
//! bit-identical across platforms.

use crate::math::{Mask, Real, Select, Vec2};

/// Below this step angle (rad) the Taylor series is used; its error there is a few ulp.
const TAYLOR_LIMIT: f64 = 0.25;
/// Below this the short series suffices (next terms < 1e-19).
const SHORT_LIMIT: f64 = 0.03;

const S3: f64 = 1.0 / 6.0;
const S5: f64 = 1.0 / 20.0;
const S7: f64 = 1.0 / 42.0;
const S9: f64 = 1.0 / 72.0;
const S11: f64 = 1.0 / 110.0;
const C2: f64 = 1.0 / 2.0;
const C4: f64 = 1.0 / 12.0;
const C6: f64 = 1.0 / 30.0;
const C8: f64 = 1.0 / 56.0;
const C10: f64 = 1.0 / 90.0;
const C12: f64 = 1.0 / 132.0;

/// sin and cos of a small angle.
#[inline(always)]
pub fn small_sin_cos(d: f64) -> (f64, f64) {
    let a = d.abs();
    if a < SHORT_LIMIT {
        short_series(d)
    } else if a < TAYLOR_LIMIT {
        long_series(d)
    } else {
        (libm::sin(d), libm::cos(d))
    }
}

/// Joint steps are mostly this small; four terms each reach full precision.
#[inline(always)]
fn short_series<R: Real>(d: R) -> (R, R) {
    let d2 = d * d;
    let one = R::splat(1.0);
    let s = d * (one - d2 * S3 * (one - d2 * S5 * (one - d2 * S7)));
    let c = one - d2 * C2 * (one - d2 * C4 * (one - d2 * C6 * (one - d2 * C8)));
    (s, c)
}

/// Horner form with reciprocal constants: a division costs ~15 cycles on the dependency
/// chain, a multiplication ~4.
#[inline(always)]
fn long_series<R: Real>(d: R) -> (R, R) {
    let d2 = d * d;
    let one = R::splat(1.0);
    let s = d * (one - d2 * S3 * (one - d2 * S5 * (one - d2 * S7 * (one - d2 * S9 * (one - d2 * S11)))));
    let c = one - d2 * C2 * (one - d2 * C4 * (one - d2 * C6 * (one - d2 * C8 * (one - d2 * C10 * (one - d2 * C12)))));
    (s, c)
}

/// [`small_sin_cos`] in every lane: the series in lanes when every lane takes the same one,
/// otherwise lane by lane.
#[inline(always)]
fn small_sin_cos_lanes<R: Real>(d: R) -> (R, R) {
    let a = d.abs();
    if a.lt(R::splat(SHORT_LIMIT)).all() {
        short_series(d)
    } else if (a.ge(R::splat(SHORT_LIMIT)) & a.lt(R::splat(TAYLOR_LIMIT))).all() {
        long_series(d)
    } else {
        let (mut s, mut c) = (d, d);
        for l in 0..R::LANES {
            let (sl, cl) = small_sin_cos(d.lane(l));
            s.set_lane(l, sl);
            c.set_lane(l, cl);
        }
        (s, c)
    }
}

/// Rotate the unit vector `dir` by `delta` radians and pull it back to unit length
/// (one Newton step, no square root), so rounding never accumulates into its length.
#[inline(always)]
pub fn rotate<R: Real>(dir: Vec2<R>, delta: R) -> Vec2<R> {
    let still = delta.eq(R::ZERO);
    if still.all() {
        return dir;
    }
    let (s, c) = small_sin_cos_lanes(delta);
    let r = Vec2::new(dir.x * c - dir.y * s, dir.x * s + dir.y * c);
    Vec2::select(still, dir, r * (R::splat(1.5) - r.length_squared() * 0.5))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_libm() {
        for i in -100..100 {
            let d = i as f64 * 0.0049;
            let (s, c) = small_sin_cos(d);
            assert!((s - libm::sin(d)).abs() < 5e-16, "sin {d}");
            assert!((c - libm::cos(d)).abs() < 5e-16, "cos {d}");
        }
    }

    #[test]
    fn many_small_turns_stay_on_the_circle() {
        let mut v = Vec2::new(1.0, 0.0);
        let mut a = 0.0;
        for i in 0..100_000 {
            let d = 0.003 * libm::sin(i as f64 * 0.01);
            v = rotate(v, d);
            a += d;
        }
        assert!((v.length() - 1.0).abs() < 1e-14);
        assert!((v.x - libm::cos(a)).abs() < 1e-11 && (v.y - libm::sin(a)).abs() < 1e-11);
    }
}
