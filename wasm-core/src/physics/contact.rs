//! Rigid ground contact (the ground is the line y = 0): a velocity-level solve with
//! restitution 0 and Coulomb friction, on the body's three velocities (docs/physics.md).
//!
//! The body has three free velocities u = (vₓ, v_y, ω), ω the reference rod's angular
//! velocity; a node at r from the centre of mass with shape velocity s moves at
//! v = (vₓ − ω r_y + sₓ, v_y + ω rₓ + s_y). Per step each contact gets a normal impulse
//! λₙ ≥ 0 and a friction impulse |λₜ| ≤ μ λₙ such that, at the new velocities,
//! - a node above the ground (height y ≥ 0) ends the step no lower than the ground,
//!   v_y ≥ −y/dt (speculative contact: it lands exactly, never bounces), and a node in
//!   the ground stops sinking, v_y ≥ 0;
//! - λₙ > 0 only where that bound is met with equality (complementarity);
//! - a node whose friction is inside the cone does not slide, one on its edge slides
//!   against the friction (maximal dissipation).
//!
//! The impulses are found in two stages. An active-set solve guesses each contact's mode
//! (apart, sticking, sliding either way; the last step's modes first), solves the rows of
//! that guess exactly in the body's three velocities ([`solve_modes`]), and corrects the
//! guess until it is consistent. Projected Gauss–Seidel ([`solve`]) then starts from those
//! impulses and sweeps until no impulse changes by more than a tolerance (capped in sweeps:
//! nothing loops forever); it only polishes what the active set left, and alone would
//! converge slowly where rows are nearly parallel (two feet close together). Every impulse only removes approach or sliding
//! velocity, so the contact never adds energy. Penetration left by the curvature of a step
//! is removed by a separate displacement (split impulse) that moves the body but adds no
//! velocity.

use crate::math::{at_least, clamp, Every, F64x2, M64x2, Mask, Real, Select, Vec2};

/// One node on, in, or about to reach the ground.
#[derive(Clone, Copy, Debug, Default)]
pub struct Contact {
    /// Node index.
    pub node: usize,
    /// Position relative to the centre of mass, m.
    pub r: Vec2,
    /// Shape velocity of the node relative to the centre of mass, m/s.
    pub s: Vec2,
    /// Height of the node at the start of the step (negative: penetration), m.
    pub y: f64,
    /// Normal impulse over the step, N·s (≥ 0).
    pub normal: f64,
    /// Friction impulse over the step, N·s (|tangent| ≤ μ·normal).
    pub tangent: f64,
    // Effective masses of the normal and tangent rows, kg.
    mass_n: f64,
    mass_t: f64,
    // Active-set mode: APART, STICK, or SLIDE_POS / SLIDE_NEG (sliding toward ±x).
    mode: u8,
}

/// Contact modes of the active-set solves (this one, and the articulated model's).
pub(super) const APART: u8 = 0;
pub(super) const STICK: u8 = 1;
pub(super) const SLIDE_POS: u8 = 2;
pub(super) const SLIDE_NEG: u8 = 3;

/// Most corrections of the active-set guess per step; one or two suffice almost always.
const MAX_PASSES: u32 = 24;
/// Passes in which every contact that asks for another mode gets it at once.
const ALL_AT_ONCE_PASSES: u32 = 4;

/// Velocity of a point at offset `r` from the centre of mass that moves with shape velocity
/// `s`, for body velocities `u` = (vₓ, v_y, ω): (vₓ − ω r_y + sₓ, v_y + ω rₓ + s_y). The one
/// place this formula is written; the contact rows, the join test and
/// [`World::node_velocity`](super::World::node_velocity) use it.
#[inline(always)]
pub fn point_velocity<R: Real>(u: [R; 3], r: Vec2<R>, s: Vec2<R>) -> Vec2<R> {
    Vec2::new(u[0] - u[2] * r.y + s.x, u[1] + u[2] * r.x + s.y)
}

impl Contact {
    /// This contact's node velocity for body velocities `u`.
    #[inline(always)]
    pub fn velocity(&self, u: [f64; 3]) -> Vec2 {
        point_velocity(u, self.r, self.s)
    }

    /// A node at height `y` (m) with offset `r` from the centre of mass and shape velocity
    /// `s`; `normal` and `tangent` (N·s) are the warm start, the node's impulses of the last
    /// step.
    #[inline(always)]
    pub fn new(node: usize, r: Vec2, s: Vec2, y: f64, normal: f64, tangent: f64) -> Self {
        Contact { node, r, s, y, normal, tangent, mass_n: 0.0, mass_t: 0.0, mode: APART }
    }
}

/// The body's mass properties and the solver's settings for one step (the inertia per
/// lane for [`solve_modes_lanes`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct Body<R = f64> {
    /// 1 / total mass, 1/kg.
    pub inv_mass: f64,
    /// 1 / inertia about the centre of mass, 1/(kg·m²).
    pub inv_inertia: R,
    /// Friction coefficient μ.
    pub mu: f64,
    /// Step, s.
    pub dt: f64,
    /// Largest impulse change (N·s) in a sweep at which the solve stops.
    pub tolerance: f64,
    /// Most sweeps per solve.
    pub sweeps: u32,
    /// Compliance ε of the active-set rows, velocity per impulse (1/kg): so small that it
    /// only makes redundant rows (more contacts than the body has velocities) solvable,
    /// with the least-norm split of the impulses among them.
    pub compliance: f64,
}

/// Solve a 3×3 system by Gaussian elimination with partial pivoting (sliding friction
/// makes the matrix non-symmetric). Written out for three rows, so every entry stays in a
/// local: with indexing by a loop variable the matrix lives in memory, which costs
/// WebAssembly dearly.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> [f64; 3] {
    use core::mem::swap;
    let [mut r0, mut r1, mut r2] = a;
    let [mut b0, mut b1, mut b2] = b;
    // Column 0: the first row with the strictly largest magnitude is the pivot.
    let (mut pivot, mut largest) = (0, r0[0].abs());
    if r1[0].abs() > largest {
        (pivot, largest) = (1, r1[0].abs());
    }
    if r2[0].abs() > largest {
        pivot = 2;
    }
    if pivot == 1 {
        swap(&mut r0, &mut r1);
        swap(&mut b0, &mut b1);
    } else if pivot == 2 {
        swap(&mut r0, &mut r2);
        swap(&mut b0, &mut b2);
    }
    let inv = 1.0 / r0[0];
    let f = r1[0] * inv;
    (r1[1], r1[2], b1) = (r1[1] - f * r0[1], r1[2] - f * r0[2], b1 - f * b0);
    let f = r2[0] * inv;
    (r2[1], r2[2], b2) = (r2[1] - f * r0[1], r2[2] - f * r0[2], b2 - f * b0);
    // Column 1.
    if r2[1].abs() > r1[1].abs() {
        swap(&mut r1, &mut r2);
        swap(&mut b1, &mut b2);
    }
    let f = r2[1] * (1.0 / r1[1]);
    (r2[2], b2) = (r2[2] - f * r1[2], b2 - f * b1);
    let x2 = b2 / r2[2];
    let x1 = (b1 - r1[2] * x2) / r1[1];
    let x0 = (b0 - r0[1] * x1 - r0[2] * x2) / r0[0];
    [x0, x1, x2]
}

/// The mode of a contact that pushed with impulses (`normal` > 0, `tangent`), N·s: sliding
/// if its friction is on the cone's edge (against the slide), else sticking.
#[inline(always)]
pub(super) fn pushing_mode(normal: f64, tangent: f64, mu: f64) -> u8 {
    let edge = mu * normal * (1.0 - 1e-9);
    if tangent >= edge {
        SLIDE_NEG
    } else if tangent <= -edge {
        SLIDE_POS
    } else {
        STICK
    }
}

/// The mode a contact joins in: sliding if it moves along the ground at `vt` (m/s) by more
/// than `slack`, else sticking.
#[inline(always)]
pub(super) fn landing_mode(vt: f64, slack: f64) -> u8 {
    if vt > slack {
        SLIDE_POS
    } else if vt < -slack {
        SLIDE_NEG
    } else {
        STICK
    }
}

/// The active-set stage: new body velocities from the free velocities `u`, and the
/// contacts' impulses, exact for the modes it settles on. Returns the velocities and
/// whether the modes settled (false: they still changed after the last pass).
///
/// For a guess of modes, every sticking contact contributes a normal and a tangent row,
/// every sliding one a normal row whose impulse carries friction μλₙ against the slide.
/// A row j asks aⱼ·u' = fⱼ of the velocities u' = u + M⁻¹ Σ dⱼ λⱼ (aⱼ the row, dⱼ its
/// impulse direction). With the compliance ε the m×m system (A M⁻¹ Dᵀ + ε I) λ = r is
/// solved through the Woodbury identity in the 3×3 space of the body:
/// Δu = (ε I + Σ M⁻¹dⱼ aⱼᵀ)⁻¹ Σ M⁻¹dⱼ rⱼ and λⱼ = (rⱼ − aⱼ·Δu)/ε.
#[inline(always)]
pub fn solve_modes(contacts: &mut [Contact], body: &Body, u: [f64; 3]) -> ([f64; 3], bool) {
    let eps = body.compliance;
    let inv_eps = 1.0 / eps;
    let (im, ii, mu) = (body.inv_mass, body.inv_inertia, body.mu);
    let inv_dt = 1.0 / body.dt;
    // Velocity slack before a mode changes: what the impulse tolerance moves the body by.
    let slack = body.tolerance * im;
    // The first guess: a contact that pushed in the last step keeps its mode (sliding if
    // its friction was on the cone's edge), one that the free motion takes into the
    // ground joins sticking or sliding as it moves.
    for ct in contacts.iter_mut() {
        ct.mode = if ct.normal > 0.0 {
            pushing_mode(ct.normal, ct.tangent, mu)
        } else if ct.velocity(u).y < -at_least(ct.y, 0.0) * inv_dt {
            landing_mode(ct.velocity(u).x, slack)
        } else {
            APART
        };
    }
    let mut out = u;
    for pass in 0..MAX_PASSES {
        let mut g = [[eps, 0.0, 0.0], [0.0, eps, 0.0], [0.0, 0.0, eps]];
        let mut z = [0.0; 3];
        for ct in contacts.iter() {
            if ct.mode == APART {
                continue;
            }
            let (rx, ry) = (ct.r.x, ct.r.y);
            // Normal row a = (0, 1, rₓ); its impulse direction d = a − σμ(1, 0, −r_y).
            let rn = -at_least(ct.y, 0.0) * inv_dt - ct.s.y - (u[1] + u[2] * rx);
            let sm = match ct.mode {
                SLIDE_POS => mu,
                SLIDE_NEG => -mu,
                _ => 0.0,
            };
            let v = [-sm * im, im, (rx + sm * ry) * ii]; // M⁻¹ d
            for (row, vp) in g.iter_mut().zip(v) {
                row[1] += vp;
                row[2] += vp * rx;
            }
            for (zp, vp) in z.iter_mut().zip(v) {
                *zp += vp * rn;
            }
            if ct.mode == STICK {
                // Tangent row a = d = (1, 0, −r_y).
                let rt = -ct.s.x - (u[0] - u[2] * ry);
                let v = [im, 0.0, -ry * ii];
                for (row, vp) in g.iter_mut().zip(v) {
                    row[0] += vp;
                    row[2] -= vp * ry;
                }
                for (zp, vp) in z.iter_mut().zip(v) {
                    *zp += vp * rt;
                }
            }
        }
        let du = solve3(g, z);
        out = [u[0] + du[0], u[1] + du[1], u[2] + du[2]];
        // Each contact's impulses under the guess, and the change of mode it asks for with
        // how strongly (in N·s).
        let mut proposals = [(APART, 0.0f64); 32];
        let mut wanted = 0;
        for (k, ct) in contacts.iter_mut().enumerate() {
            let (rx, ry) = (ct.r.x, ct.r.y);
            let floor = -at_least(ct.y, 0.0) * inv_dt;
            let vn = out[1] + out[2] * rx + ct.s.y;
            let vt = out[0] - out[2] * ry + ct.s.x;
            let proposal = &mut proposals[k & 31];
            *proposal = (ct.mode, 0.0);
            if ct.mode == APART {
                ct.normal = 0.0;
                ct.tangent = 0.0;
                if vn < floor - slack {
                    *proposal = (landing_mode(vt, slack), (floor - vn) / im);
                }
            } else {
                let rn = floor - ct.s.y - (u[1] + u[2] * rx);
                ct.normal = (rn - (du[1] + du[2] * rx)) * inv_eps;
                if ct.normal < 0.0 {
                    *proposal = (APART, -ct.normal);
                    ct.normal = 0.0;
                    ct.tangent = 0.0;
                } else if ct.mode == STICK {
                    let rt = -ct.s.x - (u[0] - u[2] * ry);
                    ct.tangent = (rt - (du[0] - du[2] * ry)) * inv_eps;
                    if ct.tangent.abs() > mu * ct.normal {
                        // Friction would leave the cone: the node slides against it.
                        *proposal =
                            (if ct.tangent > 0.0 { SLIDE_NEG } else { SLIDE_POS }, ct.tangent.abs() - mu * ct.normal);
                    }
                } else {
                    let sigma = if ct.mode == SLIDE_POS { 1.0 } else { -1.0 };
                    ct.tangent = -sigma * mu * ct.normal;
                    if sigma * vt < -slack {
                        // The slide would reverse: friction holds the node instead.
                        *proposal = (STICK, -sigma * vt / im);
                    }
                }
            }
            if proposal.0 != ct.mode {
                wanted += 1;
            }
        }
        if wanted == 0 {
            return (out, true);
        }
        // First every contact changes at once; if that has not settled after a few passes
        // (modes can chase each other), only the most violated one changes per pass.
        let one_at_a_time = pass >= ALL_AT_ONCE_PASSES;
        let mut strongest = 0;
        for k in 0..contacts.len() {
            if proposals[k & 31].0 != contacts[k].mode && proposals[k & 31].1 > proposals[strongest & 31].1 {
                strongest = k;
            }
        }
        for (k, ct) in contacts.iter_mut().enumerate() {
            let (mode, _) = proposals[k & 31];
            if mode != ct.mode && (!one_at_a_time || k == strongest) {
                ct.mode = mode;
            }
        }
    }
    (out, false)
}

/// Apply the impulses (λₙ, λₜ) at offset r to the velocities u.
#[inline(always)]
fn apply(u: &mut [f64; 3], body: &Body, r: Vec2, dn: f64, dt_: f64) {
    u[0] += dt_ * body.inv_mass;
    u[1] += dn * body.inv_mass;
    u[2] += (dn * r.x - dt_ * r.y) * body.inv_inertia;
}

/// Solve the contact impulses and return the new body velocities. `u` is the velocity
/// after gravity (the free motion); `contacts` carry warm-start impulses, which are
/// replaced by the solution. Returns the velocities and the number of sweeps used.
#[inline(always)]
pub fn solve(contacts: &mut [Contact], body: &Body, mut u: [f64; 3]) -> ([f64; 3], u32) {
    for ct in contacts.iter_mut() {
        let (rx, ry) = (ct.r.x, ct.r.y);
        ct.mass_n = 1.0 / (body.inv_mass + rx * rx * body.inv_inertia);
        ct.mass_t = 1.0 / (body.inv_mass + ry * ry * body.inv_inertia);
        // A warm start never exceeds the cone.
        ct.tangent = clamp(ct.tangent, -body.mu * ct.normal, body.mu * ct.normal);
        apply(&mut u, body, ct.r, ct.normal, ct.tangent);
    }
    let inv_dt = 1.0 / body.dt;
    let mut sweep = 0;
    while sweep < body.sweeps {
        sweep += 1;
        let mut largest: f64 = 0.0;
        for ct in contacts.iter_mut() {
            // Normal row: v_y ≥ −max(y, 0)/dt.
            let floor = -at_least(ct.y, 0.0) * inv_dt;
            let vn = ct.velocity(u).y;
            let next = at_least(ct.normal - (vn - floor) * ct.mass_n, 0.0);
            let dn = next - ct.normal;
            ct.normal = next;
            // Tangent row: stop the slip within the cone μ λₙ.
            let vt = ct.velocity(u).x;
            let bound = body.mu * next;
            let next_t = clamp(ct.tangent - vt * ct.mass_t, -bound, bound);
            let dt_ = next_t - ct.tangent;
            ct.tangent = next_t;
            apply(&mut u, body, ct.r, dn, dt_);
            largest = at_least(dt_.abs(), at_least(dn.abs(), largest));
        }
        if largest <= body.tolerance {
            break;
        }
    }
    (u, sweep)
}

/// The displacement (per unit time, m/s and rad/s) that lifts penetrating nodes back to
/// the ground without pushing others into it: normal impulses only, rows
/// J·w ≥ −y/dt for nodes with y < 0 and J·w ≥ 0 for the rest. It moves the positions of
/// one step and is then discarded, so it adds no velocity (split impulse).
#[inline(always)]
pub fn separate(contacts: &[Contact], body: &Body) -> [f64; 3] {
    let mut w = [0.0; 3];
    let inv_dt = 1.0 / body.dt;
    let mut pushes = [0.0f64; 32];
    let mut masses = [0.0f64; 32];
    for (k, ct) in contacts.iter().enumerate() {
        masses[k & 31] = 1.0 / (body.inv_mass + ct.r.x * ct.r.x * body.inv_inertia);
    }
    let mut sweep = 0;
    while sweep < body.sweeps {
        sweep += 1;
        let mut largest: f64 = 0.0;
        for (k, ct) in contacts.iter().enumerate() {
            let floor = at_least(-ct.y, 0.0) * inv_dt;
            let vn = w[1] + w[2] * ct.r.x;
            let p = &mut pushes[k & 31];
            let next = at_least(*p - (vn - floor) * masses[k & 31], 0.0);
            let dn = next - *p;
            *p = next;
            apply(&mut w, body, ct.r, dn, 0.0);
            largest = at_least(dn.abs(), largest);
        }
        if largest <= body.tolerance {
            break;
        }
    }
    w
}

/// [`separate`] for two evaluations at once, bit for bit, in the lanes of `active`, on the
/// contacts of the last [`solve_modes_lanes`] (the same slots and counts); zero elsewhere.
/// A lane stops at its own last sweep.
#[inline(always)]
pub fn separate_lanes(contacts: &mut [LaneContact], active: M64x2, body: &Body<F64x2>) -> [F64x2; 3] {
    let zero = F64x2::ZERO;
    let mut w = [zero; 3];
    let inv_dt = 1.0 / body.dt;
    let (im, ii) = (body.inv_mass, body.inv_inertia);
    for ct in contacts.iter_mut() {
        ct.mass = F64x2::splat(1.0) / (F64x2::splat(im) + ct.r.x * ct.r.x * ii);
        ct.lift = at_least(-ct.y, zero) * inv_dt;
        ct.push = zero;
    }
    // What `apply` adds without a tangent impulse: 0·M⁻¹ to vₓ, and −0·r_y in the turn.
    let still = F64x2::splat(0.0 * im);
    let mut running = active;
    let mut sweep = 0;
    while sweep < body.sweeps {
        sweep += 1;
        let mut largest = zero;
        for ct in contacts.iter_mut() {
            let row = ct.present & running;
            let vn = w[1] + w[2] * ct.r.x;
            let next = at_least(ct.push - (vn - ct.lift) * ct.mass, zero);
            let dn = next - ct.push;
            ct.push = F64x2::select(row, next, ct.push);
            let moved = [w[0] + still, w[1] + dn * im, w[2] + (dn * ct.r.x - ct.r.y * 0.0) * ii];
            w = <[F64x2; 3]>::select(row, moved, w);
            largest = F64x2::select(row, at_least(dn.abs(), largest), largest);
        }
        running = running & !largest.le(F64x2::splat(body.tolerance));
        if !running.any() {
            break;
        }
    }
    w
}

impl<R> Body<R> {
    /// The same body with the inverse inertia `inv_inertia` (of one lane or two).
    #[inline(always)]
    pub fn with_inertia<S>(&self, inv_inertia: S) -> Body<S> {
        Body {
            inv_mass: self.inv_mass,
            inv_inertia,
            mu: self.mu,
            dt: self.dt,
            tolerance: self.tolerance,
            sweeps: self.sweeps,
            compliance: self.compliance,
        }
    }
}

impl Body<F64x2> {
    /// Lane `l`'s body.
    #[inline(always)]
    pub fn lane(&self, l: usize) -> Body {
        self.with_inertia(self.inv_inertia.lane(l))
    }
}

/// One contact slot of two evaluations side by side (docs/physics.md §9): lane l holds the
/// l-th evaluation's contact of that index, so each lane lists its own contacts in its own
/// order. [`solve_modes_lanes`] solves both lanes at once.
#[derive(Clone, Copy, Debug)]
pub struct LaneContact {
    /// Node index per lane.
    pub node: [u8; 2],
    /// Position relative to the centre of mass, m.
    pub r: Vec2<F64x2>,
    /// Shape velocity of the node relative to the centre of mass, m/s.
    pub s: Vec2<F64x2>,
    /// Height of the node at the start of the step, m.
    pub y: F64x2,
    /// The lowest normal velocity allowed, −max(y, 0)/dt, m/s.
    pub floor: F64x2,
    /// Normal impulse over the step, N·s.
    pub normal: F64x2,
    /// Friction impulse over the step, N·s.
    pub tangent: F64x2,
    // Active-set mode per lane, as the number of its scalar code; whether the lane has a
    // contact in this slot; the mode the last pass proposed, and how strongly.
    mode: F64x2,
    present: M64x2,
    proposal: F64x2,
    strength: F64x2,
    // The right-hand sides of the normal and tangent rows at the free velocities.
    rn: F64x2,
    rt: F64x2,
    // The separation's row: its lift per unit time, effective mass and impulse.
    lift: F64x2,
    mass: F64x2,
    push: F64x2,
}

impl LaneContact {
    /// A slot with nothing in either lane.
    pub const EMPTY: LaneContact = LaneContact {
        node: [0; 2],
        r: Vec2::ZERO,
        s: Vec2::ZERO,
        y: F64x2::ZERO,
        floor: F64x2::ZERO,
        normal: F64x2::ZERO,
        tangent: F64x2::ZERO,
        mode: F64x2::ZERO,
        present: M64x2::NONE,
        proposal: F64x2::ZERO,
        strength: F64x2::ZERO,
        rn: F64x2::ZERO,
        rt: F64x2::ZERO,
        lift: F64x2::ZERO,
        mass: F64x2::ZERO,
        push: F64x2::ZERO,
    };

    /// Both lanes: node `node` at heights `y` with offsets `r` and shape velocities `s`,
    /// warm-started with `impulses` (normal, tangent); `inv_dt` = 1/dt.
    #[inline(always)]
    pub fn set(
        &mut self,
        node: usize,
        r: Vec2<F64x2>,
        s: Vec2<F64x2>,
        y: F64x2,
        impulses: (F64x2, F64x2),
        inv_dt: f64,
    ) {
        self.node = [node as u8; 2];
        (self.r, self.s, self.y) = (r, s, y);
        self.floor = -at_least(y, F64x2::ZERO) * inv_dt;
        (self.normal, self.tangent) = impulses;
    }

    /// Set lane `l` to the scalar contact `ct`; `inv_dt` = 1/dt.
    #[inline(always)]
    pub fn set_lane(&mut self, l: usize, ct: &Contact, inv_dt: f64) {
        self.node[l & 1] = ct.node as u8;
        self.r.set_lane(l, ct.r);
        self.s.set_lane(l, ct.s);
        self.y.set_lane(l, ct.y);
        self.floor.set_lane(l, -at_least(ct.y, 0.0) * inv_dt);
        self.normal.set_lane(l, ct.normal);
        self.tangent.set_lane(l, ct.tangent);
    }

    /// Lane `l` as a scalar contact (impulses included), for the scalar stages.
    #[inline(always)]
    pub fn lane(&self, l: usize) -> Contact {
        Contact::new(
            self.node[l & 1] as usize,
            self.r.lane(l),
            self.s.lane(l),
            self.y.lane(l),
            self.normal.lane(l),
            self.tangent.lane(l),
        )
    }
}

const fn mode_code(mode: u8) -> f64 {
    mode as f64
}

#[inline(always)]
fn code(mode: u8) -> F64x2 {
    F64x2::splat(mode_code(mode))
}

/// [`landing_mode`] per lane.
#[inline(always)]
fn landing_modes(vt: F64x2, slack: f64) -> F64x2 {
    F64x2::select(
        vt.gt(F64x2::splat(slack)),
        code(SLIDE_POS),
        F64x2::select(vt.lt(F64x2::splat(-slack)), code(SLIDE_NEG), code(STICK)),
    )
}

/// Rows `a` and `b` swapped in the lanes of `m` (a plain swap when that is every lane).
#[inline(always)]
fn swap_rows(m: M64x2, a: &mut ([F64x2; 3], F64x2), b: &mut ([F64x2; 3], F64x2)) {
    if m.all() {
        core::mem::swap(a, b);
    } else if m.any() {
        let (x, y) = (*a, *b);
        *a = <([F64x2; 3], F64x2)>::select(m, y, x);
        *b = <([F64x2; 3], F64x2)>::select(m, x, y);
    }
}

/// [`solve3`] per lane: the pivots are chosen per lane, the rows swapped per lane.
#[inline(always)]
fn solve3_lanes(a: [[F64x2; 3]; 3], b: [F64x2; 3]) -> [F64x2; 3] {
    let (mut e0, mut e1, mut e2) = ((a[0], b[0]), (a[1], b[1]), (a[2], b[2]));
    // Column 0: the first row with the strictly largest magnitude is the pivot.
    let one = e1.0[0].abs().gt(e0.0[0].abs());
    let two = e2.0[0].abs().gt(F64x2::select(one, e1.0[0].abs(), e0.0[0].abs()));
    swap_rows(one & !two, &mut e0, &mut e1);
    swap_rows(two, &mut e0, &mut e2);
    let ((r0, b0), (mut r1, mut b1), (mut r2, mut b2)) = (e0, e1, e2);
    let inv = F64x2::splat(1.0) / r0[0];
    let f = r1[0] * inv;
    (r1[1], r1[2], b1) = (r1[1] - f * r0[1], r1[2] - f * r0[2], b1 - f * b0);
    let f = r2[0] * inv;
    (r2[1], r2[2], b2) = (r2[1] - f * r0[1], r2[2] - f * r0[2], b2 - f * b0);
    // Column 1.
    let (mut e1, mut e2) = ((r1, b1), (r2, b2));
    swap_rows(e2.0[1].abs().gt(e1.0[1].abs()), &mut e1, &mut e2);
    let ((r1, b1), (r2, b2)) = (e1, e2);
    let f = r2[1] * (F64x2::splat(1.0) / r1[1]);
    let (r22, b2) = (r2[2] - f * r1[2], b2 - f * b1);
    let x2 = b2 / r22;
    let x1 = (b1 - r1[2] * x2) / r1[1];
    let x0 = (b0 - r0[1] * x1 - r0[2] * x2) / r0[0];
    [x0, x1, x2]
}

/// A normal row's terms (impulse direction `v` = M⁻¹d, right-hand side `rn`) added to the
/// active-set system in the lanes of `m`.
#[inline(always)]
fn add_normal_row<M: Copy>(g: &mut [[F64x2; 3]; 3], z: &mut [F64x2; 3], m: M, v: [F64x2; 3], rx: F64x2, rn: F64x2)
where
    F64x2: Select<M>,
{
    for (row, vp) in g.iter_mut().zip(v) {
        row[1] = F64x2::select(m, row[1] + vp, row[1]);
        row[2] = F64x2::select(m, row[2] + vp * rx, row[2]);
    }
    for (zp, vp) in z.iter_mut().zip(v) {
        *zp = F64x2::select(m, *zp + vp * rn, *zp);
    }
}

/// A tangent row's terms added to the active-set system in the lanes of `m`.
#[inline(always)]
fn add_tangent_row<M: Copy>(g: &mut [[F64x2; 3]; 3], z: &mut [F64x2; 3], m: M, v: [F64x2; 3], ry: F64x2, rt: F64x2)
where
    F64x2: Select<M>,
{
    for (row, vp) in g.iter_mut().zip(v) {
        row[0] = F64x2::select(m, row[0] + vp, row[0]);
        row[2] = F64x2::select(m, row[2] - vp * ry, row[2]);
    }
    for (zp, vp) in z.iter_mut().zip(v) {
        *zp = F64x2::select(m, *zp + vp * rt, *zp);
    }
}

/// [`solve_modes`] for two evaluations at once, bit for bit (docs/physics.md §9): lane l
/// solves its first `count[l]` contacts, only in the lanes of `active`; the others keep
/// their impulses. Every branch of the scalar solve is a lane select between sides computed
/// by its own operations, and a lane that settles stops changing. Returns the velocities
/// (for the active lanes) and the lanes whose modes settled.
#[inline(always)]
pub fn solve_modes_lanes(
    contacts: &mut [LaneContact],
    count: [usize; 2],
    active: M64x2,
    body: &Body<F64x2>,
    u: [F64x2; 3],
) -> ([F64x2; 3], M64x2) {
    let zero = F64x2::ZERO;
    let eps = body.compliance;
    let inv_eps = 1.0 / eps;
    let (im, ii, mu) = (body.inv_mass, body.inv_inertia, body.mu);
    let slack = body.tolerance * im;
    // The first guess, as the scalar solve makes it.
    for (k, ct) in contacts.iter_mut().enumerate() {
        ct.present = M64x2::new(k < count[0], k < count[1]);
        let (normal, tangent, r, s, floor) = (ct.normal, ct.tangent, ct.r, ct.s, ct.floor);
        // The scalar solve computes these in every pass, from the same operands.
        ct.rn = floor - s.y - (u[1] + u[2] * r.x);
        ct.rt = -s.x - (u[0] - u[2] * r.y);
        ct.mode = normal.gt(zero).branch(
            || {
                let edge = normal * mu * (1.0 - 1e-9);
                F64x2::select(
                    tangent.ge(edge),
                    code(SLIDE_NEG),
                    F64x2::select(tangent.le(-edge), code(SLIDE_POS), code(STICK)),
                )
            },
            || {
                let v = point_velocity(u, r, s);
                F64x2::select(v.y.lt(floor), landing_modes(v.x, slack), code(APART))
            },
        );
    }
    let mut out = u;
    let mut running = active;
    let mut settled = M64x2::NONE;
    for pass in 0..MAX_PASSES {
        let mut g = [[F64x2::splat(eps), zero, zero], [zero, F64x2::splat(eps), zero], [zero, zero, F64x2::splat(eps)]];
        let mut z = [zero; 3];
        for ct in contacts.iter() {
            let row = ct.present & ct.mode.ne(code(APART));
            if !row.any() {
                continue;
            }
            let (rx, ry) = (ct.r.x, ct.r.y);
            // Normal row a = (0, 1, rₓ); its impulse direction d = a − σμ(1, 0, −r_y).
            let rn = ct.rn;
            let (pos, neg) = (ct.mode.eq(code(SLIDE_POS)), ct.mode.eq(code(SLIDE_NEG)));
            let sm = if (pos | neg).any() {
                F64x2::select(pos, F64x2::splat(mu), F64x2::select(neg, F64x2::splat(-mu), zero))
            } else {
                zero
            };
            let v = [-sm * im, F64x2::splat(im), (rx + sm * ry) * ii]; // M⁻¹ d
            if row.all() {
                add_normal_row(&mut g, &mut z, Every, v, rx, rn);
            } else {
                add_normal_row(&mut g, &mut z, row, v, rx, rn);
            }
            let stick = row & ct.mode.eq(code(STICK));
            if stick.any() {
                // Tangent row a = d = (1, 0, −r_y).
                let rt = ct.rt;
                let v = [F64x2::splat(im), zero, -ry * ii];
                if stick.all() {
                    add_tangent_row(&mut g, &mut z, Every, v, ry, rt);
                } else {
                    add_tangent_row(&mut g, &mut z, stick, v, ry, rt);
                }
            }
        }
        let du = solve3_lanes(g, z);
        let next = [u[0] + du[0], u[1] + du[1], u[2] + du[2]];
        out = <[F64x2; 3]>::select(running, next, out);
        // Each contact's impulses under the guess, and the change of mode it asks for with
        // how strongly (in N·s); every side of the scalar code, selected per lane.
        let mut wanted = M64x2::NONE;
        for ct in contacts.iter_mut() {
            let (rx, ry, s, mode, floor, rn, rt) = (ct.r.x, ct.r.y, ct.s, ct.mode, ct.floor, ct.rn, ct.rt);
            let vn = next[1] + next[2] * rx + s.y;
            let vt = next[0] - next[2] * ry + s.x;
            // ((proposed mode, strength), (normal, tangent)) from the side of the scalar code
            // that each lane takes.
            let (proposal, impulses) = mode.eq(code(APART)).branch(
                || {
                    // Apart: lands if the node would go below its floor.
                    let lands = vn.lt(floor - slack);
                    let landing = F64x2::select(lands, landing_modes(vt, slack), mode);
                    ((landing, F64x2::select(lands, (floor - vn) / im, zero)), (zero, zero))
                },
                || {
                    let normal = (rn - (du[1] + du[2] * rx)) * inv_eps;
                    let (kept, tangent) = mode.eq(code(STICK)).branch(
                        || {
                            // Sticking: friction would leave the cone, the node slides against it.
                            let held = (rt - (du[0] - du[2] * ry)) * inv_eps;
                            let cone = normal * mu;
                            let leaves = held.abs().gt(cone);
                            let slide = F64x2::select(held.gt(zero), code(SLIDE_NEG), code(SLIDE_POS));
                            ((F64x2::select(leaves, slide, mode), F64x2::select(leaves, held.abs() - cone, zero)), held)
                        },
                        || {
                            // Sliding: the slide would reverse, friction holds the node instead.
                            let sigma = F64x2::select(mode.eq(code(SLIDE_POS)), F64x2::splat(1.0), F64x2::splat(-1.0));
                            let reverses = (sigma * vt).lt(F64x2::splat(-slack));
                            let kept = (
                                F64x2::select(reverses, code(STICK), mode),
                                F64x2::select(reverses, -sigma * vt / im, zero),
                            );
                            (kept, -sigma * mu * normal)
                        },
                    );
                    // A pulling normal impulse lets go.
                    normal.lt(zero).branch(|| ((code(APART), -normal), (zero, zero)), || (kept, (normal, tangent)))
                },
            );
            let write = ct.present & running;
            if write.all() {
                (ct.normal, ct.tangent) = impulses;
            } else {
                ct.normal = F64x2::select(write, impulses.0, ct.normal);
                ct.tangent = F64x2::select(write, impulses.1, ct.tangent);
            }
            (ct.proposal, ct.strength) = proposal;
            wanted = wanted | (ct.present & proposal.0.ne(mode));
        }
        settled = settled | (running & !wanted);
        running = running & wanted;
        if !running.any() {
            break;
        }
        // First every contact changes at once; if that has not settled after a few passes
        // (modes can chase each other), only the most violated one changes per pass.
        let one_at_a_time = pass >= ALL_AT_ONCE_PASSES;
        let mut strongest = zero;
        let mut largest = contacts[0].strength;
        for (k, ct) in contacts.iter().enumerate() {
            let stronger = ct.present & ct.proposal.ne(ct.mode) & ct.strength.gt(largest);
            largest = F64x2::select(stronger, ct.strength, largest);
            strongest = F64x2::select(stronger, F64x2::splat(k as f64), strongest);
        }
        for (k, ct) in contacts.iter_mut().enumerate() {
            let mut change = running & ct.present & ct.proposal.ne(ct.mode);
            if one_at_a_time {
                change = change & strongest.eq(F64x2::splat(k as f64));
            }
            ct.mode = F64x2::select(change, ct.proposal, ct.mode);
        }
    }
    (out, settled)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elimination_solves() {
        let a = [[0.1, 1.0, 0.5], [1.0, 3.0, 0.2], [0.7, 0.2, 2.0]];
        let x = [1.0, -2.0, 0.5];
        let b = [0, 1, 2].map(|r| a[r][0] * x[0] + a[r][1] * x[1] + a[r][2] * x[2]);
        let y = solve3(a, b);
        for i in 0..3 {
            assert!((y[i] - x[i]).abs() < 1e-12);
        }
    }
    /// The textbook loop form of the same elimination, which `solve3` writes out.
    #[allow(clippy::needless_range_loop, reason = "the index form is the textbook's, on purpose")]
    fn solve3_by_loops(mut a: [[f64; 3]; 3], mut b: [f64; 3]) -> [f64; 3] {
        for col in 0..3 {
            let mut piv = col;
            for row in col + 1..3 {
                if a[row][col].abs() > a[piv][col].abs() {
                    piv = row;
                }
            }
            a.swap(col, piv);
            b.swap(col, piv);
            let inv = 1.0 / a[col][col];
            for row in col + 1..3 {
                let f = a[row][col] * inv;
                for k in col..3 {
                    a[row][k] -= f * a[col][k];
                }
                b[row] -= f * b[col];
            }
        }
        let x2 = b[2] / a[2][2];
        let x1 = (b[1] - a[1][2] * x2) / a[1][1];
        let x0 = (b[0] - a[0][1] * x1 - a[0][2] * x2) / a[0][0];
        [x0, x1, x2]
    }

    #[test]
    fn written_out_elimination_is_bit_identical_to_the_loops() {
        // Random matrices, many of which need row swaps in one or both columns.
        let mut rng = crate::rng::Rng::new(7);
        let mut swaps = 0;
        for _ in 0..20_000 {
            let a: [[f64; 3]; 3] = core::array::from_fn(|_| core::array::from_fn(|_| rng.range(-2.0, 2.0)));
            let b: [f64; 3] = core::array::from_fn(|_| rng.range(-5.0, 5.0));
            if a[1][0].abs() > a[0][0].abs() || a[2][0].abs() > a[0][0].abs() {
                swaps += 1;
            }
            let (x, y) = (solve3(a, b), solve3_by_loops(a, b));
            assert_eq!(x.map(f64::to_bits), y.map(f64::to_bits), "{a:?} {b:?}");
        }
        assert!(swaps > 5_000);
    }

    fn body(mu: f64) -> Body {
        Body { inv_mass: 1.0, inv_inertia: 1.0, mu, dt: 0.005, tolerance: 1e-12, sweeps: 200, compliance: 1e-9 }
    }

    #[test]
    fn a_falling_point_lands_without_bounce() {
        // A point 1 mm above ground falling at 2 m/s lands within the step: it ends the
        // step exactly on the ground, moving down at y/dt, and is stopped in the next one.
        let b = body(1.0);
        let mut cts = [Contact::new(0, Vec2::ZERO, Vec2::ZERO, 0.001, 0.0, 0.0)];
        let (u, _) = solve(&mut cts, &b, [0.0, -2.0, 0.0]);
        assert!((u[1] + 0.001 / 0.005).abs() < 1e-12, "{u:?}");
        let mut cts = [Contact::new(0, Vec2::ZERO, Vec2::ZERO, 0.0, 0.0, 0.0)];
        let (u, _) = solve(&mut cts, &b, [0.0, -0.2, 0.0]);
        assert!(u[1].abs() < 1e-12 && cts[0].normal > 0.0, "{u:?}");
    }

    #[test]
    fn friction_stops_slip_inside_the_cone_and_slides_on_its_edge() {
        let b = body(0.5);
        // Pressed down by 1 m/s with 0.3 m/s of slip: the cone allows 0.5 m/s, slip stops.
        let mut cts = [Contact::new(0, Vec2::ZERO, Vec2::ZERO, 0.0, 0.0, 0.0)];
        let (u, _) = solve(&mut cts, &b, [0.3, -1.0, 0.0]);
        assert!(u[0].abs() < 1e-12 && u[1].abs() < 1e-12, "{u:?}");
        // 0.8 m/s of slip: friction takes 0.5 m/s, the point still slides at 0.3.
        let mut cts = [Contact::new(0, Vec2::ZERO, Vec2::ZERO, 0.0, 0.0, 0.0)];
        let (u, _) = solve(&mut cts, &b, [0.8, -1.0, 0.0]);
        assert!((u[0] - 0.3).abs() < 1e-12 && (cts[0].tangent + 0.5 * cts[0].normal).abs() < 1e-12, "{u:?}");
    }

    #[test]
    fn a_rising_node_gets_no_impulse() {
        let b = body(1.0);
        let mut cts = [Contact::new(0, Vec2::new(0.3, 0.0), Vec2::ZERO, 0.0, 4.0, 1.0)];
        let (u, _) = solve(&mut cts, &b, [0.0, 1.0, 0.0]);
        assert_eq!(cts[0].normal, 0.0);
        assert_eq!(cts[0].tangent, 0.0);
        assert_eq!(u, [0.0, 1.0, 0.0], "the warm start is taken back entirely");
    }

    #[test]
    fn separation_lifts_only_what_is_in_the_ground() {
        let b = body(1.0);
        // Two nodes, one 1 mm deep: the body turns and lifts it out, the other stays put.
        // Separation needs nothing from the velocity solve (which of the two solvers ran
        // is the step's business), so it is called on fresh contacts.
        let cts = [
            Contact::new(0, Vec2::new(-0.5, 0.0), Vec2::ZERO, -0.001, 0.0, 0.0),
            Contact::new(1, Vec2::new(0.5, 0.0), Vec2::ZERO, 0.0, 0.0, 0.0),
        ];
        let w = separate(&cts, &b);
        let lift = |r: Vec2| (w[1] + w[2] * r.x) * b.dt;
        assert!((lift(cts[0].r) - 0.001).abs() < 1e-9, "{w:?}");
        assert!(lift(cts[1].r) > -1e-12);
    }
}
