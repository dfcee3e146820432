/**
 * The Compare view (the study's Figure 10) on the page: choose presets, runs and budget;
 * the jobs spread over the workers with per-job progress; the mean best-so-far chart with
 * 95% confidence bands, legend toggles and a log/linear x axis; the final-fitness box plot;
 * a summary and a significance table; fixed targets; CSV, PNG and SVG export.
 *
 * A thin mount: events become actions (app/compare.ts reduces them), and each render puts
 * on the page the parts {@link planCompareDraw} names, as compare-draw.ts draws them.
 */
import { parseWhole, type Catalog } from '../app/catalog';
import { COMPARE_FIELDS, type CompareField, type CompareState, compareTotals, type PresetSelection, runOrder } from '../app/compare';
import { basisText, EtaEstimator } from '../app/eta';
import * as fmt from '../app/format';
import type { AppState } from '../app/state';
import { presetColor } from '../plot/colors';
import { createCompareChart, type CompareChart } from '../plot/compare';
import { comparisonCsv } from '../plot/csv';
import { boxPlotSvg, comparisonFigureSvg } from '../plot/svg';
import { renderComparisonSvg } from '../report/comparison-svg';
import {
  chartHint,
  type CompareResults,
  compareResults,
  comparisonTitle,
  controlsOff,
  WORKER_RATE_GUESS,
  cursorReadout,
  estimateText,
  fixedTargets,
  formMessage,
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
} from './compare-draw';
import { createFixedTargets } from './compare-targets';
import { byId, download, fillSelect, h, setAttr, setText, svgToPng } from './dom';
import type { Part } from './shell';
import type { ViewDeps } from './view';
import { toDom } from './vnode';

export { MAX_COMPARE_EVALUATIONS } from '../app/compare';
export { estimatedRate, WORKER_RATE_GUESS } from './compare-draw';

/**
 * While a comparison runs, its results' numbers and charts (statistics over every run,
 * mean curves, fixed targets: they grow with the runs) take at most this share of the
 * page's time: new results wait until the last redraw's time has passed nine times over,
 * and at least {@link RESULTS_EVERY_MS}. Usually 0.1; the end of a comparison is shown at once.
 */
const RESULTS_SHARE = 0.1;
/**
 * Least time between two redraws of the results while a comparison runs, ms: each also
 * costs the browser the layout and painting of its charts and tables, which the share
 * above does not see, on the cores the workers need. Usually 3,000.
 */
const RESULTS_EVERY_MS = 3000;

export function createCompareView(deps: Pick<ViewDeps, 'dispatch' | 'session' | 'getState'>): Part {
  const { dispatch, session } = deps;
  const form = byId<HTMLFormElement>('compare-form');
  const presetsBox = byId('compare-presets');
  const fields: Record<CompareField, HTMLInputElement> = {
    runs: byId<HTMLInputElement>('compare-runs'),
    budget: byId<HTMLInputElement>('compare-budget'),
  };
  const fieldInputs = Object.entries(fields) as [CompareField, HTMLInputElement][];
  const figure = byId<HTMLSelectElement>('compare-figure');
  const problem = byId<HTMLSelectElement>('compare-problem');
  const start = byId<HTMLButtonElement>('compare-start');
  const stop = byId<HTMLButtonElement>('compare-stop');
  const formError = byId('compare-form-error');
  const progress = byId('compare-progress');
  const grid = byId('compare-jobs');
  const legend = byId('compare-legend');
  const chartBox = byId('compare-chart');
  const box = byId('compare-box');
  const summary = byId<HTMLTableElement>('compare-summary');
  const sig = byId<HTMLTableElement>('compare-sig');
  const scale = byId('compare-scale');
  const exports = ['compare-csv', 'compare-png', 'compare-svg', 'compare-report'].map((id) => byId<HTMLButtonElement>(id));
  const targets = createFixedTargets(dispatch);
  let chart: CompareChart | null = null;
  /** The numbers of the results on show (a cache of the state's results, not state of its own). */
  let derived: CompareResults | null = null;
  /** The results `derived` is of, and, while a comparison runs, when new ones may be shown. */
  let shown: CompareState['results'] | undefined;
  let resultsDue = 0;
  let resultsTimer: ReturnType<typeof setTimeout> | null = null;
  let gridCells = new Map<string, { cell: HTMLElement; fill: HTMLElement }>();

  // ----- events → actions -----
  presetsBox.addEventListener('change', (e) => {
    const input = e.target as HTMLInputElement;
    if (input.dataset.preset) dispatch({ type: 'compare-toggle-preset', preset: input.dataset.preset, on: input.checked });
  });
  form.addEventListener('click', (e) => {
    const b = (e.target as HTMLElement).closest<HTMLElement>('[data-select]');
    const catalog = deps.getState().catalog;
    if (!b || !catalog) return;
    const selection = b.dataset.select as PresetSelection;
    dispatch({ type: 'compare-select', selection, algorithms: catalog.algorithms.map((a) => a.name) });
  });
  for (const [field, input] of fieldInputs) {
    input.addEventListener('input', () => dispatch({ type: 'compare-field', field, text: input.value }));
  }
  figure.addEventListener('change', () => dispatch({ type: 'compare-form', patch: { figure: figure.value } }));
  problem.addEventListener('change', () => dispatch({ type: 'compare-form', patch: { problem: problem.value } }));
  form.addEventListener('submit', (e) => {
    e.preventDefault();
    if (Object.keys(deps.getState().compare.formErrors).length === 0) session.startCompare();
  });
  stop.addEventListener('click', () => session.stopCompare());
  legend.addEventListener('click', (e) => {
    const show = (e.target as HTMLElement).closest<HTMLElement>('[data-show]');
    if (show && derived) {
      dispatch({ type: 'compare-hidden', hidden: show.dataset.show === 'top' ? hiddenByTop(derived) : [] });
      return;
    }
    const b = (e.target as HTMLElement).closest<HTMLElement>('[data-preset]');
    if (!b) return;
    const hidden = deps.getState().compare.hidden.includes(b.dataset.preset!);
    dispatch({ type: 'compare-legend', preset: b.dataset.preset!, visible: hidden });
  });
  scale.addEventListener('click', (e) => {
    const b = (e.target as HTMLElement).closest<HTMLElement>('[data-logx]');
    if (b) dispatch({ type: 'compare-logx', logX: b.dataset.logx === '1' });
  });
  // uPlot also reports a cursor that has not moved (after setData, a resize); those need no render.
  const onCursor = (index: number | null, left: number | null): void => {
    const cursor = index === null || left === null || left < 0 ? null : { index, left };
    const now = deps.getState().compare.cursor;
    if (cursor?.index !== now?.index || cursor?.left !== now?.left) dispatch({ type: 'compare-cursor', cursor });
  };

  // ----- exports -----
  const stamp = (): string => new Date().toISOString().slice(0, 16).replace(/[:T]/g, '-');
  const titleOf = (r: CompareResults): { title: string; subtitle: string } => {
    const state = deps.getState();
    return comparisonTitle(state.catalog, state.compare, r);
  };
  const figureSvg = (r: CompareResults): string => {
    const s = deps.getState().compare;
    return comparisonFigureSvg(r.curves, r.ranked, { logX: s.logX, hidden: s.hidden, ...titleOf(r) });
  };
  byId('compare-csv').addEventListener('click', () => {
    if (!derived) return;
    const csv = comparisonCsv(derived.curves, Object.values(derived.results), derived.ranked);
    download(`evomotion-comparison-${stamp()}.csv`, new Blob([csv], { type: 'text/csv' }));
  });
  byId('compare-svg').addEventListener('click', () => {
    if (derived) download(`evomotion-comparison-${stamp()}.svg`, new Blob([figureSvg(derived)], { type: 'image/svg+xml' }));
  });
  byId('compare-png').addEventListener('click', () => {
    if (!derived) return;
    void svgToPng(figureSvg(derived), 2).then(
      (png) => download(`evomotion-comparison-${stamp()}.png`, png),
      (e: unknown) => dispatch({ type: 'notice', level: 'error', text: `PNG export failed: ${String(e)}`, at: Date.now() }),
    );
  });
  byId('compare-report').addEventListener('click', () => {
    if (!derived) return;
    const svg = renderComparisonSvg(reportFigure(derived, titleOf(derived)));
    download(`evomotion-report-${stamp()}.svg`, new Blob([svg], { type: 'image/svg+xml' }));
  });

  // ----- drawing -----
  const drawForm = (catalog: Catalog, s: CompareState): void => {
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
    const selected = new Set(s.form.presets);
    for (const input of presetsBox.querySelectorAll<HTMLInputElement>('input[data-preset]'))
      input.checked = selected.has(input.dataset.preset!);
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
    // A field being typed in keeps its text (it may be on its way to a valid number).
    for (const [field, input] of fieldInputs) {
      const { lo, hi } = COMPARE_FIELDS[field];
      if (document.activeElement !== input && parseWhole(input.value, lo, hi) !== s.form[field]) input.value = String(s.form[field]);
    }
  };

  // The time-left estimate of the comparison under way (app/eta.ts), new for each one.
  let eta: { startedAt: number; est: EtaEstimator } | null = null;
  const etaText = (s: CompareState): { text: string; basis: string } | null => {
    if (s.status !== 'running') return null;
    if (!eta || eta.startedAt !== s.startedAt) {
      const slots = Math.max(1, deps.getState().poolSize);
      eta = { startedAt: s.startedAt, est: new EtaEstimator({ slots, priorSecondsPerEval: 1 / WORKER_RATE_GUESS }) };
    }
    const e = eta.est.observe(
      Date.now(),
      runOrder(s.jobs).map((j) => ({
        id: j.id,
        kind: j.preset,
        evaluations: j.evaluations,
        budget: j.budget,
        finished: !!s.results[j.id],
      })),
    );
    // The mean rate since the start: the sum of the jobs' momentary rates swings tenfold with recall.
    const t = compareTotals(s);
    const rate = t.done / Math.max(1e-3, (Date.now() - s.startedAt) / 1000);
    return {
      text: `${t.done > 0 ? `${fmt.rate(rate)} on average · ` : ''}about ${fmt.duration(e.seconds)} left`,
      basis: `Time left from ${basisText(e.basis)}; recalled evaluations run about ten times faster, so each preset is priced by its own rate.`,
    };
  };

  const drawProgress = (s: CompareState, build: boolean): void => {
    if (build) {
      grid.replaceChildren(...jobRows(s.jobs).map(toDom));
      gridCells = new Map(
        [...grid.querySelectorAll<HTMLElement>('.job')].map((cell) => [
          cell.dataset.job!,
          { cell, fill: cell.firstElementChild as HTMLElement },
        ]),
      );
    }
    for (const j of s.jobs) {
      const c = gridCells.get(j.id);
      if (!c) continue;
      const v = jobCell(s, j);
      c.fill.style.width = v.width;
      if (c.cell.dataset.state !== v.state) c.cell.dataset.state = v.state;
      c.cell.title = v.title;
    }
    const p = progressView(s);
    progress.dataset.status = s.status;
    progress.dataset.finished = String(p.finished);
    progress.dataset.jobs = String(s.jobs.length);
    byId('compare-bar-fill').style.width = `${(p.fraction * 100).toFixed(2)}%`;
    setAttr(byId('compare-bar'), 'aria-valuenow', String(Math.floor(p.fraction * 100)));
    const pill = byId('compare-status');
    pill.dataset.status = s.status;
    setText(pill, p.pill);
    setText(byId('compare-count'), p.count);
    const e = etaText(s);
    setText(byId('compare-eta'), e ? e.text : p.eta);
    setText(byId('compare-eta-basis'), e ? e.basis : '');
  };

  /** Static layer: box plot and tables, from the results alone. */
  const drawResults = (): void => {
    if (!derived) {
      box.replaceChildren(h('div', { class: 'chart-empty' }, 'The box plot appears when runs finish.'));
      summary.replaceChildren();
      sig.replaceChildren();
      return;
    }
    box.innerHTML = boxPlotSvg(derived.ranked, { width: Math.max(360, box.clientWidth || 560), rowHeight: 24, standalone: false });
    summary.replaceChildren(...summaryTable(derived).map(toDom));
    sig.replaceChildren(...significanceTable(derived).map(toDom));
  };

  /** Static layer: the chart's curves and axes with its legend and hint. */
  const drawChart = (s: CompareState): void => {
    if (derived && !chart) {
      chartBox.replaceChildren();
      chart = createCompareChart(chartBox, onCursor);
    }
    chart?.update(derived?.curves ?? null, s.logX, s.hidden);
    setText(byId('compare-hint'), derived ? chartHint(derived, s.hidden) : '');
    legend.replaceChildren(...(derived ? legendItems(derived, s.hidden) : []).map(toDom));
    for (const b of scale.querySelectorAll<HTMLElement>('[data-logx]')) b.classList.toggle('on', (b.dataset.logx === '1') === s.logX);
    for (const b of exports) b.disabled = !derived;
  };

  let targetsView: ReturnType<typeof fixedTargets> | null = null;

  /** Redraws the results that waited (see {@link RESULTS_SHARE}). */
  const showWaiting = (): void => {
    resultsTimer = null;
    const state = deps.getState();
    render(state, state);
  };

  const render = (state: AppState, prev: AppState | null): void => {
    const s = state.compare;
    let plan = planCompareDraw(prev, state, shown);
    const running = s.status === 'running' || s.status === 'stopping';
    if (plan.results && running && performance.now() < resultsDue) {
      plan = planCompareDraw(prev, state, s.results);
      if (resultsTimer === null) resultsTimer = setTimeout(showWaiting, resultsDue - performance.now());
    }
    const t0 = performance.now();
    if (plan.results) {
      derived = compareResults(s);
      shown = s.results;
    }

    if (plan.form && state.catalog) drawForm(state.catalog, s);
    const off = controlsOff(state);
    start.disabled = off.start;
    stop.disabled = off.stop;
    for (const el of [fields.runs, fields.budget, figure, problem]) el.disabled = off.fields;
    for (const input of presetsBox.querySelectorAll<HTMLInputElement>('input')) input.disabled = off.fields;
    if (plan.estimate) setText(byId('compare-estimate'), estimateText(state));
    if (plan.errors) {
      for (const [field, input] of fieldInputs) setAttr(input, 'aria-invalid', field in s.formErrors ? 'true' : null);
      formError.hidden = Object.keys(s.formErrors).length === 0;
      setText(formError, formMessage(s));
    }
    if (plan.progress) drawProgress(s, plan.progress === 'build');

    if (plan.results) drawResults();
    if (plan.chart) drawChart(s);
    if (plan.targets) {
      targetsView = derived ? fixedTargets(derived, s) : null;
      targets.draw(
        targetsView,
        derived && targetsView ? targetsTable(targetsView, derived) : [],
        derived ? comparisonTitle(state.catalog, s, derived).title : '',
      );
    }
    if (plan.targetsHint) {
      const hint = targetsHint(s, targetsView);
      targets.hint(hint.text, hint.error);
    }
    if (plan.readout && chart)
      chart.readout(derived ? (cursorReadout(derived.curves, s.hidden, s.cursor)?.map(toDom) ?? null) : null, s.cursor?.left ?? 0);
    if (plan.results) {
      const t1 = performance.now();
      resultsDue = t1 + Math.max(RESULTS_EVERY_MS, (t1 - t0) * (1 / RESULTS_SHARE - 1));
    }
  };
  return { render };
}
