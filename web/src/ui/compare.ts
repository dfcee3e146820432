/**
 * The Compare view (the study's Figure 10): choose presets, runs and budget; the jobs
 * spread over the workers with per-job progress; the mean best-so-far chart with 95%
 * confidence bands, legend toggles and a log/linear x axis; the final-fitness box plot;
 * a summary and a significance table; CSV, PNG and SVG export.
 */
import { DEFAULT_COMPARE_PRESETS, MAX_UI_BUDGET, parseWhole, type Catalog } from '../app/catalog';
import { compareTotals, type CompareForm, type CompareState } from '../app/compare';
import * as fmt from '../app/format';
import type { AppState } from '../app/state';
import {
  fewRunsWarning,
  meanCurves,
  pairwiseTests,
  rankSummaries,
  runsByPreset,
  STATS,
  summarizePresets,
  type MeanCurves,
  type PresetSummary,
} from '../app/summary';
import { presetColor } from '../plot/colors';
import { createFixedTargets } from './compare-targets';
import { effectMagnitude } from '../stats';
import { createCompareChart, MAX_BANDS, type CompareChart } from '../plot/compare';
import { comparisonCsv } from '../plot/csv';
import { boxPlotSvg, comparisonFigureSvg } from '../plot/svg';
import { renderComparisonSvg } from '../report/comparison-svg';
import { byId, checkWholeField, download, fillSelect, h, setAttr, setText, svgToPng } from './dom';
import type { Part } from './shell';
import type { ViewDeps } from './view';

/** Derived once per set of results (the charts, tables and exports share it). */
interface Derived {
  results: CompareState['results'];
  curves: MeanCurves;
  summaries: PresetSummary[];
}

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
const TOP = 5;

/** Largest comparison the form accepts (jobs × budget), to keep a typo from starting days of work. */
export const MAX_COMPARE_EVALUATIONS = 50_000_000;

export function createCompareView(deps: Pick<ViewDeps, 'dispatch' | 'session' | 'getState'>): Part {
  const { dispatch, session } = deps;
  const form = byId<HTMLFormElement>('compare-form');
  const presetsBox = byId('compare-presets');
  const runs = byId<HTMLInputElement>('compare-runs');
  const budget = byId<HTMLInputElement>('compare-budget');
  const figure = byId<HTMLSelectElement>('compare-figure');
  const problem = byId<HTMLSelectElement>('compare-problem');
  const start = byId<HTMLButtonElement>('compare-start');
  const targets = createFixedTargets();
  const stop = byId<HTMLButtonElement>('compare-stop');
  const formError = byId('compare-form-error');
  const progress = byId('compare-progress');
  const grid = byId('compare-jobs');
  const legend = byId('compare-legend');
  const chartBox = byId('compare-chart');
  const exports = ['compare-csv', 'compare-png', 'compare-svg', 'compare-report'].map((id) => byId<HTMLButtonElement>(id));
  let chart: CompareChart | null = null;
  let derived: Derived | null = null;
  const errors = new Map<string, string>();

  const patch = (p: Partial<CompareForm>): void => dispatch({ type: 'compare-form', patch: p });
  presetsBox.addEventListener('change', (e) => {
    const input = e.target as HTMLInputElement;
    if (input.dataset.preset) dispatch({ type: 'compare-toggle-preset', preset: input.dataset.preset, on: input.checked });
  });
  form.addEventListener('click', (e) => {
    const b = (e.target as HTMLElement).closest<HTMLElement>('[data-select]');
    const catalog = deps.getState().catalog;
    if (!b || !catalog) return;
    const which = b.dataset.select;
    patch({
      presets:
        which === 'all'
          ? catalog.algorithms.map((a) => a.name)
          : which === 'none'
            ? []
            : catalog.algorithms.map((a) => a.name).filter((n) => DEFAULT_COMPARE_PRESETS.includes(n)),
    });
  });
  const numeric = (input: HTMLInputElement, key: 'runs' | 'budget', lo: number, hi: number, what: string): void => {
    const v = checkWholeField(input, errors, key, lo, hi, what);
    if (v !== null) patch({ [key]: v });
    formError.hidden = errors.size === 0;
    setText(formError, [...errors.values()].join(' '));
  };
  runs.addEventListener('input', () => numeric(runs, 'runs', 1, 100, 'Runs'));
  budget.addEventListener('input', () => numeric(budget, 'budget', 10, MAX_UI_BUDGET, 'The budget'));
  figure.addEventListener('change', () => patch({ figure: figure.value }));
  problem.addEventListener('change', () => patch({ problem: problem.value }));
  form.addEventListener('submit', (e) => {
    e.preventDefault();
    if (errors.size === 0) session.startCompare();
  });
  stop.addEventListener('click', () => session.stopCompare());
  legend.addEventListener('click', (e) => {
    const show = (e.target as HTMLElement).closest<HTMLElement>('[data-show]');
    if (show && derived) {
      const ranked = rankSummaries(derived.summaries).map((r) => r.preset);
      dispatch({ type: 'compare-hidden', hidden: show.dataset.show === 'top' ? ranked.slice(TOP) : [] });
      return;
    }
    const b = (e.target as HTMLElement).closest<HTMLElement>('[data-preset]');
    if (!b) return;
    const hidden = deps.getState().compare.hidden.includes(b.dataset.preset!);
    dispatch({ type: 'compare-legend', preset: b.dataset.preset!, visible: hidden });
  });
  byId('compare-scale').addEventListener('click', (e) => {
    const b = (e.target as HTMLElement).closest<HTMLElement>('[data-logx]');
    if (b) dispatch({ type: 'compare-logx', logX: b.dataset.logx === '1' });
  });

  // Exports.
  const stamp = (): string => new Date().toISOString().slice(0, 16).replace(/[:T]/g, '-');
  const titleOf = (s: CompareState): { title: string; subtitle: string } => {
    const catalog = deps.getState().catalog;
    const fig = catalog?.figures.find((f) => f.id === s.form.figure)?.name ?? s.form.figure;
    const prob = catalog?.problems.find((p) => p.id === s.form.problem)?.name ?? s.form.problem;
    const runsEach = Math.max(...derived!.summaries.map((x) => x.runs), 0);
    return {
      title: `${fig} — ${prob}: best-so-far fitness, mean of ${runsEach} runs`,
      subtitle: `${derived!.summaries.length} presets · budget ${fmt.count(s.budget)} evaluations · seeds ${s.form.seed0}–${s.form.seed0 + runsEach - 1} · EvoMotion`,
    };
  };
  const figureSvg = (): string => {
    const s = deps.getState().compare;
    return comparisonFigureSvg(derived!.curves, rankSummaries(derived!.summaries), { logX: s.logX, hidden: s.hidden, ...titleOf(s) });
  };
  byId('compare-csv').addEventListener('click', () => {
    if (!derived) return;
    const csv = comparisonCsv(derived.curves, Object.values(derived.results), rankSummaries(derived.summaries));
    download(`evomotion-comparison-${stamp()}.csv`, new Blob([csv], { type: 'text/csv' }));
  });
  byId('compare-svg').addEventListener('click', () => {
    if (derived) download(`evomotion-comparison-${stamp()}.svg`, new Blob([figureSvg()], { type: 'image/svg+xml' }));
  });
  byId('compare-png').addEventListener('click', () => {
    if (!derived) return;
    void svgToPng(figureSvg(), 2).then(
      (png) => download(`evomotion-comparison-${stamp()}.png`, png),
      (e: unknown) => dispatch({ type: 'notice', level: 'error', text: `PNG export failed: ${String(e)}`, at: Date.now() }),
    );
  });
  byId('compare-report').addEventListener('click', () => {
    if (!derived) return;
    // The CLI's report figure (web/src/report/comparison-svg.ts): chart, final-fitness table, p-values.
    const s = deps.getState().compare;
    const ranked = rankSummaries(derived.summaries);
    const tests = pairwiseTests(ranked, STATS);
    const matrix = (key: 'p' | 'holm'): number[][] =>
      ranked.map((a) => ranked.map((b) => (a === b ? NaN : (tests.find((t) => t.a === a.preset && t.b === b.preset)?.[key] ?? NaN))));
    const svg = renderComparisonSvg({
      ...titleOf(s),
      series: ranked.map((sum) => {
        const c = derived!.curves.curves.find((x) => x.preset === sum.preset)!;
        const keep = c.mean.map((v, i) => (v === null || c.lo[i] === null || c.hi[i] === null ? -1 : i)).filter((i) => i >= 0);
        return {
          preset: sum.preset,
          evaluations: keep.map((i) => derived!.curves.x[i]!),
          mean: keep.map((i) => c.mean[i]!),
          lo: keep.map((i) => c.lo[i]!),
          hi: keep.map((i) => c.hi[i]!),
          final: { n: sum.finals.length, mean: sum.mean, sd: sum.sd, median: sum.median, min: sum.min, max: sum.max },
          invalid: sum.invalidEvaluations,
        };
      }),
      pValues: matrix('p'),
      adjustedP: matrix('holm'),
    });
    download(`evomotion-report-${stamp()}.svg`, new Blob([svg], { type: 'image/svg+xml' }));
  });

  const fillForm = (catalog: Catalog, s: CompareState): void => {
    const selected = new Set(s.form.presets);
    const key = catalog.algorithms.map((a) => a.name).join();
    if (presetsBox.dataset.key !== key) {
      presetsBox.dataset.key = key;
      const families = new Map<string, HTMLElement[]>();
      for (const a of catalog.algorithms) {
        const input = h('input', { type: 'checkbox', 'data-preset': a.name });
        const label = h('label', { class: 'preset', title: a.summary }, input, h('i', { class: 'sw' }), h('span', {}, a.name));
        (label.querySelector('.sw') as HTMLElement).style.background = presetColor(a.name);
        const list = families.get(a.family) ?? [];
        list.push(label);
        families.set(a.family, list);
      }
      presetsBox.replaceChildren(
        ...[...families].map(([family, labels]) => h('div', { class: 'family' }, h('span', { class: 'family-name' }, family), ...labels)),
      );
    }
    for (const input of presetsBox.querySelectorAll<HTMLInputElement>('input[data-preset]')) {
      input.checked = selected.has(input.dataset.preset!);
    }
    setText(byId('compare-preset-count'), `${s.form.presets.length} selected`);
    fillSelect(
      figure,
      catalog.figures.map((x) => ({ value: x.id, label: x.name })),
      s.form.figure,
    );
    fillSelect(
      problem,
      catalog.problems.map((x) => ({ value: x.id, label: x.name, title: x.description })),
      s.form.problem,
    );
    if (document.activeElement !== runs && parseWhole(runs.value, 1, 100) !== s.form.runs) runs.value = String(s.form.runs);
    if (document.activeElement !== budget && parseWhole(budget.value, 10, MAX_UI_BUDGET) !== s.form.budget)
      budget.value = String(s.form.budget);
  };

  let gridCells = new Map<string, { cell: HTMLElement; fill: HTMLElement }>();
  const buildGrid = (s: CompareState): void => {
    gridCells = new Map();
    const byPreset = new Map<string, HTMLElement[]>();
    for (const j of s.jobs) {
      const fill = h('i', { class: 'fill' });
      const cell = h('span', { class: 'job', 'data-job': j.id }, fill);
      gridCells.set(j.id, { cell, fill });
      const list = byPreset.get(j.preset) ?? [];
      list.push(cell);
      byPreset.set(j.preset, list);
    }
    grid.replaceChildren(
      ...[...byPreset].map(([preset, cells]) => {
        const name = h('span', { class: 'job-name' }, h('i', { class: 'sw' }), preset);
        (name.firstChild as HTMLElement).style.background = presetColor(preset);
        return h('div', { class: 'job-row', 'data-preset': preset }, name, h('span', { class: 'job-cells' }, ...cells));
      }),
    );
  };
  const updateGrid = (s: CompareState): void => {
    for (const j of s.jobs) {
      const c = gridCells.get(j.id);
      if (!c) continue;
      const done = !!s.results[j.id];
      const frac = fmt.fraction(j.evaluations, j.budget);
      c.fill.style.width = `${(frac * 100).toFixed(1)}%`;
      const state = done ? (j.evaluations >= j.budget ? 'done' : 'stopped') : j.evaluations > 0 ? 'running' : 'queued';
      if (c.cell.dataset.state !== state) c.cell.dataset.state = state;
      c.cell.title = `${j.preset}, run ${j.run + 1} (seed ${j.seed}): ${fmt.count(j.evaluations)} / ${fmt.count(j.budget)} evaluations${
        j.evaluations > 0 ? `, best ${fmt.fitness(j.bestFitness)}` : ''
      }`;
    }
  };

  const renderResults = (s: CompareState): void => {
    const box = byId('compare-box');
    const summary = byId<HTMLTableElement>('compare-summary');
    const sig = byId<HTMLTableElement>('compare-sig');
    const has = Object.keys(s.results).length > 0;
    if (!has) {
      derived = null;
      targets.clear();
      chart?.update(null, s.logX, s.hidden);
      box.replaceChildren(h('div', { class: 'chart-empty' }, 'The box plot appears when runs finish.'));
      summary.replaceChildren();
      sig.replaceChildren();
      legend.replaceChildren();
      setText(byId('compare-hint'), '');
      return;
    }
    if (!derived || derived.results !== s.results) {
      const groups = runsByPreset(s);
      derived = { results: s.results, curves: meanCurves(groups, s.budget, STATS), summaries: summarizePresets(groups, STATS) };
      const ranked = rankSummaries(derived.summaries);
      targets.update(
        groups,
        s.budget,
        ranked.map((r) => r.preset),
        titleOf(s).title,
      );
      box.innerHTML = boxPlotSvg(ranked, { width: Math.max(360, box.clientWidth || 560), rowHeight: 24, standalone: false });
      // Summary table.
      summary.replaceChildren(
        h(
          'thead',
          {},
          h('tr', {}, ...['#', 'Preset', 'runs', 'mean', '± 95% CI', 'sd', 'median', 'invalid'].map((t) => h('th', { scope: 'col' }, t))),
        ),
        h(
          'tbody',
          {},
          ...ranked.map((r, i) => {
            const sw = h('i', { class: 'sw' });
            sw.style.background = presetColor(r.preset);
            return h(
              'tr',
              { 'data-preset': r.preset, 'data-mean': String(r.mean) },
              h('td', { class: 'mono muted' }, String(i + 1)),
              h('th', { scope: 'row' }, sw, r.preset),
              h('td', { class: 'mono' }, String(r.runs)),
              h('td', { class: 'mono' }, fmt.fitness(r.mean)),
              h(
                'td',
                {
                  class: 'mono muted',
                  title: Number.isFinite(r.ci[0]) ? `95% CI of the mean: ${r.ci[0]} – ${r.ci[1]}` : 'needs two valid runs',
                },
                Number.isFinite(r.ci[0]) ? `± ${fmt.fitness((r.ci[1] - r.ci[0]) / 2)}` : '—',
              ),
              h('td', { class: 'mono' }, fmt.fitness(r.sd)),
              h('td', { class: 'mono' }, fmt.fitness(r.median)),
              h('td', { class: 'mono' }, fmt.count(r.invalidEvaluations)),
            );
          }),
        ),
      );
      // Significance matrix, best first.
      const tests = pairwiseTests(ranked, STATS);
      const pOf = new Map(tests.map((t) => [`${t.a}|${t.b}`, t]));
      sig.replaceChildren(
        h('thead', {}, h('tr', {}, h('th', {}), ...ranked.map((r) => h('th', { scope: 'col', class: 'vert' }, h('span', {}, r.preset))))),
        h(
          'tbody',
          {},
          ...ranked.map((a) =>
            h(
              'tr',
              {},
              h('th', { scope: 'row' }, a.preset),
              ...ranked.map((b) => {
                if (a === b) return h('td', { class: 'self' }, '');
                const t = pOf.get(`${a.preset}|${b.preset}`)!;
                const significant = t.holm < 0.05;
                const cls = significant ? (t.direction > 0 ? 'better' : t.direction < 0 ? 'worse' : '') : 'ns';
                const num = (v: number): string => (Number.isFinite(v) ? v.toPrecision(3) : '—');
                return h(
                  'td',
                  {
                    class: `mono ${cls}`,
                    title: `${a.preset} vs ${b.preset}: Holm-adjusted p = ${num(t.holm)} (raw p = ${num(t.p)}), A12 = ${num(t.a12)} (${effectMagnitude(t.a12)} effect)${
                      significant
                        ? t.direction > 0
                          ? ` — ${a.preset} is better`
                          : ` — ${b.preset} is better`
                        : ' — no significant difference'
                    }`,
                  },
                  fmt.pValue(t.holm),
                  h('small', { class: 'raw-p' }, fmt.pValue(t.p)),
                );
              }),
            ),
          ),
        ),
        h(
          'caption',
          { class: 'muted small' },
          `Each cell: the Holm-adjusted p (corrected for all ${(ranked.length * (ranked.length - 1)) / 2} pairs) over the raw p; hover for the A12 effect size. Green: the row’s preset is significantly better (adjusted p < 0.05) · red: significantly worse · grey: no significant difference.${fewRunsWarning(ranked)}`,
        ),
      );
    }
    if (!chart) {
      chartBox.replaceChildren();
      chart = createCompareChart(chartBox);
    }
    chart.update(derived.curves, s.logX, s.hidden);
    // Legend toggles, best first.
    const ranked = rankSummaries(derived.summaries);
    const visible = ranked.filter((r) => !s.hidden.includes(r.preset)).length;
    setText(
      byId('compare-hint'),
      visible > MAX_BANDS
        ? `Click a name to hide or show its line. The 95% bands appear when ${MAX_BANDS} or fewer lines are shown. Drag across the chart to zoom; double-click to reset.`
        : 'Click a name to hide or show its line. Drag across the chart to zoom; double-click to reset.',
    );
    const quick =
      ranked.length > TOP
        ? [
            h('button', { type: 'button', class: 'chip', 'data-show': 'top', title: `Show only the ${TOP} best presets` }, `Top ${TOP}`),
            h('button', { type: 'button', class: 'chip', 'data-show': 'all' }, 'All'),
          ]
        : [];
    legend.replaceChildren(
      ...quick,
      ...ranked.map((r) => {
        const on = !s.hidden.includes(r.preset);
        const sw = h('i', { class: 'sw' });
        sw.style.background = presetColor(r.preset);
        return h(
          'button',
          {
            type: 'button',
            class: `legend-item${on ? '' : ' off'}`,
            'data-preset': r.preset,
            'aria-pressed': String(on),
            title: on ? 'Hide' : 'Show',
          },
          sw,
          r.preset,
        );
      }),
    );
  };

  return {
    render(state, prev) {
      const s = state.compare;
      const p = prev?.compare;
      if (state.catalog && (state.catalog !== prev?.catalog || s.form !== p?.form)) fillForm(state.catalog, s);
      const running = s.status === 'running' || s.status === 'stopping';
      const ready = state.phase === 'ready' && !!state.catalog;
      start.disabled = running || !ready || s.form.presets.length === 0;
      stop.disabled = s.status !== 'running';
      for (const el of [runs, budget, figure, problem]) el.disabled = running;
      for (const input of presetsBox.querySelectorAll<HTMLInputElement>('input')) input.disabled = running;
      if (s.form !== p?.form || state.phase !== prev?.phase) {
        const total = s.form.presets.length * s.form.runs * s.form.budget;
        const rate = estimatedRate(state);
        const tooBig = total > MAX_COMPARE_EVALUATIONS;
        if (tooBig) errors.set('total', `That is ${fmt.count(total)} evaluations; at most ${fmt.count(MAX_COMPARE_EVALUATIONS)} at once.`);
        else errors.delete('total');
        formError.hidden = errors.size === 0;
        setText(formError, [...errors.values()].join(' '));
        start.disabled = start.disabled || errors.size > 0;
        setText(
          byId('compare-estimate'),
          `${s.form.presets.length} presets × ${s.form.runs} runs = ${fmt.count(s.form.presets.length * s.form.runs)} runs, ${fmt.count(total)} evaluations${
            rate > 0 ? ` · about ${fmt.duration(total / rate)} here` : ''
          }.`,
        );
      }

      if (s.jobs !== p?.jobs || s.results !== p?.results || s.status !== p?.status) {
        if (s.jobs.length !== p?.jobs.length || s.jobs[0]?.id !== p?.jobs[0]?.id || s.startedAt !== p?.startedAt) buildGrid(s);
        updateGrid(s);
        const t = compareTotals(s);
        progress.dataset.status = s.status;
        progress.dataset.finished = String(t.finished);
        progress.dataset.jobs = String(s.jobs.length);
        const frac = fmt.fraction(t.done, t.total);
        byId('compare-bar-fill').style.width = `${(frac * 100).toFixed(2)}%`;
        setAttr(byId('compare-bar'), 'aria-valuenow', String(Math.floor(frac * 100)));
        const pill = byId('compare-status');
        pill.dataset.status = s.status;
        setText(pill, s.status === 'idle' ? 'not started' : s.status === 'stopping' ? 'stopping…' : s.status);
        setText(
          byId('compare-count'),
          s.jobs.length
            ? `${t.finished} / ${s.jobs.length} runs finished · ${fmt.count(t.done)} / ${fmt.count(t.total)} evaluations`
            : 'No comparison yet.',
        );
        setText(
          byId('compare-eta'),
          s.status === 'running' && t.perSecond > 0
            ? `${fmt.rate(t.perSecond)} · ${fmt.duration((t.total - t.done) / t.perSecond)} left`
            : s.status === 'failed'
              ? `failed: ${s.error ?? ''}`
              : s.endedAt
                ? `took ${fmt.duration((s.endedAt - s.startedAt) / 1000)}`
                : '',
        );
      }
      if (
        s.results !== p?.results ||
        s.hidden !== p?.hidden ||
        s.logX !== p?.logX ||
        (state.tab === 'compare' && prev?.tab !== 'compare')
      ) {
        if (state.tab === 'compare' || s.results !== p?.results) renderResults(s);
        for (const b of byId('compare-scale').querySelectorAll<HTMLElement>('[data-logx]'))
          b.classList.toggle('on', (b.dataset.logx === '1') === s.logX);
        for (const b of exports) b.disabled = !derived;
      }
    },
  };
}
