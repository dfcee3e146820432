//! Small 2D vector type and angle helpers (and, in [`eigen`], a symmetric eigen-solver).
//! All trigonometry goes through `libm` so that
//! native and WebAssembly builds produce bit-identical results.

pub mod eigen;

use core::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A 2D vector (metres, m/s or newtons depending on use). x to the right, y up.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vec2 {
    /// Horizontal component.
    pub x: f64,
    /// Vertical component (up is positive).
    pub y: f64,
}

impl Vec2 {
    /// The zero vector.
    pub const ZERO: Vec2 = Vec2 { x: 0.0, y: 0.0 };
    /// A vector from components.
    #[inline]
    pub const fn new(x: f64, y: f64) -> Self {
        Vec2 { x, y }
    }
    /// Unit vector at angle `a` (radians, counter-clockwise from +x).
    #[inline]
    pub fn from_angle(a: f64) -> Self {
        Vec2 { x: cos(a), y: sin(a) }
    }
    /// Dot product.
    #[inline]
    pub fn dot(self, o: Vec2) -> f64 {
        self.x * o.x + self.y * o.y
    }
    /// 2D cross product (z component of the 3D cross product).
    #[inline]
    pub fn cross(self, o: Vec2) -> f64 {
        self.x * o.y - self.y * o.x
    }
    /// Counter-clockwise perpendicular, (−y, x).
    #[inline]
    pub fn perp(self) -> Vec2 {
        Vec2 { x: -self.y, y: self.x }
    }
    /// Squared length.
    #[inline]
    pub fn length_squared(self) -> f64 {
        self.dot(self)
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

impl Add for Vec2 {
    type Output = Vec2;
    #[inline]
    fn add(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}
impl Sub for Vec2 {
    type Output = Vec2;
    #[inline]
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}
impl Mul<f64> for Vec2 {
    type Output = Vec2;
    #[inline]
    fn mul(self, s: f64) -> Vec2 {
        Vec2::new(self.x * s, self.y * s)
    }
}
impl Neg for Vec2 {
    type Output = Vec2;
    #[inline]
    fn neg(self) -> Vec2 {
        Vec2::new(-self.x, -self.y)
    }
}
impl AddAssign for Vec2 {
    #[inline]
    fn add_assign(&mut self, o: Vec2) {
        self.x += o.x;
        self.y += o.y;
    }
}
impl SubAssign for Vec2 {
    #[inline]
    fn sub_assign(&mut self, o: Vec2) {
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

/// Clamp `x` to [lo, hi]; NaN stays NaN so the guards can catch it.
#[inline]
pub fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    if x < lo {
        lo
    } else if x > hi {
        hi
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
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
