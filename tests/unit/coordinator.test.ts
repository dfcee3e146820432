/** Pure helpers of the coordinator (the worker-driven behaviour is tested in tests/wasm/parallel.test.ts). */
import { describe, expect, it } from 'vitest';
import type { AlgorithmChoice } from '../../web/src/config/schema';
import { checkpointCounts, checkpointsOf, Coordinator, defaultParallelism, joinMigrants } from '../../web/src/workers/coordinator';
import { Control } from '../../web/src/workers/coordinator/control';

describe('coordinator helpers', () => {
  it('checkpoint counts match the core (every N, plus the end)', () => {
    expect(checkpointCounts(250, 100)).toEqual([100, 200, 250]);
    expect(checkpointCounts(200, 100)).toEqual([100, 200]);
    expect(checkpointCounts(0, 100)).toEqual([]);
    expect(checkpointCounts(10, 0)).toEqual([]);
    expect(Array.from(checkpointsOf(Float64Array.from([1, 2, 3, 4, 5]), 2))).toEqual([2, 4, 5]);
  });

  it('joins migrants in deme order, keeping each deme’s emission order', () => {
    // stride 4: [from, to, fitness, gene]; worker A holds demes 0 and 2, worker B deme 1.
    const a = Float64Array.from([0, 1, 0.5, 10, 0, 2, 0.6, 11, 2, 0, 0.7, 12]);
    const b = Float64Array.from([1, 0, 0.8, 13, 1, 2, 0.9, 14]);
    const joined = Array.from(joinMigrants([a, b], 4));
    expect(joined.filter((_, i) => i % 4 === 3)).toEqual([10, 11, 13, 14, 12]);
    expect(Array.from(joinMigrants([b, a], 4))).toEqual(joined);
    expect(joinMigrants([], 4).length).toBe(0);
  });

  it('chooses the parallelism by algorithm', () => {
    const s = (algorithm: AlgorithmChoice) => ({ config: {}, algorithm, budget: 1, seed: 0 });
    expect(defaultParallelism(s({ preset: 'dga-4' }))).toBe('demes');
    expect(defaultParallelism(s({ algorithm: 'gga', population: 3 }))).toBe('sliced');
    expect(defaultParallelism(s({ preset: 'CMA-ES' }))).toBe('sliced');
    expect(defaultParallelism(s({ preset: 'EP2-2' }))).toBe('whole');
    expect(defaultParallelism(s({ preset: 'SHC' }))).toBe('whole');
  });

  it('refuses a pool size below 1', () => {
    expect(() => new Coordinator(() => ({ post() {}, listen() {}, terminate() {} }), 0)).toThrow(RangeError);
  });
});

describe('Control: pause, hold and stop of one job', () => {
  it('parks once at the gate while paused or held, and opens when neither', async () => {
    let parks = 0;
    const c = new Control(() => parks++);
    await c.gate(); // running: passes at once
    expect(parks).toBe(0);
    c.pause();
    const release = c.hold();
    let through = false;
    const gate = c.gate().then(() => (through = true));
    await Promise.resolve();
    expect(parks).toBe(1);
    c.resume(); // still held
    await Promise.resolve();
    expect(through).toBe(false);
    expect(c.paused).toBe(true);
    release();
    release(); // a second release does nothing
    await gate;
    expect(through).toBe(true);
    expect(parks).toBe(1);
    expect(c.paused).toBe(false);
  });

  it('stop opens a held or paused gate, and a stopped job is never paused', async () => {
    const c = new Control();
    c.hold();
    c.pause();
    const gate = c.gate();
    c.stop();
    await gate;
    expect(c.paused).toBe(false);
    c.pause();
    expect(c.paused).toBe(false);
  });
});
