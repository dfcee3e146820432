/**
 * From a {@link SharedState} to what the core takes: the configuration JSON for
 * `new Core(...)` and the RunSpec JSON for `new SearchRun(...)`, plus the check that the
 * core accepts both (the core's validation has the last word over the schema's).
 *
 * The same state always gives the same JSON text, so the core parses the same numbers:
 * a run restored from a link reproduces bit for bit. Runtime-agnostic.
 */
import { coreWords } from './words';
import type { RunSpec as CoreRunSpec } from '../generated/core-types';
import { parseSharedState, SCHEMA_VERSION, type AlgorithmChoice, type Config, type SharedState } from './schema';

/** Default algorithm, budget and seed of a new state (SPHC won the study's comparison). */
export const DEFAULT_ALGORITHM: AlgorithmChoice = { preset: 'SPHC-1' };
export const DEFAULT_BUDGET = 2000;
export const DEFAULT_SEED = 0;

/**
 * A run as the core's `SearchRun` takes it (the core's RunSpec): configuration, algorithm,
 * budget, seed and, for a run that maps behaviours, a grid. What the configuration and
 * algorithm are typed as depends on who holds them: validated here, as the core wrote them
 * in the catalogue ({@link import('../app/catalog').RunSpecJson}), opaque in the coordinator
 * ({@link import('../workers/coordinator').RunSpecJson}).
 */
export type RunSpec<C = Config, A = AlgorithmChoice> = Omit<CoreRunSpec, 'config' | 'algorithm'> & { config: C; algorithm: A };

/** `{figure, physics, fitness}` as the core's `Core` constructor takes it. */
export const configJson = (state: Pick<SharedState, 'config'>): string => JSON.stringify(state.config);

export const runSpecOf = (state: SharedState): RunSpec => ({
  config: state.config,
  algorithm: state.algorithm,
  budget: state.budget,
  seed: state.seed,
});

/** `{config, algorithm, budget, seed}` as the core's `SearchRun` constructor takes it. */
export const runSpecJson = (state: SharedState): string => JSON.stringify(runSpecOf(state));

/** The parts of the WASM module the check needs (the real module satisfies this). */
export interface CoreForCheck {
  physics_version(): number;
  Core: new (configJson: string) => { genome_len(): number; free(): void };
  SearchRun: new (runJson: string) => { free(): void };
}

export type CoreCheck = { ok: true; genomeLen: number } | { ok: false; error: string };

/**
 * Builds the state's `Core` and `SearchRun` in `core` and frees them again: the core's
 * own validation (tree structure, joint limits, preset names, algorithm parameters…).
 * Also checks that a shared genome fits the figure's controller.
 */
export function checkWithCore(state: SharedState, core: CoreForCheck): CoreCheck {
  let genomeLen: number;
  try {
    const c = new core.Core(configJson(state));
    genomeLen = c.genome_len();
    c.free();
  } catch (error) {
    return { ok: false, error: messageOf(error) };
  }
  try {
    new core.SearchRun(runSpecJson(state)).free();
  } catch (error) {
    return { ok: false, error: messageOf(error) };
  }
  if (state.genome && state.genome.length !== genomeLen) {
    return {
      ok: false,
      error: `the shared controller has ${state.genome.length} genes, but this figure's controller needs ${genomeLen}`,
    };
  }
  return { ok: true, genomeLen };
}

/**
 * A fresh state for `config` (typically the core's `default_config_json()`), made with
 * the running core's physics version. Throws if `config` does not pass the schema.
 */
export function newSharedState(config: unknown, physicsVersion: number, extra: Partial<SharedState> = {}): SharedState {
  const parsed = parseSharedState({
    v: SCHEMA_VERSION,
    physicsVersion,
    config,
    algorithm: DEFAULT_ALGORITHM,
    budget: DEFAULT_BUDGET,
    seed: DEFAULT_SEED,
    ...extra,
  });
  if (!parsed.ok) throw new Error(`the default configuration does not pass the schema: ${parsed.error}`);
  return parsed.value;
}

/** The core's refusal, in words for people (config/words.ts). */
function messageOf(error: unknown): string {
  return coreWords(error instanceof Error ? error.message : typeof error === 'string' ? error : String(error));
}
