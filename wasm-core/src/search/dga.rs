//! Fukunaga, Marks & Ngo, Fig. 5: distributed (island) GA (DGA): SSGA demes with random
//! migration.
//!
//! ```text
//! Initialize all demes
//! Evaluate each genome in population
//! Rank order each deme
//! for evaluation = 1 to (number_of_evaluations / (2×number_of_demes))
//!   for each deme
//!     Insert any inbound migrants into deme
//!     Select two parent genomes by linear rank-based selection
//!     Cross & mutate to generate two child genomes
//!     Evaluate the two child genomes
//!     Insert child genomes in order into population
//!     Delete two lowest-ranked genomes in the population
//!     With small probability
//!       Select two migrant genomes by linear rank-based selection
//!       Send copies of migrant genomes to randomly selected deme
//!   end for
//! end for
//! ```
//!
//! # Determinism independent of the number of workers
//! The figure's loop is read as *rounds*: in each round every deme, in index order, does
//! one SSGA step (two evaluations). To make a deme's history independent of where the
//! other demes run:
//! - Every deme draws **only from its own stream** `Rng::stream(seed, deme)`: its initial
//!   genomes, parents, crossover/mutation decisions, whether it emits migrants, which
//!   genomes, and to which deme.
//! - Migrants emitted during an **epoch** of [`DgaParams::migration_interval`] rounds are
//!   held in the sender's outbox and delivered only after the epoch's last round, in a
//!   fixed order (by sending deme, then emission order; see [`route_migrants`]). The
//!   receiver inserts them at the start of its next step ("Insert any inbound migrants
//!   into deme"), in rank order, and deletes as many lowest-ranked genomes so the deme
//!   keeps its size **\[default\]**. With the default interval of 1 round a migrant
//!   arrives one round after it left, whichever deme sent it.
//! - The destination is uniform over the *other* demes **\[default\]**.
//!
//! [`Dga`] runs all demes behind the ordinary [`Search`] interface: one batch per round
//! (deme 0's two children, then deme 1's, …) after one batch holding every deme's
//! initial population (deme 0's genomes first). A driver may farm the rows of those
//! batches out to any number of workers.
//!
//! # One deme per worker
//! A coordinator may instead place whole demes on workers and let each worker run its
//! demes for a whole epoch without talking to anyone; the results are bit-identical to
//! [`Dga`] under a [`super::Driver`]:
//! 1. Every worker builds its demes with `Deme::new(d, &params, seed)` (the run's seed).
//! 2. Initial population: `deme.ask(ops)`, evaluate the rows, `deme.tell(&batch, &f)`.
//! 3. Each epoch: repeat `migration_interval` times: `ask`, evaluate, `tell`. Then every
//!    worker sends `take_migrants()` of its demes to the coordinator, which concatenates
//!    them in deme index order, calls [`route_migrants`] and hands each deme its list with
//!    `receive`.
//! 4. The run's curve is the fitness values put in global evaluation order with
//!    [`DgaParams::evaluation_index`]`(deme, local_index)`, cut at the budget (rows whose
//!    index is ≥ budget are not evaluated), then the running maximum (invalid = −∞).

use super::select::RankedPop;
use super::ssga::{SsgaCore, SsgaParams};
use super::{Batch, Operators, Search};
use crate::rng::Rng;

/// Rounds per migration epoch when a configuration does not say **\[default\]**.
pub const DEFAULT_MIGRATION_INTERVAL: usize = 1;

/// Parameters of the DGA (Table 2: DGA-1 … DGA-4).
#[derive(Clone, Debug, PartialEq)]
pub struct DgaParams {
    /// Number of demes (5 in the study).
    pub demes: usize,
    /// Genomes per deme (40 or 100 in the study).
    pub population: usize,
    /// Probability that a child is mutated.
    pub mutation_rate: f64,
    /// Probability that a pair of parents is crossed.
    pub crossover_rate: f64,
    /// Linear rank selection pressure in [1, 2].
    pub selection_pressure: f64,
    /// Probability, after each step of a deme, that it sends two migrants.
    pub migration_rate: f64,
    /// Rounds per epoch; migrants are delivered at epoch boundaries. ≥ 1.
    pub migration_interval: usize,
}

impl DgaParams {
    /// Index in the run's evaluation order of deme `deme`'s `local`-th evaluation
    /// (0-based, counting its initial population first). The order is: all initial
    /// populations (deme 0 first), then round by round, deme by deme, two children each.
    pub fn evaluation_index(&self, deme: usize, local: usize) -> usize {
        let (d, p) = (self.demes, self.population);
        if local < p {
            deme * p + local
        } else {
            let k = local - p;
            d * p + (k / 2) * 2 * d + 2 * deme + k % 2
        }
    }

    fn ssga(&self) -> SsgaParams {
        SsgaParams {
            population: self.population,
            mutation_rate: self.mutation_rate,
            crossover_rate: self.crossover_rate,
            selection_pressure: self.selection_pressure,
            // Demes count two evaluations per step (their global order relies on it).
            reevaluate_clones: true,
        }
    }
}

/// A copy of an evaluated genome on its way to another deme.
#[derive(Clone, Debug, PartialEq)]
pub struct Migrant {
    /// Sending deme.
    pub from: usize,
    /// Receiving deme.
    pub to: usize,
    /// Genes.
    pub genome: Vec<f64>,
    /// Its fitness (known: migrants are not re-evaluated).
    pub fitness: f64,
}

/// Group migrants by destination. `migrants` must be the senders' `take_migrants()`
/// concatenated in deme index order; each destination's list keeps that order.
pub fn route_migrants(migrants: Vec<Migrant>, demes: usize) -> Vec<Vec<Migrant>> {
    let mut out: Vec<Vec<Migrant>> = (0..demes).map(|_| Vec::new()).collect();
    for m in migrants {
        let to = m.to;
        out[to].push(m);
    }
    out
}

/// One deme: an SSGA on its own random stream, with a migrant outbox and inbox.
#[derive(Clone, Debug)]
pub struct Deme {
    index: usize,
    demes: usize,
    migration_rate: f64,
    rng: Rng,
    core: SsgaCore,
    inbox: Vec<Migrant>,
    outbox: Vec<Migrant>,
    evaluations: usize,
}

impl Deme {
    /// Deme `index` of a run with `seed`; its stream is `Rng::stream(seed, index)`.
    pub fn new(index: usize, params: &DgaParams, seed: u64) -> Self {
        Deme {
            index,
            demes: params.demes,
            migration_rate: params.migration_rate,
            rng: Rng::stream(seed, index as u64),
            core: SsgaCore::new(params.ssga()),
            inbox: Vec::new(),
            outbox: Vec::new(),
            evaluations: 0,
        }
    }

    /// This deme's index.
    pub fn index(&self) -> usize {
        self.index
    }

    /// Evaluations told to this deme so far (its next row's local index).
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }

    /// The rank-ordered population, once initialised.
    pub fn population(&self) -> Option<&RankedPop> {
        self.core.population()
    }

    /// The initial population (first call) or, after inserting the inbound migrants,
    /// the two children of the next step.
    pub fn ask(&mut self, ops: &dyn Operators) -> Batch {
        self.absorb_inbox();
        self.core.ask(&mut self.rng, ops)
    }

    /// Fitness of the rows of the last `ask`. After a step (not the initial population)
    /// the deme may emit two migrants into its outbox.
    pub fn tell(&mut self, batch: &Batch, fitness: &[f64]) {
        let stepped = self.core.initialized();
        self.core.tell(batch, fitness);
        self.evaluations += batch.len();
        if stepped && self.demes > 1 && self.rng.chance(self.migration_rate) {
            let pop = self.core.population().expect("initialised");
            let wheel = pop.rank_wheel(self.core.params().selection_pressure);
            let picks = [wheel.spin(&mut self.rng), wheel.spin(&mut self.rng)];
            // Uniform over the other demes.
            let mut to = self.rng.below(self.demes - 1);
            if to >= self.index {
                to += 1;
            }
            for i in picks {
                let m = pop.get(i);
                self.outbox.push(Migrant { from: self.index, to, genome: m.genome.clone(), fitness: m.fitness });
            }
        }
    }

    /// Remove and return the migrants emitted since the last call, in emission order.
    pub fn take_migrants(&mut self) -> Vec<Migrant> {
        std::mem::take(&mut self.outbox)
    }

    /// Accept inbound migrants; they join the population at the start of the next `ask`.
    pub fn receive(&mut self, migrants: Vec<Migrant>) {
        self.inbox.extend(migrants);
    }

    fn absorb_inbox(&mut self) {
        if self.inbox.is_empty() {
            return;
        }
        let size = self.core.params().population;
        if let Some(pop) = self.core.population_mut() {
            for m in self.inbox.drain(..) {
                pop.insert(m.genome, m.fitness);
            }
            pop.truncate(size);
        }
    }
}

/// Island GA: all demes behind one [`Search`], one round per batch.
#[derive(Clone, Debug)]
pub struct Dga {
    params: DgaParams,
    demes: Vec<Deme>,
    /// Rows each deme contributed to the pending batch.
    rows: Vec<usize>,
    /// Completed step rounds (the initial evaluation is not a round).
    rounds: usize,
}

impl Dga {
    /// A DGA; `demes`, `population` and `migration_interval` must be ≥ 1. The demes are
    /// created by [`Search::start`] (the driver calls it with the run's seed).
    pub fn new(params: DgaParams) -> Self {
        Dga { params, demes: Vec::new(), rows: Vec::new(), rounds: 0 }
    }

    /// The demes, in index order.
    pub fn demes(&self) -> &[Deme] {
        &self.demes
    }

    /// Completed step rounds.
    pub fn rounds(&self) -> usize {
        self.rounds
    }

    /// The parameters.
    pub fn params(&self) -> &DgaParams {
        &self.params
    }

    /// Deliver every deme's outbox (the epoch boundary).
    fn exchange_migrants(&mut self) {
        let all: Vec<Migrant> = self.demes.iter_mut().flat_map(Deme::take_migrants).collect();
        for (deme, inbound) in self.demes.iter_mut().zip(route_migrants(all, self.params.demes)) {
            deme.receive(inbound);
        }
    }
}

impl Search for Dga {
    fn start(&mut self, seed: u64) {
        self.demes = (0..self.params.demes).map(|d| Deme::new(d, &self.params, seed)).collect();
        self.rounds = 0;
    }

    fn ask(&mut self, rng: &mut Rng, ops: &dyn Operators) -> Batch {
        if self.demes.is_empty() {
            // Used without a driver and without `start`: derive the demes from the stream.
            self.start(rng.next_u64());
        }
        let mut batch = Batch::new(ops.dim());
        self.rows.clear();
        for deme in &mut self.demes {
            let part = deme.ask(ops);
            self.rows.push(part.len());
            batch.genes.extend_from_slice(&part.genes);
        }
        batch
    }

    fn tell(&mut self, _rng: &mut Rng, _ops: &dyn Operators, batch: &Batch, fitness: &[f64]) {
        let stepped = self.demes.first().is_some_and(|d| d.population().is_some());
        let mut at = 0;
        for (deme, &n) in self.demes.iter_mut().zip(&self.rows) {
            let part = Batch { dim: batch.dim, genes: batch.genes[at * batch.dim..(at + n) * batch.dim].to_vec() };
            deme.tell(&part, &fitness[at..at + n]);
            at += n;
        }
        if stepped {
            self.rounds += 1;
            if self.rounds.is_multiple_of(self.params.migration_interval) {
                self.exchange_migrants();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::test_ops::Line;

    fn params(rate: f64, interval: usize) -> DgaParams {
        DgaParams {
            demes: 3,
            population: 4,
            mutation_rate: 0.5,
            crossover_rate: 0.5,
            selection_pressure: 2.0,
            migration_rate: rate,
            migration_interval: interval,
        }
    }

    #[test]
    fn evaluation_index_is_a_bijection_onto_the_run_order() {
        let p = params(0.1, 1);
        let mut seen = [false; 3 * 4 + 3 * 2 * 10];
        for d in 0..3 {
            for local in 0..4 + 2 * 10 {
                let i = p.evaluation_index(d, local);
                assert!(!seen[i]);
                seen[i] = true;
            }
        }
        assert!(seen.iter().all(|&s| s));
        assert_eq!(p.evaluation_index(1, 0), 4);
        assert_eq!(p.evaluation_index(0, 4), 12);
        assert_eq!(p.evaluation_index(2, 5), 17);
        assert_eq!(p.evaluation_index(0, 6), 18);
    }

    #[test]
    fn migrants_arrive_at_the_next_epoch_only() {
        let ops = Line;
        let mut rng = Rng::new(0);
        let mut dga = Dga::new(params(1.0, 2));
        dga.start(11);
        let f = |b: &Batch| b.rows().map(|r| r[0]).collect::<Vec<f64>>();
        let init = dga.ask(&mut rng, &ops);
        assert_eq!(init.len(), 12);
        dga.tell(&mut rng, &ops, &init.clone(), &f(&init));
        // Round 1: every deme emits two migrants (rate 1), none is delivered yet.
        let b = dga.ask(&mut rng, &ops);
        assert_eq!(b.len(), 6);
        dga.tell(&mut rng, &ops, &b.clone(), &f(&b));
        assert!(dga.demes.iter().all(|d| d.outbox.len() == 2 && d.inbox.is_empty()));
        // Round 2 ends epoch 1: the four migrants of each deme are routed.
        let b = dga.ask(&mut rng, &ops);
        dga.tell(&mut rng, &ops, &b.clone(), &f(&b));
        assert!(dga.demes.iter().all(|d| d.outbox.is_empty()));
        let inbound: usize = dga.demes.iter().map(|d| d.inbox.len()).sum();
        assert_eq!(inbound, 12);
        for d in &dga.demes {
            assert!(d.inbox.iter().all(|m| m.to == d.index && m.from != d.index));
            // Ordered by sender.
            assert!(d.inbox.windows(2).all(|w| w[0].from <= w[1].from));
        }
        // The next ask inserts them and keeps the deme size.
        let _ = dga.ask(&mut rng, &ops);
        assert!(dga.demes.iter().all(|d| d.inbox.is_empty() && d.population().unwrap().len() == 4));
    }

    #[test]
    fn demes_use_their_own_streams() {
        // Deme 1 alone, stepped by hand without migration, replays deme 1 inside a Dga.
        let ops = Line;
        let p = params(0.0, 1);
        let mut dga = Dga::new(p.clone());
        dga.start(5);
        let mut solo = Deme::new(1, &p, 5);
        let mut rng = Rng::new(99);
        let f = |b: &Batch| b.rows().map(|r| libm::sin(r[0] * 7.0)).collect::<Vec<f64>>();
        for _ in 0..20 {
            let b = dga.ask(&mut rng, &ops);
            dga.tell(&mut rng, &ops, &b.clone(), &f(&b));
            let s = solo.ask(&ops);
            solo.tell(&s.clone(), &f(&s));
        }
        assert_eq!(dga.demes[1].population(), solo.population());
    }
}
