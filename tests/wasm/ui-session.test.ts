/**
 * The UI's session and lens on the real WASM build in Node: the page's replay core agrees
 * with the search, and a run started from the Evolve form through the real coordinator
 * (in-thread workers) gives the same best fitness as one `SearchRun` stepped alone.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import * as pkg from '@core/evomotion_core.js';
import { loadCoreNode } from '../../web/src/wasm/node';
import { parseCoreConfig } from '../../web/src/wasm/core-json';
import type { Config } from '../../web/src/config/schema';
import { createLens, type Lens } from '../../web/src/render/lens';
import { rulesOf } from '../../web/src/app/controller';
import { initialState, update, type Action, type AppState } from '../../web/src/app/state';
import { createSession } from '../../web/src/ui/session';
import { createTraces, PAGE_TRACE_STEPS, type Traces } from '../../web/src/ui/traces';
import { WorkerPool } from '../../web/src/workers/pool';
import { Coordinator } from '../../web/src/workers/coordinator';
import { fakeEndpoint } from '../support/fakes';
import { goldenFitness } from '../support/golden';
import { trackWorkers } from '../../web/src/ui/engine';
import type { JobResult, SearchService } from '../../web/src/app/jobs';

let lens: Lens;
let traces: Traces;
beforeAll(() => {
  loadCoreNode();
  lens = createLens(pkg);
  traces = createTraces({
    lens: () => lens,
    startWorker: () => WorkerPool.start({ size: 1, createEndpoint: () => fakeEndpoint(() => loadCoreNode()) }),
  });
});

const until = async (cond: () => boolean, ms = 20_000): Promise<void> => {
  const t0 = Date.now();
  while (!cond()) {
    if (Date.now() - t0 > ms) throw new Error('timed out');
    await new Promise((r) => setTimeout(r, 5));
  }
};

describe('lens (the page core)', () => {
  it('reads the catalogue: 5 figures, 5 problems, the 19 study presets, PGA, CMA-ES, sep-CMA-ES and MAP-Elites', () => {
    expect(lens.catalog.figures.map((f) => f.id)).toEqual(expect.arrayContaining(['star-man', 'lamp', 'worm', 'biped', 'table']));
    expect(lens.catalog.problems.map((p) => p.id)).toEqual(['jump', 'walk', 'clearance', 'somersault', 'leap']);
    expect(lens.catalog.algorithms).toHaveLength(23);
    expect(lens.catalog.algorithms.map((a) => a.name)).toEqual(expect.arrayContaining(['SPHC-1', 'CMA-ES', 'PGA', 'RGT']));
  });

  it('traces the golden genome to the golden fitness, with 10 ms frames over 5 s', () => {
    const config = parseCoreConfig(pkg.default_config_json());
    const genome = lens.randomGenome(config, 1);
    const trace = lens.trace(config, genome);
    expect(trace.fitness).toBe(goldenFitness());
    expect(trace.valid).toBe(true);
    expect(trace.frameCount).toBe(501);
    expect(trace.duration).toBeCloseTo(5, 9);
    const facts = lens.facts(config);
    expect(facts.fitnessText).toBe('1 × highest centre-of-mass height (m)');
    expect(facts.layout.ruleLen).toBe(29);
    const rules = rulesOf(facts.layout, genome);
    expect(rules).toHaveLength(10);
    expect(rules[0]!.boxes).toHaveLength(12);
    expect(rules.every((r) => r.tau >= 0.1 && r.tau <= 1)).toBe(true);
  });

  it('shows a physics-invalid genome as invalid with the reason in words', () => {
    const config = parseCoreConfig(pkg.default_config_json());
    const genome = lens.randomGenome(config, 1);
    genome[3] = NaN;
    const trace = lens.trace(config, genome);
    expect(trace.valid).toBe(false);
    expect(trace.fitness).toBe(-Infinity);
    expect(lens.invalidReason(trace.reasonCode)).toMatch(/non-finite/);
  });
});

describe('session on the real coordinator', () => {
  it('Evolve → SPHC-1 gives the same best as a SearchRun alone, and Watch replays it', async () => {
    let state: AppState = initialState;
    const dispatch = (a: Action): void => {
      state = update(state, a);
    };
    const replaced: number[] = [];
    const tracker = trackWorkers(
      2,
      () => fakeEndpoint(() => loadCoreNode()),
      () => {},
    );
    const coordinator = new Coordinator(() => tracker.makeEndpoint(), 2, {
      onWorkerReplaced: (i) => {
        tracker.replacing(i);
        replaced.push(i);
      },
    });
    await coordinator.start();
    try {
      dispatch({ type: 'catalog', catalog: lens.catalog });
      dispatch({ type: 'ready' });
      const session = createSession({ getState: () => state, dispatch, search: () => coordinator, lens: () => lens, traces: () => traces });
      dispatch({ type: 'evolve-form', patch: { problem: 'jump', algorithm: 'SPHC-1', budget: 300, seed: 2, parallelism: 'sliced' } });
      session.startEvolve();
      expect(state.evolve.run?.status).toBe('running');
      await until(() => state.evolve.run?.status === 'done');

      const alone = new pkg.SearchRun(
        JSON.stringify({ config: parseCoreConfig(pkg.default_config_json()), algorithm: { preset: 'SPHC-1' }, budget: 300, seed: 2 }),
      );
      alone.step(300);
      const run = state.evolve.run!;
      expect(run.bestFitness).toBe(alone.best_fitness());
      expect(run.curve.length).toBe(300);
      expect(Array.from(run.curve.buffer.subarray(0, 300))).toEqual(Array.from(alone.curve_from(0)));
      expect(Array.from(run.best!.genome)).toEqual(Array.from(alone.best_genome()));
      alone.free();

      // Watch follows the finished run: its replay scores the same fitness.
      expect(state.watch.source?.origin).toBe(run.id);
      expect(state.watch.trace?.fitness).toBe(run.bestFitness);
      expect(state.watch.playing).toBe(true);
    } finally {
      coordinator.close();
    }
    expect(replaced).toEqual([]);
  }, 30_000);

  it('a stopped run keeps its best; a comparison fills in per job', async () => {
    let state: AppState = initialState;
    const dispatch = (a: Action): void => {
      state = update(state, a);
    };
    // The run is held (the coordinator's test hook) once 50 evaluations are known, so the
    // stop comes mid-run on any machine.
    let release: (() => void) | null = null;
    const coordinator = new Coordinator(() => fakeEndpoint(() => loadCoreNode()), 2, {
      hooks: {
        onStep: (at) => {
          if (!release && at.evaluations > 50) release = at.hold();
        },
      },
    });
    await coordinator.start();
    try {
      dispatch({ type: 'catalog', catalog: lens.catalog });
      const session = createSession({ getState: () => state, dispatch, search: () => coordinator, lens: () => lens, traces: () => traces });
      dispatch({ type: 'evolve-form', patch: { problem: 'jump', algorithm: 'SHC', budget: 100_000, seed: 0, parallelism: 'whole' } });
      session.startEvolve();
      await until(() => release !== null);
      session.stopEvolve();
      release!();
      await until(() => state.evolve.run?.status === 'stopped');
      const run = state.evolve.run!;
      expect(run.evaluations).toBeLessThan(100_000);
      expect(run.best).not.toBeNull();
      expect(state.watch.trace?.fitness).toBe(run.best!.fitness);
      expect(state.notices.at(-1)?.text).toMatch(/stopped after/);

      dispatch({ type: 'compare-form', patch: { presets: ['RGT', 'SHC'], runs: 2, budget: 40 } });
      session.startCompare();
      expect(state.compare.jobs).toHaveLength(4);
      await until(() => state.compare.status === 'done');
      expect(Object.keys(state.compare.results).sort()).toEqual(['RGT#1', 'RGT#2', 'SHC#1', 'SHC#2']);
      for (const r of Object.values(state.compare.results)) expect(r.curve.length).toBe(40);
    } finally {
      coordinator.close();
    }
  }, 30_000);

  it('a worker crashed through the engine tracker is replaced, shown, and the result is unchanged', async () => {
    let state: AppState = initialState;
    const dispatch = (a: Action): void => {
      state = update(state, a);
    };
    const tracker = trackWorkers(
      2,
      () => fakeEndpoint(() => loadCoreNode()),
      (workers) => dispatch({ type: 'workers', workers }),
    );
    // Held (the coordinator's test hook) after 20 evaluations, so the crash comes mid-run.
    let release: (() => void) | null = null;
    const coordinator = new Coordinator(() => tracker.makeEndpoint(), 2, {
      onWorkerReplaced: (index, message) => {
        tracker.replacing(index);
        dispatch({ type: 'worker-replaced', index, message, at: 0 });
      },
      hooks: {
        onStep: (at) => {
          if (!release && at.evaluations > 20) release = at.hold();
        },
      },
    });
    await coordinator.start();
    try {
      expect(state.workers.map((w) => w.state)).toEqual(['ready', 'ready']);
      dispatch({ type: 'catalog', catalog: lens.catalog });
      const session = createSession({ getState: () => state, dispatch, search: () => coordinator, lens: () => lens, traces: () => traces });
      dispatch({ type: 'evolve-form', patch: { problem: 'jump', algorithm: 'RGT', budget: 600, seed: 5, parallelism: 'whole' } });
      session.startEvolve();
      await until(() => release !== null);
      // Whole runs go to the first free worker: crash both to be sure to hit it.
      expect(tracker.crash(0)).toBe(true);
      tracker.crash(1);
      release!();
      await until(() => state.evolve.run?.status === 'done');
      const alone = new pkg.SearchRun(
        JSON.stringify({ config: parseCoreConfig(pkg.default_config_json()), algorithm: { preset: 'RGT' }, budget: 600, seed: 5 }),
      );
      alone.step(600);
      expect(state.evolve.run!.bestFitness).toBe(alone.best_fitness());
      alone.free();
      expect(state.replacedWorkers).toBeGreaterThanOrEqual(1);
      expect(state.notices.some((n) => /Worker \d stopped .*replaced/.test(n.text))).toBe(true);
      // The replacement shows as ready again (an idle worker that died is replaced when next used).
      expect(state.workers.some((w) => w.state === 'ready')).toBe(true);
    } finally {
      coordinator.close();
    }
  }, 30_000);

  it('follows the best controller during a run when the handle reports it (onBest)', async () => {
    let state: AppState = initialState;
    const dispatch = (a: Action): void => {
      state = update(state, a);
    };
    const config = parseCoreConfig(pkg.default_config_json());
    let best: ((b: { genome: Float64Array; fitness: number; evaluations: number }) => void) | null = null;
    let finish: ((r: JobResult) => void) | null = null;
    const handle = {
      pause() {},
      resume() {},
      stop() {},
      result: new Promise<JobResult>((resolve) => (finish = resolve)),
      onProgress() {},
      onCurve() {},
      onBest(cb: typeof best) {
        best = cb;
      },
    };
    const search = { runSearch: () => handle, runJobs: async () => [] } as unknown as SearchService;
    dispatch({ type: 'catalog', catalog: lens.catalog });
    const session = createSession({ getState: () => state, dispatch, search: () => search, lens: () => lens, traces: () => traces });
    dispatch({ type: 'evolve-form', patch: { problem: 'jump', budget: 1000 } });
    session.startEvolve();
    const g = lens.randomGenome(config, 9);
    const f = lens.trace(config, g).fitness;
    best!({ genome: g, fitness: f, evaluations: 120 });
    expect(state.evolve.run?.best?.fitness).toBe(f);
    expect(state.watch.source?.origin).toBe('run-1');
    expect(state.watch.source?.label).toContain('best after 120 of 1,000 evaluations');
    expect(state.watch.trace?.fitness).toBe(f);
    finish!({
      id: 'run-1',
      curve: new Float64Array(1000).fill(f),
      bestFitness: f,
      bestGenome: g,
      invalid: 0,
      evaluations: 1000,
      stopped: false,
      elapsedMs: 1,
    });
    await until(() => state.evolve.run?.status === 'done');
    expect(state.watch.source?.label).toContain('after all 1,000 evaluations');
  });
});

describe('replays too long for the page', () => {
  // 20 s at 0.1 ms: 200,000 steps, twice what the page traces itself.
  const heavy = (): Config => {
    const config = parseCoreConfig(pkg.default_config_json());
    config.physics = { ...config.physics, dt: 0.0001, duration: 20 };
    return config;
  };

  it('are traced on the trace worker in pieces, with progress, bit for bit as on the page', async () => {
    let state: AppState = initialState;
    const progress: number[] = [];
    const dispatch = (a: Action): void => {
      if (a.type === 'watch-pending') progress.push(a.progress);
      state = update(state, a);
    };
    dispatch({ type: 'catalog', catalog: lens.catalog });
    const session = createSession({ getState: () => state, dispatch, search: () => null, lens: () => lens, traces: () => traces });
    const config = heavy();
    expect(lens.facts(config).steps).toBeGreaterThan(PAGE_TRACE_STEPS);
    const genome = lens.randomGenome(config, 4);
    const loaded = session.watch({ origin: 'test', label: 'heavy', genome, config, fitness: Number.NaN, noTouch: [] });
    expect(state.watch.pending?.label).toBe('heavy');
    const trace = await loaded;
    expect(state.watch.pending).toBeNull();
    expect(progress[0]).toBe(0);
    expect(progress.at(-1)).toBe(1);
    expect(progress.length).toBeGreaterThan(2);
    const onPage = lens.trace(config, genome);
    expect(trace).not.toBeNull();
    expect(Array.from(trace!.frames)).toEqual(Array.from(onPage.frames));
    expect(trace!.fitness).toBe(onPage.fitness);
    expect(state.watch.source?.fitness).toBe(onPage.fitness);
  }, 60_000);

  it('cancelled, they leave Watch as it was', async () => {
    let state: AppState = initialState;
    const dispatch = (a: Action): void => {
      state = update(state, a);
    };
    dispatch({ type: 'catalog', catalog: lens.catalog });
    const session = createSession({ getState: () => state, dispatch, search: () => null, lens: () => lens, traces: () => traces });
    const light = parseCoreConfig(pkg.default_config_json());
    await session.watch({
      origin: 'first',
      label: 'first',
      genome: lens.randomGenome(light, 1),
      config: light,
      fitness: Number.NaN,
      noTouch: [],
    });
    const before = state.watch;
    const config = heavy();
    const loaded = session.watch({
      origin: 'test',
      label: 'heavy',
      genome: lens.randomGenome(config, 4),
      config,
      fitness: Number.NaN,
      noTouch: [],
    });
    expect(state.watch.pending).not.toBeNull();
    session.cancelTrace();
    expect(await loaded).toBeNull();
    expect(state.watch.pending).toBeNull();
    expect(state.watch.source).toBe(before.source);
    expect(state.watch.trace).toBe(before.trace);
  }, 60_000);
});
