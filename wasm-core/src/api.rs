//! The WebAssembly binding: the only file that uses wasm_bindgen. Thin by design —
//! configuration crosses once as JSON, genomes and results cross as flat `Float64Array`s.
//!
//! Flat layouts:
//! - evaluation: `[fitness, valid (1|0), reasonCode, term₀, term₁, …]` (see
//!   [`crate::physics::Invalid`] for the codes; 0 = valid).
//! - trace: header `[nodeCount, senseLen, frameCount, frameStride, valid, reasonCode,
//!   fitness, termCount]`, then `termCount` term values, then `frameCount` frames of
//!   `frameStride` values: `[time, rule, comX, comY, x₀, y₀, x₁, y₁, …, S₀, S₁, …]`.

use crate::scenario::{Config, Evaluation, Frame, Scenario, Simulation};
use crate::search::presets::AlgorithmSpec;
use crate::{figure, fitness, physics};
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// What [`presets_json`] returns.
#[derive(Serialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(rename_all = "camelCase")]
pub struct Presets {
    /// The figure presets.
    pub figures: Vec<FigurePreset>,
    /// The problem presets.
    pub problems: Vec<ProblemPreset>,
    /// The default physics settings, every field given.
    pub physics: physics::PhysicsSettings,
    /// The default configuration.
    pub default_config: Config,
}

/// A figure preset.
#[derive(Serialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
pub struct FigurePreset {
    /// Stable id, e.g. `"star-man"`.
    pub id: &'static str,
    /// Display name (the figure's own).
    pub name: String,
    /// The figure.
    pub figure: figure::Figure,
}

/// A problem preset: a fitness with a name.
#[derive(Serialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
pub struct ProblemPreset {
    /// Stable id, e.g. `"jump"`.
    pub id: &'static str,
    /// Display name.
    pub name: &'static str,
    /// The fitness in words ([`fitness::Fitness::describe`]).
    pub description: String,
    /// The fitness.
    pub fitness: fitness::Fitness,
}

/// One of the algorithm presets [`algorithm_presets_json`] lists.
#[derive(Serialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
pub struct AlgorithmPreset {
    /// Preset name, e.g. `"SPHC-1"`.
    pub name: &'static str,
    /// Its parameters.
    pub spec: AlgorithmSpec,
}

/// What [`validate_figure`] returns.
#[derive(Serialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
pub struct FigureCheck {
    /// True when the figure is valid.
    pub ok: bool,
    /// What is wrong, most fundamental first (kind `"parse"` when the JSON does not parse).
    pub errors: Vec<figure::FigureError>,
}

/// JSON with every object's keys in sorted order (serde_json's `Value` keeps them sorted):
/// the form these results have always had.
fn sorted_json<T: Serialize>(value: &T) -> String {
    serde_json::to_value(value).map(|v| v.to_string()).unwrap_or_default()
}

/// Version of the simulation results (see `PHYSICS_VERSION`).
#[wasm_bindgen]
pub fn physics_version() -> u32 {
    crate::PHYSICS_VERSION
}

/// Presets as JSON ([`Presets`]): `{ figures: [{id, name, figure}], problems: [{id, name,
/// fitness, description}], physics, defaultConfig }`.
#[wasm_bindgen]
pub fn presets_json() -> String {
    sorted_json(&Presets {
        figures: figure::presets::all()
            .into_iter()
            .map(|(id, figure)| FigurePreset { id, name: figure.name.clone(), figure })
            .collect(),
        problems: fitness::problems::all()
            .into_iter()
            .map(|(id, name, fitness)| ProblemPreset { id, name, description: fitness.describe(), fitness })
            .collect(),
        physics: physics::PhysicsSettings::default(),
        default_config: Config::default_problem(),
    })
}

/// The catalogue (limits, parameter ranges, algorithms, presets, term kinds) as JSON; the
/// app's generated `web/src/generated/catalogue.ts` must equal it.
#[wasm_bindgen]
pub fn catalogue_json() -> String {
    crate::catalogue::catalogue().to_string()
}

/// The default configuration (Mr. Star-Man jump) as JSON.
#[wasm_bindgen]
pub fn default_config_json() -> String {
    serde_json::to_string(&Config::default_problem()).unwrap_or_default()
}

/// Validate a figure given as JSON ([`FigureCheck`]): `{ ok: bool, errors: [{kind, rod,
/// node, message}] }`.
#[wasm_bindgen]
pub fn validate_figure(figure_json: &str) -> String {
    let check = match serde_json::from_str::<figure::Figure>(figure_json) {
        Err(e) => FigureCheck {
            ok: false,
            errors: vec![figure::FigureError { kind: "parse", rod: None, node: None, message: e.to_string() }],
        },
        Ok(f) => match f.validate() {
            Ok(_) => FigureCheck { ok: true, errors: Vec::new() },
            Err(errors) => FigureCheck { ok: false, errors },
        },
    };
    sorted_json(&check)
}

/// Human-readable reason for an invalid-evaluation code.
#[wasm_bindgen]
pub fn invalid_reason(code: u8) -> String {
    physics::Invalid::from_code(code).map(|r| r.message()).unwrap_or("").to_string()
}

/// A validated configuration living in one WASM instance.
#[wasm_bindgen]
pub struct Core {
    scenario: Scenario,
    recall: crate::recall::Recall,
}

#[wasm_bindgen]
impl Core {
    /// Build from a configuration JSON (`{figure, physics, fitness}`); throws a clear
    /// message if it is invalid.
    #[wasm_bindgen(constructor)]
    pub fn new(config_json: &str) -> Result<Core, JsError> {
        Scenario::from_json(config_json)
            .map(|scenario| Core { scenario, recall: crate::recall::Recall::new() })
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Genes per genome.
    pub fn genome_len(&self) -> usize {
        self.scenario.layout.len()
    }

    /// Nodes of the figure.
    pub fn node_count(&self) -> usize {
        self.scenario.config.figure.node_count()
    }

    /// Number of fitness terms.
    pub fn term_count(&self) -> usize {
        self.scenario.config.fitness.terms.len()
    }

    /// Values per flat evaluation (3 + terms).
    pub fn eval_stride(&self) -> usize {
        Evaluation::FLAT_HEADER + self.term_count()
    }

    /// The genome layout as JSON (rules, senses, joints, ruleLen, jointLimits, senseNames…).
    pub fn layout_json(&self) -> String {
        serde_json::to_string(&self.scenario.layout).unwrap_or_default()
    }

    /// The fitness in words.
    pub fn describe_fitness(&self) -> String {
        self.scenario.config.fitness.describe()
    }

    /// Node positions at t = 0, `[x₀, y₀, x₁, y₁, …]`, metres.
    pub fn initial_nodes(&self) -> Vec<f64> {
        let w = self.scenario.initial_world();
        (0..w.node_count())
            .flat_map(|i| {
                let p = w.node(i);
                [p.x, p.y]
            })
            .collect()
    }

    /// Node indices of each rod, `[a₀, b₀, a₁, b₁, …]`.
    pub fn rod_nodes(&self) -> Vec<u32> {
        self.scenario.config.figure.rods.iter().flat_map(|r| [r.a as u32, r.b as u32]).collect()
    }

    /// A random initial genome; `seed` must be an integer in [0, 2⁵³].
    pub fn random_genome(&self, seed: f64) -> Result<Vec<f64>, JsError> {
        if !((0.0..=9_007_199_254_740_992.0).contains(&seed) && seed.fract() == 0.0) {
            return Err(JsError::new(&format!("seed {seed} must be a whole number between 0 and 2^53")));
        }
        Ok(self.scenario.random_genome(seed as u64))
    }

    fn check_len(&self, len: usize) -> Result<(), JsError> {
        if len != self.genome_len() {
            return Err(JsError::new(&format!(
                "genome has {len} genes; this figure's controller needs {}",
                self.genome_len()
            )));
        }
        Ok(())
    }

    /// Evaluate one genome: `[fitness, valid, reasonCode, terms…]`.
    pub fn evaluate(&self, genome: &[f64]) -> Result<Vec<f64>, JsError> {
        self.check_len(genome.len())?;
        let mut out = Vec::with_capacity(self.eval_stride());
        self.scenario.evaluate(genome).write_flat(&mut out);
        Ok(out)
    }

    /// Evaluate many genomes laid end to end, two at a time in SIMD lanes (the same bits as
    /// [`evaluate`](Self::evaluate) one by one); returns one flat evaluation per genome.
    pub fn evaluate_batch(&self, genomes: &[f64]) -> Result<Vec<f64>, JsError> {
        let dim = self.genome_len();
        if !genomes.len().is_multiple_of(dim) {
            return Err(JsError::new(&format!(
                "batch has {} genes, not a multiple of the genome length {dim}",
                genomes.len()
            )));
        }
        let mut out = Vec::with_capacity(genomes.len() / dim * self.eval_stride());
        let rows: Vec<&[f64]> = genomes.chunks_exact(dim).collect();
        for eval in self.scenario.evaluate_batch(&rows) {
            eval.write_flat(&mut out);
        }
        Ok(out)
    }

    /// Outcomes of many genomes laid end to end, as `SearchRun.report` takes them: per
    /// genome its fitness, then (with `describe`) its five behaviour descriptors. Recalled
    /// where this core remembers a motion that the genome's controller follows, bit for
    /// bit the simulated outcome (docs/physics.md §10).
    pub fn evaluate_outcomes(&mut self, genomes: &[f64], describe: bool) -> Result<Vec<f64>, JsError> {
        let dim = self.genome_len();
        if !genomes.len().is_multiple_of(dim) {
            return Err(JsError::new(&format!(
                "batch has {} genes, not a multiple of the genome length {dim}",
                genomes.len()
            )));
        }
        Ok(crate::experiment::evaluate_rows(&mut self.recall, &self.scenario, genomes, dim, describe))
    }

    /// Evaluate one genome and return replay frames (layout in the module docs).
    pub fn trace(&self, genome: &[f64]) -> Result<Vec<f64>, JsError> {
        self.check_len(genome.len())?;
        Ok(self.scenario.trace_flat(genome))
    }

    /// Start a replay trace of one genome that is computed in pieces
    /// ([`Tracer::advance`]), so that a long one can show progress and be cancelled.
    pub fn tracer(&self, genome: &[f64]) -> Result<Tracer, JsError> {
        self.check_len(genome.len())?;
        let scenario = self.scenario.clone();
        let mut frames = Vec::new();
        let simulation = scenario.start(genome, |w, c, sense| frames.push(Frame::of(w, c, sense)));
        Ok(Tracer { scenario, simulation, frames })
    }

    /// Simulation steps of one evaluation (duration / dt): what a trace costs.
    pub fn steps(&self) -> usize {
        self.scenario.config.physics.steps()
    }

    /// Audit one genome's motion (see [`crate::audit`]): re-simulated at dt/`refine` and
    /// with the contact parameters scaled by ¼ and 4, with push-off forces, landing
    /// impulses, flights and take-off speeds. JSON `{stats, variants}`.
    pub fn audit(&self, genome: &[f64], refine: u32) -> Result<String, JsError> {
        self.check_len(genome.len())?;
        if !(1..=1000).contains(&refine) {
            return Err(JsError::new(&format!("refine is {refine}; it must lie in 1–1000")));
        }
        let audit =
            crate::audit::audit(&self.scenario.config, genome, refine).map_err(|e| JsError::new(&e.to_string()))?;
        serde_json::to_string(&audit).map_err(|e| JsError::new(&e.to_string()))
    }
}

/// A replay trace in progress (made by [`Core::tracer`]); its result equals
/// [`Core::trace`] of the same genome, bit for bit.
#[wasm_bindgen]
pub struct Tracer {
    scenario: Scenario,
    simulation: Simulation,
    frames: Vec<Frame>,
}

#[wasm_bindgen]
impl Tracer {
    /// Simulate up to `max_steps` more steps; true when the motion is over.
    pub fn advance(&mut self, max_steps: usize) -> bool {
        let frames = &mut self.frames;
        self.simulation.advance(&self.scenario, max_steps, |w, c, sense| frames.push(Frame::of(w, c, sense)), |_| {})
    }

    /// Fraction of the steps simulated, 0–1 (1 also when the motion ended early as invalid).
    pub fn progress(&self) -> f64 {
        if self.simulation.done(&self.scenario) {
            1.0
        } else {
            self.simulation.steps_done() as f64 / self.scenario.config.physics.steps().max(1) as f64
        }
    }

    /// The trace of the motion so far, in the layout of [`Core::trace`].
    pub fn result(&self) -> Vec<f64> {
        self.scenario.encode_trace(&self.simulation.finish(&self.scenario), &self.frames)
    }
}

/// The algorithm presets (Table 2 of the study, then PGA and CMA-ES) with their
/// parameters, as JSON: `[{name, spec}]` ([`AlgorithmPreset`]).
#[wasm_bindgen]
pub fn algorithm_presets_json() -> String {
    let presets: Vec<AlgorithmPreset> = crate::search::presets::preset_names()
        .iter()
        .filter_map(|&name| crate::search::presets::preset(name).map(|spec| AlgorithmPreset { name, spec }))
        .collect();
    sorted_json(&presets)
}

/// A search run (configuration + algorithm + budget + seed) living in one WASM instance.
#[wasm_bindgen]
pub struct SearchRun {
    run: crate::experiment::Run,
    climbed_rounds: u32,
}

#[wasm_bindgen]
impl SearchRun {
    /// Start a run from a RunSpec JSON: `{config, algorithm: {preset} | {algorithm, …},
    /// budget, seed, grid?}`; throws a clear message if anything is invalid.
    #[wasm_bindgen(constructor)]
    pub fn new(run_json: &str) -> Result<SearchRun, JsError> {
        crate::experiment::Run::from_json(run_json)
            .map(|run| SearchRun { run, climbed_rounds: 0 })
            .map_err(|e| JsError::new(&e))
    }

    /// Evaluate up to `max_evaluations` more candidates; returns how many were done.
    pub fn step(&mut self, max_evaluations: u32) -> u32 {
        self.run.step(max_evaluations as usize) as u32
    }

    /// True when the budget is spent.
    pub fn done(&self) -> bool {
        self.run.driver().is_done()
    }

    /// Recall evaluations from motions already simulated (the default) or simulate every
    /// genome; the results are the same bits either way (docs/physics.md §10).
    pub fn set_recall(&mut self, on: bool) {
        self.run.set_recall(on);
    }

    /// `[recalled, simulated]`: this run's evaluations so far, by how they were done here.
    pub fn recall_counts(&self) -> Vec<f64> {
        let (recalled, simulated) = self.run.recall_counts();
        vec![recalled as f64, simulated as f64]
    }

    /// Evaluations done so far.
    pub fn evaluations(&self) -> u32 {
        self.run.driver().evaluations() as u32
    }

    /// The budget.
    pub fn budget(&self) -> u32 {
        self.run.driver().budget() as u32
    }

    /// Invalid evaluations so far.
    pub fn invalid(&self) -> u32 {
        self.run.driver().invalid() as u32
    }

    /// Best fitness so far (−∞ while nothing valid was found).
    pub fn best_fitness(&self) -> f64 {
        self.run.driver().best_fitness()
    }

    /// The best genome so far (empty while nothing valid was found).
    pub fn best_genome(&self) -> Vec<f64> {
        self.run.driver().best_genome().map(|g| g.to_vec()).unwrap_or_default()
    }

    /// Which evaluation found the best (1-based), 0 while nothing valid was found.
    pub fn best_at(&self) -> usize {
        self.run.driver().best_at()
    }

    /// Best-so-far after each evaluation from `start` on (incremental live charts).
    pub fn curve_from(&self, start: u32) -> Vec<f64> {
        let curve = self.run.driver().curve();
        curve[(start as usize).min(curve.len())..].to_vec()
    }

    /// The next batch to evaluate elsewhere (rows of genome_len genes); empty when done.
    pub fn next_batch(&mut self) -> Vec<f64> {
        self.run.next_batch().map(|b| b.to_vec()).unwrap_or_default()
    }

    /// Report the outcomes of the batch from `next_batch`, in row order:
    /// [`outcome_stride`](Self::outcome_stride) values per row (the fitness, then the
    /// behaviour descriptors of a run that maps them), as `Core.evaluate_outcomes` gives.
    pub fn report(&mut self, outcomes: &[f64]) -> Result<(), JsError> {
        self.run.report(outcomes).map_err(|e| JsError::new(&e))
    }

    /// Values per evaluation in `report` and `replay`: 1, or 1 + 5 descriptors for a run
    /// that maps behaviours.
    pub fn outcome_stride(&self) -> usize {
        self.run.outcome_stride()
    }

    /// The run's behaviour grid as JSON (`{x, y}` axes), or `null` for a run that maps nothing.
    pub fn grid_json(&self) -> String {
        match self.run.driver().archive() {
            Some(a) => serde_json::to_string(a.grid()).expect("a grid serialises"),
            None => "null".into(),
        }
    }

    /// Elites found after evaluation `since` (0: all), in cell order, as rows of
    /// `8 + genome_len` values: `[cell, fitness, foundAt, airtime, distance, peakHeight,
    /// contacts, rotation, genes…]`. Empty for a run that maps nothing.
    pub fn archive_since(&self, since: u32) -> Vec<f64> {
        let mut out = Vec::new();
        if let Some(a) = self.run.driver().archive() {
            a.write_flat(since as usize, &mut out);
        }
        out
    }

    /// Fraction of the grid's cells filled (0 for a run that maps nothing).
    pub fn coverage(&self) -> f64 {
        self.run.driver().archive().map_or(0.0, |a| a.coverage())
    }

    /// Sum of the elites' fitness, negative ones as 0 (0 for a run that maps nothing).
    pub fn qd_score(&self) -> f64 {
        self.run.driver().archive().map_or(0.0, |a| a.qd_score())
    }

    /// Genes per genome.
    pub fn genome_len(&self) -> usize {
        self.run.scenario().layout.len()
    }

    /// Feed `outcomes` (every evaluation from here on, in order, as `report` takes them) as
    /// if evaluated here: the run is then where the one that produced them was (replacing
    /// a lost worker).
    pub fn replay(&mut self, outcomes: &[f64]) -> Result<(), JsError> {
        self.run.replay(outcomes).map_err(|e| JsError::new(&e))
    }

    /// Lineage-independent rounds ahead (0: this algorithm cannot be climbed).
    pub fn independent_rounds(&self) -> u32 {
        self.run.driver().independent_rounds().min(u32::MAX as usize) as u32
    }

    /// Evaluate shard `shard` of `shards`'s rows of up to `max_rounds` lineage-independent
    /// rounds ahead, without moving the run; their fitness, round after round. Every shard
    /// of the run climbs the same rounds ([`climbed_rounds`](Self::climbed_rounds)).
    pub fn climb(&mut self, shard: u32, shards: u32, max_rounds: u32) -> Result<Vec<f64>, JsError> {
        let climb =
            self.run.climb(shard as usize, shards as usize, max_rounds as usize).map_err(|e| JsError::new(&e))?;
        self.climbed_rounds = climb.rounds as u32;
        Ok(climb.fitness)
    }

    /// Rounds of the last [`climb`](Self::climb).
    pub fn climbed_rounds(&self) -> u32 {
        self.climbed_rounds
    }

    /// Move the run over `rounds` climbed rounds with every shard's fitness: `flat` is the
    /// shards' climb results laid end to end, `lengths` their lengths. Returns the rounds'
    /// fitness in evaluation order.
    pub fn replay_climbed(&mut self, rounds: u32, flat: &[f64], lengths: &[u32]) -> Result<Vec<f64>, JsError> {
        let mut parts = Vec::with_capacity(lengths.len());
        let mut at = 0usize;
        for &n in lengths {
            let end = at + n as usize;
            parts.push(flat.get(at..end).ok_or_else(|| JsError::new("replay: lengths exceed the values"))?);
            at = end;
        }
        if at != flat.len() {
            return Err(JsError::new("replay: lengths do not cover the values"));
        }
        self.run.replay_climbed(rounds as usize, &parts).map_err(|e| JsError::new(&e))
    }
}

/// Some demes of one dga run, for a worker of a coordinator that puts demes on workers
/// (see [`crate::experiment::demes`]). Flat layouts:
/// - evaluations: `[globalIndex₀, fitness₀, globalIndex₁, fitness₁, …]` (−∞ = invalid);
/// - migrants: rows of `3 + genome_len`: `[from, to, fitness, genes…]`.
#[wasm_bindgen]
pub struct DemeRun {
    group: crate::experiment::demes::DemeGroup,
}

#[wasm_bindgen]
impl DemeRun {
    /// The demes `owned` (deme indices, ascending) of the dga RunSpec `run_json`.
    #[wasm_bindgen(constructor)]
    pub fn new(run_json: &str, owned: &[u32]) -> Result<DemeRun, JsError> {
        let spec: crate::experiment::RunSpec =
            serde_json::from_str(run_json).map_err(|e| JsError::new(&format!("run: {e}")))?;
        let owned: Vec<usize> = owned.iter().map(|&d| d as usize).collect();
        crate::experiment::demes::DemeGroup::new(&spec, &owned)
            .map(|group| DemeRun { group })
            .map_err(|e| JsError::new(&e))
    }

    /// Number of demes of the run (all workers together).
    pub fn demes(&self) -> usize {
        self.group.params().demes
    }

    /// Genes per genome.
    pub fn genome_len(&self) -> usize {
        self.group.dim()
    }

    /// True when every owned deme has reached the budget.
    pub fn done(&self) -> bool {
        self.group.done()
    }

    /// Initial populations (first call) or one epoch of rounds; flat evaluations.
    pub fn epoch(&mut self) -> Vec<f64> {
        let evals = self.group.epoch();
        let mut out = Vec::with_capacity(2 * evals.len());
        for (i, f) in evals {
            out.push(i as f64);
            out.push(f);
        }
        out
    }

    /// The migrants emitted since the last call (flat rows, deme index order).
    pub fn take_migrants(&mut self) -> Vec<f64> {
        let mut out = Vec::new();
        for m in self.group.take_migrants() {
            out.push(m.from as f64);
            out.push(m.to as f64);
            out.push(m.fitness);
            out.extend_from_slice(&m.genome);
        }
        out
    }

    /// Every deme's migrants of the epoch (flat rows, concatenated in deme index order);
    /// this group keeps its own demes' share.
    pub fn receive(&mut self, flat: &[f64]) -> Result<(), JsError> {
        let stride = 3 + self.group.dim();
        if !flat.len().is_multiple_of(stride) {
            return Err(JsError::new(&format!("migrants: {} values, not rows of {stride}", flat.len())));
        }
        let demes = self.group.params().demes;
        let mut all = Vec::with_capacity(flat.len() / stride);
        for row in flat.chunks_exact(stride) {
            let (from, to) = (row[0] as usize, row[1] as usize);
            if from >= demes || to >= demes {
                return Err(JsError::new(&format!("migrants: deme {from} → {to} out of range")));
            }
            all.push(crate::search::dga::Migrant { from, to, fitness: row[2], genome: row[3..].to_vec() });
        }
        self.group.receive(all);
        Ok(())
    }

    /// `[bestFitness, globalIndex (−1 if none valid), genes…]` of this group.
    pub fn best(&self) -> Vec<f64> {
        let (f, i, g) = self.group.best();
        let mut out = vec![f, if i == usize::MAX { -1.0 } else { i as f64 }];
        out.extend_from_slice(g);
        out
    }
}
