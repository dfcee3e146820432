//! One dga run split over workers: each worker holds some of the run's demes in a
//! [`DemeGroup`] and steps them epoch by epoch; a coordinator routes the migrants
//! between epochs and assembles the global curve. The result is bit-identical to the
//! same RunSpec run by [`super::Run`] (a [`crate::search::dga::Dga`] under a driver),
//! whatever the split (see the module docs of [`crate::search::dga`]).
//!
//! Protocol (every worker, in lock step):
//! 1. `DemeGroup::new(spec, owned_demes)`.
//! 2. Repeat until [`DemeGroup::done`]: `epoch()` — the first call evaluates the initial
//!    populations, later calls run `migration_interval` rounds — returns the evaluations
//!    as `(global index, fitness)` pairs; then [`DemeGroup::take_migrants`]; the
//!    coordinator concatenates the migrants of *all* demes in deme index order and hands
//!    the whole list to every group's [`DemeGroup::receive`], which keeps its own demes'
//!    share ([`route_migrants`]).
//! 3. The run's fitness sequence is the pairs put in global order; cut at the budget.
//!
//! A deme whose next row's global index is at or past the budget stops (the last round
//! of a [`super::Run`] is cut the same way and never told).

use super::RunSpec;
use crate::recall::Recall;
use crate::scenario::Scenario;
use crate::search::dga::{route_migrants, Deme, DgaParams, Migrant, DEFAULT_MIGRATION_INTERVAL};
use crate::search::select::DEFAULT_SELECTION_PRESSURE;
use crate::search::{AlgorithmId, Batch, Operators};

/// The dga parameters of a spec (validated like [`crate::search::AlgorithmSpec::build`]).
pub fn dga_params(spec: &RunSpec, dim: usize) -> Result<DgaParams, String> {
    let a = spec.algorithm.spec()?;
    if a.algorithm != AlgorithmId::Dga {
        return Err(format!("demes: the algorithm is {}, not dga", a.algorithm.as_str()));
    }
    a.validate(dim)?;
    Ok(DgaParams {
        demes: a.demes.unwrap_or(1),
        population: a.population.unwrap_or(1),
        mutation_rate: a.mutation_rate.unwrap_or(0.0),
        crossover_rate: a.crossover_rate.unwrap_or(0.0),
        selection_pressure: a.selection_pressure.unwrap_or(DEFAULT_SELECTION_PRESSURE),
        migration_rate: a.migration_rate.unwrap_or(0.0),
        migration_interval: a.migration_interval.unwrap_or(DEFAULT_MIGRATION_INTERVAL),
    })
}

/// Some demes of one dga run, with the scenario to evaluate their rows.
pub struct DemeGroup {
    scenario: Scenario,
    params: DgaParams,
    budget: usize,
    demes: Vec<Deme>,
    /// Demes that reached the budget.
    stopped: Vec<bool>,
    started: bool,
    best_fitness: f64,
    best_index: usize,
    best_genome: Vec<f64>,
    recall: Recall,
}

/// Evaluations of one epoch: `(global index, fitness)`, fitness −∞ when invalid.
pub type Evaluated = Vec<(usize, f64)>;

impl DemeGroup {
    /// The demes `owned` (indices < the spec's deme count, no duplicates) of the dga run
    /// `spec`.
    pub fn new(spec: &RunSpec, owned: &[usize]) -> Result<DemeGroup, String> {
        if spec.budget == 0 || spec.budget > super::MAX_BUDGET {
            return Err(format!("budget {} is out of range: use 1 to {} evaluations", spec.budget, super::MAX_BUDGET));
        }
        let mut scenario = Scenario::new(spec.config.clone()).map_err(|e| e.to_string())?;
        if let Some(p) = spec.algorithm.spec()?.dont_care {
            scenario.set_dont_care(p);
        }
        let params = dga_params(spec, scenario.ops().dim())?;
        let mut seen = vec![false; params.demes];
        for &d in owned {
            if d >= params.demes || seen[d] {
                return Err(format!("demes: deme {d} is out of range or listed twice (the run has {})", params.demes));
            }
            seen[d] = true;
        }
        let demes = owned.iter().map(|&d| Deme::new(d, &params, spec.seed)).collect::<Vec<_>>();
        Ok(DemeGroup {
            scenario,
            stopped: vec![false; demes.len()],
            demes,
            params,
            budget: spec.budget,
            started: false,
            best_fitness: f64::NEG_INFINITY,
            best_index: usize::MAX,
            best_genome: Vec::new(),
            recall: Recall::new(),
        })
    }

    /// The run's dga parameters.
    pub fn params(&self) -> &DgaParams {
        &self.params
    }

    /// Genes per genome.
    pub fn dim(&self) -> usize {
        self.scenario.ops().dim()
    }

    /// True when every owned deme has reached the budget.
    pub fn done(&self) -> bool {
        self.stopped.iter().all(|&s| s)
    }

    /// One step of every running deme (ask, evaluate, tell); false when it stopped.
    fn step_deme(&mut self, k: usize, out: &mut Evaluated) -> bool {
        if self.stopped[k] {
            return false;
        }
        let ops = self.scenario.ops().clone();
        let deme = &mut self.demes[k];
        let batch = deme.ask(&ops);
        let first = deme.evaluations();
        let mut fitness = Vec::with_capacity(batch.len());
        let mut cut = false;
        // The rows within the budget, evaluated together in lanes.
        let index = |r: usize| self.params.evaluation_index(deme.index(), first + r);
        let rows: Vec<&[f64]> =
            batch.rows().enumerate().filter(|&(r, _)| index(r) < self.budget).map(|(_, g)| g).collect();
        let mut evaluated = self.recall.evaluate_batch(&self.scenario, &rows, false).into_iter().map(|e| e.0);
        for (r, genes) in batch.rows().enumerate() {
            let index = index(r);
            if index >= self.budget {
                cut = true;
                continue;
            }
            let f = evaluated.next().expect("one evaluation per row within the budget").fitness;
            let f = if f.is_finite() { f } else { f64::NEG_INFINITY };
            if f > self.best_fitness || (f == self.best_fitness && f != f64::NEG_INFINITY && index < self.best_index) {
                self.best_fitness = f;
                self.best_index = index;
                self.best_genome.clear();
                self.best_genome.extend_from_slice(genes);
            }
            fitness.push(f);
            out.push((index, f));
        }
        if cut {
            // Like the driver's cut batch: evaluated as far as the budget allows, never told.
            self.stopped[k] = true;
            return false;
        }
        deme.tell(&Batch { dim: batch.dim, genes: batch.genes }, &fitness);
        // Past the budget after this step: the next row's index tells.
        let next = self.params.evaluation_index(deme.index(), deme.evaluations());
        if next >= self.budget {
            self.stopped[k] = true;
        }
        true
    }

    /// The initial populations (first call) or `migration_interval` rounds of every
    /// running deme. Returns the evaluations in the order they were done.
    pub fn epoch(&mut self) -> Evaluated {
        let mut out = Vec::new();
        let rounds = if self.started { self.params.migration_interval } else { 1 };
        self.started = true;
        for _ in 0..rounds {
            for k in 0..self.demes.len() {
                self.step_deme(k, &mut out);
            }
        }
        out
    }

    /// The migrants the owned demes emitted since the last call, in deme index order
    /// (the order of `owned`; pass `owned` sorted for the global order).
    pub fn take_migrants(&mut self) -> Vec<Migrant> {
        let mut order: Vec<usize> = (0..self.demes.len()).collect();
        order.sort_by_key(|&k| self.demes[k].index());
        order.into_iter().flat_map(|k| self.demes[k].take_migrants()).collect()
    }

    /// All migrants of the epoch (every deme's `take_migrants`, in deme index order);
    /// the owned demes' share is routed to them with [`route_migrants`].
    pub fn receive(&mut self, all: Vec<Migrant>) {
        let mut routed = route_migrants(all, self.params.demes);
        for deme in &mut self.demes {
            let inbound = std::mem::take(&mut routed[deme.index()]);
            deme.receive(inbound);
        }
    }

    /// Best fitness among this group's evaluations, its global index (usize::MAX if
    /// none was valid) and genome (first in global order among equals).
    pub fn best(&self) -> (f64, usize, &[f64]) {
        (self.best_fitness, self.best_index, &self.best_genome)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::{Algorithm, Run};
    use crate::scenario::Config;

    fn short_config() -> Config {
        let mut c = Config::default_problem();
        c.physics.duration = 1.0;
        c
    }

    fn spec(preset: &str, budget: usize, seed: u64) -> RunSpec {
        RunSpec {
            config: short_config(),
            algorithm: Algorithm::Preset { preset: preset.into() },
            budget,
            seed,
            grid: None,
        }
    }

    /// Runs the demes split into `groups`, the way a coordinator does.
    fn split_run(spec: &RunSpec, groups: &[Vec<usize>]) -> (Vec<f64>, f64, Vec<f64>) {
        let mut gs: Vec<DemeGroup> = groups.iter().map(|g| DemeGroup::new(spec, g).unwrap()).collect();
        let mut fitness = vec![f64::NAN; spec.budget];
        while !gs.iter().all(DemeGroup::done) {
            for g in &mut gs {
                for (i, f) in g.epoch() {
                    assert!(fitness[i].is_nan(), "index {i} twice");
                    fitness[i] = f;
                }
            }
            let mut all: Vec<Migrant> = gs.iter_mut().flat_map(DemeGroup::take_migrants).collect();
            all.sort_by_key(|m| m.from); // stable: emission order kept within a deme
            for g in &mut gs {
                g.receive(all.clone());
            }
        }
        let mut best = f64::NEG_INFINITY;
        let curve = fitness
            .iter()
            .map(|&f| {
                assert!(!f.is_nan(), "a hole in the evaluation order");
                best = best.max(f);
                best
            })
            .collect();
        let (bf, bi, bg) = gs.iter().map(DemeGroup::best).fold((f64::NEG_INFINITY, usize::MAX, &[][..]), |a, b| {
            if b.0 > a.0 || (b.0 == a.0 && b.1 < a.1) {
                b
            } else {
                a
            }
        });
        let _ = bi;
        (curve, bf, bg.to_vec())
    }

    #[test]
    fn split_demes_equal_the_single_process_run() {
        for (preset, budget) in [("DGA-1", 623), ("DGA-2", 200), ("DGA-1", 150)] {
            let s = spec(preset, budget, 7);
            let mut whole = Run::new(&s).unwrap();
            whole.step(usize::MAX);
            let r = whole.driver().result();
            for groups in [
                vec![vec![0, 1, 2, 3, 4]],
                vec![vec![0, 2, 4], vec![1, 3]],
                vec![vec![0, 4], vec![1], vec![2], vec![3]],
            ] {
                let (curve, best, genome) = split_run(&s, &groups);
                assert_eq!(curve, r.curve, "{preset} {budget} {groups:?}");
                assert_eq!(best, r.best_fitness);
                assert_eq!(genome, r.best_genome);
            }
        }
    }

    #[test]
    fn refuses_non_dga_and_bad_demes() {
        assert!(DemeGroup::new(&spec("SSGA-1", 10, 0), &[0]).err().unwrap().contains("not dga"));
        assert!(DemeGroup::new(&spec("DGA-1", 10, 0), &[5]).err().unwrap().contains("out of range"));
        assert!(DemeGroup::new(&spec("DGA-1", 0, 0), &[0]).err().unwrap().contains("budget 0"));
    }
}
