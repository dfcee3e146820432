import { describe, expect, it } from 'vitest';
import { isWorkerMessage, makeRequest, makeResult, transferablesOf, WorkerFailure } from '../../web/src/workers/protocol';

describe('isWorkerMessage', () => {
  it('accepts every well-formed kind of message', () => {
    expect(isWorkerMessage({ type: 'hello' })).toBe(true);
    expect(isWorkerMessage(makeRequest(1, 'evaluateRandom', { seed: 3 }))).toBe(true);
    expect(isWorkerMessage(makeResult(2, 'randomGenome', { genome: new Float64Array(2) }))).toBe(true);
    expect(isWorkerMessage({ type: 'failure', id: 3, method: 'init', failure: { stage: 'config', message: 'x' } })).toBe(true);
  });

  it('rejects unknown types, unknown methods and bad ids', () => {
    expect(isWorkerMessage(null)).toBe(false);
    expect(isWorkerMessage('hello')).toBe(false);
    expect(isWorkerMessage({ type: 'bogus' })).toBe(false);
    expect(isWorkerMessage({ type: 'request', id: 1, method: 'explode', params: {} })).toBe(false);
    expect(isWorkerMessage({ type: 'request', id: 1.5, method: 'figure', params: {} })).toBe(false);
    expect(isWorkerMessage({ type: 'request', id: 1, method: 'figure' })).toBe(false);
    expect(isWorkerMessage({ type: 'result', id: 1, method: 'figure' })).toBe(false);
    expect(isWorkerMessage({ type: 'failure', id: 1, method: 'init', failure: { stage: 'config' } })).toBe(false);
  });
});

describe('transferablesOf', () => {
  it('collects the buffer of every typed array, nested, each once', () => {
    const a = new Float64Array(4);
    const b = new Uint32Array(2);
    const view = new Float64Array(a.buffer, 8, 1); // shares a's buffer
    const found = transferablesOf({ nodes: a, rods: b, nested: { again: view, list: [b] } });
    expect(found).toHaveLength(2);
    expect(found).toContain(a.buffer);
    expect(found).toContain(b.buffer);
  });

  it('finds nothing in plain data and survives cycles', () => {
    const cyclic: Record<string, unknown> = { n: 1, s: 'x' };
    cyclic.self = cyclic;
    expect(transferablesOf(cyclic)).toEqual([]);
    expect(transferablesOf(42)).toEqual([]);
    expect(transferablesOf(null)).toEqual([]);
  });

  it('gives buffers that postMessage really moves', () => {
    const values = new Float64Array([1, 2, 3]);
    const { port1, port2 } = new MessageChannel();
    port1.postMessage({ values }, transferablesOf({ values }));
    expect(values.length).toBe(0); // detached: moved, not copied
    port1.close();
    port2.close();
  });
});

describe('WorkerFailure', () => {
  it('keeps the stage and the worker index', () => {
    const e = new WorkerFailure({ stage: 'wasm-fetch', message: 'HTTP 404' }, 2);
    expect(e).toBeInstanceOf(Error);
    expect(e.message).toBe('HTTP 404');
    expect(e.stage).toBe('wasm-fetch');
    expect(e.workerIndex).toBe(2);
  });
});
