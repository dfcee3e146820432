/**
 * A behaviour archive's map as an SVG string (no DOM): one square per cell of the grid,
 * coloured by its elite's fitness (empty cells dark), the two descriptor axes with their
 * units, and a colour bar. The Atlas view shows it live (its cells carry `data-cell`, so
 * hover and click find them), and the CLI writes it for every mapped run.
 */
import type { ArchiveElite, Grid, GridAxis } from '../config/archive';
import { CATALOGUE } from '../generated/catalogue';
import { escapeXml, niceTicks, SVG_DARK, SVG_FONT, type SvgTheme } from '../plot/svg';

export interface AtlasMapOptions {
  width?: number;
  height?: number;
  title?: string;
  subtitle?: string;
  /** Outlined as selected. */
  selected?: number | null;
  theme?: SvgTheme;
}

/** Viridis, sampled: from low (dark purple) to high (yellow) fitness. */
const RAMP = ['#440154', '#414487', '#2a788e', '#22a884', '#7ad151', '#fde725'];

/** The colour of `t` in [0, 1] on the ramp. */
export function rampColor(t: number): string {
  const x = Math.min(1, Math.max(0, Number.isFinite(t) ? t : 0)) * (RAMP.length - 1);
  const i = Math.min(RAMP.length - 2, Math.floor(x));
  const u = x - i;
  const a = RAMP[i]!;
  const b = RAMP[i + 1]!;
  const ch = (s: string, k: number): number => Number.parseInt(s.slice(1 + 2 * k, 3 + 2 * k), 16);
  const mix = (k: number): string =>
    Math.round(ch(a, k) + (ch(b, k) - ch(a, k)) * u)
      .toString(16)
      .padStart(2, '0');
  return `#${mix(0)}${mix(1)}${mix(2)}`;
}

/** "airtime (s)" — an axis's descriptor with its unit. */
export function axisLabel(axis: Pick<GridAxis, 'descriptor'>): string {
  const d = CATALOGUE.descriptors.find((x) => x.id === axis.descriptor);
  const words: Record<string, string> = {
    airtime: 'airtime',
    distance: 'distance',
    peakHeight: 'peak height',
    contacts: 'touch-downs',
    rotation: 'rotation',
  };
  const name = words[axis.descriptor] ?? axis.descriptor;
  return d?.unit ? `${name} (${d.unit})` : name;
}

const r2 = (v: number): string => (Math.round(v * 100) / 100).toString();
const num = (v: number): string => String(Number(v.toPrecision(4))).replace('-', '−');

/** Where the grid sits in the SVG (for hit tests and tests). */
export interface AtlasLayout {
  left: number;
  top: number;
  cellW: number;
  cellH: number;
}

export function atlasLayout(grid: Grid, width: number, height: number, titled: boolean): AtlasLayout {
  const left = 64;
  const top = titled ? 64 : 14;
  const plotW = width - left - 92;
  const plotH = height - top - 52;
  return { left, top, cellW: plotW / grid.x.bins, cellH: plotH / grid.y.bins };
}

export function renderAtlasSvg(grid: Grid, elites: Iterable<ArchiveElite>, options: AtlasMapOptions = {}): string {
  const width = options.width ?? 720;
  const height = options.height ?? 540;
  const theme = options.theme ?? SVG_DARK;
  const titled = Boolean(options.title);
  const { left, top, cellW, cellH } = atlasLayout(grid, width, height, titled);
  const plotW = cellW * grid.x.bins;
  const plotH = cellH * grid.y.bins;
  const list = [...elites];
  let lo = Infinity;
  let hi = -Infinity;
  for (const e of list) {
    lo = Math.min(lo, e.fitness);
    hi = Math.max(hi, e.fitness);
  }
  const t = (f: number): number => (hi > lo ? (f - lo) / (hi - lo) : 1);
  const out: string[] = [
    `<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}" viewBox="0 0 ${width} ${height}" font-family="${escapeXml(SVG_FONT)}">`,
    `<rect width="${width}" height="${height}" fill="${theme.background}"/>`,
  ];
  if (options.title)
    out.push(`<text x="${left}" y="28" font-size="17" font-weight="600" fill="${theme.text}">${escapeXml(options.title)}</text>`);
  if (options.subtitle) out.push(`<text x="${left}" y="48" font-size="12" fill="${theme.muted}">${escapeXml(options.subtitle)}</text>`);
  // Empty cells first (one rectangle), then the elites.
  out.push(`<rect x="${r2(left)}" y="${r2(top)}" width="${r2(plotW)}" height="${r2(plotH)}" fill="#0b1220" stroke="${theme.axis}"/>`);
  out.push('<g class="cells">');
  for (const e of list) {
    const bx = e.cell % grid.x.bins;
    const by = Math.floor(e.cell / grid.x.bins);
    // Row 0 (the lowest values) at the bottom.
    const x = left + bx * cellW;
    const y = top + (grid.y.bins - 1 - by) * cellH;
    out.push(
      `<rect data-cell="${e.cell}" x="${r2(x + 0.5)}" y="${r2(y + 0.5)}" width="${r2(Math.max(0.5, cellW - 1))}" height="${r2(Math.max(0.5, cellH - 1))}" fill="${rampColor(t(e.fitness))}"/>`,
    );
  }
  out.push('</g>');
  if (options.selected !== undefined && options.selected !== null) {
    const bx = options.selected % grid.x.bins;
    const by = Math.floor(options.selected / grid.x.bins);
    out.push(
      `<rect class="selected" x="${r2(left + bx * cellW)}" y="${r2(top + (grid.y.bins - 1 - by) * cellH)}" width="${r2(cellW)}" height="${r2(cellH)}" fill="none" stroke="#f8fafc" stroke-width="2" pointer-events="none"/>`,
    );
  }
  // Axes: nice ticks over each descriptor's range.
  out.push(`<g font-size="11" fill="${theme.muted}">`);
  const span = (a: GridAxis): number => a.max - a.min;
  for (const v of niceTicks(grid.x.min, grid.x.max, 6)) {
    const x = left + ((v - grid.x.min) / span(grid.x)) * plotW;
    out.push(`<line x1="${r2(x)}" y1="${r2(top + plotH)}" x2="${r2(x)}" y2="${r2(top + plotH + 4)}" stroke="${theme.axis}"/>`);
    out.push(`<text x="${r2(x)}" y="${r2(top + plotH + 17)}" text-anchor="middle">${num(v)}</text>`);
  }
  for (const v of niceTicks(grid.y.min, grid.y.max, 6)) {
    const y = top + plotH - ((v - grid.y.min) / span(grid.y)) * plotH;
    out.push(`<line x1="${r2(left - 4)}" y1="${r2(y)}" x2="${r2(left)}" y2="${r2(y)}" stroke="${theme.axis}"/>`);
    out.push(`<text x="${r2(left - 7)}" y="${r2(y + 4)}" text-anchor="end">${num(v)}</text>`);
  }
  out.push('</g>');
  out.push(
    `<text x="${r2(left + plotW / 2)}" y="${r2(top + plotH + 38)}" text-anchor="middle" font-size="12" fill="${theme.text}">${escapeXml(axisLabel(grid.x))}</text>`,
  );
  out.push(
    `<text transform="translate(16 ${r2(top + plotH / 2)}) rotate(-90)" text-anchor="middle" font-size="12" fill="${theme.text}">${escapeXml(axisLabel(grid.y))}</text>`,
  );
  // Colour bar.
  const barX = left + plotW + 22;
  out.push('<defs><linearGradient id="atlas-ramp" x1="0" y1="1" x2="0" y2="0">');
  RAMP.forEach((c, i) => {
    out.push(`<stop offset="${r2(i / (RAMP.length - 1))}" stop-color="${c}"/>`);
  });
  out.push('</linearGradient></defs>');
  out.push(`<rect x="${r2(barX)}" y="${r2(top)}" width="14" height="${r2(plotH)}" fill="url(#atlas-ramp)" stroke="${theme.axis}"/>`);
  out.push(`<g font-size="11" fill="${theme.muted}">`);
  if (list.length > 0) {
    out.push(`<text x="${r2(barX + 20)}" y="${r2(top + 10)}">${num(hi)}</text>`);
    out.push(`<text x="${r2(barX + 20)}" y="${r2(top + plotH)}">${num(lo)}</text>`);
  }
  out.push(`<text transform="translate(${r2(barX + 46)} ${r2(top + plotH / 2)}) rotate(90)" text-anchor="middle">fitness</text>`);
  out.push('</g></svg>');
  return out.join('\n');
}
