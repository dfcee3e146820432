//! The sense vector S(t) of Table 1 of the study, normalised to [0, 1] (MODEL.md §3):
//! joint angles, contact forces at the nodes, centre-of-mass height and vertical speed.

use crate::math::{at_most, clamp, wrap_angle};
use crate::physics::WorldView;

/// Scale of the centre-of-mass height sense, in figure extents (y / (1.5 L_max)).
pub const HEIGHT_SCALE: f64 = 1.5;
/// Vertical speed mapped to 0 and 1: (ẏ + 4) / 8, m/s.
pub const SPEED_HALF_RANGE: f64 = 4.0;
/// Contact force mapped to 1, in multiples of the figure's weight.
pub const FORCE_SCALE: f64 = 2.0;

const INV_TAU: f64 = 1.0 / core::f64::consts::TAU;

/// Computes S(t) for one figure.
#[derive(Clone, Debug)]
pub struct Senses {
    joint_rods: Vec<usize>,
    inv_height: f64,
    inv_force: f64,
}

impl Senses {
    /// For a figure with the given joint rods, extent `l_max` (m) and weight `m g` (N).
    pub fn new(joint_rods: &[usize], l_max: f64, weight: f64) -> Senses {
        Senses {
            joint_rods: joint_rods.to_vec(),
            inv_height: 1.0 / (HEIGHT_SCALE * l_max),
            // Zero gravity has no weight: scale forces by the weight at 1 g instead.
            inv_force: 1.0 / (FORCE_SCALE * if weight > 0.0 { weight } else { 9.81 }),
        }
    }

    /// Write S(t) into `out` (length 2n + 2). Contact forces are the averages over the
    /// world's force window (the last control interval).
    #[inline(always)]
    pub fn measure(&self, world: &impl WorldView, out: &mut [f64]) {
        let (angles, rest) = out.split_at_mut(self.joint_rods.len());
        for (o, &r) in angles.iter_mut().zip(&self.joint_rods) {
            let a = world.theta(r);
            // Inside (−3, 3) the wrap is the identity, exactly; skip its floor.
            let a = if a.abs() < 3.0 { a } else { wrap_angle(a) };
            *o = (a + core::f64::consts::PI) * INV_TAU;
        }
        let (forces, rest) = rest.split_at_mut(world.node_count());
        for (i, o) in forces.iter_mut().enumerate() {
            *o = at_most(world.window_force(i) * self.inv_force, 1.0);
        }
        rest[0] = clamp(world.com().y * self.inv_height, 0.0, 1.0);
        rest[1] = clamp((world.vel().y + SPEED_HALF_RANGE) / (2.0 * SPEED_HALF_RANGE), 0.0, 1.0);
    }
}
