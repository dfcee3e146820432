//! The strength-limited articulated model's step (docs/physics.md §11): the motors (§11.2),
//! the joint limits and the ground contact (§3) solved together on the full articulated
//! dynamics (§11.1), then every joule of the step accounted for (§11.4).
//!
//! One step of `dt`: the equations of motion at the step's start give the free momentum
//! M·u + dt·(f − c); the motors, the limits and the contacts add impulses so that, at the
//! new velocities u′, every joint is on its rate–impulse relation ([`motor`]) and every
//! contact obeys the rigid ground's rules (restitution 0, Coulomb friction). An active-set
//! stage guesses each row's mode (the last step's first), solves that guess exactly and
//! corrects it until it is consistent; where it does not settle, the contacts that push are
//! jammed (Painlevé's paradox, `Problem::solve`) and, failing that, projected Gauss–Seidel
//! on the contacts finishes. The positions then move with u′ (semi-implicit Euler).
//!
//! **Energy.** The motors' work Σ λ·θ̇′ and the contacts' Σ P·v′ are what the step may
//! change the mechanical energy by. The discrete step can miss that balance by its own
//! truncation error (of order dt² per step), either way; where its new state holds more
//! energy than the balance allows, the joints' rates are scaled down, at the same momentum
//! and angular momentum, until it holds exactly that. So the step never makes energy, and
//! the energy it removes is reported ([`Balance::correction`]).

// Index loops over small dense matrices read as the algebra does.
#![allow(clippy::needless_range_loop)]

use super::articulated::{Articulated, DOFS};
use super::contact::{self, landing_mode, pushing_mode, Contact, APART, SLIDE_NEG, SLIDE_POS, STICK};
use super::motor::{self, JointRow};
use super::world::{BodyData, Shape, State, World, MASK, SLOTS};
use super::{Invalid, PhysicsSettings};
use crate::figure::MAX_RODS;
use crate::math::dense::{cholesky, cholesky_solve, solve_general, DENSE};
use crate::math::{at_least, clamp, Vec2};

/// Most corrections of the active-set guess per step.
const MAX_PASSES: u32 = 32;
/// Contact rows of the small work arrays (two nodes, or four sliding).
const FEW: usize = 4;
/// Passes in which every row that asks for another mode gets it at once.
const ALL_AT_ONCE_PASSES: u32 = 4;

/// Where one step's energy went, J (docs/physics.md §11.4).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Balance {
    /// Work of the motors, Σ τ·Δθ.
    pub motor_work: f64,
    /// Work of the joint limits (≤ 0: they stop joints without bounce).
    pub limit_work: f64,
    /// Work of the ground's impulses at the nodes' new velocities (≤ 0).
    pub contact_work: f64,
    /// Mechanical energy at the step's start.
    pub energy_before: f64,
    /// Mechanical energy at the step's end.
    pub energy_after: f64,
    /// Energy the step's truncation error would have added, removed from the joints' rates.
    pub correction: f64,
    /// Largest motor power of the step, W (τ·θ̇, delivered positive).
    pub peak_power: f64,
    /// Largest motor torque of the step, |τ|, N·m.
    pub peak_torque: f64,
    /// Summed normal ground impulse over the step, N·s.
    pub ground_impulse: f64,
}

impl Balance {
    /// What the step's energy change misses of the work done: energy_after −
    /// (energy_before + work). Never above rounding.
    pub fn residual(&self) -> f64 {
        self.energy_after - (self.energy_before + self.motor_work + self.limit_work + self.contact_work)
    }
}

/// The motors' commands and results, and the energy bookkeeping, of the dynamic model.
#[derive(Clone, Debug)]
pub struct Motors {
    /// Commanded rate per rod, rad/s (set by the servo, before the limits' clamp).
    pub command: [f64; SLOTS],
    /// Motor torque per rod over the last step, N·m.
    pub torque: [f64; SLOTS],
    mode: [u8; SLOTS],
    /// Mechanical energy of the current state, J.
    pub energy: f64,
    /// The last step's balance.
    pub balance: Balance,
    /// The world's kinematics (`scratch.shape`) and `energy` are those of its state.
    pub(super) fresh: bool,
    /// The step's work space, kept between steps so that no step clears it.
    work: Work,
}

/// The step's equations and rows.
#[derive(Clone, Debug)]
struct Work {
    art: Articulated,
    rows: [Rows; MAX_RODS + 1], // one per node at most
}

impl Motors {
    /// No commands, nothing done.
    pub const IDLE: Motors = Motors {
        command: [0.0; SLOTS],
        torque: [0.0; SLOTS],
        mode: [motor::HOLD; SLOTS],
        energy: 0.0,
        balance: Balance {
            motor_work: 0.0,
            limit_work: 0.0,
            contact_work: 0.0,
            energy_before: 0.0,
            energy_after: 0.0,
            correction: 0.0,
            peak_power: 0.0,
            peak_torque: 0.0,
            ground_impulse: 0.0,
        },
        fresh: false,
        work: Work { art: Articulated::ZERO, rows: [NO_ROWS; MAX_RODS + 1] },
    };
}

/// Mechanical energy (J) of `state` with the kinematics `shape`: kinetic and gravitational,
/// and the part of the kinetic energy that the joints' rates carry at fixed momentum and
/// angular momentum, ½·θ̇ᵀ(K − b·bᵀ/I)·θ̇ (what scaling the rates by s scales by s²).
pub fn mechanical_energy(body: &BodyData, gravity: f64, state: &State, shape: &Shape) -> (f64, f64) {
    let omega = (state.ang_mom - shape.shape_mom) / shape.inertia;
    let mut relative = 0.0;
    for k in 0..body.rods {
        let r = body.order[k & MASK] as usize & MASK;
        let (b, t) = (body.base[r] as usize & MASK, body.tip[r] as usize & MASK);
        let rc = (shape.q[b] + shape.q[t]).scale(0.5) - shape.shape_com;
        let vc = rc.perp() * omega + (shape.w[b] + shape.w[t]).scale(0.5) - shape.shape_com_vel;
        let spin = omega + shape.beta_dot[r];
        relative += 0.5 * body.rod_mass[r] * vc.length_squared() + 0.5 * body.rod_inertia[r] * spin * spin;
    }
    let turning = 0.5 * state.ang_mom * state.ang_mom / shape.inertia;
    let total = 0.5 * body.mass * state.vel.length_squared() + relative + body.mass * gravity * state.com.y;
    (total, relative - turning)
}

/// The commanded rate of each joint: the exact approach to its target over one step, at
/// most ω_max, slowed so that braking at α_max stops it at its limits (§11.2).
pub(super) fn command(world: &mut World, targets: &[f64], approach: f64) {
    let body = &world.body;
    let dt = world.settings.dt;
    let (cap, alpha) = (world.settings.omega_max, world.settings.alpha_max);
    let change = alpha * dt;
    for j in 0..body.rods - 1 {
        let r = body.joints[j & MASK] as usize & MASK;
        let theta = world.state.theta[r];
        let rate = clamp((targets[r] - theta) * approach / dt, -cap, cap);
        let (lo, hi) = body.limits[r];
        let room = if rate > 0.0 { hi - theta } else { theta - lo };
        let towards = if rate > 0.0 { change } else { -change };
        let rate = if rate != 0.0 && rate * (rate + towards) > room * (2.0 * alpha) {
            let speed = (change * change + at_least(room, 0.0) * (8.0 * alpha)).sqrt() - change;
            if rate > 0.0 {
                speed * 0.5
            } else {
                speed * -0.5
            }
        } else {
            rate
        };
        world.motors.command[r] = rate;
    }
}

/// One contact's rows in the generalized velocities.
#[derive(Clone, Copy, Debug)]
struct Rows {
    node: usize,
    y: f64,
    floor: f64,     // the normal velocity it may not go below, m/s
    n: [f64; DOFS], // vertical velocity row
    t: [f64; DOFS], // horizontal velocity row
    mode: u8,
    normal: f64,
    tangent: f64,
}

const NO_ROWS: Rows =
    Rows { node: 0, y: 0.0, floor: 0.0, n: [0.0; DOFS], t: [0.0; DOFS], mode: APART, normal: 0.0, tangent: 0.0 };

/// Everything the solve of one step works on.
struct Problem<'a> {
    art: &'a Articulated,
    rhs: [f64; DOFS],  // free momentum M·u + dt·(f − c)
    free: [f64; DOFS], // the start's velocities after gravity (exact for the centre of mass)
    mu: f64,
    eps: f64,
    slack: f64,     // velocity slack of the contacts, m/s
    tol: f64,       // impulse tolerance of the contacts, N·s
    tol_joint: f64, // impulse tolerance of the joints, N·m·s
    sweeps: u32,
}

/// Advance `world` one step of the dynamic model (see the module's documentation).
pub(super) fn step(world: &mut World) -> Result<(), Invalid> {
    let World { settings, body, state, scratch, motors } = world;
    let settings: &PhysicsSettings = settings;
    let dt = settings.dt;
    let g = settings.gravity;
    scratch.sweeps = 0;
    if !motors.fresh {
        state.shape(body, &mut scratch.shape);
        motors.energy = mechanical_energy(body, g, state, &scratch.shape).0;
    }
    let shape = &scratch.shape;
    let omega0 = (state.ang_mom - shape.shape_mom) / shape.inertia;
    let energy_before = motors.energy;
    // Guards on the state entering the step, and the first contact candidates: the nodes
    // on or in the ground and those that would reach it under gravity alone.
    let cap2 = body.speed_limit * body.speed_limit;
    let mut candidates = [0usize; SLOTS];
    let mut count = 0;
    let mut in_ground = false;
    let mut listed: u32 = 0;
    for i in 0..=body.rods {
        let i = i & MASK;
        let r = shape.q[i] - shape.shape_com;
        let s = shape.w[i] - shape.shape_com_vel;
        let y = state.com.y + r.y;
        let v = contact::point_velocity([state.vel.x, state.vel.y, omega0], r, s);
        if v.length_squared() > cap2 {
            return Err(Invalid::TooFast);
        }
        if y <= 0.0 || y + dt * (v.y - g * dt) < 0.0 {
            if y < -body.depth_limit {
                return Err(Invalid::TooDeep);
            }
            in_ground |= y < 0.0;
            candidates[count & MASK] = i;
            listed |= 1 << i;
            count += 1;
        }
    }
    // The equations of motion at the step's start.
    let art = &mut motors.work.art;
    art.build(body, shape, omega0);
    let art = &motors.work.art;
    let dofs = art.dofs;
    let joints = body.rods - 1;
    let mut u0 = [0.0; DOFS];
    u0[0] = state.vel.x;
    u0[1] = state.vel.y;
    u0[2] = omega0;
    for j in 0..joints {
        u0[3 + j] = state.rates[body.joints[j & MASK] as usize & MASK];
    }
    let mut rhs = [0.0; DOFS];
    rhs[0] = body.mass * state.vel.x;
    rhs[1] = body.mass * state.vel.y - body.mass * g * dt;
    for a in 2..dofs {
        let mut m = 0.0;
        for b in 2..dofs {
            m += art.mass[a][b] * u0[b];
        }
        rhs[a] = m - dt * art.bias[a];
    }
    if !rhs[2..dofs].iter().all(|x| x.is_finite()) {
        return Err(Invalid::NonFinite);
    }
    // The velocities at the step's start after gravity: what first guesses read.
    let mut free = u0;
    free[1] = state.vel.y - g * dt;
    let weight_impulse = body.mass * at_least(g, 9.81) * dt;
    let tol = settings.contact_tolerance * weight_impulse;
    let problem = Problem {
        art,
        rhs,
        free,
        mu: settings.friction,
        eps: settings.contact_compliance / body.mass,
        slack: tol / body.mass,
        tol,
        tol_joint: tol * body.extent,
        sweeps: settings.contact_sweeps,
    };
    // The joints' rows, from the commands and the last step's modes.
    let mut rows_j = [JointRow::default(); SLOTS];
    for j in 0..joints {
        let r = body.joints[j & MASK] as usize & MASK;
        let strength = (body.torque_max[r], body.power_max[r]);
        rows_j[j] = JointRow::new(motors.command[r], state.theta[r], body.limits[r], strength, dt, motors.mode[r]);
    }
    // The contacts' rows; the last step's impulses pick their first modes.
    let rows_c = &mut motors.work.rows;
    let add_contact = |rows: &mut Rows, i: usize, warm: (f64, f64)| {
        let y = state.com.y + (shape.q[i] - shape.shape_com).y;
        rows.node = i;
        rows.y = y;
        rows.floor = -at_least(y, 0.0) / dt;
        art.node_rows(i, shape.q[i], &mut rows.t, &mut rows.n);
        rows.normal = warm.0;
        rows.tangent = warm.1;
    };
    for k in 0..count {
        let i = candidates[k];
        add_contact(&mut rows_c[k], i, (state.normal_impulse[i], state.tangent_impulse[i]));
    }
    let mut u = free;
    loop {
        scratch.sweeps += problem.solve(&mut rows_j[..joints], &mut rows_c[..count], &mut u);
        // A node the solve swings into the ground joins, and the solve repeats.
        let before = count;
        for i in 0..=body.rods {
            if listed & (1 << i) != 0 {
                continue;
            }
            let mut x = [0.0; DOFS];
            let mut yv = [0.0; DOFS];
            art.node_rows(i, shape.q[i], &mut x, &mut yv);
            let y = state.com.y + (shape.q[i] - shape.shape_com).y;
            if y + dt * dot(&yv, &u, dofs) < 0.0 {
                add_contact(&mut rows_c[count], i, (0.0, 0.0));
                listed |= 1 << i;
                count += 1;
            }
        }
        if count == before {
            break;
        }
    }
    // Work of every impulse at the new velocities, and the step's largest motor effort.
    let mut balance = Balance { energy_before, ..Balance::default() };
    for (j, row) in rows_j[..joints].iter().enumerate() {
        let r = body.joints[j & MASK] as usize & MASK;
        let rate = u[3 + j];
        let m = row.motor_impulse();
        balance.motor_work += m * rate;
        balance.limit_work += (row.impulse - m) * rate;
        let torque = m / dt;
        motors.torque[r] = torque;
        motors.mode[r] = row.mode;
        balance.peak_power = at_least(balance.peak_power, torque * rate);
        balance.peak_torque = at_least(balance.peak_torque, torque.abs());
    }
    let mut turn_impulse = 0.0;
    for i in 0..=body.rods {
        state.normal_impulse[i & MASK] = 0.0;
        state.tangent_impulse[i & MASK] = 0.0;
    }
    for (k, rows) in rows_c[..count].iter().enumerate() {
        let (vn, vt) = (dot(&rows.n, &u, dofs), dot(&rows.t, &u, dofs));
        balance.contact_work += rows.normal * vn + rows.tangent * vt;
        balance.ground_impulse += rows.normal;
        turn_impulse += rows.normal * rows.n[2] + rows.tangent * rows.t[2];
        let i = rows.node & MASK;
        state.normal_impulse[i] = rows.normal;
        state.tangent_impulse[i] = rows.tangent;
        state.window_impulse[i] += rows.normal;
        let r = shape.q[i] - shape.shape_com;
        scratch.contacts[k & MASK] =
            Contact::new(i, r, shape.w[i] - shape.shape_com_vel, rows.y, rows.normal, rows.tangent);
    }
    scratch.contact_count = count;
    // Penetration left by the curvature of earlier steps is lifted out by a displacement
    // that adds no velocity (as in the kinematic model); its energy is in the balance.
    let mut shift = [0.0; 3];
    if in_ground && count > 0 {
        let solve_body = body.contact.with_inertia(1.0 / shape.inertia);
        shift = contact::separate(&scratch.contacts[..count], &solve_body);
    }
    scratch.omega = u[2];
    // Semi-implicit Euler: the positions move with the new velocities.
    state.window_time += dt;
    state.vel = Vec2::new(u[0], u[1]);
    if count > 0 {
        state.ang_mom += turn_impulse;
    }
    state.com += Vec2::new(u[0] + shift[0], u[1] + shift[1]).scale(dt);
    let turn = (u[2] + shift[2]) * dt;
    state.phi += turn;
    state.ref_dir = super::rotation::rotate(state.ref_dir, turn);
    for j in 0..joints {
        let r = body.joints[j & MASK] as usize & MASK;
        let (lo, hi) = body.limits[r];
        let rate = clamp(u[3 + j], rows_j[j].low, rows_j[j].high);
        state.rates[r] = rate;
        let d = rate * dt;
        if d != 0.0 {
            state.theta[r] = clamp(state.theta[r] + d, lo, hi);
            state.rel_dir[r] = super::rotation::rotate(state.rel_dir[r], d);
        }
    }
    state.time += dt;
    if !(state.com.is_finite() && state.vel.is_finite() && state.ang_mom.is_finite() && u[2].is_finite()) {
        return Err(Invalid::NonFinite);
    }
    // The energy of the new state, held to the balance (module docs).
    state.shape(body, &mut scratch.shape);
    let (mut energy, internal) = mechanical_energy(body, g, state, &scratch.shape);
    let allowed = energy_before + balance.motor_work + balance.limit_work + balance.contact_work;
    if energy > allowed && internal > 0.0 {
        let excess = energy - allowed;
        let keep = at_least(1.0 - excess / internal, 0.0).sqrt();
        for j in 0..joints {
            let r = body.joints[j & MASK] as usize & MASK;
            state.rates[r] *= keep;
        }
        state.shape(body, &mut scratch.shape);
        let corrected = mechanical_energy(body, g, state, &scratch.shape).0;
        balance.correction = energy - corrected;
        energy = corrected;
    }
    if !energy.is_finite() {
        return Err(Invalid::NonFinite);
    }
    balance.energy_after = energy;
    motors.energy = energy;
    motors.balance = balance;
    motors.fresh = true;
    Ok(())
}

#[inline(always)]
fn dot(a: &[f64; DOFS], b: &[f64; DOFS], n: usize) -> f64 {
    let mut s = 0.0;
    for k in 0..n {
        s += a[k] * b[k];
    }
    s
}

impl Problem<'_> {
    /// The first guess of the contacts' modes: a contact that pushed in the last step keeps
    /// its mode, one that the free motion takes into the ground joins sticking or sliding
    /// as it moves.
    fn guess_modes(&self, contacts: &mut [Rows]) {
        let dofs = self.art.dofs;
        let mu = self.mu;
        for ct in contacts.iter_mut() {
            ct.mode = if ct.normal > 0.0 {
                pushing_mode(ct.normal, ct.tangent, mu)
            } else if dot(&ct.n, &self.free, dofs) < ct.floor {
                landing_mode(dot(&ct.t, &self.free, dofs), self.slack)
            } else {
                APART
            };
        }
    }

    /// Solve the step's rows: the active set from the guessed modes; where it does not
    /// settle, again with every contact that pushes jammed (sticking, its friction free
    /// to leave the cone: the resolution of Painlevé's paradox, where sliding friction
    /// would press a node harder into the ground than it lets it slide, so that neither
    /// sticking within the cone nor sliding is consistent); where that does not settle
    /// either, projected Gauss–Seidel on the contacts. Returns the Gauss–Seidel sweeps.
    fn solve(&self, joints: &mut [JointRow], contacts: &mut [Rows], u: &mut [f64; DOFS]) -> u32 {
        self.guess_modes(contacts);
        if self.active_set(joints, contacts, u, false) {
            return 0;
        }
        for ct in contacts.iter_mut() {
            if ct.mode == SLIDE_POS || ct.mode == SLIDE_NEG {
                ct.mode = STICK;
            }
        }
        if self.active_set(joints, contacts, u, true) {
            return 0;
        }
        self.fallback(joints, contacts, u)
    }

    /// The active-set stage: solve the modes exactly, correct them, repeat. Leaves the
    /// velocities in `u` and the impulses in the rows; true if the modes settled. `jam`:
    /// sticking contacts stay sticking whatever friction they need.
    fn active_set(&self, joints: &mut [JointRow], contacts: &mut [Rows], u: &mut [f64; DOFS], jam: bool) -> bool {
        let dofs = self.art.dofs;
        let mu = self.mu;
        for pass in 0..MAX_PASSES {
            self.solve_modes(joints, contacts, u, true);
            // Proposals: (row, mode, strength); joints first, then contacts.
            let mut wanted = 0;
            let mut strongest = (usize::MAX, 0u8, -1.0f64);
            let mut proposals = [(0u8, 0.0f64); 2 * SLOTS];
            for (j, row) in joints.iter().enumerate() {
                let stiffness = self.art.mass[3 + j][3 + j];
                let p = row.proposal(u[3 + j], self.tol_joint / stiffness, self.tol_joint, stiffness);
                proposals[j] = p;
                if p.0 != row.mode {
                    wanted += 1;
                    if p.1 > strongest.2 {
                        strongest = (j, p.0, p.1);
                    }
                }
            }
            let nj = joints.len();
            for (k, ct) in contacts.iter_mut().enumerate() {
                let vn = dot(&ct.n, u, dofs);
                let vt = dot(&ct.t, u, dofs);
                let mut p = (ct.mode, 0.0);
                if ct.mode == APART {
                    if vn < ct.floor - self.slack {
                        p = (landing_mode(vt, self.slack), (ct.floor - vn) * self.tol / self.slack);
                    }
                } else if ct.normal < 0.0 {
                    p = (APART, -ct.normal);
                } else if ct.mode == STICK {
                    if !jam && ct.tangent.abs() > mu * ct.normal {
                        p = (if ct.tangent > 0.0 { SLIDE_NEG } else { SLIDE_POS }, ct.tangent.abs() - mu * ct.normal);
                    }
                } else {
                    let sigma = if ct.mode == SLIDE_POS { 1.0 } else { -1.0 };
                    if sigma * vt < -self.slack {
                        p = (STICK, -sigma * vt * self.tol / self.slack);
                    }
                }
                proposals[nj + k] = p;
                if p.0 != ct.mode {
                    wanted += 1;
                    if p.1 > strongest.2 {
                        strongest = (nj + k, p.0, p.1);
                    }
                }
            }
            if wanted == 0 {
                return true;
            }
            let one_at_a_time = pass >= ALL_AT_ONCE_PASSES;
            for (j, row) in joints.iter_mut().enumerate() {
                if proposals[j].0 != row.mode && (!one_at_a_time || strongest.0 == j) {
                    row.mode = proposals[j].0;
                }
            }
            for (k, ct) in contacts.iter_mut().enumerate() {
                if proposals[nj + k].0 != ct.mode && (!one_at_a_time || strongest.0 == nj + k) {
                    ct.mode = proposals[nj + k].0;
                }
            }
        }
        false
    }

    /// The last resort: keep the joints' modes, solve the contacts by projected
    /// Gauss–Seidel, and let the joints change mode (all at once) until they agree.
    /// Returns the sweeps.
    fn fallback(&self, joints: &mut [JointRow], contacts: &mut [Rows], u: &mut [f64; DOFS]) -> u32 {
        let mu = self.mu;
        let mut sweeps = 0;
        for _ in 0..MAX_PASSES {
            sweeps += self.solve_modes(joints, contacts, u, false);
            let mut changed = false;
            for (j, row) in joints.iter_mut().enumerate() {
                let stiffness = self.art.mass[3 + j][3 + j];
                let p = row.proposal(u[3 + j], self.tol_joint / stiffness, self.tol_joint, stiffness);
                if p.0 != row.mode {
                    row.mode = p.0;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        for ct in contacts.iter_mut() {
            ct.mode = if ct.normal <= 0.0 { APART } else { pushing_mode(ct.normal, ct.tangent, mu) };
        }
        sweeps
    }

    /// Solve the rows of the current modes: the joints of fixed rate take their rates,
    /// those pushing at their bound give it. `exact`: the contact rows of the modes
    /// (normal, and tangent when sticking) are solved exactly in contact space, with the
    /// compliance ε on the diagonal; otherwise every contact's normal and tangent rows are
    /// solved by projected Gauss–Seidel in contact space (the fallback), whatever their
    /// modes. Returns the Gauss–Seidel sweeps.
    fn solve_modes(&self, joints: &mut [JointRow], contacts: &mut [Rows], u: &mut [f64; DOFS], exact: bool) -> u32 {
        // Work arrays sized to the rows in use: most steps have a few.
        let rows: usize = contacts
            .iter()
            .map(|ct| match (exact, ct.mode) {
                (false, _) => 2,
                (true, APART) => 0,
                (true, STICK) => 2,
                _ => 1,
            })
            .sum();
        // Turning unknowns: ω and the joints that push at their bounds.
        let turning = 1 + joints.iter().filter(|r| !r.fixed_rate()).count();
        match (rows <= FEW, turning <= FEW) {
            (true, true) => self.solve_rows::<FEW, FEW>(joints, contacts, u, exact),
            (true, false) => self.solve_rows::<FEW, DOFS>(joints, contacts, u, exact),
            (false, true) => self.solve_rows::<DENSE, FEW>(joints, contacts, u, exact),
            (false, false) => self.solve_rows::<DENSE, DOFS>(joints, contacts, u, exact),
        }
    }

    /// [`solve_modes`](Self::solve_modes) with at most `M` contact rows and `T` turning
    /// unknowns.
    fn solve_rows<const M: usize, const T: usize>(
        &self,
        joints: &mut [JointRow],
        contacts: &mut [Rows],
        u: &mut [f64; DOFS],
        exact: bool,
    ) -> u32 {
        let art = self.art;
        let dofs = art.dofs;
        // The unknown velocities: the centre of mass, the turning, the pushing joints.
        let mut index = [0usize; DOFS];
        let mut d = 3;
        for (a, slot) in index.iter_mut().enumerate().take(3) {
            *slot = a;
        }
        let mut known = [0.0; DOFS]; // rates of the fixed-rate joints, 0 elsewhere
        let mut is_known = [false; DOFS];
        let mut rhs = self.rhs;
        for (j, row) in joints.iter().enumerate() {
            if row.fixed_rate() {
                known[3 + j] = row.rate();
                is_known[3 + j] = true;
            } else {
                index[d] = 3 + j;
                d += 1;
                rhs[3 + j] += row.push();
            }
        }
        // Turning block of the unknowns, and its right side with the known rates moved over.
        let t = d - 2;
        let mut h = [[0.0; T]; T];
        let mut z0 = [0.0; DOFS];
        for p in 0..t {
            let a = index[2 + p];
            let mut s = rhs[a];
            for b in 3..dofs {
                if is_known[b] {
                    s -= art.mass[a][b] * known[b];
                }
            }
            z0[2 + p] = s;
            for q in 0..t {
                h[p][q] = art.mass[a][index[2 + q]];
            }
        }
        z0[0] = self.free[0];
        z0[1] = self.free[1];
        if !cholesky(&mut h, t) {
            // Not positive definite: only a state gone wrong gets here; the step ends invalid.
            u.fill(f64::NAN);
            return 0;
        }
        cholesky_solve(&h, t, &mut z0[2..2 + t]);
        // Contact rows in the unknowns: a (the row), M⁻¹·d (d its impulse direction).
        let mut m = 0;
        let mut a_rows = [[0.0; DOFS]; M];
        let mut y_cols = [[0.0; DOFS]; M];
        let mut target = [0.0; M]; // the row's goal less what the known rates give
        let mut owner = [(0usize, false); M]; // (contact, is tangent)
        let mut slides = [0.0; M]; // σμ of a sliding contact's normal row, else 0
        let inv_m = 1.0 / art.mass[0][0];
        for (k, ct) in contacts.iter().enumerate() {
            if exact && ct.mode == APART {
                continue;
            }
            let sm = match ct.mode {
                SLIDE_POS if exact => self.mu,
                SLIDE_NEG if exact => -self.mu,
                _ => 0.0,
            };
            let tangent_row = !exact || ct.mode == STICK;
            for (row, goal, tangent) in [(&ct.n, ct.floor, false), (&ct.t, 0.0, true)] {
                if tangent && !tangent_row {
                    continue;
                }
                // The impulse's direction: the row itself, or for a slide the normal row
                // less σμ times the tangent row.
                let slide = if tangent { 0.0 } else { sm };
                let dir = |a: usize| if slide == 0.0 { row[a] } else { row[a] - slide * ct.t[a] };
                let mut offset = 0.0;
                for b in 3..dofs {
                    if is_known[b] {
                        offset += row[b] * known[b];
                    }
                }
                for p in 0..d {
                    a_rows[m][p] = row[index[p]];
                }
                let mut y = [0.0; DOFS];
                y[0] = dir(0) * inv_m;
                y[1] = dir(1) * inv_m;
                for p in 0..t {
                    y[2 + p] = dir(index[2 + p]);
                }
                cholesky_solve(&h, t, &mut y[2..2 + t]);
                y_cols[m] = y;
                target[m] = goal - offset;
                owner[m] = (k, tangent);
                slides[m] = slide;
                m += 1;
            }
        }
        let mut lambda = [0.0; M];
        let mut sweeps = 0;
        if m > 0 {
            let mut w = [[0.0; M]; M];
            let mut free_v = [0.0; M]; // each row's velocity without contact impulses
            for r in 0..m {
                let mut az0 = 0.0;
                for p in 0..d {
                    az0 += a_rows[r][p] * z0[p];
                }
                free_v[r] = az0;
                for c in 0..m {
                    let mut s = 0.0;
                    for p in 0..d {
                        s += a_rows[r][p] * y_cols[c][p];
                    }
                    w[r][c] = s;
                }
            }
            if exact {
                for r in 0..m {
                    lambda[r] = target[r] - free_v[r];
                    w[r][r] += self.eps;
                }
                if !solve_general(&mut w, m, &mut lambda) {
                    lambda[..m].fill(0.0);
                }
            } else {
                sweeps = self.contact_gauss_seidel(contacts, &w, &free_v, &target, &owner, m, &mut lambda);
            }
        }
        // The new velocities.
        let mut z = z0;
        for r in 0..m {
            for p in 0..d {
                z[p] += y_cols[r][p] * lambda[r];
            }
        }
        *u = known;
        for p in 0..d {
            u[index[p]] = z[p];
        }
        // Impulses: the contacts', then the fixed-rate joints' from their momentum rows.
        for ct in contacts.iter_mut() {
            ct.normal = 0.0;
            ct.tangent = 0.0;
        }
        for r in 0..m {
            let (k, tangent) = owner[r];
            let ct = &mut contacts[k];
            if tangent {
                ct.tangent = lambda[r];
            } else {
                ct.normal = lambda[r];
                if exact && (ct.mode == SLIDE_POS || ct.mode == SLIDE_NEG) {
                    ct.tangent = if ct.mode == SLIDE_POS { -self.mu * lambda[r] } else { self.mu * lambda[r] };
                }
            }
        }
        for (j, row) in joints.iter_mut().enumerate() {
            let a = 3 + j;
            if row.fixed_rate() {
                let mut s = -self.rhs[a];
                for b in 2..dofs {
                    s += art.mass[a][b] * u[b];
                }
                for r in 0..m {
                    let (k, tangent) = owner[r];
                    let ct = &contacts[k];
                    let dir = if tangent { ct.t[a] } else { ct.n[a] - slides[r] * ct.t[a] };
                    s -= dir * lambda[r];
                }
                row.impulse = s;
            } else {
                row.impulse = row.push();
            }
        }
        sweeps
    }

    /// Projected Gauss–Seidel on the contact rows in contact space (`w` the rows' Delassus
    /// matrix, `free_v` their velocities without impulses, `target` their goals, normal
    /// then tangent per contact), warm-started from the contacts' impulses; returns the
    /// sweeps. At convergence every normal impulse is non-negative and pushes only where
    /// its node meets its floor, and every friction impulse stays in the cone and opposes
    /// the slip: no contact impulse does positive work.
    #[allow(clippy::too_many_arguments)]
    fn contact_gauss_seidel<const M: usize>(
        &self,
        contacts: &[Rows],
        w: &[[f64; M]; M],
        free_v: &[f64; M],
        target: &[f64; M],
        owner: &[(usize, bool); M],
        m: usize,
        lambda: &mut [f64; M],
    ) -> u32 {
        let mut v = *free_v;
        for r in 0..m {
            let (k, tangent) = owner[r];
            let ct = &contacts[k];
            lambda[r] = if tangent { ct.tangent } else { at_least(ct.normal, 0.0) };
        }
        for r in 0..m {
            let (k, tangent) = owner[r];
            if tangent {
                let bound = self.mu * lambda[r - 1];
                lambda[r] = clamp(lambda[r], -bound, bound);
            }
            let _ = k;
        }
        for c in 0..m {
            for r in 0..m {
                v[r] += w[r][c] * lambda[c];
            }
        }
        let cap = 8 * self.sweeps;
        let mut sweep = 0;
        while sweep < cap {
            sweep += 1;
            let mut largest: f64 = 0.0;
            for r in 0..m {
                let tangent = owner[r].1;
                let next = if tangent {
                    let bound = self.mu * lambda[r - 1];
                    clamp(lambda[r] + (target[r] - v[r]) / w[r][r], -bound, bound)
                } else {
                    at_least(lambda[r] + (target[r] - v[r]) / w[r][r], 0.0)
                };
                let change = next - lambda[r];
                if change != 0.0 {
                    lambda[r] = next;
                    for q in 0..m {
                        v[q] += w[q][r] * change;
                    }
                }
                largest = at_least(largest, change.abs());
            }
            if largest <= self.tol * 1e-3 {
                break;
            }
        }
        sweep
    }
}
