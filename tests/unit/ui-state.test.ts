/** The app's pure state: Evolve, Watch and Compare reducers and their composition. */
import { describe, expect, it } from 'vitest';
import { parseCatalog } from '../../web/src/app/catalog';
import { compareJobs, compareTotals, initialCompare, jobId, updateCompare } from '../../web/src/app/compare';
import { curveValues } from '../../web/src/app/curve';
import { activeRate, elapsedSeconds, initialEvolve, isActive, updateEvolve, type EvolveState } from '../../web/src/app/evolve';
import type { JobResult } from '../../web/src/app/jobs';
import { parsePageParams } from '../../web/src/app/params';
import { initialState, update } from '../../web/src/app/state';
import { initialWatch, snapSpeed, updateWatch, type WatchState } from '../../web/src/app/watch';
import type { Trace } from '../../web/src/render/trace';
import { sampleState } from '../support/shared-state';

const catalog = parseCatalog(
  JSON.stringify({
    figures: [{ id: 'star-man', name: 'Mr. Star-Man', figure: { rods: [{}, {}], noTouch: [1] } }],
    problems: [{ id: 'jump', name: 'Jump', description: '1 × height', fitness: { terms: [] } }],
    physics: { dt: 0.005 },
  }),
  JSON.stringify([
    { name: 'SPHC-1', spec: { algorithm: 'sphc', population: 10, reseedInterval: 100, mutationRate: 1 } },
    { name: 'RGT', spec: { algorithm: 'rgt' } },
  ]),
);

const spec = { config: sampleState().config, algorithm: { preset: 'SPHC-1' }, budget: 100, seed: 3 };
const result = (over: Partial<JobResult> = {}): JobResult => ({
  id: 'run-1',
  curve: Float64Array.from({ length: 100 }, (_, i) => i / 100),
  bestFitness: 0.99,
  bestGenome: new Float64Array([1, 2, 3]),
  invalid: 2,
  evaluations: 100,
  stopped: false,
  elapsedMs: 10,
  ...over,
});

describe('evolve state', () => {
  const started = (): EvolveState => updateEvolve(initialEvolve, { type: 'evolve-started', id: 'run-1', spec, at: 1000 });

  it('starts a run from the form and follows its progress and curve', () => {
    let s = started();
    expect(s.run?.status).toBe('running');
    expect(s.run?.budget).toBe(100);
    expect(s.run?.choice.seed).toBe(3);
    expect(isActive(s.run)).toBe(true);
    s = updateEvolve(s, {
      type: 'evolve-progress',
      progress: { id: 'run-1', evaluations: 40, budget: 100, bestFitness: 0.5, invalid: 1, evalsPerSecond: 400 },
    });
    s = updateEvolve(s, { type: 'evolve-curve', id: 'run-1', start: 0, values: [0.1, 0.2] });
    s = updateEvolve(s, { type: 'evolve-curve', id: 'run-1', start: 2, values: [0.3] });
    expect(s.run?.evaluations).toBe(40);
    expect(Array.from(curveValues(s.run!.curve))).toEqual([0.1, 0.2, 0.3]);
    // Messages of another run are ignored.
    const other = updateEvolve(s, {
      type: 'evolve-progress',
      progress: { id: 'run-9', evaluations: 99, budget: 100, bestFitness: 9, invalid: 0, evalsPerSecond: 1 },
    });
    expect(other).toBe(s);
  });

  it('pauses, resumes, stops and keeps what a stopped run found', () => {
    let s = started();
    s = updateEvolve(s, { type: 'evolve-paused', id: 'run-1', at: 1500 });
    expect(s.run?.status).toBe('paused');
    expect(elapsedSeconds(s.run!, 4000)).toBe(0.5); // the clock stops while paused
    s = updateEvolve(s, { type: 'evolve-resumed', id: 'run-1', at: 3500 });
    expect(s.run?.status).toBe('running');
    expect(s.run?.pausedMs).toBe(2000);
    expect(elapsedSeconds(s.run!, 4000)).toBe(1);
    s = updateEvolve(s, {
      type: 'evolve-progress',
      progress: { id: 'run-1', evaluations: 30, budget: 100, bestFitness: 0.5, invalid: 0, evalsPerSecond: 1 },
    });
    expect(activeRate(s.run!, 4000)).toBe(30);
    s = updateEvolve(s, { type: 'evolve-stopping', id: 'run-1' });
    expect(s.run?.status).toBe('stopping');
    s = updateEvolve(s, {
      type: 'evolve-finished',
      result: result({ stopped: true, evaluations: 50, curve: new Float64Array(50).fill(0.7), bestFitness: 0.7 }),
      at: 2000,
    });
    expect(s.run?.status).toBe('stopped');
    expect(s.run?.best?.fitness).toBe(0.7);
    expect(Array.from(s.run!.best!.genome)).toEqual([1, 2, 3]);
    expect(isActive(s.run)).toBe(false);
    // A late progress message does not revive it.
    const late = updateEvolve(s, {
      type: 'evolve-progress',
      progress: { id: 'run-1', evaluations: 60, budget: 100, bestFitness: 0.8, invalid: 0, evalsPerSecond: 1 },
    });
    expect(late.run?.evaluations).toBe(50);
  });

  it('keeps a better best when a worse one arrives, and records failures', () => {
    let s = started();
    s = updateEvolve(s, { type: 'evolve-best', id: 'run-1', best: { genome: new Float64Array([1]), fitness: 2, evaluations: 10 } });
    s = updateEvolve(s, { type: 'evolve-best', id: 'run-1', best: { genome: new Float64Array([2]), fitness: 1, evaluations: 20 } });
    expect(s.run?.best?.fitness).toBe(2);
    s = updateEvolve(s, { type: 'evolve-failed', id: 'run-1', message: 'boom', at: 5 });
    expect(s.run?.status).toBe('failed');
    expect(s.run?.error).toBe('boom');
  });

  it('a run that found nothing valid keeps no genome', () => {
    const s = updateEvolve(started(), {
      type: 'evolve-finished',
      result: result({ bestFitness: -Infinity, bestGenome: new Float64Array(0) }),
      at: 3,
    });
    expect(s.run?.best).toBeNull();
    expect(s.run?.bestFitness).toBe(-Infinity);
  });
});

describe('watch state', () => {
  const trace = { duration: 5, valid: true } as Trace;
  const loaded = (over: Partial<WatchState> = {}): WatchState => ({
    ...updateWatch(initialWatch, {
      type: 'watch-load',
      source: { origin: 'run-1', label: 'x', genome: new Float64Array(), config: spec.config, fitness: 1, noTouch: [] },
      trace,
      error: null,
      fitnessText: 'height',
      autoplay: true,
    }),
    ...over,
  });

  it('plays at the chosen speed and loops or stops at the end', () => {
    let s = loaded();
    expect(s.playing).toBe(true);
    s = updateWatch(s, { type: 'watch-speed', speed: 2 });
    s = updateWatch(s, { type: 'watch-tick', dt: 0.1 });
    expect(s.time).toBeCloseTo(0.2, 12);
    s = updateWatch({ ...s, time: 4.95 }, { type: 'watch-tick', dt: 0.05 });
    expect(s.time).toBeCloseTo(0.05, 9); // looped
    s = updateWatch({ ...s, loop: false, time: 4.95 }, { type: 'watch-tick', dt: 0.05 });
    expect(s.time).toBe(5);
    expect(s.playing).toBe(false);
    // Play again from the end starts over.
    expect(updateWatch(s, { type: 'watch-play' }).time).toBe(0);
  });

  it('never jumps more than 0.25 s of wall time per tick, and ignores ticks when paused', () => {
    const s = updateWatch(loaded(), { type: 'watch-tick', dt: 10 });
    expect(s.time).toBeCloseTo(0.25, 12);
    const paused = updateWatch(s, { type: 'watch-pause' });
    expect(updateWatch(paused, { type: 'watch-tick', dt: 0.1 })).toBe(paused);
  });

  it('seeks within the replay and snaps speeds to the offered ones', () => {
    const s = loaded();
    expect(updateWatch(s, { type: 'watch-seek', time: 9 }).time).toBe(5);
    expect(updateWatch(s, { type: 'watch-seek', time: -1 }).time).toBe(0);
    expect(snapSpeed(0.3)).toBe(0.25);
    expect(snapSpeed(3.5)).toBe(4);
    expect(snapSpeed(NaN)).toBe(1);
  });

  it('a new best of the same run keeps the replay time; another source starts at 0', () => {
    const s = { ...loaded(), time: 2 };
    const src = s.source!;
    expect(updateWatch(s, { type: 'watch-load', source: { ...src, fitness: 2 }, trace, error: null, fitnessText: '' }).time).toBe(2);
    expect(updateWatch(s, { type: 'watch-load', source: { ...src, origin: 'random-1' }, trace, error: null, fitnessText: '' }).time).toBe(
      0,
    );
    // Without a trace (an invalid genome the core refused) nothing plays.
    expect(updateWatch(s, { type: 'watch-load', source: src, trace: null, error: 'bad', fitnessText: '' }).playing).toBe(false);
  });
});

describe('compare state', () => {
  const form = { ...initialCompare.form, presets: ['SPHC-1', 'RGT'], runs: 2, budget: 10, seed0: 5 };

  it('plans preset × run jobs with seeds seed0 + r, preset-major', () => {
    const jobs = compareJobs(catalog, form);
    expect(jobs.map((j) => j.job.id)).toEqual(['SPHC-1#1', 'SPHC-1#2', 'RGT#1', 'RGT#2']);
    expect(jobs.map((j) => j.job.spec.seed)).toEqual([5, 6, 5, 6]);
    expect(jobs[2]!.job.spec.algorithm).toEqual({ preset: 'RGT' });
    expect(jobId('X', 0)).toBe('X#1');
    expect(() => compareJobs(catalog, { ...form, presets: ['NOPE'] })).toThrow(/unknown algorithm preset/);
  });

  it('follows per-job progress, takes results as they come and ends done or stopped', () => {
    const jobs = compareJobs(catalog, form).map((j) => j.info);
    let s = updateCompare({ ...initialCompare, form }, { type: 'compare-started', jobs, at: 0 });
    expect(s.status).toBe('running');
    expect(s.presets).toEqual(['SPHC-1', 'RGT']);
    s = updateCompare(s, {
      type: 'compare-progress',
      progress: { id: 'RGT#2', evaluations: 5, budget: 10, bestFitness: 0.4, invalid: 0, evalsPerSecond: 100 },
    });
    expect(compareTotals(s)).toMatchObject({ done: 5, total: 40, finished: 0, perSecond: 100 });
    const r = (id: string, f: number, stopped = false): JobResult =>
      result({ id, bestFitness: f, curve: new Float64Array(10).fill(f), evaluations: 10, stopped });
    s = updateCompare(s, { type: 'compare-result', result: r('SPHC-1#1', 0.9) });
    expect(s.status).toBe('running');
    expect(s.results['SPHC-1#1']?.seed).toBe(5);
    const done = updateCompare(s, { type: 'compare-results', results: jobs.map((j) => r(j.id, 0.5)), at: 9 });
    expect(done.status).toBe('done');
    expect(compareTotals(done).finished).toBe(4);
    const stopped = updateCompare(s, { type: 'compare-results', results: jobs.map((j, i) => r(j.id, 0.5, i === 3)), at: 9 });
    expect(stopped.status).toBe('stopped');
  });

  it('toggles presets, legend entries and the x scale', () => {
    let s = updateCompare(initialCompare, { type: 'compare-toggle-preset', preset: 'PGA', on: true });
    expect(s.form.presets).toContain('PGA');
    expect(initialCompare.form.presets).toHaveLength(20);
    expect(initialCompare.form.presets).not.toContain('PGA');
    s = updateCompare(s, { type: 'compare-legend', preset: 'RGT', visible: false });
    expect(s.hidden).toEqual(['RGT']);
    s = updateCompare(s, { type: 'compare-legend', preset: 'RGT', visible: true });
    expect(s.hidden).toEqual([]);
    expect(updateCompare(s, { type: 'compare-logx', logX: true }).logX).toBe(true);
  });
});

describe('app state composition', () => {
  it('routes view actions to their reducers and keeps notices bounded', () => {
    let s = update(initialState, { type: 'tab', tab: 'compare' });
    expect(s.tab).toBe('compare');
    s = update(s, { type: 'evolve-form', patch: { seed: 7 } });
    expect(s.evolve.form.seed).toBe(7);
    s = update(s, { type: 'watch-speed', speed: 4 });
    expect(s.watch.speed).toBe(4);
    for (let i = 0; i < 10; i++) s = update(s, { type: 'notice', level: 'info', text: `n${i}`, at: i });
    expect(s.notices).toHaveLength(6);
    expect(s.notices[5]!.text).toBe('n9');
    s = update(s, { type: 'worker-replaced', index: 1, message: 'crashed', at: 1 });
    expect(s.replacedWorkers).toBe(1);
    expect(s.notices.at(-1)!.text).toMatch(/Worker 2 stopped \(crashed\)\. It was replaced/);
    s = update(s, { type: 'dismiss-notice', id: s.notices.at(-1)!.id });
    expect(s.notices.some((n) => n.text.includes('Worker 2'))).toBe(false);
  });

  it('reads the page parameters', () => {
    expect(parsePageParams('?workers=3&debug=1&tab=watch')).toEqual({ workers: 3, debug: true, tab: 'watch' });
    expect(parsePageParams('?workers=99').workers).toBe(8);
    expect(parsePageParams('?workers=0&tab=nope')).toEqual({ workers: null, debug: false, tab: null });
    expect(parsePageParams('?workers=2x').workers).toBeNull();
  });
});
