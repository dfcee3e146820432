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
//! (neither crossed nor mutated): the study's budget counts those calls too. Two ablations
//! (MODEL.md §5.8): `reevaluate_clones: false` hands out only the changed children, a copy
//! keeping its parent's fitness; `roulette: Raw` weighs parents by their fitness unshifted.

use super::select::{clone_fitness, cross_and_mutate, random_genome, RouletteWeights, Wheel, MAX_CLONE_TRIES};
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
    /// What the roulette wheel weighs parents by.
    pub roulette: RouletteWeights,
    /// Evaluate unchanged copies of a parent again (the study's count) or keep its fitness.
    pub reevaluate_clones: bool,
}

/// A generation being built: each child, with its fitness when it is a copy of a parent.
type Draft = Vec<(Vec<f64>, Option<f64>)>;

/// Generational GA with roulette-wheel selection and full replacement.
#[derive(Clone, Debug)]
pub struct Gga {
    params: GgaParams,
    /// The last evaluated generation and its fitness; `None` before the first `tell`.
    population: Option<(Batch, Vec<f64>)>,
    /// The generation handed out without its copies (when clones are not re-evaluated).
    draft: Option<Draft>,
}

impl Gga {
    /// A GGA; `params.population` must be ≥ 1 (checked by `AlgorithmSpec::build`).
    pub fn new(params: GgaParams) -> Self {
        Gga { params, population: None, draft: None }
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
        if !self.params.reevaluate_clones {
            return self.ask_changed(rng, ops);
        }
        for (child, _) in breed(&self.params, rng, ops, parents, fitness) {
            next.push(&child);
        }
        next
    }

    fn tell(&mut self, _rng: &mut Rng, ops: &dyn Operators, batch: &Batch, fitness: &[f64]) {
        // "Replace old parent population with new child population".
        let Some(draft) = self.draft.take() else {
            self.population = Some((batch.clone(), fitness.to_vec()));
            return;
        };
        let mut told = fitness.iter();
        let mut genes = Batch::with_capacity(ops.dim(), draft.len());
        let mut values = Vec::with_capacity(draft.len());
        for (child, known) in draft {
            genes.push(&child);
            values.push(known.unwrap_or_else(|| *told.next().expect("one value per changed child")));
        }
        self.population = Some((genes, values));
    }
}

/// One generation of children from `parents`: ceil(n/2) roulette pairs crossed and
/// mutated (for an odd population the last pair's second child is dropped), each with its
/// parent's fitness when it is an unchanged copy.
fn breed(p: &GgaParams, rng: &mut Rng, ops: &dyn Operators, parents: &Batch, fitness: &[f64]) -> Draft {
    let wheel = Wheel::roulette_of(p.roulette, fitness);
    let mut out = Vec::with_capacity(p.population);
    while out.len() < p.population {
        let (i, j) = (wheel.spin(rng), wheel.spin(rng));
        let mut a = parents.row(i).to_vec();
        let mut b = parents.row(j).to_vec();
        cross_and_mutate(rng, ops, &mut a, &mut b, p.crossover_rate, p.mutation_rate);
        let known = [(parents.row(i), fitness[i]), (parents.row(j), fitness[j])];
        let fa = clone_fitness(&a, &known);
        let fb = clone_fitness(&b, &known);
        out.push((a, fa));
        if out.len() < p.population {
            out.push((b, fb));
        }
    }
    out
}

impl Gga {
    /// The next generation's changed children only; a generation of copies alone becomes
    /// the population without an evaluation and the next one is bred.
    fn ask_changed(&mut self, rng: &mut Rng, ops: &dyn Operators) -> Batch {
        let (mut parents, mut fitness) = self.population.clone().expect("asked after the initial population");
        for _ in 0..MAX_CLONE_TRIES {
            let draft = breed(&self.params, rng, ops, &parents, &fitness);
            if draft.iter().any(|(_, known)| known.is_none()) {
                let mut batch = Batch::with_capacity(ops.dim(), draft.len());
                for (child, _) in draft.iter().filter(|(_, known)| known.is_none()) {
                    batch.push(child);
                }
                self.draft = Some(draft);
                return batch;
            }
            parents = Batch::with_capacity(ops.dim(), draft.len());
            for (child, _) in &draft {
                parents.push(child);
            }
            fitness = draft.iter().map(|(_, f)| f.expect("a copy")).collect();
            self.population = Some((parents.clone(), fitness.clone()));
        }
        // Nothing changes any more (no crossover, no mutation): evaluate the copies after all.
        let mut batch = Batch::with_capacity(ops.dim(), parents.len());
        for row in parents.rows() {
            batch.push(row);
        }
        batch
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::test_ops::Cube;

    /// A GGA whose children are often unchanged copies (crossover and mutation rare).
    fn gga(reevaluate_clones: bool) -> Gga {
        Gga::new(GgaParams {
            population: 8,
            mutation_rate: 0.3,
            crossover_rate: 0.2,
            roulette: RouletteWeights::Shifted,
            reevaluate_clones,
        })
    }

    #[test]
    fn unchanged_copies_keep_their_parents_fitness_and_are_not_handed_out() {
        let ops = Cube { dim: 3 };
        let f = |g: &[f64]| g.iter().sum::<f64>();
        let (mut rng, mut s) = (Rng::new(9), gga(false));
        let init = s.ask(&mut rng, &ops);
        s.tell(&mut rng, &ops, &init, &init.rows().map(f).collect::<Vec<_>>());
        let mut asked = 0;
        for _ in 0..30 {
            let b = s.ask(&mut rng, &ops);
            asked += b.len();
            s.tell(&mut rng, &ops, &b, &b.rows().map(f).collect::<Vec<_>>());
            let (genes, fitness) = s.population.as_ref().unwrap();
            assert_eq!(genes.len(), 8);
            // Every member's fitness is its own, copies included.
            for (g, &v) in genes.rows().zip(fitness) {
                assert_eq!(v, f(g));
            }
        }
        assert!(asked < 30 * 8, "copies were evaluated ({asked} rows for 240 children)");
        // The default re-evaluates them: every generation is handed out whole.
        let (mut rng, mut s) = (Rng::new(9), gga(true));
        let init = s.ask(&mut rng, &ops);
        s.tell(&mut rng, &ops, &init, &init.rows().map(f).collect::<Vec<_>>());
        let b = s.ask(&mut rng, &ops);
        assert_eq!(b.len(), 8);
    }
}
