//! Physics settings: every [default] of the model (docs/physics.md) as a named, documented
//! parameter.

use serde::{Deserialize, Serialize};

/// Which physical model simulates the figure.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum PhysicsModel {
    /// Servoed joint angles (kinematic shape), Newton–Euler for the whole body.
    KinematicShape,
}

/// Physics parameters. Units are SI.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields, default)]
pub struct PhysicsSettings {
    /// Model choice.
    pub model: PhysicsModel,
    /// Time step in seconds. Usually 1/400 (2.5 ms), chosen by the convergence study on
    /// evolved controllers in docs/physics.md. It should divide `control_interval`.
    pub dt: f64,
    /// Simulated duration in seconds. Usually 5.
    pub duration: f64,
    /// Seconds between controller ticks (sensing and rule switching). Usually 0.01.
    pub control_interval: f64,
    /// Gravitational acceleration, m/s². Usually 9.81.
    pub gravity: f64,
    /// Joint speed cap ω_max, rad/s. Usually 10.
    pub omega_max: f64,
    /// Joint acceleration bound α_max, rad/s²: a joint's rate changes by at most
    /// α_max·dt per step, and joints brake at this rate before their limits. Usually 120:
    /// ω_max is reached in 83 ms; a 0.6 m limb accelerating at α_max loads the ground with
    /// about L·α_max/g ≈ 7 body weights on top of the L·ω_max²/g ≈ 6 of a limb turning at
    /// full speed. At 150 the best evolved jumps pushed off with up to 20.9 body weights
    /// (20 ms average); at 120 they stay under 20 (docs/physics.md §2).
    pub alpha_max: f64,
    /// Coulomb friction coefficient μ. Usually 1.0.
    pub friction: f64,
    /// Contact solver tolerance: the solve stops once no contact impulse changes by more
    /// than this fraction of the figure's weight impulse M·g·dt in a sweep. Usually 1e-6.
    pub contact_tolerance: f64,
    /// Contact solver cap on sweeps of its projected Gauss–Seidel stage per step. Usually
    /// 64; that stage only runs when the active-set stage's modes did not settle.
    pub contact_sweeps: u32,
    /// Compliance of the active-set stage's rows, in units of 1/M (velocity per impulse).
    /// Usually 1e-9: only there to make redundant contacts solvable (the least-norm split).
    pub contact_compliance: f64,
    /// Guard: a node deeper below ground than this fraction of the figure's extent makes
    /// the evaluation invalid. Usually 0.05 (rigid contact keeps nodes within about a
    /// millimetre of the ground, so only a failed solve gets there).
    pub depth_guard: f64,
    /// Guard: a node faster than this many times the figure's characteristic speed
    /// ω_max·extent + √(2·g·extent) makes the evaluation invalid. Usually 4 (Mr. Star-Man:
    /// 4 × 16.9 ≈ 68 m/s).
    pub speed_guard: f64,
}

impl Default for PhysicsSettings {
    fn default() -> Self {
        PhysicsSettings {
            model: PhysicsModel::KinematicShape,
            dt: 0.0025,
            duration: 5.0,
            control_interval: 0.01,
            gravity: 9.81,
            omega_max: 10.0,
            alpha_max: 120.0,
            friction: 1.0,
            contact_tolerance: 1e-6,
            contact_sweeps: 64,
            contact_compliance: 1e-9,
            depth_guard: 0.05,
            speed_guard: 4.0,
        }
    }
}

impl PhysicsSettings {
    /// Number of physics steps per simulated run.
    pub fn steps(&self) -> usize {
        libm::round(self.duration / self.dt) as usize
    }

    /// Physics steps per controller tick (at least 1).
    pub fn steps_per_tick(&self) -> usize {
        (libm::round(self.control_interval / self.dt) as usize).max(1)
    }

    /// Check ranges; the message names the parameter and the allowed range.
    pub fn validate(&self) -> Result<(), String> {
        fn check(name: &str, v: f64, lo: f64, hi: f64) -> Result<(), String> {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                Err(format!("physics.{name} is {v}; it must lie in [{lo}, {hi}]"))
            }
        }
        check("dt", self.dt, 1e-5, 0.02)?;
        check("duration", self.duration, 0.01, 120.0)?;
        check("controlInterval", self.control_interval, self.dt, 1.0)?;
        check("gravity", self.gravity, 0.0, 100.0)?;
        check("omegaMax", self.omega_max, 0.01, 100.0)?;
        check("alphaMax", self.alpha_max, 0.1, 1e5)?;
        check("friction", self.friction, 0.0, 10.0)?;
        check("contactTolerance", self.contact_tolerance, 1e-12, 0.1)?;
        check("contactSweeps", self.contact_sweeps as f64, 1.0, 1000.0)?;
        check("contactCompliance", self.contact_compliance, 1e-12, 1e-3)?;
        check("depthGuard", self.depth_guard, 1e-4, 10.0)?;
        check("speedGuard", self.speed_guard, 1e-3, 1e3)?;
        if self.steps() > 10_000_000 {
            return Err(format!(
                "physics: {} steps per evaluation is too many; raise dt or shorten the duration",
                self.steps()
            ));
        }
        Ok(())
    }
}
