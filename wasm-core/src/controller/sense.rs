//! The sense vector S(t) of Table 1 of the study, normalised to [0, 1] (SPEC §3):
//! joint angles, contact forces at the nodes, centre-of-mass height and vertical speed.

use crate::math::{clamp, wrap_angle};
use crate::physics::World;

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

    /// Write S(t) into `out` (length 2n + 2).
    pub fn measure(&self, world: &World, out: &mut [f64]) {
        let mut k = 0;
        for &r in &self.joint_rods {
            out[k] = (wrap_angle(world.theta()[r]) + core::f64::consts::PI) * INV_TAU;
            k += 1;
        }
        for &f in world.normal() {
            out[k] = (f * self.inv_force).min(1.0);
            k += 1;
        }
        out[k] = clamp(world.com.y * self.inv_height, 0.0, 1.0);
        out[k + 1] = clamp((world.vel.y + SPEED_HALF_RANGE) / (2.0 * SPEED_HALF_RANGE), 0.0, 1.0);
    }
}
