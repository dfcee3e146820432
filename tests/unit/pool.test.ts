import { afterEach, describe, expect, it, vi } from 'vitest';
import { defaultPoolSize, MAX_POOL_SIZE, PoolStartError, WorkerPool } from '../../web/src/workers/pool';
import { WorkerFailure } from '../../web/src/workers/protocol';
import { CoreLoadError } from '../../web/src/wasm/core';
import { fakeCoreModule, fakeEndpoint, type FakeEndpoint } from '../support/fakes';

afterEach(() => {
  vi.useRealTimers();
});

describe('defaultPoolSize', () => {
  it('uses hardwareConcurrency, capped, with a fallback of 2', () => {
    expect(defaultPoolSize(4)).toBe(4);
    expect(defaultPoolSize(64)).toBe(MAX_POOL_SIZE);
    expect(defaultPoolSize(undefined)).toBe(2);
    expect(defaultPoolSize(0)).toBe(2);
    expect(defaultPoolSize(1)).toBe(1);
    expect(defaultPoolSize(6, 3)).toBe(3);
  });
});

describe('WorkerPool', () => {
  it('starts every worker, initialises each core and reports them ready', async () => {
    const endpoints: FakeEndpoint[] = [];
    const seen: number[] = [];
    const pool = await WorkerPool.start({
      size: 3,
      createEndpoint: (i) => {
        const ep = fakeEndpoint(() => fakeCoreModule(i));
        endpoints.push(ep);
        return ep;
      },
      onStatus: (s) => seen.push(s.filter((w) => w.state === 'ready').length),
    });
    expect(pool.size).toBe(3);
    expect(pool.readyCount).toBe(3);
    expect(seen.at(-1)).toBe(3);
    expect(pool.statuses.map((s) => s.info)).toEqual(
      Array(3).fill({ physicsVersion: 7, genomeLen: 4, nodeCount: 3, figureName: 'Triangle' }),
    );
    for (const ep of endpoints) expect(ep.received.map((r) => r.method)).toEqual(['init']);
    pool.terminate();
    expect(endpoints.every((ep) => ep.terminated)).toBe(true);
  });

  it('returns map() results in input order even when workers finish out of order', async () => {
    // Worker 0 is slow, worker 1 fast: replies arrive out of order.
    const pool = await WorkerPool.start({
      size: 2,
      createEndpoint: (i) => fakeEndpoint(() => fakeCoreModule(i), { delay: (r) => (r.method === 'init' ? 0 : i === 0 ? 30 : 1) }),
    });
    const seeds = [10, 20, 30, 40, 50];
    const results = await pool.map(
      'evaluateRandom',
      seeds.map((seed) => ({ seed })),
    );
    expect(results.map((r) => r.values[0])).toEqual(seeds.map((s) => 4 * s + 6));
    // Spread over both workers (the term carries the worker's tag).
    expect(new Set(results.map((r) => r.values[3]))).toEqual(new Set([0, 1]));
    pool.terminate();
  });

  it('sends a call to the requested worker and to the least busy one otherwise', async () => {
    const endpoints: FakeEndpoint[] = [];
    const pool = await WorkerPool.start({
      size: 3,
      createEndpoint: () => {
        const ep = fakeEndpoint(() => fakeCoreModule(), { delay: () => 5 });
        endpoints.push(ep);
        return ep;
      },
    });
    await pool.call('figure', {}, { worker: 2 });
    expect(endpoints.map((e) => e.received.length)).toEqual([1, 1, 2]);
    const calls = [0, 1, 2].map((seed) => pool.call('randomGenome', { seed }));
    expect(endpoints.map((e) => e.received.length)).toEqual([2, 2, 3]);
    await Promise.all(calls);
    pool.terminate();
  });

  it('delivers typed arrays intact', async () => {
    const pool = await WorkerPool.start({ size: 1, createEndpoint: () => fakeEndpoint(() => fakeCoreModule()) });
    const fig = await pool.call('figure', {});
    expect(fig.nodes).toBeInstanceOf(Float64Array);
    expect(Array.from(fig.rods)).toEqual([0, 1, 1, 2]);
    const ev = await pool.call('evaluate', { genome: new Float64Array([1, 2, 3.5]) });
    expect(ev.values[0]).toBe(6.5);
    pool.terminate();
  });

  it('rejects start with the stage when the .wasm cannot be fetched', async () => {
    const loader = () => {
      throw new CoreLoadError('wasm-fetch', 'downloading evomotion_core_bg.wasm failed: HTTP 404 Not Found');
    };
    const statuses: string[][] = [];
    const error = await WorkerPool.start({
      size: 2,
      createEndpoint: () => fakeEndpoint(loader),
      onStatus: (s) => statuses.push(s.map((w) => w.state)),
    }).catch((e: unknown) => e);
    expect(error).toBeInstanceOf(PoolStartError);
    const e = error as PoolStartError;
    expect(e.failure.stage).toBe('wasm-fetch');
    expect(e.failure.message).toMatch(/HTTP 404/);
    expect(e.statuses.map((s) => s.state)).toEqual(['failed', 'failed']);
    expect(statuses.at(-1)).toEqual(['failed', 'failed']);
  });

  it('rejects start when a worker script fails to load, and terminates the others', async () => {
    const endpoints: FakeEndpoint[] = [];
    const error = await WorkerPool.start({
      size: 3,
      createEndpoint: (i) => {
        const ep = fakeEndpoint(() => fakeCoreModule(), i === 1 ? { failToLoad: 'the worker script could not be loaded' } : {});
        endpoints.push(ep);
        return ep;
      },
    }).catch((e: unknown) => e as PoolStartError);
    expect(error).toBeInstanceOf(PoolStartError);
    expect((error as PoolStartError).failure).toEqual({ stage: 'worker', message: 'the worker script could not be loaded' });
    expect((error as PoolStartError).statuses.map((s) => s.state)).toEqual(['ready', 'failed', 'ready']);
    expect(endpoints.every((ep) => ep.terminated)).toBe(true);
  });

  it('reports a rejected configuration as a config failure', async () => {
    const error = await WorkerPool.start({
      size: 1,
      createEndpoint: () => fakeEndpoint(() => fakeCoreModule(0, { rejectConfig: true })),
    }).catch((e: unknown) => e as PoolStartError);
    expect((error as PoolStartError).failure.stage).toBe('config');
    expect((error as PoolStartError).failure.message).toMatch(/figure is missing/);
  });

  it('reports a worker that creation throws for', async () => {
    const error = await WorkerPool.start({
      size: 2,
      createEndpoint: () => {
        throw new Error('Worker is not defined');
      },
    }).catch((e: unknown) => e as PoolStartError);
    expect((error as PoolStartError).failure.message).toMatch(/Worker is not defined/);
  });

  it('times out a worker that never answers', async () => {
    vi.useFakeTimers();
    const started = WorkerPool.start({
      size: 1,
      initTimeoutMs: 5_000,
      createEndpoint: () => fakeEndpoint(() => fakeCoreModule(), { silent: true }),
    }).catch((e: unknown) => e as PoolStartError);
    await vi.advanceTimersByTimeAsync(5_001);
    const error = await started;
    expect((error as PoolStartError).failure.stage).toBe('timeout');
  });

  it('rejects pending calls of a worker that crashes, and routes later calls elsewhere', async () => {
    const endpoints: FakeEndpoint[] = [];
    const pool = await WorkerPool.start({
      size: 2,
      createEndpoint: () => {
        const ep = fakeEndpoint(() => fakeCoreModule(), { delay: (r) => (r.method === 'init' ? 0 : 50) });
        endpoints.push(ep);
        return ep;
      },
    });
    const doomed = pool.call('figure', {}, { worker: 0 });
    endpoints[0]!.crash('out of memory');
    await expect(doomed).rejects.toBeInstanceOf(WorkerFailure);
    await expect(doomed).rejects.toThrow('out of memory');
    expect(pool.readyCount).toBe(1);
    await expect(pool.call('figure', {}, { worker: 0 })).rejects.toThrow('out of memory');
    const fig = await pool.call('figure', {});
    expect(fig.nodes.length).toBe(6);
    expect(endpoints[1]!.received.map((r) => r.method)).toEqual(['init', 'figure']);
    pool.terminate();
    await expect(pool.call('figure', {})).rejects.toThrow(/terminated/);
  });

  it('drops quietly a reply that arrives after terminate()', async () => {
    const warn = vi.spyOn(console, 'warn').mockImplementation(() => {});
    let ep: FakeEndpoint | null = null;
    const pool = await WorkerPool.start({
      size: 1,
      createEndpoint: () =>
        (ep = fakeEndpoint(() => fakeCoreModule(), { delay: (r) => (r.method === 'init' ? 0 : 20), lateReplies: true })),
    });
    const settled = ep!.settled;
    const pending = pool.call('figure', {});
    pool.terminate();
    await expect(pending).rejects.toThrow(/terminated/);
    // Once the late reply has been delivered (however long that takes), nothing was said.
    await vi.waitFor(() => expect(ep!.settled).toBe(settled + 1), { timeout: 10_000 });
    expect(warn).not.toHaveBeenCalled();
    warn.mockRestore();
  });

  it('refuses a size that is not a positive integer', async () => {
    await expect(WorkerPool.start({ size: 0, createEndpoint: () => fakeEndpoint(() => fakeCoreModule()) })).rejects.toThrow(RangeError);
  });
});
