//! Reference benchmark: Mr. Star-Man's default problem (jump, 5 s) simulated by rapier2d-f64
//! with the EvoMotion BSR controller, to compare evaluations per second against the
//! purpose-built kinematic-shape core (`npm run bench`, BENCHMARKS.md). Not part of the
//! product build: a separate crate with its own lock file.
//!
//! The model, as close to the core's as a general engine allows:
//! - each rod a dynamic rigid body at its centre, mass m and inertia m·L²/12 set explicitly
//!   on its collider, a thin capsule along the rod (radius `RADIUS`); the standing pose of
//!   `Figure::initial_nodes`, lifted by `RADIUS` so the rod ends rest on the ground;
//! - one revolute impulse joint per non-reference rod at the node it shares with its parent
//!   (for Mr. Star-Man: head ↔ each limb at the hub), with the figure's joint limits;
//! - servo: before every step each joint's **velocity motor** gets the rate the core's
//!   servo (`World::servo`) would command from the joint's current angle — the active
//!   rule's target approached with time constant τ (fraction `approach_fraction(dt, τ)` of
//!   the way per step), capped at ω_max, its change bounded by α_max·dt, stopped at the
//!   limits (the core also brakes before them) — with a strong
//!   acceleration-based motor factor (`MOTOR_FACTOR`) and no torque limit;
//! - ground: a fixed half-space y ≤ 0 with friction μ on both sides (so μ whatever the
//!   combine rule), no restitution; the figure's colliders do not collide with each other;
//! - dt, duration, gravity, control interval, ω_max and μ from the default `Config`; a
//!   fresh rapier world and `PhysicsPipeline` per evaluation (the fair per-evaluation cost);
//! - every control tick the sense vector of MODEL.md §3 — joint angles, per-node normal ground
//!   force from the contact graph (each contact point's impulse / dt, given to the nearer
//!   end of its rod), COM height and vertical speed, normalised as in the core — goes to
//!   `Controller::select`;
//! - fitness: the highest COM height (minus `RADIUS`, so standing scores as in the core).
//!
//! Usage: `rapier-star [--genomes N] [--min-seconds S] [--substeps K] [--pgs-iterations P]`
//! (rapier's solver defaults unless given). Prints one JSON line.

use evomotion_core::controller::sense::{FORCE_SCALE, HEIGHT_SCALE, SPEED_HALF_RANGE};
use evomotion_core::controller::{Controller, GenomeLayout};
use evomotion_core::figure::{Figure, Topology};
use evomotion_core::math::{clamp, wrap_angle};
use evomotion_core::physics::world::approach_fraction;
use evomotion_core::physics::PhysicsSettings;
use evomotion_core::scenario::{Config, Scenario};
use rapier2d_f64::prelude::*;

/// Capsule radius of a rod, m (thin: 2 cm on 0.6 m rods).
const RADIUS: f64 = 0.02;
/// Velocity-motor factor (acceleration-based damping gain, 1/s): the motor's constraint
/// compliance is 1/(dt·factor), 0.002 at dt = 5 ms, i.e. close to a hard velocity
/// constraint (raising it to 10⁷ changes nothing measurable: what limits the tracking is
/// the solver's iteration count, see BENCHMARKS.md).
const MOTOR_FACTOR: f64 = 1.0e5;
/// The rapier2d-f64 version this crate is locked to (Cargo.lock).
const RAPIER_VERSION: &str = "0.36.1";

/// Solver settings that differ from rapier's `IntegrationParameters::default()` (None:
/// rapier's default).
#[derive(Clone, Copy, Default)]
struct Solver {
    /// `num_solver_iterations` (rapier's substeps per step; default 4).
    substeps: Option<usize>,
    /// `num_internal_pgs_iterations` (PGS iterations per substep; default 1).
    pgs_iterations: Option<usize>,
}

/// Everything that stays the same between evaluations.
struct Model {
    settings: PhysicsSettings,
    figure: Figure,
    topo: Topology,
    layout: GenomeLayout,
    /// Standing node positions (lowest at y = 0).
    nodes0: Vec<[f64; 2]>,
    mass: f64,
    solver: Solver,
    inv_force: f64,
    inv_height: f64,
}

impl Model {
    fn new(config: &Config, scenario: &Scenario, solver: Solver) -> Model {
        let figure = config.figure.clone();
        let topo = scenario.topology.clone();
        let nodes0 = figure.initial_nodes(&topo).iter().map(|p| [p.x, p.y]).collect();
        let mass: f64 = figure.rods.iter().map(|r| r.mass).sum();
        let g = config.physics.gravity;
        Model {
            settings: config.physics.clone(),
            inv_force: 1.0 / (FORCE_SCALE * mass * if g > 0.0 { g } else { 9.81 }),
            inv_height: 1.0 / (HEIGHT_SCALE * figure.extent()),
            layout: scenario.layout.clone(),
            mass,
            solver,
            figure,
            topo,
            nodes0,
        }
    }
}

/// How a servo drives a joint.
#[derive(Clone, Copy, PartialEq)]
enum Servo {
    /// The servo law of MODEL.md §2: a velocity motor set every step to the commanded rate.
    Velocity,
    /// The same servo law with every target at the initial pose and τ = 0.1 s, whatever
    /// the controller says: the standing check.
    Stand,
}

/// A rapier world holding one figure.
struct Sim {
    pipeline: PhysicsPipeline,
    params: IntegrationParameters,
    gravity: Vector,
    islands: IslandManager,
    broad: BroadPhaseBvh,
    narrow: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    joints: ImpulseJointSet,
    multibody: MultibodyJointSet,
    soft: SoftBodySet,
    ccd: CCDSolver,
    ground: ColliderHandle,
    /// Per rod: body, collider, half length.
    rods: Vec<(RigidBodyHandle, ColliderHandle, f64)>,
    /// Per rod: its joint (None for the reference rod).
    joint_of: Vec<Option<ImpulseJointHandle>>,
    /// Per collider index → rod index.
    rod_of_collider: Vec<usize>,
}

impl Sim {
    fn new(m: &Model) -> Sim {
        let s = &m.settings;
        let d = IntegrationParameters::default();
        let params = IntegrationParameters {
            dt: s.dt,
            num_solver_iterations: m.solver.substeps.unwrap_or(d.num_solver_iterations),
            num_internal_pgs_iterations: m.solver.pgs_iterations.unwrap_or(d.num_internal_pgs_iterations),
            ..d
        };
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let mut joints = ImpulseJointSet::new();
        let ground_body = bodies.insert(RigidBodyBuilder::fixed());
        let ground = colliders.insert_with_parent(
            ColliderBuilder::halfspace(rapier2d_f64::na::Unit::new_unchecked(Vector::Y))
                .friction(s.friction)
                .restitution(0.0)
                .collision_groups(InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And)),
            ground_body,
            &mut bodies,
        );
        let n = m.figure.rods.len();
        let mut rods = Vec::with_capacity(n);
        let mut rod_of_collider = vec![usize::MAX; n + 1];
        for (r, rod) in m.figure.rods.iter().enumerate() {
            let (b, t) = (m.nodes0[m.topo.base[r]], m.nodes0[m.topo.tip[r]]);
            let centre = Vector::new(0.5 * (b[0] + t[0]), 0.5 * (b[1] + t[1]) + RADIUS);
            let angle = (t[1] - b[1]).atan2(t[0] - b[0]);
            let half = 0.5 * rod.length;
            let body = bodies.insert(RigidBodyBuilder::dynamic().translation(centre).rotation(angle).can_sleep(false));
            let inertia = rod.mass * rod.length * rod.length / 12.0;
            let collider = colliders.insert_with_parent(
                ColliderBuilder::capsule_x(half, RADIUS)
                    .mass_properties(MassProperties::new(Vector::ZERO, rod.mass, inertia))
                    .friction(s.friction)
                    .restitution(0.0)
                    .collision_groups(InteractionGroups::new(Group::GROUP_1, Group::GROUP_2, InteractionTestMode::And)),
                body,
                &mut bodies,
            );
            let ci = collider.into_raw_parts().0 as usize;
            if ci >= rod_of_collider.len() {
                rod_of_collider.resize(ci + 1, usize::MAX);
            }
            rod_of_collider[ci] = r;
            rods.push((body, collider, half));
        }
        let mut joint_of = vec![None; n];
        for &r in &m.topo.joints {
            let p = m.topo.parent[r];
            let shared = m.topo.base[r];
            // The shared node in the parent's frame: its base end (−L/2) or its tip end (+L/2).
            let anchor1 = if m.topo.base[p] == shared { -rods[p].2 } else { rods[p].2 };
            let rod = &m.figure.rods[r];
            let joint = RevoluteJointBuilder::new()
                .local_anchor1(Vector::new(anchor1, 0.0))
                .local_anchor2(Vector::new(-rods[r].2, 0.0))
                .limits([rod.min, rod.max])
                .motor_model(MotorModel::AccelerationBased)
                .motor_velocity(0.0, MOTOR_FACTOR)
                .contacts_enabled(false);
            joint_of[r] = Some(joints.insert(rods[p].0, rods[r].0, joint, true));
        }
        Sim {
            pipeline: PhysicsPipeline::new(),
            params,
            gravity: Vector::new(0.0, -s.gravity),
            islands: IslandManager::new(),
            broad: BroadPhaseBvh::new(),
            narrow: NarrowPhase::new(),
            bodies,
            colliders,
            joints,
            multibody: MultibodyJointSet::new(),
            soft: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            ground,
            rods,
            joint_of,
            rod_of_collider,
        }
    }

    fn step(&mut self) {
        self.pipeline.step(
            self.gravity,
            &self.params,
            &mut self.islands,
            &mut self.broad,
            &mut self.narrow,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.joints,
            &mut self.multibody,
            &mut self.soft,
            &mut self.ccd,
            &(),
            &(),
        );
    }

    /// Joint angle of rod `r` relative to its parent, unwrapped around the middle of its
    /// limits (rapier reports [−π, π]; a leg limit near ±π must not jump across).
    fn theta(&self, m: &Model, r: usize) -> f64 {
        let (rot, parent) =
            (self.bodies[self.rods[r].0].rotation(), self.bodies[self.rods[m.topo.parent[r]].0].rotation());
        let raw = (parent.inverse() * *rot).angle();
        let rod = &m.figure.rods[r];
        let mid = 0.5 * (rod.min + rod.max);
        mid + wrap_angle(raw - mid)
    }

    /// Centre of mass and its velocity.
    fn com(&self, m: &Model) -> ([f64; 2], [f64; 2]) {
        let (mut p, mut v) = ([0.0; 2], [0.0; 2]);
        for (r, &(h, _, _)) in self.rods.iter().enumerate() {
            let b = &self.bodies[h];
            let (c, u) = (b.center_of_mass(), b.linvel());
            let mass = m.figure.rods[r].mass;
            p[0] += mass * c.x;
            p[1] += mass * c.y;
            v[0] += mass * u.x;
            v[1] += mass * u.y;
        }
        let inv = 1.0 / m.mass;
        ([p[0] * inv, p[1] * inv], [v[0] * inv, v[1] * inv])
    }

    /// Normal ground force per node over the last step, N: every contact point of a rod
    /// with the ground goes to the nearer end of that rod.
    fn node_forces(&self, m: &Model, out: &mut [f64]) {
        out.iter_mut().for_each(|f| *f = 0.0);
        let inv_dt = 1.0 / self.params.dt;
        for pair in self.narrow.contact_pairs_with(self.ground) {
            let rod_first = pair.collider1 != self.ground;
            let other = if rod_first { pair.collider1 } else { pair.collider2 };
            let r = match self.rod_of_collider.get(other.into_raw_parts().0 as usize) {
                Some(&r) if r != usize::MAX => r,
                _ => continue,
            };
            for manifold in pair.solver_manifolds() {
                for c in &manifold.points {
                    if c.data.impulse <= 0.0 {
                        continue;
                    }
                    let local = if rod_first { c.local_p1 } else { c.local_p2 };
                    let node = if local.x < 0.0 { m.topo.base[r] } else { m.topo.tip[r] };
                    out[node] += c.data.impulse * inv_dt;
                }
            }
        }
    }

    /// The sense vector S(t) of MODEL.md §3.
    fn sense(&self, m: &Model, forces: &mut [f64], out: &mut [f64]) {
        let mut k = 0;
        for &r in &m.topo.joints {
            out[k] = (wrap_angle(self.theta(m, r)) + core::f64::consts::PI) / core::f64::consts::TAU;
            k += 1;
        }
        self.node_forces(m, forces);
        for &f in forces.iter() {
            out[k] = (f * m.inv_force).min(1.0);
            k += 1;
        }
        let (c, v) = self.com(m);
        out[k] = clamp((c[1] - RADIUS) * m.inv_height, 0.0, 1.0);
        out[k + 1] = clamp((v[1] + SPEED_HALF_RANGE) / (2.0 * SPEED_HALF_RANGE), 0.0, 1.0);
    }
}

/// What one evaluation found.
#[derive(Default)]
struct Outcome {
    fitness: f64,
    valid: bool,
    /// Σ over steps and joints of (achieved rate − commanded rate)², and the count.
    rate_err2: f64,
    rate_cmd2: f64,
    rate_n: usize,
    /// Largest deviation of a joint angle from the angle the core's servo would reach
    /// (integrating the commanded rates from the achieved angle each step), rad.
    max_angle_err: f64,
    /// Final and lowest COM height (m), and the total ground force averaged over the last
    /// second (N): the standing check.
    final_height: f64,
    final_force: f64,
    min_height: f64,
}

/// Simulate one genome. `diagnostics` adds the joint-tracking statistics (a few atan2 per
/// step, kept out of the timed passes).
fn evaluate(m: &Model, genome: &[f64], servo: Servo, diagnostics: bool) -> Outcome {
    let s = &m.settings;
    let mut controller = match Controller::new(&m.layout, genome) {
        Ok(c) => c,
        Err(_) => return Outcome { fitness: f64::NEG_INFINITY, ..Default::default() },
    };
    controller.prepare(s.dt);
    let mut sim = Sim::new(m);
    let n = m.figure.rods.len();
    let mut sense = vec![0.0; m.layout.senses];
    let mut forces = vec![0.0; n + 1];
    let mut rates = vec![0.0; n];
    let mut theta = vec![0.0; n];
    let (c0, _) = sim.com(m);
    let mut out = Outcome { fitness: c0[1] - RADIUS, valid: true, min_height: c0[1] - RADIUS, ..Default::default() };
    // Rule 0 is active at t = 0; the first selection happens after the first tick, as in
    // `Scenario::evaluate`.
    let (steps, per_tick) = (s.steps(), s.steps_per_tick());
    let stand_targets: Vec<f64> = m.figure.rods.iter().map(|r| r.angle).collect();
    let stand_approach = approach_fraction(s.dt, 0.1);
    let (dt, cap) = (s.dt, s.omega_max);
    let last_second = ((1.0 / dt).round() as usize).clamp(1, steps.max(1));
    for step in 1..=steps {
        let (targets, approach) = match servo {
            Servo::Velocity => (controller.active_targets(), controller.active_approach()),
            Servo::Stand => (&stand_targets[..], stand_approach),
        };
        for &r in &m.topo.joints {
            let th = sim.theta(m, r);
            theta[r] = th;
            let rod = &m.figure.rods[r];
            // The core's servo: exact approach, ω_max cap, rate change within α_max·dt.
            let rate = clamp((targets[r] - th) * approach / dt, -cap, cap);
            let rate = clamp(rate, rates[r] - s.alpha_max * dt, rates[r] + s.alpha_max * dt);
            let next = clamp(th + rate * dt, rod.min, rod.max);
            rates[r] = (next - th) / dt;
            if let Some(j) = sim.joint_of[r] {
                if let Some(joint) = sim.joints.get_mut(j, false) {
                    joint.data.set_motor_velocity(JointAxis::AngX, rates[r], MOTOR_FACTOR);
                }
            }
        }
        sim.step();
        for &r in m.topo.joints.iter().filter(|_| diagnostics) {
            let th = sim.theta(m, r);
            let achieved = (th - theta[r]) / dt;
            let e = achieved - rates[r];
            out.rate_err2 += e * e;
            out.rate_cmd2 += rates[r] * rates[r];
            out.rate_n += 1;
            let dev = (th - (theta[r] + rates[r] * dt)).abs();
            if dev > out.max_angle_err {
                out.max_angle_err = dev;
            }
        }
        let (c, _) = sim.com(m);
        let h = c[1] - RADIUS;
        if !h.is_finite() {
            out.valid = false;
            out.fitness = f64::NEG_INFINITY;
            return out;
        }
        if h > out.fitness {
            out.fitness = h;
        }
        if h < out.min_height {
            out.min_height = h;
        }
        if diagnostics && step + last_second > steps {
            sim.node_forces(m, &mut forces);
            out.final_force += forces.iter().sum::<f64>() / last_second as f64;
        }
        if step % per_tick == 0 {
            sim.sense(m, &mut forces, &mut sense);
            controller.select(&sense);
        }
    }
    let (c, _) = sim.com(m);
    out.final_height = c[1] - RADIUS;
    out
}

#[path = "../../shared/cli.rs"]
mod cli;
use cli::{arg, timed_passes, Timing};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let genomes: u64 = arg(&args, "--genomes", 200);
    let min_seconds: f64 = arg(&args, "--min-seconds", 3.0);
    let solver = Solver {
        substeps: args.iter().any(|a| a == "--substeps").then(|| arg(&args, "--substeps", 4)),
        pgs_iterations: args.iter().any(|a| a == "--pgs-iterations").then(|| arg(&args, "--pgs-iterations", 1)),
    };
    let config = Config::default_problem();
    let scenario = Scenario::new(config.clone()).expect("the default problem is valid");
    let model = Model::new(&config, &scenario, solver);
    let weight = model.mass * model.settings.gravity;
    let standing = Sim::new(&model).com(&model).0[1] - RADIUS;

    // Sanity: the servo holding the initial pose keeps the figure standing on its weight.
    let stand = evaluate(&model, &scenario.random_genome(0), Servo::Stand, true);

    let pool: Vec<Vec<f64>> = (0..genomes).map(|seed| scenario.random_genome(seed)).collect();
    // One untimed pass with diagnostics: fitness values and joint tracking.
    let first: Vec<Outcome> = pool.iter().map(|g| evaluate(&model, g, Servo::Velocity, true)).collect();
    let valid: Vec<f64> = first.iter().filter(|o| o.valid).map(|o| o.fitness).collect();
    let mean = valid.iter().sum::<f64>() / valid.len().max(1) as f64;
    let best = valid.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let moved = valid.iter().filter(|&&f| f > standing + 0.01).count();
    let nrate: usize = first.iter().map(|o| o.rate_n).sum();
    let rms_err = (first.iter().map(|o| o.rate_err2).sum::<f64>() / nrate.max(1) as f64).sqrt();
    let rms_cmd = (first.iter().map(|o| o.rate_cmd2).sum::<f64>() / nrate.max(1) as f64).sqrt();
    let max_dev = first.iter().map(|o| o.max_angle_err).fold(0.0, f64::max);

    let Timing { evals, passes, seconds, cpu } =
        timed_passes(&pool, min_seconds, |g| std::hint::black_box(evaluate(&model, g, Servo::Velocity, false)).fitness);
    let p = IntegrationParameters::default();
    let (substeps, pgs) = (
        solver.substeps.unwrap_or(p.num_solver_iterations),
        solver.pgs_iterations.unwrap_or(p.num_internal_pgs_iterations),
    );
    println!(
        concat!(
            "{{\"engine\":\"rapier2d-f64 {ver}\",\"evaluations\":{evals},\"seconds\":{seconds:.4},\"evalsPerSec\":{eps:.2},",
            "\"cpuSeconds\":{cpu:.2},\"evalsPerCpuSec\":{epc:.2},",
            "\"genomes\":{genomes},\"passes\":{passes},\"stepsPerEval\":{steps},\"dt\":{dt},\"duration\":{dur},",
            "\"meanFitness\":{mean:.6},\"bestFitness\":{best:.6},\"invalid\":{invalid},\"risingOver1cm\":{moved},",
            "\"solver\":{{\"substeps\":{substeps},\"pgsIterations\":{pgs},\"default\":{default}}},",
            "\"servo\":\"velocity motor set every step to the core's servo rate; acceleration-based factor {factor:e}; no torque limit\",",
            "\"tracking\":{{\"rmsRateError\":{rms_err:.5},\"rmsCommandedRate\":{rms_cmd:.5},\"maxAngleErrorPerStep\":{max_dev:.3e}}},",
            "\"standing\":{{\"initialComHeight\":{h0:.5},\"finalComHeight\":{h1:.5},\"minComHeight\":{hmin:.5},\"groundForce\":{f:.3},\"weight\":{w:.3}}}}}"
        ),
        ver = RAPIER_VERSION,
        evals = evals,
        seconds = seconds,
        eps = evals as f64 / seconds,
        cpu = cpu,
        epc = evals as f64 / cpu,
        genomes = genomes,
        passes = passes,
        steps = model.settings.steps(),
        dt = model.settings.dt,
        dur = model.settings.duration,
        mean = mean,
        best = best,
        invalid = first.len() - valid.len(),
        moved = moved,
        substeps = substeps,
        pgs = pgs,
        default = solver.substeps.is_none() && solver.pgs_iterations.is_none(),
        factor = MOTOR_FACTOR,
        rms_err = rms_err,
        rms_cmd = rms_cmd,
        max_dev = max_dev,
        h0 = standing,
        h1 = stand.final_height,
        hmin = stand.min_height,
        f = stand.final_force,
        w = weight,
    );
}
