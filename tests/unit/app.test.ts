import { describe, expect, it } from 'vitest';
import { describeFailure, missingBrowserFeature } from '../../web/src/app/errors';
import { initialState, parseEvaluation, readyCount, update } from '../../web/src/app/state';
import type { FailureStage } from '../../web/src/workers/protocol';

describe('app state', () => {
  it('goes from starting to ready', () => {
    let s = update(initialState, { type: 'pool-starting', size: 2 });
    s = update(s, {
      type: 'workers',
      workers: [
        { index: 0, state: 'ready' },
        { index: 1, state: 'starting' },
      ],
    });
    expect(readyCount(s)).toBe(1);
    s = update(s, { type: 'ready' });
    expect(s.phase).toBe('ready');
    expect(s.poolSize).toBe(2);
  });

  it('keeps the first failure and never goes back to ready', () => {
    let s = update(initialState, { type: 'failed', failure: { stage: 'wasm-fetch', message: 'HTTP 404' } });
    s = update(s, { type: 'failed', failure: { stage: 'worker', message: 'later' } });
    s = update(s, { type: 'ready' });
    expect(s.phase).toBe('failed');
    expect(s.failure).toEqual({ stage: 'wasm-fetch', message: 'HTTP 404' });
  });

  it('splits an evaluation into fitness, validity, reason and terms', () => {
    expect(parseEvaluation(1, [1.25, 1, 0, 0.5, 0.75])).toEqual({
      seed: 1,
      fitness: 1.25,
      valid: true,
      reasonCode: 0,
      terms: [0.5, 0.75],
    });
    expect(parseEvaluation(2, new Float64Array([-Infinity, 0, 3])).valid).toBe(false);
    expect(() => parseEvaluation(1, [1])).toThrow(/at least 3/);
  });
});

describe('failure messages', () => {
  const stages: FailureStage[] = ['worker', 'wasm-fetch', 'wasm-compile', 'config', 'request', 'timeout'];
  it('say what failed and what to try, for every stage', () => {
    for (const stage of stages) {
      const m = describeFailure({ stage, message: `detail for ${stage}` });
      expect(m.title.length).toBeGreaterThan(10);
      expect(m.hints.length).toBeGreaterThan(0);
      expect(m.detail).toBe(`detail for ${stage}`);
    }
    expect(describeFailure({ stage: 'wasm-fetch', message: '' }).title).toMatch(/WebAssembly/);
    expect(new Set(stages.map((stage) => describeFailure({ stage, message: '' }).title)).size).toBe(stages.length);
  });

  it('detect a browser without workers or WebAssembly', () => {
    expect(missingBrowserFeature({ Worker: () => {}, WebAssembly: {} })).toBeNull();
    expect(missingBrowserFeature({ WebAssembly: {} })?.stage).toBe('worker');
    expect(missingBrowserFeature({ Worker: () => {} })?.stage).toBe('wasm-compile');
  });
});
