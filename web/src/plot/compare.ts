/**
 * The Compare view's chart (uPlot): mean best-so-far against evaluations, one line per
 * preset with its 95% confidence band, linear or logarithmic x, series shown or hidden
 * from the legend; the cursor read-out beside the pointer.
 */
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import type { MeanCurves } from '../app/summary';
import { presetColor, withAlpha } from './colors';
import { AXIS_STYLE } from './live';
import { shortCount } from './svg';
import { watchSize } from './watch-size';

/** Confidence bands are drawn while at most this many presets are shown. */
export const MAX_BANDS = 6;

export interface CompareChart {
  /**
   * The static layer: draws `data`. A new plot when the lines, the hidden set or the x
   * scale changed; only new data (setData) when the results did; nothing otherwise.
   */
  update(data: MeanCurves | null, logX: boolean, hidden: readonly string[]): void;
  /** The interactive layer: the cursor read-out at `left` (px), or none. uPlot draws the cursor itself. */
  readout(nodes: readonly Node[] | null, left: number): void;
  /** The chart's canvas (for PNG export), or null before the first draw. */
  canvas(): HTMLCanvasElement | null;
  destroy(): void;
}

/** What the chart shows; {@link chartChange} compares two. */
export interface ChartInput {
  data: MeanCurves;
  logX: boolean;
  hidden: readonly string[];
}

/** How the chart goes from `prev` (null: no plot) to `next`: a new plot, new data only, or nothing. */
export function chartChange(prev: ChartInput | null, next: ChartInput): 'build' | 'data' | 'none' {
  const layout = (c: ChartInput): string =>
    JSON.stringify([c.data.curves.map((x) => x.preset), c.data.x.length, c.logX, [...new Set(c.hidden)].sort()]);
  if (!prev || layout(prev) !== layout(next)) return 'build';
  return prev.data === next.data ? 'none' : 'data';
}

/** The tip beside the cursor, on its right in the left half and on its left in the right half. */
export function tipPlacement(left: number, width: number): { left: string; right: string } {
  const flip = left > width / 2;
  return { left: flip ? '' : `${left + 14}px`, right: flip ? `${width - left + 14}px` : '' };
}

/** `onCursor` hears the x index under the pointer and its left offset (px), or nulls off the plot. */
export function createCompareChart(container: HTMLElement, onCursor: (index: number | null, left: number | null) => void): CompareChart {
  let plot: uPlot | null = null;
  let shown: ChartInput | null = null;
  let tip: HTMLDivElement | null = null;
  const box = watchSize(container, { width: 240, height: 220 }, (s) => plot?.setSize(s));

  const columns = (data: MeanCurves): uPlot.AlignedData =>
    [data.x, ...data.curves.flatMap((c) => [c.mean, c.hi, c.lo])] as uPlot.AlignedData;

  const build = ({ data, logX, hidden: hiddenList }: ChartInput): void => {
    plot?.destroy();
    container.replaceChildren();
    const hidden = new Set(hiddenList);
    const series: uPlot.Series[] = [{}];
    const bands: uPlot.Band[] = [];
    const visible = data.curves.filter((c) => !hidden.has(c.preset)).length;
    for (const c of data.curves) {
      const color = presetColor(c.preset);
      const show = !hidden.has(c.preset);
      const base = series.length;
      series.push(
        { label: c.preset, stroke: color, width: 1.8, show, points: { show: false }, spanGaps: false },
        { label: `${c.preset} high`, stroke: 'transparent', show, points: { show: false } },
        { label: `${c.preset} low`, stroke: 'transparent', show, points: { show: false } },
      );
      // Bands only while few lines are shown: twenty overlapping bands read as fog.
      if (visible <= MAX_BANDS) bands.push({ series: [base + 1, base + 2], fill: withAlpha(color, 0.1) });
    }
    const opts: uPlot.Options = {
      ...box.size(),
      padding: [12, 16, 0, 4],
      legend: { show: false },
      cursor: { drag: { x: true, y: false }, points: { show: false }, y: false },
      scales: {
        x: logX
          ? { time: false, distr: 3, log: 10, range: (_u, lo, hi) => [Math.max(1, lo), hi] }
          : { time: false, range: (_u, _lo, hi) => [0, hi] },
        // From the visible means only: with few runs a 95% band can be many times wider
        // than the spread of the means, and would flatten every line (it is clipped).
        y: { range: (u) => meanRange(u, shown?.data ?? data) },
      },
      axes: [
        {
          ...AXIS_STYLE,
          values: (_u, ticks) => ticks.map((t) => (t == null ? '' : shortCount(t))),
          label: logX ? 'evaluations (log)' : 'evaluations',
          labelSize: 18,
        },
        { ...AXIS_STYLE, size: 56, values: (_u, ticks) => ticks.map((t) => (t == null ? '' : String(+t.toFixed(3)))) },
      ],
      series,
      bands,
      // uPlot moves its cursor without redrawing the plot; the read-out follows through the state.
      hooks: { setCursor: [(u) => onCursor(u.cursor.idx ?? null, u.cursor.left ?? null)] },
    };
    plot = new uPlot(opts, columns(data), container);
    tip = document.createElement('div');
    tip.className = 'chart-tip';
    tip.hidden = true;
    plot.over.append(tip);
    container.dataset.scale = logX ? 'log' : 'linear';
    container.dataset.series = String(data.curves.length);
    container.dataset.bands = String(visible <= MAX_BANDS);
  };

  return {
    update(data, logX, hidden) {
      if (!data || data.curves.length === 0) {
        plot?.destroy();
        plot = null;
        tip = null;
        shown = null;
        return;
      }
      const next = { data, logX, hidden };
      const change = chartChange(shown, next);
      shown = next;
      // New results keep the plot: setData happens here only, when the data changed.
      if (change === 'build') build(next);
      else if (change === 'data') plot!.setData(columns(data));
    },
    readout(nodes, left) {
      if (!tip || !plot) return;
      if (!nodes) {
        tip.hidden = true;
        return;
      }
      tip.replaceChildren(...nodes);
      const place = tipPlacement(left, plot.over.clientWidth);
      tip.style.left = place.left;
      tip.style.right = place.right;
      tip.hidden = false;
    },
    canvas: () => container.querySelector('canvas'),
    destroy() {
      box.disconnect();
      plot?.destroy();
    },
  };
}

/** y range of the shown mean lines (every third series from 1), padded; bands may exceed it. */
function meanRange(u: uPlot, data: MeanCurves): [number, number] {
  let lo = Infinity;
  let hi = -Infinity;
  data.curves.forEach((c, i) => {
    if (u.series[1 + 3 * i]?.show === false) return;
    for (const v of c.mean) {
      if (v === null || !Number.isFinite(v)) continue;
      if (v < lo) lo = v;
      if (v > hi) hi = v;
    }
  });
  if (!Number.isFinite(lo)) return [0, 1];
  const pad = (hi - lo) * 0.08 || Math.abs(hi) * 0.05 || 0.05;
  return [lo - pad, hi + pad];
}
