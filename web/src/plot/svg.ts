/**
 * The comparison as SVG text: the mean best-so-far chart with its confidence bands, and
 * the final-fitness box plot. The page shows the box plot with it, and "Export SVG" /
 * "Export PNG" save these drawings. Pure (strings in, strings out).
 */
import type { MeanCurves, PresetSummary } from '../app/summary';
import { presetColor } from './colors';

export const SVG_FONT = "ui-sans-serif, system-ui, -apple-system, 'Segoe UI', Roboto, Arial, sans-serif";

export interface SvgTheme {
  background: string;
  text: string;
  muted: string;
  grid: string;
  axis: string;
}

export const SVG_DARK: SvgTheme = {
  background: '#111827',
  text: '#e2e8f0',
  muted: '#8b9ab1',
  grid: 'rgba(148,163,184,0.14)',
  axis: '#475569',
};

export const escapeXml = (s: string): string =>
  s.replace(/[<>&"']/g, (c) => ({ '<': '&lt;', '>': '&gt;', '&': '&amp;', '"': '&quot;', "'": '&#39;' })[c]!);

const f = (v: number): string => (Math.round(v * 100) / 100).toString();

/** "Nice" linear ticks covering [lo, hi]: steps of 1, 2 or 5 × 10ⁿ. */
export function niceTicks(lo: number, hi: number, target = 6): number[] {
  if (!Number.isFinite(lo) || !Number.isFinite(hi)) return [];
  if (hi <= lo) return [lo];
  const raw = (hi - lo) / Math.max(1, target);
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= raw) ?? 10 * mag;
  const out: number[] = [];
  for (let k = Math.ceil(lo / step - 1e-9); k * step <= hi + step * 1e-9; k++) out.push(Number((k * step).toPrecision(12)));
  return out;
}

/** Powers of ten within [lo, hi] (lo ≥ 1). */
export function logTicks(lo: number, hi: number): number[] {
  const out: number[] = [];
  for (let e = Math.floor(Math.log10(Math.max(lo, 1))); 10 ** e <= hi * (1 + 1e-9); e++) {
    const v = 10 ** e;
    if (v >= lo * (1 - 1e-9)) out.push(v);
  }
  return out;
}

/** 40000 → "40k", 1500 → "1.5k", 2_000_000 → "2M". */
export function shortCount(v: number): string {
  if (Math.abs(v) >= 1e6) return `${+(v / 1e6).toFixed(1)}M`;
  if (Math.abs(v) >= 1e3) return `${+(v / 1e3).toFixed(1)}k`;
  return `${+v.toFixed(2)}`;
}

/** Range of the finite values, padded by 5%; [0, 1] when there are none. */
function yRange(values: Iterable<number | null>): [number, number] {
  let lo = Infinity;
  let hi = -Infinity;
  for (const v of values) {
    if (v === null || !Number.isFinite(v)) continue;
    lo = Math.min(lo, v);
    hi = Math.max(hi, v);
  }
  if (!Number.isFinite(lo)) return [0, 1];
  const pad = (hi - lo) * 0.05 || Math.abs(hi) * 0.05 || 0.05;
  return [lo - pad, hi + pad];
}

export interface LineChartOptions {
  width?: number;
  height?: number;
  logX?: boolean;
  hidden?: readonly string[];
  title?: string;
  theme?: SvgTheme;
  /** Draw as a standalone document (xml header, background) or a fragment at (0, 0). */
  standalone?: boolean;
}

/** The mean best-so-far chart (bands, lines, axes, legend) as SVG. */
export function meanChartSvg(data: MeanCurves, options: LineChartOptions = {}): string {
  const W = options.width ?? 900;
  const H = options.height ?? 420;
  const t = options.theme ?? SVG_DARK;
  const hidden = new Set(options.hidden ?? []);
  const curves = data.curves.filter((c) => !hidden.has(c.preset));
  const legendW = 130;
  const m = { l: 62, r: legendW + 16, t: options.title ? 34 : 14, b: 44 };
  const pw = W - m.l - m.r;
  const ph = H - m.t - m.b;
  const xs = data.x;
  const x0 = xs[0] ?? 1;
  const x1 = xs[xs.length - 1] ?? 1;
  const logX = !!options.logX && x1 > x0;
  const sx = (x: number): number =>
    m.l + (logX ? (Math.log(x) - Math.log(x0)) / (Math.log(x1) - Math.log(x0) || 1) : (x - (logX ? x0 : 0)) / (x1 || 1)) * pw;
  // The range of the means; bands (wide with few runs) are clipped to the plot.
  const [ylo, yhi] = yRange(curves.flatMap((c) => c.mean));
  const sy = (y: number): number => m.t + ph - ((y - ylo) / (yhi - ylo || 1)) * ph;

  const parts: string[] = [];
  if (options.title) {
    parts.push(`<text x="${m.l}" y="20" fill="${t.text}" font-size="14" font-weight="600">${escapeXml(options.title)}</text>`);
  }
  // Grid and axes.
  for (const v of niceTicks(ylo, yhi, 6)) {
    const y = sy(v);
    parts.push(`<line x1="${m.l}" x2="${m.l + pw}" y1="${f(y)}" y2="${f(y)}" stroke="${t.grid}"/>`);
    parts.push(`<text x="${m.l - 8}" y="${f(y + 4)}" fill="${t.muted}" font-size="11" text-anchor="end">${+v.toFixed(3)}</text>`);
  }
  const xt = logX ? logTicks(x0, x1) : niceTicks(0, x1, 8).filter((v) => v >= x0 || v === 0);
  for (const v of xt) {
    const x = sx(Math.max(v, logX ? x0 : 0));
    parts.push(`<line x1="${f(x)}" x2="${f(x)}" y1="${m.t}" y2="${m.t + ph}" stroke="${t.grid}"/>`);
    parts.push(`<text x="${f(x)}" y="${m.t + ph + 16}" fill="${t.muted}" font-size="11" text-anchor="middle">${shortCount(v)}</text>`);
  }
  parts.push(`<rect x="${m.l}" y="${m.t}" width="${pw}" height="${ph}" fill="none" stroke="${t.axis}"/>`);
  parts.push(
    `<text x="${m.l + pw / 2}" y="${H - 8}" fill="${t.muted}" font-size="12" text-anchor="middle">evaluations${logX ? ' (log scale)' : ''}</text>`,
    `<text transform="translate(14 ${m.t + ph / 2}) rotate(-90)" fill="${t.muted}" font-size="12" text-anchor="middle">mean best-so-far fitness</text>`,
  );
  parts.push(`<clipPath id="plot-area"><rect x="${m.l}" y="${m.t}" width="${pw}" height="${ph}"/></clipPath>`);
  // Bands, then lines (so no band covers a line).
  const path = (ys: (number | null)[]): string[] => {
    const segs: string[] = [];
    let cur = '';
    ys.forEach((y, i) => {
      if (y === null) {
        if (cur) segs.push(cur);
        cur = '';
        return;
      }
      cur += `${cur ? 'L' : 'M'}${f(sx(xs[i]!))},${f(sy(y))}`;
    });
    if (cur) segs.push(cur);
    return segs;
  };
  // Bands only while few lines are drawn (as on the page): many overlapping bands read as fog.
  for (const c of curves.length <= 6 ? curves : []) {
    const color = presetColor(c.preset);
    let d = '';
    const idx = c.lo.map((v, i) => (v === null || c.hi[i] === null ? -1 : i)).filter((i) => i >= 0);
    if (idx.length > 1) {
      d = idx.map((i, k) => `${k ? 'L' : 'M'}${f(sx(xs[i]!))},${f(sy(c.hi[i]!))}`).join('');
      d += `${[...idx]
        .reverse()
        .map((i) => `L${f(sx(xs[i]!))},${f(sy(c.lo[i]!))}`)
        .join('')}Z`;
      parts.push(`<path d="${d}" fill="${color}" fill-opacity="0.13" stroke="none" clip-path="url(#plot-area)"/>`);
    }
  }
  for (const c of curves) {
    const color = presetColor(c.preset);
    for (const seg of path(c.mean)) {
      parts.push(`<path d="${seg}" fill="none" stroke="${color}" stroke-width="1.8" stroke-linejoin="round" clip-path="url(#plot-area)"/>`);
    }
  }
  // Legend, best final mean first.
  const order = [...curves].sort((a, b) => (last(b.mean) ?? -Infinity) - (last(a.mean) ?? -Infinity));
  const lx = W - legendW;
  const rowH = Math.min(18, (ph + 10) / Math.max(order.length, 1));
  order.forEach((c, i) => {
    const y = m.t + 6 + i * rowH;
    parts.push(
      `<line x1="${lx}" x2="${lx + 16}" y1="${f(y)}" y2="${f(y)}" stroke="${presetColor(c.preset)}" stroke-width="3"/>`,
      `<text x="${lx + 22}" y="${f(y + 4)}" fill="${t.text}" font-size="${rowH < 14 ? 10 : 11}">${escapeXml(c.preset)}</text>`,
    );
  });
  return wrap(parts, W, H, t, options.standalone ?? true);
}

const last = (xs: (number | null)[]): number | null => {
  for (let i = xs.length - 1; i >= 0; i--) if (xs[i] !== null) return xs[i]!;
  return null;
};

export interface BoxPlotOptions {
  width?: number;
  /** Height of one row. */
  rowHeight?: number;
  theme?: SvgTheme;
  standalone?: boolean;
  title?: string;
}

/** One horizontal box per preset (best first, as given): whiskers min–max, box q1–q3, median line, mean dot, runs as ticks. */
export function boxPlotSvg(summaries: PresetSummary[], options: BoxPlotOptions = {}): string {
  const W = options.width ?? 560;
  const rowH = options.rowHeight ?? 22;
  const t = options.theme ?? SVG_DARK;
  const m = { l: 70, r: 16, t: options.title ? 34 : 8, b: 36 };
  const H = m.t + m.b + Math.max(1, summaries.length) * rowH;
  const pw = W - m.l - m.r;
  const [lo, hi] = yRange(summaries.flatMap((s) => [s.min, s.max]));
  const sx = (v: number): number => m.l + ((v - lo) / (hi - lo || 1)) * pw;
  const parts: string[] = [];
  if (options.title) {
    parts.push(`<text x="${m.l}" y="20" fill="${t.text}" font-size="14" font-weight="600">${escapeXml(options.title)}</text>`);
  }
  const bottom = m.t + summaries.length * rowH;
  for (const v of niceTicks(lo, hi, 6)) {
    const x = sx(v);
    parts.push(`<line x1="${f(x)}" x2="${f(x)}" y1="${m.t}" y2="${bottom}" stroke="${t.grid}"/>`);
    parts.push(`<text x="${f(x)}" y="${bottom + 15}" fill="${t.muted}" font-size="11" text-anchor="middle">${+v.toFixed(3)}</text>`);
  }
  parts.push(`<text x="${m.l + pw / 2}" y="${H - 6}" fill="${t.muted}" font-size="12" text-anchor="middle">final best fitness</text>`);
  summaries.forEach((s, i) => {
    const cy = m.t + i * rowH + rowH / 2;
    const color = presetColor(s.preset);
    parts.push(`<text x="${m.l - 8}" y="${f(cy + 4)}" fill="${t.text}" font-size="11" text-anchor="end">${escapeXml(s.preset)}</text>`);
    if (!Number.isFinite(s.min)) {
      parts.push(`<text x="${m.l + 4}" y="${f(cy + 4)}" fill="${t.muted}" font-size="11">no valid run</text>`);
      return;
    }
    const bh = rowH * 0.56;
    parts.push(
      `<line x1="${f(sx(s.min))}" x2="${f(sx(s.max))}" y1="${f(cy)}" y2="${f(cy)}" stroke="${color}" stroke-width="1.2"/>`,
      `<line x1="${f(sx(s.min))}" x2="${f(sx(s.min))}" y1="${f(cy - bh / 3)}" y2="${f(cy + bh / 3)}" stroke="${color}"/>`,
      `<line x1="${f(sx(s.max))}" x2="${f(sx(s.max))}" y1="${f(cy - bh / 3)}" y2="${f(cy + bh / 3)}" stroke="${color}"/>`,
      `<rect x="${f(sx(s.q1))}" y="${f(cy - bh / 2)}" width="${f(Math.max(1, sx(s.q3) - sx(s.q1)))}" height="${f(bh)}" fill="${color}" fill-opacity="0.28" stroke="${color}" rx="2"/>`,
      `<line x1="${f(sx(s.median))}" x2="${f(sx(s.median))}" y1="${f(cy - bh / 2)}" y2="${f(cy + bh / 2)}" stroke="${t.text}" stroke-width="2"/>`,
      `<circle cx="${f(sx(s.mean))}" cy="${f(cy)}" r="2.6" fill="${t.background}" stroke="${t.text}" stroke-width="1.4"><title>${escapeXml(
        `${s.preset}: mean ${s.mean.toFixed(4)}, median ${s.median.toFixed(4)}, ${s.finals.length} runs`,
      )}</title></circle>`,
    );
  });
  return wrap(parts, W, H, t, options.standalone ?? true);
}

function wrap(parts: string[], W: number, H: number, t: SvgTheme, standalone: boolean): string {
  const bg = standalone ? `<rect width="${W}" height="${H}" fill="${t.background}"/>` : '';
  return (
    `<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" viewBox="0 0 ${W} ${H}" font-family="${SVG_FONT}">` +
    bg +
    parts.join('') +
    '</svg>'
  );
}

/** The export figure: the chart above the box plot, in one SVG document. */
export function comparisonFigureSvg(
  curves: MeanCurves,
  summaries: PresetSummary[],
  options: { logX?: boolean; hidden?: readonly string[]; title: string; subtitle?: string },
): string {
  const W = 960;
  const chart = meanChartSvg(curves, { width: W, height: 460, logX: options.logX, hidden: options.hidden, standalone: false });
  const box = boxPlotSvg(summaries, { width: W, rowHeight: 20, standalone: false, title: 'Final fitness' });
  const chartH = 460;
  const boxH = Number(/height="(\d+(?:\.\d+)?)"/.exec(box)?.[1] ?? 300);
  const head = 56;
  const H = head + chartH + 16 + boxH;
  const t = SVG_DARK;
  return (
    `<?xml version="1.0" encoding="UTF-8"?>\n<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" viewBox="0 0 ${W} ${H}" font-family="${SVG_FONT}">` +
    `<rect width="${W}" height="${H}" fill="${t.background}"/>` +
    `<text x="24" y="28" fill="${t.text}" font-size="17" font-weight="600">${escapeXml(options.title)}</text>` +
    (options.subtitle ? `<text x="24" y="46" fill="${t.muted}" font-size="12">${escapeXml(options.subtitle)}</text>` : '') +
    `<g transform="translate(0 ${head})">${chart}</g>` +
    `<g transform="translate(0 ${head + chartH + 16})">${box}</g>` +
    '</svg>'
  );
}
