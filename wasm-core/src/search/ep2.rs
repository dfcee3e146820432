//! Fukunaga, Marks & Ngo, Fig. 7: steady-state evolutionary programming (EP2).
//!
//! ```text
//! Initialize population
//! Evaluate each genome in population
//! Rank order the population
//! for evaluation = 1 to number_of_evaluations
//!   Select a parent genome by linear rank-based selection
//!   Mutate to generate a child genome
//!   Evaluate the child genome
//!   Insert child genome in order into population
//!   Delete the lowest-ranked genome in the population
//! end for
//! ```
//! After the initial population every batch is a single child.

use super::select::{maybe_mutate, random_genome, RankedPop};
use super::{Batch, Operators, Search};
use crate::rng::Rng;

/// Parameters of EP2 (Table 2: EP2-1, EP2-2).
#[derive(Clone, Debug, PartialEq)]
pub struct Ep2Params {
    /// Genomes kept in the population.
    pub population: usize,
    /// Probability that the child is mutated (1.0 in the study).
    pub mutation_rate: f64,
    /// Linear rank selection pressure in [1, 2].
    pub selection_pressure: f64,
}

/// Steady-state EP: linear-rank parent, mutation only, the child replaces the worst.
#[derive(Clone, Debug)]
pub struct Ep2 {
    params: Ep2Params,
    population: Option<RankedPop>,
}

impl Ep2 {
    /// An EP2 search; `params.population` must be ≥ 1.
    pub fn new(params: Ep2Params) -> Self {
        Ep2 { params, population: None }
    }
}

impl Search for Ep2 {
    fn ask(&mut self, rng: &mut Rng, ops: &dyn Operators) -> Batch {
        let p = &self.params;
        let mut batch = Batch::with_capacity(ops.dim(), p.population);
        match &self.population {
            None => {
                for _ in 0..p.population {
                    batch.push(&random_genome(rng, ops));
                }
            }
            Some(pop) => {
                let parent = pop.rank_wheel(p.selection_pressure).spin(rng);
                let mut child = pop.get(parent).genome.clone();
                maybe_mutate(rng, ops, &mut child, p.mutation_rate);
                batch.push(&child);
            }
        }
        batch
    }

    fn tell(&mut self, _rng: &mut Rng, _ops: &dyn Operators, batch: &Batch, fitness: &[f64]) {
        match &mut self.population {
            None => self.population = Some(RankedPop::from_evaluated(batch, fitness)),
            Some(pop) => {
                for (g, &f) in batch.rows().zip(fitness) {
                    pop.insert(g.to_vec(), f);
                }
                pop.truncate(self.params.population);
            }
        }
    }
}
