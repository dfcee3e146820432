//! Fukunaga, Marks & Ngo, Fig. 6: generational evolutionary programming (EP1).
//!
//! ```text
//! Initialize population
//! for generation = 1 to number_of_generations
//!   Evaluate each genome in population
//!   for i = 1 to size_of_population
//!     Select a parent genome by roulette-wheel selection
//!     Mutate to generate a child genome
//!   end for
//!   Replace old parent population with new child population
//! end for
//! ```
//! Mutation only, no crossover; each `ask` hands out one whole generation.

use super::select::{maybe_mutate, random_genome, RouletteWeights, Wheel};
use super::{Batch, Operators, Search};
use crate::rng::Rng;

/// Parameters of EP1 (Table 2: EP1-1, EP1-2).
#[derive(Clone, Debug, PartialEq)]
pub struct Ep1Params {
    /// Genomes per generation.
    pub population: usize,
    /// Probability that a child is mutated (1.0 in the study).
    pub mutation_rate: f64,
    /// What the roulette wheel weighs parents by (shifted in the presets; raw is an ablation).
    pub roulette: RouletteWeights,
}

/// Generational EP: roulette parent, mutation only, full replacement.
#[derive(Clone, Debug)]
pub struct Ep1 {
    params: Ep1Params,
    /// The last evaluated generation and its fitness; `None` before the first `tell`.
    population: Option<(Batch, Vec<f64>)>,
}

impl Ep1 {
    /// An EP1 search; `params.population` must be ≥ 1.
    pub fn new(params: Ep1Params) -> Self {
        Ep1 { params, population: None }
    }
}

impl Search for Ep1 {
    fn ask(&mut self, rng: &mut Rng, ops: &dyn Operators) -> Batch {
        let n = self.params.population;
        let mut next = Batch::with_capacity(ops.dim(), n);
        match &self.population {
            None => {
                for _ in 0..n {
                    next.push(&random_genome(rng, ops));
                }
            }
            Some((parents, fitness)) => {
                let wheel = Wheel::roulette_of(self.params.roulette, fitness);
                for _ in 0..n {
                    let mut child = parents.row(wheel.spin(rng)).to_vec();
                    maybe_mutate(rng, ops, &mut child, self.params.mutation_rate);
                    next.push(&child);
                }
            }
        }
        next
    }

    fn tell(&mut self, _rng: &mut Rng, _ops: &dyn Operators, batch: &Batch, fitness: &[f64]) {
        self.population = Some((batch.clone(), fitness.to_vec()));
    }
}
