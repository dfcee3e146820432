//! Physics settings: every [default] of the model (docs/physics.md) as a named, documented
//! parameter.

use crate::range::Range;
use serde::{Deserialize, Serialize};

/// Which physical model simulates the figure.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(rename_all = "camelCase")]
pub enum PhysicsModel {
    /// The study's servos: joint angles follow the controller with unlimited strength
    /// (kinematic shape), Newton–Euler for the whole body (docs/physics.md §1).
    #[serde(rename = "kinematicShape")]
    Kinematic,
    /// Every joint a degree of freedom of the full articulated dynamics, driven by a motor
    /// of limited torque and power (docs/physics.md §11).
    Dynamic,
}

/// Every numeric physics parameter's accepted range. [`PhysicsSettings::validate`] checks
/// these, and the app's schema is generated from them (`catalogue`). The bounds keep an
/// evaluation finite in time (dt, duration) and the model inside what it was tested on.
pub const PHYSICS_RANGES: [Range; 14] = [
    Range::real("dt", 1e-5, 0.02, "s"),
    Range::real("duration", 0.01, 120.0, "s"),
    Range::real("controlInterval", 1e-5, 1.0, "s"),
    Range::real("gravity", 0.0, 100.0, "m/s²"),
    Range::real("omegaMax", 0.01, 100.0, "rad/s"),
    Range::real("alphaMax", 0.1, 1e5, "rad/s²"),
    Range::real("friction", 0.0, 10.0, ""),
    Range::real("contactTolerance", 1e-12, 0.1, ""),
    Range::count("contactSweeps", 1.0, 1000.0, "sweeps"),
    Range::real("contactCompliance", 1e-12, 1e-3, ""),
    Range::real("depthGuard", 1e-4, 10.0, "figure extents"),
    Range::real("speedGuard", 1e-3, 1e3, "characteristic speeds"),
    Range::real("jointStrength", 1e-3, 1e3, "weight × rod length"),
    Range::real("jointPower", 1e-3, 1e4, "weight × √(g × rod length)"),
];

/// Physics parameters. Units are SI.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(rename_all = "camelCase", deny_unknown_fields, default)]
pub struct PhysicsSettings {
    /// Model choice.
    #[cfg_attr(test, ts(as = "Option<_>", optional))]
    pub model: PhysicsModel,
    /// Time step in seconds. Usually 1/400 (2.5 ms), chosen by the convergence study on
    /// evolved controllers in docs/physics.md. It should divide `control_interval`.
    #[cfg_attr(test, ts(as = "Option<_>", optional))]
    pub dt: f64,
    /// Simulated duration in seconds. Usually 5.
    #[cfg_attr(test, ts(as = "Option<_>", optional))]
    pub duration: f64,
    /// Seconds between controller ticks (sensing and rule switching). Usually 0.01.
    #[cfg_attr(test, ts(as = "Option<_>", optional))]
    pub control_interval: f64,
    /// Gravitational acceleration, m/s². Usually 9.81.
    #[cfg_attr(test, ts(as = "Option<_>", optional))]
    pub gravity: f64,
    /// Joint speed cap ω_max, rad/s. Usually 10.
    #[cfg_attr(test, ts(as = "Option<_>", optional))]
    pub omega_max: f64,
    /// Joint acceleration bound α_max, rad/s²: a joint's rate changes by at most
    /// α_max·dt per step, and joints brake at this rate before their limits. Usually 120:
    /// ω_max is reached in 83 ms; a 0.6 m limb accelerating at α_max loads the ground with
    /// about L·α_max/g ≈ 7 body weights on top of the L·ω_max²/g ≈ 6 of a limb turning at
    /// full speed. At 150 the best evolved jumps pushed off with up to 20.9 body weights
    /// (20 ms average); at 120 they stay under 20 (docs/physics.md §2).
    #[cfg_attr(test, ts(as = "Option<_>", optional))]
    pub alpha_max: f64,
    /// Coulomb friction coefficient μ. Usually 1.0.
    #[cfg_attr(test, ts(as = "Option<_>", optional))]
    pub friction: f64,
    /// Contact solver tolerance: the solve stops once no contact impulse changes by more
    /// than this fraction of the figure's weight impulse M·g·dt in a sweep. Usually 1e-6.
    #[cfg_attr(test, ts(as = "Option<_>", optional))]
    pub contact_tolerance: f64,
    /// Contact solver cap on sweeps of its projected Gauss–Seidel stage per step. Usually
    /// 64; that stage only runs when the active-set stage's modes did not settle.
    #[cfg_attr(test, ts(as = "Option<_>", optional))]
    pub contact_sweeps: u32,
    /// Compliance of the active-set stage's rows, in units of 1/M (velocity per impulse).
    /// Usually 1e-9: only there to make redundant contacts solvable (the least-norm split).
    #[cfg_attr(test, ts(as = "Option<_>", optional))]
    pub contact_compliance: f64,
    /// Guard: a node deeper below ground than this fraction of the figure's extent makes
    /// the evaluation invalid. Usually 0.05 (rigid contact keeps nodes within about a
    /// millimetre of the ground, so only a failed solve gets there).
    #[cfg_attr(test, ts(as = "Option<_>", optional))]
    pub depth_guard: f64,
    /// Guard: a node faster than this many times the figure's characteristic speed
    /// ω_max·extent + √(2·g·extent) makes the evaluation invalid. Usually 4 (Mr. Star-Man:
    /// 4 × 16.9 ≈ 68 m/s).
    #[cfg_attr(test, ts(as = "Option<_>", optional))]
    pub speed_guard: f64,
    /// Dynamic model: each joint's motor gives at most τ_max = `joint_strength`·M·g·ℓ of
    /// torque, M the figure's mass and ℓ the length of the rod the joint turns. Usually
    /// 0.8: a person's knee and hip give 250–300 N·m, 0.75–0.9 of body weight times thigh
    /// length. Mr. Star-Man (5 kg, 0.6 m rods): 23.5 N·m per joint, 3 times what holding
    /// its body on two splayed legs needs, 8 times holding a leg out level.
    #[cfg_attr(test, ts(as = "Option<_>", optional))]
    pub joint_strength: f64,
    /// Dynamic model: each joint's motor delivers at most P_max = `joint_power`·M·g·√(g·ℓ)
    /// of power (its torque times the rate it drives). Usually 1.0: a jumper's knee peaks
    /// near 1.5–2 kW (75 kg, 0.45 m thigh: 1.0–1.3 in these units), and a whole elite
    /// jumper near 60 W/kg. Mr. Star-Man: 119 W per joint, two legs 48 W/kg.
    #[cfg_attr(test, ts(as = "Option<_>", optional))]
    pub joint_power: f64,
}

impl Default for PhysicsSettings {
    fn default() -> Self {
        PhysicsSettings {
            model: PhysicsModel::Kinematic,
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
            joint_strength: 0.8,
            joint_power: 1.0,
        }
    }
}

/// Most simulation steps one evaluation may take (duration / dt): a trace of this many
/// steps runs for seconds even natively, and on the page it goes to a worker.
pub const MAX_STEPS: usize = 10_000_000;

impl PhysicsSettings {
    /// Number of physics steps per simulated run.
    pub fn steps(&self) -> usize {
        libm::round(self.duration / self.dt) as usize
    }

    /// Physics steps per controller tick (at least 1).
    pub fn steps_per_tick(&self) -> usize {
        (libm::round(self.control_interval / self.dt) as usize).max(1)
    }

    /// A parameter's value by its JSON name (one of [`PHYSICS_RANGES`]).
    fn value(&self, name: &str) -> f64 {
        match name {
            "dt" => self.dt,
            "duration" => self.duration,
            "controlInterval" => self.control_interval,
            "gravity" => self.gravity,
            "omegaMax" => self.omega_max,
            "alphaMax" => self.alpha_max,
            "friction" => self.friction,
            "contactTolerance" => self.contact_tolerance,
            "contactSweeps" => self.contact_sweeps as f64,
            "contactCompliance" => self.contact_compliance,
            "depthGuard" => self.depth_guard,
            "speedGuard" => self.speed_guard,
            "jointStrength" => self.joint_strength,
            "jointPower" => self.joint_power,
            _ => f64::NAN,
        }
    }

    /// Check ranges; the message names the parameter and the allowed range.
    pub fn validate(&self) -> Result<(), String> {
        for r in &PHYSICS_RANGES {
            let v = self.value(r.name);
            if !r.contains(v) {
                return Err(format!("physics.{} is {v}; it must lie in [{}, {}]", r.name, r.min, r.max));
            }
        }
        if self.control_interval < self.dt {
            return Err(format!(
                "physics.controlInterval is {}; it must be at least the step dt = {}",
                self.control_interval, self.dt
            ));
        }
        if self.steps() > MAX_STEPS {
            return Err(format!(
                "physics: {} steps per evaluation is too many; raise dt or shorten the duration",
                self.steps()
            ));
        }
        Ok(())
    }
}
