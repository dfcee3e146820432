//! Audit of a motion: what the physics did while a controller moved the figure (ground
//! forces while pushing off, landing impulses, flights, take-off speeds against the
//! figure's kinematic bound) and how much the fitness depends on the step and on the
//! contact solver's parameters. Evolution exploits whatever the model gets wrong; these
//! numbers make such exploits visible (docs/physics.md, "Auditing evolved motions").

use crate::physics::{Invalid, PhysicsModel, PhysicsSettings, World};
use crate::scenario::{Config, ConfigError, Scenario};
use serde::Serialize;

/// Length of the window over which push-off forces are averaged, s.
pub const PUSH_WINDOW: f64 = 0.02;

/// Steps of a node's landing: it arrives in the first and is stopped in the second.
const LANDING_STEPS: usize = 2;

/// What happened physically in one motion.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(rename_all = "camelCase")]
pub struct MotionStats {
    /// Fitness (−∞ when invalid; serialised as null).
    #[cfg_attr(test, ts(type = "number | null"))]
    pub fitness: f64,
    /// Why the motion is invalid, if it is.
    pub invalid: Option<&'static str>,
    /// Highest push-off force: the summed ground force averaged over [`PUSH_WINDOW`] while
    /// the figure pushes off (every step of the window in contact, with the centre of mass
    /// rising and no node landing), in body weights.
    pub push_force: f64,
    /// Largest impulse of a step in which a node lands (its first two steps on the ground),
    /// summed over all nodes, in body-weight seconds (N·s / (M·g)). A rigid contact takes
    /// up a landing at once, so these are impulses, not bounded forces.
    pub landing_impulse: f64,
    /// Airborne phases lasting at least [`PUSH_WINDOW`].
    pub flights: usize,
    /// Fastest upward centre-of-mass speed at a take-off, m/s (0 without one).
    pub takeoff_speed: f64,
    /// The figure's kinematic bound at that take-off ([`World::takeoff_bound`]), m/s.
    pub takeoff_bound: f64,
    /// Largest ratio of take-off speed to the kinematic bound over all take-offs.
    pub takeoff_ratio: f64,
    /// Steps whose contact solve needed the Gauss–Seidel stage.
    pub unsettled_steps: usize,
    /// Highest summed ground force averaged over [`PUSH_WINDOW`], over every step, landings
    /// included, in body weights.
    pub window_force: f64,
    /// Highest summed ground force of one step (its impulse / dt), in body weights: for a
    /// landing an impulse, which grows as 1/dt.
    pub step_force: f64,
    /// Take-off speed against the fastest the figure's strength allows at the take-off with
    /// the fastest ratio: by work and energy, ½·M·v² ≤ E₀ − M·g·y + Σ P_max·T, with E₀ the
    /// mechanical energy when the stance began, y the centre of mass's height at take-off and
    /// T the stance's duration (every motor at full power throughout), m/s. Computed for
    /// either model with the settings' joint power (for the study's servos: what a figure of
    /// that strength could do).
    pub strength_bound: f64,
    /// Largest ratio of take-off speed to [`strength_bound`](Self::strength_bound).
    pub strength_ratio: f64,
    /// Dynamic model: the motors' work over the motion, J.
    pub motor_work: f64,
    /// Dynamic model: the ground's largest work in a step, J (≤ 0 up to rounding).
    pub contact_work: f64,
    /// Dynamic model: the energy balance's largest residual in a step, J (≤ 0 up to rounding).
    pub energy_residual: f64,
    /// Dynamic model: energy the steps' correction removed over the motion, J.
    pub energy_correction: f64,
    /// Dynamic model: the largest power a motor delivered, per kilogram of the figure, W/kg.
    pub peak_power: f64,
}

/// The physical record of `genome`'s motion in `scenario`.
pub fn motion_stats(scenario: &Scenario, genome: &[f64]) -> MotionStats {
    let world0 = scenario.initial_world();
    let dt = scenario.config.physics.dt;
    let g = scenario.config.physics.gravity.max(9.81);
    let g_actual = scenario.config.physics.gravity;
    let weight = world0.body.mass * g;
    let window = ((PUSH_WINDOW / dt).round() as usize).max(1);
    let mut forces = vec![0.0; window];
    let (mut pushing_run, mut air_run, mut step) = (0usize, 0usize, 0usize);
    let mut stats = MotionStats {
        fitness: 0.0,
        invalid: None,
        push_force: 0.0,
        landing_impulse: 0.0,
        flights: 0,
        takeoff_speed: 0.0,
        takeoff_bound: 0.0,
        takeoff_ratio: 0.0,
        unsettled_steps: 0,
        window_force: 0.0,
        step_force: 0.0,
        strength_bound: 0.0,
        strength_ratio: 0.0,
        motor_work: 0.0,
        contact_work: f64::NEG_INFINITY,
        energy_residual: f64::NEG_INFINITY,
        energy_correction: 0.0,
        peak_power: 0.0,
    };
    let dynamic = scenario.config.physics.model == PhysicsModel::Dynamic;
    let mass = world0.body.mass;
    let power: f64 =
        (0..world0.rod_count()).filter(|&r| r != world0.reference()).map(|r| world0.motor_bounds(r).1).sum();
    // Mechanical energy when the current stance began, and its steps.
    let mut stance: Option<(f64, usize)> = None;
    let mut pushed = vec![0usize; world0.node_count()]; // steps each node has pushed in a row
                                                        // The world before the current step (the pose its contact solve used), and the pose
                                                        // at the start of the last contact step.
    let mut before = world0.clone();
    let mut last_contact: Option<(World, World)> = None;
    let eval = scenario.evaluate_observed(genome, |w| {
        let touching = w.touching();
        // A node's first two steps on the ground are its landing: a speculative contact
        // brings it exactly to the ground in the first and stops it in the second. Rigid
        // contact takes a landing up at once, on every node in contact, so the whole
        // impulse of such a step is a landing impulse and no push-off window runs through it.
        let impulses = w.normal_impulse();
        let mut arrival = false;
        for (steps, &j) in pushed.iter_mut().zip(impulses) {
            *steps = if j > 0.0 { *steps + 1 } else { 0 };
            arrival |= (1..=LANDING_STEPS).contains(steps);
        }
        let total: f64 = impulses.iter().sum();
        forces[step % window] = total / dt;
        stats.step_force = stats.step_force.max(total / dt / weight);
        if step + 1 >= window {
            stats.window_force = stats.window_force.max(forces.iter().sum::<f64>() / window as f64 / weight);
        }
        if dynamic {
            let b = &w.motors.balance;
            stats.motor_work += b.motor_work;
            stats.contact_work = stats.contact_work.max(b.contact_work);
            stats.energy_residual = stats.energy_residual.max(b.residual());
            stats.energy_correction += b.correction;
            stats.peak_power = stats.peak_power.max(b.peak_power / mass);
        }
        if arrival {
            stats.landing_impulse = stats.landing_impulse.max(total / weight);
        }
        step += 1;
        if w.scratch.sweeps > 0 {
            stats.unsettled_steps += 1;
        }
        if touching {
            if air_run >= window {
                stats.flights += 1;
            }
            air_run = 0;
            pushing_run = if w.state.vel.y > 0.0 && !arrival { pushing_run + 1 } else { 0 };
            if pushing_run >= window {
                let mean = forces.iter().sum::<f64>() / window as f64;
                stats.push_force = stats.push_force.max(mean / weight);
            }
            last_contact = Some((before.clone(), w.clone()));
            let started = stance.map_or_else(|| energy_of(&before), |(e, _)| e);
            stance = Some((started, stance.map_or(1, |(_, n)| n + 1)));
        } else {
            pushing_run = 0;
            if air_run == 0 {
                if let Some((pose, after)) = last_contact.take() {
                    takeoff(&pose, &after, &mut stats);
                    if let Some((started, steps)) = stance {
                        let budget = started - mass * g_actual * after.state.com.y + power * steps as f64 * dt;
                        let bound = libm::sqrt(2.0 * budget.max(0.0) / mass);
                        let speed = after.state.vel.y;
                        if speed > 0.0 && speed / bound > stats.strength_ratio {
                            stats.strength_ratio = speed / bound;
                            stats.strength_bound = bound;
                        }
                    }
                }
                stance = None;
            }
            air_run += 1;
        }
        before = w.clone();
    });
    if air_run >= window {
        stats.flights += 1;
    }
    if !dynamic {
        stats.contact_work = 0.0;
        stats.energy_residual = 0.0;
    }
    stats.fitness = eval.fitness;
    stats.invalid = eval.invalid.map(Invalid::message);
    stats
}

/// Mechanical energy of `world` after a step, J.
fn energy_of(world: &World) -> f64 {
    let mut w = world.clone();
    w.refresh();
    w.energy()
}

/// Account for the take-off after the contact step that started at `pose` and ended at
/// `after`: the speed it left with, against the kinematic bound in the pose its contact
/// solve used, on the nodes that pushed in it.
fn takeoff(pose: &World, after: &World, stats: &mut MotionStats) {
    let speed = after.state.vel.y;
    if speed <= 0.0 {
        return;
    }
    let stance: Vec<usize> =
        after.normal_impulse().iter().enumerate().filter(|(_, &j)| j > 0.0).map(|(i, _)| i).collect();
    let mut pose = pose.clone();
    pose.refresh();
    let bound = pose.takeoff_bound(&stance);
    if speed > stats.takeoff_speed {
        stats.takeoff_speed = speed;
        stats.takeoff_bound = bound;
    }
    stats.takeoff_ratio = stats.takeoff_ratio.max(speed / bound);
}

/// One variant of the physics an audit re-simulates with.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(rename_all = "camelCase")]
pub struct Variant {
    /// What was changed, e.g. `"dt/4"` or `"contactTolerance×4"`.
    pub name: String,
    /// The fitness there (null when invalid).
    #[cfg_attr(test, ts(type = "number | null"))]
    pub fitness: f64,
    /// Relative change against the audited fitness, |f′ − f| / |f| (∞, serialised as
    /// null, when exactly one of them is invalid).
    #[cfg_attr(test, ts(type = "number | null"))]
    pub change: f64,
}

/// A motion's audit: its physical record and its fitness under varied physics.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(rename_all = "camelCase")]
pub struct Audit {
    /// The motion at the configured physics.
    pub stats: MotionStats,
    /// The fitness at a finer step and with each contact parameter scaled by ¼ and 4.
    pub variants: Vec<Variant>,
}

impl Audit {
    /// The variant `name`, if audited.
    pub fn variant(&self, name: &str) -> Option<&Variant> {
        self.variants.iter().find(|v| v.name == name)
    }

    /// Largest relative change among the contact-parameter variants.
    pub fn contact_spread(&self) -> f64 {
        self.variants.iter().filter(|v| v.name.starts_with("contact")).map(|v| v.change).fold(0.0, f64::max)
    }
}

/// The physics variants of an audit: the step divided by `refine` (which keeps the
/// control interval a whole number of steps) and each remaining contact parameter scaled
/// by ¼ and by 4.
pub fn variants(physics: &PhysicsSettings, refine: u32) -> Vec<(String, PhysicsSettings)> {
    let mut out = vec![(format!("dt/{refine}"), PhysicsSettings { dt: physics.dt / refine as f64, ..physics.clone() })];
    for (factor, label) in [(0.25, "¼"), (4.0, "4")] {
        out.push((
            format!("contactTolerance×{label}"),
            PhysicsSettings { contact_tolerance: physics.contact_tolerance * factor, ..physics.clone() },
        ));
        out.push((
            format!("contactSweeps×{label}"),
            PhysicsSettings {
                contact_sweeps: ((physics.contact_sweeps as f64 * factor).round() as u32).max(1),
                ..physics.clone()
            },
        ));
        out.push((
            format!("contactCompliance×{label}"),
            PhysicsSettings { contact_compliance: physics.contact_compliance * factor, ..physics.clone() },
        ));
    }
    out
}

/// Audit `genome` under `config`, re-simulating at dt/`refine` and with the contact
/// parameters perturbed.
pub fn audit(config: &Config, genome: &[f64], refine: u32) -> Result<Audit, ConfigError> {
    let scenario = Scenario::new(config.clone())?;
    let stats = motion_stats(&scenario, genome);
    let mut out = Vec::new();
    for (name, physics) in variants(&config.physics, refine) {
        let s = Scenario::new(Config { physics, ..config.clone() })?;
        let fitness = s.evaluate(genome).fitness;
        let change = relative_change(stats.fitness, fitness);
        out.push(Variant { name, fitness, change });
    }
    Ok(Audit { stats, variants: out })
}

/// |b − a| / |a|, 0 when both are equal (also both −∞), ∞ when exactly one is invalid.
pub fn relative_change(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else if !(a.is_finite() && b.is_finite()) {
        f64::INFINITY
    } else {
        (b - a).abs() / a.abs().max(1e-12)
    }
}
