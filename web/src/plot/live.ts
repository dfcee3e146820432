/**
 * The Evolve view's live best-so-far chart (uPlot): a stepped line over evaluations
 * 0 … budget, redrawn from the change points of the curve only (a few dozen points even
 * for 40,000 evaluations), so updating it ten times a second costs nothing.
 */
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import { stepPoints } from '../app/curve';
import { shortCount } from './svg';
import { watchSize } from './watch-size';

export const AXIS_STYLE = {
  stroke: '#8b9ab1',
  grid: { stroke: 'rgba(148, 163, 184, 0.10)', width: 1 },
  ticks: { stroke: 'rgba(148, 163, 184, 0.18)', width: 1, size: 4 },
  font: '11px ui-sans-serif, system-ui, sans-serif',
  labelFont: '12px ui-sans-serif, system-ui, sans-serif',
} as const;

export interface LiveChart {
  /** Shows `values` (best so far after each evaluation) against a run of `budget`. */
  update(values: ArrayLike<number>, budget: number): void;
  clear(): void;
  destroy(): void;
}

export function createLiveChart(container: HTMLElement, color = '#38bdf8'): LiveChart {
  let budget = 1;
  // The observer's first call comes after `plot` below exists.
  const box = watchSize(container, { width: 200, height: 160 }, (s) => plot.setSize(s));
  const opts: uPlot.Options = {
    ...box.size(),
    padding: [12, 16, 0, 4],
    legend: { show: false },
    cursor: { drag: { x: false, y: false }, points: { show: false }, y: false },
    scales: {
      x: { time: false, range: () => [0, budget] },
      y: {
        range: (_u, lo, hi) => {
          if (!Number.isFinite(lo) || !Number.isFinite(hi)) return [0, 1];
          const pad = (hi - lo) * 0.08 || Math.abs(hi) * 0.08 || 0.05;
          return [lo - pad, hi + pad];
        },
      },
    },
    axes: [
      { ...AXIS_STYLE, values: (_u, ticks) => ticks.map((t) => (t == null ? '' : shortCount(t))), label: 'evaluations', labelSize: 18 },
      { ...AXIS_STYLE, size: 56, values: (_u, ticks) => ticks.map((t) => (t == null ? '' : String(+t.toFixed(3)))) },
    ],
    series: [
      {},
      {
        label: 'best so far',
        stroke: color,
        width: 2,
        fill: 'rgba(56, 189, 248, 0.10)',
        paths: uPlot.paths.stepped!({ align: 1 }),
        points: { show: false },
      },
    ],
  };
  // Hover read-out: the best fitness after the hovered number of evaluations.
  const tip = document.createElement('div');
  tip.className = 'chart-tip';
  tip.hidden = true;
  opts.hooks = {
    setCursor: [
      (u) => {
        const left = u.cursor.left ?? -1;
        const xs = u.data[0];
        if (left < 0 || xs.length === 0) {
          tip.hidden = true;
          return;
        }
        const x = Math.round(u.posToVal(left, 'x'));
        // The step function's value at x: the last change point at or before it.
        let i = -1;
        for (let k = 0; k < xs.length && xs[k]! <= x; k++) i = k;
        const y = i >= 0 ? ((u.data[1]?.[i] as number | null | undefined) ?? null) : null;
        if (y === null || x < 1 || x > (xs[xs.length - 1] as number)) {
          tip.hidden = true;
          return;
        }
        tip.textContent = `after ${x.toLocaleString('en-US')} evaluations: best ${y.toFixed(4)}`;
        tip.hidden = false;
        const flip = left > u.over.clientWidth / 2;
        tip.style.left = flip ? '' : `${left + 14}px`;
        tip.style.right = flip ? `${u.over.clientWidth - left + 14}px` : '';
      },
    ],
  };
  const plot = new uPlot(opts, [[], []], container);
  plot.over.append(tip);
  let lastLen = -1;
  let lastBudget = -1;

  return {
    update(values, b) {
      if (values.length === lastLen && b === lastBudget) return;
      lastLen = values.length;
      lastBudget = b;
      budget = Math.max(1, b);
      const { x, y } = stepPoints(values);
      plot.setData([x, y]);
    },
    clear() {
      lastLen = -1;
      plot.setData([[], []]);
    },
    destroy() {
      box.disconnect();
      plot.destroy();
    },
  };
}
