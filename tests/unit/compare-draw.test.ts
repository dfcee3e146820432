/** What the Compare view draws, and which parts a state change redraws (static layer vs the cursor read-out). */
import { describe, expect, it } from 'vitest';
import type { CompareJob } from '../../web/src/app/compare';
import type { JobResult } from '../../web/src/app/jobs';
import { type Action, type AppState, initialState, update } from '../../web/src/app/state';
import type { MeanCurves } from '../../web/src/app/summary';
import { chartChange, tipPlacement } from '../../web/src/plot/compare';
import {
  chartHint,
  compareResults,
  controlsOff,
  cursorReadout,
  estimateText,
  fixedTargets,
  hiddenByTop,
  jobCell,
  jobRows,
  legendItems,
  planCompareDraw,
  progressView,
  reportFigure,
  significanceTable,
  summaryTable,
  targetsHint,
  targetsTable,
} from '../../web/src/ui/compare-draw';
import { textOf, type VElement, type VNode } from '../../web/src/ui/vnode';

const job = (preset: string, run: number): CompareJob => ({
  id: `${preset}#${run + 1}`,
  preset,
  run,
  seed: run,
  budget: 4,
  evaluations: 0,
  bestFitness: -Infinity,
  invalid: 0,
  evalsPerSecond: 0,
});
const jobs = ['A', 'B'].flatMap((p) => [0, 1, 2].map((r) => job(p, r)));
const curves: Record<string, number[]> = {
  'A#1': [-Infinity, 1, 2, 3],
  'A#2': [1, 1, 3, 5],
  'A#3': [2, 2, 2, 4],
  'B#1': [0, 0, 1, 1],
  'B#2': [0, 1, 1, 1],
  'B#3': [0, 0, 0, 2],
};
const result = (id: string): JobResult => {
  const c = curves[id]!;
  return {
    id,
    curve: Float64Array.from(c),
    bestFitness: c.at(-1)!,
    bestGenome: new Float64Array(1),
    invalid: 0,
    evaluations: 4,
    stopped: false,
    elapsedMs: 1,
  };
};

const apply = (s: AppState, ...actions: Action[]): AppState => actions.reduce(update, s);
const ready = apply(initialState, { type: 'ready' });
const started = apply(ready, { type: 'compare-started', jobs, at: 0 });
const finished = apply(started, { type: 'compare-results', results: jobs.map((j) => result(j.id)), at: 2000 });
const numbers = compareResults(finished.compare)!;

const nothing = {
  form: false,
  estimate: false,
  errors: false,
  progress: null,
  results: false,
  chart: false,
  targets: false,
  targetsHint: false,
  readout: false,
};

const elements = (n: VNode): VElement[] => (typeof n === 'string' ? [] : [n, ...n.children.flatMap(elements)]);
const find = (nodes: VNode[], tag: string): VElement[] => nodes.flatMap(elements).filter((e) => e.tag === tag);

describe('the draw decision', () => {
  it('a pointer move over the chart redraws the read-out only, never the static layer', () => {
    const hover = apply(finished, { type: 'compare-cursor', cursor: { index: 2, left: 80 } });
    expect(planCompareDraw(finished, hover)).toEqual({ ...nothing, readout: true });
    const moved = apply(hover, { type: 'compare-cursor', cursor: { index: 3, left: 90 } });
    expect(planCompareDraw(hover, moved)).toEqual({ ...nothing, readout: true });
    // The pointer standing still changes nothing.
    expect(planCompareDraw(moved, apply(moved, { type: 'compare-cursor', cursor: { index: 3, left: 90 } }))).toEqual(nothing);
  });

  it('draws everything the first time and builds the job grid', () => {
    expect(planCompareDraw(null, ready)).toEqual({
      form: false, // no catalog yet
      estimate: true,
      errors: true,
      progress: 'build',
      results: true,
      chart: true,
      targets: true,
      targetsHint: true,
      readout: true,
    });
  });

  it('new results redraw the static layer and update the grid; a new comparison builds it', () => {
    const one = apply(started, { type: 'compare-result', result: result('A#1') });
    expect(planCompareDraw(started, one)).toEqual({
      ...nothing,
      progress: 'update',
      results: true,
      chart: true,
      targets: true,
      targetsHint: true,
      readout: true,
    });
    const progress = apply(started, {
      type: 'compare-progress',
      progress: { id: 'B#2', evaluations: 2, budget: 4, bestFitness: 1, invalid: 0, evalsPerSecond: 9 },
    });
    expect(planCompareDraw(started, progress)).toEqual({ ...nothing, progress: 'update' });
    expect(planCompareDraw(finished, apply(finished, { type: 'compare-started', jobs: jobs.slice(0, 2), at: 5 })).progress).toBe('build');
  });

  it('results that wait are drawn against the results on show, not the last state', () => {
    const one = apply(started, { type: 'compare-result', result: result('A#1') });
    const two = apply(one, { type: 'compare-result', result: result('B#2') });
    // Told that the new results are on show (they wait), only the grid updates ...
    expect(planCompareDraw(one, two, two.compare.results)).toEqual({ ...nothing, progress: 'update' });
    // ... and a later redraw from the same state, with the first results on show, draws them.
    expect(planCompareDraw(two, two, one.compare.results)).toMatchObject({ results: true, chart: true, targets: true });
    expect(planCompareDraw(two, two, two.compare.results)).toEqual(nothing);
  });

  it('lines shown and the x scale redraw the chart, not the tables; targets redraw their card', () => {
    const legend = apply(finished, { type: 'compare-legend', preset: 'A', visible: false });
    expect(planCompareDraw(finished, legend)).toEqual({ ...nothing, chart: true, readout: true });
    expect(planCompareDraw(finished, apply(finished, { type: 'compare-logx', logX: true }))).toEqual({
      ...nothing,
      chart: true,
      readout: true,
    });
    const typed = apply(finished, { type: 'compare-targets', text: '2' });
    expect(planCompareDraw(finished, typed)).toEqual({ ...nothing, targets: true, targetsHint: true });
    expect(planCompareDraw(typed, apply(typed, { type: 'compare-targets', text: 'x' }))).toEqual({ ...nothing, targetsHint: true });
  });

  it('the form: a refused field redraws the messages; a changed value the form and the estimate', () => {
    expect(planCompareDraw(ready, apply(ready, { type: 'compare-field', field: 'runs', text: 'ten' }))).toEqual({
      ...nothing,
      errors: true,
    });
    const runs = apply(ready, { type: 'compare-field', field: 'runs', text: '3' });
    expect(planCompareDraw(ready, runs)).toEqual({ ...nothing, estimate: true });
    const withCatalog = { ...runs, catalog: {} as AppState['catalog'] };
    expect(planCompareDraw(withCatalog, apply(withCatalog, { type: 'compare-form', patch: { figure: 'x' } }))).toMatchObject({
      form: true,
      estimate: true,
    });
  });
});

describe('the chart layer', () => {
  const data = numbers.curves;
  it('builds a plot for new lines, a new hidden set or scale, and only sets data for new results', () => {
    const input = { data, logX: false, hidden: ['B'] };
    expect(chartChange(null, input)).toBe('build');
    expect(chartChange(input, { ...input, hidden: ['B'] })).toBe('none');
    const again: MeanCurves = {
      x: [...data.x],
      curves: data.curves.map((c) => ({ ...c, mean: c.mean.map((v) => (v === null ? v : v + 1)) })),
    };
    expect(chartChange(input, { ...input, data: again })).toBe('data');
    expect(chartChange(input, { ...input, hidden: [] })).toBe('build');
    expect(chartChange(input, { ...input, logX: true })).toBe('build');
    expect(chartChange(input, { ...input, data: { ...data, curves: data.curves.slice(0, 1) } })).toBe('build');
  });

  it('reads out the shown means at the cursor, best first', () => {
    const at = (hidden: string[], index: number) => cursorReadout(data, hidden, { index, left: 10 });
    expect(at([], 3)!.map(textOf)).toEqual(['4 evaluations', 'A 4.0000', 'B 1.3333']);
    expect(at(['A'], 0)!.map(textOf)).toEqual(['1 evaluations', 'B 0.0000']);
    expect(cursorReadout(data, [], null)).toBeNull();
    expect(at(['A', 'B'], 3)).toBeNull();
    const many: MeanCurves = { x: [5], curves: Array.from({ length: 10 }, (_, i) => ({ preset: `P${i}`, mean: [i], lo: [i], hi: [i] })) };
    const rows = cursorReadout(many, [], { index: 0, left: 0 })!.map(textOf);
    expect(rows).toHaveLength(10);
    expect(rows[1]).toBe('P9 9.0000');
    expect(rows.at(-1)).toBe('+ 2 more');
  });

  it('puts the tip right of the cursor in the left half, left of it in the right half', () => {
    expect(tipPlacement(100, 600)).toEqual({ left: '114px', right: '' });
    expect(tipPlacement(500, 600)).toEqual({ left: '', right: '114px' });
  });

  it('hint, legend and "Top N"', () => {
    expect(chartHint(numbers, [])).not.toContain('bands appear');
    const legend = legendItems(numbers, ['B']) as VElement[];
    expect(legend.map((b) => [b.attrs['data-preset'], b.attrs['aria-pressed'], b.attrs.class])).toEqual([
      ['A', 'true', 'legend-item'],
      ['B', 'false', 'legend-item off'],
    ]);
    const seven = { ...numbers, ranked: Array.from({ length: 7 }, (_, i) => ({ ...numbers.ranked[0]!, preset: `P${i}` })) };
    expect(chartHint(seven, [])).toContain('The 95% bands appear when 6 or fewer lines are shown.');
    expect(chartHint(seven, ['P0'])).not.toContain('bands appear');
    expect(legendItems(seven, []).slice(0, 2).map(textOf)).toEqual(['Top 5', 'All']);
    expect(hiddenByTop(seven)).toEqual(['P5', 'P6']);
  });
});

describe('the static layer', () => {
  it('derives the numbers once per set of results, nothing before any', () => {
    expect(compareResults(started.compare)).toBeNull();
    expect(numbers.ranked.map((r) => r.preset)).toEqual(['A', 'B']);
    expect(numbers.curves.x).toEqual([1, 2, 3, 4]);
  });

  it('summary: a row per preset, best first, with its numbers', () => {
    const rows = find(summaryTable(numbers), 'tr').slice(1);
    expect(rows.map((r) => r.attrs['data-preset'])).toEqual(['A', 'B']);
    expect(rows[0]!.children.map(textOf)).toEqual(['1', 'A', '3', '4.0000', expect.stringMatching(/^± 2\.48/), '1.0000', '4.0000', '0']);
    expect(rows[0]!.attrs['data-mean']).toBe('4');
  });

  it('significance: row against column, the diagonal empty, Holm p over the raw p', () => {
    const nodes = significanceTable(numbers);
    const cells = find(nodes, 'td');
    expect(cells.map((c) => c.attrs.class)).toEqual(['self', 'mono ns', 'mono ns', 'self']);
    expect(cells[1]!.attrs.title).toMatch(
      /^A vs B: Holm-adjusted p = 0\.\d+ \(raw p = 0\.\d+\), A12 = 1\.00 \(large effect\) — no significant difference$/,
    );
    expect(find(nodes, 'small').length).toBe(2);
    expect(textOf(find(nodes, 'caption')[0]!)).toContain('corrected for all 1 pairs');
    const sure = significanceTable(numbers, [
      { a: 'A', b: 'B', p: 0.01, holm: 0.01, a12: 1, direction: 1 },
      { a: 'B', b: 'A', p: 0.01, holm: 0.01, a12: 0, direction: -1 },
    ]);
    expect(find(sure, 'td').map((c) => c.attrs.class)).toEqual(['self', 'mono better', 'mono worse', 'self']);
  });

  it('the report figure leaves out points without a band', () => {
    const fig = reportFigure(numbers, { title: 'T', subtitle: 'S' });
    expect(fig.series.map((s) => s.preset)).toEqual(['A', 'B']);
    expect(fig.series[0]!.evaluations).toEqual([1, 2, 3, 4]);
    expect(fig.pValues[0]![0]).toBeNaN();
    expect(fig.adjustedP[0]![1]).toBe(fig.adjustedP[1]![0]);
  });

  it('fixed targets: the defaults or the typed ones, and the hint says which, or why not', () => {
    const typed = apply(finished, { type: 'compare-targets', text: '2, 5' }).compare;
    const view = fixedTargets(numbers, typed);
    expect(view.targets).toEqual([2, 5]);
    const rows = find(targetsTable(view, numbers), 'tr');
    expect(rows.slice(2).map((r) => r.children.map(textOf))).toEqual([
      ['A', '3/3', '3', '2', '1/3', '4', '12'],
      ['B', '1/3', '4', '12', '0/3', '—', '∞'],
    ]);
    expect(targetsHint(typed, view)).toEqual({ text: 'Targets: 2, 5.', error: false });
    const refused = apply(finished, { type: 'compare-targets', text: '2, 5' }, { type: 'compare-targets', text: 'two' }).compare;
    expect(fixedTargets(numbers, refused).targets).toEqual([2, 5]);
    expect(targetsHint(refused, view)).toEqual({ text: '“two” is not a list of numbers; the targets stay as they were.', error: true });
    const defaults = fixedTargets(numbers, finished.compare);
    expect(defaults.targets).toEqual([1.25, 2.5, 3.75, 4.5]);
    expect(targetsHint(finished.compare, defaults).text).toContain('percentiles of the final fitness (1.25, 2.5, 3.75, 4.5)');
    expect(targetsHint(finished.compare, null)).toEqual({ text: '', error: false });
  });
});

describe('form and progress', () => {
  it('Start is off while running, before the engine is ready, without presets or with a refused field', () => {
    expect(controlsOff(ready)).toEqual({ start: true, stop: true, fields: false }); // no catalog
    const withCatalog = { ...ready, catalog: {} as AppState['catalog'] };
    expect(controlsOff(withCatalog).start).toBe(false);
    expect(controlsOff(apply(withCatalog, { type: 'compare-field', field: 'budget', text: '1' })).start).toBe(true);
    expect(controlsOff(apply(withCatalog, { type: 'compare-select', selection: 'none', algorithms: [] })).start).toBe(true);
    expect(controlsOff({ ...started, catalog: withCatalog.catalog })).toEqual({ start: true, stop: false, fields: true });
  });

  it('estimates the size and, from the pool or the last comparison, the time', () => {
    const s = apply({ ...ready, poolSize: 2 }, { type: 'compare-field', field: 'runs', text: '3' });
    expect(estimateText(s)).toBe('20 presets × 3 runs = 60 runs, 2,400,000 evaluations · about 11 min 07 s here.');
    expect(estimateText({ ...s, poolSize: 0 })).toBe('20 presets × 3 runs = 60 runs, 2,400,000 evaluations.');
    // The finished comparison measured 24 evaluations in 2 s, whatever the pool.
    expect(estimateText({ ...finished, poolSize: 2 })).toBe(
      '20 presets × 10 runs = 200 runs, 8,000,000 evaluations · about 185 h 11 min here.',
    );
  });

  it('the job grid and its progress', () => {
    const rows = jobRows(jobs) as VElement[];
    expect(rows.map((r) => [r.attrs['data-preset'], find([r], 'span').filter((c) => c.attrs.class === 'job').length])).toEqual([
      ['A', 3],
      ['B', 3],
    ]);
    const s = apply(started, {
      type: 'compare-progress',
      progress: { id: 'A#2', evaluations: 1, budget: 4, bestFitness: 0.5, invalid: 0, evalsPerSecond: 10 },
    }).compare;
    expect(jobCell(s, s.jobs[1]!)).toEqual({
      state: 'running',
      width: '25.0%',
      title: 'A, run 2 (seed 1): 1 / 4 evaluations, best 0.5000',
    });
    expect(jobCell(s, s.jobs[0]!).state).toBe('queued');
    expect(jobCell(finished.compare, finished.compare.jobs[0]!).state).toBe('done');
    expect(progressView(s)).toEqual({
      finished: 0,
      fraction: 1 / 24,
      pill: 'running',
      count: '0 / 6 runs finished · 1 / 24 evaluations',
      eta: '10.0/s · 2.3 s left',
    });
    expect(progressView(finished.compare)).toMatchObject({ finished: 6, fraction: 1, pill: 'done', eta: 'took 2.0 s' });
    expect(progressView(initialState.compare)).toMatchObject({ pill: 'not started', count: 'No comparison yet.', eta: '' });
  });
});
