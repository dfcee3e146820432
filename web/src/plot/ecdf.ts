/**
 * The Compare view's fixed-target ECDF (uPlot): for each preset, the fraction of (run,
 * target) pairs reached after a number of evaluations, stepped, x logarithmic (as
 * IOHprofiler draws it).
 */
import uPlot from 'uplot';
import type { FixedTargetView } from '../app/summary';
import { presetColor } from './colors';
import { AXIS_STYLE } from './live';
import { shortCount } from './svg';
import { watchSize } from './watch-size';

export interface EcdfChart {
  update(view: FixedTargetView | null, hidden: readonly string[]): void;
  destroy(): void;
}

export function createEcdfChart(container: HTMLElement): EcdfChart {
  let plot: uPlot | null = null;
  const box = watchSize(container, { width: 240, height: 200 }, (s) => plot?.setSize(s));
  const stepped = uPlot.paths.stepped?.({ align: 1 });
  return {
    update(view, hidden) {
      plot?.destroy();
      plot = null;
      container.replaceChildren();
      if (!view || view.targets.length === 0 || view.ecdf.length === 0) return;
      const series: uPlot.Series[] = [{}];
      for (const s of view.ecdf) {
        series.push({
          label: s.preset,
          stroke: presetColor(s.preset),
          width: 1.8,
          paths: stepped,
          points: { show: false },
          show: !hidden.includes(s.preset),
        });
      }
      const opts: uPlot.Options = {
        ...box.size(),
        padding: [12, 16, 0, 4],
        legend: { show: false },
        cursor: { points: { show: false }, y: false },
        scales: { x: { time: false, distr: 3, log: 10 }, y: { range: [0, 1] } },
        axes: [
          {
            ...AXIS_STYLE,
            values: (_u, ticks) => ticks.map((t) => (t == null ? '' : shortCount(t))),
            label: 'evaluations (log)',
            labelSize: 18,
          },
          { ...AXIS_STYLE, size: 48, values: (_u, ticks) => ticks.map((t) => (t == null ? '' : t.toFixed(1))) },
        ],
        series,
      };
      plot = new uPlot(opts, [view.x, ...view.ecdf.map((s) => s.y)] as uPlot.AlignedData, container);
      container.dataset.series = String(view.ecdf.length);
    },
    destroy() {
      box.disconnect();
      plot?.destroy();
    },
  };
}
