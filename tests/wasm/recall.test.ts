/**
 * Recalled evaluations (docs/physics.md §10) on the WASM build: a run that recalls its
 * children's evaluations from their parents' motions is the same bits as one that simulates
 * every genome, for every algorithm, and a core's recalled outcomes are its simulated ones.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import type { CoreModule, SearchModule } from '../../web/src/wasm/core';
import { loadCoreNode } from '../../web/src/wasm/node';

let core: CoreModule & SearchModule;
let config: { physics: object };
beforeAll(() => {
  core = loadCoreNode() as CoreModule & SearchModule;
  const c = JSON.parse(core.default_config_json()) as { physics: object };
  // Half-second motions keep every algorithm's run short.
  config = { ...c, physics: { ...c.physics, duration: 0.5 } };
});

const bits = (values: ArrayLike<number>): bigint[] => Array.from(new BigUint64Array(Float64Array.from(values).buffer));

describe('recalled evaluations (WASM)', () => {
  it('leave every algorithm’s run bit for bit as it is with every genome simulated', () => {
    const presets = (JSON.parse(core.algorithm_presets_json()) as { name: string }[]).map((p) => p.name);
    expect(presets.length).toBeGreaterThanOrEqual(19);
    for (const preset of presets) {
      const spec = JSON.stringify({ config, algorithm: { preset }, budget: 500, seed: 4 });
      const recalled = new core.SearchRun(spec);
      const simulated = new core.SearchRun(spec);
      try {
        simulated.set_recall(false);
        while (!recalled.done()) recalled.step(500);
        while (!simulated.done()) simulated.step(500);
        expect(bits(recalled.curve_from(0)), preset).toEqual(bits(simulated.curve_from(0)));
        expect(bits(recalled.best_genome()), preset).toEqual(bits(simulated.best_genome()));
        const [hits = 0, misses = 0] = recalled.recall_counts();
        expect(hits + misses, preset).toBe(500);
        expect(Array.from(simulated.recall_counts()), preset).toEqual([0, 500]);
        if (preset.startsWith('SPHC')) expect(hits, preset).toBeGreaterThan(250);
      } finally {
        recalled.free();
        simulated.free();
      }
    }
  });

  it('give a core’s outcomes the bits of one-by-one evaluation', () => {
    const instance = new core.Core(JSON.stringify(config));
    try {
      const parent = instance.random_genome(8);
      const dim = parent.length;
      // The parent and copies with one gene moved: most such changes are never seen.
      const rows: Float64Array[] = [parent];
      for (let i = 0; i < dim; i += 7) {
        const g = Float64Array.from(parent);
        g[i] = (g[i] ?? 0) * 0.5 + 0.01;
        rows.push(g);
      }
      const flat = new Float64Array(rows.length * dim);
      rows.forEach((g, k) => {
        flat.set(g, k * dim);
      });
      instance.evaluate_outcomes(parent, true);
      const outcomes = bits(instance.evaluate_outcomes(flat, true));
      const stride = outcomes.length / rows.length;
      rows.forEach((g, k) => {
        const fresh = new core.Core(JSON.stringify(config));
        try {
          expect(outcomes.slice(k * stride, (k + 1) * stride), `row ${k}`).toEqual(bits(fresh.evaluate_outcomes(g, true)));
          expect(outcomes[k * stride], `row ${k}`).toBe(bits([instance.evaluate(g)[0] ?? Number.NaN])[0]);
        } finally {
          fresh.free();
        }
      });
    } finally {
      instance.free();
    }
  });
});
