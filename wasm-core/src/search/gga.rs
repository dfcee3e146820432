//! Fukunaga, Marks & Ngo, Fig. 3: generational-replacement GA (GGA).
//!
//! ```text
//! Initialize population
//! for generation = 1 to number_of_generations
//!   Evaluate each genome in population
//!   for i = 1 to (size_of_population / 2)
//!     Select two parent genomes by roulette-wheel selection
//!     Cross & mutate to generate two child genomes
//!   end for
//!   Replace old parent population with new child population
//! end for
//! ```
//! Each `ask` hands out one whole generation. As in the figure, *every* genome of a
//! generation is evaluated, including children that are unchanged copies of a parent
//! (neither crossed nor mutated): the study's budget counts those calls too.

use super::select::{cross_and_mutate, random_genome, Wheel};
use super::{Batch, Operators, Search};
use crate::rng::Rng;

/// Parameters of the GGA (Table 2: GGA-1, GGA-2).
#[derive(Clone, Debug, PartialEq)]
pub struct GgaParams {
    /// Genomes per generation.
    pub population: usize,
    /// Probability that a child is mutated.
    pub mutation_rate: f64,
    /// Probability that a pair of parents is crossed.
    pub crossover_rate: f64,
}

/// Generational GA with roulette-wheel selection and full replacement.
#[derive(Clone, Debug)]
pub struct Gga {
    params: GgaParams,
    /// The last evaluated generation and its fitness; `None` before the first `tell`.
    population: Option<(Batch, Vec<f64>)>,
}

impl Gga {
    /// A GGA; `params.population` must be ≥ 1 (checked by `AlgorithmSpec::build`).
    pub fn new(params: GgaParams) -> Self {
        Gga { params, population: None }
    }
}

impl Search for Gga {
    fn ask(&mut self, rng: &mut Rng, ops: &dyn Operators) -> Batch {
        let n = self.params.population;
        let mut next = Batch::with_capacity(ops.dim(), n);
        let Some((parents, fitness)) = &self.population else {
            // "Initialize population".
            for _ in 0..n {
                next.push(&random_genome(rng, ops));
            }
            return next;
        };
        let wheel = Wheel::roulette(fitness);
        // ceil(n/2) pairs; for an odd population the last pair's second child is dropped.
        while next.len() < n {
            let mut a = parents.row(wheel.spin(rng)).to_vec();
            let mut b = parents.row(wheel.spin(rng)).to_vec();
            cross_and_mutate(rng, ops, &mut a, &mut b, self.params.crossover_rate, self.params.mutation_rate);
            next.push(&a);
            if next.len() < n {
                next.push(&b);
            }
        }
        next
    }

    fn tell(&mut self, _rng: &mut Rng, _ops: &dyn Operators, batch: &Batch, fitness: &[f64]) {
        // "Replace old parent population with new child population".
        self.population = Some((batch.clone(), fitness.to_vec()));
    }
}
