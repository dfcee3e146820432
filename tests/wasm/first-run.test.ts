/**
 * A newcomer's first run shows what the app is about: with the Evolve form's defaults, the
 * best controller so far leaves the ground — every node at least 10 cm up at some moment —
 * within the first 2,000 evaluations, for each of ten seeds (the app shows that best live).
 */
import { beforeAll, describe, expect, it } from 'vitest';
import * as pkg from '@core/evomotion_core.js';
import { runSpecFor } from '../../web/src/app/catalog';
import { DEFAULT_FORM } from '../../web/src/app/evolve';
import { createLens, type Lens } from '../../web/src/render/lens';
import { loadCoreNode } from '../../web/src/wasm/node';

/** Evaluations by which the default run's best must have left the ground. */
const FIRST_SIGHT = 2000;
/** How high every node must be at once for a motion to count as leaving the ground, m. */
const CLEAR = 0.1;

let lens: Lens;
beforeAll(() => {
  loadCoreNode();
  lens = createLens(pkg);
});

/** The highest the lowest node gets over the motion, from the replay frames. */
function clearance(lensTrace: ReturnType<Lens['trace']>): number {
  let best = -Infinity;
  for (let f = 0; f < lensTrace.frameCount; f++) {
    const at = f * lensTrace.stride + 4;
    let lowest = Infinity;
    for (let n = 0; n < lensTrace.nodeCount; n++) lowest = Math.min(lowest, lensTrace.frames[at + 2 * n + 1]!);
    best = Math.max(best, lowest);
  }
  return best;
}

describe('the first run', () => {
  it(`leaves the ground within ${FIRST_SIGHT} evaluations for seeds 0–9`, () => {
    const heights: number[] = [];
    for (let seed = 0; seed < 10; seed++) {
      const spec = runSpecFor(lens.catalog, { ...DEFAULT_FORM, budget: FIRST_SIGHT, seed });
      const run = new pkg.SearchRun(JSON.stringify(spec));
      try {
        while (!run.done()) run.step(FIRST_SIGHT);
        heights.push(clearance(lens.trace(spec.config, run.best_genome())));
      } finally {
        run.free();
      }
    }
    expect(
      heights.filter((h) => h >= CLEAR),
      `lowest node's best height per seed: ${heights.map((h) => h.toFixed(3)).join(', ')} m`,
    ).toHaveLength(10);
  }, 120_000);
});
