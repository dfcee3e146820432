/**
 * The page's own small use of the WASM core: the catalogue (presets), genome layouts,
 * the fitness in words, figures' initial poses, and replay traces.
 *
 * Searches never run here — they run in the worker pool. A replay trace is one
 * simulation (about a millisecond for the default 5 s), and computing it on the page
 * means the Watch view answers at once even while every worker is busy with a search;
 * a trace too long for that goes to a worker of its own (web/src/ui/traces.ts). Core
 * objects are cached per configuration.
 */
import type * as Pkg from '@core/evomotion_core.js';
import { parseCatalog, type Catalog, type ConfigJson } from '../app/catalog';
import type { GenomeLayout } from '../generated/core-types';
import { parseLayout } from '../wasm/core-json';
import { parseTrace, type Trace } from './trace';

export type { GenomeLayout };

export type LensModule = Pick<typeof Pkg, 'Core' | 'presets_json' | 'algorithm_presets_json' | 'invalid_reason' | 'physics_version'>;

export interface ConfigFacts {
  layout: GenomeLayout;
  fitnessText: string;
  nodes: Float64Array;
  rods: Uint32Array;
  genomeLen: number;
  noTouch: number[];
  /** Simulation steps of one evaluation: what a trace costs. */
  steps: number;
}

export interface Lens {
  readonly catalog: Catalog;
  /** Throws the core's message when it refuses the configuration. */
  facts(config: ConfigJson): ConfigFacts;
  /** {@link facts}, or null when the core refuses the configuration. */
  factsOrNull(config: ConfigJson): ConfigFacts | null;
  trace(config: ConfigJson, genome: Float64Array): Trace;
  randomGenome(config: ConfigJson, seed: number): Float64Array;
  invalidReason(code: number): string;
}

export function createLens(mod: LensModule, maxCached = 8): Lens {
  const catalog = parseCatalog(mod.presets_json(), mod.algorithm_presets_json());
  const cores = new Map<string, { core: InstanceType<LensModule['Core']>; facts: ConfigFacts }>();

  const entry = (config: ConfigJson) => {
    const key = JSON.stringify(config);
    let e = cores.get(key);
    if (e) {
      // Most recently used last.
      cores.delete(key);
      cores.set(key, e);
      return e;
    }
    const core = new mod.Core(key);
    const noTouch = config.figure.noTouch ?? [];
    e = {
      core,
      facts: {
        layout: parseLayout(core.layout_json()),
        fitnessText: core.describe_fitness(),
        nodes: core.initial_nodes(),
        rods: core.rod_nodes(),
        genomeLen: core.genome_len(),
        noTouch,
        steps: core.steps(),
      },
    };
    cores.set(key, e);
    while (cores.size > maxCached) {
      const oldest = cores.keys().next().value as string;
      cores.get(oldest)?.core.free();
      cores.delete(oldest);
    }
    return e;
  };

  return {
    catalog,
    facts: (config) => entry(config).facts,
    factsOrNull(config) {
      try {
        return entry(config).facts;
      } catch {
        return null;
      }
    },
    trace: (config, genome) => parseTrace(entry(config).core.trace(genome)),
    randomGenome: (config, seed) => entry(config).core.random_genome(seed),
    invalidReason: (code) => mod.invalid_reason(code) || `reason code ${code}`,
  };
}
