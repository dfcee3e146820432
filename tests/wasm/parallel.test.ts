/**
 * The coordinator on real Node worker_threads running the WASM build: the same curves,
 * bit for bit, with 1, 2 and 4 workers, for whole runs (a comparison), sliced
 * generations and dga demes on workers, all equal to one `SearchRun` stepped alone in
 * this thread. Also: a crashed worker is replaced and its work redone with the same
 * result; pause / resume / stop; the best controller so far (onBest). The 2-worker pool's
 * cores run their warm-up search first, as the app's do.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { Worker } from 'node:worker_threads';
import { loadCoreNode } from '../../web/src/wasm/node';
import { parseCoreConfig } from '../../web/src/wasm/core-json';
import type { Config } from '../../web/src/config/schema';
import type { Grid } from '../../web/src/generated/core-types';
import type { CoreModule, SearchModule } from '../../web/src/wasm/core';
import {
  Coordinator,
  defaultParallelism,
  type BestReport,
  type JobResult,
  type RunHandle,
  type Parallelism,
  type RunSpecJson,
} from '../../web/src/workers/coordinator';
import { NODE_WORKER_URL, nodeWorkerEndpoint, startCoreNodeWorker } from '../../web/src/workers/node-endpoint';
import type { WorkerEndpoint } from '../../web/src/workers/endpoint';
import { warmUp } from '../../web/src/workers/handler';

let core: CoreModule & SearchModule;
let config: Config;
const coordinators = new Map<number, Coordinator>();

beforeAll(async () => {
  core = loadCoreNode() as CoreModule & SearchModule;
  const c = parseCoreConfig(core.default_config_json());
  c.physics.duration = 0.5; // short motions keep the test fast; results are still exact
  config = c;
  for (const n of [1, 2, 4]) {
    // The 2-worker pool warms its cores up as the app's does: its results must not show it.
    const co = new Coordinator(() => startCoreNodeWorker(), n, { warmUp: n === 2 });
    await co.start();
    coordinators.set(n, co);
  }
}, 60_000);

afterAll(() => {
  for (const c of coordinators.values()) c.close();
});

const spec = (preset: string, budget: number, seed: number): RunSpecJson => ({ config, algorithm: { preset }, budget, seed });

interface Reference {
  curve: Float64Array;
  bestFitness: number;
  bestGenome: Float64Array;
  invalid: number;
}

function reference(s: RunSpecJson): Reference {
  const run = new core.SearchRun(JSON.stringify(s));
  try {
    run.step(0xffffffff);
    return { curve: run.curve_from(0), bestFitness: run.best_fitness(), bestGenome: run.best_genome(), invalid: run.invalid() };
  } finally {
    run.free();
  }
}

/** Bit-for-bit comparison (Object.is tells −0 from 0). */
function expectSame(r: JobResult, ref: Reference, label: string): void {
  expect(r.stopped, label).toBe(false);
  expect(r.evaluations, label).toBe(ref.curve.length);
  expect(r.curve.length, label).toBe(ref.curve.length);
  const firstDiff = r.curve.findIndex((v, i) => !Object.is(v, ref.curve[i]));
  expect(firstDiff, `${label}: first differing evaluation`).toBe(-1);
  expect(Object.is(r.bestFitness, ref.bestFitness), label).toBe(true);
  expect(Array.from(r.bestGenome), label).toEqual(Array.from(ref.bestGenome));
  expect(r.invalid, label).toBe(ref.invalid);
}

/** Every best `h` reports. */
function collectBests(h: RunHandle): BestReport[] {
  const bests: BestReport[] = [];
  h.onBest((b) => bests.push(b));
  return bests;
}

/**
 * The bests heard: at least one, strictly better each time, each where the curve first
 * reaches its fitness; the last one is the result's best, genome bit for bit.
 */
function expectBests(bests: BestReport[], r: JobResult, label: string): void {
  expect(bests.length, label).toBeGreaterThan(0);
  bests.forEach((b, i) => {
    expect(Number.isFinite(b.fitness), label).toBe(true);
    if (i > 0) expect(b.fitness, label).toBeGreaterThan(bests[i - 1]!.fitness);
    expect(Object.is(r.curve[b.evaluations - 1], b.fitness), `${label}: best ${i} found after ${b.evaluations}`).toBe(true);
    if (b.evaluations > 1) expect(r.curve[b.evaluations - 2]!, label).toBeLessThan(b.fitness);
  });
  const last = bests[bests.length - 1]!;
  expect(Object.is(last.fitness, r.bestFitness), label).toBe(true);
  expect(last.genome).toBeInstanceOf(Float64Array);
  expect(Array.from(last.genome), label).toEqual(Array.from(r.bestGenome));
}

describe('coordinator on worker_threads: independent of the number of workers', () => {
  it('the warm-up search runs on the real core (its failures are not reported by init)', () => {
    expect(() => warmUp(core)).not.toThrow();
  });

  it('picks the parallelism from the algorithm', () => {
    expect(defaultParallelism(spec('DGA-3', 1, 0))).toBe('demes');
    expect(defaultParallelism(spec('GGA-1', 1, 0))).toBe('sliced');
    expect(defaultParallelism(spec('EP1-2', 1, 0))).toBe('sliced');
    expect(defaultParallelism(spec('SSGA-1', 1, 0))).toBe('whole');
    expect(defaultParallelism(spec('SPHC-1', 1, 0))).toBe('lineages');
    expect(defaultParallelism(spec('RGT', 1, 0))).toBe('lineages');
    expect(defaultParallelism({ ...spec('x', 1, 0), algorithm: { algorithm: 'ep2', population: 5 } })).toBe('whole');
  });

  it('a comparison (whole runs) gives the same curves with 1, 2 and 4 workers', async () => {
    const jobs = (['SSGA-1', 'EP2-1', 'SHC', 'SPHC-1', 'DGA-1', 'CMA-ES'] as const).flatMap((p, i) =>
      [0, 1].map((seed) => ({ id: `${p}#${seed}`, spec: spec(p, 300 + 37 * i, seed), checkpointEvery: 100 })),
    );
    const refs = jobs.map((j) => reference(j.spec));
    for (const [n, c] of coordinators) {
      const progress = new Set<string>();
      const t0 = performance.now();
      const results = await c.runJobs(jobs, (p) => progress.add(p.id));
      const wall = performance.now() - t0;
      // Each job's time counts from getting its worker, not from being queued.
      expect(results.reduce((s, r) => s + r.elapsedMs, 0)).toBeLessThanOrEqual(n * wall + 1);
      expect(results.map((r) => r.id)).toEqual(jobs.map((j) => j.id));
      results.forEach((r, i) => {
        expectSame(r, refs[i]!, `${r.id} on ${n} workers`);
        const at: number[] = [];
        for (let k = 100; k <= r.curve.length; k += 100) at.push(k);
        if (r.curve.length % 100) at.push(r.curve.length);
        expect(Array.from(r.checkpoints!)).toEqual(at.map((k) => r.curve[k - 1]));
      });
      expect(progress.size).toBe(jobs.length);
    }
  }, 120_000);

  it.each([
    ['GGA-1', 'sliced', 530],
    ['EP1-1', 'sliced', 410],
    ['SPHC-1', 'sliced', 333],
    // Crosses SPHC-1's first reseed (generation 100) and ends in a round the budget cuts.
    ['SPHC-1', 'lineages', 1234],
    ['RGT', 'lineages', 333],
    ['CMA-ES', 'sliced', 200],
    ['DGA-1', 'demes', 901],
    ['DGA-2', 'demes', 455],
    ['SSGA-1', 'whole', 300],
  ] as [string, Parallelism, number][])(
    '%s %s: same curve with 1, 2 and 4 workers',
    async (preset, mode, budget) => {
      const s = spec(preset, budget, 3);
      const ref = reference(s);
      for (const [n, c] of coordinators) {
        const handle = c.runSearch({ id: `${preset}-${n}`, spec: s }, mode);
        const live = new Float64Array(budget);
        let next = 0;
        handle.onCurve((start, values) => {
          expect(start).toBe(next); // contiguous, never repeated
          live.set(values, start);
          next = start + values.length;
        });
        const r = await handle.result;
        expectSame(r, ref, `${preset} ${mode} on ${n} workers`);
        expect(next).toBe(budget);
        expect(Array.from(live)).toEqual(Array.from(ref.curve));
      }
    },
    120_000,
  );
});

/** Starts worker threads and kills the `victim`-th one (0-based) after `afterRequests` requests of `method`. */
function crashingFactory(victim: number, method: string, afterRequests: number): { make: () => WorkerEndpoint; crashed: () => boolean } {
  let made = 0;
  let crashed = false;
  return {
    crashed: () => crashed,
    make: () => {
      const index = made++;
      const worker = new Worker(NODE_WORKER_URL);
      const ep = nodeWorkerEndpoint(worker);
      if (index !== victim) return ep;
      let seen = 0;
      return {
        ...ep,
        post(message, transfer) {
          ep.post(message, transfer);
          if (message.method === method && ++seen === afterRequests) {
            crashed = true;
            void worker.terminate(); // the thread dies mid-job: 'exit' reports the crash
          }
        },
      };
    },
  };
}

describe('a crashed worker is replaced and its work redone', () => {
  it.each([
    ['SSGA-1', 'whole', 'runStep', 0, 2],
    ['GGA-1', 'sliced', 'runBatch', 0, 3], // the holder
    ['GGA-1', 'sliced', 'evaluateRows', 1, 3], // a slice
    ['SPHC-1', 'lineages', 'runClimb', 1, 3], // a replica while climbing
    ['SPHC-1', 'lineages', 'runClimb', 0, 2], // the reporting replica while it replays the last climb
    ['DGA-1', 'demes', 'demeEpoch', 1, 3],
  ] as [string, Parallelism, string, number, number][])(
    '%s %s: %s on worker %i crashes → same result',
    async (preset, mode, method, victim, after) => {
      const s = spec(preset, 520, 5);
      const ref = reference(s);
      const f = crashingFactory(victim, method, after);
      const replaced: number[] = [];
      const c = new Coordinator(f.make, 2, { onWorkerReplaced: (i) => replaced.push(i) });
      try {
        await c.start();
        const h = c.runSearch({ id: 'crash', spec: s }, mode);
        const bests = collectBests(h);
        let next = 0;
        h.onCurve((start, values) => {
          expect(start).toBe(next);
          next = start + values.length;
        });
        const r = await h.result;
        expect(f.crashed()).toBe(true);
        expect(replaced).toEqual([victim]);
        expectSame(r, ref, `${preset} ${mode} after a crash`);
        expect(next).toBe(520);
        expectBests(bests, r, `${preset} ${mode} bests after a crash`); // nothing heard twice
      } finally {
        c.close();
      }
    },
    60_000,
  );

  it('a comparison job whose worker dies is re-run with the same result', async () => {
    const jobs = ['SHC', 'EP2-1', 'SSGA-1'].map((p, i) => ({ id: p, spec: spec(p, 400, i) }));
    const f = crashingFactory(1, 'runStep', 2);
    const c = new Coordinator(f.make, 2);
    try {
      await c.start();
      const rs = await c.runJobs(jobs);
      expect(f.crashed()).toBe(true);
      rs.forEach((r, i) => {
        expectSame(r, reference(jobs[i]!.spec), r.id);
      });
    } finally {
      c.close();
    }
  }, 60_000);
});

describe('onBest: the best controller so far', () => {
  let fast: Coordinator;
  beforeAll(async () => {
    // Callbacks after every reply (not every ~100 ms): many bests during short runs.
    fast = new Coordinator(() => startCoreNodeWorker(), 3, { stepMs: 0 });
    await fast.start();
  }, 60_000);
  afterAll(() => fast.close());

  it.each([
    ['SSGA-1', 'whole', 700],
    ['SHC', 'whole', 500],
    ['GGA-1', 'sliced', 530],
    ['CMA-ES', 'sliced', 400],
    ['DGA-1', 'demes', 901],
  ] as [string, Parallelism, number][])(
    '%s %s: strictly better bests, the last one the result’s, on any pool',
    async (preset, mode, budget) => {
      const s = spec(preset, budget, 3);
      const ref = reference(s);
      const check = new core.Core(JSON.stringify(config));
      try {
        const heard: number[][] = [];
        for (const [label, c] of [...[...coordinators].map(([n, c]) => [`${n} workers`, c] as const), ['3 fast workers', fast] as const]) {
          const h = c.runSearch({ id: `best-${preset}`, spec: s }, mode);
          const bests = collectBests(h);
          let curveAt = 0;
          h.onCurve((start, values) => (curveAt = start + values.length));
          h.onBest((b) => expect(b.evaluations, 'a best is heard with (or after) its curve value').toBeLessThanOrEqual(curveAt));
          const r = await h.result;
          expectSame(r, ref, `${preset} ${mode} on ${label}`);
          expectBests(bests, r, `${preset} ${mode} on ${label}`);
          // Each best genome scores its fitness.
          for (const b of bests) expect(Object.is(check.evaluate(b.genome)[0], b.fitness)).toBe(true);
          heard.push(bests.map((b) => b.evaluations));
        }
        // Callbacks after every reply: several bests heard (seed 3 improves over several batches).
        expect(heard[heard.length - 1]!.length).toBeGreaterThan(1);
      } finally {
        check.free();
      }
    },
    120_000,
  );

  it('a stopped run’s last best is its result’s best', async () => {
    // Stopped by the test hook once 1,000 evaluations are known: a generation boundary,
    // far from the end of the budget on any machine.
    const c = new Coordinator(() => startCoreNodeWorker(), 2, {
      hooks: { onStep: (at) => at.id === 'best-stop' && at.evaluations >= 1000 && at.stop() },
    });
    try {
      await c.start();
      const h = c.runSearch({ id: 'best-stop', spec: spec('GGA-1', 40_000, 4) }, 'sliced');
      const bests = collectBests(h);
      const r = await h.result;
      expect(r.stopped).toBe(true);
      expect(r.evaluations).toBeGreaterThanOrEqual(1000);
      expect(r.evaluations).toBeLessThan(40_000);
      expectBests(bests, r, 'stopped GGA-1');
    } finally {
      c.close();
    }
  }, 60_000);
});

/**
 * Pause, stop and abort happen where the coordinator's test hooks say, after so many
 * evaluations, not after a sleep; a paused run is looked at once it stands still
 * (`onParked`). Each test has a coordinator of its own, so that one failing cannot leave
 * another's workers busy.
 */
describe('pause, resume, stop', () => {
  /** Resolves when a run of `id` first stands still, with its evaluations then. */
  const parkedOnce = () => {
    let resolve!: (evaluations: number) => void;
    const parked = new Promise<number>((r) => (resolve = r));
    return { parked, onParked: (at: { evaluations: number }) => resolve(at.evaluations) };
  };

  it('stop keeps what was found: a prefix of the full curve', async () => {
    const first = parkedOnce();
    const c = new Coordinator(() => startCoreNodeWorker(), 2, {
      hooks: { onParked: first.onParked, onStep: (at) => at.evaluations >= 500 && at.stop() },
    });
    try {
      await c.start();
      const s = spec('SSGA-1', 2_000_000, 1);
      const h = c.runSearch({ id: 'stop', spec: s });
      let seen = 0;
      h.onProgress((p) => {
        seen = p.evaluations;
      });
      h.pause(); // before its first step lands: it stands still after the steps in flight
      const parkedAt = await first.parked;
      expect(seen).toBe(parkedAt); // what it did is shown
      expect(parkedAt).toBeLessThan(500); // the first two steps at most (8 and 16 evaluations)
      h.resume();
      const r = await h.result;
      expect(r.stopped).toBe(true);
      expect(r.evaluations).toBeGreaterThanOrEqual(500);
      expect(r.evaluations).toBeLessThan(2_000_000);
      const run = new core.SearchRun(JSON.stringify({ ...s, budget: r.evaluations }));
      run.step(0xffffffff);
      expect(Array.from(r.curve)).toEqual(Array.from(run.curve_from(0)));
      run.free();
    } finally {
      c.close();
    }
  }, 60_000);

  it('a lineage run paused stands still where its replicas agree, and resumed ends as if never paused', async () => {
    const first = parkedOnce();
    // Paused by the hook at its first exchange with evaluations, far from the end.
    let pausedOnce = false;
    const c = new Coordinator(() => startCoreNodeWorker(), 2, {
      hooks: {
        onParked: first.onParked,
        onStep: (at) => {
          if (pausedOnce || at.evaluations === 0) return;
          pausedOnce = true;
          at.pause();
        },
      },
    });
    try {
      await c.start();
      const s = spec('SPHC-1', 40_000, 3);
      const h = c.runSearch({ id: 'pause-lineages', spec: s }, 'lineages');
      let seen = 0;
      let curveEnd = 0;
      let heardWhileParked = 0;
      let parked = false;
      h.onProgress((p) => {
        seen = p.evaluations;
        if (parked) heardWhileParked++;
      });
      h.onCurve((start, values) => {
        curveEnd = start + values.length;
        if (parked) heardWhileParked++;
      });
      const paused = await first.parked;
      parked = true;
      expect(seen).toBe(paused); // where it stands is shown
      expect(curveEnd).toBe(paused); // and what was climbed
      expect(paused).toBeGreaterThan(0);
      expect(paused).toBeLessThan(40_000);
      // Standing still: nothing more is heard however long it stays paused (a turn of the
      // event loop for the replies a wrongly running run would send; a correct one sends none).
      await new Promise((r) => setTimeout(r, 50));
      expect(heardWhileParked).toBe(0);
      expect(seen).toBe(paused);
      parked = false;
      h.resume();
      const r = await h.result;
      expect(r.stopped).toBe(false);
      expectSame(r, reference(s), 'SPHC-1 lineages paused and resumed');
    } finally {
      c.close();
    }
  }, 60_000);

  it('an aborted comparison resolves every job as stopped', async () => {
    const ac = new AbortController();
    // Aborted by the hook at the first step of the first job: no job can end on its own.
    const c = new Coordinator(() => startCoreNodeWorker(), 2, {
      hooks: { onStep: (at) => at.id === 'a0' && at.evaluations > 0 && ac.abort() },
    });
    try {
      await c.start();
      const jobs = [0, 1, 2, 3].map((seed) => ({ id: `a${seed}`, spec: spec('SHC', 2_000_000, seed) }));
      const rs = await c.runJobs(jobs, undefined, ac.signal);
      expect(ac.signal.aborted).toBe(true);
      expect(rs.every((r) => r.stopped)).toBe(true);
      expect(rs[0]!.evaluations).toBeGreaterThan(0);
      expect(rs[2]!.evaluations).toBe(0); // never started
      expect(rs[3]!.evaluations).toBe(0);
    } finally {
      c.close();
    }
  }, 60_000);
});

describe('runs that map behaviours: the archive is independent of the workers', () => {
  // A grid over what short motions do, so that a short run fills many cells.
  const grid: Grid = {
    x: { descriptor: 'airtime', min: 0, max: 0.3, bins: 8 },
    y: { descriptor: 'distance', min: -0.2, max: 0.2, bins: 6 },
  };
  const mapElites: RunSpecJson['algorithm'] = {
    algorithm: 'mapelites',
    population: 16,
    mutationRate: 1,
    crossoverRate: 0.2,
    initialSamples: 64,
  };
  const mapped = (algorithm: RunSpecJson['algorithm'], budget: number, seed: number): RunSpecJson => ({
    config,
    algorithm,
    budget,
    seed,
    grid,
  });

  /** The archive of one SearchRun stepped alone in this thread, as rows. */
  function referenceArchive(s: RunSpecJson): { flat: Float64Array; coverage: number; qdScore: number; genomeLen: number } {
    const run = new core.SearchRun(JSON.stringify(s));
    try {
      run.step(0xffffffff);
      return { flat: run.archive_since(0), coverage: run.coverage(), qdScore: run.qd_score(), genomeLen: run.genome_len() };
    } finally {
      run.free();
    }
  }

  /** A result's archive laid out as the core's rows. */
  function flatOf(r: JobResult): Float64Array {
    return Float64Array.from((r.archive?.elites ?? []).flatMap((e) => [e.cell, e.fitness, e.foundAt, ...e.descriptors, ...e.genome]));
  }

  it.each([
    ['MAP-Elites', mapElites, 'sliced', 333],
    // A mapped SPHC cannot be climbed: it runs sliced, with the same archive.
    ['SPHC-1, mapped', { preset: 'SPHC-1' }, 'lineages', 250],
  ] as [string, RunSpecJson['algorithm'], Parallelism, number][])(
    '%s: the same archive with 1, 2 and 4 workers, heard live',
    async (_, algorithm, mode, budget) => {
      const s = mapped(algorithm, budget, 4);
      const ref = referenceArchive(s);
      expect(ref.coverage).toBeGreaterThan(0.1);
      for (const [n, c] of coordinators) {
        const h = c.runSearch({ id: `atlas-${n}`, spec: s }, mode);
        const live = new Map<number, number>();
        h.onArchive((u) => {
          for (const e of u.elites) {
            expect(e.foundAt).toBeGreaterThan(live.get(e.cell) ?? 0); // an update only ever improves a cell
            live.set(e.cell, e.foundAt);
          }
        });
        const r = await h.result;
        expectSame(r, reference(s), `${n} workers`);
        expect(Array.from(flatOf(r)), `${n} workers`).toEqual(Array.from(ref.flat));
        expect(r.archive?.coverage).toBe(ref.coverage);
        expect(r.archive?.qdScore).toBe(ref.qdScore);
        expect(live.size).toBe(r.archive?.elites.length);
      }
    },
    120_000,
  );

  it.each([
    ['runBatch', 0, 4], // the holder
    ['evaluateRows', 1, 3], // a slice
  ] as [string, number, number][])(
    'MAP-Elites: %s on worker %i crashes → same archive',
    async (method, victim, after) => {
      const s = mapped(mapElites, 300, 6);
      const ref = referenceArchive(s);
      const f = crashingFactory(victim, method, after);
      const c = new Coordinator(f.make, 2);
      try {
        await c.start();
        const r = await c.runSearch({ id: 'atlas-crash', spec: s }).result;
        expect(f.crashed()).toBe(true);
        expect(Array.from(flatOf(r))).toEqual(Array.from(ref.flat));
      } finally {
        c.close();
      }
    },
    60_000,
  );
});
