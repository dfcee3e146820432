//! The accepted range of a numeric parameter. The core's validation checks its tables of
//! ranges (physics settings, algorithm parameters), and the app's schema is generated from
//! the same tables (see `catalogue`), so the two cannot disagree.

use serde::Serialize;

/// An inclusive range with the parameter's JSON name and unit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Range {
    /// Name in JSON (camelCase).
    pub name: &'static str,
    /// Least accepted value.
    pub min: f64,
    /// Greatest accepted value.
    pub max: f64,
    /// Whole numbers only.
    pub integer: bool,
    /// SI unit or what the number counts ("" for a plain ratio).
    pub unit: &'static str,
}

impl Range {
    /// A range of real numbers.
    pub const fn real(name: &'static str, min: f64, max: f64, unit: &'static str) -> Range {
        Range { name, min, max, integer: false, unit }
    }

    /// A range of whole numbers.
    pub const fn count(name: &'static str, min: f64, max: f64, unit: &'static str) -> Range {
        Range { name, min, max, integer: true, unit }
    }

    /// Whether `v` lies in the range (NaN never does).
    pub fn contains(&self, v: f64) -> bool {
        v >= self.min && v <= self.max && (!self.integer || v.fract() == 0.0)
    }
}
