//! EvoMotion core: 2D articulated figures, kinematic-shape / dynamic-body physics, the
//! banked stimulus–response (BSR) controller, fitness terms and evolutionary search.
//!
//! The crate has no web code except [`api`], the thin wasm-bindgen binding; everything
//! else builds and tests natively. See `docs/MODEL.md` (repository root) for the model.
#![warn(missing_docs)]

pub mod api;
pub mod audit;
pub mod batch;
pub mod catalogue;
pub mod controller;
pub mod experiment;
pub mod figure;
pub mod fitness;
pub mod math;
pub mod physics;
pub mod range;
pub mod recall;
pub mod rng;
pub mod scenario;
pub mod search;
#[cfg(test)]
mod typescript;

/// Version of the simulation results. Any change that alters a trajectory or a fitness
/// value must bump it (and the golden hashes under `tests/golden/`).
pub const PHYSICS_VERSION: u32 = 3;
