/**
 * The Compare view's fixed-target card on the page: the targets field (its text goes to
 * the state), the table per preset and target, the ECDF over the targets (chart and SVG
 * download). What it shows is drawn by compare-draw.ts.
 */
import type { Action } from '../app/state';
import type { FixedTargetView } from '../app/summary';
import { createEcdfChart, type EcdfChart } from '../plot/ecdf';
import { renderEcdfSvg } from '../report/ecdf-svg';
import { byId, download, setText } from './dom';
import { toDom, type VNode } from './vnode';

export { parseTargets } from '../app/compare';

export interface FixedTargetsCard {
  /** The static layer: the table and the ECDF of `view`, titled `title` in the SVG; null clears them. */
  draw(view: FixedTargetView | null, table: readonly VNode[], title: string): void;
  hint(text: string, error: boolean): void;
}

export function createFixedTargets(dispatch: (a: Action) => void): FixedTargetsCard {
  const input = byId<HTMLInputElement>('compare-targets');
  const hint = byId('compare-targets-hint');
  const table = byId<HTMLTableElement>('compare-targets-table');
  const chartBox = byId('compare-ecdf');
  let chart: EcdfChart | null = null;
  let shown: { view: FixedTargetView; title: string } | null = null;

  input.addEventListener('change', () => dispatch({ type: 'compare-targets', text: input.value }));
  byId('compare-ecdf-svg').addEventListener('click', () => {
    if (!shown) return;
    const svg = renderEcdfSvg({
      title: `${shown.title}: fixed-target ECDF`,
      subtitle: `targets ${shown.view.targets.join(', ')}`,
      x: shown.view.x,
      series: shown.view.ecdf,
    });
    download('evomotion-ecdf.svg', new Blob([svg], { type: 'image/svg+xml' }));
  });

  return {
    draw(view, rows, title) {
      shown = view ? { view, title } : null;
      table.replaceChildren(...rows.map(toDom));
      if (view) chart ??= createEcdfChart(chartBox);
      chart?.update(view, []);
    },
    hint(text, error) {
      setText(hint, text);
      hint.classList.toggle('error', error);
    },
  };
}
