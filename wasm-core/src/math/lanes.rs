//! Numbers that carry one evaluation (`f64`) or two side by side ([`F64x2`]), so that the
//! physics is written once for both (docs/physics.md §9).
//!
//! IEEE 754 addition, subtraction, multiplication, division and square root are correctly
//! rounded, so a lane of a SIMD operation gives the same bits as the scalar operation on the
//! same operands. Branches become lane selects: both sides are computed by the scalar code's
//! own operations and each lane keeps its side. [`Mask::branch`] takes one side alone when
//! every lane agrees, so the `f64` instance compiles to the scalar code's plain branch.
//! Anything else (`libm`, `f64::max`/`min`, whose signed zeros are platform-defined) runs per
//! lane on the scalar function ([`Real::map`]). No operation is ever fused: Rust never
//! contracts a·b + c into a fused multiply-add, and WebAssembly has none.

use core::ops::{Add, AddAssign, BitAnd, BitOr, Div, Mul, Neg, Not, Sub, SubAssign};

/// Per-lane truth values: `bool` for one lane, [`M64x2`] for two.
pub trait Mask: Copy + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self> {
    /// True in some lane.
    fn any(self) -> bool;
    /// True in every lane.
    fn all(self) -> bool;
    /// Lane by lane, `a()` where true and `b()` where false; a side no lane takes is not
    /// computed (for `bool`, the plain `if`).
    fn branch<T: Select<Self>>(self, a: impl FnOnce() -> T, b: impl FnOnce() -> T) -> T;
}

/// [`Mask::branch`] for several lanes. Each side's code appears once, so that both stay
/// inlined.
#[inline(always)]
fn branch_lanes<M: Mask, T: Select<M>>(m: M, a: impl FnOnce() -> T, b: impl FnOnce() -> T) -> T {
    let x = if m.any() { Some(a()) } else { None };
    let y = if m.all() { None } else { Some(b()) };
    match (x, y) {
        (Some(x), Some(y)) => T::select(m, x, y),
        (Some(x), None) => x,
        (None, Some(y)) => y,
        (None, None) => unreachable!("a mask is true in some lane or false in some lane"),
    }
}

/// Values that a [`Mask`] picks from lane by lane.
pub trait Select<M>: Copy {
    /// `a` in the lanes where `m` is true, `b` elsewhere.
    fn select(m: M, a: Self, b: Self) -> Self;
}

/// A number type of the physics: `f64` (one evaluation) or [`F64x2`] (two).
pub trait Real:
    Copy
    + Select<Self::Mask>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// Its truth values.
    type Mask: Mask;
    /// Lanes.
    const LANES: usize;
    /// 0 in every lane.
    const ZERO: Self;
    /// `x` in every lane.
    fn splat(x: f64) -> Self;
    /// Lane `l`.
    fn lane(self, l: usize) -> f64;
    /// Set lane `l` to `x`.
    fn set_lane(&mut self, l: usize, x: f64);
    /// `self < o` per lane.
    fn lt(self, o: Self) -> Self::Mask;
    /// `self <= o` per lane.
    fn le(self, o: Self) -> Self::Mask;
    /// `self > o` per lane.
    fn gt(self, o: Self) -> Self::Mask;
    /// `self >= o` per lane.
    fn ge(self, o: Self) -> Self::Mask;
    /// `self == o` per lane.
    fn eq(self, o: Self) -> Self::Mask;
    /// `self != o` per lane.
    fn ne(self, o: Self) -> Self::Mask;
    /// |self| (clears the sign bit).
    fn abs(self) -> Self;
    /// Correctly rounded square root (IEEE 754: the bits of `libm::sqrt`, in one instruction
    /// where libm would run its software square root, as in WebAssembly).
    fn sqrt(self) -> Self;
    /// True where finite.
    fn is_finite(self) -> Self::Mask;
    /// `f` applied to every lane.
    fn map(self, f: impl Fn(f64) -> f64) -> Self;
}

impl Mask for bool {
    #[inline(always)]
    fn any(self) -> bool {
        self
    }
    #[inline(always)]
    fn all(self) -> bool {
        self
    }
    #[inline(always)]
    fn branch<T: Select<bool>>(self, a: impl FnOnce() -> T, b: impl FnOnce() -> T) -> T {
        if self {
            a()
        } else {
            b()
        }
    }
}

impl Select<bool> for f64 {
    #[inline(always)]
    fn select(m: bool, a: f64, b: f64) -> f64 {
        if m {
            a
        } else {
            b
        }
    }
}

impl Real for f64 {
    type Mask = bool;
    const LANES: usize = 1;
    const ZERO: f64 = 0.0;
    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn lane(self, _: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn set_lane(&mut self, _: usize, x: f64) {
        *self = x;
    }
    #[inline(always)]
    fn lt(self, o: f64) -> bool {
        self < o
    }
    #[inline(always)]
    fn le(self, o: f64) -> bool {
        self <= o
    }
    #[inline(always)]
    fn gt(self, o: f64) -> bool {
        self > o
    }
    #[inline(always)]
    fn ge(self, o: f64) -> bool {
        self >= o
    }
    #[inline(always)]
    fn eq(self, o: f64) -> bool {
        self == o
    }
    #[inline(always)]
    fn ne(self, o: f64) -> bool {
        self != o
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> f64 {
        f(self)
    }
}

impl<M, A: Select<M>, B: Select<M>> Select<M> for (A, B)
where
    M: Copy,
{
    #[inline(always)]
    fn select(m: M, a: Self, b: Self) -> Self {
        (A::select(m, a.0, b.0), B::select(m, a.1, b.1))
    }
}

impl<M: Copy, T: Select<M>, const N: usize> Select<M> for [T; N] {
    #[inline(always)]
    fn select(m: M, a: Self, b: Self) -> Self {
        core::array::from_fn(|i| T::select(m, a[i], b[i]))
    }
}

pub use lanes2::{F64x2, M64x2};

/// A mask that is true in every lane, known at compile time: a select by it is its first
/// side, so lane code written over a mask type runs without selects where the lanes agree.
#[derive(Clone, Copy, Debug)]
pub struct Every;

impl Select<Every> for F64x2 {
    #[inline(always)]
    fn select(_: Every, a: F64x2, _: F64x2) -> F64x2 {
        a
    }
}

/// Two f64 lanes in one simd128 register.
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
mod lanes2 {
    use super::{Mask, Real, Select};
    use core::arch::wasm32::*;
    use core::ops::{Add, AddAssign, BitAnd, BitOr, Div, Mul, Neg, Not, Sub, SubAssign};

    /// Two f64 lanes.
    #[derive(Clone, Copy, Debug)]
    #[repr(transparent)]
    pub struct F64x2(v128);

    /// Two lanes of truth values (all bits set or clear).
    #[derive(Clone, Copy, Debug)]
    #[repr(transparent)]
    pub struct M64x2(v128);

    impl F64x2 {
        /// Lanes `a` and `b`.
        #[inline(always)]
        pub fn new(a: f64, b: f64) -> F64x2 {
            F64x2(f64x2(a, b))
        }
    }

    impl M64x2 {
        /// False in both lanes.
        pub const NONE: M64x2 = M64x2(i64x2(0, 0));
        /// Lanes `a` and `b`.
        #[inline(always)]
        pub fn new(a: bool, b: bool) -> M64x2 {
            M64x2(i64x2(-(a as i64), -(b as i64)))
        }
        /// Lane `l`.
        #[inline(always)]
        pub fn lane(self, l: usize) -> bool {
            if l == 0 {
                i64x2_extract_lane::<0>(self.0) != 0
            } else {
                i64x2_extract_lane::<1>(self.0) != 0
            }
        }
    }

    /// `F64x2 op F64x2` and `F64x2 op f64` (the scalar in both lanes).
    macro_rules! binary {
        ($trait:ident, $method:ident, $op:ident) => {
            impl $trait for F64x2 {
                type Output = F64x2;
                #[inline(always)]
                fn $method(self, o: F64x2) -> F64x2 {
                    F64x2($op(self.0, o.0))
                }
            }
            impl $trait<f64> for F64x2 {
                type Output = F64x2;
                #[inline(always)]
                fn $method(self, o: f64) -> F64x2 {
                    F64x2($op(self.0, f64x2_splat(o)))
                }
            }
        };
    }
    /// `F64x2 op= F64x2`.
    macro_rules! assign {
        ($assign:ident, $assign_method:ident, $op:ident) => {
            impl $assign for F64x2 {
                #[inline(always)]
                fn $assign_method(&mut self, o: F64x2) {
                    self.0 = $op(self.0, o.0);
                }
            }
        };
    }
    binary!(Add, add, f64x2_add);
    binary!(Sub, sub, f64x2_sub);
    binary!(Mul, mul, f64x2_mul);
    binary!(Div, div, f64x2_div);
    assign!(AddAssign, add_assign, f64x2_add);
    assign!(SubAssign, sub_assign, f64x2_sub);
    impl Neg for F64x2 {
        type Output = F64x2;
        #[inline(always)]
        fn neg(self) -> F64x2 {
            F64x2(f64x2_neg(self.0))
        }
    }

    impl BitAnd for M64x2 {
        type Output = M64x2;
        #[inline(always)]
        fn bitand(self, o: M64x2) -> M64x2 {
            M64x2(v128_and(self.0, o.0))
        }
    }
    impl BitOr for M64x2 {
        type Output = M64x2;
        #[inline(always)]
        fn bitor(self, o: M64x2) -> M64x2 {
            M64x2(v128_or(self.0, o.0))
        }
    }
    impl Not for M64x2 {
        type Output = M64x2;
        #[inline(always)]
        fn not(self) -> M64x2 {
            M64x2(v128_not(self.0))
        }
    }
    impl Mask for M64x2 {
        #[inline(always)]
        fn any(self) -> bool {
            v128_any_true(self.0)
        }
        #[inline(always)]
        fn all(self) -> bool {
            i64x2_all_true(self.0)
        }
        #[inline(always)]
        fn branch<T: Select<M64x2>>(self, a: impl FnOnce() -> T, b: impl FnOnce() -> T) -> T {
            super::branch_lanes(self, a, b)
        }
    }
    impl Select<M64x2> for F64x2 {
        #[inline(always)]
        fn select(m: M64x2, a: F64x2, b: F64x2) -> F64x2 {
            F64x2(v128_bitselect(a.0, b.0, m.0))
        }
    }
    impl Select<M64x2> for M64x2 {
        #[inline(always)]
        fn select(m: M64x2, a: M64x2, b: M64x2) -> M64x2 {
            M64x2(v128_bitselect(a.0, b.0, m.0))
        }
    }

    impl Real for F64x2 {
        type Mask = M64x2;
        const LANES: usize = 2;
        const ZERO: F64x2 = F64x2(f64x2(0.0, 0.0));
        #[inline(always)]
        fn splat(x: f64) -> F64x2 {
            F64x2(f64x2_splat(x))
        }
        #[inline(always)]
        fn lane(self, l: usize) -> f64 {
            if l == 0 {
                f64x2_extract_lane::<0>(self.0)
            } else {
                f64x2_extract_lane::<1>(self.0)
            }
        }
        #[inline(always)]
        fn set_lane(&mut self, l: usize, x: f64) {
            self.0 = if l == 0 { f64x2_replace_lane::<0>(self.0, x) } else { f64x2_replace_lane::<1>(self.0, x) };
        }
        #[inline(always)]
        fn lt(self, o: F64x2) -> M64x2 {
            M64x2(f64x2_lt(self.0, o.0))
        }
        #[inline(always)]
        fn le(self, o: F64x2) -> M64x2 {
            M64x2(f64x2_le(self.0, o.0))
        }
        #[inline(always)]
        fn gt(self, o: F64x2) -> M64x2 {
            M64x2(f64x2_gt(self.0, o.0))
        }
        #[inline(always)]
        fn ge(self, o: F64x2) -> M64x2 {
            M64x2(f64x2_ge(self.0, o.0))
        }
        #[inline(always)]
        fn eq(self, o: F64x2) -> M64x2 {
            M64x2(f64x2_eq(self.0, o.0))
        }
        #[inline(always)]
        fn ne(self, o: F64x2) -> M64x2 {
            M64x2(f64x2_ne(self.0, o.0))
        }
        #[inline(always)]
        fn abs(self) -> F64x2 {
            F64x2(f64x2_abs(self.0))
        }
        #[inline(always)]
        fn sqrt(self) -> F64x2 {
            F64x2(f64x2_sqrt(self.0))
        }
        #[inline(always)]
        fn is_finite(self) -> M64x2 {
            // |x| < ∞ is false for ±∞ and NaN.
            M64x2(f64x2_lt(f64x2_abs(self.0), f64x2_splat(f64::INFINITY)))
        }
        #[inline(always)]
        fn map(self, f: impl Fn(f64) -> f64) -> F64x2 {
            F64x2::new(f(self.lane(0)), f(self.lane(1)))
        }
    }
}

/// Two f64 lanes in a plain array (LLVM keeps them in one SSE2 or NEON register).
#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
mod lanes2 {
    use super::{Mask, Real, Select};
    use core::ops::{Add, AddAssign, BitAnd, BitOr, Div, Mul, Neg, Not, Sub, SubAssign};

    /// Two f64 lanes.
    #[derive(Clone, Copy, Debug)]
    #[repr(C, align(16))]
    pub struct F64x2([f64; 2]);

    /// Two lanes of truth values (all bits set or clear).
    #[derive(Clone, Copy, Debug)]
    #[repr(C, align(16))]
    pub struct M64x2([u64; 2]);

    impl F64x2 {
        /// Lanes `a` and `b`.
        #[inline(always)]
        pub fn new(a: f64, b: f64) -> F64x2 {
            F64x2([a, b])
        }
    }

    impl M64x2 {
        /// False in both lanes.
        pub const NONE: M64x2 = M64x2([0, 0]);
        /// Lanes `a` and `b`.
        #[inline(always)]
        pub fn new(a: bool, b: bool) -> M64x2 {
            M64x2([(a as u64).wrapping_neg(), (b as u64).wrapping_neg()])
        }
        /// Lane `l`.
        #[inline(always)]
        pub fn lane(self, l: usize) -> bool {
            self.0[l & 1] != 0
        }
    }

    #[inline(always)]
    fn each(a: F64x2, f: impl Fn(f64) -> f64) -> F64x2 {
        F64x2([f(a.0[0]), f(a.0[1])])
    }
    #[inline(always)]
    fn pair(a: F64x2, b: F64x2, f: impl Fn(f64, f64) -> f64) -> F64x2 {
        F64x2([f(a.0[0], b.0[0]), f(a.0[1], b.0[1])])
    }
    #[inline(always)]
    fn test(a: F64x2, b: F64x2, f: impl Fn(f64, f64) -> bool) -> M64x2 {
        M64x2::new(f(a.0[0], b.0[0]), f(a.0[1], b.0[1]))
    }

    macro_rules! binary {
        ($trait:ident, $method:ident, $op:tt) => {
            impl $trait for F64x2 {
                type Output = F64x2;
                #[inline(always)]
                fn $method(self, o: F64x2) -> F64x2 {
                    pair(self, o, |a, b| a $op b)
                }
            }
            impl $trait<f64> for F64x2 {
                type Output = F64x2;
                #[inline(always)]
                fn $method(self, o: f64) -> F64x2 {
                    each(self, |a| a $op o)
                }
            }
        };
    }
    binary!(Add, add, +);
    binary!(Sub, sub, -);
    binary!(Mul, mul, *);
    binary!(Div, div, /);
    impl AddAssign for F64x2 {
        #[inline(always)]
        fn add_assign(&mut self, o: F64x2) {
            *self = *self + o;
        }
    }
    impl SubAssign for F64x2 {
        #[inline(always)]
        fn sub_assign(&mut self, o: F64x2) {
            *self = *self - o;
        }
    }
    impl Neg for F64x2 {
        type Output = F64x2;
        #[inline(always)]
        fn neg(self) -> F64x2 {
            each(self, |a| -a)
        }
    }

    impl BitAnd for M64x2 {
        type Output = M64x2;
        #[inline(always)]
        fn bitand(self, o: M64x2) -> M64x2 {
            M64x2([self.0[0] & o.0[0], self.0[1] & o.0[1]])
        }
    }
    impl BitOr for M64x2 {
        type Output = M64x2;
        #[inline(always)]
        fn bitor(self, o: M64x2) -> M64x2 {
            M64x2([self.0[0] | o.0[0], self.0[1] | o.0[1]])
        }
    }
    impl Not for M64x2 {
        type Output = M64x2;
        #[inline(always)]
        fn not(self) -> M64x2 {
            M64x2([!self.0[0], !self.0[1]])
        }
    }
    impl Mask for M64x2 {
        #[inline(always)]
        fn any(self) -> bool {
            (self.0[0] | self.0[1]) != 0
        }
        #[inline(always)]
        fn all(self) -> bool {
            (self.0[0] & self.0[1]) != 0
        }
        #[inline(always)]
        fn branch<T: Select<M64x2>>(self, a: impl FnOnce() -> T, b: impl FnOnce() -> T) -> T {
            super::branch_lanes(self, a, b)
        }
    }
    impl Select<M64x2> for F64x2 {
        #[inline(always)]
        fn select(m: M64x2, a: F64x2, b: F64x2) -> F64x2 {
            F64x2([if m.0[0] != 0 { a.0[0] } else { b.0[0] }, if m.0[1] != 0 { a.0[1] } else { b.0[1] }])
        }
    }
    impl Select<M64x2> for M64x2 {
        #[inline(always)]
        fn select(m: M64x2, a: M64x2, b: M64x2) -> M64x2 {
            M64x2([(a.0[0] & m.0[0]) | (b.0[0] & !m.0[0]), (a.0[1] & m.0[1]) | (b.0[1] & !m.0[1])])
        }
    }

    impl Real for F64x2 {
        type Mask = M64x2;
        const LANES: usize = 2;
        const ZERO: F64x2 = F64x2([0.0, 0.0]);
        #[inline(always)]
        fn splat(x: f64) -> F64x2 {
            F64x2([x, x])
        }
        #[inline(always)]
        fn lane(self, l: usize) -> f64 {
            self.0[l & 1]
        }
        #[inline(always)]
        fn set_lane(&mut self, l: usize, x: f64) {
            self.0[l & 1] = x;
        }
        #[inline(always)]
        fn lt(self, o: F64x2) -> M64x2 {
            test(self, o, |a, b| a < b)
        }
        #[inline(always)]
        fn le(self, o: F64x2) -> M64x2 {
            test(self, o, |a, b| a <= b)
        }
        #[inline(always)]
        fn gt(self, o: F64x2) -> M64x2 {
            test(self, o, |a, b| a > b)
        }
        #[inline(always)]
        fn ge(self, o: F64x2) -> M64x2 {
            test(self, o, |a, b| a >= b)
        }
        #[inline(always)]
        fn eq(self, o: F64x2) -> M64x2 {
            test(self, o, |a, b| a == b)
        }
        #[inline(always)]
        fn ne(self, o: F64x2) -> M64x2 {
            test(self, o, |a, b| a != b)
        }
        #[inline(always)]
        fn abs(self) -> F64x2 {
            each(self, f64::abs)
        }
        #[inline(always)]
        fn sqrt(self) -> F64x2 {
            each(self, f64::sqrt)
        }
        #[inline(always)]
        fn is_finite(self) -> M64x2 {
            M64x2::new(self.0[0].is_finite(), self.0[1].is_finite())
        }
        #[inline(always)]
        fn map(self, f: impl Fn(f64) -> f64) -> F64x2 {
            each(self, f)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Awkward operands: signed zeros, infinities, NaN, subnormals, and ordinary values.
    const VALUES: [f64; 12] =
        [0.0, -0.0, 1.0, -2.5, 1e-310, -1e300, f64::INFINITY, f64::NEG_INFINITY, f64::NAN, 0.1, 3.0, -7e-5];

    #[test]
    fn every_lane_gives_the_scalar_bits() {
        for &a in &VALUES {
            for &b in &VALUES {
                let (x, y) = (F64x2::new(a, b), F64x2::new(b, a));
                let same = |v: F64x2, s0: f64, s1: f64| {
                    assert_eq!((v.lane(0).to_bits(), v.lane(1).to_bits()), (s0.to_bits(), s1.to_bits()), "{a} {b}")
                };
                same(x + y, a + b, b + a);
                same(x - y, a - b, b - a);
                same(x * y, a * b, b * a);
                same(x / y, a / b, b / a);
                same(x * 0.5, a * 0.5, b * 0.5);
                same(-x, -a, -b);
                same(Real::abs(x), a.abs(), b.abs());
                same(Real::sqrt(x), libm::sqrt(a), libm::sqrt(b));
                same(F64x2::new(Real::sqrt(a), Real::sqrt(b)), libm::sqrt(a), libm::sqrt(b));
                let m = x.lt(y);
                assert_eq!((m.lane(0), m.lane(1)), (a < b, b < a));
                let m = x.ge(y);
                assert_eq!((m.lane(0), m.lane(1)), (a >= b, b >= a));
                let m = Real::is_finite(x);
                assert_eq!((m.lane(0), m.lane(1)), (a.is_finite(), b.is_finite()));
                same(F64x2::select(M64x2::new(true, false), x, y), a, a);
                same(F64x2::select(M64x2::new(false, true), x, y), b, b);
            }
        }
    }

    #[test]
    fn the_square_root_instruction_gives_libms_bits() {
        // Random bit patterns over the whole positive range, subnormals included.
        let mut rng = crate::rng::Rng::new(11);
        for _ in 0..200_000 {
            let x = f64::from_bits(rng.next_u64() >> 1);
            assert_eq!(Real::sqrt(x).to_bits(), libm::sqrt(x).to_bits(), "{x:e}");
        }
    }

    #[test]
    fn masks_combine_lane_by_lane() {
        let (t, f) = (M64x2::new(true, false), M64x2::new(false, true));
        assert!((t | f).all() && !(t & f).any() && (!t).lane(1) && !(!t).lane(0));
        assert!(t.any() && !t.all() && M64x2::new(true, true).all());
        let picked = t.branch(|| F64x2::splat(1.0), || F64x2::splat(2.0));
        assert_eq!((picked.lane(0), picked.lane(1)), (1.0, 2.0));
    }
}
