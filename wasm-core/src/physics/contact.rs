//! Penalty ground contact (ground is the line y = 0) and its linearly implicit solve.
//!
//! The body has three free velocities u = (vₓ, v_y, ω), ω the reference rod's angular
//! velocity; a node at r from the centre of mass with shape velocity s moves at
//! v = (vₓ − ω r_y + sₓ, v_y + ω rₓ + s_y). Normal force F_n = −k y − c ẏ (only pushes),
//! friction F_t = −μ F_n clamp(ẋ / v_ε, −1, 1). Backward Euler on the spring
//! (y' = y + dt ẏ') and on the viscous part of friction gives a 3×3 symmetric positive
//! system in the new velocities; the active set (which nodes push, which slide) is
//! settled by a few fixed-point passes.

use crate::math::Vec2;

/// Ground parameters for one step.
#[derive(Clone, Copy, Debug)]
pub struct Ground {
    /// Stiffness k, N/m.
    pub k: f64,
    /// Damping c, N·s/m.
    pub c: f64,
    /// Friction coefficient μ.
    pub mu: f64,
    /// Friction regularisation speed v_ε, m/s.
    pub v_eps: f64,
}

/// One node below or about to reach the ground.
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
    /// Normal force found, N (≥ 0 for an active contact).
    pub normal: f64,
    /// Friction force found, N.
    pub tangent: f64,
    active: bool,
    // 0: viscous (sticking), ±1: sliding in that direction.
    slide: f64,
}

impl Contact {
    /// A node at height `y` (m) with offset `r` from the centre of mass and shape
    /// velocity `s`.
    /// `previous_normal` (N) is the node's normal force in the last step, a warm start.
    pub fn new(node: usize, r: Vec2, s: Vec2, y: f64, previous_normal: f64) -> Self {
        Contact { node, r, s, y, normal: previous_normal, ..Default::default() }
    }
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

/// Most fixed-point passes over the active set; one or two suffice almost always.
const MAX_PASSES: usize = 6;
/// Relative change of a sticking node's normal force that triggers another pass (its
/// viscous friction coefficient is proportional to the normal force, taken from the
/// last step or pass; a re-solve pays only when the force jumps, as at an impact).
const NORMAL_TOLERANCE: f64 = 0.05;

/// New body velocities u' = (vₓ, v_y, ω) after one step of `dt` with the contacts
/// treated implicitly. `mass` kg and `inertia` kg·m² of the whole figure, `u0` the
/// velocities before the step, `gravity` m/s². Fills each contact's forces.
///
/// Normal force (backward Euler on the spring): F_n = −k y − (c + k dt) ẏ'. Sliding
/// friction F_t = −σ μ F_n is linear in u' and enters the system exactly; sticking
/// (viscous) friction F_t = −μ F_n ẋ' / v_ε uses F_n from the previous pass, and passes
/// repeat until the modes and those normal forces settle.
#[inline(always)]
pub fn solve_implicit(
    contacts: &mut [Contact],
    ground: &Ground,
    mass: f64,
    inertia: f64,
    u0: [f64; 3],
    gravity: f64,
    dt: f64,
) -> [f64; 3] {
    let c_eff = ground.c + ground.k * dt;
    // Explicit estimates seed the normal forces and the friction modes.
    for ct in contacts.iter_mut() {
        let vy = u0[1] + u0[2] * ct.r.x + ct.s.y;
        let vx = u0[0] - u0[2] * ct.r.y + ct.s.x;
        // A node that pushed in the last step starts from that force (it rarely changes
        // by much), otherwise from the explicit estimate at the predicted height.
        if ct.normal <= 0.0 {
            ct.normal = (-ground.k * (ct.y + dt * vy) - ground.c * vy).max(0.0);
        }
        ct.active = true;
        ct.slide = if vx > ground.v_eps {
            1.0
        } else if vx < -ground.v_eps {
            -1.0
        } else {
            0.0
        };
    }
    let mut u = u0;
    for _ in 0..MAX_PASSES {
        let mut a = [[mass, 0.0, 0.0], [0.0, mass, 0.0], [0.0, 0.0, inertia]];
        let mut b = [mass * u0[0], mass * (u0[1] - gravity * dt), inertia * u0[2]];
        for ct in contacts.iter() {
            if !ct.active {
                continue;
            }
            // Rows: normal jn = (0, 1, rₓ), tangent jt = (1, 0, −r_y); the products
            // below are w·jn jnᵀ, w·jt jtᵀ and w·jt jnᵀ written out without the zeros.
            let (rx, ry) = (ct.r.x, ct.r.y);
            let f0 = -ground.k * ct.y - c_eff * ct.s.y; // F_n = f0 − c_eff jn·u'
            let wn = dt * c_eff;
            a[1][1] += wn;
            a[1][2] += wn * rx;
            a[2][1] += wn * rx;
            a[2][2] += wn * rx * rx;
            b[1] += dt * f0;
            b[2] += dt * f0 * rx;
            if ct.slide == 0.0 {
                // Viscous: F_t = −visc (jt·u' + sₓ).
                let wt = dt * ground.mu * ct.normal / ground.v_eps;
                a[0][0] += wt;
                a[0][2] -= wt * ry;
                a[2][0] -= wt * ry;
                a[2][2] += wt * ry * ry;
                let ft = -wt * ct.s.x;
                b[0] += ft;
                b[2] -= ft * ry;
            } else {
                // Sliding: F_t = −σ μ (f0 − c_eff jn·u').
                let sm = ct.slide * ground.mu;
                let ws = dt * sm * c_eff;
                a[0][1] -= ws;
                a[0][2] -= ws * rx;
                a[2][1] += ws * ry;
                a[2][2] += ws * ry * rx;
                let ft = -dt * sm * f0;
                b[0] += ft;
                b[2] -= ft * ry;
            }
        }
        u = solve3(a, b);
        // Forces at the new velocities; settle the modes.
        let mut changed = false;
        for ct in contacts.iter_mut() {
            if !ct.active {
                continue;
            }
            let vy = u[1] + u[2] * ct.r.x + ct.s.y;
            let vx = u[0] - u[2] * ct.r.y + ct.s.x;
            let normal = -ground.k * ct.y - c_eff * vy;
            if normal < 0.0 {
                // The ground would pull: this node is leaving.
                ct.active = false;
                ct.normal = 0.0;
                ct.tangent = 0.0;
                changed = true;
                continue;
            }
            if ct.slide == 0.0 {
                ct.tangent = -ground.mu * ct.normal / ground.v_eps * vx;
                if vx.abs() > ground.v_eps {
                    ct.slide = if vx > 0.0 { 1.0 } else { -1.0 };
                    changed = true;
                } else if (normal - ct.normal).abs() > NORMAL_TOLERANCE * normal.max(1e-9) {
                    changed = true;
                }
            } else {
                ct.tangent = -ct.slide * ground.mu * normal;
                if ct.slide * vx < ground.v_eps {
                    // Slowed below v_ε (or reversed): friction is viscous again.
                    ct.slide = 0.0;
                    changed = true;
                }
            }
            ct.normal = normal;
        }
        if !changed {
            break;
        }
    }
    u
}

/// Explicit penalty forces at the current velocities (semi-implicit Euler).
pub fn explicit_forces(contacts: &mut [Contact], ground: &Ground, u0: [f64; 3]) {
    for ct in contacts.iter_mut() {
        let vy = u0[1] + u0[2] * ct.r.x + ct.s.y;
        let vx = u0[0] - u0[2] * ct.r.y + ct.s.x;
        ct.normal = (-ground.k * ct.y - ground.c * vy).max(0.0);
        ct.tangent = -ground.mu * ct.normal * crate::math::clamp(vx / ground.v_eps, -1.0, 1.0);
    }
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

    #[test]
    fn resting_point_mass_feels_its_weight() {
        // A 1 kg point resting at the static depth y = −m g / k gets F_n = m g.
        let g = Ground { k: 2e4, c: 450.0, mu: 1.0, v_eps: 0.05 };
        let mut cts = [Contact::new(0, Vec2::ZERO, Vec2::ZERO, -9.81 / 2e4, 0.0)];
        let u = solve_implicit(&mut cts, &g, 1.0, 1.0, [0.0; 3], 9.81, 0.002);
        assert!(u[1].abs() < 1e-12, "{u:?}");
        assert!((cts[0].normal - 9.81).abs() < 1e-9);
    }
}
