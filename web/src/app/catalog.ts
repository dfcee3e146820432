/**
 * What the core offers to choose from — figure presets, problems, algorithm presets —
 * read from its JSON (`presets_json()`, `algorithm_presets_json()`), and the run
 * specifications built from a choice. Pure: no DOM, no WASM.
 */
import type { AlgorithmSpec, Config, Figure, Fitness, PhysicsSettings } from '../config/schema';
import type { RunSpec } from '../config/run';
import { CATALOGUE } from '../generated/catalogue';
import { parseAlgorithmPresets, parsePresets } from '../wasm/core-json';
import * as fmt from './format';

/** A run of a configuration the app built from the catalogue (or opened). */
export type RunSpecJson = RunSpec<ConfigJson>;

/** `{figure, physics, fitness}` as the core takes it; the app gives it the catalogue's physics (or a link's). */
export type ConfigJson = Config;

export interface FigurePreset {
  id: string;
  name: string;
  figure: Figure;
  rods: number;
}

export interface ProblemPreset {
  id: string;
  name: string;
  /** The fitness in words, as the core describes it. */
  description: string;
  fitness: Fitness;
}

export interface AlgorithmPreset {
  name: string;
  /** The algorithm id ("sphc", "ssga", …). */
  algorithm: AlgorithmSpec['algorithm'];
  spec: AlgorithmSpec;
  /** One line for menus: "SPHC-1 — hill climbing, population 10, reseed every 100". */
  summary: string;
  /** Preset group for menus and colours. */
  family: string;
}

export interface Catalog {
  figures: FigurePreset[];
  problems: ProblemPreset[];
  algorithms: AlgorithmPreset[];
  /** The core's default physics, every setting given. */
  physics: PhysicsSettings;
}

/** The presets of Table 2 of the study and the RGT baseline (the core's list). */
export const STUDY_PRESETS: readonly string[] = CATALOGUE.studyPresets;

/** The comparison's default selection: the study presets and CMA-ES (the core's list). */
export const DEFAULT_COMPARE_PRESETS: readonly string[] = CATALOGUE.defaultComparison;

const FAMILY_NAMES: Record<string, string> = {
  rgt: 'Random generate-and-test',
  gga: 'Generational GA',
  ssga: 'Steady-state GA',
  dga: 'Distributed GA',
  ep1: 'Generational EP',
  ep2: 'Steady-state EP',
  shc: 'Hill climbing',
  sphc: 'Population hill climbing',
  pga: 'Parallel GA (torus)',
  cmaes: 'CMA-ES',
  sepcmaes: 'sep-CMA-ES with restarts',
};

export const familyName = (algorithm: string): string => FAMILY_NAMES[algorithm] ?? algorithm.toUpperCase();

const isRecord = (v: unknown): v is Record<string, unknown> => typeof v === 'object' && v !== null && !Array.isArray(v);
const str = <T>(v: T, what: string): T & string => {
  if (typeof v !== 'string' || !v) throw new Error(`catalog: ${what} is not a string`);
  return v;
};

/** One line on what a preset does, from its parameters. */
export function summarizeAlgorithm(name: string, spec: AlgorithmSpec): string {
  const a = spec.algorithm;
  const parts: string[] = [];
  const n = spec.population;
  if (a === 'dga' && typeof n === 'number') parts.push(`${spec.demes ?? '?'} demes × ${n}`);
  else if (a === 'pga') parts.push(`${spec.gridWidth ?? 20} × ${spec.gridHeight ?? 20} torus`);
  else if (typeof n === 'number' && a !== 'shc') parts.push(`population ${n}`);
  if (typeof spec.crossoverRate === 'number' && a !== 'pga') parts.push(`crossover ${spec.crossoverRate}`);
  if (typeof spec.mutationRate === 'number' && (a === 'gga' || a === 'ssga' || a === 'dga')) {
    parts.push(`mutation ${spec.mutationRate}`);
  }
  if (typeof spec.migrationRate === 'number') parts.push(`migration ${spec.migrationRate}`);
  if (typeof spec.reseedInterval === 'number') parts.push(`reseed every ${spec.reseedInterval}`);
  if (typeof spec.sigma0 === 'number') parts.push(`σ₀ ${spec.sigma0}`);
  const tail = parts.length ? `, ${parts.join(', ')}` : '';
  return `${name} — ${familyName(a)}${tail}`;
}

/** Reads the core's two catalogue JSON texts. Throws with a clear message if either is malformed. */
export function parseCatalog(presetsJson: string, algorithmsJson: string): Catalog {
  // Typed as the core writes them, and checked all the same: a text that is not fails here.
  const presets = parsePresets(presetsJson);
  const algos = parseAlgorithmPresets(algorithmsJson);
  if (!isRecord(presets) || !Array.isArray(presets.figures) || !Array.isArray(presets.problems)) {
    throw new Error('catalog: presets_json has no figures or problems');
  }
  if (!Array.isArray(algos)) throw new Error('catalog: algorithm_presets_json is not a list');
  const figures = presets.figures.map((f, i): FigurePreset => {
    if (!isRecord(f) || !isRecord(f.figure)) throw new Error(`catalog: figure ${i} is malformed`);
    const rods = Array.isArray(f.figure.rods) ? f.figure.rods.length : 0;
    return { id: str(f.id, `figure ${i} id`), name: str(f.name, `figure ${i} name`), figure: f.figure, rods };
  });
  const problems = presets.problems.map((p, i): ProblemPreset => {
    if (!isRecord(p) || !isRecord(p.fitness)) throw new Error(`catalog: problem ${i} is malformed`);
    return {
      id: str(p.id, `problem ${i} id`),
      name: str(p.name, `problem ${i} name`),
      description: typeof p.description === 'string' ? p.description : '',
      fitness: p.fitness,
    };
  });
  const algorithms = algos.map((a, i): AlgorithmPreset => {
    if (!isRecord(a) || !isRecord(a.spec)) throw new Error(`catalog: algorithm preset ${i} is malformed`);
    const name = str(a.name, `algorithm preset ${i} name`);
    const algorithm = str(a.spec.algorithm, `algorithm preset ${name} id`);
    return { name, algorithm, spec: a.spec, summary: summarizeAlgorithm(name, a.spec), family: familyName(algorithm) };
  });
  const physics = isRecord(presets.physics) ? presets.physics : {};
  return { figures, problems, algorithms, physics };
}

export interface RunChoice {
  figure: string;
  problem: string;
  algorithm: string;
  seed: number;
  budget: number;
}

/** The configuration (figure + default physics + problem fitness) for a choice of presets. */
export function configFor(catalog: Catalog, figureId: string, problemId: string): ConfigJson {
  const figure = catalog.figures.find((f) => f.id === figureId);
  const problem = catalog.problems.find((p) => p.id === problemId);
  if (!figure) throw new Error(`unknown figure preset '${figureId}'`);
  if (!problem) throw new Error(`unknown problem '${problemId}'`);
  return { figure: figure.figure, physics: catalog.physics, fitness: problem.fitness };
}

/** A full run specification for a choice. */
export function runSpecFor(catalog: Catalog, choice: RunChoice): RunSpecJson {
  if (!catalog.algorithms.some((a) => a.name === choice.algorithm)) {
    throw new Error(`unknown algorithm preset '${choice.algorithm}'`);
  }
  return {
    config: configFor(catalog, choice.figure, choice.problem),
    algorithm: { preset: choice.algorithm },
    budget: choice.budget,
    seed: choice.seed,
  };
}

/** Largest budget the UI offers (the core accepts up to 10⁸; beyond 10⁶ a browser run takes hours). */
export const MAX_UI_BUDGET = 1_000_000;

/** A whole number in [lo, hi], or null. */
export function parseWhole(text: string, lo: number, hi: number): number | null {
  const t = text.trim().replace(/[_,\s]/g, '');
  if (!/^\d+$/.test(t)) return null;
  const n = Number(t);
  return Number.isSafeInteger(n) && n >= lo && n <= hi ? n : null;
}

/** Why a whole-number field was refused. */
export const wholeNumberError = (what: string, lo: number, hi: number): string =>
  `${what} must be a whole number from ${fmt.count(lo)} to ${fmt.count(hi)}.`;
