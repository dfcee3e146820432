//! The articulated body's equations of motion (docs/physics.md §11.1).
//!
//! Generalized velocities u = (vₓ, v_y, ω, θ̇₁ … θ̇ₖ): the centre of mass's velocity, the
//! reference rod's angular velocity and one rate per joint, in the order of
//! `BodyData::joints`. In these coordinates the kinetic energy is
//! ½·M·|v|² + ½·pᵀ·H(θ)·p with p = (ω, θ̇): the centre of mass separates exactly, gravity
//! acts on it alone, and H is the mass matrix of the turning and the joints about the
//! centre of mass. H is built from composite rods (the composite-rigid-body method): each
//! turning coordinate a turns the rods of its subtree Sₐ about its pivot pₐ, and with the
//! subtree's first moment sₐ = Σ m (c − pₐ) and second moment Jₐ = Σ (m |c − pₐ|² + I),
//!
//! - Hₐₐ = Jₐ − |sₐ|²/M,
//! - Hₐᵦ = Jₐ + sₐ·(pₐ − pᵦ) − sₐ·sᵦ/M when Sₐ ⊂ Sᵦ (a turns with b), and
//! - Hₐᵦ = −sₐ·sᵦ/M when the subtrees are apart.
//!
//! The velocity-product forces c(θ, u) (centrifugal and Coriolis) are Σ m Aᵀ a⁰ over the
//! rod centres, a⁰ their accelerations at zero generalized acceleration; a subtree sum of
//! moments gives every coordinate's share. A node's velocity is v + A·p, the rows of
//! [`Articulated::node_rows`].

// Index loops over small dense matrices read as the algebra does.
#![allow(clippy::needless_range_loop)]

use super::world::{BodyData, Shape, MASK};
use crate::figure::MAX_RODS;
use crate::math::Vec2;

/// Most generalized velocities: the centre of mass (2), the reference rod's turning (1)
/// and one per joint (at most 15).
pub const DOFS: usize = MAX_RODS + 2;

/// The equations of motion at one configuration and velocity.
#[derive(Clone, Debug)]
pub struct Articulated {
    /// Number of generalized velocities, 3 + joints.
    pub dofs: usize,
    /// Generalized mass matrix (kg, kg·m, kg·m²): diag(M, M) and H; only `dofs` rows used.
    pub mass: [[f64; DOFS]; DOFS],
    /// Velocity-product forces c (N·m on the turning coordinates; 0 on the centre of mass).
    pub bias: [f64; DOFS],
    /// Per coordinate ≥ 2: the point it turns about, relative to the reference rod's base node.
    pivot: [Vec2; DOFS],
    /// Per coordinate ≥ 2: bit i set if node i turns with it.
    reach: [u32; DOFS],
    /// Per coordinate ≥ 2: sₐ/M, how far the centre of mass is from the pivot's side, m.
    shift: [Vec2; DOFS],
}

impl Articulated {
    /// An empty system (every entry zero).
    pub const ZERO: Articulated = Articulated {
        dofs: 0,
        mass: [[0.0; DOFS]; DOFS],
        bias: [0.0; DOFS],
        pivot: [Vec2::ZERO; DOFS],
        reach: [0; DOFS],
        shift: [Vec2::ZERO; DOFS],
    };

    /// Build the mass matrix and the velocity-product forces for the shape `shape` (its
    /// positions and shape velocities) with the reference rod turning at `omega` (rad/s).
    pub fn build(&mut self, body: &BodyData, shape: &Shape, omega: f64) {
        let n = body.rods;
        let dofs = n + 2;
        self.dofs = dofs;
        // Per rod: its own mass sums, then (walking the tree backwards) its subtree's:
        // Σm, Σm·c, Σ(m|c|² + I), Σm·a⁰, Σm·c×a⁰, with c the rod centre.
        let mut mass = [0.0f64; 32];
        let mut first = [Vec2::ZERO; 32];
        let mut second = [0.0f64; 32];
        let mut force = [Vec2::ZERO; 32];
        let mut torque = [0.0f64; 32];
        let mut acc = [Vec2::ZERO; 32]; // node accelerations at zero generalized acceleration
        for k in 0..n {
            let r = body.order[k & MASK] as usize & MASK;
            let (b, t) = (body.base[r] as usize & MASK, body.tip[r] as usize & MASK);
            let turn = omega + shape.beta_dot[r];
            let half = (shape.q[t] - shape.q[b]).scale(0.5);
            let c = shape.q[b] + half;
            let a_centre = acc[b] - half.scale(turn * turn);
            acc[t] = acc[b] - (half + half).scale(turn * turn);
            let m = body.rod_mass[r];
            mass[r] = m;
            first[r] = c.scale(m);
            second[r] = m * c.length_squared() + body.rod_inertia[r];
            force[r] = a_centre.scale(m);
            torque[r] = m * c.cross(a_centre);
        }
        for k in (1..n).rev() {
            let r = body.order[k & MASK] as usize & MASK;
            let p = body.parent[r] as usize & MASK;
            mass[p] += mass[r];
            first[p] += first[r];
            second[p] += second[r];
            force[p] += force[r];
            torque[p] += torque[r];
        }
        let total = body.mass;
        let inv_total = 1.0 / total;
        let r0 = body.reference & MASK;
        let all_force = force[r0];
        // Coordinate 2 turns everything about the reference base node (the origin of q);
        // coordinate 3 + j turns joint j's rod and its subtree about the joint.
        let mut second_about = [0.0f64; DOFS];
        for a in 2..dofs {
            let (r, p) = if a == 2 {
                (r0, Vec2::ZERO)
            } else {
                let r = body.joints[(a - 3) & MASK] as usize & MASK;
                (r, shape.q[body.base[r] as usize & MASK])
            };
            let s = first[r] - p.scale(mass[r]);
            second_about[a] = second[r] - 2.0 * p.dot(first[r]) + mass[r] * p.length_squared();
            self.pivot[a] = p;
            self.shift[a] = s.scale(inv_total);
            self.reach[a] = body.subtree_nodes[r];
            self.bias[a] = (torque[r] - p.cross(force[r])) - s.cross(all_force) * inv_total;
        }
        self.bias[0] = 0.0;
        self.bias[1] = 0.0;
        for row in self.mass.iter_mut().take(dofs) {
            row[..dofs].fill(0.0);
        }
        self.mass[0][0] = total;
        self.mass[1][1] = total;
        for a in 2..dofs {
            let sa = self.shift[a].scale(total);
            self.mass[a][a] = second_about[a] - sa.length_squared() * inv_total;
            for b in 2..a {
                let sb = self.shift[b].scale(total);
                let rod_a = if a == 2 { r0 } else { body.joints[(a - 3) & MASK] as usize & MASK };
                let rod_b = if b == 2 { r0 } else { body.joints[(b - 3) & MASK] as usize & MASK };
                // Which subtree holds the other (b < a, so a is never the whole figure).
                let a_in_b = b == 2 || body.subtree_rods[rod_b] & (1 << rod_a) != 0;
                let b_in_a = body.subtree_rods[rod_a] & (1 << rod_b) != 0;
                let h = if a_in_b {
                    second_about[a] + sa.dot(self.pivot[a] - self.pivot[b]) - sa.dot(sb) * inv_total
                } else if b_in_a {
                    second_about[b] + sb.dot(self.pivot[b] - self.pivot[a]) - sa.dot(sb) * inv_total
                } else {
                    -sa.dot(sb) * inv_total
                };
                self.mass[a][b] = h;
                self.mass[b][a] = h;
            }
        }
    }

    /// The horizontal and vertical rows of node `i`'s velocity: vᵢ = (x·u, y·u) for the
    /// generalized velocities u. `q` is the node's position relative to the reference
    /// rod's base node, m.
    #[inline]
    pub fn node_rows(&self, i: usize, q: Vec2, x: &mut [f64; DOFS], y: &mut [f64; DOFS]) {
        x[0] = 1.0;
        x[1] = 0.0;
        y[0] = 0.0;
        y[1] = 1.0;
        for a in 2..self.dofs {
            let d = if self.reach[a] & (1 << i) != 0 { q - self.pivot[a] } else { Vec2::ZERO };
            let d = d - self.shift[a];
            // The node moves as perp(d) per unit rate of coordinate a.
            x[a] = -d.y;
            y[a] = d.x;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figure::presets;
    use crate::physics::{PhysicsSettings, World};

    /// A world of `figure` with joint angles and rates set from `seed`-like offsets.
    fn posed(figure: &crate::figure::Figure, offset: f64) -> World {
        let topo = figure.validate().expect("a preset is valid");
        let mut w = World::new(figure, &topo, &PhysicsSettings::default());
        for j in 0..w.body.rods - 1 {
            let r = w.body.joints[j] as usize;
            let (lo, hi) = w.body.limits[r];
            let t = lo + (hi - lo) * (0.3 + 0.4 * libm::sin(offset + j as f64).abs());
            w.state.theta[r] = t;
            w.state.rel_dir[r] = Vec2::from_angle(t);
            w.state.rates[r] = 3.0 * libm::cos(2.0 * offset + 1.7 * j as f64);
        }
        w.state.ang_mom = 0.4;
        w.state.shape(&w.body, &mut w.scratch.shape);
        w
    }

    fn system(w: &World) -> (Articulated, [f64; DOFS]) {
        let shape = &w.scratch.shape;
        let omega = (w.state.ang_mom - shape.shape_mom) / shape.inertia;
        let mut art = Articulated::ZERO;
        art.build(&w.body, shape, omega);
        let mut p = [0.0; DOFS];
        p[2] = omega;
        for j in 0..w.body.rods - 1 {
            p[3 + j] = w.state.rates[w.body.joints[j] as usize];
        }
        (art, p)
    }

    fn quadratic(art: &Articulated, p: &[f64; DOFS]) -> f64 {
        let mut s = 0.0;
        for a in 2..art.dofs {
            for b in 2..art.dofs {
                s += p[a] * art.mass[a][b] * p[b];
            }
        }
        0.5 * s
    }

    #[test]
    fn the_mass_matrix_gives_the_kinetic_energy_and_the_inertia() {
        for figure in [presets::star_man(), presets::biped(), presets::lamp(), presets::worm()] {
            for k in 0..4 {
                let w = posed(&figure, k as f64 * 0.7);
                let (art, p) = system(&w);
                let shape = &w.scratch.shape;
                assert!((art.mass[2][2] - shape.inertia).abs() < 1e-12 * shape.inertia);
                // ½ pᵀ H p is the kinetic energy about the centre of mass.
                let (energy, _) = crate::physics::dynamic::mechanical_energy(&w.body, 0.0, &w.state, shape);
                let kinetic = energy - 0.5 * w.body.mass * w.state.vel.length_squared();
                assert!((quadratic(&art, &p) - kinetic).abs() < 1e-11 * kinetic.max(1.0), "{}", figure.name);
                // The ω row of H·p is the angular momentum.
                let l: f64 = (2..art.dofs).map(|b| art.mass[2][b] * p[b]).sum();
                assert!((l - w.state.ang_mom).abs() < 1e-12, "{}: {l}", figure.name);
                // Node rows give the nodes' velocities.
                for i in 0..=w.body.rods {
                    let (mut x, mut y) = ([0.0; DOFS], [0.0; DOFS]);
                    art.node_rows(i, shape.q[i], &mut x, &mut y);
                    let v: Vec2 = Vec2::new(
                        (0..art.dofs).map(|a| x[a] * p[a]).sum::<f64>(),
                        (0..art.dofs).map(|a| y[a] * p[a]).sum::<f64>(),
                    );
                    let r = shape.q[i] - shape.shape_com;
                    let expected = r.perp() * p[2] + shape.w[i] - shape.shape_com_vel;
                    assert!((v - expected).length() < 1e-12, "{} node {i}", figure.name);
                }
            }
        }
    }

    #[test]
    fn velocity_product_forces_match_the_lagrangian() {
        // c = Ḣ·p − ½ ∂(pᵀHp)/∂θ, by central differences in the joint angles.
        for figure in [presets::star_man(), presets::biped(), presets::worm()] {
            let w = posed(&figure, 0.9);
            let (art, p) = system(&w);
            let joints = w.body.rods - 1;
            let h = 1e-6;
            let mut dh = vec![[[0.0; DOFS]; DOFS]; joints]; // ∂H/∂θ_k
            let mut dq = vec![0.0; joints]; // ∂(½pᵀHp)/∂θ_k at fixed p
            for k in 0..joints {
                let r = w.body.joints[k] as usize;
                let mut sides = Vec::new();
                for sign in [1.0, -1.0] {
                    let mut v = w.clone();
                    v.state.theta[r] += sign * h;
                    v.state.rel_dir[r] = Vec2::from_angle(v.state.theta[r]);
                    v.state.shape(&v.body, &mut v.scratch.shape);
                    let mut a = Articulated::ZERO;
                    a.build(&v.body, &v.scratch.shape, p[2]);
                    sides.push(a);
                }
                for a in 2..art.dofs {
                    for b in 2..art.dofs {
                        dh[k][a][b] = (sides[0].mass[a][b] - sides[1].mass[a][b]) / (2.0 * h);
                    }
                }
                dq[k] = (quadratic(&sides[0], &p) - quadratic(&sides[1], &p)) / (2.0 * h);
            }
            for a in 2..art.dofs {
                let mut c = 0.0;
                for k in 0..joints {
                    for b in 2..art.dofs {
                        c += dh[k][a][b] * p[3 + k] * p[b];
                    }
                }
                if a >= 3 {
                    c -= dq[a - 3];
                }
                let scale = art.bias.iter().map(|x| x.abs()).fold(1.0, f64::max);
                assert!(
                    (c - art.bias[a]).abs() < 1e-6 * scale,
                    "{} coordinate {a}: {c} vs {}",
                    figure.name,
                    art.bias[a]
                );
            }
        }
    }
}
