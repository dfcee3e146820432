//! Fukunaga, Marks & Ngo, Fig. 8: stochastic hill climbing (SHC).
//!
//! ```text
//! Initialize and evaluate a single genome
//! for evaluation = 1 to number_of_evaluations
//!   Randomly perturb the genome
//!   Evaluate the new genome
//!   if the new genome is better than the old one then
//!     Replace the old genome with the new one
//!   end if
//! end for
//! ```
//! "Better" is read literally: strictly higher fitness, so an equally fit perturbation is
//! rejected. Every batch is one genome.

use super::select::{key, maybe_mutate, random_genome};
use super::{Batch, Operators, Search};
use crate::rng::Rng;

/// Parameters of SHC (Table 2: population 1, mutation rate 1.0).
#[derive(Clone, Debug, PartialEq)]
pub struct ShcParams {
    /// Probability that the perturbation (the mutation operator) is applied (1.0 in the
    /// study; below 1 some evaluations re-test an unchanged copy).
    pub mutation_rate: f64,
    /// Keep a child as good as the current genome too (≥ instead of the study's strict >):
    /// lets the climber drift across a plateau. An ablation; false in every preset.
    pub accept_equal: bool,
}

/// Stochastic hill climbing on a single genome.
#[derive(Clone, Debug)]
pub struct Shc {
    params: ShcParams,
    /// The current genome and its fitness, once the first one is evaluated.
    current: Option<(Vec<f64>, f64)>,
}

impl Shc {
    /// A hill climber.
    pub fn new(params: ShcParams) -> Self {
        Shc { params, current: None }
    }

    /// The current genome and fitness.
    pub fn current(&self) -> Option<(&[f64], f64)> {
        self.current.as_ref().map(|(g, f)| (g.as_slice(), *f))
    }
}

impl Search for Shc {
    fn ask(&mut self, rng: &mut Rng, ops: &dyn Operators) -> Batch {
        let genome = match &self.current {
            None => random_genome(rng, ops),
            Some((g, _)) => {
                let mut child = g.clone();
                maybe_mutate(rng, ops, &mut child, self.params.mutation_rate);
                child
            }
        };
        let mut batch = Batch::with_capacity(ops.dim(), 1);
        batch.push(&genome);
        batch
    }

    fn tell(&mut self, _rng: &mut Rng, _ops: &dyn Operators, batch: &Batch, fitness: &[f64]) {
        let (g, f) = (batch.row(0), key(fitness[0]));
        match &mut self.current {
            None => self.current = Some((g.to_vec(), f)),
            Some((cur, cur_f)) => {
                if f > *cur_f || (self.params.accept_equal && f == *cur_f) {
                    cur.copy_from_slice(g);
                    *cur_f = f;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::test_ops::Line;

    #[test]
    fn only_strict_improvements_are_kept() {
        let ops = Line;
        let mut rng = Rng::new(2);
        let mut s = Shc::new(ShcParams { mutation_rate: 1.0, accept_equal: false });
        let b = s.ask(&mut rng, &ops);
        s.tell(&mut rng, &ops, &b, &[1.0]);
        let start = s.current().unwrap().0.to_vec();
        for f in [1.0, 0.5, f64::NEG_INFINITY] {
            let b = s.ask(&mut rng, &ops);
            assert_ne!(b.row(0), &start[..], "a perturbation changes the genome");
            s.tell(&mut rng, &ops, &b, &[f]);
            assert_eq!(s.current().unwrap().0, &start[..], "fitness {f} is not better than 1.0");
        }
        let b = s.ask(&mut rng, &ops);
        s.tell(&mut rng, &ops, &b, &[1.5]);
        assert_eq!(s.current().unwrap(), (b.row(0), 1.5));
    }

    #[test]
    fn accepting_equal_moves_across_a_plateau() {
        let ops = Line;
        let mut rng = Rng::new(2);
        let mut s = Shc::new(ShcParams { mutation_rate: 1.0, accept_equal: true });
        let b = s.ask(&mut rng, &ops);
        s.tell(&mut rng, &ops, &b, &[1.0]);
        let b = s.ask(&mut rng, &ops);
        s.tell(&mut rng, &ops, &b, &[1.0]);
        assert_eq!(s.current().unwrap(), (b.row(0), 1.0), "an equal child is kept");
        let c = s.ask(&mut rng, &ops);
        s.tell(&mut rng, &ops, &c, &[0.9]);
        assert_eq!(s.current().unwrap(), (b.row(0), 1.0), "a worse one is not");
    }
}
