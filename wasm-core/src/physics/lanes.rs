//! Two evaluations of one scenario advanced side by side in SIMD lanes (docs/physics.md §9).
//!
//! Both lanes hold the same figure, so the tree walk, the rod order and every loop count
//! are shared; only the state differs. The shape kinematics, the servo, the rotations and
//! the integration are the scalar world's own generic code on [`F64x2`]; the contact stage
//! keeps each lane's own contact list (its nodes, in its order) in shared slots and solves
//! the active-set stage of both lanes at once ([`contact::solve_modes_lanes`]). What only
//! some steps need (projected Gauss–Seidel, the split-impulse separation) runs per lane on
//! the scalar solver. Every lane gives the bits that [`World::step`] gives.

use super::contact::{self, Body, Contact, LaneContact};
use super::world::{Shape, State, World, MASK, SLOTS};
use super::{Invalid, PhysicsSettings, WorldView};
use crate::math::{F64x2, M64x2, Mask, Real, Select, Vec2};

/// A world of two lanes: the scalar world's body and settings, and a state per lane.
#[derive(Clone, Debug)]
pub struct LaneWorld {
    settings: PhysicsSettings,
    body: super::world::BodyData,
    /// Both lanes' states.
    pub state: State<F64x2>,
    shape: Shape<F64x2>,
    contacts: [LaneContact; SLOTS],
    scalar: [Contact; SLOTS], // one lane's contacts, for the scalar stages
    listed: [M64x2; SLOTS],   // per node: the lanes where it is a contact this step
    touching: [bool; 2],
}

impl State<F64x2> {
    /// Lane `l` as a scalar state.
    pub fn lane(&self, l: usize) -> State {
        State {
            time: self.time.lane(l),
            theta: self.theta.map(|v| v.lane(l)),
            rel_dir: self.rel_dir.map(|v| v.lane(l)),
            phi: self.phi.lane(l),
            ref_dir: self.ref_dir.lane(l),
            com: self.com.lane(l),
            vel: self.vel.lane(l),
            ang_mom: self.ang_mom.lane(l),
            rates: self.rates.map(|v| v.lane(l)),
            normal_impulse: self.normal_impulse.map(|v| v.lane(l)),
            tangent_impulse: self.tangent_impulse.map(|v| v.lane(l)),
            window_impulse: self.window_impulse.map(|v| v.lane(l)),
            window_time: self.window_time.lane(l),
        }
    }

    /// Set lane `l` to the scalar state `s`.
    pub fn set_lane(&mut self, l: usize, s: &State) {
        fn each<A: Copy, B: Copy>(to: &mut [A; SLOTS], from: &[B; SLOTS], set: impl Fn(&mut A, B)) {
            for (t, &f) in to.iter_mut().zip(from) {
                set(t, f);
            }
        }
        self.time.set_lane(l, s.time);
        each(&mut self.theta, &s.theta, |t, f| t.set_lane(l, f));
        each(&mut self.rel_dir, &s.rel_dir, |t, f| t.set_lane(l, f));
        self.phi.set_lane(l, s.phi);
        self.ref_dir.set_lane(l, s.ref_dir);
        self.com.set_lane(l, s.com);
        self.vel.set_lane(l, s.vel);
        self.ang_mom.set_lane(l, s.ang_mom);
        each(&mut self.rates, &s.rates, |t, f| t.set_lane(l, f));
        each(&mut self.normal_impulse, &s.normal_impulse, |t, f| t.set_lane(l, f));
        each(&mut self.tangent_impulse, &s.tangent_impulse, |t, f| t.set_lane(l, f));
        each(&mut self.window_impulse, &s.window_impulse, |t, f| t.set_lane(l, f));
        self.window_time.set_lane(l, s.window_time);
    }
}

impl LaneWorld {
    /// Two lanes holding `world`'s figure, both in `world`'s state.
    pub fn new(world: &World) -> LaneWorld {
        let splat = |v: f64| F64x2::splat(v);
        let s = &world.state;
        let mut state = State {
            time: splat(s.time),
            theta: [F64x2::ZERO; SLOTS],
            rel_dir: [Vec2::ZERO; SLOTS],
            phi: splat(s.phi),
            ref_dir: Vec2::ZERO,
            com: Vec2::ZERO,
            vel: Vec2::ZERO,
            ang_mom: splat(s.ang_mom),
            rates: [F64x2::ZERO; SLOTS],
            normal_impulse: [F64x2::ZERO; SLOTS],
            tangent_impulse: [F64x2::ZERO; SLOTS],
            window_impulse: [F64x2::ZERO; SLOTS],
            window_time: F64x2::ZERO,
        };
        state.set_lane(0, s);
        state.set_lane(1, s);
        LaneWorld {
            settings: world.settings.clone(),
            body: world.body.clone(),
            state,
            shape: Shape::ZERO,
            contacts: [LaneContact::EMPTY; SLOTS],
            scalar: [Contact::default(); SLOTS],
            listed: [M64x2::NONE; SLOTS],
            touching: [false; 2],
        }
    }

    /// Put lane `l` in the scalar state `state` (a new evaluation starts there).
    pub fn load(&mut self, l: usize, state: &State) {
        self.state.set_lane(l, state);
    }

    /// Lane `l` as a scalar world that continues from where the lane stands: `world` (a
    /// world of the same figure) with the lane's state.
    pub fn lane_world(&self, l: usize, world: &World) -> World {
        let mut w = world.clone();
        w.state = self.state.lane(l);
        w
    }

    /// What the evaluation loop reads of lane `l`.
    pub fn view(&self, l: usize) -> LaneView<'_> {
        LaneView { world: self, lane: l }
    }

    /// Start a new force window in lane `l` ([`World::open_force_window`]).
    pub fn open_force_window(&mut self, l: usize) {
        for v in &mut self.state.window_impulse[..=self.body.rods] {
            v.set_lane(l, 0.0);
        }
        self.state.window_time.set_lane(l, 0.0);
    }

    /// [`World::servo`] in both lanes: `targets` per rod, `approach` per lane.
    #[inline(always)]
    pub fn servo(&mut self, targets: &[F64x2; SLOTS], approach: F64x2) {
        self.state.servo(&self.body, &self.settings, |r| targets[r & MASK], approach);
    }

    /// [`World::step`] in both lanes: per lane, the reason if its state became invalid
    /// (that lane's state is then of no further use).
    #[inline(always)]
    pub fn step(&mut self) -> [Option<Invalid>; 2] {
        let dt = self.settings.dt;
        let g = self.settings.gravity;
        let inv_dt = 1.0 / dt;
        self.state.shape(&self.body, &mut self.shape);
        let (state, shape, body) = (&self.state, &self.shape, &self.body);
        let omega0 = (state.ang_mom - shape.shape_mom) / shape.inertia;
        let free = [state.vel.x, state.vel.y - g * dt, omega0];
        // Guards on the state entering the step, and the first contact candidates, as in
        // the scalar step; a lane's first fault ends it.
        let cap2 = F64x2::splat(body.speed_limit * body.speed_limit);
        let mut fault = [None; 2];
        let mut count = [0usize; 2];
        let mut in_ground = M64x2::NONE;
        for i in 0..=body.rods {
            let i = i & MASK;
            let r = shape.q[i] - shape.shape_com;
            let s = shape.w[i] - shape.shape_com_vel;
            let y = state.com.y + r.y;
            let v = Vec2::new(state.vel.x - omega0 * r.y + s.x, state.vel.y + omega0 * r.x + s.y);
            let fast = v.length_squared().gt(cap2);
            let candidate = y.le(F64x2::ZERO) | (y + (free[1] + omega0 * r.x + s.y) * dt).lt(F64x2::ZERO);
            let deep = candidate & y.lt(F64x2::splat(-body.depth_limit));
            if (fast | deep).any() {
                for (l, f) in fault.iter_mut().enumerate() {
                    if f.is_none() {
                        *f = if fast.lane(l) {
                            Some(Invalid::TooFast)
                        } else if deep.lane(l) {
                            Some(Invalid::TooDeep)
                        } else {
                            None
                        };
                    }
                }
            }
            in_ground = in_ground | (candidate & y.lt(F64x2::ZERO));
            self.listed[i] = candidate;
            if candidate.any() {
                let impulses = (state.normal_impulse[i], state.tangent_impulse[i]);
                if candidate.all() && count[0] == count[1] {
                    // The same slot in both lanes: one write of both.
                    self.contacts[count[0] & MASK].set(i, r, s, y, impulses, inv_dt);
                    count = count.map(|n| n + 1);
                } else {
                    for l in (0..2).filter(|&l| candidate.lane(l)) {
                        let ct =
                            Contact::new(i, r.lane(l), s.lane(l), y.lane(l), impulses.0.lane(l), impulses.1.lane(l));
                        self.contacts[count[l] & MASK].set_lane(l, &ct, inv_dt);
                        count[l] += 1;
                    }
                }
            }
        }
        if fault[0].is_some() && fault[1].is_some() {
            return fault;
        }
        let mut u = free;
        let mut shift = [F64x2::ZERO; 3];
        for i in 0..=self.body.rods {
            self.state.normal_impulse[i & MASK] = F64x2::ZERO;
            self.state.tangent_impulse[i & MASK] = F64x2::ZERO;
        }
        let contact = M64x2::new(count[0] > 0, count[1] > 0);
        self.touching = [false; 2];
        if contact.any() {
            let body = self.contact_body();
            let mut solving = contact;
            loop {
                let slots = count[0].max(count[1]);
                let (solved, settled) =
                    contact::solve_modes_lanes(&mut self.contacts[..slots], count, solving, &body, free);
                u = <[F64x2; 3]>::select(solving, solved, u);
                let unsettled = solving & !settled;
                if unsettled.any() {
                    // The modes kept changing: projected Gauss–Seidel finishes from there.
                    for l in (0..2).filter(|&l| unsettled.lane(l)) {
                        self.finish_lane(l, count[l], &body, free, &mut u);
                    }
                }
                // A node the contact impulses swing into the ground joins, and the solve
                // repeats from the impulses found (each node joins at most once).
                let before = count;
                let (state, shape) = (&self.state, &self.shape);
                for i in 0..=self.body.rods {
                    let i = i & MASK;
                    let unlisted = !self.listed[i];
                    if !(solving & unlisted).any() {
                        continue;
                    }
                    let r = shape.q[i] - shape.shape_com;
                    let s = shape.w[i] - shape.shape_com_vel;
                    let y = state.com.y + r.y;
                    let joins = solving & unlisted & (y + contact::point_velocity(u, r, s).y * dt).lt(F64x2::ZERO);
                    for l in (0..2).filter(|&l| joins.lane(l)) {
                        let ct = Contact::new(i, r.lane(l), s.lane(l), y.lane(l), 0.0, 0.0);
                        self.contacts[count[l] & MASK].set_lane(l, &ct, inv_dt);
                        count[l] += 1;
                    }
                    self.listed[i] = self.listed[i] | joins;
                }
                solving = solving & M64x2::new(count[0] != before[0], count[1] != before[1]);
                if !solving.any() {
                    break;
                }
            }
            let separating = contact & in_ground;
            if separating.any() {
                let slots = count[0].max(count[1]);
                shift = contact::separate_lanes(&mut self.contacts[..slots], separating, &body);
            }
            let both = count[0].min(count[1]);
            let mut touching = M64x2::NONE;
            for ct in &self.contacts[..both] {
                if ct.node[0] == ct.node[1] {
                    // The same node in both lanes: one write of both.
                    let i = ct.node[0] as usize & MASK;
                    self.state.normal_impulse[i] = ct.normal;
                    self.state.tangent_impulse[i] = ct.tangent;
                    self.state.window_impulse[i] += ct.normal;
                    touching = touching | ct.normal.gt(F64x2::ZERO);
                } else {
                    for l in 0..2 {
                        self.touching[l] |= scatter(&mut self.state, l, ct);
                    }
                }
            }
            for (l, &n) in count.iter().enumerate() {
                for ct in &self.contacts[both..n] {
                    self.touching[l] |= scatter(&mut self.state, l, ct);
                }
                self.touching[l] |= touching.lane(l);
            }
        }
        let finite = self.state.integrate(&self.body, dt, &self.shape, u, shift, contact);
        for (l, f) in fault.iter_mut().enumerate() {
            if f.is_none() && !finite.lane(l) {
                *f = Some(Invalid::NonFinite);
            }
        }
        fault
    }

    /// Lane `l`'s first `n` contacts as scalar contacts.
    fn lane_contacts(&mut self, l: usize, n: usize) -> &mut [Contact] {
        for (o, ct) in self.scalar.iter_mut().zip(&self.contacts[..n]) {
            *o = ct.lane(l);
        }
        &mut self.scalar[..n]
    }

    /// Projected Gauss–Seidel on lane `l`'s `n` contacts from their impulses ([`contact::solve`]),
    /// with that lane's velocities written into `u`.
    fn finish_lane(&mut self, l: usize, n: usize, body: &Body<F64x2>, free: [F64x2; 3], u: &mut [F64x2; 3]) {
        let (solved, _) = contact::solve(self.lane_contacts(l, n), &body.lane(l), free.map(|v| v.lane(l)));
        for (ct, c) in self.contacts[..n].iter_mut().zip(&self.scalar[..n]) {
            ct.normal.set_lane(l, c.normal);
            ct.tangent.set_lane(l, c.tangent);
        }
        for (v, s) in u.iter_mut().zip(solved) {
            v.set_lane(l, s);
        }
    }

    /// [`World::contact_body`] per lane.
    #[inline(always)]
    fn contact_body(&self) -> Body<F64x2> {
        self.body.contact.with_inertia(F64x2::splat(1.0) / self.shape.inertia)
    }
}

/// Lane `l` of the contact `ct`'s impulses into `state`; true if it pushed.
#[inline(always)]
fn scatter(state: &mut State<F64x2>, l: usize, ct: &LaneContact) -> bool {
    let i = ct.node[l & 1] as usize & MASK;
    let normal = ct.normal.lane(l);
    state.normal_impulse[i].set_lane(l, normal);
    state.tangent_impulse[i].set_lane(l, ct.tangent.lane(l));
    let window = state.window_impulse[i].lane(l);
    state.window_impulse[i].set_lane(l, window + normal);
    normal > 0.0
}

/// One lane of a [`LaneWorld`], read as a world.
#[derive(Clone, Copy, Debug)]
pub struct LaneView<'a> {
    world: &'a LaneWorld,
    lane: usize,
}

impl WorldView for LaneView<'_> {
    #[inline(always)]
    fn dt(&self) -> f64 {
        self.world.settings.dt
    }
    #[inline(always)]
    fn node_count(&self) -> usize {
        self.world.body.rods + 1
    }
    #[inline(always)]
    fn com(&self) -> Vec2 {
        self.world.state.com.lane(self.lane)
    }
    #[inline(always)]
    fn vel(&self) -> Vec2 {
        self.world.state.vel.lane(self.lane)
    }
    #[inline(always)]
    fn phi(&self) -> f64 {
        self.world.state.phi.lane(self.lane)
    }
    #[inline(always)]
    fn theta(&self, r: usize) -> f64 {
        self.world.state.theta[r & MASK].lane(self.lane)
    }
    #[inline(always)]
    fn node_y(&self, i: usize) -> f64 {
        let (w, l) = (self.world, self.lane);
        w.state.com.y.lane(l) + w.shape.q[i & MASK].y.lane(l) - w.shape.shape_com.y.lane(l)
    }
    #[inline(always)]
    fn touching(&self) -> bool {
        self.world.touching[self.lane & 1]
    }
    #[inline(always)]
    fn rate_sum(&self) -> f64 {
        let mut e = 0.0;
        for r in 0..self.world.body.rods {
            e += self.world.state.rates[r & MASK].lane(self.lane).abs();
        }
        e
    }
    #[inline(always)]
    fn normal_impulse(&self, i: usize) -> f64 {
        self.world.state.normal_impulse[i & MASK].lane(self.lane)
    }
    #[inline(always)]
    fn window_force(&self, i: usize) -> f64 {
        let time = self.world.state.window_time.lane(self.lane);
        if time > 0.0 {
            self.world.state.window_impulse[i & MASK].lane(self.lane) / time
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figure::presets;
    use crate::rng::Rng;

    /// Every bit of a state.
    fn bits(s: &State) -> Vec<u64> {
        let mut out = vec![s.time, s.phi, s.ang_mom, s.window_time];
        out.extend([s.ref_dir, s.com, s.vel].iter().flat_map(|v| [v.x, v.y]));
        for r in 0..SLOTS {
            out.extend([s.theta[r], s.rates[r], s.normal_impulse[r], s.tangent_impulse[r], s.window_impulse[r]]);
            out.extend([s.rel_dir[r].x, s.rel_dir[r].y]);
        }
        out.into_iter().map(f64::to_bits).collect()
    }

    /// Two scalar worlds and a lane world step on with the same random servo commands; a
    /// lane's state and fault equal its scalar world's after every step, until it faults.
    /// Some lanes start from states spoiled with NaN, ∞ or a violent motion.
    #[test]
    fn each_lane_steps_bit_for_bit_as_its_scalar_world() {
        let mut rng = Rng::new(99);
        let mut faults = [0usize; 5];
        for case in 0..400 {
            let figure = presets::all()[case % 5].1.clone();
            let topo = figure.validate().unwrap();
            let settings = PhysicsSettings {
                dt: [0.0025, 0.01, 0.02][case % 3],
                friction: rng.range(0.0, 2.0),
                ..Default::default()
            };
            let world0 = World::new(&figure, &topo, &settings);
            let n = world0.rod_count();
            let mut scalar = [world0.clone(), world0.clone()];
            let mut targets = [[0.0; SLOTS]; 2];
            let mut approach = [0.0; 2];
            let mut lanes = LaneWorld::new(&world0);
            let mut alive = [true; 2];
            for step in 0..400 {
                if step % 20 == 0 {
                    for l in 0..2 {
                        for t in &mut targets[l][..n] {
                            *t = rng.range(-3.5, 3.5);
                        }
                        approach[l] = rng.range(0.001, 1.0);
                    }
                }
                if step == 150 && case % 4 == 0 {
                    // Spoil one lane's motion, and restart the lane from the spoiled state.
                    let l = case / 4 % 2;
                    let spoiled = [f64::NAN, f64::INFINITY, 1e3, -40.0][case / 8 % 4];
                    scalar[l].set_motion(Vec2::new(spoiled, scalar[l].state.vel.y), spoiled);
                    lanes.load(l, &scalar[l].state);
                }
                let lane_targets: [F64x2; SLOTS] = core::array::from_fn(|r| F64x2::new(targets[0][r], targets[1][r]));
                lanes.servo(&lane_targets, F64x2::new(approach[0], approach[1]));
                let got = lanes.step();
                for l in 0..2 {
                    if !alive[l] {
                        continue;
                    }
                    scalar[l].servo(&targets[l][..n], approach[l]);
                    let want = scalar[l].step().err();
                    assert_eq!(got[l], want, "case {case}, step {step}, lane {l}");
                    if let Some(f) = want {
                        faults[f.code() as usize] += 1;
                        alive[l] = false;
                        continue;
                    }
                    assert_eq!(
                        bits(&lanes.state.lane(l)),
                        bits(&scalar[l].state),
                        "case {case}, step {step}, lane {l}"
                    );
                    let view = lanes.view(l);
                    assert_eq!(view.touching(), scalar[l].touching());
                    for i in 0..=n {
                        assert_eq!(view.node_y(i).to_bits(), scalar[l].node(i).y.to_bits());
                    }
                }
                if !(alive[0] || alive[1]) {
                    break;
                }
            }
        }
        let code = |r: Invalid| faults[r.code() as usize];
        assert!(code(Invalid::NonFinite) > 20 && code(Invalid::TooFast) > 20, "{faults:?}");
    }
}
