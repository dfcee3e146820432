//! Random generate-and-test (RG&T), the baseline of Fukunaga, Marks & Ngo (Table 2,
//! Fig. 10): every evaluation is a fresh genome from the initial distribution, nothing
//! is learned. The driver keeps the best.

use super::{Batch, Operators, Search};
use crate::rng::Rng;

/// Rows per batch. Genomes are drawn one after another from the run's stream and the
/// fitness is never used, so the batch size changes nothing in the results; it only sets
/// how much work a coordinator can hand out at once.
pub const RGT_BATCH: usize = 100;

/// Random generate-and-test.
#[derive(Clone, Debug, Default)]
pub struct Rgt;

impl Rgt {
    /// The baseline search.
    pub fn new() -> Self {
        Rgt
    }
}

impl Search for Rgt {
    fn ask(&mut self, rng: &mut Rng, ops: &dyn Operators) -> Batch {
        let mut batch = Batch::with_capacity(ops.dim(), RGT_BATCH);
        let mut g = vec![0.0; ops.dim()];
        for _ in 0..RGT_BATCH {
            ops.init(rng, &mut g);
            batch.push(&g);
        }
        batch
    }

    fn tell(&mut self, _rng: &mut Rng, _ops: &dyn Operators, _batch: &Batch, _fitness: &[f64]) {}

    /// Every sample is fresh and nothing is learned: no round ever couples the rows.
    fn independent_rounds(&self) -> usize {
        usize::MAX
    }

    /// A fresh sample's rule 1 has genes of its own: no motion could be followed.
    fn recalls(&self) -> bool {
        false
    }
}
