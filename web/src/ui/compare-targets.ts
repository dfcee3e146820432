/**
 * The Compare view's fixed-target card: the user's targets (or the default percentiles of
 * the final fitness), per preset how many runs reach each, their median evaluations and
 * the expected running time, and the ECDF over the targets (chart and SVG download).
 */
import { defaultTargets, fixedTargetView, type FixedTargetView, STATS } from '../app/summary';
import type { CompareRun } from '../app/compare';
import { createEcdfChart, type EcdfChart } from '../plot/ecdf';
import { renderEcdfSvg } from '../report/ecdf-svg';
import { byId, download, h, setText } from './dom';

export interface FixedTargetsCard {
  /** New results: recompute with the targets in the field (or the defaults). */
  update(groups: Map<string, CompareRun[]>, budget: number, order: readonly string[], title: string): void;
  clear(): void;
}

/** "0.7, 1.5 1.7" → [0.7, 1.5, 1.7]; null if any part is not a number. */
export function parseTargets(text: string): number[] | null {
  const parts = text.split(/[\s,;]+/).filter((p) => p !== '');
  const values = parts.map(Number);
  return values.every(Number.isFinite) ? [...new Set(values)].sort((a, b) => a - b) : null;
}

export function createFixedTargets(): FixedTargetsCard {
  const input = byId<HTMLInputElement>('compare-targets');
  const hint = byId('compare-targets-hint');
  const table = byId<HTMLTableElement>('compare-targets-table');
  const chartBox = byId('compare-ecdf');
  let chart: EcdfChart | null = null;
  let last: { groups: Map<string, CompareRun[]>; budget: number; order: readonly string[]; title: string } | null = null;
  let view: FixedTargetView | null = null;

  const render = (): void => {
    if (!last) return;
    const typed = input.value.trim();
    const parsed = typed === '' ? defaultTargets(last.groups, STATS) : parseTargets(typed);
    if (!parsed) {
      setText(hint, `“${typed}” is not a list of numbers; the targets stay as they were.`);
      hint.classList.add('error');
      return;
    }
    hint.classList.remove('error');
    setText(
      hint,
      typed === ''
        ? `Targets: the 25th, 50th, 75th and 90th percentiles of the final fitness (${parsed.join(', ')}). Type your own, e.g. 0.7, 1.5, 1.7.`
        : `Targets: ${parsed.join(', ')}.`,
    );
    view = fixedTargetView(last.groups, last.budget, parsed);
    const byPreset = new Map(view.rows.map((r) => [r.preset, r.results]));
    const fmt = (v: number | null): string => (v === null ? '—' : Math.round(v).toLocaleString('en-US'));
    table.replaceChildren(
      h(
        'thead',
        {},
        h('tr', {}, h('th', { scope: 'col' }, 'Preset'), ...parsed.map((t) => h('th', { scope: 'col', colspan: '3' }, `≥ ${t}`))),
        h(
          'tr',
          {},
          h('th', {}),
          ...parsed.flatMap(() => ['runs', 'median evals', 'ERT'].map((t) => h('th', { scope: 'col', class: 'muted small' }, t))),
        ),
      ),
      h(
        'tbody',
        {},
        ...last.order
          .filter((p) => byPreset.has(p))
          .map((p) =>
            h(
              'tr',
              { 'data-preset': p },
              h('th', { scope: 'row' }, p),
              ...byPreset
                .get(p)!
                .flatMap((r) => [
                  h('td', { class: 'mono' }, `${r.hits}/${r.runs}`),
                  h('td', { class: 'mono' }, fmt(r.medianHit)),
                  h('td', { class: 'mono' }, Number.isFinite(r.ert) ? fmt(r.ert) : '∞'),
                ]),
            ),
          ),
      ),
    );
    chart ??= createEcdfChart(chartBox);
    chart.update(view, []);
  };

  input.addEventListener('change', render);
  byId('compare-ecdf-svg').addEventListener('click', () => {
    if (!view || !last) return;
    const svg = renderEcdfSvg({
      title: `${last.title}: fixed-target ECDF`,
      subtitle: `targets ${view.targets.join(', ')}`,
      x: view.x,
      series: view.ecdf,
    });
    download('evomotion-ecdf.svg', new Blob([svg], { type: 'image/svg+xml' }));
  });

  return {
    update(groups, budget, order, title) {
      last = { groups, budget, order, title };
      render();
    },
    clear() {
      last = null;
      view = null;
      chart?.update(null, []);
      table.replaceChildren();
      setText(hint, '');
    },
  };
}
