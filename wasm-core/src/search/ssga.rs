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

use super::select::{clone_fitness, cross_and_mutate, random_genome, RankedPop, MAX_CLONE_TRIES};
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
    /// Evaluate a child that is an unchanged copy of a parent again (the study's count), or
    /// insert it with its parent's fitness and hand out only changed children (an ablation;
    /// dga's demes always re-evaluate).
    pub reevaluate_clones: bool,
}

/// The SSGA state machine, with the random stream supplied by the caller.
#[derive(Clone, Debug)]
pub struct SsgaCore {
    params: SsgaParams,
    /// Rank-ordered population; `None` until the initial population is told.
    population: Option<RankedPop>,
    /// The step's two children with the fitness of those that are copies, while only the
    /// changed ones are out for evaluation.
    draft: Option<[(Vec<f64>, Option<f64>); 2]>,
}

impl SsgaCore {
    /// A fresh SSGA; `params.population` must be ≥ 1.
    pub fn new(params: SsgaParams) -> Self {
        SsgaCore { params, population: None, draft: None }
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
        if self.population.is_none() {
            let mut batch = Batch::with_capacity(ops.dim(), p.population);
            for _ in 0..p.population {
                batch.push(&random_genome(rng, ops));
            }
            return batch;
        }
        let (a, b) = if p.reevaluate_clones {
            let (a, b, _) = self.step(rng, ops);
            (a, b)
        } else {
            let mut tries = 0;
            loop {
                let (a, b, known) = self.step(rng, ops);
                tries += 1;
                if known.iter().any(Option::is_none) || tries >= MAX_CLONE_TRIES {
                    let draft = [(a, known[0]), (b, known[1])];
                    let mut batch = Batch::with_capacity(ops.dim(), 2);
                    for (child, _) in draft.iter().filter(|(_, k)| k.is_none() || tries >= MAX_CLONE_TRIES) {
                        batch.push(child);
                    }
                    // After too many tries the copies are evaluated like any child.
                    self.draft = (tries < MAX_CLONE_TRIES).then_some(draft);
                    return batch;
                }
                // Two copies: they enter with their parents' fitness, no evaluation.
                let pop = self.population.as_mut().expect("initialized");
                pop.insert(a, known[0].expect("a copy"));
                pop.insert(b, known[1].expect("a copy"));
                pop.truncate(p.population);
            }
        };
        let mut batch = Batch::with_capacity(ops.dim(), 2);
        batch.push(&a);
        batch.push(&b);
        batch
    }

    /// Two parents by rank, crossed and mutated: the children, and the fitness of each that
    /// is an unchanged copy of a parent.
    fn step(&self, rng: &mut Rng, ops: &dyn Operators) -> (Vec<f64>, Vec<f64>, [Option<f64>; 2]) {
        let p = &self.params;
        let pop = self.population.as_ref().expect("initialized");
        let wheel = pop.rank_wheel(p.selection_pressure);
        let (pa, pb) = (pop.get(wheel.spin(rng)), pop.get(wheel.spin(rng)));
        let mut a = pa.genome.clone();
        let mut b = pb.genome.clone();
        cross_and_mutate(rng, ops, &mut a, &mut b, p.crossover_rate, p.mutation_rate);
        let known = if p.reevaluate_clones {
            [None, None]
        } else {
            let parents = [(pa.genome.as_slice(), pa.fitness), (pb.genome.as_slice(), pb.fitness)];
            [clone_fitness(&a, &parents), clone_fitness(&b, &parents)]
        };
        (a, b, known)
    }

    /// Rank the initial population, or insert the children in order and delete as many
    /// lowest-ranked genomes.
    pub fn tell(&mut self, batch: &Batch, fitness: &[f64]) {
        match &mut self.population {
            None => self.population = Some(RankedPop::from_evaluated(batch, fitness)),
            Some(pop) => {
                match self.draft.take() {
                    // The children in their order, copies with their known fitness.
                    Some(draft) => {
                        let mut told = fitness.iter();
                        for (child, known) in draft {
                            let f = known.unwrap_or_else(|| *told.next().expect("one value per changed child"));
                            pop.insert(child, f);
                        }
                    }
                    None => {
                        for (g, &f) in batch.rows().zip(fitness) {
                            pop.insert(g.to_vec(), f);
                        }
                    }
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
        let params = SsgaParams {
            population: 6,
            mutation_rate: 1.0,
            crossover_rate: 0.6,
            selection_pressure: 2.0,
            reevaluate_clones: true,
        };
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

    #[test]
    fn without_re_evaluation_copies_enter_with_their_parents_fitness() {
        let ops = crate::search::test_ops::Cube { dim: 3 };
        let f = |g: &[f64]| g.iter().sum::<f64>();
        let params = SsgaParams {
            population: 6,
            mutation_rate: 0.2,
            crossover_rate: 0.2,
            selection_pressure: 2.0,
            reevaluate_clones: false,
        };
        let (mut rng, mut s) = (Rng::new(3), SsgaCore::new(params));
        let init = s.ask(&mut rng, &ops);
        s.tell(&init, &init.rows().map(f).collect::<Vec<_>>());
        let mut asked = 0;
        for _ in 0..100 {
            let kids = s.ask(&mut rng, &ops);
            assert!(!kids.is_empty() && kids.len() <= 2);
            asked += kids.len();
            s.tell(&kids, &kids.rows().map(f).collect::<Vec<_>>());
            let members = s.population().unwrap().members();
            assert_eq!(members.len(), 6);
            assert!(members.iter().all(|m| m.fitness == f(&m.genome)));
        }
        assert!(asked < 200, "copies were evaluated ({asked} rows)");
    }
}
