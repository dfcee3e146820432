/**
 * The comparison figure as a standalone SVG string (the study's Figure 10 plus what the
 * study did not have): mean best-so-far fitness against evaluations with 95% confidence
 * bands, one line per algorithm preset, a legend, the final-fitness table (mean, sd,
 * median, min, max, invalid evaluations) and the pairwise Mann–Whitney U p-values, raw and
 * Holm-adjusted.
 *
 * Runtime-agnostic (a string, no DOM): the CLI writes it to comparison.svg and renders it
 * to PNG; the app can offer the same file as an export. Output is a pure function of the
 * input, so equal inputs give byte-identical files.
 */

import { presetColor } from '../plot/colors';
import type { Summary } from '../stats/index';

/** A preset's final-fitness statistics as the figure shows them. */
export type SeriesSummary = Omit<Summary, 'ci95'>;

export interface ComparisonSeries {
  preset: string;
  /** Evaluation counts of the checkpoints (x). */
  evaluations: number[];
  /** Mean best-so-far at each checkpoint, and its 95% confidence interval. */
  mean: number[];
  lo: number[];
  hi: number[];
  /** Final best fitness over the runs. */
  final: SeriesSummary;
  /** Invalid evaluations, all runs together. */
  invalid: number;
}

export interface ComparisonData {
  title: string;
  subtitle?: string;
  series: ComparisonSeries[];
  /** Two-sided Mann–Whitney p-values of the final fitness, `p[i][j]` for series i vs j. */
  pValues: number[][];
  /** The same adjusted for all pairs by Holm's method (below the diagonal; raw above it). */
  adjustedP: number[][];
}

/** 20 distinguishable colours (Tableau 20, dark shades first). */
/** A preset's colour in the report: the page's colour for it, darkened for white paper. */
const colorOf = (preset: string): string => presetColor(preset, { on: 'light' });

const esc = (s: string): string => s.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;').replace(/"/g, '&quot;');
const r2 = (v: number): string => (Math.round(v * 100) / 100).toString();

/** A number for a table cell: 4 significant digits, −∞ spelled out. */
export function formatValue(v: number): string {
  if (v === -Infinity) return '−∞';
  if (v === Infinity) return '∞';
  if (Number.isNaN(v)) return '–';
  const a = Math.abs(v);
  if (a !== 0 && (a >= 1e5 || a < 1e-3)) return v.toExponential(2);
  return Number(v.toPrecision(4)).toString();
}

/** A p-value for a cell: two digits, "<.001" below 0.001. */
export function formatP(p: number): string {
  if (!Number.isFinite(p)) return '–';
  if (p < 0.001) return '<.001';
  if (p >= 0.995) return '1';
  return p.toFixed(p < 0.01 ? 3 : 2).replace(/^0/, '');
}

/** Round tick values covering [lo, hi]. */
export function niceTicks(lo: number, hi: number, count = 6): number[] {
  if (!(hi > lo)) {
    const d = Math.abs(lo) || 1;
    return [lo - d, lo, lo + d];
  }
  const raw = (hi - lo) / count;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * mag).find((s) => s >= raw) ?? 10 * mag;
  const out: number[] = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Number(v.toPrecision(12)));
  return out;
}

export function renderComparisonSvg(data: ComparisonData): string {
  const series = data.series;
  const W = 1500;
  const chart = { x: 90, y: 80, w: 930, h: 520 };
  const rowH = 22;
  const tableTop = chart.y + chart.h + 90;
  const k = series.length;
  const cell = Math.max(24, Math.min(36, Math.floor(700 / Math.max(k, 1))));
  const matrixLeft = 760;
  const matrixTop = tableTop + 110;
  const H = Math.max(tableTop + 40 + (k + 1) * rowH + 60, matrixTop + k * cell + 80);
  const out: string[] = [];
  out.push(
    `<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" viewBox="0 0 ${W} ${H}" font-family="DejaVu Sans, Arial, Helvetica, sans-serif" font-size="13">`,
  );
  out.push(`<rect width="${W}" height="${H}" fill="#ffffff"/>`);
  out.push(`<text x="${chart.x}" y="32" font-size="20" font-weight="bold">${esc(data.title)}</text>`);
  if (data.subtitle) out.push(`<text x="${chart.x}" y="56" font-size="13" fill="#444">${esc(data.subtitle)}</text>`);

  // Scales.
  // y covers the means, and the bands only up to 15% of that range beyond (a wide band
  // of a few runs must not flatten every line; bands are clipped to the plot).
  let xMax = 1;
  const extent = (arrs: number[][]): [number, number] => {
    let lo = Infinity;
    let hi = -Infinity;
    for (const arr of arrs) {
      for (const v of arr) {
        if (Number.isFinite(v)) {
          lo = Math.min(lo, v);
          hi = Math.max(hi, v);
        }
      }
    }
    return [lo, hi];
  };
  for (const s of series) for (const e of s.evaluations) xMax = Math.max(xMax, e);
  let [yMin, yMax] = extent(series.map((s) => s.mean));
  const [bandLo, bandHi] = extent(series.flatMap((s) => [s.lo, s.hi]));
  if (!Number.isFinite(yMin)) {
    yMin = 0;
    yMax = 1;
  } else {
    const span = yMax - yMin || Math.abs(yMax) || 1;
    if (Number.isFinite(bandLo)) yMin = Math.max(bandLo, yMin - 0.15 * span);
    if (Number.isFinite(bandHi)) yMax = Math.min(bandHi, yMax + 0.15 * span);
  }
  const yTicks = niceTicks(yMin, yMax);
  const y0 = Math.min(yMin, yTicks[0]!);
  const y1 = Math.max(yMax, yTicks[yTicks.length - 1]!);
  const xTicks = niceTicks(0, xMax, 8).filter((t) => t >= 0 && t <= xMax);
  const sx = (e: number): number => chart.x + (e / xMax) * chart.w;
  const sy = (v: number): number => chart.y + chart.h - ((v - y0) / (y1 - y0 || 1)) * chart.h;

  // Axes and grid.
  out.push(`<g stroke="#e3e3e3" stroke-width="1">`);
  for (const t of yTicks) out.push(`<line x1="${chart.x}" x2="${chart.x + chart.w}" y1="${r2(sy(t))}" y2="${r2(sy(t))}"/>`);
  for (const t of xTicks) out.push(`<line x1="${r2(sx(t))}" x2="${r2(sx(t))}" y1="${chart.y}" y2="${chart.y + chart.h}"/>`);
  out.push(`</g>`);
  out.push(`<rect x="${chart.x}" y="${chart.y}" width="${chart.w}" height="${chart.h}" fill="none" stroke="#555"/>`);
  out.push(`<g font-size="12" fill="#333">`);
  for (const t of yTicks) {
    out.push(`<text x="${chart.x - 8}" y="${r2(sy(t) + 4)}" text-anchor="end">${esc(formatValue(t))}</text>`);
  }
  for (const t of xTicks) {
    out.push(`<text x="${r2(sx(t))}" y="${chart.y + chart.h + 18}" text-anchor="middle">${t.toLocaleString('en-US')}</text>`);
  }
  out.push(`</g>`);
  out.push(`<text x="${chart.x + chart.w / 2}" y="${chart.y + chart.h + 42}" text-anchor="middle">fitness evaluations</text>`);
  out.push(
    `<text transform="translate(${chart.x - 62} ${chart.y + chart.h / 2}) rotate(-90)" text-anchor="middle">best-so-far fitness (mean over runs, 95% CI band)</text>`,
  );

  // Bands, then lines, clipped to the plot.
  out.push(`<defs><clipPath id="plot"><rect x="${chart.x}" y="${chart.y}" width="${chart.w}" height="${chart.h}"/></clipPath></defs>`);
  out.push(`<g clip-path="url(#plot)">`);
  series.forEach((s) => {
    const color = colorOf(s.preset);
    const pts: string[] = [];
    const back: string[] = [];
    s.evaluations.forEach((e, j) => {
      const lo = s.lo[j]!;
      const hi = s.hi[j]!;
      if (Number.isFinite(lo) && Number.isFinite(hi)) {
        pts.push(`${r2(sx(e))},${r2(sy(hi))}`);
        back.push(`${r2(sx(e))},${r2(sy(lo))}`);
      }
    });
    if (pts.length > 1)
      out.push(`<polygon points="${[...pts, ...back.reverse()].join(' ')}" fill="${color}" fill-opacity="0.07" stroke="none"/>`);
  });
  series.forEach((s, i) => {
    const color = colorOf(s.preset);
    let d = '';
    let pen = false;
    s.evaluations.forEach((e, j) => {
      const v = s.mean[j]!;
      if (!Number.isFinite(v)) {
        pen = false;
        return;
      }
      d += `${pen ? 'L' : 'M'}${r2(sx(e))} ${r2(sy(v))}`;
      pen = true;
    });
    const dash = i >= 10 ? ' stroke-dasharray="7 3"' : '';
    if (d) out.push(`<path d="${d}" fill="none" stroke="${color}" stroke-width="1.8"${dash}/>`);
  });
  out.push(`</g>`);

  // Legend, ordered by final mean (best first), with the final mean.
  const order = series.map((_s, i) => i).sort((a, b) => series[b]!.final.mean - series[a]!.final.mean || a - b);
  const lx = chart.x + chart.w + 30;
  out.push(`<text x="${lx}" y="${chart.y - 8}" font-weight="bold">preset (final mean)</text>`);
  order.forEach((i, row) => {
    const s = series[i]!;
    const color = colorOf(s.preset);
    const y = chart.y + 14 + row * Math.min(26, chart.h / Math.max(k, 1));
    const dash = i >= 10 ? ' stroke-dasharray="7 3"' : '';
    out.push(`<line x1="${lx}" x2="${lx + 30}" y1="${r2(y - 4)}" y2="${r2(y - 4)}" stroke="${color}" stroke-width="3"${dash}/>`);
    out.push(`<text x="${lx + 38}" y="${r2(y)}">${esc(s.preset)}  <tspan fill="#555">${esc(formatValue(s.final.mean))}</tspan></text>`);
  });

  // Final-fitness table.
  const cols = ['preset', 'runs', 'mean', 'sd', 'median', 'min', 'max', 'invalid'];
  const colX = [40, 150, 210, 290, 370, 450, 530, 610];
  out.push(`<text x="40" y="${tableTop}" font-size="16" font-weight="bold">Final best fitness</text>`);
  out.push(`<g font-size="12">`);
  const headY = tableTop + 28;
  cols.forEach((c, j) => {
    out.push(`<text x="${colX[j]}" y="${headY}" font-weight="bold">${c}</text>`);
  });
  out.push(`<line x1="40" x2="690" y1="${headY + 6}" y2="${headY + 6}" stroke="#555"/>`);
  order.forEach((i, row) => {
    const s = series[i]!;
    const y = headY + (row + 1) * rowH;
    if (row % 2 === 1) out.push(`<rect x="36" y="${y - 15}" width="660" height="${rowH}" fill="#f4f4f4"/>`);
    const f = s.final;
    const cells = [
      s.preset,
      String(f.n),
      formatValue(f.mean),
      formatValue(f.sd),
      formatValue(f.median),
      formatValue(f.min),
      formatValue(f.max),
      String(s.invalid),
    ];
    cells.forEach((c, j) => {
      const color = j === 0 ? ` fill="${colorOf(series[i]!.preset)}" font-weight="bold"` : '';
      out.push(`<text x="${colX[j]}" y="${y}"${color}>${esc(c)}</text>`);
    });
  });
  out.push(`</g>`);

  // p-value matrix (rows and columns in legend order).
  out.push(
    `<text x="${matrixLeft - 100}" y="${tableTop}" font-size="16" font-weight="bold">Mann–Whitney U, two-sided p (final fitness): Holm-adjusted below the diagonal, raw above</text>`,
  );
  out.push(
    `<text x="${matrixLeft - 100}" y="${tableTop + 20}" font-size="11" fill="#444">green: row better than column (higher median), red: worse; shaded when p &lt; 0.05, darker when p &lt; 0.01</text>`,
  );
  out.push(`<g font-size="${cell >= 30 ? 10 : 9}">`);
  order.forEach((j, c) => {
    const x = matrixLeft + c * cell + cell / 2;
    out.push(`<text transform="translate(${r2(x + 3)} ${matrixTop - 6}) rotate(-55)" font-size="11">${esc(series[j]!.preset)}</text>`);
  });
  order.forEach((i, r) => {
    const y = matrixTop + r * cell;
    out.push(`<text x="${matrixLeft - 8}" y="${r2(y + cell / 2 + 4)}" text-anchor="end" font-size="11">${esc(series[i]!.preset)}</text>`);
    order.forEach((j, c) => {
      const x = matrixLeft + c * cell;
      let fill = '#ffffff';
      let text = '';
      if (i === j) fill = '#dddddd';
      else {
        const p = (c < r ? data.adjustedP : data.pValues)[i]?.[j] ?? NaN;
        text = formatP(p);
        const better = series[i]!.final.median > series[j]!.final.median;
        if (p < 0.01) fill = better ? '#74c476' : '#fb6a4a';
        else if (p < 0.05) fill = better ? '#c7e9c0' : '#fcbba1';
      }
      out.push(`<rect x="${x}" y="${y}" width="${cell}" height="${cell}" fill="${fill}" stroke="#bbbbbb" stroke-width="0.5"/>`);
      if (text) out.push(`<text x="${r2(x + cell / 2)}" y="${r2(y + cell / 2 + 3)}" text-anchor="middle">${esc(text)}</text>`);
    });
  });
  out.push(`</g>`);
  out.push(`</svg>`);
  return `${out.join('\n')}\n`;
}
