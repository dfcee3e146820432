//! Reference benchmark: Mr. Star-Man's default problem (jump, 5 s) simulated by rapier2d-f64
//! with the EvoMotion BSR controller, to compare evaluations per second against the
//! purpose-built kinematic-shape core (`npm run bench`, BENCHMARKS.md).
//!
//! The model, as close to the core's as a general engine allows:
//! - each rod a dynamic rigid body at its centre, mass m, inertia m·L²/12 (set explicitly on
//!   the collider), collider a thin capsule along the rod (radius `RADIUS`); the figure is
//!   lifted by `RADIUS` so the rod ends rest on the ground;
//! - one revolute impulse joint per non-reference rod at the node it shares with its parent,
//!   with the figure's joint limits;
//! - servo: every step the joint's **velocity motor** gets the core's servo rate
//!   θ̇ = clamp((θ⁰ − θ)/τ, ±ω_max), stopped at the limits (exactly `World::servo`), with a
//!   strong acceleration-based motor factor (`MOTOR_FACTOR`) and no torque limit, so the
//!   joints follow the commanded rate as the kinematic-shape model assumes;
//! - ground: a fixed half-space y ≥ 0 with friction μ (both sides μ, average rule:
//!   μ), no restitution; figure colliders do not collide with each other;
//! - dt, duration, gravity, control interval from `PhysicsSettings::default()`; a fresh
//!   rapier world and pipeline per evaluation (the fair per-evaluation cost);
//! - every control tick the sense vector of SPEC §3 (joint angles, per-node normal ground
//!   force from the contact graph — each contact point is assigned to the nearer end of
//!   its rod —, COM height and vertical speed) goes to `Controller::select`;
//! - fitness: the highest COM height (minus `RADIUS`, so standing is the same number as in
//!   the core).
//!
//! Usage: `rapier-star [--genomes N] [--min-seconds S] [--check]`. Prints one JSON line.

use evomotion_core::controller::sense::{FORCE_SCALE, HEIGHT_SCALE, SPEED_HALF_RANGE};
use evomotion_core::controller::{Controller, GenomeLayout};
use evomotion_core::figure::{Figure, Topology};
use evomotion_core::math::{clamp, wrap_angle};
use evomotion_core::physics::PhysicsSettings;
use evomotion_core::scenario::{Config, Scenario};
use rapier2d_f64::prelude::*;
use std::time::Instant;

/// Capsule radius of a rod, m (thin: 2 cm on 0.6 m rods).
const RADIUS: f64 = 0.02;
/// Velocity-motor factor (acceleration-based damping gain, 1/s): the motor's constraint
/// compliance is 1/(dt·factor), 0.005 at dt = 2 ms, i.e. close to a hard velocity constraint.
const MOTOR_FACTOR: f64 = 1.0e5;

/// Everything that stays the same between evaluations.
struct Model {
    settings: PhysicsSettings,
    figure: Figure,
    topo: Topology,
    layout: GenomeLayout,
    /// Standing node positions (lowest at y = 0).
    nodes0: Vec<[f64; 2]>,
    mass: f64,
    inv_force: f64,
    inv_height: f64,
}

impl Model {
    fn new(config: &Config, scenario: &Scenario) -> Model {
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
            figure,
            topo,
            nodes0,
        }
    }
}

/// How a servo drives a joint.
#[derive(Clone, Copy, PartialEq)]
enum Servo {
    /// The SPEC's servo law: a velocity motor set every step to the commanded rate.
    Velocity,
    /// No servo: every joint's motor holds its current angle (rate 0) — the standing check.
    Hold,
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
        let mut params = IntegrationParameters::default();
        params.dt = s.dt;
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

    fn angle(&self, r: usize) -> f64 {
        self.bodies[self.rods[r].0].rotation().angle()
    }

    /// Joint angle of rod `r` relative to its parent, unwrapped around the middle of its
    /// limits (rapier reports [−π, π]; a leg limit near ±π must not jump across).
    fn theta(&self, m: &Model, r: usize) -> f64 {
        let raw = self.angle(r) - self.angle(m.topo.parent[r]);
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

    /// The sense vector S(t) of SPEC §3.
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
    /// Final COM height and ground force sum over the last tick (standing check).
    final_height: f64,
    final_force: f64,
    min_height: f64,
}

fn evaluate(m: &Model, genome: &[f64], servo: Servo) -> Outcome {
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
    let (dt, cap) = (s.dt, s.omega_max);
    for step in 1..=steps {
        let targets = controller.active_targets();
        let approach = controller.active_approach();
        for &r in &m.topo.joints {
            let th = sim.theta(m, r);
            theta[r] = th;
            let rod = &m.figure.rods[r];
            let rate = match servo {
                Servo::Velocity => clamp((targets[r] - th) * approach / dt, -cap, cap),
                Servo::Hold => 0.0,
            };
            let next = clamp(th + rate * dt, rod.min, rod.max);
            rates[r] = (next - th) / dt;
            if let Some(j) = sim.joint_of[r] {
                if let Some(joint) = sim.joints.get_mut(j, false) {
                    joint.data.set_motor_velocity(JointAxis::AngX, rates[r], MOTOR_FACTOR);
                }
            }
        }
        sim.step();
        for &r in &m.topo.joints {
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
        if std::env::var("RS_DEBUG").is_ok() && step % 20 == 0 {
            let th: Vec<String> = m.topo.joints.iter().map(|&r| format!("{:.4}", sim.theta(m, r))).collect();
            let (c, v) = sim.com(m);
            let mut f = vec![0.0; n + 1];
            sim.node_forces(m, &mut f);
            eprintln!("t {:.2} theta [{}] cmd [{}] com ({:.4},{:.4}) v ({:.3},{:.3}) F {:?} rule {}", step as f64 * dt, th.join(","), m.topo.joints.iter().map(|&r| format!("{:.3}", rates[r])).collect::<Vec<_>>().join(","), c[0], c[1], v[0], v[1], f.iter().map(|x| (x * 10.0).round() / 10.0).collect::<Vec<_>>(), controller.active);
        }
        if step % per_tick == 0 {
            sim.sense(m, &mut forces, &mut sense);
            controller.select(&sense);
        }
    }
    let (c, _) = sim.com(m);
    out.final_height = c[1] - RADIUS;
    sim.node_forces(m, &mut forces);
    out.final_force = forces.iter().sum();
    out
}

fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> T {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let genomes: u64 = arg(&args, "--genomes", 200);
    let min_seconds: f64 = arg(&args, "--min-seconds", 3.0);
    let config = Config::default_problem();
    let scenario = Scenario::new(config.clone()).expect("default problem is valid");
    let model = Model::new(&config, &scenario);
    let weight = model.mass * model.settings.gravity;

    // Sanity: standing still (motors hold the joints) for the whole duration.
    let stand = evaluate(&model, &scenario.random_genome(0), Servo::Hold);
    let standing_height = model.nodes0.len(); // placeholder to keep types simple
    let _ = standing_height;
    let (c0, _) = Sim::new(&model).com(&model);

    let pool: Vec<Vec<f64>> = (0..genomes).map(|seed| scenario.random_genome(seed)).collect();
    // Warm-up (page faults, caches), not timed.
    for g in pool.iter().take(3) {
        std::hint::black_box(evaluate(&model, g, Servo::Velocity));
    }
    let mut fitness_sum = 0.0;
    let mut invalid = 0usize;
    let (mut err2, mut cmd2, mut nrate, mut max_dev) = (0.0, 0.0, 0usize, 0.0f64);
    let mut moved = 0usize;
    let mut evals = 0u64;
    let mut passes = 0u64;
    let t0 = Instant::now();
    loop {
        for (i, g) in pool.iter().enumerate() {
            let o = std::hint::black_box(evaluate(&model, g, Servo::Velocity));
            evals += 1;
            if passes == 0 {
                if o.valid {
                    fitness_sum += o.fitness;
                    if o.fitness > c0[1] - RADIUS + 0.01 {
                        moved += 1;
                    }
                } else {
                    invalid += 1;
                }
                err2 += o.rate_err2;
                cmd2 += o.rate_cmd2;
                nrate += o.rate_n;
                max_dev = max_dev.max(o.max_angle_err);
            }
            let _ = i;
        }
        passes += 1;
        if t0.elapsed().as_secs_f64() >= min_seconds {
            break;
        }
    }
    let seconds = t0.elapsed().as_secs_f64();
    let valid = genomes as usize - invalid;
    let json = format!(
        concat!(
            "{{\"engine\":\"rapier2d-f64 {ver}\",\"evaluations\":{evals},\"seconds\":{seconds:.4},\"evalsPerSec\":{eps:.2},",
            "\"genomes\":{genomes},\"passes\":{passes},\"stepsPerEval\":{steps},\"dt\":{dt},\"duration\":{dur},",
            "\"meanFitness\":{mean:.6},\"invalid\":{invalid},\"movedOver1cm\":{moved},",
            "\"servo\":\"velocity motor, target = servo rate each step, acceleration-based factor {factor:e}, no torque limit\",",
            "\"tracking\":{{\"rmsRateError\":{rms_err:.5},\"rmsCommandedRate\":{rms_cmd:.5},\"maxAngleErrorPerStep\":{max_dev:.3e}}},",
            "\"standing\":{{\"initialComHeight\":{h0:.5},\"finalComHeight\":{h1:.5},\"minComHeight\":{hmin:.5},\"groundForce\":{f:.3},\"weight\":{w:.3}}}}}"
        ),
        ver = "0.36.1",
        evals = evals,
        seconds = seconds,
        eps = evals as f64 / seconds,
        genomes = genomes,
        passes = passes,
        steps = model.settings.steps(),
        dt = model.settings.dt,
        dur = model.settings.duration,
        mean = if valid > 0 { fitness_sum / valid as f64 } else { f64::NAN },
        invalid = invalid,
        moved = moved,
        factor = MOTOR_FACTOR,
        rms_err = (err2 / nrate.max(1) as f64).sqrt(),
        rms_cmd = (cmd2 / nrate.max(1) as f64).sqrt(),
        max_dev = max_dev,
        h0 = c0[1] - RADIUS,
        h1 = stand.final_height,
        hmin = stand.min_height,
        f = stand.final_force,
        w = weight,
    );
    if args.iter().any(|a| a == "--check") {
        eprintln!("standing: COM {:.4} → {:.4} m (min {:.4}), ground force {:.2} N vs weight {:.2} N", c0[1] - RADIUS, stand.final_height, stand.min_height, stand.final_force, weight);
    }
    println!("{json}");
}
