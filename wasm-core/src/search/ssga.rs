//! Fukunaga, Marks & Ngo, Fig. 4: steady-state GA (SSGA).
//!
//! ```text
//! Initialize population
//! Evaluate each genome in population
//! Rank order the population
//! for evaluation = 1 to (number_of_evaluations / 2)
//!   Select two parent genomes by linear rank-based selection
//!   Cross & mutate to generate two child genomes
//!   Evaluate the two child genomes
//!   Insert child genomes in order into population
//!   Delete two lowest-ranked genomes in the population
//! end for
//! ```
//! The first `ask` is the initial population; every later one is the two children of
//! one step. [`SsgaCore`] is the step itself with the random stream passed in, so the
//! demes of [`super::dga`] run exactly this code on their own streams.

use super::select::{cross_and_mutate, random_genome, RankedPop};
use super::{Batch, Operators, Search};
use crate::rng::Rng;

/// Parameters of the SSGA (Table 2: SSGA-1, SSGA-2; also one DGA deme).
#[derive(Clone, Debug, PartialEq)]
pub struct SsgaParams {
    /// Genomes kept in the population.
    pub population: usize,
    /// Probability that a child is mutated.
    pub mutation_rate: f64,
    /// Probability that the pair of parents is crossed.
    pub crossover_rate: f64,
    /// Linear rank selection pressure in [1, 2] (2 = the worst genome is never chosen).
    pub selection_pressure: f64,
}

/// The SSGA state machine, with the random stream supplied by the caller.
#[derive(Clone, Debug)]
pub struct SsgaCore {
    params: SsgaParams,
    /// Rank-ordered population; `None` until the initial population is told.
    population: Option<RankedPop>,
}

impl SsgaCore {
    /// A fresh SSGA; `params.population` must be ≥ 1.
    pub fn new(params: SsgaParams) -> Self {
        SsgaCore { params, population: None }
    }

    /// The parameters.
    pub fn params(&self) -> &SsgaParams {
        &self.params
    }

    /// The rank-ordered population, once the initial one has been evaluated.
    pub fn population(&self) -> Option<&RankedPop> {
        self.population.as_ref()
    }

    /// Mutable access to the population (for inserting migrants).
    pub fn population_mut(&mut self) -> Option<&mut RankedPop> {
        self.population.as_mut()
    }

    /// True once the initial population has been evaluated.
    pub fn initialized(&self) -> bool {
        self.population.is_some()
    }

    /// The initial population (first call) or the two children of the next step.
    pub fn ask(&mut self, rng: &mut Rng, ops: &dyn Operators) -> Batch {
        let p = &self.params;
        let Some(pop) = &self.population else {
            let mut batch = Batch::with_capacity(ops.dim(), p.population);
            for _ in 0..p.population {
                batch.push(&random_genome(rng, ops));
            }
            return batch;
        };
        let wheel = pop.rank_wheel(p.selection_pressure);
        let mut a = pop.get(wheel.spin(rng)).genome.clone();
        let mut b = pop.get(wheel.spin(rng)).genome.clone();
        cross_and_mutate(rng, ops, &mut a, &mut b, p.crossover_rate, p.mutation_rate);
        let mut batch = Batch::with_capacity(ops.dim(), 2);
        batch.push(&a);
        batch.push(&b);
        batch
    }

    /// Rank the initial population, or insert the children in order and delete as many
    /// lowest-ranked genomes.
    pub fn tell(&mut self, batch: &Batch, fitness: &[f64]) {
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

/// Steady-state GA with linear rank selection; two children replace the two worst.
#[derive(Clone, Debug)]
pub struct Ssga {
    core: SsgaCore,
}

impl Ssga {
    /// An SSGA; `params.population` must be ≥ 1.
    pub fn new(params: SsgaParams) -> Self {
        Ssga { core: SsgaCore::new(params) }
    }

    /// The underlying state machine.
    pub fn core(&self) -> &SsgaCore {
        &self.core
    }
}

impl Search for Ssga {
    fn ask(&mut self, rng: &mut Rng, ops: &dyn Operators) -> Batch {
        self.core.ask(rng, ops)
    }

    fn tell(&mut self, _rng: &mut Rng, _ops: &dyn Operators, batch: &Batch, fitness: &[f64]) {
        self.core.tell(batch, fitness);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::test_ops::Line;

    #[test]
    fn children_enter_in_order_and_the_two_worst_leave() {
        let ops = Line;
        let mut rng = Rng::new(1);
        let params = SsgaParams { population: 6, mutation_rate: 1.0, crossover_rate: 0.6, selection_pressure: 2.0 };
        let mut s = SsgaCore::new(params);
        let init = s.ask(&mut rng, &ops);
        assert_eq!(init.len(), 6);
        let f: Vec<f64> = init.rows().map(|r| r[0]).collect();
        s.tell(&init, &f);
        for _ in 0..50 {
            let kids = s.ask(&mut rng, &ops);
            assert_eq!(kids.len(), 2);
            let before: Vec<f64> = s.population().unwrap().members().iter().map(|m| m.fitness).collect();
            let kf: Vec<f64> = kids.rows().map(|r| r[0]).collect();
            s.tell(&kids, &kf);
            // Expected: the 8 values sorted descending, the two lowest dropped.
            let mut all = before.clone();
            all.extend(&kf);
            all.sort_by(|a, b| b.partial_cmp(a).unwrap());
            all.truncate(6);
            let after: Vec<f64> = s.population().unwrap().members().iter().map(|m| m.fitness).collect();
            assert_eq!(after, all);
        }
    }
}
