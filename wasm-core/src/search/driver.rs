//! The driver: the bookkeeping every algorithm shares, so each algorithm file holds only
//! its own logic.
//!
//! It owns the run's [`Rng`] (`Rng::new(seed)`), counts evaluations against the budget
//! exactly (the last batch is cut so that exactly `budget` evaluations happen), records
//! the best-so-far fitness after every evaluation, counts invalid evaluations and keeps
//! the best genome.
//!
//! It is steppable from outside, so a coordinator can farm a batch out to workers:
//! ```text
//! while let Some(batch) = driver.next_batch(&ops) {
//!     let fitness = evaluate_rows_anywhere(batch);   // collected by row index
//!     driver.report(&ops, &fitness)?;
//! }
//! ```
//! Results depend only on the algorithm, the seed and the fitness *values* in row order,
//! never on how the rows of a batch were split among workers or in which order they
//! finished.

use super::archive::{Archive, Grid};
use super::{Batch, Operators, Search};
use crate::fitness::DESCRIPTOR_COUNT;
use crate::math::{hash_bits, same_bits};
use crate::rng::Rng;

/// The outcome of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunResult {
    /// Best-so-far fitness after each evaluation; `curve[i]` is the best of evaluations
    /// `0..=i`, −∞ while none was valid. Length = evaluations done (= budget when done).
    pub curve: Vec<f64>,
    /// Best fitness found (−∞ if no evaluation was valid).
    pub best_fitness: f64,
    /// The genome that scored `best_fitness` first; empty if no evaluation was valid.
    pub best_genome: Vec<f64>,
    /// Number of invalid evaluations (non-finite fitness).
    pub invalid: usize,
}

impl RunResult {
    /// Best-so-far at every `every` evaluations (see [`checkpoints`]).
    pub fn checkpoints(&self, every: usize) -> Vec<Checkpoint> {
        checkpoints(&self.curve, every)
    }
}

/// The best-so-far fitness after a given number of evaluations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Checkpoint {
    /// Evaluations done (1-based count).
    pub evaluations: usize,
    /// Best-so-far fitness after them.
    pub best: f64,
}

/// Best-so-far at fixed evaluation counts: after `every`, `2·every`, … evaluations, plus
/// the end of the curve when its length is not a multiple of `every`. Empty for an empty
/// curve or `every == 0`. Curves of runs with the same budget give the same counts, so
/// checkpoints of several runs can be averaged index by index.
pub fn checkpoints(curve: &[f64], every: usize) -> Vec<Checkpoint> {
    if every == 0 {
        return Vec::new();
    }
    let mut out: Vec<Checkpoint> =
        (every..=curve.len()).step_by(every).map(|n| Checkpoint { evaluations: n, best: curve[n - 1] }).collect();
    if !curve.is_empty() && !curve.len().is_multiple_of(every) {
        out.push(Checkpoint { evaluations: curve.len(), best: curve[curve.len() - 1] });
    }
    out
}

/// The rows that shard `shard` of `shards` evaluates in a [`Driver::climb`] of a round
/// asked with `asked` rows and cut to `rows` by the budget: a contiguous share of the
/// asked rows (a row's lineage stays on one shard), the shards in order.
pub fn shard_rows(asked: usize, rows: usize, shard: usize, shards: usize) -> core::ops::Range<usize> {
    (asked * shard / shards).min(rows)..(asked * (shard + 1) / shards).min(rows)
}

/// A row of this shard of the round after `batch`, asked of a copy of the search told
/// `told` (−∞ for the rows not yet `known`): the first whose row in `batch` is known,
/// so that its lineage is likely to be the same in the real next round.
#[allow(clippy::too_many_arguments)]
fn early_row(
    ops: &dyn Operators,
    search: &dyn Search,
    rng: &Rng,
    batch: &Batch,
    told: &[f64],
    known: &[bool],
    shard: usize,
    shards: usize,
) -> Option<(usize, Vec<f64>)> {
    let (mut search, mut rng) = (search.clone_box(), rng.clone());
    search.tell(&mut rng, ops, batch, told);
    let next = search.ask(&mut rng, ops);
    let i = shard_rows(next.len(), next.len(), shard, shards).find(|&i| known.get(i) == Some(&true))?;
    Some((i, next.row(i).to_vec()))
}

/// What [`Driver::climb`] evaluated.
#[derive(Clone, Debug, PartialEq)]
pub struct Climb {
    /// Rounds looked ahead (the same on every shard of the same climb).
    pub rounds: usize,
    /// Fitness of the shard's rows, round after round (−∞ = invalid).
    pub fitness: Vec<f64>,
}

/// A climb remembered until its replay, to check that the replay asks the same rows.
#[derive(Clone, Copy, Debug)]
struct Climbed {
    shard: usize,
    shards: usize,
    rounds: usize,
    hash: u64,
}

/// Where the hash of a climb's rows ([`hash_bits`]) starts.
const HASH_START: u64 = 0xcbf2_9ce4_8422_2325;

/// Runs one [`Search`] against an evaluation budget.
pub struct Driver {
    search: Box<dyn Search>,
    rng: Rng,
    dim: usize,
    budget: usize,
    curve: Vec<f64>,
    best_fitness: f64,
    best_genome: Vec<f64>,
    /// Evaluations done when the best was found (it was the `best_at`-th), 0 before.
    best_at: usize,
    invalid: usize,
    /// The batch handed out by `next_batch` and not yet reported.
    pending: Option<Batch>,
    /// True when `pending` was cut short by the budget (it is then never told).
    pending_cut: bool,
    /// Rows `pending` had as the search asked it, before any cut.
    pending_asked: usize,
    /// The last climb, until it is replayed.
    climbed: Option<Climbed>,
    /// Every evaluation mapped on a behaviour grid, for a run that maps behaviours.
    archive: Option<Archive>,
}

impl Driver {
    /// A driver for `search` on genomes of `dim` genes, stopping after exactly `budget`
    /// evaluations. The run's random stream is `Rng::new(seed)`; `search.start(seed)` is
    /// called here so algorithms with sub-streams (dga's demes) derive them from `seed`.
    pub fn new(mut search: Box<dyn Search>, dim: usize, budget: usize, seed: u64) -> Self {
        search.start(seed);
        Driver {
            search,
            rng: Rng::new(seed),
            dim,
            budget,
            curve: Vec::with_capacity(budget),
            best_fitness: f64::NEG_INFINITY,
            best_genome: Vec::new(),
            best_at: 0,
            invalid: 0,
            pending: None,
            pending_cut: false,
            pending_asked: 0,
            climbed: None,
            archive: None,
        }
    }

    /// A driver that also maps every evaluation on `grid` (validated by the caller): each
    /// one is then reported with its behaviour descriptors
    /// ([`report_described`](Self::report_described)) and [`archive`](Self::archive) holds
    /// the best motion of every cell, whatever the search.
    pub fn mapping(search: Box<dyn Search>, dim: usize, budget: usize, seed: u64, grid: Grid) -> Self {
        let mut d = Driver::new(search, dim, budget, seed);
        d.archive = Some(Archive::new(grid));
        d
    }

    /// Whether every evaluation must come with its descriptors: the run maps behaviours or
    /// the search needs them ([`Search::descriptor_count`]).
    pub fn describes(&self) -> bool {
        self.archive.is_some() || self.search.descriptor_count() > 0
    }

    /// Values per evaluation in a flat report: the fitness, then the descriptors when
    /// [`describes`](Self::describes).
    pub fn outcome_stride(&self) -> usize {
        if self.describes() {
            1 + DESCRIPTOR_COUNT
        } else {
            1
        }
    }

    /// The map of every evaluation so far, for a run that maps behaviours.
    pub fn archive(&self) -> Option<&Archive> {
        self.archive.as_ref()
    }

    /// The next rows to evaluate, or `None` when the budget is spent. Asking again before
    /// reporting returns the same batch (the search is not asked twice). The last batch
    /// holds only as many rows as the budget still allows.
    ///
    /// # Panics
    /// If the search returns an empty batch or rows of the wrong length: both are bugs
    /// in the algorithm or a mismatch between `dim` and the operators, never caused by a
    /// genome or a fitness value.
    pub fn next_batch(&mut self, ops: &dyn Operators) -> Option<&Batch> {
        if self.pending.is_none() {
            let remaining = self.budget - self.curve.len();
            if remaining == 0 {
                return None;
            }
            let mut batch = self.search.ask(&mut self.rng, ops);
            assert_eq!(batch.dim, self.dim, "search produced rows of {} genes, driver expects {}", batch.dim, self.dim);
            assert!(!batch.is_empty(), "search produced an empty batch");
            assert_eq!(batch.genes.len(), batch.len() * batch.dim, "ragged batch");
            self.pending_asked = batch.len();
            self.pending_cut = batch.len() > remaining;
            if self.pending_cut {
                batch.truncate(remaining);
            }
            self.pending = Some(batch);
        }
        self.pending.as_ref()
    }

    /// Report the fitness of the pending batch, one value per row in row order. Any
    /// non-finite value (−∞, NaN, +∞) counts as an invalid evaluation and is passed to
    /// the search as −∞. A run that [`describes`](Self::describes) reports with
    /// [`report_described`](Self::report_described) instead.
    pub fn report(&mut self, ops: &dyn Operators, fitness: &[f64]) -> Result<(), String> {
        if self.describes() {
            return Err("report: this run maps behaviours; report every evaluation's descriptors too".into());
        }
        self.report_rows(ops, fitness, None)
    }

    /// [`report`](Self::report) with the rows' behaviour descriptors
    /// ([`DESCRIPTOR_COUNT`] per row, row after row).
    pub fn report_described(
        &mut self,
        ops: &dyn Operators,
        fitness: &[f64],
        descriptors: &[f64],
    ) -> Result<(), String> {
        if descriptors.len() != fitness.len() * DESCRIPTOR_COUNT {
            return Err(format!(
                "report: {} descriptor values for {} rows ({DESCRIPTOR_COUNT} per row)",
                descriptors.len(),
                fitness.len()
            ));
        }
        self.report_rows(ops, fitness, Some(descriptors))
    }

    /// Report the pending batch from flat outcomes: [`outcome_stride`](Self::outcome_stride)
    /// values per row, the fitness first.
    pub fn report_outcomes(&mut self, ops: &dyn Operators, outcomes: &[f64]) -> Result<(), String> {
        let stride = self.outcome_stride();
        if !outcomes.len().is_multiple_of(stride) {
            return Err(format!("report: {} values are not rows of {stride}", outcomes.len()));
        }
        if stride == 1 {
            return self.report_rows(ops, outcomes, None);
        }
        let fitness: Vec<f64> = outcomes.chunks_exact(stride).map(|r| r[0]).collect();
        let descriptors: Vec<f64> = outcomes.chunks_exact(stride).flat_map(|r| r[1..].iter().copied()).collect();
        self.report_rows(ops, &fitness, Some(&descriptors))
    }

    fn report_rows(&mut self, ops: &dyn Operators, fitness: &[f64], descriptors: Option<&[f64]>) -> Result<(), String> {
        let batch = self.pending.take().ok_or("report without a pending batch (call next_batch first)")?;
        if fitness.len() != batch.len() {
            let msg = format!("report: {} fitness values for a batch of {} rows", fitness.len(), batch.len());
            self.pending = Some(batch);
            return Err(msg);
        }
        let clean: Vec<f64> = fitness.iter().map(|&f| if f.is_finite() { f } else { f64::NEG_INFINITY }).collect();
        for (i, &f) in clean.iter().enumerate() {
            if f == f64::NEG_INFINITY {
                self.invalid += 1;
            } else if f > self.best_fitness {
                self.best_fitness = f;
                self.best_genome.clear();
                self.best_genome.extend_from_slice(batch.row(i));
                self.best_at = self.curve.len() + 1;
            }
            self.curve.push(self.best_fitness);
            if let (Some(archive), Some(d)) = (self.archive.as_mut(), descriptors) {
                archive.offer(batch.row(i), f, &d[i * DESCRIPTOR_COUNT..(i + 1) * DESCRIPTOR_COUNT], self.curve.len());
            }
        }
        // A batch cut by the budget ends the run; the search never sees a partial batch.
        if !self.pending_cut {
            match descriptors {
                Some(d) => self.search.tell_described(&mut self.rng, ops, &batch, &clean, d),
                None => self.search.tell(&mut self.rng, ops, &batch, &clean),
            }
        }
        self.pending_cut = false;
        Ok(())
    }

    /// Run to the end, evaluating one genome at a time with `evaluate`, which writes the
    /// genome's [`DESCRIPTOR_COUNT`] descriptors into its second argument and returns the
    /// fitness (for a run that [`describes`](Self::describes)).
    pub fn run_described(&mut self, ops: &dyn Operators, evaluate: &mut dyn FnMut(&[f64], &mut [f64]) -> f64) {
        while let Some(batch) = self.next_batch(ops) {
            let mut descriptors = vec![0.0; batch.len() * DESCRIPTOR_COUNT];
            let fitness: Vec<f64> =
                batch.rows().zip(descriptors.chunks_exact_mut(DESCRIPTOR_COUNT)).map(|(g, d)| evaluate(g, d)).collect();
            self.report_described(ops, &fitness, &descriptors).expect("one value per row by construction");
        }
    }

    /// Run to the end, evaluating whole batches with `evaluate` (one value per row, in
    /// order). Errors if `evaluate` returns the wrong number of values.
    pub fn run(&mut self, ops: &dyn Operators, evaluate: &mut dyn FnMut(&Batch) -> Vec<f64>) -> Result<(), String> {
        while let Some(batch) = self.next_batch(ops) {
            let fitness = evaluate(batch);
            self.report(ops, &fitness)?;
        }
        Ok(())
    }

    /// Run to the end, evaluating one genome at a time. For a run that
    /// [`describes`](Self::describes), the objective has no behaviour: every descriptor is
    /// NaN and nothing is mapped (use [`run_described`](Self::run_described)).
    pub fn run_each(&mut self, ops: &dyn Operators, evaluate: &mut dyn FnMut(&[f64]) -> f64) {
        while let Some(batch) = self.next_batch(ops) {
            let fitness: Vec<f64> = batch.rows().map(&mut *evaluate).collect();
            let unknown = self.describes().then(|| vec![f64::NAN; fitness.len() * DESCRIPTOR_COUNT]);
            self.report_rows(ops, &fitness, unknown.as_deref()).expect("one value per row by construction");
        }
    }

    /// Feed `outcomes` (every evaluation from here on, in order; [`outcome_stride`]
    /// values each, the fitness first) batch by batch, as if it had been evaluated here:
    /// the driver is then exactly where the run that produced it was. The values must end
    /// at a batch boundary.
    ///
    /// [`outcome_stride`]: Self::outcome_stride
    pub fn replay(&mut self, ops: &dyn Operators, outcomes: &[f64]) -> Result<(), String> {
        let stride = self.outcome_stride();
        let mut at = 0;
        while at < outcomes.len() {
            let Some(batch) = self.next_batch(ops) else { break };
            let values = batch.len() * stride;
            if at + values > outcomes.len() {
                break;
            }
            self.report_outcomes(ops, &outcomes[at..at + values])?;
            at += values;
        }
        if at != outcomes.len() {
            return Err(format!("replay: {} values do not end at a batch boundary (stopped at {at})", outcomes.len()));
        }
        Ok(())
    }

    /// Whether the search's genomes may move as ones evaluated before ([`Search::recalls`]).
    pub fn recalls(&self) -> bool {
        self.search.recalls()
    }

    /// The search's lineage-independent rounds ahead ([`Search::independent_rounds`]; 0
    /// once the budget is spent).
    pub fn independent_rounds(&self) -> usize {
        // A climb reports fitness only; a run that describes its evaluations is not climbed.
        if self.is_done() || self.describes() {
            0
        } else {
            self.search.independent_rounds()
        }
    }

    /// Look ahead over up to `max_rounds` of the search's lineage-independent rounds
    /// ([`Search::independent_rounds`]) and evaluate only this shard's rows of each
    /// ([`shard_rows`] of the round, as the budget cuts it), on a copy of the search that
    /// is told −∞ for the other rows. The driver itself does not move: bring it there with
    /// [`replay_climbed`](Self::replay_climbed) and every shard's fitness. Every shard of
    /// a run, climbing from the same point with the same `max_rounds`, looks ahead over
    /// the same rows, so the run is the same whatever the number of shards.
    pub fn climb(
        &mut self,
        ops: &dyn Operators,
        shard: usize,
        shards: usize,
        max_rounds: usize,
        evaluate: &mut dyn FnMut(&[f64]) -> f64,
    ) -> Result<Climb, String> {
        self.climb_rows(ops, shard, shards, max_rounds, true, &mut |rows| rows.iter().map(|g| evaluate(g)).collect())
    }

    /// [`climb`](Self::climb) that hands `evaluate` this shard's rows a few at a time (one
    /// fitness per row, in order), so that they can be evaluated together, two by two in
    /// lanes: with `pair`, a round with an odd number of rows left is topped up with a row
    /// of the next round, asked of a copy told −∞ for the rows not yet known. That row
    /// counts only if the next round, asked once the round is known, has the same genes in
    /// it (the row of a lineage whose last fitness was already known); otherwise it is
    /// evaluated again. Pairing pays where every row is simulated; where most are recalled
    /// (docs/physics.md §10) the extra ask costs more than the lanes give. The fitness, and
    /// the rows climbed, are those of one round at a time.
    pub fn climb_rows(
        &mut self,
        ops: &dyn Operators,
        shard: usize,
        shards: usize,
        max_rounds: usize,
        pair: bool,
        evaluate: &mut dyn FnMut(&[&[f64]]) -> Vec<f64>,
    ) -> Result<Climb, String> {
        if self.pending.is_some() {
            return Err("climb: a batch is handed out and not reported".into());
        }
        if shard >= shards {
            return Err(format!("climb: shard {shard} of {shards}"));
        }
        let ahead = if self.describes() { 0 } else { self.search.independent_rounds().min(max_rounds) };
        if ahead == 0 {
            return Err("climb: this algorithm couples its rows every round; it cannot be climbed".into());
        }
        let mut search = self.search.clone_box();
        let mut rng = self.rng.clone();
        let mut remaining = self.budget - self.curve.len();
        let (mut rounds, mut fitness, mut hash) = (0, Vec::new(), HASH_START);
        // A row of this round evaluated with the last round: (row, genes, fitness).
        let mut early: Option<(usize, Vec<f64>, f64)> = None;
        while rounds < ahead && remaining > 0 {
            let mut batch = search.ask(&mut rng, ops);
            let asked = batch.len();
            let cut = batch.len() > remaining;
            if cut {
                batch.truncate(remaining);
            }
            let mut told = vec![f64::NEG_INFINITY; batch.len()];
            let mine = shard_rows(asked, batch.len(), shard, shards);
            let mut known = vec![false; batch.len()];
            if let Some((i, genes, f)) = early.take() {
                if i < batch.len() && same_bits(batch.row(i), &genes) {
                    (told[i], known[i]) = (f, true);
                }
            }
            // The next round exists whole within the look-ahead and the budget.
            let next_round = !cut && rounds + 1 < ahead && remaining >= 2 * batch.len();
            loop {
                let todo: Vec<usize> = mine.clone().filter(|&i| !known[i]).collect();
                if todo.is_empty() {
                    break;
                }
                let mut take = todo.len();
                let mut extra = None;
                if pair && take % 2 == 1 && next_round {
                    if mine.clone().any(|i| known[i]) {
                        extra = early_row(ops, &*search, &rng, &batch, &told, &known, shard, shards);
                    }
                    if extra.is_none() && take > 1 {
                        take -= 1; // the last row waits for a partner from the next round
                    }
                }
                let mut rows: Vec<&[f64]> = todo[..take].iter().map(|&i| batch.row(i)).collect();
                if let Some((_, genes)) = &extra {
                    rows.push(genes);
                }
                let values = evaluate(&rows);
                if values.len() != rows.len() {
                    return Err(format!("climb: {} values for {} rows", values.len(), rows.len()));
                }
                let finite = |f: f64| if f.is_finite() { f } else { f64::NEG_INFINITY };
                for (&i, &f) in todo[..take].iter().zip(&values) {
                    (told[i], known[i]) = (finite(f), true);
                }
                if let Some((i, genes)) = extra {
                    early = Some((i, genes, finite(values[take])));
                }
            }
            for i in mine {
                fitness.push(told[i]);
                hash = hash_bits(hash, batch.row(i));
            }
            remaining -= batch.len();
            rounds += 1;
            if !cut {
                search.tell(&mut rng, ops, &batch, &told);
            }
        }
        self.climbed = Some(Climbed { shard, shards, rounds, hash });
        Ok(Climb { rounds, fitness })
    }

    /// Replay the `rounds` rounds of a climb with `parts[s]`, shard s's
    /// [`Climb::fitness`], for every shard: the driver then stands where the run would
    /// after evaluating those rounds here. Returns their fitness in evaluation order.
    /// Fails if the parts do not fit the rounds, or if this driver's own climb evaluated
    /// other rows than the replay asks (an operator whose draws depend on genome values).
    pub fn replay_climbed(&mut self, ops: &dyn Operators, rounds: usize, parts: &[&[f64]]) -> Result<Vec<f64>, String> {
        if self.pending.is_some() {
            return Err("replay: a batch is handed out and not reported".into());
        }
        let shards = parts.len();
        let own = self.climbed.take().filter(|c| c.shards == shards && c.rounds == rounds);
        let mut cursor = vec![0usize; shards];
        let mut ordered = Vec::new();
        let mut hash = HASH_START;
        for round in 0..rounds {
            if self.next_batch(ops).is_none() {
                return Err(format!("replay: the budget ended at round {round} of {rounds}"));
            }
            let (batch, asked) = (self.pending.as_ref().expect("just asked"), self.pending_asked);
            let rows = batch.len();
            let mut fitness = Vec::with_capacity(rows);
            for (s, part) in parts.iter().enumerate() {
                let share = shard_rows(asked, rows, s, shards);
                let (a, b) = (cursor[s], cursor[s] + share.len());
                let values = part.get(a..b).ok_or_else(|| format!("replay: shard {s} sent too few values"))?;
                fitness.extend_from_slice(values);
                cursor[s] = b;
                if own.is_some_and(|c| c.shard == s) {
                    for i in share {
                        hash = hash_bits(hash, batch.row(i));
                    }
                }
            }
            self.report(ops, &fitness)?;
            ordered.extend_from_slice(&fitness);
        }
        if let Some(s) = (0..shards).find(|&s| cursor[s] != parts[s].len()) {
            return Err(format!("replay: shard {s} sent {} values for {} rows", parts[s].len(), cursor[s]));
        }
        if own.is_some_and(|c| c.hash != hash) {
            return Err("replay: the rows differ from those climbed (the lineages are not independent)".into());
        }
        Ok(ordered)
    }

    /// True when the budget is spent.
    pub fn is_done(&self) -> bool {
        self.curve.len() == self.budget
    }

    /// Evaluations done so far.
    pub fn evaluations(&self) -> usize {
        self.curve.len()
    }

    /// The evaluation budget.
    pub fn budget(&self) -> usize {
        self.budget
    }

    /// Genes per genome.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Best-so-far after each evaluation done so far.
    pub fn curve(&self) -> &[f64] {
        &self.curve
    }

    /// Best fitness so far (−∞ while no evaluation was valid).
    pub fn best_fitness(&self) -> f64 {
        self.best_fitness
    }

    /// Which evaluation found the best (1-based: the evaluations done when it was found);
    /// 0 while nothing valid was found.
    pub fn best_at(&self) -> usize {
        self.best_at
    }

    /// Best genome so far, if any evaluation was valid.
    pub fn best_genome(&self) -> Option<&[f64]> {
        if self.best_fitness == f64::NEG_INFINITY {
            None
        } else {
            Some(&self.best_genome)
        }
    }

    /// Invalid evaluations so far.
    pub fn invalid(&self) -> usize {
        self.invalid
    }

    /// Best-so-far at every `every` evaluations done so far (see [`checkpoints`]).
    pub fn checkpoints(&self, every: usize) -> Vec<Checkpoint> {
        checkpoints(&self.curve, every)
    }

    /// A snapshot of the results so far.
    pub fn result(&self) -> RunResult {
        RunResult {
            curve: self.curve.clone(),
            best_fitness: self.best_fitness,
            best_genome: self.best_genome.clone(),
            invalid: self.invalid,
        }
    }

    /// The results, consuming the driver.
    pub fn into_result(self) -> RunResult {
        RunResult {
            curve: self.curve,
            best_fitness: self.best_fitness,
            best_genome: self.best_genome,
            invalid: self.invalid,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Asks for batches of `size` numbered rows and records what it is told.
    #[derive(Clone)]
    struct Counter {
        size: usize,
        next: f64,
        told: std::rc::Rc<std::cell::RefCell<Vec<usize>>>,
    }

    impl Search for Counter {
        fn ask(&mut self, _rng: &mut Rng, _ops: &dyn Operators) -> Batch {
            let mut b = Batch::new(1);
            for _ in 0..self.size {
                b.push(&[self.next]);
                self.next += 1.0;
            }
            b
        }
        fn tell(&mut self, _rng: &mut Rng, _ops: &dyn Operators, batch: &Batch, fitness: &[f64]) {
            assert_eq!(batch.len(), fitness.len());
            self.told.borrow_mut().push(batch.len());
        }
    }

    struct NoOps;
    impl Operators for NoOps {
        fn dim(&self) -> usize {
            1
        }
        fn init(&self, _: &mut Rng, _: &mut [f64]) {}
        fn mutate(&self, _: &mut Rng, _: &mut [f64]) {}
        fn crossover(&self, _: &mut Rng, _: &mut [f64], _: &mut [f64]) {}
        fn bounds(&self, _: usize) -> (f64, f64) {
            (0.0, 1.0)
        }
        fn repair(&self, _: &mut [f64]) {}
    }

    fn counter(size: usize) -> (Box<dyn Search>, std::rc::Rc<std::cell::RefCell<Vec<usize>>>) {
        let told = std::rc::Rc::new(std::cell::RefCell::new(Vec::new()));
        (Box::new(Counter { size, next: 0.0, told: told.clone() }), told)
    }

    #[test]
    fn last_batch_is_cut_and_never_told() {
        let (s, told) = counter(4);
        let mut d = Driver::new(s, 1, 10, 0);
        let mut sizes = Vec::new();
        d.run(&NoOps, &mut |b| {
            sizes.push(b.len());
            b.rows().map(|r| r[0]).collect()
        })
        .unwrap();
        assert_eq!(sizes, vec![4, 4, 2]);
        assert_eq!(*told.borrow(), vec![4, 4]);
        assert_eq!(d.curve().len(), 10);
        assert!(d.next_batch(&NoOps).is_none());
        assert_eq!(d.best_fitness(), 9.0);
        assert_eq!(d.best_genome(), Some(&[9.0][..]));
    }

    #[test]
    fn invalid_values_are_counted_and_never_best() {
        let (s, _) = counter(3);
        let mut d = Driver::new(s, 1, 6, 0);
        let vals = [[f64::NEG_INFINITY, f64::NAN, 2.0], [f64::INFINITY, 1.0, f64::NEG_INFINITY]];
        let mut k = 0;
        d.run(&NoOps, &mut |_| {
            k += 1;
            vals[k - 1].to_vec()
        })
        .unwrap();
        assert_eq!(d.invalid(), 4);
        assert_eq!(d.curve(), &[f64::NEG_INFINITY, f64::NEG_INFINITY, 2.0, 2.0, 2.0, 2.0]);
        assert_eq!(d.best_genome(), Some(&[2.0][..]));
    }

    #[test]
    fn stepping_errors_are_reported_not_panicked() {
        let (s, _) = counter(2);
        let mut d = Driver::new(s, 1, 5, 0);
        assert!(d.report(&NoOps, &[1.0, 2.0]).is_err(), "report before next_batch");
        let first = d.next_batch(&NoOps).unwrap().clone();
        // Asking again without reporting hands out the same rows.
        assert_eq!(d.next_batch(&NoOps).unwrap(), &first);
        assert!(d.report(&NoOps, &[1.0]).is_err(), "wrong length");
        assert!(d.report(&NoOps, &[1.0, 2.0]).is_ok(), "the batch is still pending after an error");
        assert_eq!(d.evaluations(), 2);
    }

    #[test]
    fn zero_budget_never_asks() {
        let (s, told) = counter(2);
        let mut d = Driver::new(s, 1, 0, 0);
        assert!(d.next_batch(&NoOps).is_none());
        assert!(d.is_done());
        let r = d.into_result();
        assert!(r.curve.is_empty() && r.best_genome.is_empty() && r.best_fitness == f64::NEG_INFINITY);
        assert!(told.borrow().is_empty());
    }

    #[test]
    fn checkpoint_counts() {
        let curve: Vec<f64> = (0..250).map(|i| i as f64).collect();
        let c = checkpoints(&curve, 100);
        assert_eq!(
            c,
            vec![
                Checkpoint { evaluations: 100, best: 99.0 },
                Checkpoint { evaluations: 200, best: 199.0 },
                Checkpoint { evaluations: 250, best: 249.0 },
            ]
        );
        assert_eq!(checkpoints(&curve[..200], 100).len(), 2);
        assert!(checkpoints(&curve, 0).is_empty());
        assert!(checkpoints(&[], 10).is_empty());
    }
}
