//! Experiments: one search run on one configuration, steppable so that a worker can
//! report progress between slices, or hand a batch's evaluations to other workers.

pub mod demes;

use crate::recall::Recall;
use crate::scenario::{Config, Scenario};
use crate::search::archive::Grid;
use crate::search::driver::{Climb, Driver};
use crate::search::presets::AlgorithmId;
use crate::search::presets::{preset, preset_names, AlgorithmSpec};
use crate::search::Operators;
use serde::{Deserialize, Serialize};

/// Largest budget a run accepts (evaluations); beyond it a run would take days.
pub const MAX_BUDGET: usize = 100_000_000;

/// The algorithm of a run: a named preset of the study, or explicit parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(untagged)]
pub enum Algorithm {
    /// A preset by name, e.g. `{"preset": "SPHC-1"}`.
    Preset {
        /// Preset name (case-insensitive), see [`preset_names`].
        preset: String,
    },
    /// Explicit parameters.
    Spec(AlgorithmSpec),
}

impl Algorithm {
    /// The parameters this algorithm stands for.
    pub fn spec(&self) -> Result<AlgorithmSpec, String> {
        match self {
            Algorithm::Preset { preset: name } => preset(name).ok_or_else(|| {
                format!("unknown algorithm preset '{name}'; known presets: {}", preset_names().join(", "))
            }),
            Algorithm::Spec(spec) => Ok(spec.clone()),
        }
    }
}

/// Everything a run depends on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(test, derive(ts_rs::TS), ts(optional_fields))]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct RunSpec {
    /// Figure, physics and fitness.
    pub config: Config,
    /// The search algorithm.
    pub algorithm: Algorithm,
    /// Fitness evaluations allowed.
    pub budget: usize,
    /// Seed of the run.
    pub seed: u64,
    /// A behaviour grid to map every evaluation on (MODEL.md §5.7): what MAP-Elites fills
    /// (the default grid when absent), and for any other algorithm a map of what it found.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grid: Option<Grid>,
}

/// A search run in progress.
pub struct Run {
    scenario: Scenario,
    driver: Driver,
    recall: Recall,
}

impl Run {
    /// Validate and start a run.
    pub fn new(spec: &RunSpec) -> Result<Run, String> {
        if spec.budget == 0 || spec.budget > MAX_BUDGET {
            return Err(format!("budget {} is out of range: use 1 to {MAX_BUDGET} evaluations", spec.budget));
        }
        let mut scenario = Scenario::new(spec.config.clone()).map_err(|e| e.to_string())?;
        let algorithm = spec.algorithm.spec()?;
        if let Some(p) = algorithm.dont_care {
            scenario.set_dont_care(p);
        }
        let dim = scenario.ops().dim();
        let grid = match spec.grid {
            Some(g) => Some(g),
            None if algorithm.algorithm == AlgorithmId::Mapelites => Some(Grid::default()),
            None => None,
        };
        let driver = match grid {
            Some(grid) => {
                grid.validate()?;
                Driver::mapping(algorithm.build_on(dim, grid)?, dim, spec.budget, spec.seed, grid)
            }
            None => Driver::new(algorithm.build(dim)?, dim, spec.budget, spec.seed),
        };
        let mut run = Run { driver, scenario, recall: Recall::new() };
        run.set_recall(true);
        Ok(run)
    }

    /// Parse a [`RunSpec`] from JSON and start it.
    pub fn from_json(json: &str) -> Result<Run, String> {
        let spec: RunSpec = serde_json::from_str(json).map_err(|e| format!("run: {e}"))?;
        Run::new(&spec)
    }

    /// The validated configuration.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The driver (budget, curve, best genome, invalid count).
    pub fn driver(&self) -> &Driver {
        &self.driver
    }

    /// Recall evaluations from motions already simulated (the default, where the search's
    /// genomes may move as earlier ones: [`Search::recalls`](crate::search::Search::recalls))
    /// or simulate every genome ([`Recall`]); the results are the same bits either way.
    pub fn set_recall(&mut self, on: bool) {
        self.recall.set_enabled(on && self.driver.recalls());
    }

    /// Genomes this run remembers with their motions now ([`Recall::remembered`]).
    pub fn remembered(&self) -> usize {
        self.recall.remembered()
    }

    /// Evaluations of this run recalled and simulated so far ([`Recall::counts`]).
    pub fn recall_counts(&self) -> (u64, u64) {
        self.recall.counts()
    }

    /// Evaluate up to `max_evaluations` more candidates here; returns how many were done.
    /// Stops at batch boundaries only when the budget ends, so a generation is never split
    /// across calls in a way that changes results.
    pub fn step(&mut self, max_evaluations: usize) -> usize {
        let start = self.driver.evaluations();
        let ops = self.scenario.ops().clone();
        let describes = self.driver.describes();
        while !self.driver.is_done() && self.driver.evaluations() - start < max_evaluations {
            let Some(batch) = self.driver.next_batch(&ops) else { break };
            let outcomes =
                evaluate_rows(&mut self.recall, &self.scenario, batch.genes.as_slice(), batch.dim, describes);
            // The batch came from this driver and every row got its outcome: cannot fail.
            self.driver.report_outcomes(&ops, &outcomes).expect("a full report of the driver's own batch");
        }
        self.driver.evaluations() - start
    }

    /// Values per evaluation in [`report`](Self::report) and [`replay`](Self::replay): the
    /// fitness, then the behaviour descriptors for a run that maps them.
    pub fn outcome_stride(&self) -> usize {
        self.driver.outcome_stride()
    }

    /// The next batch to evaluate elsewhere (rows of genes), or `None` when done. Call
    /// [`report`](Self::report) with its fitness before asking again.
    pub fn next_batch(&mut self) -> Option<&[f64]> {
        let ops = self.scenario.ops().clone();
        self.driver.next_batch(&ops).map(|b| b.genes.as_slice())
    }

    /// Outcomes of the batch from [`next_batch`](Self::next_batch), in row order
    /// ([`outcome_stride`](Self::outcome_stride) values per row, as [`evaluate_rows`] gives).
    pub fn report(&mut self, outcomes: &[f64]) -> Result<(), String> {
        let ops = self.scenario.ops().clone();
        self.driver.report_outcomes(&ops, outcomes)
    }

    /// Feed `outcomes` (evaluations from here on, in order) as if evaluated here
    /// ([`Driver::replay`]): a run rebuilt where another one stopped.
    pub fn replay(&mut self, outcomes: &[f64]) -> Result<(), String> {
        let ops = self.scenario.ops().clone();
        self.driver.replay(&ops, outcomes)
    }

    /// Evaluate shard `shard` of `shards`'s rows over up to `max_rounds` lineage-independent
    /// rounds ahead, without moving the run ([`Driver::climb`]); each round's rows in lanes.
    pub fn climb(&mut self, shard: usize, shards: usize, max_rounds: usize) -> Result<Climb, String> {
        let ops = self.scenario.ops().clone();
        let (scenario, recall) = (&self.scenario, &mut self.recall);
        // Rows are paired in lanes only where every one is simulated.
        let pair = !recall.enabled();
        self.driver.climb_rows(&ops, shard, shards, max_rounds, pair, &mut |rows| {
            recall.evaluate_batch(scenario, rows, false).iter().map(|e| e.0.fitness).collect()
        })
    }

    /// Move the run over a climb's rounds with every shard's fitness
    /// ([`Driver::replay_climbed`]); returns the rounds' fitness in evaluation order.
    pub fn replay_climbed(&mut self, rounds: usize, parts: &[&[f64]]) -> Result<Vec<f64>, String> {
        let ops = self.scenario.ops().clone();
        self.driver.replay_climbed(&ops, rounds, parts)
    }
}

/// Outcomes of genomes laid end to end (`dim` genes each): per row the fitness, then its
/// behaviour descriptors when `describe` (what [`Run::report`] takes from any worker).
/// Recalled where `recall` can, the rest evaluated two at a time in SIMD lanes
/// ([`Scenario::evaluate_batch`]).
pub fn evaluate_rows(recall: &mut Recall, scenario: &Scenario, genes: &[f64], dim: usize, describe: bool) -> Vec<f64> {
    let stride = if describe { 1 + crate::fitness::DESCRIPTOR_COUNT } else { 1 };
    let mut out = Vec::with_capacity(genes.len() / dim.max(1) * stride);
    let rows: Vec<&[f64]> = genes.chunks_exact(dim.max(1)).collect();
    for (eval, d) in recall.evaluate_batch(scenario, &rows, describe) {
        out.push(eval.fitness);
        if describe {
            out.extend_from_slice(&d);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::PhysicsModel;

    fn spec(preset: &str, budget: usize) -> RunSpec {
        RunSpec {
            config: Config::default_problem(),
            algorithm: Algorithm::Preset { preset: preset.into() },
            budget,
            seed: 3,
            grid: None,
        }
    }

    #[test]
    fn stepping_in_slices_equals_one_go_and_external_evaluation() {
        let mut whole = Run::new(&spec("SSGA-1", 450)).unwrap();
        whole.step(usize::MAX);
        let mut sliced = Run::new(&spec("SSGA-1", 450)).unwrap();
        while sliced.step(37) > 0 {}
        assert_eq!(whole.driver().curve(), sliced.driver().curve());
        let mut outside = Run::new(&spec("SSGA-1", 450)).unwrap();
        let scenario = Scenario::new(Config::default_problem()).unwrap();
        while let Some(genes) = outside.next_batch() {
            let f: Vec<f64> = genes.chunks(290).map(|g| scenario.evaluate(g).fitness).collect();
            outside.report(&f).unwrap();
        }
        assert_eq!(whole.driver().curve(), outside.driver().curve());
        assert_eq!(whole.driver().curve().len(), 450);
    }

    /// Every algorithm's run is the same bits with evaluations recalled and with every
    /// genome simulated, and the searches that copy and perturb recall most of theirs.
    #[test]
    fn recalled_runs_equal_simulated_runs_for_every_algorithm() {
        for (name, model) in
            preset_names().iter().flat_map(|n| [PhysicsModel::Kinematic, PhysicsModel::Dynamic].map(|m| (n, m)))
        {
            let mut spec = spec(name, 700);
            spec.config.physics.duration = 0.5;
            spec.config.physics.model = model;
            let mut simulated = Run::new(&spec).unwrap();
            simulated.set_recall(false);
            simulated.step(usize::MAX);
            let mut recalled = Run::new(&spec).unwrap();
            recalled.step(usize::MAX);
            let bits = |r: &Run| r.driver().curve().iter().map(|f| f.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&recalled), bits(&simulated), "{name}");
            assert_eq!(recalled.driver().best_genome(), simulated.driver().best_genome(), "{name}");
            assert_eq!(simulated.recall_counts(), (0, 700), "{name}");
            let (hits, misses) = recalled.recall_counts();
            assert_eq!(hits + misses, 700, "{name}");
            if name.starts_with("SPHC") || name.starts_with("SHC") {
                assert!(hits > 350, "{name}: recalled {hits} of 700");
            }
            // RG&T's samples are fresh: its run keeps no motions; every other run does.
            assert_eq!(recalled.remembered() == 0, *name == "RGT", "{name}: {} remembered", recalled.remembered());
        }
    }

    #[test]
    fn climbing_on_two_shards_equals_stepping_here() {
        // SPHC-1 reseeds every 100 generations: 1,000 evaluations cross a reseed and end in
        // a cut round. Motions of 0.25 s keep the test quick.
        let mut spec = spec("SPHC-1", 1_234);
        spec.config.physics.duration = 0.25;
        let mut whole = Run::new(&spec).unwrap();
        whole.step(usize::MAX);
        let mut shards = [Run::new(&spec).unwrap(), Run::new(&spec).unwrap()];
        let mut ordered = Vec::new();
        let mut max_rounds = 7;
        while !shards[0].driver().is_done() {
            let climbs: Vec<Climb> = (0..2).map(|s| shards[s].climb(s, 2, max_rounds).unwrap()).collect();
            let parts: Vec<&[f64]> = climbs.iter().map(|c| c.fitness.as_slice()).collect();
            for (s, shard) in shards.iter_mut().enumerate() {
                let fitness = shard.replay_climbed(climbs[0].rounds, &parts).unwrap();
                assert_eq!(fitness.len(), parts.iter().map(|p| p.len()).sum::<usize>());
                if s == 0 {
                    ordered.extend(fitness);
                }
            }
            max_rounds = 3 * max_rounds + 1;
        }
        for shard in &shards {
            assert_eq!(shard.driver().curve(), whole.driver().curve());
            assert_eq!(shard.driver().best_genome(), whole.driver().best_genome());
        }
        // The fitness in evaluation order replays the run on a fresh one.
        let mut fresh = Run::new(&spec).unwrap();
        fresh.replay(&ordered).unwrap();
        assert_eq!(fresh.driver().curve(), whole.driver().curve());
    }

    #[test]
    fn bad_runs_are_refused_with_a_reason() {
        assert!(Run::new(&spec("SPHC-9", 10)).err().unwrap().contains("unknown algorithm preset 'SPHC-9'"));
        assert!(Run::new(&spec("SHC", 0)).err().unwrap().contains("budget 0"));
        assert!(Run::new(&spec("SHC", MAX_BUDGET + 1)).err().unwrap().contains("out of range"));
        assert!(Run::from_json("{").err().unwrap().starts_with("run:"));
    }
}
