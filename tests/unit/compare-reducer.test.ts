/** The Compare view's reducer, one action at a time. */
import { describe, expect, it } from 'vitest';
import { DEFAULT_COMPARE_PRESETS } from '../../web/src/app/catalog';
import { type CompareJob, type CompareState, initialCompare, MAX_COMPARE_EVALUATIONS, updateCompare } from '../../web/src/app/compare';
import type { JobResult } from '../../web/src/app/jobs';
import { initialState, update } from '../../web/src/app/state';

const job = (preset: string, run: number, budget = 10): CompareJob => ({
  id: `${preset}#${run + 1}`,
  preset,
  run,
  seed: 100 + run,
  budget,
  evaluations: 0,
  bestFitness: -Infinity,
  invalid: 0,
  evalsPerSecond: 0,
});
const jobs = [job('A', 0), job('A', 1), job('B', 0), job('B', 1)];
const result = (id: string, bestFitness: number, over: Partial<JobResult> = {}): JobResult => ({
  id,
  curve: new Float64Array(10).fill(bestFitness),
  bestFitness,
  bestGenome: new Float64Array([1]),
  invalid: 1,
  evaluations: 10,
  stopped: false,
  elapsedMs: 5,
  ...over,
});
const running = (): CompareState => updateCompare(initialCompare, { type: 'compare-started', jobs, at: 1000 });
const hovered = (s: CompareState): CompareState => updateCompare(s, { type: 'compare-cursor', cursor: { index: 3, left: 120 } });

describe('compare reducer', () => {
  it('compare-form merges the patch and checks the total against the limit', () => {
    const s = updateCompare(initialCompare, { type: 'compare-form', patch: { figure: 'cube', runs: 3 } });
    expect(s.form).toEqual({ ...initialCompare.form, figure: 'cube', runs: 3 });
    expect(s.formErrors).toEqual({});
    // 20 presets × 100 runs × 40,000 = 80,000,000 evaluations.
    const big = updateCompare(s, { type: 'compare-form', patch: { runs: 100 } });
    expect(20 * 100 * 40_000).toBeGreaterThan(MAX_COMPARE_EVALUATIONS);
    expect(big.formErrors).toEqual({ total: 'That is 80,000,000 evaluations; at most 50,000,000 at once.' });
    expect(updateCompare(big, { type: 'compare-form', patch: { runs: 10 } }).formErrors).toEqual({});
  });

  it('compare-field takes a whole number in range, or keeps the value and says why', () => {
    let s = updateCompare(initialCompare, { type: 'compare-field', field: 'budget', text: ' 12_000 ' });
    expect(s.form.budget).toBe(12_000);
    s = updateCompare(s, { type: 'compare-field', field: 'budget', text: '12abc' });
    expect(s.form.budget).toBe(12_000);
    s = updateCompare(s, { type: 'compare-field', field: 'runs', text: '1000' });
    expect(s.form.runs).toBe(10);
    // In the order the problems arose.
    expect(Object.values(s.formErrors)).toEqual([
      'The budget must be a whole number from 10 to 1,000,000.',
      'Runs must be a whole number from 1 to 100.',
    ]);
    s = updateCompare(s, { type: 'compare-field', field: 'budget', text: '500' });
    expect(s.form.budget).toBe(500);
    expect(Object.keys(s.formErrors)).toEqual(['runs']);
    // A valid field can make the total too large.
    s = updateCompare(s, { type: 'compare-field', field: 'budget', text: '1000000' });
    expect(Object.keys(s.formErrors)).toEqual(['runs', 'total']);
  });

  it('compare-toggle-preset adds and removes one preset, once', () => {
    let s = updateCompare(initialCompare, { type: 'compare-toggle-preset', preset: 'PGA', on: true });
    s = updateCompare(s, { type: 'compare-toggle-preset', preset: 'PGA', on: true });
    expect(s.form.presets.filter((p) => p === 'PGA')).toHaveLength(1);
    expect(s.form.presets).toHaveLength(initialCompare.form.presets.length + 1);
    s = updateCompare(s, { type: 'compare-toggle-preset', preset: 'RGT', on: false });
    expect(s.form.presets).not.toContain('RGT');
    expect(initialCompare.form.presets).toContain('RGT');
  });

  it('compare-select picks every preset, none, or the study’s, in the catalog’s order', () => {
    const algorithms = ['PGA', 'SHC', 'RGT', 'CMA-ES'];
    const select = (selection: 'all' | 'none' | 'study'): string[] =>
      updateCompare(initialCompare, { type: 'compare-select', selection, algorithms }).form.presets;
    expect(select('all')).toEqual(algorithms);
    expect(select('none')).toEqual([]);
    expect(select('study')).toEqual(['SHC', 'RGT', 'CMA-ES']);
    expect(DEFAULT_COMPARE_PRESETS).not.toContain('PGA');
  });

  it('compare-started plans the jobs and forgets the last comparison', () => {
    const before = hovered({ ...updateCompare(running(), { type: 'compare-results', results: [result('A#1', 1)], at: 2000 }), error: 'x' });
    const s = updateCompare(before, { type: 'compare-started', jobs: [job('C', 0, 50)], at: 3000 });
    expect(s).toMatchObject({
      status: 'running',
      presets: ['C'],
      budget: 50,
      results: {},
      error: null,
      startedAt: 3000,
      endedAt: null,
      cursor: null,
    });
    expect(running().presets).toEqual(['A', 'B']);
  });

  it('compare-progress follows a job, never backwards, and ignores finished or unknown jobs', () => {
    const progress = (id: string, evaluations: number, bestFitness: number) =>
      ({ type: 'compare-progress', progress: { id, evaluations, budget: 10, bestFitness, invalid: 2, evalsPerSecond: 50 } }) as const;
    let s = updateCompare(running(), progress('B#1', 6, 0.5));
    s = updateCompare(s, progress('B#1', 4, 0.3));
    expect(s.jobs[2]).toMatchObject({ evaluations: 6, bestFitness: 0.5, invalid: 2, evalsPerSecond: 50 });
    expect(updateCompare(s, progress('Z#1', 5, 1))).toBe(s);
    const finished = updateCompare(s, { type: 'compare-result', result: result('B#1', 0.7) });
    expect(updateCompare(finished, progress('B#1', 8, 2))).toBe(finished);
  });

  it('compare-result keeps a finished run under its job while a comparison runs', () => {
    const s = updateCompare(hovered(running()), { type: 'compare-result', result: result('A#2', 0.8) });
    expect(s.results['A#2']).toMatchObject({ preset: 'A', seed: 101, bestFitness: 0.8, evaluations: 10, invalid: 1 });
    expect(s.jobs[1]).toMatchObject({ evaluations: 10, bestFitness: 0.8 });
    expect(s.cursor).toBeNull();
    expect(s.status).toBe('running');
    const idle = { ...running(), status: 'done' as const };
    expect(updateCompare(idle, { type: 'compare-result', result: result('A#2', 0.8) })).toBe(idle);
  });

  it('compare-results ends the comparison done, or stopped when a run was cut short', () => {
    const all = jobs.map((j) => result(j.id, 0.5));
    expect(updateCompare(running(), { type: 'compare-results', results: all, at: 9000 })).toMatchObject({ status: 'done', endedAt: 9000 });
    const cut = all.map((r, i) => (i === 1 ? { ...r, stopped: true, evaluations: 4 } : r));
    expect(updateCompare(running(), { type: 'compare-results', results: cut, at: 9000 }).status).toBe('stopped');
    expect(updateCompare(running(), { type: 'compare-results', results: all.slice(1), at: 9000 }).status).toBe('stopped');
    const stopping = updateCompare(running(), { type: 'compare-stopping' });
    expect(updateCompare(stopping, { type: 'compare-results', results: all, at: 9000 }).status).toBe('stopped');
  });

  it('compare-stopping marks a running comparison only', () => {
    expect(updateCompare(running(), { type: 'compare-stopping' }).status).toBe('stopping');
    expect(updateCompare(initialCompare, { type: 'compare-stopping' })).toBe(initialCompare);
  });

  it('compare-failed keeps the message and the time', () => {
    expect(updateCompare(running(), { type: 'compare-failed', message: 'worker lost', at: 4000 })).toMatchObject({
      status: 'failed',
      error: 'worker lost',
      endedAt: 4000,
    });
  });

  it('compare-legend hides and shows one line and forgets the cursor', () => {
    let s = updateCompare(hovered(initialCompare), { type: 'compare-legend', preset: 'A', visible: false });
    s = updateCompare(s, { type: 'compare-legend', preset: 'B', visible: false });
    expect(s.hidden).toEqual(['A', 'B']);
    expect(s.cursor).toBeNull();
    expect(updateCompare(s, { type: 'compare-legend', preset: 'A', visible: true }).hidden).toEqual(['B']);
  });

  it('compare-hidden sets the hidden lines at once, without repeats', () => {
    const s = updateCompare(hovered(initialCompare), { type: 'compare-hidden', hidden: ['C', 'D', 'C'] });
    expect(s.hidden).toEqual(['C', 'D']);
    expect(s.cursor).toBeNull();
    expect(updateCompare(s, { type: 'compare-hidden', hidden: [] }).hidden).toEqual([]);
  });

  it('compare-logx switches the x scale and forgets the cursor', () => {
    const s = updateCompare(hovered(initialCompare), { type: 'compare-logx', logX: true });
    expect(s.logX).toBe(true);
    expect(s.cursor).toBeNull();
    expect(updateCompare(s, { type: 'compare-logx', logX: false }).logX).toBe(false);
  });

  it('compare-targets takes a list of numbers, keeps the last good one when refused, and empty means the defaults', () => {
    let s = updateCompare(initialCompare, { type: 'compare-targets', text: '0.7, 0.5 0.5' });
    expect(s.targets).toEqual([0.5, 0.7]);
    s = updateCompare(s, { type: 'compare-targets', text: ' 0.6, lots ' });
    expect(s.targets).toEqual([0.5, 0.7]);
    expect(s.targetsRefused).toBe('0.6, lots');
    s = updateCompare(s, { type: 'compare-targets', text: '1' });
    expect(s).toMatchObject({ targets: [1], targetsRefused: null });
    s = updateCompare(s, { type: 'compare-targets', text: '  ' });
    expect(s).toMatchObject({ targets: null, targetsRefused: null });
  });

  it('compare-cursor follows the pointer and keeps the state when it has not moved', () => {
    const s = hovered(initialCompare);
    expect(s.cursor).toEqual({ index: 3, left: 120 });
    expect(updateCompare(s, { type: 'compare-cursor', cursor: { index: 3, left: 120 } })).toBe(s);
    expect(updateCompare(s, { type: 'compare-cursor', cursor: { index: 3, left: 121 } }).cursor).toEqual({ index: 3, left: 121 });
    expect(updateCompare(s, { type: 'compare-cursor', cursor: null }).cursor).toBeNull();
    expect(updateCompare(initialCompare, { type: 'compare-cursor', cursor: null })).toBe(initialCompare);
  });

  it('the app routes every compare- action here', () => {
    const s = update(initialState, { type: 'compare-targets', text: '2, 1' });
    expect(s.compare.targets).toEqual([1, 2]);
    expect(update(s, { type: 'compare-cursor', cursor: { index: 1, left: 5 } }).compare.cursor).toEqual({ index: 1, left: 5 });
  });
});
