//! The simulated figure: state, kinematics of the shape, and the time step.
//!
//! Per-rod and per-node data live in fixed arrays of [`SLOTS`] entries indexed through
//! `& MASK`, so the hot loops carry no bounds checks (figures have at most 16 rods and
//! 17 nodes) and a world is cloned with one copy, no allocation.

use super::contact::{self, Contact, Ground};
use super::rotation::rotate;
use super::{ContactSolver, Invalid, PhysicsSettings};
use crate::figure::{Figure, Topology, MAX_RODS};
use crate::math::{clamp, Vec2};

/// Array slots for rods and nodes (a power of two above `MAX_RODS + 1`).
pub const SLOTS: usize = 32;
const MASK: usize = SLOTS - 1;
const _: () = assert!(MAX_RODS + 1 <= SLOTS);

/// Fraction of the way to its target that a servoed joint covers in one step of `dt`
/// seconds with time constant `tau`: 1 − e^(−dt/τ) (the exact solution of θ̇ = (θ⁰ − θ)/τ).
pub fn approach_fraction(dt: f64, tau: f64) -> f64 {
    -libm::expm1(-dt / tau)
}

/// A figure in the world: constant body data, the dynamic state, and scratch values
/// derived every step.
#[derive(Clone, Debug)]
pub struct World {
    /// Physics parameters.
    pub settings: PhysicsSettings,
    // --- constant body data ---
    rods: usize,
    order: [u8; SLOTS],  // rods in tree order, reference first
    joints: [u8; SLOTS], // the rods other than the reference, in index order
    parent: [u8; SLOTS], // per rod
    base: [u8; SLOTS],   // per rod: node shared with the parent
    tip: [u8; SLOTS],    // per rod: the other node
    length: [f64; SLOTS],
    half_length: [f64; SLOTS],
    rod_mass: [f64; SLOTS],
    rod_inertia: [f64; SLOTS], // about the rod centre, m L² / 12
    rod_inertia_sum: f64,
    /// Total mass, kg.
    pub mass: f64,
    reference: usize,
    limits: [(f64, f64); SLOTS],
    // --- state ---
    /// Simulated time, s.
    pub time: f64,
    theta: [f64; SLOTS],     // joint angle per rod relative to its parent (reference: 0)
    rel_dir: [Vec2; SLOTS],  // (cos θ, sin θ) per rod
    /// Absolute angle of the reference rod, rad, unwrapped (counts whole turns).
    pub phi: f64,
    ref_dir: Vec2,
    /// Centre of mass position, m.
    pub com: Vec2,
    /// Centre of mass velocity, m/s.
    pub vel: Vec2,
    /// Angular momentum about the centre of mass, kg·m²/s (counter-clockwise positive).
    pub ang_mom: f64,
    rates: [f64; SLOTS],
    // --- derived each step ---
    abs_dir: [Vec2; SLOTS],
    beta_dot: [f64; SLOTS],
    q: [Vec2; SLOTS], // node positions relative to the reference rod's base node
    w: [Vec2; SLOTS], // node velocities from shape change alone (reference rod not turning)
    shape_com: Vec2,
    shape_com_vel: Vec2,
    /// Inertia about the centre of mass at the current shape, kg·m².
    pub inertia: f64,
    /// Angular momentum of the shape change alone, kg·m²/s.
    pub shape_mom: f64,
    /// Angular velocity of the reference rod over the last step, rad/s.
    pub omega: f64,
    normal: [f64; SLOTS],
    tangent: [f64; SLOTS],
    contacts: [Contact; SLOTS],
    contact_count: usize,
}

impl World {
    /// A world holding `figure` (already validated into `topo`) at rest in its initial,
    /// standing pose.
    pub fn new(figure: &Figure, topo: &Topology, settings: &PhysicsSettings) -> World {
        let n = figure.rods.len();
        let reference = figure.reference;
        let mut w = World {
            settings: settings.clone(),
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
            time: 0.0,
            theta: [0.0; SLOTS],
            rel_dir: [Vec2::new(1.0, 0.0); SLOTS],
            phi: figure.rods[reference].angle,
            ref_dir: Vec2::from_angle(figure.rods[reference].angle),
            com: Vec2::ZERO,
            vel: Vec2::ZERO,
            ang_mom: 0.0,
            rates: [0.0; SLOTS],
            abs_dir: [Vec2::ZERO; SLOTS],
            beta_dot: [0.0; SLOTS],
            q: [Vec2::ZERO; SLOTS],
            w: [Vec2::ZERO; SLOTS],
            shape_com: Vec2::ZERO,
            shape_com_vel: Vec2::ZERO,
            inertia: 0.0,
            shape_mom: 0.0,
            omega: 0.0,
            normal: [0.0; SLOTS],
            tangent: [0.0; SLOTS],
            contacts: [Contact::default(); SLOTS],
            contact_count: 0,
        };
        debug_assert_eq!(topo.order[0], reference, "the kinematics walks the tree from the reference rod");
        for (k, &r) in topo.order.iter().enumerate() {
            w.order[k] = r as u8;
        }
        let mut j = 0;
        for r in 0..n {
            if r != reference {
                w.joints[j & MASK] = r as u8;
                j += 1;
            }
        }
        for (i, rod) in figure.rods.iter().enumerate() {
            w.parent[i] = topo.parent[i] as u8;
            w.base[i] = topo.base[i] as u8;
            w.tip[i] = topo.tip[i] as u8;
            w.length[i] = rod.length;
            w.half_length[i] = 0.5 * rod.length;
            w.rod_mass[i] = rod.mass;
            w.rod_inertia[i] = rod.mass * rod.length * rod.length / 12.0;
            w.limits[i] = (rod.min, rod.max);
            if i != reference {
                w.theta[i] = rod.angle;
                w.rel_dir[i] = Vec2::from_angle(rod.angle);
            }
        }
        w.mass = w.rod_mass[..n].iter().sum();
        w.rod_inertia_sum = w.rod_inertia[..n].iter().sum();
        // Place the centre of mass where the standing pose puts it.
        let nodes = figure.initial_nodes(topo);
        w.kinematics();
        let b = topo.base[reference];
        w.com = nodes[b] - w.q[b] + w.shape_com;
        w
    }

    /// Number of rods.
    pub fn rod_count(&self) -> usize {
        self.rods
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.rods + 1
    }

    /// Joint angle of each rod relative to its parent, rad (reference rod: 0).
    pub fn theta(&self) -> &[f64] {
        &self.theta[..self.rods]
    }

    /// Joint limits of each rod, rad.
    pub fn limits(&self) -> &[(f64, f64)] {
        &self.limits[..self.rods]
    }

    /// Joint rates of the current step, rad/s, per rod.
    pub fn rates(&self) -> &[f64] {
        &self.rates[..self.rods]
    }

    /// Σ |θ̇| over the rods in rod order, rad/s (the reference rod adds nothing).
    #[inline]
    pub fn rate_sum(&self) -> f64 {
        let mut e = 0.0;
        for r in 0..self.rods {
            e += self.rates[r & MASK].abs();
        }
        e
    }

    /// Normal ground force on each node over the last step, N.
    pub fn normal(&self) -> &[f64] {
        &self.normal[..self.rods + 1]
    }

    /// Friction force on each node over the last step, N.
    pub fn tangent(&self) -> &[f64] {
        &self.tangent[..self.rods + 1]
    }

    /// World position of node `i`, m (valid after construction, [`step`](Self::step)
    /// gives the positions at the start of the step it took; see [`refresh`](Self::refresh)).
    #[inline]
    pub fn node(&self, i: usize) -> Vec2 {
        self.com + self.q[i & MASK] - self.shape_com
    }

    /// World velocity of node `i` over the last step, m/s.
    #[inline]
    pub fn node_velocity(&self, i: usize) -> Vec2 {
        let r = self.q[i & MASK] - self.shape_com;
        self.vel + r.perp() * self.omega + self.w[i & MASK] - self.shape_com_vel
    }

    /// Joint rates the servo applies this step. The servo law θ̇ = (θ⁰ − θ)/τ is
    /// integrated exactly over the step: the joint covers the fraction
    /// `approach` = 1 − e^(−dt/τ) of its distance to the target (see
    /// [`approach_fraction`]); the rate is then capped at ω_max and stopped at the joint
    /// limits. `targets` per rod (reference entry ignored).
    #[inline(always)]
    pub fn servo(&mut self, targets: &[f64], approach: f64) {
        let dt = self.settings.dt;
        let inv_dt = 1.0 / dt;
        let cap = self.settings.omega_max;
        let targets = &targets[..self.rods];
        for j in 0..self.rods - 1 {
            let r = self.joints[j & MASK] as usize;
            let target = targets[r];
            let r = r & MASK;
            let theta = self.theta[r];
            let rate = clamp((target - theta) * approach * inv_dt, -cap, cap);
            let (lo, hi) = self.limits[r];
            let next = clamp(theta + rate * dt, lo, hi);
            self.rates[r] = (next - theta) * inv_dt;
        }
    }

    /// Hold every joint still (a passive figure).
    pub fn hold(&mut self) {
        self.rates = [0.0; SLOTS];
    }

    /// Set the joint rates directly (rad/s per rod); tests use this to drive the shape.
    pub fn set_rates(&mut self, rates: &[f64]) {
        for (r, &v) in rates.iter().enumerate().take(self.rods) {
            self.rates[r] = if r == self.reference { 0.0 } else { v };
        }
    }

    /// Shape kinematics at the current angles and rates: node positions and shape
    /// velocities in the reference frame, centre of mass, inertia and the angular
    /// momentum of the shape change.
    #[inline(always)]
    fn kinematics(&mut self) {
        let r0 = self.reference & MASK;
        self.abs_dir[r0] = self.ref_dir;
        self.beta_dot[r0] = 0.0;
        let b0 = self.base[r0] as usize & MASK;
        self.q[b0] = Vec2::ZERO;
        self.w[b0] = Vec2::ZERO;
        // Tree walk: positions and shape velocities of the nodes, mass-weighted sums of
        // the rod centres (m·c, m·ċ, m·c×ċ, m·|c|²) for the parallel-axis terms. The
        // reference rod comes first in the order and does not turn against itself.
        let (mut mc, mut mcv) = (Vec2::ZERO, Vec2::ZERO);
        let (mut m_cross, mut m_sq, mut spin) = (0.0, 0.0, 0.0);
        for k in 0..self.rods {
            let r = self.order[k & MASK] as usize & MASK;
            if k > 0 {
                let p = self.parent[r] as usize & MASK;
                let (u, c) = (self.abs_dir[p], self.rel_dir[r]);
                self.abs_dir[r] = Vec2::new(u.x * c.x - u.y * c.y, u.x * c.y + u.y * c.x);
                self.beta_dot[r] = self.beta_dot[p] + self.rates[r];
            }
            let u = self.abs_dir[r];
            let beta_dot = self.beta_dot[r];
            let (b, t) = (self.base[r] as usize & MASK, self.tip[r] as usize & MASK);
            let (qb, wb) = (self.q[b], self.w[b]);
            let half = u * self.half_length[r];
            let half_v = half.perp() * beta_dot;
            self.q[t] = qb + half + half;
            self.w[t] = wb + half_v + half_v;
            let (c, cv) = (qb + half, wb + half_v);
            let m = self.rod_mass[r];
            mc += c * m;
            mcv += cv * m;
            m_cross += m * c.cross(cv);
            m_sq += m * c.length_squared();
            spin += self.rod_inertia[r] * beta_dot;
        }
        let inv_m = 1.0 / self.mass;
        let c = mc * inv_m;
        let cv = mcv * inv_m;
        self.shape_com = c;
        self.shape_com_vel = cv;
        // Σ m |cᵣ − c|² = Σ m |cᵣ|² − M |c|²; likewise for the cross term.
        self.inertia = self.rod_inertia_sum + m_sq - self.mass * c.length_squared();
        self.shape_mom = spin + m_cross - self.mass * c.cross(cv);
    }

    /// Advance one step of `settings.dt` with the joint rates set by [`servo`](Self::servo),
    /// [`hold`](Self::hold) or [`set_rates`](Self::set_rates). Returns the reason if the
    /// state became invalid.
    #[inline(always)]
    pub fn step(&mut self) -> Result<(), Invalid> {
        let dt = self.settings.dt;
        let g = self.settings.gravity;
        self.kinematics();
        let omega0 = (self.ang_mom - self.shape_mom) / self.inertia;
        let u0 = [self.vel.x, self.vel.y, omega0];
        // Nodes at or about to reach the ground, and the speed guard on the velocities
        // entering the step.
        let cap2 = self.settings.max_speed * self.settings.max_speed;
        let mut count = 0;
        for i in 0..=self.rods {
            let i = i & MASK;
            let r = self.q[i] - self.shape_com;
            let s = self.w[i] - self.shape_com_vel;
            let y = self.com.y + r.y;
            let previous_normal = self.normal[i];
            self.normal[i] = 0.0;
            self.tangent[i] = 0.0;
            let v = Vec2::new(u0[0] - omega0 * r.y + s.x, u0[1] + omega0 * r.x + s.y);
            if v.length_squared() > cap2 {
                return Err(Invalid::TooFast);
            }
            // A node that will be below ground by the end of the step is a candidate too:
            // backward Euler on the spring engages it in the step it lands, so no spring
            // energy appears out of nothing at touchdown.
            if y + dt * v.y < 0.0 || y < 0.0 {
                if y < -self.settings.max_depth {
                    return Err(Invalid::TooDeep);
                }
                self.contacts[count & MASK] = Contact::new(i, r, s, y, previous_normal);
                count += 1;
            }
        }
        self.contact_count = count;
        let u = if count == 0 {
            [u0[0], u0[1] - g * dt, u0[2]]
        } else {
            let ground = Ground {
                k: self.settings.ground_stiffness,
                c: self.settings.ground_damping,
                mu: self.settings.friction,
                v_eps: self.settings.friction_velocity,
            };
            let contacts = &mut self.contacts[..count];
            match self.settings.contact {
                ContactSolver::Implicit => contact::solve_implicit(contacts, &ground, self.mass, self.inertia, u0, g, dt),
                ContactSolver::Explicit => {
                    contact::explicit_forces(contacts, &ground, u0);
                    let (mut f, mut torque) = (Vec2::new(0.0, -self.mass * g), 0.0);
                    for ct in contacts.iter() {
                        let force = Vec2::new(ct.tangent, ct.normal);
                        f += force;
                        torque += ct.r.cross(force);
                    }
                    [u0[0] + dt * f.x / self.mass, u0[1] + dt * f.y / self.mass, u0[2] + dt * torque / self.inertia]
                }
            }
        };
        for ct in &self.contacts[..count] {
            self.normal[ct.node & MASK] = ct.normal;
            self.tangent[ct.node & MASK] = ct.tangent;
        }
        // Semi-implicit update: the new velocities move the positions.
        self.vel = Vec2::new(u[0], u[1]);
        self.omega = u[2];
        if count > 0 {
            // In flight L is untouched, so it is conserved exactly, not up to rounding.
            self.ang_mom = self.inertia * u[2] + self.shape_mom;
        }
        self.com += self.vel * dt;
        let turn = u[2] * dt;
        self.phi += turn;
        self.ref_dir = rotate(self.ref_dir, turn);
        for j in 0..self.rods - 1 {
            let r = self.joints[j & MASK] as usize & MASK;
            let d = self.rates[r] * dt;
            if d != 0.0 {
                let (lo, hi) = self.limits[r];
                self.theta[r] = clamp(self.theta[r] + d, lo, hi);
                self.rel_dir[r] = rotate(self.rel_dir[r], d);
            }
        }
        self.time += dt;
        if !(self.com.is_finite() && self.vel.is_finite() && self.ang_mom.is_finite() && self.omega.is_finite()) {
            return Err(Invalid::NonFinite);
        }
        Ok(())
    }

    /// Move the whole figure by `offset` (m), keeping its velocities. For tests and tools.
    pub fn translate(&mut self, offset: Vec2) {
        self.com += offset;
    }

    /// Set the centre-of-mass velocity (m/s) and the angular momentum about the centre
    /// of mass (kg·m²/s). For tests and tools.
    pub fn set_motion(&mut self, vel: Vec2, ang_mom: f64) {
        self.vel = vel;
        self.ang_mom = ang_mom;
    }

    /// True if any node touched the ground in the last step.
    pub fn touching(&self) -> bool {
        self.contacts[..self.contact_count].iter().any(|c| c.normal > 0.0)
    }

    /// Refresh the derived node positions after the last step so that [`node`](Self::node)
    /// reports the positions at the current time.
    pub fn refresh(&mut self) {
        self.kinematics();
    }

    /// Total mechanical energy, J: kinetic (translation, rotation, shape), gravitational
    /// and the energy stored in the ground springs. Call after [`refresh`](Self::refresh).
    pub fn energy(&self) -> f64 {
        let mut ke = 0.5 * self.mass * self.vel.length_squared();
        let omega = (self.ang_mom - self.shape_mom) / self.inertia;
        for r in 0..self.rods {
            let (b, t) = (self.base[r] as usize, self.tip[r] as usize);
            let rc = (self.q[b] + self.q[t]) * 0.5 - self.shape_com;
            let vc = rc.perp() * omega + (self.w[b] + self.w[t]) * 0.5 - self.shape_com_vel;
            let spin = omega + self.beta_dot[r];
            ke += 0.5 * self.rod_mass[r] * vc.length_squared() + 0.5 * self.rod_inertia[r] * spin * spin;
        }
        let mut pe = self.mass * self.settings.gravity * self.com.y;
        for i in 0..self.node_count() {
            let y = self.node(i).y;
            if y < 0.0 {
                pe += 0.5 * self.settings.ground_stiffness * y * y;
            }
        }
        ke + pe
    }
}
