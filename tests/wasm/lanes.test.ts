/**
 * Evaluation in SIMD lanes (docs/physics.md §9) on the WASM build: `Core.evaluate_batch`
 * and `Core.evaluate_outcomes` evaluate two genomes at a time, and every genome gets the
 * bits of `Core.evaluate` one by one (a batch of one finishes in a scalar world): on every
 * problem, with the evolved controllers, garbage genomes and guards that end motions early.
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import type { CoreModule } from '../../web/src/wasm/core';
import { loadCoreNode } from '../../web/src/wasm/node';

const evolved = (
  JSON.parse(readFileSync(fileURLToPath(new URL('../golden/evolved.json', import.meta.url)), 'utf8')) as {
    controllers: { genome: number[] }[];
  }
).controllers.map((c) => c.genome);

let core: CoreModule;
let presets: { figures: { id: string; figure: unknown }[]; problems: { id: string; fitness: unknown }[]; physics: object };
beforeAll(() => {
  core = loadCoreNode();
  presets = JSON.parse(core.presets_json());
});

/** The bit patterns of `values`. */
const bits = (values: Float64Array): bigint[] => Array.from(new BigUint64Array(Float64Array.from(values).buffer));

/** Random genomes, every fifth with non-finite or out-of-range genes, then the evolved ones. */
function genomes(instance: InstanceType<CoreModule['Core']>, count: number, seed: number): Float64Array[] {
  const out: Float64Array[] = [];
  const bad = [Number.NaN, Number.POSITIVE_INFINITY, 1e300, -5, 7];
  for (let k = 0; k < count; k++) {
    const g = instance.random_genome(seed + k);
    if (k % 5 === 0) g[(k * 7) % g.length] = bad[k % bad.length] ?? 0;
    out.push(g);
  }
  for (const g of evolved) out.push(Float64Array.from(g));
  return out;
}

function flat(rows: Float64Array[]): Float64Array {
  const dim = rows[0]?.length ?? 0;
  const out = new Float64Array(rows.length * dim);
  rows.forEach((g, k) => {
    out.set(g, k * dim);
  });
  return out;
}

const cases = [
  { name: 'default physics', physics: {}, count: 120 },
  { name: 'a tight speed guard', physics: { speedGuard: 0.06 }, count: 60 },
  { name: 'a tight depth guard at dt 20 ms', physics: { dt: 0.02, controlInterval: 0.02, depthGuard: 1e-4 }, count: 60 },
];

describe('evaluation in SIMD lanes (WASM)', () => {
  for (const { name, physics, count } of cases) {
    it(`gives every genome the bits of one-by-one evaluation, every problem, ${name}`, () => {
      const figure = presets.figures.find((f) => f.id === 'star-man')?.figure;
      let invalid = 0;
      for (const problem of presets.problems) {
        const config = { figure, physics: { ...presets.physics, ...physics }, fitness: problem.fitness };
        const instance = new core.Core(JSON.stringify(config));
        try {
          const rows = genomes(instance, count, 1000);
          const stride = instance.eval_stride();
          const batch = bits(instance.evaluate_batch(flat(rows)));
          expect(batch.length).toBe(rows.length * stride);
          rows.forEach((g, k) => {
            const one = instance.evaluate(g);
            expect(batch.slice(k * stride, (k + 1) * stride), `${problem.id}, genome ${k}`).toEqual(bits(one));
            if (one[1] === 0) invalid++;
          });
          // With behaviour descriptors: the batch against batches of one, on a core of its
          // own (a core recalls the genomes it has evaluated, docs/physics.md §10).
          const some = rows.slice(0, 25);
          const outcomes = bits(instance.evaluate_outcomes(flat(some), true));
          const fresh = new core.Core(JSON.stringify(config));
          const single = some.flatMap((g) => bits(fresh.evaluate_outcomes(g, true)));
          fresh.free();
          expect(outcomes).toEqual(single);
        } finally {
          instance.free();
        }
      }
      // Garbage genomes, and with a tight guard most motions, end invalid at their own step.
      expect(invalid).toBeGreaterThanOrEqual(presets.problems.length * (count / 5));
    });
  }
});
