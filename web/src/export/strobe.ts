/**
 * The strobe picture, as motion papers print it: the figure's poses every k ms overlaid on
 * one image, older poses fainter, with the path of the centre of mass, the ground with
 * metre marks and a caption. SVG (a PNG is this SVG rasterised).
 */
import { motionExtent, type Motion } from './motion';
import { escapeXml, fmt, type Picture, poseSvg } from './svg-figure';

/** Pose intervals the strobe accepts (ms). */
export const EVERY_RANGE = [10, 5000] as const;
/** At most this many poses on one picture. */
export const MAX_POSES = 400;

export interface StrobeOptions {
  /** Pixels per metre (default: 160, less if the picture would be wider than 1,600 px). */
  scale?: number;
  /** The interval between poses (ms), for the caption. */
  everyMs: number;
  /** The centre of mass's path over the range (x, y interleaved, m). */
  path: ArrayLike<number>;
}

/** The strobe and the transform it was drawn with: px = (x − x0)·scale, py = (y1 − y)·scale (y down). */
export interface StrobePicture extends Picture {
  view: { scale: number; x0: number; y1: number };
}

const MARGIN = 0.3;
const CAPTION = 34;
const MIN_WIDTH = 760;

export function writeStrobe(m: Motion, o: StrobeOptions): StrobePicture {
  const e = motionExtent(m);
  for (let i = 0; i + 1 < o.path.length; i += 2) {
    e.minX = Math.min(e.minX, o.path[i]!);
    e.maxX = Math.max(e.maxX, o.path[i]!);
    e.maxY = Math.max(e.maxY, o.path[i + 1]!);
  }
  const spanX = e.maxX - e.minX + 2 * MARGIN;
  const spanY = e.maxY - e.minY + 2 * MARGIN;
  const s = o.scale ?? Math.min(240, 1600 / spanX, 900 / spanY);
  // At least MIN_WIDTH wide (room for the caption), the motion centred.
  const widen = Math.max(0, MIN_WIDTH / s - spanX) / 2;
  e.minX -= widen;
  const width = Math.ceil((spanX + 2 * widen) * s);
  const plot = Math.ceil(spanY * s);
  const height = plot + CAPTION;
  const x0 = e.minX - MARGIN;
  const y1 = e.maxY + MARGIN;
  const map = (x: number, y: number): [number, number] => [(x - x0) * s, (y1 - y) * s];
  const [, gy] = map(0, 0);
  const parts: string[] = [
    `<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}" viewBox="0 0 ${width} ${height}" font-family="DejaVu Sans, Helvetica, Arial, sans-serif">`,
    `<title>${escapeXml(`${m.name}: strobe, every ${o.everyMs} ms`)}</title>`,
    `<rect width="${width}" height="${height}" fill="#ffffff"/>`,
    `<rect x="0" y="${fmt(gy)}" width="${width}" height="${fmt(Math.max(0, plot - gy))}" fill="#eef2f7"/>`,
    `<line x1="0" y1="${fmt(gy)}" x2="${width}" y2="${fmt(gy)}" stroke="#64748b" stroke-width="2"/>`,
  ];
  const step = s < 40 ? 5 : 1;
  for (let x = Math.ceil(x0 / step) * step; x <= x0 + width / s; x += step) {
    const [px] = map(x, 0);
    parts.push(
      `<line x1="${fmt(px)}" y1="${fmt(gy)}" x2="${fmt(px)}" y2="${fmt(gy + 6)}" stroke="#64748b" stroke-width="2"/>`,
      `<text x="${fmt(px)}" y="${fmt(gy + 18)}" font-size="11" fill="#64748b" text-anchor="middle">${x.toFixed(0).replace('-', '−')} m</text>`,
    );
  }
  const n = m.times.length;
  const rodWidth = Math.max(2, Math.min(8, 0.035 * s));
  m.nodes.forEach((nodes, k) => {
    const u = n > 1 ? k / (n - 1) : 1;
    parts.push(
      poseSvg(
        m.rig,
        nodes,
        map,
        { rod: '#1d4ed8', outline: '#ffffff', node: '#0f172a', rodWidth, nodeRadius: rodWidth * 0.55, opacity: 0.12 + 0.88 * u ** 1.5 },
        undefined,
      ),
    );
  });
  if (o.path.length >= 4) {
    const pts: string[] = [];
    for (let i = 0; i + 1 < o.path.length; i += 2) {
      const [px, py] = map(o.path[i]!, o.path[i + 1]!);
      pts.push(`${fmt(px)},${fmt(py)}`);
    }
    parts.push(`<polyline points="${pts.join(' ')}" fill="none" stroke="#f97316" stroke-width="2.5" stroke-linejoin="round"/>`);
  }
  for (const c of m.com) {
    const [px, py] = map(c[0]!, c[1]!);
    parts.push(`<circle cx="${fmt(px)}" cy="${fmt(py)}" r="3" fill="#f97316" stroke="#ffffff" stroke-width="1"/>`);
  }
  const caption = `${m.name} · t = ${m.from.toFixed(2)}–${m.times.at(-1)!.toFixed(2)} s · a pose every ${o.everyMs} ms, older ones fainter · orange: the centre of mass${m.valid ? '' : ' · the simulation turned invalid'}`;
  parts.push(`<text x="12" y="${plot + 22}" font-size="13" fill="#334155">${escapeXml(caption)}</text>`, '</svg>');
  return { svg: parts.join('\n'), width, height, view: { scale: s, x0, y1 } };
}
