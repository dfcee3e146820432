//! Fukunaga, Marks & Ngo, Fig. 9: stochastic population hill climbing (SPHC), the
//! study's best algorithm.
//!
//! ```text
//! Initialize population
//! Evaluate each genome in population
//! for generation = 1 to number_of_generations
//!   for each individual genome in the population
//!     Randomly perturb the genome
//!     Evaluate the new genome
//!     if the new genome is better than the old one then
//!       Replace the old genome with the new one
//!   end for
//!   if (generation mod reseed_interval) = 0 then
//!     Rank order the population
//!     Replace bottom 50% of the population with top 50%
//!   end if
//! end for
//! ```
//! Each individual is an independent hill climber within a generation, so one `ask`
//! hands out the perturbations of the whole population (the same draws, in the same
//! order, as the sequential loop). "Better" is strict, as in SHC. Reseeding copies the
//! rank-`i` genome over the rank-`(n − n/2 + i)` one for `i < n/2` (with an odd
//! population the middle genome stays).

use super::select::{key, maybe_mutate, random_genome, rank_order};
use super::{Batch, Operators, Search};
use crate::rng::Rng;

/// Parameters of SPHC (Table 2: SPHC-1 … SPHC-5).
#[derive(Clone, Debug, PartialEq)]
pub struct SphcParams {
    /// Number of hill climbers (10 in the study).
    pub population: usize,
    /// Probability that a perturbation is applied (1.0 in the study).
    pub mutation_rate: f64,
    /// Generations between reseedings (100 … 800 in the study); ≥ 1.
    pub reseed_interval: usize,
    /// Keep a perturbation as good as its climber too (≥ instead of strict >), an
    /// ablation; false in every preset.
    pub accept_equal: bool,
}

/// Population of hill climbers with periodic reseeding.
#[derive(Clone, Debug)]
pub struct Sphc {
    params: SphcParams,
    /// Current genomes and fitness; empty until the initial population is told.
    genomes: Vec<Vec<f64>>,
    fitness: Vec<f64>,
    /// Generations completed (the initial evaluation is generation 0).
    generation: usize,
}

impl Sphc {
    /// An SPHC search; `population` and `reseed_interval` must be ≥ 1.
    pub fn new(params: SphcParams) -> Self {
        Sphc { params, genomes: Vec::new(), fitness: Vec::new(), generation: 0 }
    }

    /// Current fitness of every climber, in population order.
    pub fn fitness(&self) -> &[f64] {
        &self.fitness
    }

    /// Current genomes, in population order.
    pub fn genomes(&self) -> &[Vec<f64>] {
        &self.genomes
    }

    /// Generations completed.
    pub fn generation(&self) -> usize {
        self.generation
    }

    fn reseed(&mut self) {
        let order = rank_order(&self.fitness);
        let mut genomes: Vec<Vec<f64>> = order.iter().map(|&i| self.genomes[i].clone()).collect();
        let mut fitness: Vec<f64> = order.iter().map(|&i| self.fitness[i]).collect();
        let n = genomes.len();
        let half = n / 2;
        for i in 0..half {
            genomes[n - half + i] = genomes[i].clone();
            fitness[n - half + i] = fitness[i];
        }
        self.genomes = genomes;
        self.fitness = fitness;
    }
}

impl Search for Sphc {
    fn ask(&mut self, rng: &mut Rng, ops: &dyn Operators) -> Batch {
        let n = self.params.population;
        let mut batch = Batch::with_capacity(ops.dim(), n);
        if self.genomes.is_empty() {
            for _ in 0..n {
                batch.push(&random_genome(rng, ops));
            }
        } else {
            for g in &self.genomes {
                let mut child = g.clone();
                maybe_mutate(rng, ops, &mut child, self.params.mutation_rate);
                batch.push(&child);
            }
        }
        batch
    }

    /// Each climber is its own lineage until the next reseeding (which is in the last
    /// round counted): the initial round and then up to `reseed_interval` generations.
    fn independent_rounds(&self) -> usize {
        let r = self.params.reseed_interval;
        if self.genomes.is_empty() {
            1 + r
        } else {
            r - self.generation % r
        }
    }

    fn tell(&mut self, _rng: &mut Rng, _ops: &dyn Operators, batch: &Batch, fitness: &[f64]) {
        if self.genomes.is_empty() {
            self.genomes = batch.rows().map(<[f64]>::to_vec).collect();
            self.fitness = fitness.iter().map(|&f| key(f)).collect();
            return;
        }
        for (i, (g, &f)) in batch.rows().zip(fitness).enumerate() {
            let f = key(f);
            if f > self.fitness[i] || (self.params.accept_equal && f == self.fitness[i]) {
                self.genomes[i].copy_from_slice(g);
                self.fitness[i] = f;
            }
        }
        self.generation += 1;
        if self.generation.is_multiple_of(self.params.reseed_interval) {
            self.reseed();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::test_ops::Line;

    #[test]
    fn reseeding_copies_the_top_half_over_the_bottom_half_on_schedule() {
        let ops = Line;
        let mut rng = Rng::new(3);
        let mut s =
            Sphc::new(SphcParams { population: 5, mutation_rate: 1.0, reseed_interval: 3, accept_equal: false });
        let init = s.ask(&mut rng, &ops);
        s.tell(&mut rng, &ops, &init, &[1.0, 5.0, 3.0, f64::NEG_INFINITY, 4.0]);
        // Two generations in which nothing improves: no reseeding yet.
        for _ in 0..2 {
            let b = s.ask(&mut rng, &ops);
            s.tell(&mut rng, &ops, &b, &[f64::NEG_INFINITY; 5]);
        }
        assert_eq!(s.fitness(), &[1.0, 5.0, 3.0, f64::NEG_INFINITY, 4.0]);
        let before: Vec<Vec<f64>> = s.genomes().to_vec();
        // Generation 3: climber 0 improves to 2.0, then the population is reseeded.
        let b = s.ask(&mut rng, &ops);
        let ninf = f64::NEG_INFINITY;
        s.tell(&mut rng, &ops, &b, &[2.0, ninf, ninf, ninf, ninf]);
        assert_eq!(s.generation(), 3);
        // Ranked: 5 (#1), 4 (#4), 3 (#2), 2 (#0 new), −∞ (#3); bottom two ← top two.
        assert_eq!(s.fitness(), &[5.0, 4.0, 3.0, 5.0, 4.0]);
        assert_eq!(s.genomes()[0], before[1]);
        assert_eq!(s.genomes()[3], before[1]);
        assert_eq!(s.genomes()[4], before[4]);
        assert_eq!(s.genomes()[2], before[2]);
    }
}
