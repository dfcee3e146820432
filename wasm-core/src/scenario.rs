//! A validated configuration (figure, physics, fitness) ready to evaluate genomes:
//! `evaluate` for a fitness, `trace` for frames to replay.

use crate::controller::sense::Senses;
use crate::controller::{Controller, GenomeLayout, GenomeOps};
use crate::figure::{Figure, FigureError, Topology};
use crate::fitness::{Fitness, Recorder, Term};
use crate::physics::{Invalid, PhysicsSettings, World};
use crate::rng::Rng;
use crate::search::Operators;
use serde::{Deserialize, Serialize};

/// What a user configures: the figure, the physics and the fitness.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct Config {
    /// The figure.
    pub figure: Figure,
    /// Physics parameters (every field optional, defaults in MODEL.md §2).
    #[serde(default)]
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

    /// Simulate `genome`; `on_tick` sees the world and controller at t = 0 and after every
    /// control tick, `on_step` the world after every step.
    fn simulate(
        &self,
        genome: &[f64],
        mut on_tick: impl FnMut(&World, &Controller, &[f64]),
        mut on_step: impl FnMut(&World),
    ) -> Evaluation {
        let fitness = &self.config.fitness;
        let mut values = Vec::with_capacity(fitness.terms.len());
        let mut controller = match Controller::new(&self.layout, genome) {
            Ok(c) => c,
            Err(reason) => {
                values.resize(fitness.terms.len(), 0.0);
                return Evaluation { fitness: f64::NEG_INFINITY, invalid: Some(reason), terms: values };
            }
        };
        controller.prepare(self.config.physics.dt);
        let mut world = self.world0.clone();
        let mut rec = Recorder::new(&world);
        // What only some terms need is gathered only for them.
        let uses = |term: fn(&Term) -> bool| fitness.terms.iter().any(|t| term(&t.term));
        let no_touch: &[usize] = if uses(|t| matches!(t, Term::NoTouch)) { &self.config.figure.no_touch } else { &[] };
        let need_effort = uses(|t| matches!(t, Term::Effort));
        let need_airborne = uses(|t| matches!(t, Term::Airtime | Term::Leap));
        let need_lowest = uses(|t| matches!(t, Term::Clearance));
        let mut sense = vec![0.0; self.layout.senses];
        self.senses.measure(&world, &mut sense);
        world.open_force_window();
        on_tick(&world, &controller, &sense);
        let steps = self.config.physics.steps();
        let per_tick = self.config.physics.steps_per_tick();
        let mut invalid = None;
        let mut until_tick = per_tick;
        for _ in 0..steps {
            world.servo(controller.active_targets(), controller.active_approach());
            let prev_x = world.state.com.x;
            if let Err(reason) = world.step() {
                invalid = Some(reason);
                break;
            }
            // Lowest node (only when a term needs it) at the positions the step used.
            let lowest = if need_lowest {
                (0..world.node_count()).map(|i| world.node(i).y).fold(f64::INFINITY, f64::min)
            } else {
                0.0
            };
            let airborne = need_airborne && !world.touching();
            let rate_sum = if need_effort { world.rate_sum() } else { 0.0 };
            rec.record(&world, prev_x, lowest, airborne, rate_sum, no_touch);
            on_step(&world);
            until_tick -= 1;
            if until_tick == 0 {
                until_tick = per_tick;
                self.senses.measure(&world, &mut sense);
                world.open_force_window();
                controller.select(&sense);
                on_tick(&world, &controller, &sense);
            }
        }
        let score = fitness.score(&rec, &mut values);
        match invalid {
            Some(reason) => Evaluation { fitness: f64::NEG_INFINITY, invalid: Some(reason), terms: values },
            None if !score.is_finite() => {
                Evaluation { fitness: f64::NEG_INFINITY, invalid: Some(Invalid::NonFinite), terms: values }
            }
            None => Evaluation { fitness: score, invalid: None, terms: values },
        }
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
        let eval = self.simulate(
            genome,
            |world, controller, sense| {
                let mut w = world.clone();
                w.refresh();
                frames.push(Frame {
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
                });
            },
            |_| {},
        );
        (eval, frames)
    }

    /// Evaluate and return the trace in flat form: header `[nodeCount, senseLen,
    /// frameCount, frameStride, valid, reasonCode, fitness, termCount]`, the term values,
    /// then per frame `[time, rule, comX, comY, x₀, y₀, …, S₀, S₁, …]`.
    pub fn trace_flat(&self, genome: &[f64]) -> Vec<f64> {
        let (eval, frames) = self.trace(genome);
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
        for f in &frames {
            out.extend_from_slice(&[f.time, f.rule as f64, f.com[0], f.com[1]]);
            for p in &f.nodes {
                out.extend_from_slice(p);
            }
            out.extend_from_slice(&f.sense);
        }
        out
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
