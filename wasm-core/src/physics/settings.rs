//! Physics settings: every [default] of SPEC §2 as a named, documented parameter.

use serde::{Deserialize, Serialize};

/// Which physical model simulates the figure.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum PhysicsModel {
    /// Servoed joint angles (kinematic shape), Newton–Euler for the whole body.
    KinematicShape,
}

/// How ground contact forces enter the integrator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum ContactSolver {
    /// Contact spring, damper and friction treated linearly implicitly (a 3×3 solve per
    /// step): stable at steps far larger than the explicit limit.
    Implicit,
    /// Forces from the current state, semi-implicit Euler. Needs dt ≲ 0.5 ms.
    Explicit,
}

/// Physics parameters. Units are SI.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields, default)]
pub struct PhysicsSettings {
    /// Model choice.
    pub model: PhysicsModel,
    /// Contact treatment.
    pub contact: ContactSolver,
    /// Time step in seconds. Default 5 ms, picked by the convergence study in
    /// BENCHMARKS.md: the largest step whose mean fitness over 200 random controllers
    /// stays within 1% of the dt = 0.1 ms value and whose scripted trajectories stay
    /// within 1 cm of it.
    pub dt: f64,
    /// Simulated duration in seconds. Usually 5.
    pub duration: f64,
    /// Seconds between controller ticks (sensing and rule switching). Usually 0.01.
    pub control_interval: f64,
    /// Gravitational acceleration, m/s². Usually 9.81.
    pub gravity: f64,
    /// Joint speed cap, rad/s. Usually 10.
    pub omega_max: f64,
    /// Ground penalty stiffness k, N/m. Usually 2·10⁴.
    pub ground_stiffness: f64,
    /// Ground penalty damping c, N·s/m. Usually 450.
    pub ground_damping: f64,
    /// Coulomb friction coefficient μ. Usually 1.0.
    pub friction: f64,
    /// Friction regularisation speed v_ε, m/s: below it friction is viscous. Usually 0.05.
    pub friction_velocity: f64,
    /// Guard: a node deeper than this below ground (m) makes the evaluation invalid.
    pub max_depth: f64,
    /// Guard: a node faster than this (m/s) makes the evaluation invalid.
    pub max_speed: f64,
}

impl Default for PhysicsSettings {
    fn default() -> Self {
        PhysicsSettings {
            model: PhysicsModel::KinematicShape,
            contact: ContactSolver::Implicit,
            dt: 0.005,
            duration: 5.0,
            control_interval: 0.01,
            gravity: 9.81,
            omega_max: 10.0,
            ground_stiffness: 2.0e4,
            ground_damping: 450.0,
            friction: 1.0,
            friction_velocity: 0.05,
            max_depth: 0.1,
            max_speed: 50.0,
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
        check("groundStiffness", self.ground_stiffness, 1.0, 1e7)?;
        check("groundDamping", self.ground_damping, 0.0, 1e5)?;
        check("friction", self.friction, 0.0, 10.0)?;
        check("frictionVelocity", self.friction_velocity, 1e-4, 10.0)?;
        check("maxDepth", self.max_depth, 1e-4, 10.0)?;
        check("maxSpeed", self.max_speed, 0.1, 1e4)?;
        if self.steps() > 10_000_000 {
            return Err(format!("physics: {} steps per evaluation is too many; raise dt or shorten the duration", self.steps()));
        }
        Ok(())
    }
}
