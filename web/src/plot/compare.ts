/**
 * The Compare view's chart (uPlot): mean best-so-far against evaluations, one line per
 * preset with its 95% confidence band, linear or logarithmic x, series shown or hidden
 * from the legend.
 */
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import type { MeanCurves } from '../app/summary';
import { presetColor, withAlpha } from './colors';
import { AXIS_STYLE } from './live';
import { shortCount } from './svg';

/** Confidence bands are drawn while at most this many presets are shown. */
export const MAX_BANDS = 6;

export interface CompareChart {
  /** Draws `data`; rebuilds only when the data or the x scale changed. */
  update(data: MeanCurves | null, logX: boolean, hidden: readonly string[]): void;
  /** The chart's canvas (for PNG export), or null before the first draw. */
  canvas(): HTMLCanvasElement | null;
  destroy(): void;
}

export function createCompareChart(container: HTMLElement): CompareChart {
  let plot: uPlot | null = null;
  let lastData: MeanCurves | null = null;
  let lastLog = false;
  const size = (): { width: number; height: number } => ({
    width: Math.max(240, container.clientWidth),
    height: Math.max(220, container.clientHeight),
  });
  const ro = new ResizeObserver(() => plot?.setSize(size()));
  ro.observe(container);

  let tip: HTMLDivElement | null = null;
  /** The hover read-out: evaluations, then the shown presets' means there, best first. */
  const showTip = (u: uPlot, data: MeanCurves, hidden: Set<string>): void => {
    const idx = u.cursor.idx;
    if (!tip) return;
    if (idx === null || idx === undefined || u.cursor.left === undefined || u.cursor.left < 0) {
      tip.hidden = true;
      return;
    }
    const rows = data.curves
      .filter((c) => !hidden.has(c.preset) && c.mean[idx] !== null)
      .map((c) => ({ preset: c.preset, v: c.mean[idx]! }))
      .sort((a, b) => b.v - a.v);
    const shown = rows.slice(0, 8);
    tip.replaceChildren();
    const head = document.createElement('div');
    head.className = 'tip-head';
    head.textContent = `${(data.x[idx] ?? 0).toLocaleString('en-US')} evaluations`;
    tip.append(head);
    for (const r of shown) {
      const row = document.createElement('div');
      const sw = document.createElement('i');
      sw.className = 'sw';
      sw.style.background = presetColor(r.preset);
      row.append(sw, `${r.preset} `, Object.assign(document.createElement('b'), { textContent: r.v.toFixed(4) }));
      tip.append(row);
    }
    if (rows.length > shown.length) {
      const more = document.createElement('div');
      more.className = 'tip-more';
      more.textContent = `+ ${rows.length - shown.length} more`;
      tip.append(more);
    }
    tip.hidden = shown.length === 0;
    const left = u.cursor.left;
    const flip = left > u.over.clientWidth / 2;
    tip.style.left = flip ? '' : `${left + 14}px`;
    tip.style.right = flip ? `${u.over.clientWidth - left + 14}px` : '';
  };

  const build = (data: MeanCurves, logX: boolean, hidden: Set<string>): void => {
    plot?.destroy();
    container.replaceChildren();
    const series: uPlot.Series[] = [{}];
    const bands: uPlot.Band[] = [];
    const visible = data.curves.filter((c) => !hidden.has(c.preset)).length;
    const columns: (number | null)[][] = [];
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
      columns.push(c.mean, c.hi, c.lo);
    }
    const opts: uPlot.Options = {
      ...size(),
      padding: [12, 16, 0, 4],
      legend: { show: false },
      cursor: { drag: { x: true, y: false }, points: { show: false }, y: false },
      scales: {
        x: logX
          ? { time: false, distr: 3, log: 10, range: (_u, lo, hi) => [Math.max(1, lo), hi] }
          : { time: false, range: (_u, _lo, hi) => [0, hi] },
        // From the visible means only: with few runs a 95% band can be many times wider
        // than the spread of the means, and would flatten every line (it is clipped).
        y: { range: (u) => meanRange(u, data) },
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
    };
    opts.hooks = { setCursor: [(u) => showTip(u, data, hidden)] };
    plot = new uPlot(opts, [data.x, ...columns] as uPlot.AlignedData, container);
    tip = document.createElement('div');
    tip.className = 'chart-tip';
    tip.hidden = true;
    plot.over.append(tip);
    container.dataset.scale = logX ? 'log' : 'linear';
    container.dataset.series = String(data.curves.length);
    container.dataset.bands = String(visible <= MAX_BANDS);
  };

  let lastHidden = '';
  return {
    update(data, logX, hiddenList) {
      const hidden = new Set(hiddenList);
      if (!data || data.curves.length === 0) {
        if (plot) {
          plot.destroy();
          plot = null;
        }
        lastData = data;
        return;
      }
      const key = [...hidden].sort().join('|');
      if (data !== lastData || logX !== lastLog || key !== lastHidden || !plot) {
        build(data, logX, hidden);
        lastData = data;
        lastLog = logX;
        lastHidden = key;
      }
    },
    canvas: () => container.querySelector('canvas'),
    destroy() {
      ro.disconnect();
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
