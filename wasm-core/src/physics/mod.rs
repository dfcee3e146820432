//! Physics: the kinematic-shape, dynamic-body model (docs/physics.md).
//!
//! Joint angles follow the controller (servoed, rate- and acceleration-bounded, clamped to
//! their limits); the figure as a whole obeys Newton–Euler under gravity and rigid ground
//! contact with Coulomb friction. In flight, linear momentum (minus gravity's impulse) and
//! angular momentum about the centre of mass are conserved exactly, whatever the joints do.

pub mod articulated;
pub mod contact;
pub mod dynamic;
pub mod lanes;
pub mod motor;
pub mod rotation;
pub mod settings;
pub mod world;

pub use lanes::{LaneView, LaneWorld};
pub use settings::{PhysicsModel, PhysicsSettings};
pub use world::World;

use crate::math::Vec2;

/// What the evaluation loop reads of one evaluation's world after a step (the senses, the
/// fitness recorder): a [`World`], or one lane of a [`LaneWorld`].
pub trait WorldView {
    /// Step, s.
    fn dt(&self) -> f64;
    /// Number of nodes.
    fn node_count(&self) -> usize;
    /// Centre of mass position, m.
    fn com(&self) -> Vec2;
    /// Centre of mass velocity, m/s.
    fn vel(&self) -> Vec2;
    /// Absolute angle of the reference rod, rad, unwrapped.
    fn phi(&self) -> f64;
    /// Joint angle of rod `r` relative to its parent, rad.
    fn theta(&self, r: usize) -> f64;
    /// Height of node `i` at the start of the last step, m (what [`World::node`] gives).
    fn node_y(&self, i: usize) -> f64;
    /// True if any node pushed on the ground in the last step.
    fn touching(&self) -> bool;
    /// Σ |θ̇| over the rods in rod order, rad/s.
    fn rate_sum(&self) -> f64;
    /// Normal ground impulse on node `i` over the last step, N·s.
    fn normal_impulse(&self, i: usize) -> f64;
    /// Normal ground force on node `i` averaged over the force window, N.
    fn window_force(&self, i: usize) -> f64;
}

/// Why an evaluation was ended as invalid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Invalid {
    /// A position, velocity or momentum became NaN or infinite.
    NonFinite = 1,
    /// A node sank deeper below the ground than the depth guard.
    TooDeep = 2,
    /// A node moved faster than the speed guard.
    TooFast = 3,
    /// The genome had non-finite genes.
    BadGenome = 4,
}

impl Invalid {
    /// Numeric code used in flat results (0 means valid).
    pub fn code(self) -> u8 {
        self as u8
    }
    /// Short explanation for the user.
    pub fn message(self) -> &'static str {
        match self {
            Invalid::NonFinite => "the simulation produced a non-finite number",
            Invalid::TooDeep => "a node sank too deep into the ground",
            Invalid::TooFast => "a node moved faster than the speed limit",
            Invalid::BadGenome => "the genome contains non-finite genes",
        }
    }
    /// The reason for a numeric code.
    pub fn from_code(code: u8) -> Option<Invalid> {
        match code {
            1 => Some(Invalid::NonFinite),
            2 => Some(Invalid::TooDeep),
            3 => Some(Invalid::TooFast),
            4 => Some(Invalid::BadGenome),
            _ => None,
        }
    }
}
