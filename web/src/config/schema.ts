/**
 * The shareable configuration as a versioned schema (valibot): everything a run depends
 * on — figure, physics settings, fitness, algorithm and its parameters, budget, seed —
 * plus the physics version it was made with and, optionally, an evolved genome.
 *
 * Every value that comes from outside (a link, localStorage, a gallery file) passes
 * through {@link parseSharedState} before the app touches it. The bounds here are the
 * core's (limits and parameter ranges come from the generated catalogue, the core's own
 * tables) plus the app's caps on what crosses a link (short names, bounded sizes); the WASM
 * core's own validation (`new Core`, `new SearchRun`) still has the last word, see
 * `checkWithCore` in ./core-check.ts.
 *
 * Field names follow the core's JSON exactly (camelCase throughout), and tsc checks that
 * each schema accepts exactly the core's type, generated from its Rust types
 * ({@link SchemasAreTheCoreTypes}).
 *
 * Runtime-agnostic: no DOM, usable from the page, workers and the Node CLI.
 */
import * as v from 'valibot';
import { CATALOGUE } from '../generated/catalogue';
import type { PhysicsModel } from '../generated/core-types';
import type * as Core from '../generated/core-types';
import type { Expect, Same } from './same-type';

/** Version of the shared-state schema (the `v` field and the link's `v<version>.` prefix). */
export const SCHEMA_VERSION = 2 as const;

const CORE_LIMITS = CATALOGUE.limits;

/** Caps applied to everything decoded. */
export const LIMITS = {
  /** Rods per figure (the core's). */
  maxRods: CORE_LIMITS.maxRods,
  /** Rod length and mass ranges (the core's). */
  rodLength: CORE_LIMITS.rodLength,
  rodMass: CORE_LIMITS.rodMass,
  /** Characters in a figure name or a title. */
  maxNameLength: 80,
  /** Characters in a whole link. */
  maxUrlLength: 32_768,
  /** Bytes of JSON after decompression (a compression bomb stops here). */
  maxJsonBytes: 262_144,
  /** Fitness terms (the core's). */
  maxTerms: CORE_LIMITS.maxTerms,
  /** Genes in a shared genome (16 rods × 10 rules need 840). */
  maxGenes: 4096,
  /** Evaluations per run (the core's). */
  maxBudget: CORE_LIMITS.maxBudget,
  /** Largest population, deme count × population, or grid cells an algorithm may ask for (the core's). */
  maxPopulation: CORE_LIMITS.maxPopulation,
  /** Largest seed: seeds are whole numbers that JSON carries exactly. */
  maxSeed: Number.MAX_SAFE_INTEGER,
  /** Largest physics version a link may name. */
  maxPhysicsVersion: 1_000_000,
} as const;

const fmt = (x: unknown): string => (typeof x === 'number' ? String(x) : typeof x === 'string' ? JSON.stringify(x.slice(0, 40)) : typeof x);

const notANumber = (what: string) => (i: v.BaseIssue<unknown>) =>
  `${what} must be ${typeof i.input === 'number' ? 'a finite number' : 'a number'} (got ${fmt(i.input)})`;

/** A finite number in [lo, hi]; the message names the range and the value given. */
export const finiteIn = (lo: number, hi: number, what: string) =>
  v.pipe(
    v.number(notANumber(what)),
    v.finite((i) => `${what} must be a finite number (got ${fmt(i.input)})`),
    v.minValue(lo, (i) => `${what} must be at least ${lo} (got ${fmt(i.input)})`),
    v.maxValue(hi, (i) => `${what} must be at most ${hi} (got ${fmt(i.input)})`),
  );

export const intIn = (lo: number, hi: number, what: string) =>
  v.pipe(
    v.number(notANumber(what)),
    v.integer((i) => `${what} must be a whole number (got ${fmt(i.input)})`),
    v.minValue(lo, (i) => `${what} must be at least ${lo} (got ${fmt(i.input)})`),
    v.maxValue(hi, (i) => `${what} must be at most ${hi} (got ${fmt(i.input)})`),
  );

/**
 * Plain text of at most {@link LIMITS.maxNameLength} characters, with no markup
 * characters and no control characters. (Names are also always rendered as text, never
 * as markup; refusing `<` and `>` makes a hostile link visible as such.)
 */
// biome-ignore lint/suspicious/noControlCharactersInRegex: finding control characters is what the pattern is for
const CONTROL = /[\u0000-\u001f\u007f-\u009f\u2028\u2029\u202a-\u202e\u2066-\u2069]/;
export const nameSchema = (what: string) =>
  v.pipe(
    v.string((i) => `${what} must be text (got ${fmt(i.input)})`),
    v.maxLength(
      LIMITS.maxNameLength,
      (i) => `${what} is ${(i.input as string).length} characters long; at most ${LIMITS.maxNameLength} are allowed`,
    ),
    v.check((s) => !/[<>]/.test(s), `${what} contains markup characters (< or >); names must be plain text`),
    v.check((s) => !CONTROL.test(s), `${what} contains control characters; names must be plain text`),
  );

const ANGLE = 100; // the core refuses |angle| > 100 rad
const nodeIndex = intIn(0, LIMITS.maxRods, 'a node index');

export const RodSchema = v.strictObject(
  {
    a: nodeIndex,
    b: nodeIndex,
    length: finiteIn(LIMITS.rodLength.min, LIMITS.rodLength.max, 'a rod length (m)'),
    mass: finiteIn(LIMITS.rodMass.min, LIMITS.rodMass.max, 'a rod mass (kg)'),
    angle: finiteIn(-ANGLE, ANGLE, 'a rod angle (rad)'),
    min: v.optional(finiteIn(-ANGLE, ANGLE, 'a joint limit (rad)')),
    max: v.optional(finiteIn(-ANGLE, ANGLE, 'a joint limit (rad)')),
  },
  objectMessage('a rod'),
);

export const FigureSchema = v.strictObject(
  {
    name: nameSchema('the figure name'),
    rods: v.pipe(
      v.array(RodSchema, 'the rods must be a list'),
      v.minLength(1, 'the figure has no rods; it needs at least one'),
      v.maxLength(LIMITS.maxRods, (i) => `the figure has ${(i.input as unknown[]).length} rods; at most ${LIMITS.maxRods} are allowed`),
    ),
    reference: intIn(0, LIMITS.maxRods - 1, 'the reference rod'),
    noTouch: v.optional(
      v.pipe(
        v.array(nodeIndex, 'noTouch must be a list of node indices'),
        v.maxLength(LIMITS.maxRods + 1, 'noTouch lists more nodes than a figure has'),
      ),
    ),
  },
  objectMessage('the figure'),
);

const weight = finiteIn(-1e6, 1e6, 'a fitness weight');
const direction = v.picklist([1, -1], (i) => `a direction must be 1 or -1 (got ${fmt(i.input)})`);

/** The core's fitness term kinds, in its order. */
export const TERM_KINDS = CATALOGUE.terms.map((t) => t.term);

/** One weighted term of the fitness catalogue (MODEL.md §4), as the core spells it. */
export const TermSchema = v.variant(
  'term',
  [
    v.strictObject({ term: v.literal('maxHeight'), weight }),
    v.strictObject({ term: v.literal('distance'), weight, direction: v.optional(direction) }),
    v.strictObject({ term: v.literal('clearance'), weight }),
    v.strictObject({ term: v.literal('airtime'), weight }),
    v.strictObject({ term: v.literal('leap'), weight }),
    v.strictObject({
      term: v.literal('rotation'),
      weight,
      direction: v.optional(direction),
      uprightOnly: v.optional(v.boolean('uprightOnly must be true or false')),
      uprightTolerance: v.optional(finiteIn(0, Math.PI, 'the upright tolerance (rad)')),
    }),
    v.strictObject({ term: v.literal('meanSpeed'), weight }),
    v.strictObject({ term: v.literal('effort'), weight }),
    v.strictObject({ term: v.literal('noTouch'), weight }),
  ],
  (i) =>
    typeof i.input === 'object' && i.input !== null
      ? `unknown fitness term ${fmt((i.input as { term?: unknown }).term)}`
      : `unknown fitness term ${fmt(i.input)}; known: ${TERM_KINDS.join(', ')}`,
);

export const FitnessSchema = v.strictObject(
  {
    terms: v.pipe(
      v.array(TermSchema, 'the fitness terms must be a list'),
      v.minLength(1, 'the fitness has no terms; it needs at least one'),
      v.maxLength(LIMITS.maxTerms, (i) => `the fitness has ${(i.input as unknown[]).length} terms; at most ${LIMITS.maxTerms} are allowed`),
    ),
  },
  objectMessage('the fitness'),
);

/** A number in a range of the core's tables (integer ranges take whole numbers only). */
type CoreRange = { readonly name: string; readonly min: number; readonly max: number; readonly integer: boolean; readonly unit: string };
const inRange = (r: CoreRange, what: string) => (r.integer ? intIn(r.min, r.max, what) : finiteIn(r.min, r.max, what));
/** Optional fields, one per range, named as the core names them. */
function optionalFields<R extends CoreRange>(ranges: readonly R[], what: (r: R) => string) {
  return Object.fromEntries(ranges.map((r) => [r.name, v.optional(inRange(r, what(r)))])) as {
    [K in R['name']]: v.OptionalSchema<ReturnType<typeof finiteIn>, undefined>;
  };
}

type PhysicsRange = (typeof CATALOGUE.physics.ranges)[number];
/** The core's physics models: the study's servos and the strength-limited articulated model. */
export const PHYSICS_MODELS = ['kinematicShape', 'dynamic'] as const satisfies readonly PhysicsModel[];
/** Physics settings; absent fields take the core's defaults, ranges are the core's. */
export const PhysicsSchema = v.strictObject(
  {
    model: v.optional(v.picklist(PHYSICS_MODELS, `physics.model must be one of ${PHYSICS_MODELS.map((m) => `"${m}"`).join(', ')}`)),
    ...optionalFields<PhysicsRange>(CATALOGUE.physics.ranges, (r) => `physics.${r.name}${r.unit ? ` (${r.unit})` : ''}`),
  },
  objectMessage('the physics settings'),
);

export const ConfigSchema = v.strictObject(
  {
    figure: FigureSchema,
    physics: v.optional(PhysicsSchema, {}),
    fitness: FitnessSchema,
  },
  objectMessage('the configuration'),
);

/** The core's algorithm ids. */
export const ALGORITHM_IDS = CATALOGUE.algorithms.map((a) => a.id);

type ParameterRange = (typeof CATALOGUE.algorithmParameters)[number];
/** Explicit algorithm parameters (the core's AlgorithmSpec; ranges are the core's). */
export const AlgorithmSpecSchema = v.pipe(
  v.strictObject(
    {
      algorithm: v.picklist(ALGORITHM_IDS, (i) => `unknown algorithm ${fmt(i.input)}; known: ${ALGORITHM_IDS.join(', ')}`),
      ...optionalFields<ParameterRange>(CATALOGUE.algorithmParameters, (r) => r.name),
      // Ablations of the study's defaults (the core's list; which algorithm takes which, the core checks).
      acceptEqual: v.optional(v.boolean('acceptEqual must be true or false')),
      roulette: v.optional(v.picklist(['shifted', 'raw'], 'roulette must be "shifted" or "raw"')),
      reevaluateClones: v.optional(v.boolean('reevaluateClones must be true or false')),
      dontCare: v.optional(finiteIn(0, 1, 'dontCare (a probability)')),
    },
    objectMessage('the algorithm'),
  ),
  v.check(
    (s) => (s.demes ?? 1) * (s.population ?? 1) <= LIMITS.maxPopulation,
    `demes × population must be at most ${LIMITS.maxPopulation}`,
  ),
  v.check(
    (s) => (s.gridWidth ?? 20) * (s.gridHeight ?? 20) <= LIMITS.maxPopulation,
    `gridWidth × gridHeight must be at most ${LIMITS.maxPopulation}`,
  ),
);

/** A named preset of the study (checked against the core's list by the core). */
export const AlgorithmPresetSchema = v.strictObject(
  {
    preset: v.pipe(
      v.string('the algorithm preset must be a name'),
      v.maxLength(32, 'the algorithm preset name is too long'),
      v.regex(/^[A-Za-z0-9-]+$/, (i) => `unknown algorithm preset ${fmt(i.input)}`),
    ),
  },
  'an algorithm preset takes only a name',
);

export const AlgorithmSchema = v.union([AlgorithmPresetSchema, AlgorithmSpecSchema], (i) => {
  // Report the more specific of the two failures.
  const input = i.input as Record<string, unknown> | null;
  if (input && typeof input === 'object' && 'preset' in input) return 'the algorithm preset must be a plain name like "SPHC-1"';
  const issue = i.issues?.find((x) => x.kind !== 'schema' || x.type !== 'strict_object') ?? i.issues?.[i.issues.length - 1];
  return issue?.message ?? 'the algorithm must be {preset} or {algorithm, …parameters}';
});

/** What a genome looks like once decoded. */
export const GenomeSchema = v.pipe(
  v.array(finiteIn(-1e6, 1e6, 'a gene'), 'the genome must be a list of numbers'),
  v.minLength(1, 'the genome is empty'),
  v.maxLength(LIMITS.maxGenes, (i) => `the genome has ${(i.input as unknown[]).length} genes; at most ${LIMITS.maxGenes} are allowed`),
);

/** The shared state, version {@link SCHEMA_VERSION}. */
export const SharedStateSchema = v.strictObject(
  {
    v: v.literal(SCHEMA_VERSION, (i) => `schema version ${fmt(i.input)} is not ${SCHEMA_VERSION}`),
    physicsVersion: intIn(0, LIMITS.maxPhysicsVersion, 'the physics version'),
    title: v.optional(nameSchema('the title')),
    config: ConfigSchema,
    algorithm: AlgorithmSchema,
    budget: intIn(1, LIMITS.maxBudget, 'the budget (evaluations)'),
    seed: intIn(0, LIMITS.maxSeed, 'the seed'),
    genome: v.optional(GenomeSchema),
    /** Fitness of `genome` when it was shared (null: the evaluation was invalid). */
    fitness: v.optional(v.nullable(finiteIn(-1e12, 1e12, 'the recorded fitness'))),
  },
  objectMessage('the shared state'),
);

// The configuration's types are the core's, generated from its Rust types; the schemas
// above are checked against them below.
export type { AlgorithmSpec, Config, Figure, Fitness, PhysicsModel, PhysicsSettings, Rod } from '../generated/core-types';
/** One weighted term of the fitness, as the core spells it. */
export type FitnessTerm = Core.WeightedTerm;
export type TermKind = FitnessTerm['term'];
/** An algorithm preset by name, or an algorithm with its parameters. */
export type AlgorithmChoice = Core.Algorithm;
export type SharedState = v.InferOutput<typeof SharedStateSchema>;

/** A term with its direction narrowed to ±1, as the schema has it. */
type UnitDirection<T> = T extends unknown ? ('direction' extends keyof T ? Omit<T, 'direction'> & { direction?: 1 | -1 } : T) : never;
type SchemaFitness = { terms: UnitDirection<Core.WeightedTerm>[] };
type SchemaConfig = Omit<Core.Config, 'fitness'> & { fitness: SchemaFitness };

/**
 * Checked by tsc: each schema accepts exactly the core's type (../generated/core-types.ts),
 * so a field that one side has and the other lacks fails the build. Where a schema differs
 * on purpose, the comparison spells out how.
 */
export type SchemasAreTheCoreTypes = [
  Expect<Same<v.InferOutput<typeof RodSchema>, Core.Rod>>,
  Expect<Same<v.InferOutput<typeof FigureSchema>, Core.Figure>>,
  Expect<Same<v.InferOutput<typeof PhysicsSchema>, Core.PhysicsSettings>>,
  // The app offers a direction of exactly ±1; the core takes any finite factor.
  Expect<Same<v.InferOutput<typeof TermSchema>, UnitDirection<Core.WeightedTerm>>>,
  Expect<Same<v.InferOutput<typeof FitnessSchema>, SchemaFitness>>,
  // Absent physics are optional going in, as for the core, and {} (the core's defaults) coming out.
  Expect<Same<v.InferInput<typeof ConfigSchema>, SchemaConfig>>,
  Expect<Same<v.InferOutput<typeof ConfigSchema>, Required<SchemaConfig>>>,
  Expect<Same<v.InferOutput<typeof AlgorithmSpecSchema>, Core.AlgorithmSpec>>,
  Expect<Same<v.InferOutput<typeof AlgorithmSchema>, Core.Algorithm>>,
  // A shared state carries a run of the core's, without a behaviour grid (archive files carry those).
  Expect<
    Same<
      Pick<v.InferInput<typeof SharedStateSchema>, 'config' | 'algorithm' | 'budget' | 'seed'>,
      Omit<Core.RunSpec, 'grid' | 'config'> & { config: SchemaConfig }
    >
  >,
];

export type Parsed<T> = { ok: true; value: T } | { ok: false; error: string };

/** "figure.rods[3].mass" style path of a valibot issue. */
export function issuePath(issue: v.BaseIssue<unknown>): string {
  let out = '';
  for (const item of issue.path ?? []) {
    const key = (item as { key?: unknown }).key;
    if (typeof key === 'number') out += `[${key}]`;
    else if (typeof key === 'string') out += out ? `.${key}` : key;
  }
  return out;
}

/** What one item of a list is called, by the list's field name. */
const ITEM_NAMES: Record<string, string> = {
  rods: 'rod',
  terms: 'term',
  noTouch: 'must-not-touch node',
  genome: 'gene',
  entries: 'entry',
  elites: 'elite',
  presets: 'preset',
  targets: 'target',
};

/**
 * Where an issue is, in words a person reads ("entry 3, rod 1"), not as a schema path
 * ("entries[2].state.config.figure.rods[0].mass"): the numbered items on the way, counted
 * from 1. Empty when the issue is about no numbered item (its message names the field).
 */
export function issuePlace(issue: v.BaseIssue<unknown>): string {
  const parts: string[] = [];
  let parent = '';
  for (const item of issue.path ?? []) {
    const key = (item as { key?: unknown }).key;
    if (typeof key === 'number') parts.push(`${ITEM_NAMES[parent] ?? 'item'} ${key + 1}`);
    else if (typeof key === 'string') parent = key;
  }
  return parts.join(', ');
}

const shown = (x: unknown): string => {
  if (x === undefined) return 'nothing';
  if (x === null) return 'null';
  if (typeof x === 'string') return JSON.stringify(x.length > 24 ? `${x.slice(0, 24)}…` : x);
  if (typeof x === 'number' || typeof x === 'boolean') return String(x);
  return Array.isArray(x) ? 'a list' : 'an object';
};

const unquote = (s: string): string => s.replace(/^"(.*)"$/, '$1');

/** valibot's own wording ("Invalid key: Expected … but received …") in plain words; a schema's own message as it is. */
function issueMessage(issue: v.BaseIssue<unknown>): string {
  if (!issue.message.startsWith('Invalid ')) return issue.message;
  const last = issue.path?.[issue.path.length - 1] as { key?: unknown } | undefined;
  if (issue.expected === 'never' && typeof last?.key === 'string') return `“${last.key}” is not a field EvoMotion knows`;
  if (issue.input === undefined && typeof last?.key === 'string') return `the field “${last.key}” is missing`;
  if (issue.input === undefined && issue.expected?.startsWith('"')) return `the field “${unquote(issue.expected)}” is missing`;
  const field = typeof last?.key === 'string' ? `“${last.key}” ` : '';
  return `${field}should be ${issue.expected ? unquote(issue.expected).replace(/\|/g, ' or ') : 'something else'}, not ${shown(issue.input)}`;
}

/** One sentence from valibot's issues: the first issue, with where it is (no full stop: the caller ends the sentence). */
export function describeIssues(issues: readonly v.BaseIssue<unknown>[]): string {
  const first = issues[0];
  if (!first) return 'the data does not match the expected form';
  const where = issuePlace(first);
  const more = issues.length > 1 ? ` (and ${issues.length - 1} more problem${issues.length > 2 ? 's' : ''})` : '';
  return `${where ? `${where}: ` : ''}${issueMessage(first).replace(/[.]+$/, '')}${more}`;
}

/** Validate anything against a schema; never throws. */
export function parseWith<S extends v.GenericSchema>(schema: S, input: unknown): Parsed<v.InferOutput<S>> {
  try {
    const result = v.safeParse(schema, input, { abortPipeEarly: true });
    return result.success ? { ok: true, value: result.output } : { ok: false, error: describeIssues(result.issues) };
  } catch (error) {
    return { ok: false, error: `the data could not be checked (${error instanceof Error ? error.message : String(error)})` };
  }
}

export const parseSharedState = (input: unknown): Parsed<SharedState> => parseWith(SharedStateSchema, input);
export const parseFigure = (input: unknown): Parsed<Core.Figure> => parseWith(FigureSchema, input);
export const parseFitness = (input: unknown): Parsed<Core.Fitness> => parseWith(FitnessSchema, input);
export const parseConfig = (input: unknown): Parsed<Core.Config> => parseWith(ConfigSchema, input);

/** Messages of a strict object: not an object, a missing field, or an unknown field. */
function objectMessage(what: string) {
  return (issue: v.BaseIssue<unknown>): string => {
    if (issue.kind === 'schema' && issue.type === 'strict_object' && issue.expected === 'never') {
      return `${what} has an unknown field ${fmt(issue.input)}`;
    }
    if (issue.input === undefined && issue.expected?.startsWith('"')) return `${what} lacks the field ${issue.expected}`;
    return `${what} must be an object (got ${issue.input === null ? 'null' : Array.isArray(issue.input) ? 'a list' : fmt(issue.input)})`;
  };
}
