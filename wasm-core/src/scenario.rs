//! A validated configuration (figure, physics, fitness) ready to evaluate genomes:
//! `evaluate` for a fitness, `trace` for frames to replay.

use crate::controller::sense::Senses;
use crate::controller::{Controller, GenomeLayout, GenomeOps};
use crate::figure::{Figure, FigureError, Topology};
use crate::fitness::descriptors::describe;
use crate::fitness::{Fitness, Recorder, Term, DESCRIPTOR_COUNT};
use crate::physics::{Invalid, PhysicsSettings, World, WorldView};
use crate::rng::Rng;
use crate::search::Operators;
use serde::{Deserialize, Serialize};

/// What a user configures: the figure, the physics and the fitness.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct Config {
    /// The figure.
    pub figure: Figure,
    /// Physics parameters (every field optional, defaults in MODEL.md §2).
    #[serde(default)]
    #[cfg_attr(test, ts(as = "Option<_>", optional))]
    pub physics: PhysicsSettings,
    /// The fitness function.
    pub fitness: Fitness,
}

impl Config {
    /// Mr. Star-Man jump, the default problem.
    pub fn default_problem() -> Config {
        Config {
            figure: crate::figure::presets::star_man(),
            physics: PhysicsSettings::default(),
            fitness: crate::fitness::problems::jump(),
        }
    }
}

/// Why a configuration cannot be used.
#[derive(Clone, Debug, PartialEq)]
pub enum ConfigError {
    /// The JSON does not parse or has wrong fields.
    Parse(String),
    /// The figure is invalid.
    Figure(Vec<FigureError>),
    /// A physics parameter is out of range.
    Physics(String),
    /// The fitness is invalid.
    Fitness(String),
}

impl core::fmt::Display for ConfigError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ConfigError::Parse(m) => write!(f, "configuration: {m}"),
            ConfigError::Figure(errors) => {
                write!(f, "figure: ")?;
                let msgs: Vec<&str> = errors.iter().map(|e| e.message.as_str()).collect();
                f.write_str(&msgs.join(" "))
            }
            ConfigError::Physics(m) => f.write_str(m),
            ConfigError::Fitness(m) => write!(f, "fitness: {m}"),
        }
    }
}

/// Result of one evaluation.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// Weighted fitness (−∞ when invalid).
    pub fitness: f64,
    /// Why the evaluation is invalid, if it is.
    pub invalid: Option<Invalid>,
    /// Unweighted value of each fitness term (of the motion up to the end or the fault).
    pub terms: Vec<f64>,
}

impl Evaluation {
    /// Values before the term values in a flat evaluation.
    pub const FLAT_HEADER: usize = 3;

    /// Append the flat form `[fitness, valid (1|0), reasonCode, terms…]`.
    pub fn write_flat(&self, out: &mut Vec<f64>) {
        out.push(self.fitness);
        out.push(if self.invalid.is_none() { 1.0 } else { 0.0 });
        out.push(self.invalid.map(|r| r.code() as f64).unwrap_or(0.0));
        out.extend_from_slice(&self.terms);
    }
}

/// Values in a flat trace header.
pub const TRACE_HEADER: usize = 8;

/// Most control ticks one evaluation may have (its steps ÷ steps per tick). A replay keeps
/// a frame of every tick, so this bounds what a trace takes: at 100,000 ticks a figure of
/// 16 rods (72 values a frame) needs about 120 MB of WebAssembly memory for its trace
/// (frames, then their flat copy) and Mr. Star-Man about 50 MB; at 10 million ticks (a
/// control tick every step of the finest dt over the longest motion) a trace would need
/// far more than the 4 GB a WebAssembly instance can have. The default problem has 500.
pub const MAX_TICKS: usize = 100_000;

/// Control ticks of one evaluation under `physics`.
pub fn control_ticks(physics: &PhysicsSettings) -> usize {
    physics.steps() / physics.steps_per_tick().max(1)
}

/// Refuses physics whose evaluations would have more than [`MAX_TICKS`] control ticks,
/// saying what to change (the physics ranges are checked first, by `PhysicsSettings`).
fn check_ticks(physics: &PhysicsSettings) -> Result<(), String> {
    let ticks = control_ticks(physics);
    if ticks <= MAX_TICKS {
        return Ok(());
    }
    let per = physics.duration / MAX_TICKS as f64;
    let longest = physics.control_interval * MAX_TICKS as f64;
    Err(format!(
        "physics: {} control ticks per evaluation (duration {} s ÷ control interval {} s) are too many; at most {} are \
         allowed, since a replay keeps a frame of every tick. Lengthen the control interval to at least {} s or \
         shorten the duration to at most {} s.",
        grouped(ticks),
        tidy(physics.duration),
        tidy(physics.control_interval),
        grouped(MAX_TICKS),
        tidy(per),
        tidy(longest)
    ))
}

/// `n` with thousands separators (10,000,000).
fn grouped(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// `x` with at most 4 significant digits and no trailing zeros (0.0012, 1.2, 120).
fn tidy(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let decimals = (3 - libm::floor(libm::log10(x.abs())) as i32).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// One replay frame, taken at every control tick.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Time, s.
    pub time: f64,
    /// Active rule index.
    pub rule: usize,
    /// Centre of mass, m.
    pub com: [f64; 2],
    /// Node positions, m.
    pub nodes: Vec<[f64; 2]>,
    /// Sense vector S(t).
    pub sense: Vec<f64>,
}

/// A validated configuration.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// The configuration as given.
    pub config: Config,
    /// Tree order of the figure.
    pub topology: Topology,
    /// Genome layout for this figure.
    pub layout: GenomeLayout,
    ops: GenomeOps,
    senses: Senses,
    world0: World,
}

impl Scenario {
    /// Validate a configuration.
    pub fn new(config: Config) -> Result<Scenario, ConfigError> {
        let topology = config.figure.validate().map_err(ConfigError::Figure)?;
        config.physics.validate().map_err(ConfigError::Physics)?;
        check_ticks(&config.physics).map_err(ConfigError::Physics)?;
        config.fitness.validate().map_err(ConfigError::Fitness)?;
        let layout = GenomeLayout::new(&config.figure, &topology);
        let world0 = World::new(&config.figure, &topology, &config.physics);
        let senses = Senses::new(&topology.joints, config.figure.extent(), world0.body.mass * config.physics.gravity);
        Ok(Scenario { ops: GenomeOps::new(layout.clone()), layout, topology, senses, world0, config })
    }

    /// Parse and validate a configuration from JSON.
    pub fn from_json(json: &str) -> Result<Scenario, ConfigError> {
        let config: Config = serde_json::from_str(json).map_err(|e| ConfigError::Parse(e.to_string()))?;
        Scenario::new(config)
    }

    /// The genome operators for this figure.
    pub fn ops(&self) -> &GenomeOps {
        &self.ops
    }

    /// Initial genomes with this probability of a "don't care" box dimension (a search's
    /// choice; MODEL.md §3.5). Evaluation does not depend on it.
    pub fn set_dont_care(&mut self, probability: f64) {
        self.ops.dont_care = probability;
    }

    /// The world at t = 0 (standing, at rest).
    pub fn initial_world(&self) -> &World {
        &self.world0
    }

    /// A random initial genome from `seed`.
    pub fn random_genome(&self, seed: u64) -> Vec<f64> {
        let mut g = vec![0.0; self.layout.len()];
        self.ops.init(&mut Rng::new(seed), &mut g);
        g
    }

    /// Start simulating `genome`; `on_tick` sees the world and controller at t = 0.
    pub fn start(&self, genome: &[f64], on_tick: impl FnMut(&World, &Controller, &[f64])) -> Simulation {
        Simulation::new(self, genome, false, on_tick)
    }

    /// Simulate `genome` to the end; `on_tick` sees the world and controller at t = 0 and
    /// after every control tick, `on_step` the world after every step.
    fn simulate(
        &self,
        genome: &[f64],
        mut on_tick: impl FnMut(&World, &Controller, &[f64]),
        on_step: impl FnMut(&World),
    ) -> Evaluation {
        let mut sim = Simulation::new(self, genome, false, &mut on_tick);
        sim.advance(self, usize::MAX, on_tick, on_step);
        sim.finish(self)
    }

    /// Evaluate `genome` and measure its behaviour descriptors (MODEL.md §4.4), in
    /// [`Descriptor::ALL`](crate::fitness::Descriptor::ALL) order. The fitness is the same
    /// bits as [`evaluate`](Self::evaluate)'s; an invalid motion's descriptors are NaN.
    pub fn evaluate_described(&self, genome: &[f64]) -> (Evaluation, [f64; DESCRIPTOR_COUNT]) {
        let mut sim = Simulation::new(self, genome, true, |_, _, _| {});
        sim.advance(self, usize::MAX, |_, _, _| {}, |_| {});
        let eval = sim.finish(self);
        let descriptors = sim.descriptors(&eval);
        (eval, descriptors)
    }

    /// Evaluate `genome` (its length must equal `layout.len()`; otherwise it is invalid
    /// with [`Invalid::BadGenome`]).
    pub fn evaluate(&self, genome: &[f64]) -> Evaluation {
        self.simulate(genome, |_, _, _| {}, |_| {})
    }

    /// Evaluate and show `on_step` the world after every physics step (for audits).
    pub fn evaluate_observed(&self, genome: &[f64], on_step: impl FnMut(&World)) -> Evaluation {
        self.simulate(genome, |_, _, _| {}, on_step)
    }

    /// Evaluate and return replay frames at t = 0 and every control tick.
    pub fn trace(&self, genome: &[f64]) -> (Evaluation, Vec<Frame>) {
        let mut frames = Vec::new();
        let eval = self.simulate(genome, |w, c, sense| frames.push(Frame::of(w, c, sense)), |_| {});
        (eval, frames)
    }

    /// Evaluate and return the trace in flat form: header `[nodeCount, senseLen,
    /// frameCount, frameStride, valid, reasonCode, fitness, termCount]`, the term values,
    /// then per frame `[time, rule, comX, comY, x₀, y₀, …, S₀, S₁, …]`.
    pub fn trace_flat(&self, genome: &[f64]) -> Vec<f64> {
        let (eval, frames) = self.trace(genome);
        self.encode_trace(&eval, &frames)
    }

    /// The flat form of an evaluation and its frames (see [`trace_flat`](Self::trace_flat)).
    pub fn encode_trace(&self, eval: &Evaluation, frames: &[Frame]) -> Vec<f64> {
        let nodes = self.config.figure.node_count();
        let senses = self.layout.senses;
        let stride = 4 + 2 * nodes + senses;
        let mut out = Vec::with_capacity(TRACE_HEADER + eval.terms.len() + frames.len() * stride);
        out.extend_from_slice(&[
            nodes as f64,
            senses as f64,
            frames.len() as f64,
            stride as f64,
            if eval.invalid.is_none() { 1.0 } else { 0.0 },
            eval.invalid.map(|r| r.code() as f64).unwrap_or(0.0),
            eval.fitness,
            eval.terms.len() as f64,
        ]);
        out.extend_from_slice(&eval.terms);
        for f in frames {
            out.extend_from_slice(&[f.time, f.rule as f64, f.com[0], f.com[1]]);
            for p in &f.nodes {
                out.extend_from_slice(p);
            }
            out.extend_from_slice(&f.sense);
        }
        out
    }
}

impl Frame {
    /// The frame of `world` (positions refreshed to its time) under `controller`.
    pub fn of(world: &World, controller: &Controller, sense: &[f64]) -> Frame {
        let mut w = world.clone();
        w.refresh();
        Frame {
            time: w.state.time,
            rule: controller.active,
            com: [w.state.com.x, w.state.com.y],
            nodes: (0..w.node_count())
                .map(|i| {
                    let p = w.node(i);
                    [p.x, p.y]
                })
                .collect(),
            sense: sense.to_vec(),
        }
    }
}

/// One genome's simulation in progress. It advances any number of steps at a time, so a
/// long replay can be computed in pieces with progress, and ends in an [`Evaluation`].
/// Made by [`Scenario::start`]; every call takes the scenario that made it.
#[derive(Clone, Debug)]
pub struct Simulation {
    world: World,
    progress: Progress,
}

/// An evaluation's controller and records, apart from its world (which may be a lane of
/// a [`LaneWorld`](crate::physics::LaneWorld), `batch.rs`).
#[derive(Clone, Debug)]
pub(crate) struct Progress {
    /// None when the genome was refused (the evaluation is then already over).
    pub(crate) controller: Option<Controller>,
    pub(crate) rec: Recorder,
    pub(crate) sense: Vec<f64>,
    pub(crate) steps_done: usize,
    until_tick: usize,
    pub(crate) invalid: Option<Invalid>,
    no_touch: bool,
    need_effort: bool,
    need_airborne: bool,
    need_lowest: bool,
    /// What the controller met and chose at every control tick, when it is kept
    /// ([`Recall`](crate::recall::Recall)).
    pub(crate) trail: Option<Trail>,
}

/// The senses at every control tick of a motion, laid end to end, and the rule the
/// controller made active at each (before the first tick rule 0 is).
#[derive(Clone, Debug, Default)]
pub(crate) struct Trail {
    pub(crate) senses: Vec<f64>,
    pub(crate) rules: Vec<u8>,
}

impl Trail {
    /// Add a tick: the senses met there and the rule the controller made active.
    pub(crate) fn note(&mut self, sense: &[f64], rule: usize) {
        self.senses.extend_from_slice(sense);
        self.rules.push(rule as u8);
    }
}

impl Progress {
    /// `genome` decoded, sensing the world at t = 0 (`scenario`'s initial world);
    /// `describe`: gather what the behaviour descriptors need too (airborne steps).
    pub(crate) fn new(scenario: &Scenario, genome: &[f64], describe: bool) -> Progress {
        let fitness = &scenario.config.fitness;
        let world = &scenario.world0;
        let mut sense = vec![0.0; scenario.layout.senses];
        let (controller, invalid) = match Controller::new(&scenario.layout, genome) {
            Ok(mut controller) => {
                controller.prepare(scenario.config.physics.dt);
                scenario.senses.measure(world, &mut sense);
                (Some(controller), None)
            }
            Err(reason) => (None, Some(reason)),
        };
        // What only some terms need is gathered only for them.
        let uses = |term: fn(&Term) -> bool| fitness.terms.iter().any(|t| term(&t.term));
        Progress {
            rec: Recorder::new(world),
            controller,
            sense,
            steps_done: 0,
            until_tick: scenario.config.physics.steps_per_tick(),
            invalid,
            no_touch: uses(|t| matches!(t, Term::NoTouch)),
            need_effort: uses(|t| matches!(t, Term::Effort)),
            need_airborne: describe || uses(|t| matches!(t, Term::Airtime | Term::Leap)),
            need_lowest: uses(|t| matches!(t, Term::Clearance)),
            trail: None,
        }
    }

    /// Keep the motion's [`Trail`] (room for `ticks` control ticks).
    pub(crate) fn keep_trail(&mut self, ticks: usize) {
        let senses = Vec::with_capacity(ticks * self.sense.len());
        self.trail = Some(Trail { senses, rules: Vec::with_capacity(ticks) });
    }

    /// Add the tick just taken to the trail, if one is kept. Out of line: the evaluation
    /// loop that calls it stays as lean as the one that keeps no trail.
    #[inline(never)]
    pub(crate) fn note_tick(&mut self) {
        if let (Some(trail), Some(controller)) = (self.trail.as_mut(), self.controller.as_ref()) {
            trail.note(&self.sense, controller.active);
        }
    }

    /// True when the motion is over: every step taken, or ended as invalid.
    pub(crate) fn done(&self, scenario: &Scenario) -> bool {
        self.invalid.is_some() || self.steps_done >= scenario.config.physics.steps()
    }

    /// The must-not-touch nodes, if a term reads them.
    #[inline(always)]
    pub(crate) fn no_touch<'a>(&self, scenario: &'a Scenario) -> &'a [usize] {
        if self.no_touch {
            &scenario.config.figure.no_touch
        } else {
            &[]
        }
    }

    /// Record a step that moved the centre of mass from `prev_x`, with the positions the
    /// step used.
    #[inline(always)]
    pub(crate) fn record(&mut self, world: &impl WorldView, prev_x: f64, no_touch: &[usize]) {
        // Lowest node (only when a term needs it) at the positions the step used.
        let lowest = if self.need_lowest {
            (0..world.node_count()).map(|i| world.node_y(i)).fold(f64::INFINITY, f64::min)
        } else {
            0.0
        };
        let airborne = self.need_airborne && !world.touching();
        let rate_sum = if self.need_effort { world.rate_sum() } else { 0.0 };
        self.rec.record(world, prev_x, lowest, airborne, rate_sum, no_touch);
    }

    /// Count down to the next control tick; at a tick (true), sense `world` and select the
    /// rule. The caller then opens the world's next force window.
    #[inline(always)]
    pub(crate) fn tick(&mut self, scenario: &Scenario, world: &impl WorldView, per_tick: usize) -> bool {
        self.until_tick -= 1;
        if self.until_tick != 0 {
            return false;
        }
        self.until_tick = per_tick;
        scenario.senses.measure(world, &mut self.sense);
        if let Some(controller) = self.controller.as_mut() {
            controller.select(&self.sense);
        }
        true
    }

    /// The evaluation of the motion so far (call when [`done`](Self::done)).
    pub(crate) fn finish(&self, scenario: &Scenario) -> Evaluation {
        let fitness = &scenario.config.fitness;
        let mut values = Vec::with_capacity(fitness.terms.len());
        if self.controller.is_none() {
            values.resize(fitness.terms.len(), 0.0);
            return Evaluation { fitness: f64::NEG_INFINITY, invalid: self.invalid, terms: values };
        }
        let score = fitness.score(&self.rec, &mut values);
        match self.invalid {
            Some(reason) => Evaluation { fitness: f64::NEG_INFINITY, invalid: Some(reason), terms: values },
            None if !score.is_finite() => {
                Evaluation { fitness: f64::NEG_INFINITY, invalid: Some(Invalid::NonFinite), terms: values }
            }
            None => Evaluation { fitness: score, invalid: None, terms: values },
        }
    }

    /// The behaviour descriptors of the finished motion (NaN when it is invalid).
    pub(crate) fn descriptors(&self, eval: &Evaluation) -> [f64; DESCRIPTOR_COUNT] {
        if eval.invalid.is_none() {
            describe(&self.rec)
        } else {
            [f64::NAN; DESCRIPTOR_COUNT]
        }
    }
}

impl Simulation {
    /// `describe`: gather what the behaviour descriptors need too (airborne steps).
    fn new(
        scenario: &Scenario,
        genome: &[f64],
        describe: bool,
        mut on_tick: impl FnMut(&World, &Controller, &[f64]),
    ) -> Simulation {
        let progress = Progress::new(scenario, genome, describe);
        let mut world = scenario.world0.clone();
        world.open_force_window();
        if let Some(controller) = &progress.controller {
            on_tick(&world, controller, &progress.sense);
        }
        Simulation { world, progress }
    }

    /// A simulation that continues `progress` from `world` (a lane's state moved to a world
    /// of its own).
    pub(crate) fn resume(world: World, progress: Progress) -> Simulation {
        Simulation { world, progress }
    }

    /// The controller and records, without the world.
    pub(crate) fn into_progress(self) -> Progress {
        self.progress
    }

    /// Steps simulated so far.
    pub fn steps_done(&self) -> usize {
        self.progress.steps_done
    }

    /// True when the motion is over: every step taken, or ended as invalid.
    pub fn done(&self, scenario: &Scenario) -> bool {
        self.progress.done(scenario)
    }

    /// Simulate up to `max_steps` more steps; `on_tick` sees every control tick, `on_step`
    /// every step. Returns [`done`](Self::done).
    pub fn advance(
        &mut self,
        scenario: &Scenario,
        max_steps: usize,
        mut on_tick: impl FnMut(&World, &Controller, &[f64]),
        on_step: impl FnMut(&World),
    ) -> bool {
        self.run(scenario, max_steps, |world, controller, sense| on_tick(world, controller, sense), on_step);
        self.done(scenario)
    }

    /// The evaluation loop: up to `max_steps` steps, `at_tick` after every control tick
    /// (with the controller, which it may change), `on_step` after every step.
    #[inline(always)]
    fn run(
        &mut self,
        scenario: &Scenario,
        max_steps: usize,
        mut at_tick: impl FnMut(&World, &mut Controller, &[f64]),
        mut on_step: impl FnMut(&World),
    ) {
        let steps = scenario.config.physics.steps();
        let per_tick = scenario.config.physics.steps_per_tick();
        let progress = &mut self.progress;
        let no_touch = progress.no_touch(scenario);
        if progress.controller.is_none() || progress.invalid.is_some() {
            return;
        }
        let world = &mut self.world;
        let end = steps.min(progress.steps_done.saturating_add(max_steps));
        while progress.steps_done < end {
            progress.steps_done += 1;
            let controller = progress.controller.as_ref().expect("a decoded genome");
            world.servo(controller.active_targets(), controller.active_approach());
            let prev_x = world.state.com.x;
            if let Err(reason) = world.step() {
                progress.invalid = Some(reason);
                break;
            }
            progress.record(&*world, prev_x, no_touch);
            on_step(world);
            if progress.tick(scenario, &*world, per_tick) {
                world.open_force_window();
                at_tick(world, progress.controller.as_mut().expect("a decoded genome"), &progress.sense);
            }
        }
    }

    /// The evaluation of the motion so far (call when [`done`](Self::done)).
    pub fn finish(&self, scenario: &Scenario) -> Evaluation {
        self.progress.finish(scenario)
    }

    /// Simulate to the end with the rule at each control tick given, not chosen: `rules[k]`
    /// is active from tick k (rule `rules[0]` from t = 0; the last one stays once the list
    /// ends). Open loop: the senses are measured but decide nothing. With the rules a
    /// closed-loop motion chose at another step, this replays that motion's commands at this
    /// scenario's step — what separates integration error from the controller's switching
    /// (a convergence study's first part). `on_step` sees the world after every step.
    pub fn advance_open_loop(&mut self, scenario: &Scenario, rules: &[usize], on_step: impl FnMut(&World)) {
        let rule_at = |k: usize| rules.get(k).or(rules.last()).copied().unwrap_or(0);
        if let Some(controller) = self.progress.controller.as_mut() {
            controller.active = rule_at(0);
        }
        let mut tick = 0;
        let given = |_: &World, controller: &mut Controller, _: &[f64]| {
            tick += 1;
            controller.active = rule_at(tick);
        };
        self.run(scenario, usize::MAX, given, on_step);
    }

    /// The behaviour descriptors of the finished motion (NaN when `eval` is invalid).
    fn descriptors(&self, eval: &Evaluation) -> [f64; DESCRIPTOR_COUNT] {
        self.progress.descriptors(eval)
    }
}

/// FNV-1a 64-bit hash of the little-endian bytes of a run of f64 values: the golden
/// fingerprint of a result, computed the same way by the vitest suite on the WASM build.
pub fn fnv1a_f64(values: &[f64]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for v in values {
        for b in v.to_bits().to_le_bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}
