/**
 * The determinism goldens of `wasm-core/tests/golden.rs`, checked on the WASM build in
 * Node: the same figure, problem and genome give bit-identical fitness and traces.
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCoreNode } from '../../web/src/wasm/node';
import type { CoreModule, SearchModule } from '../../web/src/wasm/core';
import type { Presets } from '../../web/src/generated/core-types';
import { parseCoreConfig, parseGrid, parsePresets } from '../../web/src/wasm/core-json';
import { f64Bits, fnv1aF64 } from '../support/fnv';

interface GoldenCase {
  figure: string;
  problem: string;
  seed: number;
  fitness: number;
  fitnessBits: string;
  genomeHash: string;
  traceHash: string;
}

const golden = JSON.parse(readFileSync(fileURLToPath(new URL('../golden/determinism.json', import.meta.url)), 'utf8')) as {
  physicsVersion: number;
  cases: GoldenCase[];
};

const searchGolden = JSON.parse(readFileSync(fileURLToPath(new URL('../golden/search.json', import.meta.url)), 'utf8')) as {
  physicsVersion: number;
  budget: number;
  seed: number;
  runs: { preset: string; bestFitnessBits: string; bestGenomeHash: string; curveHash: string }[];
  atlasGrid: unknown;
  atlas: {
    name: string;
    algorithm: unknown;
    bestFitnessBits: string;
    curveHash: string;
    cells: number;
    qdScoreBits: string;
    archiveHash: string;
  }[];
};

let core: CoreModule & SearchModule;
let presets: Presets;

beforeAll(() => {
  core = loadCoreNode() as CoreModule & SearchModule;
  presets = parsePresets(core.presets_json());
});

describe('determinism goldens (same file as cargo test)', () => {
  it('were made by this physics version', () => {
    expect(core.physics_version()).toBe(golden.physicsVersion);
  });

  it.each(golden.cases.map((c) => [`${c.figure}/${c.problem}/seed ${c.seed}`, c] as const))('%s', (_, c) => {
    const figure = presets.figures.find((f) => f.id === c.figure)?.figure;
    const fitness = presets.problems.find((p) => p.id === c.problem)?.fitness;
    expect(figure).toBeDefined();
    expect(fitness).toBeDefined();
    const instance = new core.Core(JSON.stringify({ figure, physics: presets.physics, fitness }));
    try {
      const genome = instance.random_genome(c.seed);
      expect(fnv1aF64(genome)).toBe(c.genomeHash);
      const evaluation = instance.evaluate(genome);
      expect(f64Bits(evaluation[0] ?? NaN)).toBe(c.fitnessBits);
      expect(evaluation[0]).toBe(c.fitness);
      expect(fnv1aF64(instance.trace(genome))).toBe(c.traceHash);
      // The batch path gives the same bits as one-by-one evaluation.
      const batch = instance.evaluate_batch(Float64Array.from([...genome, ...genome]));
      const stride = instance.eval_stride();
      expect(f64Bits(batch[0] ?? NaN)).toBe(c.fitnessBits);
      expect(f64Bits(batch[stride] ?? NaN)).toBe(c.fitnessBits);
    } finally {
      instance.free();
    }
  });
});

describe('search goldens (same file as cargo test): every preset, a short run on the default problem', () => {
  it.each(searchGolden.runs.map((r) => [r.preset, r] as const))('%s', (_, r) => {
    const config = parseCoreConfig(core.default_config_json());
    const run = new core.SearchRun(
      JSON.stringify({ config, algorithm: { preset: r.preset }, budget: searchGolden.budget, seed: searchGolden.seed }),
    );
    try {
      while (!run.done()) run.step(searchGolden.budget);
      expect(f64Bits(run.best_fitness())).toBe(r.bestFitnessBits);
      expect(fnv1aF64(run.best_genome())).toBe(r.bestGenomeHash);
      expect(fnv1aF64(run.curve_from(0))).toBe(r.curveHash);
    } finally {
      run.free();
    }
  });
});

describe('atlas goldens (same file as cargo test): runs mapped on a behaviour grid', () => {
  it.each(searchGolden.atlas.map((r) => [r.name, r] as const))('%s, stepped and batch by batch', (_, r) => {
    const config = parseCoreConfig(core.default_config_json());
    const spec = JSON.stringify({
      config,
      algorithm: r.algorithm,
      budget: searchGolden.budget,
      seed: searchGolden.seed,
      grid: searchGolden.atlasGrid,
    });
    const stepped = new core.SearchRun(spec);
    // As a sliced run does it: batches evaluated by a separate core, outcomes reported.
    const batched = new core.SearchRun(spec);
    const evaluator = new core.Core(JSON.stringify(config));
    try {
      while (!stepped.done()) stepped.step(searchGolden.budget);
      expect(batched.outcome_stride()).toBe(6);
      while (!batched.done()) batched.report(evaluator.evaluate_outcomes(batched.next_batch(), true));
      for (const run of [stepped, batched]) {
        expect(f64Bits(run.best_fitness())).toBe(r.bestFitnessBits);
        expect(fnv1aF64(run.curve_from(0))).toBe(r.curveHash);
        expect(fnv1aF64(run.archive_since(0))).toBe(r.archiveHash);
        expect(f64Bits(run.qd_score())).toBe(r.qdScoreBits);
        expect(run.coverage() * 80).toBeCloseTo(r.cells, 9);
      }
      expect(parseGrid(stepped.grid_json())).toEqual(searchGolden.atlasGrid);
    } finally {
      stepped.free();
      batched.free();
      evaluator.free();
    }
  });
});

const dynamicGolden = JSON.parse(readFileSync(fileURLToPath(new URL('../golden/dynamic.json', import.meta.url)), 'utf8')) as {
  cases: { figure: string; problem: string; seed: number; fitnessBits: string; traceHash: string }[];
  search: { preset: string; budget: number; seed: number; bestFitnessBits: string; curveHash: string };
};

describe('strength-limited model goldens (same file as cargo test)', () => {
  const physics = () => ({ ...(presets.physics as Record<string, unknown>), model: 'dynamic' });
  it.each(dynamicGolden.cases.map((c) => [`${c.figure}/${c.problem}/seed ${c.seed}`, c] as const))('%s', (_, c) => {
    const figure = presets.figures.find((f) => f.id === c.figure)?.figure;
    const fitness = presets.problems.find((p) => p.id === c.problem)?.fitness;
    const instance = new core.Core(JSON.stringify({ figure, physics: physics(), fitness }));
    try {
      const genome = instance.random_genome(c.seed);
      expect(f64Bits(instance.evaluate(genome)[0] ?? NaN)).toBe(c.fitnessBits);
      expect(fnv1aF64(instance.trace(genome))).toBe(c.traceHash);
      const batch = instance.evaluate_batch(Float64Array.from([...genome, ...genome]));
      expect(f64Bits(batch[instance.eval_stride()] ?? NaN)).toBe(c.fitnessBits);
    } finally {
      instance.free();
    }
  });

  it(`${dynamicGolden.search.preset}, ${dynamicGolden.search.budget} evaluations with recall`, () => {
    const config = parseCoreConfig(core.default_config_json());
    const { preset, budget, seed } = dynamicGolden.search;
    const run = new core.SearchRun(
      JSON.stringify({ config: { ...config, physics: { ...config.physics, model: 'dynamic' } }, algorithm: { preset }, budget, seed }),
    );
    try {
      while (!run.done()) run.step(10_000);
      expect(f64Bits(run.best_fitness())).toBe(dynamicGolden.search.bestFitnessBits);
      expect(fnv1aF64(run.curve_from(0))).toBe(dynamicGolden.search.curveHash);
    } finally {
      run.free();
    }
  });
});
