/**
 * The fixed-target ECDF as IOHprofiler draws it, as an SVG string (no DOM): for each preset,
 * the fraction of (run, target) pairs whose target was reached after a number of
 * evaluations, log-scaled. The CLI writes it (`report-tables --ecdf FILE`); the app offers
 * the same figure as a download.
 */
import { presetColor } from '../plot/colors';
import { shortCount } from '../plot/svg';

export interface EcdfData {
  title: string;
  subtitle?: string;
  /** Evaluation counts, ascending, from 1. */
  x: number[];
  series: { preset: string; y: number[] }[];
}

const esc = (s: string): string => s.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;');
const r2 = (v: number): string => (Math.round(v * 100) / 100).toString();

export function renderEcdfSvg(data: EcdfData): string {
  const width = 960;
  const height = 540;
  const left = 70;
  const top = data.subtitle ? 76 : 56;
  const right = 200;
  const bottom = 56;
  const w = width - left - right;
  const h = height - top - bottom;
  const xMax = Math.max(10, data.x[data.x.length - 1] ?? 10);
  const sx = (v: number): number => left + (Math.log10(Math.max(1, v)) / Math.log10(xMax)) * w;
  const sy = (v: number): number => top + (1 - v) * h;
  const out: string[] = [
    `<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}" viewBox="0 0 ${width} ${height}" font-family="Helvetica, Arial, sans-serif">`,
    `<rect width="${width}" height="${height}" fill="#ffffff"/>`,
    `<text x="${left}" y="30" font-size="18" font-weight="bold">${esc(data.title)}</text>`,
  ];
  if (data.subtitle) out.push(`<text x="${left}" y="52" font-size="13" fill="#444">${esc(data.subtitle)}</text>`);
  // Grid and axes: decades on x, tenths on y.
  out.push(`<g font-size="12" fill="#333" stroke-width="1">`);
  for (let d = 1; d <= xMax * 1.0001; d *= 10) {
    const x = sx(d);
    out.push(`<line x1="${r2(x)}" y1="${top}" x2="${r2(x)}" y2="${top + h}" stroke="#e5e5e5"/>`);
    out.push(`<text x="${r2(x)}" y="${top + h + 18}" text-anchor="middle">${shortCount(d)}</text>`);
  }
  for (let k = 0; k <= 10; k += 2) {
    const y = sy(k / 10);
    out.push(`<line x1="${left}" y1="${r2(y)}" x2="${left + w}" y2="${r2(y)}" stroke="#e5e5e5"/>`);
    out.push(`<text x="${left - 8}" y="${r2(y + 4)}" text-anchor="end">${(k / 10).toFixed(1)}</text>`);
  }
  out.push(`<rect x="${left}" y="${top}" width="${w}" height="${h}" fill="none" stroke="#999"/>`);
  out.push(`<text x="${left + w / 2}" y="${height - 14}" text-anchor="middle" font-size="13">evaluations (log)</text>`);
  out.push(
    `<text transform="translate(18 ${top + h / 2}) rotate(-90)" text-anchor="middle" font-size="13">fraction of (run, target) pairs reached</text>`,
  );
  out.push(`</g>`);
  // One stepped line per preset, legend ordered by the area under the curve (best first).
  const area = (y: number[]): number => y.reduce((s, v) => s + v, 0);
  const ordered = [...data.series].sort((a, b) => area(b.y) - area(a.y));
  for (const s of ordered) {
    // Only where the fraction changes (and at the end): a step function.
    let d = '';
    s.y.forEach((v, i) => {
      const x = sx(data.x[i]!);
      if (i === 0) d = `M${r2(x)} ${r2(sy(v))}`;
      else if (v !== s.y[i - 1] || i === s.y.length - 1) d += `H${r2(x)}V${r2(sy(v))}`;
    });
    out.push(`<path d="${d}" fill="none" stroke="${presetColor(s.preset, { on: 'light' })}" stroke-width="2"/>`);
  }
  out.push(`<g font-size="12">`);
  ordered.forEach((s, i) => {
    const y = top + 8 + i * 18;
    out.push(`<rect x="${left + w + 16}" y="${y - 9}" width="14" height="4" fill="${presetColor(s.preset, { on: 'light' })}"/>`);
    out.push(`<text x="${left + w + 36}" y="${y - 3}">${esc(s.preset)} (${(s.y[s.y.length - 1] ?? 0).toFixed(2)})</text>`);
  });
  out.push(`</g>`, `</svg>`);
  return `${out.join('\n')}\n`;
}
