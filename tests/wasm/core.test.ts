/**
 * The real WASM build (wasm-core/pkg, `--target web`) loaded in Node: the same module
 * the browser workers run, checked against the same goldens as cargo's tests.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCoreNode } from '../../web/src/wasm/node';
import type { CoreModule } from '../../web/src/wasm/core';
import { parseCoreConfig, parsePresets } from '../../web/src/wasm/core-json';
import { WorkerPool } from '../../web/src/workers/pool';
import { parseEvaluation } from '../../web/src/app/state';
import { fakeEndpoint } from '../support/fakes';
import { goldenFitness } from '../support/golden';

let core: CoreModule;
beforeAll(() => {
  core = loadCoreNode();
});

describe('WASM core in Node', () => {
  it('reports a physics version and a default configuration', () => {
    const v = core.physics_version();
    expect(Number.isInteger(v) && v >= 1).toBe(true);
    const config = parseCoreConfig(core.default_config_json());
    expect(Object.keys(config)).toEqual(expect.arrayContaining(['figure', 'physics', 'fitness']));
    const presets = parsePresets(core.presets_json());
    expect(presets.figures.length).toBeGreaterThanOrEqual(1);
    expect(presets.problems.length).toBeGreaterThanOrEqual(1);
  });

  it('builds the default figure as a tree standing on the ground', () => {
    const c = new core.Core(core.default_config_json());
    try {
      const n = c.node_count();
      const nodes = c.initial_nodes();
      const rods = c.rod_nodes();
      expect(nodes).toBeInstanceOf(Float64Array);
      expect(nodes.length).toBe(2 * n);
      expect(rods.length).toBe(2 * (n - 1)); // a tree: one rod fewer than nodes
      for (const i of rods) expect(i).toBeLessThan(n);
      const ys = Array.from(nodes).filter((_, i) => i % 2 === 1);
      expect(Math.min(...ys)).toBeGreaterThanOrEqual(-1e-9);
      expect(Math.min(...ys)).toBeLessThan(0.05);
    } finally {
      c.free();
    }
  });

  it('draws random genomes deterministically from the seed', () => {
    const c = new core.Core(core.default_config_json());
    try {
      const a = c.random_genome(1);
      expect(a.length).toBe(c.genome_len());
      expect(Array.from(c.random_genome(1))).toEqual(Array.from(a));
      expect(Array.from(c.random_genome(2))).not.toEqual(Array.from(a));
    } finally {
      c.free();
    }
  });

  it('evaluates the seed-1 genome to the golden fitness', () => {
    const c = new core.Core(core.default_config_json());
    try {
      const values = c.evaluate(c.random_genome(1));
      const e = parseEvaluation(1, values);
      expect([0, 1]).toContain(values[1]);
      expect(e.fitness).toBe(goldenFitness());
      // Evaluation has no hidden state: the same genome gives the same result again.
      expect(Array.from(c.evaluate(c.random_genome(1)))).toEqual(Array.from(values));
    } finally {
      c.free();
    }
  });

  it('rejects an invalid configuration with a readable error', () => {
    expect(() => new core.Core('this is not json')).toThrow(/\w+/);
    expect(() => new core.Core('{}')).toThrow(/\w+/);
  });

  it('gives the same fitness through the worker protocol and pool', async () => {
    const pool = await WorkerPool.start({ size: 2, createEndpoint: () => fakeEndpoint(() => loadCoreNode()) });
    try {
      expect(pool.statuses.map((s) => s.info?.physicsVersion)).toEqual([core.physics_version(), core.physics_version()]);
      const [a, b] = await pool.map('evaluateRandom', [{ seed: 1 }, { seed: 1 }]);
      expect(a!.values[0]).toBe(goldenFitness());
      expect(Array.from(b!.values)).toEqual(Array.from(a!.values));
      const fig = await pool.call('figure', {});
      expect(fig.nodes.length).toBe(2 * pool.statuses[0]!.info!.nodeCount);
    } finally {
      pool.terminate();
    }
  });
});
