//! Joint motors with a strength (docs/physics.md §11.2).
//!
//! The controller's meaning is the study's: a rule gives each joint a target angle θ⁰ and
//! an approach fraction, and the motor asks for the rate that covers that fraction of the
//! distance in one step (the exact solution of θ̇ = (θ⁰ − θ)/τ), at most ω_max, slowed
//! before the joint's limits. An unloaded joint gets that rate exactly, as a servo would.
//! Under load the motor's impulse over a step is bounded: |τ| ≤ τ_max, and
//! |τ·θ̇*| ≤ P_max for the commanded rate θ̇*, so the power it delivers, τ·θ̇ with θ̇
//! between 0 and θ̇* whenever it drives the joint, never exceeds P_max. A joint whose load
//! needs more yields. Each joint is one row of the step's solve with five modes along a
//! monotone relation between its rate v and its impulse λ (θ̇* inside [v_lo, v_hi], the
//! rates that reach the lower and the upper limit within the step):
//!
//! | mode | rate | impulse |
//! |---|---|---|
//! | `LOW` | v = v_lo | λ ≥ b (the limit holds the rest) |
//! | `PUSH_UP` | v_lo < v < θ̇* | λ = +b |
//! | `HOLD` | v = θ̇* | \|λ\| ≤ b |
//! | `PUSH_DOWN` | θ̇* < v < v_hi | λ = −b |
//! | `HIGH` | v = v_hi | λ ≤ −b |
//!
//! with b = dt·min(τ_max, P_max/|θ̇*|). The limits stop a joint without bounce (the
//! limit's impulse does no positive work), as the ground stops a node.

use crate::math::{at_least, at_most};

/// The motor holds the commanded rate.
pub const HOLD: u8 = 0;
/// The motor pushes toward higher angles at its bound and falls short of the rate.
pub const PUSH_UP: u8 = 1;
/// The motor pushes toward lower angles at its bound and falls short of the rate.
pub const PUSH_DOWN: u8 = 2;
/// The joint is at its lower limit, pushed there against the motor.
pub const LOW: u8 = 3;
/// The joint is at its upper limit, pushed there against the motor.
pub const HIGH: u8 = 4;

/// One joint's row for a step.
#[derive(Clone, Copy, Debug, Default)]
pub struct JointRow {
    /// Commanded rate θ̇*, rad/s.
    pub command: f64,
    /// Rate that reaches the lower limit within the step, rad/s (≤ 0 inside the limits).
    pub low: f64,
    /// Rate that reaches the upper limit within the step, rad/s (≥ 0 inside the limits).
    pub high: f64,
    /// The motor's impulse bound b over the step, N·m·s.
    pub bound: f64,
    /// Mode (one of the constants above).
    pub mode: u8,
    /// Joint impulse over the step, motor and limit together, N·m·s.
    pub impulse: f64,
}

impl JointRow {
    /// The row of a joint at angle `theta` within its `limits` (lo, hi) commanded to
    /// `command` (clamped here to the rates that reach the limits), with the motor's
    /// `strength` (τ_max in N·m, P_max in W), for a step of `dt` seconds; `mode` is the
    /// last step's.
    pub fn new(command: f64, theta: f64, limits: (f64, f64), strength: (f64, f64), dt: f64, mode: u8) -> Self {
        let ((lo, hi), (torque_max, power_max)) = (limits, strength);
        let inv_dt = 1.0 / dt;
        let low = at_most((lo - theta) * inv_dt, 0.0);
        let high = at_least((hi - theta) * inv_dt, 0.0);
        let command = command.clamp(low, high);
        let speed = command.abs();
        let torque = if speed * torque_max > power_max { power_max / speed } else { torque_max };
        JointRow { command, low, high, bound: torque * dt, mode, impulse: 0.0 }
    }

    /// True if the mode fixes the rate (and leaves the impulse to the solve).
    #[inline]
    pub fn fixed_rate(&self) -> bool {
        matches!(self.mode, HOLD | LOW | HIGH)
    }

    /// The rate of a fixed-rate mode.
    #[inline]
    pub fn rate(&self) -> f64 {
        match self.mode {
            LOW => self.low,
            HIGH => self.high,
            _ => self.command,
        }
    }

    /// The impulse of a fixed-impulse mode.
    #[inline]
    pub fn push(&self) -> f64 {
        if self.mode == PUSH_UP {
            self.bound
        } else {
            -self.bound
        }
    }

    /// The motor's share of the impulse (the rest is the limit's), N·m·s.
    #[inline]
    pub fn motor_impulse(&self) -> f64 {
        self.impulse.clamp(-self.bound, self.bound)
    }

    /// The mode this row asks for after a solve that gave it rate `v` and, for a fixed
    /// rate, impulse `self.impulse`, with how strongly (in the impulse's units); the
    /// current mode when it is consistent. `slack_v` and `slack_i` are the tolerances.
    pub fn proposal(&self, v: f64, slack_v: f64, slack_i: f64, stiffness: f64) -> (u8, f64) {
        let (b, l) = (self.bound, self.impulse);
        match self.mode {
            HOLD if l > b + slack_i => (PUSH_UP, l - b),
            HOLD if l < -b - slack_i => (PUSH_DOWN, -b - l),
            LOW if l < b - slack_i => (PUSH_UP, b - l),
            HIGH if l > -b + slack_i => (PUSH_DOWN, l + b),
            PUSH_UP if v > self.command + slack_v => (HOLD, (v - self.command) * stiffness),
            PUSH_UP if v < self.low - slack_v => (LOW, (self.low - v) * stiffness),
            PUSH_DOWN if v < self.command - slack_v => (HOLD, (self.command - v) * stiffness),
            PUSH_DOWN if v > self.high + slack_v => (HIGH, (v - self.high) * stiffness),
            m => (m, 0.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bound_takes_the_lesser_of_torque_and_power() {
        let slow = JointRow::new(0.5, 0.0, (-1.0, 1.0), (20.0, 100.0), 0.01, HOLD);
        assert_eq!(slow.bound, 20.0 * 0.01);
        let fast = JointRow::new(10.0, 0.0, (-1.0, 1.0), (20.0, 100.0), 0.01, HOLD);
        assert_eq!(fast.bound, 10.0 * 0.01); // 100 W at 10 rad/s
        assert!(fast.bound / 0.01 * fast.command <= 100.0);
        // A command beyond the limit is held to the rate that reaches it.
        let near = JointRow::new(10.0, 0.99, (-1.0, 1.0), (20.0, 100.0), 0.01, HOLD);
        assert!((near.command - 1.0).abs() < 1e-12);
    }
}
