//! The simulated figure: state, kinematics of the shape, and the time step.
//!
//! Per-rod and per-node data live in fixed arrays of [`SLOTS`] entries indexed through
//! `& MASK`, so the hot loops carry no bounds checks (figures have at most 16 rods and
//! 17 nodes) and a world is cloned with one copy, no allocation.

use super::contact::{self, Body, Contact};
use super::dynamic::{self, Motors};
use super::rotation::rotate;
use super::{Invalid, PhysicsModel, PhysicsSettings, WorldView};
use crate::figure::{Figure, Topology, MAX_RODS};
use crate::math::{at_least, clamp, Mask, Real, Vec2};

/// Array slots for rods and nodes (a power of two above `MAX_RODS + 1`).
pub const SLOTS: usize = 32;
pub(super) const MASK: usize = SLOTS - 1;
const _: () = assert!(MAX_RODS < SLOTS);

/// Fraction of the way to its target that a servoed joint covers in one step of `dt`
/// seconds with time constant `tau`: 1 − e^(−dt/τ) (the exact solution of θ̇ = (θ⁰ − θ)/τ).
pub fn approach_fraction(dt: f64, tau: f64) -> f64 {
    -libm::expm1(-dt / tau)
}

/// Constant body data, set once from the figure (Box2D keeps the same split: what never
/// changes, what the next step starts from, and what each step derives).
#[derive(Clone, Debug)]
pub struct BodyData {
    pub(super) rods: usize,
    pub(super) order: [u8; SLOTS],  // rods in tree order, reference first
    pub(super) joints: [u8; SLOTS], // the rods other than the reference, in index order
    pub(super) parent: [u8; SLOTS], // per rod
    pub(super) base: [u8; SLOTS],   // per rod: node shared with the parent
    pub(super) tip: [u8; SLOTS],    // per rod: the other node
    pub(super) length: [f64; SLOTS],
    pub(super) half_length: [f64; SLOTS],
    pub(super) rod_mass: [f64; SLOTS],
    pub(super) rod_inertia: [f64; SLOTS], // about the rod centre, m L² / 12
    pub(super) rod_inertia_sum: f64,
    /// Total mass, kg.
    pub mass: f64,
    pub(super) reference: usize,
    pub(super) limits: [(f64, f64); SLOTS],
    pub(super) extent: f64,
    pub(super) depth_limit: f64,            // m below ground
    pub(super) speed_limit: f64,            // m/s
    pub(super) contact: Body,               // the contact solve's constants (its inertia is the step's)
    pub(super) subtree_rods: [u32; SLOTS],  // per rod: bit k set for every rod k turning with it
    pub(super) subtree_nodes: [u32; SLOTS], // per rod: bit i set for every node turning with it
    pub(super) torque_max: [f64; SLOTS],    // per joint rod: the motor's torque bound, N·m
    pub(super) power_max: [f64; SLOTS],     // per joint rod: the motor's power bound, W
}

/// The dynamic state: everything the next step starts from. One evaluation's (`f64`) or
/// two side by side ([`F64x2`](crate::math::F64x2), docs/physics.md §9).
#[derive(Clone, Debug)]
pub struct State<R: Real = f64> {
    /// Simulated time, s.
    pub time: R,
    pub(super) theta: [R; SLOTS], // joint angle per rod relative to its parent (reference: 0)
    pub(super) rel_dir: [Vec2<R>; SLOTS], // (cos θ, sin θ) per rod
    /// Absolute angle of the reference rod, rad, unwrapped (counts whole turns).
    pub phi: R,
    pub(super) ref_dir: Vec2<R>,
    /// Centre of mass position, m.
    pub com: Vec2<R>,
    /// Centre of mass velocity, m/s.
    pub vel: Vec2<R>,
    /// Angular momentum about the centre of mass, kg·m²/s (counter-clockwise positive).
    pub ang_mom: R,
    pub(super) rates: [R; SLOTS],
    pub(super) normal_impulse: [R; SLOTS], // per node, N·s, last step (the warm start)
    pub(super) tangent_impulse: [R; SLOTS], // per node, N·s, last step
    pub(super) window_impulse: [R; SLOTS], // per node, N·s, summed since the force window opened
    pub(super) window_time: R,             // s since the force window opened
}

/// The shape's kinematics, derived from the state at the start of every step.
#[derive(Clone, Debug)]
pub struct Shape<R: Real = f64> {
    pub(super) abs_dir: [Vec2<R>; SLOTS],
    pub(super) beta_dot: [R; SLOTS],
    pub(super) q: [Vec2<R>; SLOTS], // node positions relative to the reference rod's base node
    pub(super) w: [Vec2<R>; SLOTS], // node velocities from shape change alone (reference rod not turning)
    pub(super) shape_com: Vec2<R>,
    pub(super) shape_com_vel: Vec2<R>,
    /// Inertia about the centre of mass at the current shape, kg·m².
    pub inertia: R,
    /// Angular momentum of the shape change alone, kg·m²/s.
    pub shape_mom: R,
}

impl<R: Real> Shape<R> {
    pub(super) const ZERO: Shape<R> = Shape {
        abs_dir: [Vec2::ZERO; SLOTS],
        beta_dot: [R::ZERO; SLOTS],
        q: [Vec2::ZERO; SLOTS],
        w: [Vec2::ZERO; SLOTS],
        shape_com: Vec2::ZERO,
        shape_com_vel: Vec2::ZERO,
        inertia: R::ZERO,
        shape_mom: R::ZERO,
    };
}

/// Values derived from the state every step (kinematics of the shape, the contacts).
#[derive(Clone, Debug)]
pub struct Scratch {
    /// The shape's kinematics at the step's start.
    pub shape: Shape,
    /// Angular velocity of the reference rod over the last step, rad/s.
    pub omega: f64,
    /// Contact solver sweeps in the last step (0 in flight).
    pub sweeps: u32,
    pub(super) contacts: [Contact; SLOTS],
    pub(super) contact_count: usize,
}

impl<R: Real> State<R> {
    /// Joint rates the servo applies this step. The servo law θ̇ = (θ⁰ − θ)/τ is
    /// integrated exactly over the step: the joint covers the fraction
    /// `approach` = 1 − e^(−dt/τ) of its distance to the target (see
    /// [`approach_fraction`]). That rate is then capped at ω_max, kept within α_max·dt of
    /// the last step's rate, slowed so that braking at α_max stops the joint at its limits,
    /// and finally stopped at the limits. `target(r)`: the target angle of rod `r`.
    #[inline(always)]
    pub(super) fn servo(
        &mut self,
        body: &BodyData,
        settings: &PhysicsSettings,
        target: impl Fn(usize) -> R,
        approach: R,
    ) {
        let dt = settings.dt;
        let inv_dt = 1.0 / dt;
        let cap = settings.omega_max;
        let alpha = settings.alpha_max;
        let change = alpha * dt;
        for j in 0..body.rods - 1 {
            let r = body.joints[j & MASK] as usize;
            let target = target(r);
            let r = r & MASK;
            let theta = self.theta[r];
            let last = self.rates[r];
            let rate = clamp((target - theta) * approach * inv_dt, R::splat(-cap), R::splat(cap));
            let rate = clamp(rate, last - change, last + change);
            let (lo, hi) = body.limits[r];
            // Stepping down by α_max·dt per step from rate v covers v (v + α_max·dt) / 2α_max
            // before it stops; no faster than the rate for which that is the distance left.
            // Toward the upper limit (rate > 0) or the lower one (rate < 0); x + (−c) is x − c.
            let up = rate.gt(R::ZERO);
            let moving = up | rate.lt(R::ZERO);
            let room = R::select(up, R::splat(hi) - theta, theta - lo);
            let brake =
                moving & (rate * (rate + R::select(up, R::splat(change), R::splat(-change)))).gt(room * (2.0 * alpha));
            let rate = if brake.any() {
                let speed = (R::splat(change * change) + at_least(room, R::ZERO) * (8.0 * alpha)).sqrt() - change;
                R::select(brake, R::select(up, speed * 0.5, speed * -0.5), rate)
            } else {
                rate
            };
            let next = clamp(theta + rate * dt, R::splat(lo), R::splat(hi));
            self.rates[r] = (next - theta) * inv_dt;
        }
    }

    /// Shape kinematics at the current angles and rates: node positions and shape
    /// velocities in the reference frame, centre of mass, inertia and the angular momentum
    /// of the shape change. What only a step in flight needs is [`shape_rates`](Self::shape_rates).
    #[inline(always)]
    pub(super) fn shape(&self, body: &BodyData, out: &mut Shape<R>) {
        let r0 = body.reference & MASK;
        out.abs_dir[r0] = self.ref_dir;
        out.beta_dot[r0] = R::ZERO;
        let b0 = body.base[r0] as usize & MASK;
        out.q[b0] = Vec2::ZERO;
        out.w[b0] = Vec2::ZERO;
        // Tree walk: positions and shape velocities of the nodes, and mass-weighted sums
        // over the rod centres (m·c, m·ċ, m·c×ċ, m·|c|²) for the parallel-axis terms. The
        // reference rod comes first in the order and does not turn against itself.
        let (mut mc, mut mcv) = (Vec2::<R>::ZERO, Vec2::<R>::ZERO);
        let (mut m_cross, mut m_sq, mut spin) = (R::ZERO, R::ZERO, R::ZERO);
        for k in 0..body.rods {
            let r = body.order[k & MASK] as usize & MASK;
            if k > 0 {
                let p = body.parent[r] as usize & MASK;
                let (u, c) = (out.abs_dir[p], self.rel_dir[r]);
                out.abs_dir[r] = Vec2::new(u.x * c.x - u.y * c.y, u.x * c.y + u.y * c.x);
                out.beta_dot[r] = out.beta_dot[p] + self.rates[r];
            }
            let beta_dot = out.beta_dot[r];
            let (b, t) = (body.base[r] as usize & MASK, body.tip[r] as usize & MASK);
            let (qb, wb) = (out.q[b], out.w[b]);
            let half = out.abs_dir[r].scale(body.half_length[r]);
            let half_v = half.perp() * beta_dot;
            out.q[t] = qb + half + half;
            out.w[t] = wb + half_v + half_v;
            let (c, cv) = (qb + half, wb + half_v);
            let m = body.rod_mass[r];
            mc += c.scale(m);
            mcv += cv.scale(m);
            m_cross += c.cross(cv) * m;
            m_sq += c.length_squared() * m;
            spin += beta_dot * body.rod_inertia[r];
        }
        let inv_m = 1.0 / body.mass;
        let c = mc.scale(inv_m);
        let cv = mcv.scale(inv_m);
        out.shape_com = c;
        out.shape_com_vel = cv;
        // Σ m |cᵣ − c|² = Σ m |cᵣ|² − M |c|²; likewise for the cross term.
        out.inertia = R::splat(body.rod_inertia_sum) + m_sq - c.length_squared() * body.mass;
        out.shape_mom = spin + m_cross - c.cross(cv) * body.mass;
    }

    /// The time derivatives of the inertia and of the shape momentum at constant joint
    /// rates (dI/dt in kg·m²/s, dh/dt in kg·m²/s²), which the second-order flight rotation
    /// uses: the tree walk of [`shape`](Self::shape) again over its positions and
    /// velocities, with the node accelerations and the sums m·c̈, m·c×c̈ and m·c·ċ. Apart
    /// from `shape`, and out of line, since most steps touch the ground and never read them.
    #[inline(never)]
    fn shape_rates(&self, body: &BodyData, shape: &Shape<R>) -> (R, R) {
        let mut acc = [Vec2::<R>::ZERO; SLOTS]; // node accelerations, in the reference frame
        let (mut mca, mut m_cross_a, mut m_dot) = (Vec2::<R>::ZERO, R::ZERO, R::ZERO);
        for k in 0..body.rods {
            let r = body.order[k & MASK] as usize & MASK;
            let beta_dot = shape.beta_dot[r];
            let (b, t) = (body.base[r] as usize & MASK, body.tip[r] as usize & MASK);
            let half = shape.abs_dir[r].scale(body.half_length[r]);
            let half_v = half.perp() * beta_dot;
            let half_a = half * (-beta_dot * beta_dot);
            let ab = acc[b];
            acc[t] = ab + half_a + half_a;
            let (c, cv, ca) = (shape.q[b] + half, shape.w[b] + half_v, ab + half_a);
            let m = body.rod_mass[r];
            mca += ca.scale(m);
            m_cross_a += c.cross(ca) * m;
            m_dot += c.dot(cv) * m;
        }
        let (c, cv, ca) = (shape.shape_com, shape.shape_com_vel, mca.scale(1.0 / body.mass));
        ((m_dot - c.dot(cv) * body.mass) * 2.0, m_cross_a - c.cross(ca) * body.mass)
    }

    /// The end of a step: the body velocities `u` = (vₓ, v_y, ω) found by the contact solve
    /// (or the free ones in flight) move the positions (semi-implicit Euler), plus the
    /// split-impulse displacement `shift` of any penetration; `contact` is true where
    /// contacts were solved. In flight the reference rod turns by ω·dt + ½·ω̇·dt², second
    /// order in the shape change. False where the state is no longer finite.
    #[inline(always)]
    pub(super) fn integrate(
        &mut self,
        body: &BodyData,
        dt: f64,
        shape: &Shape<R>,
        u: [R; 3],
        shift: [R; 3],
        contact: R::Mask,
    ) -> R::Mask {
        self.window_time = self.window_time + dt;
        self.vel = Vec2::new(u[0], u[1]);
        // The contact changed L; in flight it is untouched, so it is conserved exactly,
        // not up to rounding. In flight ω = (L − h)/I changes with the shape within the
        // step: its Taylor term.
        let (mut ang_mom, mut turn) = (self.ang_mom, R::ZERO);
        if contact.any() {
            ang_mom = R::select(contact, shape.inertia * u[2] + shape.shape_mom, ang_mom);
            turn = (u[2] + shift[2]) * dt;
        }
        if !contact.all() {
            let (inertia_rate, shape_mom_rate) = self.shape_rates(body, shape);
            let omega_rate = -(shape_mom_rate + u[2] * inertia_rate) / shape.inertia;
            turn = R::select(contact, turn, (u[2] + omega_rate * 0.5 * dt) * dt);
        }
        self.ang_mom = ang_mom;
        self.com += Vec2::new(u[0] + shift[0], u[1] + shift[1]).scale(dt);
        self.phi += turn;
        self.ref_dir = rotate(self.ref_dir, turn);
        for j in 0..body.rods - 1 {
            let r = body.joints[j & MASK] as usize & MASK;
            let d = self.rates[r] * dt;
            let moved = d.ne(R::ZERO);
            if moved.any() {
                let (lo, hi) = body.limits[r];
                let theta = clamp(self.theta[r] + d, R::splat(lo), R::splat(hi));
                self.theta[r] = R::select(moved, theta, self.theta[r]);
                self.rel_dir[r] = rotate(self.rel_dir[r], d);
            }
        }
        self.time = self.time + dt;
        self.com.x.is_finite()
            & self.com.y.is_finite()
            & self.vel.x.is_finite()
            & self.vel.y.is_finite()
            & self.ang_mom.is_finite()
            & u[2].is_finite()
    }
}

/// A figure in the world: its settings, constant body data, dynamic state, and scratch.
#[derive(Clone, Debug)]
pub struct World {
    /// Physics parameters.
    pub settings: PhysicsSettings,
    /// Constant body data.
    pub body: BodyData,
    /// The dynamic state.
    pub state: State,
    /// Derived every step.
    pub scratch: Scratch,
    /// The dynamic model's motors and energy bookkeeping (idle in the kinematic model).
    pub motors: Motors,
}

impl World {
    /// A world holding `figure` (already validated into `topo`) at rest in its initial,
    /// standing pose.
    pub fn new(figure: &Figure, topo: &Topology, settings: &PhysicsSettings) -> World {
        let n = figure.rods.len();
        let reference = figure.reference;
        let mut w = World {
            settings: settings.clone(),
            body: BodyData {
                rods: n,
                order: [0; SLOTS],
                joints: [0; SLOTS],
                parent: [0; SLOTS],
                base: [0; SLOTS],
                tip: [0; SLOTS],
                length: [0.0; SLOTS],
                half_length: [0.0; SLOTS],
                rod_mass: [0.0; SLOTS],
                rod_inertia: [0.0; SLOTS],
                rod_inertia_sum: 0.0,
                mass: 0.0,
                reference,
                limits: [(0.0, 0.0); SLOTS],
                extent: 0.0,
                depth_limit: 0.0,
                speed_limit: 0.0,
                contact: Body::default(),
                subtree_rods: [0; SLOTS],
                subtree_nodes: [0; SLOTS],
                torque_max: [0.0; SLOTS],
                power_max: [0.0; SLOTS],
            },
            state: State {
                time: 0.0,
                theta: [0.0; SLOTS],
                rel_dir: [Vec2::new(1.0, 0.0); SLOTS],
                phi: figure.rods[reference].angle,
                ref_dir: Vec2::from_angle(figure.rods[reference].angle),
                com: Vec2::ZERO,
                vel: Vec2::ZERO,
                ang_mom: 0.0,
                rates: [0.0; SLOTS],
                normal_impulse: [0.0; SLOTS],
                tangent_impulse: [0.0; SLOTS],
                window_impulse: [0.0; SLOTS],
                window_time: 0.0,
            },
            scratch: Scratch {
                shape: Shape::ZERO,
                omega: 0.0,
                sweeps: 0,
                contacts: [Contact::default(); SLOTS],
                contact_count: 0,
            },
            motors: Motors::IDLE,
        };
        debug_assert_eq!(topo.order[0], reference, "the kinematics walks the tree from the reference rod");
        for (k, &r) in topo.order.iter().enumerate() {
            w.body.order[k] = r as u8;
        }
        let mut j = 0;
        for r in 0..n {
            if r != reference {
                w.body.joints[j & MASK] = r as u8;
                j += 1;
            }
        }
        for (i, rod) in figure.rods.iter().enumerate() {
            w.body.parent[i] = topo.parent[i] as u8;
            w.body.base[i] = topo.base[i] as u8;
            w.body.tip[i] = topo.tip[i] as u8;
            w.body.length[i] = rod.length;
            w.body.half_length[i] = 0.5 * rod.length;
            w.body.rod_mass[i] = rod.mass;
            w.body.rod_inertia[i] = rod.mass * rod.length * rod.length / 12.0;
            w.body.limits[i] = (rod.min, rod.max);
            if i != reference {
                w.state.theta[i] = rod.angle;
                w.state.rel_dir[i] = Vec2::from_angle(rod.angle);
            }
        }
        w.body.mass = w.body.rod_mass[..n].iter().sum();
        // Guards scale with the figure: depth with its size, speed with how fast its far
        // end moves at ω_max plus the speed of a fall through its own height.
        w.body.extent = figure.extent();
        w.body.depth_limit = settings.depth_guard * w.body.extent;
        let g = settings.gravity.max(9.81);
        w.body.speed_limit =
            settings.speed_guard * (settings.omega_max * w.body.extent + libm::sqrt(2.0 * g * w.body.extent));
        w.body.rod_inertia_sum = w.body.rod_inertia[..n].iter().sum();
        // Subtrees, walking the tree from its leaves.
        for &r in topo.order.iter().rev() {
            w.body.subtree_rods[r] |= 1 << r;
            w.body.subtree_nodes[r] |= 1 << topo.tip[r];
            if r != reference {
                let p = topo.parent[r];
                w.body.subtree_rods[p] |= w.body.subtree_rods[r];
                w.body.subtree_nodes[p] |= w.body.subtree_nodes[r];
            }
        }
        // Motor strength scales with the figure's weight and the rod's length (§11.2).
        let weight = w.body.mass * settings.gravity.max(9.81);
        for r in 0..n {
            let length = w.body.length[r];
            w.body.torque_max[r] = settings.joint_strength * weight * length;
            w.body.power_max[r] = settings.joint_power * weight * libm::sqrt(settings.gravity.max(9.81) * length);
        }
        let dt = settings.dt;
        w.body.contact = Body {
            inv_mass: 1.0 / w.body.mass,
            inv_inertia: 0.0,
            mu: settings.friction,
            dt,
            tolerance: settings.contact_tolerance * w.body.mass * settings.gravity.max(9.81) * dt,
            sweeps: settings.contact_sweeps,
            compliance: settings.contact_compliance / w.body.mass,
        };
        // Place the centre of mass where the standing pose puts it.
        let nodes = figure.initial_nodes(topo);
        w.kinematics();
        let b = topo.base[reference];
        w.state.com = nodes[b] - w.scratch.shape.q[b] + w.scratch.shape.shape_com;
        w
    }

    /// Number of rods.
    pub fn rod_count(&self) -> usize {
        self.body.rods
    }

    /// The reference rod (the one without a joint).
    pub fn reference(&self) -> usize {
        self.body.reference
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.body.rods + 1
    }

    /// Joint angle of each rod relative to its parent, rad (reference rod: 0).
    pub fn theta(&self) -> &[f64] {
        &self.state.theta[..self.body.rods]
    }

    /// Joint limits of each rod, rad.
    pub fn limits(&self) -> &[(f64, f64)] {
        &self.body.limits[..self.body.rods]
    }

    /// The dynamic model's motor bounds of rod `r`'s joint: (τ_max in N·m, P_max in W).
    pub fn motor_bounds(&self, r: usize) -> (f64, f64) {
        (self.body.torque_max[r & MASK], self.body.power_max[r & MASK])
    }

    /// Joint rates of the current step, rad/s, per rod.
    pub fn rates(&self) -> &[f64] {
        &self.state.rates[..self.body.rods]
    }

    /// Σ |θ̇| over the rods in rod order, rad/s (the reference rod adds nothing).
    #[inline]
    pub fn rate_sum(&self) -> f64 {
        let mut e = 0.0;
        for r in 0..self.body.rods {
            e += self.state.rates[r & MASK].abs();
        }
        e
    }

    /// Normal ground impulse on each node over the last step, N·s (force × dt).
    pub fn normal_impulse(&self) -> &[f64] {
        &self.state.normal_impulse[..self.body.rods + 1]
    }

    /// Friction impulse on each node over the last step, N·s.
    pub fn tangent_impulse(&self) -> &[f64] {
        &self.state.tangent_impulse[..self.body.rods + 1]
    }

    /// Summed normal ground force on the figure over the last step, N.
    pub fn ground_force(&self) -> f64 {
        self.state.normal_impulse[..self.body.rods + 1].iter().sum::<f64>() / self.settings.dt
    }

    /// Normal ground force on node `i` averaged since [`open_force_window`](Self::open_force_window),
    /// N: what the contact sense reads. An average over the control interval, not the force
    /// of one step, so that a landing impulse reads the same at any step.
    #[inline]
    pub fn window_force(&self, i: usize) -> f64 {
        if self.state.window_time > 0.0 {
            self.state.window_impulse[i & MASK] / self.state.window_time
        } else {
            0.0
        }
    }

    /// Start a new averaging window for [`window_force`](Self::window_force).
    #[inline]
    pub fn open_force_window(&mut self) {
        self.state.window_impulse[..=self.body.rods].fill(0.0);
        self.state.window_time = 0.0;
    }

    /// The figure's extent (longest path through the tree), m.
    pub fn extent(&self) -> f64 {
        self.body.extent
    }

    /// World position of node `i`, m (valid after construction, [`step`](Self::step)
    /// gives the positions at the start of the step it took; see [`refresh`](Self::refresh)).
    #[inline]
    pub fn node(&self, i: usize) -> Vec2 {
        self.state.com + self.scratch.shape.q[i & MASK] - self.scratch.shape.shape_com
    }

    /// World velocity of node `i` over the last step, m/s.
    #[inline]
    pub fn node_velocity(&self, i: usize) -> Vec2 {
        let r = self.scratch.shape.q[i & MASK] - self.scratch.shape.shape_com;
        let u = [self.state.vel.x, self.state.vel.y, self.scratch.omega];
        contact::point_velocity(u, r, self.scratch.shape.w[i & MASK] - self.scratch.shape.shape_com_vel)
    }

    /// Joint rates the servo applies this step. The servo law θ̇ = (θ⁰ − θ)/τ is
    /// integrated exactly over the step: the joint covers the fraction
    /// `approach` = 1 − e^(−dt/τ) of its distance to the target (see
    /// [`approach_fraction`]). That rate is then capped at ω_max, kept within α_max·dt of
    /// the last step's rate, slowed so that braking at α_max stops the joint at its limits,
    /// and finally stopped at the limits. `targets` per rod (reference entry ignored).
    #[inline(always)]
    pub fn servo(&mut self, targets: &[f64], approach: f64) {
        let targets = &targets[..self.body.rods];
        match self.settings.model {
            PhysicsModel::Kinematic => self.state.servo(&self.body, &self.settings, |r| targets[r], approach),
            PhysicsModel::Dynamic => dynamic::command(self, targets, approach),
        }
    }

    /// Hold every joint still (a passive figure).
    pub fn hold(&mut self) {
        self.state.rates = [0.0; SLOTS];
        self.motors.command = [0.0; SLOTS];
        self.motors.fresh = false;
    }

    /// Set the joint rates directly (rad/s per rod); tests use this to drive the shape.
    pub fn set_rates(&mut self, rates: &[f64]) {
        for (r, &v) in rates.iter().enumerate().take(self.body.rods) {
            self.state.rates[r] = if r == self.body.reference { 0.0 } else { v };
        }
        self.motors.fresh = false;
    }

    /// Shape kinematics at the current angles and rates ([`State::shape`]).
    #[inline(always)]
    fn kinematics(&mut self) {
        self.state.shape(&self.body, &mut self.scratch.shape);
    }

    /// Advance one step of `settings.dt` with the joint rates set by [`servo`](Self::servo),
    /// [`hold`](Self::hold) or [`set_rates`](Self::set_rates). Returns the reason if the
    /// state became invalid.
    ///
    /// Order: shape kinematics at the step's start; guards; the rigid contact solve for
    /// the nodes on, in or about to reach the ground ([`contact::solve_modes`], then
    /// [`contact::solve`] if the modes did not settle); positions move with the new
    /// velocities (semi-implicit Euler), plus the split-impulse displacement of any
    /// penetration; in flight the reference rod turns by ω·dt + ½·ω̇·dt², second order in
    /// the shape change.
    #[inline(always)]
    pub fn step(&mut self) -> Result<(), Invalid> {
        match self.settings.model {
            PhysicsModel::Kinematic => self.step_kinematic(),
            PhysicsModel::Dynamic => dynamic::step(self),
        }
    }

    /// [`step`](Self::step) in the kinematic model.
    #[inline(always)]
    fn step_kinematic(&mut self) -> Result<(), Invalid> {
        let dt = self.settings.dt;
        let g = self.settings.gravity;
        self.scratch.sweeps = 0;
        self.kinematics();
        let omega0 = (self.state.ang_mom - self.scratch.shape.shape_mom) / self.scratch.shape.inertia;
        let free = [self.state.vel.x, self.state.vel.y - g * dt, omega0];
        // Guards on the state entering the step, and the nodes that gravity alone would
        // take into the ground (or that are in it): the first contact candidates.
        let cap2 = self.body.speed_limit * self.body.speed_limit;
        let mut count = 0;
        let mut in_ground = false;
        let mut listed: u32 = 0; // bit i: node i is a contact
        for i in 0..=self.body.rods {
            let i = i & MASK;
            let r = self.scratch.shape.q[i] - self.scratch.shape.shape_com;
            let s = self.scratch.shape.w[i] - self.scratch.shape.shape_com_vel;
            let y = self.state.com.y + r.y;
            let v = Vec2::new(self.state.vel.x - omega0 * r.y + s.x, self.state.vel.y + omega0 * r.x + s.y);
            if v.length_squared() > cap2 {
                return Err(Invalid::TooFast);
            }
            if y <= 0.0 || y + dt * (free[1] + omega0 * r.x + s.y) < 0.0 {
                if y < -self.body.depth_limit {
                    return Err(Invalid::TooDeep);
                }
                in_ground |= y < 0.0;
                self.scratch.contacts[count & MASK] =
                    Contact::new(i, r, s, y, self.state.normal_impulse[i], self.state.tangent_impulse[i]);
                listed |= 1 << i;
                count += 1;
            }
        }
        let mut u = free;
        let mut shift = [0.0; 3];
        // Only the nodes' slots: the others are never written.
        for i in 0..=self.body.rods {
            self.state.normal_impulse[i & MASK] = 0.0;
            self.state.tangent_impulse[i & MASK] = 0.0;
        }
        if count > 0 {
            let body = self.contact_body();
            loop {
                let contacts = &mut self.scratch.contacts[..count];
                let (solved, settled) = contact::solve_modes(contacts, &body, free);
                u = solved;
                if !settled {
                    // The modes kept changing: projected Gauss–Seidel finishes from there.
                    let (solved, sweeps) = contact::solve(contacts, &body, free);
                    u = solved;
                    self.scratch.sweeps += sweeps;
                }
                // A node the contact impulses swing into the ground joins, and the solve
                // repeats from the impulses found (each node joins at most once).
                let before = count;
                for i in 0..=self.body.rods {
                    let i = i & MASK;
                    if listed & (1 << i) != 0 {
                        continue;
                    }
                    let r = self.scratch.shape.q[i] - self.scratch.shape.shape_com;
                    let s = self.scratch.shape.w[i] - self.scratch.shape.shape_com_vel;
                    let y = self.state.com.y + r.y;
                    if y + dt * contact::point_velocity(u, r, s).y < 0.0 {
                        self.scratch.contacts[count & MASK] = Contact::new(i, r, s, y, 0.0, 0.0);
                        listed |= 1 << i;
                        count += 1;
                    }
                }
                if count == before {
                    break;
                }
            }
            if in_ground {
                shift = contact::separate(&self.scratch.contacts[..count], &body);
            }
            for ct in &self.scratch.contacts[..count] {
                let i = ct.node & MASK;
                self.state.normal_impulse[i] = ct.normal;
                self.state.tangent_impulse[i] = ct.tangent;
                self.state.window_impulse[i] += ct.normal;
            }
        }
        self.scratch.contact_count = count;
        self.scratch.omega = u[2];
        if !self.state.integrate(&self.body, dt, &self.scratch.shape, u, shift, count > 0) {
            return Err(Invalid::NonFinite);
        }
        Ok(())
    }

    /// The fastest upward speed of the centre of mass (m/s) that the joints alone can give
    /// the figure in its current pose while the `stance` nodes keep still vertically:
    /// every joint at ±ω_max and, standing on one node, the whole figure also turning about
    /// it at up to ω_max. Two stance nodes fix the figure's turning; with more, every pair
    /// gives a bound and the least is taken. Infinite without a stance.
    pub fn takeoff_bound(&self, stance: &[usize]) -> f64 {
        let mut w = self.clone();
        let joints: Vec<usize> = (0..self.body.rods - 1).map(|j| self.body.joints[j] as usize).collect();
        // Vertical shape velocity of each stance node per unit rate of each joint.
        let mut column = vec![vec![0.0; stance.len()]; joints.len()];
        for (k, &r) in joints.iter().enumerate() {
            w.state.rates = [0.0; SLOTS];
            w.state.rates[r] = 1.0;
            w.kinematics();
            for (m, &p) in stance.iter().enumerate() {
                column[k][m] = (w.scratch.shape.w[p & MASK] - w.scratch.shape.shape_com_vel).y;
            }
        }
        let rx: Vec<f64> =
            stance.iter().map(|&p| (w.scratch.shape.q[p & MASK] - w.scratch.shape.shape_com).x).collect();
        let cap = self.settings.omega_max;
        let one = |a: usize| cap * (rx[a].abs() + column.iter().map(|c| c[a].abs()).sum::<f64>());
        let mut best = f64::INFINITY;
        for a in 0..stance.len() {
            for b in a + 1..stance.len() {
                let span = rx[b] - rx[a];
                if span.abs() < 1e-9 * self.body.extent {
                    continue;
                }
                // v_y = −ω rₓ − s_y at both nodes: ω = −(s_b − s_a)/span, v_y = rₓ,ₐ (s_b − s_a)/span − s_a.
                let sum: f64 = column.iter().map(|c| (rx[a] * (c[b] - c[a]) / span - c[a]).abs()).sum();
                best = best.min(cap * sum);
            }
        }
        if best.is_infinite() {
            for a in 0..stance.len() {
                best = best.min(one(a));
            }
        }
        best
    }

    /// The body's mass properties and the solver settings for this step's contact solve.
    #[inline(always)]
    fn contact_body(&self) -> Body {
        self.body.contact.with_inertia(1.0 / self.scratch.shape.inertia)
    }

    /// Move the whole figure by `offset` (m), keeping its velocities. For tests and tools.
    pub fn translate(&mut self, offset: Vec2) {
        self.state.com += offset;
        self.motors.fresh = false;
    }

    /// Set the centre-of-mass velocity (m/s) and the angular momentum about the centre
    /// of mass (kg·m²/s). For tests and tools.
    pub fn set_motion(&mut self, vel: Vec2, ang_mom: f64) {
        self.state.vel = vel;
        self.state.ang_mom = ang_mom;
        self.motors.fresh = false;
    }

    /// True if any node pushed on the ground in the last step.
    pub fn touching(&self) -> bool {
        self.scratch.contacts[..self.scratch.contact_count].iter().any(|c| c.normal > 0.0)
    }

    /// Refresh the derived node positions after the last step so that [`node`](Self::node)
    /// reports the positions at the current time.
    pub fn refresh(&mut self) {
        self.kinematics();
    }

    /// Total mechanical energy, J: kinetic (translation, rotation, shape) and
    /// gravitational; rigid contact stores none. Call after [`refresh`](Self::refresh).
    pub fn energy(&self) -> f64 {
        let mut ke = 0.5 * self.body.mass * self.state.vel.length_squared();
        let omega = (self.state.ang_mom - self.scratch.shape.shape_mom) / self.scratch.shape.inertia;
        for r in 0..self.body.rods {
            let (b, t) = (self.body.base[r] as usize, self.body.tip[r] as usize);
            let rc = (self.scratch.shape.q[b] + self.scratch.shape.q[t]) * 0.5 - self.scratch.shape.shape_com;
            let vc = rc.perp() * omega + (self.scratch.shape.w[b] + self.scratch.shape.w[t]) * 0.5
                - self.scratch.shape.shape_com_vel;
            let spin = omega + self.scratch.shape.beta_dot[r];
            ke += 0.5 * self.body.rod_mass[r] * vc.length_squared() + 0.5 * self.body.rod_inertia[r] * spin * spin;
        }
        ke + self.body.mass * self.settings.gravity * self.state.com.y
    }
}

impl WorldView for World {
    #[inline(always)]
    fn dt(&self) -> f64 {
        self.settings.dt
    }
    #[inline(always)]
    fn node_count(&self) -> usize {
        World::node_count(self)
    }
    #[inline(always)]
    fn com(&self) -> Vec2 {
        self.state.com
    }
    #[inline(always)]
    fn vel(&self) -> Vec2 {
        self.state.vel
    }
    #[inline(always)]
    fn phi(&self) -> f64 {
        self.state.phi
    }
    #[inline(always)]
    fn theta(&self, r: usize) -> f64 {
        World::theta(self)[r]
    }
    #[inline(always)]
    fn node_y(&self, i: usize) -> f64 {
        self.node(i).y
    }
    #[inline(always)]
    fn touching(&self) -> bool {
        World::touching(self)
    }
    #[inline(always)]
    fn rate_sum(&self) -> f64 {
        World::rate_sum(self)
    }
    #[inline(always)]
    fn normal_impulse(&self, i: usize) -> f64 {
        World::normal_impulse(self)[i]
    }
    #[inline(always)]
    fn window_force(&self, i: usize) -> f64 {
        World::window_force(self, i)
    }
}
