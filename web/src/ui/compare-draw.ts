/**
 * What the Compare view draws, as plain data: no DOM, so every part is testable. Two
 * layers: the static one changes only with the results (or the lines shown, the x scale,
 * the targets): curves and axes, box plot, tables, legend; the interactive one with the
 * pointer: the chart's cursor read-out. {@link planCompareDraw} decides which parts a new
 * state redraws; ui/compare.ts puts them on the page.
 */
import type { Catalog } from '../app/catalog';
import { compareTotals, type CompareJob, type CompareState } from '../app/compare';
import * as fmt from '../app/format';
import type { AppState } from '../app/state';
import {
  defaultTargets,
  type FixedTargetView,
  fewRunsWarning,
  fixedTargetView,
  type MeanCurves,
  meanCurves,
  type PairTest,
  type PresetSummary,
  pairwiseTests,
  rankSummaries,
  runsByPreset,
  STATS,
  summarizePresets,
} from '../app/summary';
import { presetColor } from '../plot/colors';
import { MAX_BANDS } from '../plot/compare';
import type { ComparisonData } from '../report/comparison-svg';
import { effectMagnitude } from '../stats';
import { el, type VElement, type VNode } from './vnode';

/**
 * Evaluations per second one worker manages on the default 5 s motion (BENCHMARKS.md:
 * about 1,700–1,900 on this project's machine), for the time estimate before any
 * comparison has been measured.
 */
export const WORKER_RATE_GUESS = 1800;

/** The pool's rate: measured by the last comparison if there was one, else a guess per worker. */
export function estimatedRate(state: AppState): number {
  const c = state.compare;
  if (c.endedAt && c.endedAt > c.startedAt) {
    const done = Object.values(c.results).reduce((n, r) => n + r.evaluations, 0);
    if (done > 0) return done / ((c.endedAt - c.startedAt) / 1000);
  }
  return state.poolSize * WORKER_RATE_GUESS;
}

/** "Top N" in the legend. */
export const TOP = 5;

// ----- the draw decision -----

/** The parts of the view a new state redraws. */
export interface CompareDraw {
  /** The form's preset boxes, selects and fields (catalog or form changed). */
  form: boolean;
  /** The size and time estimate. */
  estimate: boolean;
  /** The form's messages. */
  errors: boolean;
  /** The progress card: its job grid built anew (a new comparison), or updated. */
  progress: 'build' | 'update' | null;
  /** Static layer: box plot, summary and significance tables (new results). */
  results: boolean;
  /** Static layer: the chart's curves and axes, legend and hint (results, lines shown, x scale). */
  chart: boolean;
  /** Static layer: the fixed-target table and ECDF (results or targets). */
  targets: boolean;
  /** The fixed-target hint (also when a typed list is refused). */
  targetsHint: boolean;
  /** Interactive layer: the cursor read-out (the pointer moved, or the chart under it changed). */
  readout: boolean;
}

/**
 * Which parts to redraw going from `prev` (null: nothing drawn yet) to `next`, the results
 * on show being `shown` (by default `prev`'s). A mere pointer move redraws only the read-out.
 */
export function planCompareDraw(prev: AppState | null, next: AppState, shown = prev?.compare.results): CompareDraw {
  const s = next.compare;
  const p = prev?.compare;
  const results = s.results !== shown;
  const chart = results || s.hidden !== p?.hidden || s.logX !== p?.logX;
  const targets = results || s.targets !== p?.targets;
  const newGrid = !p || s.jobs.length !== p.jobs.length || s.jobs[0]?.id !== p.jobs[0]?.id || s.startedAt !== p.startedAt;
  return {
    form: !!next.catalog && (next.catalog !== prev?.catalog || s.form !== p?.form),
    estimate: s.form !== p?.form || next.phase !== prev?.phase,
    errors: s.formErrors !== p?.formErrors,
    progress: newGrid ? 'build' : results || s.jobs !== p?.jobs || s.status !== p?.status ? 'update' : null,
    results,
    chart,
    targets,
    targetsHint: targets || s.targetsRefused !== p?.targetsRefused,
    readout: chart || s.cursor !== p?.cursor,
  };
}

// ----- the form -----

/** Which controls are off: Start, Stop, and the form's fields while a comparison runs. */
export function controlsOff(state: AppState): { start: boolean; stop: boolean; fields: boolean } {
  const s = state.compare;
  const running = s.status === 'running' || s.status === 'stopping';
  const ready = state.phase === 'ready' && !!state.catalog;
  return {
    start: running || !ready || s.form.presets.length === 0 || Object.keys(s.formErrors).length > 0,
    stop: s.status !== 'running',
    fields: running,
  };
}

export function estimateText(state: AppState): string {
  const { presets, runs, budget } = state.compare.form;
  const total = presets.length * runs * budget;
  const rate = estimatedRate(state);
  return `${presets.length} presets × ${runs} runs = ${fmt.count(presets.length * runs)} runs, ${fmt.count(total)} evaluations${
    rate > 0 ? ` · about ${fmt.duration(total / rate)} here` : ''
  }.`;
}

export const formMessage = (s: CompareState): string => Object.values(s.formErrors).join(' ');

// ----- progress -----

export interface ProgressView {
  finished: number;
  /** Fraction of all evaluations done, in [0, 1]. */
  fraction: number;
  pill: string;
  count: string;
  eta: string;
}

export function progressView(s: CompareState): ProgressView {
  const t = compareTotals(s);
  return {
    finished: t.finished,
    fraction: fmt.fraction(t.done, t.total),
    pill: s.status === 'idle' ? 'not started' : s.status === 'stopping' ? 'stopping…' : s.status,
    count: s.jobs.length
      ? `${t.finished} / ${s.jobs.length} runs finished · ${fmt.count(t.done)} / ${fmt.count(t.total)} evaluations`
      : 'No comparison yet.',
    eta:
      s.status === 'running' && t.perSecond > 0
        ? `${fmt.rate(t.perSecond)} · ${fmt.duration((t.total - t.done) / t.perSecond)} left`
        : s.status === 'failed'
          ? `failed: ${s.error ?? ''}`
          : s.endedAt
            ? `took ${fmt.duration((s.endedAt - s.startedAt) / 1000)}`
            : '',
  };
}

const swatch = (preset: string): VElement => el('i', { class: 'sw', style: `background: ${presetColor(preset)}` });

/** The job grid: a row per preset with a cell per run (filled in by {@link jobCell}). */
export function jobRows(jobs: readonly CompareJob[]): VNode[] {
  const byPreset = new Map<string, VNode[]>();
  for (const j of jobs) {
    const list = byPreset.get(j.preset) ?? [];
    list.push(el('span', { class: 'job', 'data-job': j.id }, el('i', { class: 'fill' })));
    byPreset.set(j.preset, list);
  }
  return [...byPreset].map(([preset, cells]) =>
    el(
      'div',
      { class: 'job-row', 'data-preset': preset },
      el('span', { class: 'job-name' }, swatch(preset), preset),
      el('span', { class: 'job-cells' }, ...cells),
    ),
  );
}

export function jobCell(s: CompareState, j: CompareJob): { state: string; width: string; title: string } {
  const state = s.results[j.id] ? (j.evaluations >= j.budget ? 'done' : 'stopped') : j.evaluations > 0 ? 'running' : 'queued';
  return {
    state,
    width: `${(fmt.fraction(j.evaluations, j.budget) * 100).toFixed(1)}%`,
    title: `${j.preset}, run ${j.run + 1} (seed ${j.seed}): ${fmt.count(j.evaluations)} / ${fmt.count(j.budget)} evaluations${
      j.evaluations > 0 ? `, best ${fmt.fitness(j.bestFitness)}` : ''
    }`,
  };
}

// ----- static layer -----

/** The numbers of a set of results, derived once (the charts, tables and exports share them). */
export interface CompareResults {
  results: CompareState['results'];
  groups: ReturnType<typeof runsByPreset>;
  curves: MeanCurves;
  summaries: PresetSummary[];
  /** The summaries best first. */
  ranked: PresetSummary[];
}

/** The numbers of the state's results, or null before any run finished. */
export function compareResults(s: CompareState): CompareResults | null {
  if (Object.keys(s.results).length === 0) return null;
  const groups = runsByPreset(s);
  const summaries = summarizePresets(groups, STATS);
  return { results: s.results, groups, curves: meanCurves(groups, s.budget, STATS), summaries, ranked: rankSummaries(summaries) };
}

/** The presets "Top N" hides: all but the N best. */
export const hiddenByTop = (r: CompareResults): string[] => r.ranked.slice(TOP).map((x) => x.preset);

export function chartHint(r: CompareResults, hidden: readonly string[]): string {
  const visible = r.ranked.filter((x) => !hidden.includes(x.preset)).length;
  return visible > MAX_BANDS
    ? `Click a name to hide or show its line. The 95% bands appear when ${MAX_BANDS} or fewer lines are shown. Drag across the chart to zoom; double-click to reset.`
    : 'Click a name to hide or show its line. Drag across the chart to zoom; double-click to reset.';
}

/** Legend toggles, best first, after "Top N" and "All" when there are more than N. */
export function legendItems(r: CompareResults, hidden: readonly string[]): VNode[] {
  const quick =
    r.ranked.length > TOP
      ? [
          el('button', { type: 'button', class: 'chip', 'data-show': 'top', title: `Show only the ${TOP} best presets` }, `Top ${TOP}`),
          el('button', { type: 'button', class: 'chip', 'data-show': 'all' }, 'All'),
        ]
      : [];
  return [
    ...quick,
    ...r.ranked.map((x) => {
      const on = !hidden.includes(x.preset);
      return el(
        'button',
        {
          type: 'button',
          class: `legend-item${on ? '' : ' off'}`,
          'data-preset': x.preset,
          'aria-pressed': String(on),
          title: on ? 'Hide' : 'Show',
        },
        swatch(x.preset),
        x.preset,
      );
    }),
  ];
}

/** The summary table (thead, tbody), best first. */
export function summaryTable(r: CompareResults): VNode[] {
  const head = ['#', 'Preset', 'runs', 'mean', '± 95% CI', 'sd', 'median', 'invalid'];
  return [
    el('thead', {}, el('tr', {}, ...head.map((t) => el('th', { scope: 'col' }, t)))),
    el(
      'tbody',
      {},
      ...r.ranked.map((x, i) => {
        const ci = Number.isFinite(x.ci[0]);
        return el(
          'tr',
          { 'data-preset': x.preset, 'data-mean': String(x.mean) },
          el('td', { class: 'mono muted' }, String(i + 1)),
          el('th', { scope: 'row' }, swatch(x.preset), x.preset),
          el('td', { class: 'mono' }, String(x.runs)),
          el('td', { class: 'mono' }, fmt.fitness(x.mean)),
          el(
            'td',
            { class: 'mono muted', title: ci ? `95% CI of the mean: ${x.ci[0]} – ${x.ci[1]}` : 'needs two valid runs' },
            ci ? `± ${fmt.fitness((x.ci[1] - x.ci[0]) / 2)}` : '—',
          ),
          el('td', { class: 'mono' }, fmt.fitness(x.sd)),
          el('td', { class: 'mono' }, fmt.fitness(x.median)),
          el('td', { class: 'mono' }, fmt.count(x.invalidEvaluations)),
        );
      }),
    ),
  ];
}

/** The pairwise tests, row against column, best first (thead, tbody, caption). */
export function significanceTable(r: CompareResults, tests: readonly PairTest[] = pairwiseTests(r.ranked, STATS)): VNode[] {
  const { ranked } = r;
  const pOf = new Map(tests.map((t) => [`${t.a}|${t.b}`, t]));
  const num = (v: number): string => (Number.isFinite(v) ? v.toPrecision(3) : '—');
  const cell = (a: PresetSummary, b: PresetSummary): VNode => {
    if (a === b) return el('td', { class: 'self' }, '');
    const t = pOf.get(`${a.preset}|${b.preset}`)!;
    const significant = t.holm < 0.05;
    const cls = significant ? (t.direction > 0 ? 'better' : t.direction < 0 ? 'worse' : '') : 'ns';
    const verdict = significant
      ? t.direction > 0
        ? ` — ${a.preset} is better`
        : ` — ${b.preset} is better`
      : ' — no significant difference';
    return el(
      'td',
      {
        class: `mono ${cls}`,
        title: `${a.preset} vs ${b.preset}: Holm-adjusted p = ${num(t.holm)} (raw p = ${num(t.p)}), A12 = ${num(t.a12)} (${effectMagnitude(t.a12)} effect)${verdict}`,
      },
      fmt.pValue(t.holm),
      el('small', { class: 'raw-p' }, fmt.pValue(t.p)),
    );
  };
  return [
    el(
      'thead',
      {},
      el(
        'tr',
        {},
        el('th', { scope: 'col' }, el('span', { class: 'sr-only' }, 'Preset against')),
        ...ranked.map((x) => el('th', { scope: 'col', class: 'vert' }, el('span', {}, x.preset))),
      ),
    ),
    el('tbody', {}, ...ranked.map((a) => el('tr', {}, el('th', { scope: 'row' }, a.preset), ...ranked.map((b) => cell(a, b))))),
    el(
      'caption',
      { class: 'muted small' },
      `Each cell: the Holm-adjusted p (corrected for all ${(ranked.length * (ranked.length - 1)) / 2} pairs) over the raw p; hover for the A12 effect size. Green: the row’s preset is significantly better (adjusted p < 0.05) · red: significantly worse · grey: no significant difference.${fewRunsWarning(ranked)}`,
    ),
  ];
}

/** Title and subtitle of the exported figures. */
export function comparisonTitle(catalog: Catalog | null, s: CompareState, r: CompareResults): { title: string; subtitle: string } {
  const fig = catalog?.figures.find((f) => f.id === s.form.figure)?.name ?? s.form.figure;
  const prob = catalog?.problems.find((p) => p.id === s.form.problem)?.name ?? s.form.problem;
  const runsEach = Math.max(...r.summaries.map((x) => x.runs), 0);
  return {
    title: `${fig} — ${prob}: best-so-far fitness, mean of ${runsEach} runs`,
    subtitle: `${r.summaries.length} presets · budget ${fmt.count(s.budget)} evaluations · seeds ${s.form.seed0}–${s.form.seed0 + runsEach - 1} · EvoMotion`,
  };
}

/** The CLI's report figure (web/src/report/comparison-svg.ts) of these results: chart, final-fitness table, p-values. */
export function reportFigure(r: CompareResults, title: { title: string; subtitle: string }): ComparisonData {
  const tests = pairwiseTests(r.ranked, STATS);
  const matrix = (key: 'p' | 'holm'): number[][] =>
    r.ranked.map((a) => r.ranked.map((b) => (a === b ? NaN : (tests.find((t) => t.a === a.preset && t.b === b.preset)?.[key] ?? NaN))));
  return {
    ...title,
    series: r.ranked.map((sum) => {
      const c = r.curves.curves.find((x) => x.preset === sum.preset)!;
      const keep = c.mean.map((v, i) => (v === null || c.lo[i] === null || c.hi[i] === null ? -1 : i)).filter((i) => i >= 0);
      return {
        preset: sum.preset,
        evaluations: keep.map((i) => r.curves.x[i]!),
        mean: keep.map((i) => c.mean[i]!),
        lo: keep.map((i) => c.lo[i]!),
        hi: keep.map((i) => c.hi[i]!),
        final: { n: sum.finals.length, mean: sum.mean, sd: sum.sd, median: sum.median, min: sum.min, max: sum.max },
        invalid: sum.invalidEvaluations,
      };
    }),
    pValues: matrix('p'),
    adjustedP: matrix('holm'),
  };
}

/** The fixed-target statistics at the typed targets, or at the default percentiles. */
export function fixedTargets(r: CompareResults, s: CompareState): FixedTargetView {
  return fixedTargetView(r.groups, s.budget, s.targets ?? defaultTargets(r.groups, STATS));
}

/** The line under the targets field: which targets are used, or why the typed ones are not. */
export function targetsHint(s: CompareState, view: FixedTargetView | null): { text: string; error: boolean } {
  if (!view) return { text: '', error: false };
  if (s.targetsRefused !== null)
    return { text: `“${s.targetsRefused}” is not a list of numbers; the targets stay as they were.`, error: true };
  const list = view.targets.join(', ');
  return {
    text:
      s.targets === null
        ? `Targets: the 25th, 50th, 75th and 90th percentiles of the final fitness (${list}). Type your own, e.g. 0.7, 1.5, 1.7.`
        : `Targets: ${list}.`,
    error: false,
  };
}

/** Per preset (best first) and target: runs that reach it, their median evaluations, the ERT. */
export function targetsTable(view: FixedTargetView, r: CompareResults): VNode[] {
  const byPreset = new Map(view.rows.map((x) => [x.preset, x.results]));
  const evals = (v: number | null): string => (v === null ? '—' : fmt.count(v));
  return [
    el(
      'thead',
      {},
      el('tr', {}, el('th', { scope: 'col' }, 'Preset'), ...view.targets.map((t) => el('th', { scope: 'col', colspan: '3' }, `≥ ${t}`))),
      el(
        'tr',
        {},
        el('th', { scope: 'col' }, el('span', { class: 'sr-only' }, 'Per target')),
        ...view.targets.flatMap(() => ['runs', 'median evals', 'ERT'].map((t) => el('th', { scope: 'col', class: 'muted small' }, t))),
      ),
    ),
    el(
      'tbody',
      {},
      ...r.ranked
        .filter((x) => byPreset.has(x.preset))
        .map((x) =>
          el(
            'tr',
            { 'data-preset': x.preset },
            el('th', { scope: 'row' }, x.preset),
            ...byPreset
              .get(x.preset)!
              .flatMap((t) => [
                el('td', { class: 'mono' }, `${t.hits}/${t.runs}`),
                el('td', { class: 'mono' }, evals(t.medianHit)),
                el('td', { class: 'mono' }, Number.isFinite(t.ert) ? evals(t.ert) : '∞'),
              ]),
          ),
        ),
    ),
  ];
}

// ----- interactive layer -----

/** Rows the read-out lists at most. */
const READOUT_ROWS = 8;

/** The cursor read-out: evaluations there, then the shown presets' means, best first; null when there is none. */
export function cursorReadout(curves: MeanCurves, hidden: readonly string[], cursor: CompareState['cursor']): VNode[] | null {
  if (!cursor) return null;
  const i = cursor.index;
  const rows = curves.curves
    .filter((c) => !hidden.includes(c.preset) && c.mean[i] !== null && c.mean[i] !== undefined)
    .map((c) => ({ preset: c.preset, v: c.mean[i]! }))
    .sort((a, b) => b.v - a.v);
  if (rows.length === 0) return null;
  const shown = rows.slice(0, READOUT_ROWS);
  return [
    el('div', { class: 'tip-head' }, `${(curves.x[i] ?? 0).toLocaleString('en-US')} evaluations`),
    ...shown.map((x) => el('div', {}, swatch(x.preset), `${x.preset} `, el('b', {}, x.v.toFixed(4)))),
    rows.length > shown.length && el('div', { class: 'tip-more' }, `+ ${rows.length - shown.length} more`),
  ].filter((n): n is VElement => n !== false);
}
