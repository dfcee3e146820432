// Generated from the core's Rust types (wasm-core/src/typescript.rs) by ts-rs; do not edit.
// Regenerate: cd wasm-core && UPDATE_GENERATED=1 cargo test --release --lib typescript

/**
 * What a user configures: the figure, the physics and the fitness.
 */
export type Config = { 
/**
 * The figure.
 */
figure: Figure, 
/**
 * Physics parameters (every field optional, defaults in MODEL.md §2).
 */
physics?: PhysicsSettings, 
/**
 * The fitness function.
 */
fitness: Fitness, };

/**
 * A figure as the user describes it.
 */
export type Figure = { 
/**
 * Display name (rendered as text, never as markup).
 */
name: string, 
/**
 * The rods; nodes are numbered 0..=rods.len().
 */
rods: Array<Rod>, 
/**
 * Index of the reference rod.
 */
reference: number, 
/**
 * Nodes that must not touch the ground (a head, say), for fitness penalties.
 */
noTouch?: Array<number>, };

/**
 * One rigid rod: a uniform bar between two nodes.
 */
export type Rod = { 
/**
 * First node index.
 */
a: number, 
/**
 * Second node index.
 */
b: number, 
/**
 * Length in metres (typical 0.3–1.0).
 */
length: number, 
/**
 * Mass in kilograms (typical 0.5–2).
 */
mass: number, 
/**
 * Initial angle in radians: absolute (from +x, counter-clockwise) for the reference
 * rod, pointing from `a` to `b`; for every other rod its joint angle relative to the
 * parent rod, pointing away from the node it shares with the parent.
 */
angle: number, 
/**
 * Lower joint limit in radians (ignored for the reference rod).
 */
min?: number, 
/**
 * Upper joint limit in radians (ignored for the reference rod).
 */
max?: number, };

/**
 * Physics parameters. Units are SI.
 */
export type PhysicsSettings = { 
/**
 * Model choice.
 */
model?: PhysicsModel, 
/**
 * Time step in seconds. Usually 1/400 (2.5 ms), chosen by the convergence study on
 * evolved controllers in docs/physics.md. It should divide `control_interval`.
 */
dt?: number, 
/**
 * Simulated duration in seconds. Usually 5.
 */
duration?: number, 
/**
 * Seconds between controller ticks (sensing and rule switching). Usually 0.01.
 */
controlInterval?: number, 
/**
 * Gravitational acceleration, m/s². Usually 9.81.
 */
gravity?: number, 
/**
 * Joint speed cap ω_max, rad/s. Usually 10.
 */
omegaMax?: number, 
/**
 * Joint acceleration bound α_max, rad/s²: a joint's rate changes by at most
 * α_max·dt per step, and joints brake at this rate before their limits. Usually 120:
 * ω_max is reached in 83 ms; a 0.6 m limb accelerating at α_max loads the ground with
 * about L·α_max/g ≈ 7 body weights on top of the L·ω_max²/g ≈ 6 of a limb turning at
 * full speed. At 150 the best evolved jumps pushed off with up to 20.9 body weights
 * (20 ms average); at 120 they stay under 20 (docs/physics.md §2).
 */
alphaMax?: number, 
/**
 * Coulomb friction coefficient μ. Usually 1.0.
 */
friction?: number, 
/**
 * Contact solver tolerance: the solve stops once no contact impulse changes by more
 * than this fraction of the figure's weight impulse M·g·dt in a sweep. Usually 1e-6.
 */
contactTolerance?: number, 
/**
 * Contact solver cap on sweeps of its projected Gauss–Seidel stage per step. Usually
 * 64; that stage only runs when the active-set stage's modes did not settle.
 */
contactSweeps?: number, 
/**
 * Compliance of the active-set stage's rows, in units of 1/M (velocity per impulse).
 * Usually 1e-9: only there to make redundant contacts solvable (the least-norm split).
 */
contactCompliance?: number, 
/**
 * Guard: a node deeper below ground than this fraction of the figure's extent makes
 * the evaluation invalid. Usually 0.05 (rigid contact keeps nodes within about a
 * millimetre of the ground, so only a failed solve gets there).
 */
depthGuard?: number, 
/**
 * Guard: a node faster than this many times the figure's characteristic speed
 * ω_max·extent + √(2·g·extent) makes the evaluation invalid. Usually 4 (Mr. Star-Man:
 * 4 × 16.9 ≈ 68 m/s).
 */
speedGuard?: number, 
/**
 * Dynamic model: each joint's motor gives at most τ_max = `joint_strength`·M·g·ℓ of
 * torque, M the figure's mass and ℓ the length of the rod the joint turns. Usually
 * 0.8: a person's knee and hip give 250–300 N·m, 0.75–0.9 of body weight times thigh
 * length. Mr. Star-Man (5 kg, 0.6 m rods): 23.5 N·m per joint, 3 times what holding
 * its body on two splayed legs needs, 8 times holding a leg out level.
 */
jointStrength?: number, 
/**
 * Dynamic model: each joint's motor delivers at most P_max = `joint_power`·M·g·√(g·ℓ)
 * of power (its torque times the rate it drives). Usually 1.0: a jumper's knee peaks
 * near 1.5–2 kW (75 kg, 0.45 m thigh: 1.0–1.3 in these units), and a whole elite
 * jumper near 60 W/kg. Mr. Star-Man: 119 W per joint, two legs 48 W/kg.
 */
jointPower?: number, };

/**
 * Which physical model simulates the figure.
 */
export type PhysicsModel = "kinematicShape" | "dynamic";

/**
 * A fitness function: Σ weight × term.
 */
export type Fitness = { 
/**
 * The terms.
 */
terms: Array<WeightedTerm>, };

/**
 * A term with its weight.
 */
export type WeightedTerm = { 
/**
 * Weight; negative weights make penalties.
 */
weight: number, } & ({ "term": "maxHeight" } | { "term": "distance", 
/**
 * +1 rewards moving right, −1 left.
 */
direction?: number, } | { "term": "clearance" } | { "term": "airtime" } | { "term": "leap" } | { "term": "rotation", 
/**
 * +1 counts counter-clockwise turns, −1 clockwise.
 */
direction?: number, 
/**
 * Count the rotation only if the reference rod ends within `upright_tolerance`
 * of its initial orientation.
 */
uprightOnly?: boolean, 
/**
 * Tolerance for "upright", rad. Usually π/4.
 */
uprightTolerance?: number, } | { "term": "meanSpeed" } | { "term": "effort" } | { "term": "noTouch" });

/**
 * One term of the catalogue with its parameters.
 */
export type Term = { "term": "maxHeight" } | { "term": "distance", 
/**
 * +1 rewards moving right, −1 left.
 */
direction?: number, } | { "term": "clearance" } | { "term": "airtime" } | { "term": "leap" } | { "term": "rotation", 
/**
 * +1 counts counter-clockwise turns, −1 clockwise.
 */
direction?: number, 
/**
 * Count the rotation only if the reference rod ends within `upright_tolerance`
 * of its initial orientation.
 */
uprightOnly?: boolean, 
/**
 * Tolerance for "upright", rad. Usually π/4.
 */
uprightTolerance?: number, } | { "term": "meanSpeed" } | { "term": "effort" } | { "term": "noTouch" };

/**
 * Everything a run depends on.
 */
export type RunSpec = { 
/**
 * Figure, physics and fitness.
 */
config: Config, 
/**
 * The search algorithm.
 */
algorithm: Algorithm, 
/**
 * Fitness evaluations allowed.
 */
budget: number, 
/**
 * Seed of the run.
 */
seed: number, 
/**
 * A behaviour grid to map every evaluation on (MODEL.md §5.7): what MAP-Elites fills
 * (the default grid when absent), and for any other algorithm a map of what it found.
 */
grid?: Grid, };

/**
 * The algorithm of a run: a named preset of the study, or explicit parameters.
 */
export type Algorithm = { 
/**
 * Preset name (case-insensitive), see [`preset_names`].
 */
preset: string, } | AlgorithmSpec;

/**
 * An algorithm and its parameters. Absent fields are "not applicable" (or, for the
 * secondary parameters, "use the default"); a field the algorithm does not use is an
 * error in [`AlgorithmSpec::build`], so a misplaced parameter never goes unnoticed.
 */
export type AlgorithmSpec = { 
/**
 * The algorithm.
 */
algorithm: AlgorithmId, 
/**
 * Population size: per generation (gga, ep1), kept (ssga, ep2, sphc), per deme
 * (dga), 1 (shc), λ (cmaes, optional: default 4 + ⌊3 ln n⌋).
 */
population?: number, 
/**
 * Probability that the mutation operator is applied to a genome.
 */
mutationRate?: number, 
/**
 * Probability that the crossover operator is applied to a pair.
 */
crossoverRate?: number, 
/**
 * Number of demes (dga).
 */
demes?: number, 
/**
 * Probability that a deme sends two migrants after a step (dga).
 */
migrationRate?: number, 
/**
 * Rounds per migration epoch (dga; default 1).
 */
migrationInterval?: number, 
/**
 * Generations between reseedings (sphc).
 */
reseedInterval?: number, 
/**
 * Linear rank selection pressure in [1, 2] (ssga, dga, ep2; default 2).
 */
selectionPressure?: number, 
/**
 * Torus columns (pga; default 20).
 */
gridWidth?: number, 
/**
 * Torus rows (pga; default 20).
 */
gridHeight?: number, 
/**
 * Initial step size in normalised coordinates (cmaes; default 0.3).
 */
sigma0?: number, 
/**
 * Random genomes evaluated before selection starts (mapelites; default 1000).
 */
initialSamples?: number, 
/**
 * Keep a child as good as the current genome (≥, not the study's >) (shc, sphc).
 */
acceptEqual?: boolean, 
/**
 * What the roulette wheel weighs parents by (gga, ep1; default shifted).
 */
roulette?: RouletteWeights, 
/**
 * Evaluate unchanged copies of a parent again (gga, ssga; default true).
 */
reevaluateClones?: boolean, 
/**
 * Probability that a box dimension drawn from the initial distribution (an initial
 * genome, a mutation's re-draw) is "don't care" (every algorithm; default 0.75, MODEL.md §3.5).
 */
dontCare?: number, };

/**
 * Which algorithm a spec runs.
 */
export type AlgorithmId = "rgt" | "gga" | "ssga" | "dga" | "ep1" | "ep2" | "shc" | "sphc" | "pga" | "cmaes" | "sepcmaes" | "mapelites";

/**
 * What a roulette wheel weighs genomes by.
 */
export type RouletteWeights = "shifted" | "raw";

/**
 * A grid over two descriptors; cell `bin_x + bins_x · bin_y`.
 */
export type Grid = { 
/**
 * The horizontal axis.
 */
x: GridAxis, 
/**
 * The vertical axis.
 */
y: GridAxis, };

/**
 * One axis of a grid: a descriptor's range cut into equal bins. Values outside the range
 * fall into the outermost bins.
 */
export type GridAxis = { 
/**
 * The descriptor along this axis.
 */
descriptor: Descriptor, 
/**
 * Lower edge of the first bin (in the descriptor's unit).
 */
min: number, 
/**
 * Upper edge of the last bin.
 */
max: number, 
/**
 * Number of bins, 1 to [`MAX_BINS`].
 */
bins: number, };

/**
 * One behaviour descriptor.
 */
export type Descriptor = "airtime" | "distance" | "peakHeight" | "contacts" | "rotation";

/**
 * What [`presets_json`] returns.
 */
export type Presets = { 
/**
 * The figure presets.
 */
figures: Array<FigurePreset>, 
/**
 * The problem presets.
 */
problems: Array<ProblemPreset>, 
/**
 * The default physics settings, every field given.
 */
physics: PhysicsSettings, 
/**
 * The default configuration.
 */
defaultConfig: Config, };

/**
 * A figure preset.
 */
export type FigurePreset = { 
/**
 * Stable id, e.g. `"star-man"`.
 */
id: string, 
/**
 * Display name (the figure's own).
 */
name: string, 
/**
 * The figure.
 */
figure: Figure, };

/**
 * A problem preset: a fitness with a name.
 */
export type ProblemPreset = { 
/**
 * Stable id, e.g. `"jump"`.
 */
id: string, 
/**
 * Display name.
 */
name: string, 
/**
 * The fitness in words ([`fitness::Fitness::describe`]).
 */
description: string, 
/**
 * The fitness.
 */
fitness: Fitness, };

/**
 * One of the algorithm presets [`algorithm_presets_json`] lists.
 */
export type AlgorithmPreset = { 
/**
 * Preset name, e.g. `"SPHC-1"`.
 */
name: string, 
/**
 * Its parameters.
 */
spec: AlgorithmSpec, };

/**
 * What [`validate_figure`] returns.
 */
export type FigureCheck = { 
/**
 * True when the figure is valid.
 */
ok: boolean, 
/**
 * What is wrong, most fundamental first (kind `"parse"` when the JSON does not parse).
 */
errors: Array<FigureError>, };

/**
 * What is wrong with a figure; each error points at the offending rod or node.
 */
export type FigureError = { 
/**
 * Machine-readable kind, e.g. `"cycle"`, `"disconnected"`, `"length"`.
 */
kind: string, 
/**
 * The offending rod, if any.
 */
rod: number | null, 
/**
 * The offending node, if any.
 */
node: number | null, 
/**
 * A sentence for the user.
 */
message: string, };

/**
 * Offsets and ranges of the genome for one figure.
 */
export type GenomeLayout = { 
/**
 * Number of rules (10).
 */
rules: number, 
/**
 * Sense variables per rule box (2n + 2).
 */
senses: number, 
/**
 * Joint angles (n − 1).
 */
joints: number, 
/**
 * Rods of the figure.
 */
rods: number, 
/**
 * Rod of each joint.
 */
jointRods: Array<number>, 
/**
 * Joint limits, rad, per joint.
 */
jointLimits: Array<[number, number]>, 
/**
 * Genes per rule (2S + J + 1).
 */
ruleLen: number, 
/**
 * Names of the sense variables, for display.
 */
senseNames: Array<string>, };

/**
 * A motion's audit: its physical record and its fitness under varied physics.
 */
export type Audit = { 
/**
 * The motion at the configured physics.
 */
stats: MotionStats, 
/**
 * The fitness at a finer step and with each contact parameter scaled by ¼ and 4.
 */
variants: Array<Variant>, };

/**
 * What happened physically in one motion.
 */
export type MotionStats = { 
/**
 * Fitness (−∞ when invalid; serialised as null).
 */
fitness: number | null, 
/**
 * Why the motion is invalid, if it is.
 */
invalid: string | null, 
/**
 * Highest push-off force: the summed ground force averaged over [`PUSH_WINDOW`] while
 * the figure pushes off (every step of the window in contact, with the centre of mass
 * rising and no node landing), in body weights.
 */
pushForce: number, 
/**
 * Largest impulse of a step in which a node lands (its first two steps on the ground),
 * summed over all nodes, in body-weight seconds (N·s / (M·g)). A rigid contact takes
 * up a landing at once, so these are impulses, not bounded forces.
 */
landingImpulse: number, 
/**
 * Airborne phases lasting at least [`PUSH_WINDOW`].
 */
flights: number, 
/**
 * Fastest upward centre-of-mass speed at a take-off, m/s (0 without one).
 */
takeoffSpeed: number, 
/**
 * The figure's kinematic bound at that take-off ([`World::takeoff_bound`]), m/s.
 */
takeoffBound: number, 
/**
 * Largest ratio of take-off speed to the kinematic bound over all take-offs.
 */
takeoffRatio: number, 
/**
 * Steps whose contact solve needed the Gauss–Seidel stage.
 */
unsettledSteps: number, 
/**
 * Highest summed ground force averaged over [`PUSH_WINDOW`], over every step, landings
 * included, in body weights.
 */
windowForce: number, 
/**
 * Highest summed ground force of one step (its impulse / dt), in body weights: for a
 * landing an impulse, which grows as 1/dt.
 */
stepForce: number, 
/**
 * Take-off speed against the fastest the figure's strength allows at the take-off with
 * the fastest ratio: by work and energy, ½·M·v² ≤ E₀ − M·g·y + Σ P_max·T, with E₀ the
 * mechanical energy when the stance began, y the centre of mass's height at take-off and
 * T the stance's duration (every motor at full power throughout), m/s. Computed for
 * either model with the settings' joint power (for the study's servos: what a figure of
 * that strength could do).
 */
strengthBound: number, 
/**
 * Largest ratio of take-off speed to [`strength_bound`](Self::strength_bound).
 */
strengthRatio: number, 
/**
 * Dynamic model: the motors' work over the motion, J.
 */
motorWork: number, 
/**
 * Dynamic model: the ground's largest work in a step, J (≤ 0 up to rounding).
 */
contactWork: number, 
/**
 * Dynamic model: the energy balance's largest residual in a step, J (≤ 0 up to rounding).
 */
energyResidual: number, 
/**
 * Dynamic model: energy the steps' correction removed over the motion, J.
 */
energyCorrection: number, 
/**
 * Dynamic model: the largest power a motor delivered, per kilogram of the figure, W/kg.
 */
peakPower: number, };

/**
 * One variant of the physics an audit re-simulates with.
 */
export type Variant = { 
/**
 * What was changed, e.g. `"dt/4"` or `"contactTolerance×4"`.
 */
name: string, 
/**
 * The fitness there (null when invalid).
 */
fitness: number | null, 
/**
 * Relative change against the audited fitness, |f′ − f| / |f| (∞, serialised as
 * null, when exactly one of them is invalid).
 */
change: number | null, };
