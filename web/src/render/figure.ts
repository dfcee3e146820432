/** Drawing a figure and the ground on a 2D canvas. */
import type { FigureGeometry } from '../workers/protocol';
import { toScreen, toWorld, type Camera } from './camera';

export interface SceneTheme {
  background: string;
  grid: string;
  ground: string;
  groundFill: string;
  rod: string;
  rodOutline: string;
  node: string;
  nodeOutline: string;
  /** A node pressing on the ground. */
  contact: string;
  /** A must-not-touch node (a head). */
  noTouch: string;
  com: string;
  trail: string;
  label: string;
}

export const DARK_THEME: SceneTheme = {
  background: '#0f1522',
  grid: 'rgba(148, 163, 184, 0.08)',
  ground: '#64748b',
  groundFill: 'rgba(100, 116, 139, 0.14)',
  rod: '#38bdf8',
  rodOutline: '#0c4a6e',
  node: '#f8fafc',
  nodeOutline: '#0f1522',
  contact: '#fbbf24',
  noTouch: '#f472b6',
  com: '#f97316',
  trail: 'rgba(249, 115, 22, 0.55)',
  label: 'rgba(148, 163, 184, 0.55)',
};

/** Sizes the canvas backing store to its CSS size × devicePixelRatio; returns the CSS size. */
export function fitCanvas(canvas: HTMLCanvasElement, dpr: number): { width: number; height: number } {
  const rect = canvas.getBoundingClientRect();
  const width = Math.max(1, Math.round(rect.width));
  const height = Math.max(1, Math.round(rect.height));
  const w = Math.round(width * dpr);
  const h = Math.round(height * dpr);
  if (canvas.width !== w || canvas.height !== h) {
    canvas.width = w;
    canvas.height = h;
  }
  return { width, height };
}

/** Background, a 0.5 m grid and the ground (y = 0, with hatching below). */
export function drawBackdrop(
  ctx: CanvasRenderingContext2D,
  cam: Camera,
  width: number,
  height: number,
  theme: SceneTheme = DARK_THEME,
): void {
  ctx.fillStyle = theme.background;
  ctx.fillRect(0, 0, width, height);

  const [x0, y1] = toWorld(cam, 0, 0);
  const [x1, y0] = toWorld(cam, width, height);
  const step = 0.5;
  ctx.strokeStyle = theme.grid;
  ctx.lineWidth = 1;
  ctx.beginPath();
  for (let x = Math.ceil(x0 / step) * step; x <= x1; x += step) {
    const [px] = toScreen(cam, x, 0);
    ctx.moveTo(Math.round(px) + 0.5, 0);
    ctx.lineTo(Math.round(px) + 0.5, height);
  }
  for (let y = Math.ceil(y0 / step) * step; y <= y1; y += step) {
    const [, py] = toScreen(cam, 0, y);
    ctx.moveTo(0, Math.round(py) + 0.5);
    ctx.lineTo(width, Math.round(py) + 0.5);
  }
  ctx.stroke();

  const [, gy] = toScreen(cam, 0, 0);
  ctx.fillStyle = theme.groundFill;
  ctx.fillRect(0, gy, width, height - gy);
  ctx.strokeStyle = theme.ground;
  ctx.lineWidth = 1;
  ctx.beginPath();
  for (let px = -height; px < width; px += 14) {
    ctx.moveTo(px, height);
    ctx.lineTo(px + (height - gy), gy);
  }
  ctx.globalAlpha = 0.25;
  ctx.stroke();
  ctx.globalAlpha = 1;
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.moveTo(0, gy);
  ctx.lineTo(width, gy);
  ctx.stroke();
}

/** Distance marks along the ground every metre ("−1 m", "0 m", "1 m"…), so a followed figure visibly moves. */
export function drawGroundMarks(ctx: CanvasRenderingContext2D, cam: Camera, width: number, theme: SceneTheme = DARK_THEME): void {
  const [x0] = toWorld(cam, 0, 0);
  const [x1] = toWorld(cam, width, 0);
  const [, gy] = toScreen(cam, 0, 0);
  const step = cam.scale < 40 ? 5 : 1;
  ctx.fillStyle = theme.label;
  ctx.strokeStyle = theme.ground;
  ctx.font = '11px ui-sans-serif, system-ui, sans-serif';
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  ctx.lineWidth = 2;
  ctx.beginPath();
  for (let x = Math.ceil(x0 / step) * step; x <= x1; x += step) {
    const [px] = toScreen(cam, x, 0);
    ctx.moveTo(px, gy);
    ctx.lineTo(px, gy + 6);
    ctx.fillText(`${x.toFixed(0).replace('-', '−')} m`, px, gy + 9);
  }
  ctx.stroke();
}

export interface PoseStyle {
  /** Nodes pressing on the ground (drawn in the contact colour). */
  contacts?: ArrayLike<boolean>;
  /** Must-not-touch nodes (drawn in their own colour). */
  noTouch?: ArrayLike<number>;
  /** Draw faded (e.g. an invalid simulation's last pose). */
  alpha?: number;
}

/** Rods as thick rounded strokes, nodes as dots. Sizes scale with the camera, within limits. */
export function drawFigure(
  ctx: CanvasRenderingContext2D,
  cam: Camera,
  figure: FigureGeometry,
  theme: SceneTheme = DARK_THEME,
  style: PoseStyle = {},
): void {
  const { nodes, rods } = figure;
  ctx.globalAlpha = style.alpha ?? 1;
  const rodWidth = clamp(cam.scale * 0.05, 3, 14);
  const nodeRadius = clamp(cam.scale * 0.035, 3, 10);
  const point = (i: number): [number, number] => toScreen(cam, nodes[2 * i]!, nodes[2 * i + 1]!);

  ctx.lineCap = 'round';
  for (const [style, extra] of [
    [theme.rodOutline, 3],
    [theme.rod, 0],
  ] as const) {
    ctx.strokeStyle = style;
    ctx.lineWidth = rodWidth + extra;
    ctx.beginPath();
    for (let r = 0; r + 1 < rods.length; r += 2) {
      const [ax, ay] = point(rods[r]!);
      const [bx, by] = point(rods[r + 1]!);
      ctx.moveTo(ax, ay);
      ctx.lineTo(bx, by);
    }
    ctx.stroke();
  }

  const noTouch = new Set(Array.from(style.noTouch ?? []));
  ctx.strokeStyle = theme.nodeOutline;
  ctx.lineWidth = 2;
  for (let i = 0; 2 * i + 1 < nodes.length; i++) {
    const [x, y] = point(i);
    ctx.fillStyle = style.contacts?.[i] ? theme.contact : noTouch.has(i) ? theme.noTouch : theme.node;
    ctx.beginPath();
    ctx.arc(x, y, nodeRadius, 0, Math.PI * 2);
    ctx.fill();
    ctx.stroke();
  }
  ctx.globalAlpha = 1;
}

/** The centre of mass's trail (interleaved x, y), dashed; draw it before the figure. */
export function drawTrail(ctx: CanvasRenderingContext2D, cam: Camera, trail: ArrayLike<number>, theme: SceneTheme = DARK_THEME): void {
  if (trail.length >= 4) {
    ctx.strokeStyle = theme.trail;
    ctx.lineWidth = 2;
    ctx.lineJoin = 'round';
    ctx.setLineDash([5, 4]);
    ctx.beginPath();
    for (let i = 0; i + 1 < trail.length; i += 2) {
      const [px, py] = toScreen(cam, trail[i]!, trail[i + 1]!);
      if (i === 0) ctx.moveTo(px, py);
      else ctx.lineTo(px, py);
    }
    ctx.stroke();
    ctx.setLineDash([]);
  }
}

/** The centre of mass as a quartered disc (as in engineering drawings); draw it after the figure. */
export function drawCom(ctx: CanvasRenderingContext2D, cam: Camera, com: readonly [number, number], theme: SceneTheme = DARK_THEME): void {
  const [x, y] = toScreen(cam, com[0], com[1]);
  const r = clamp(cam.scale * 0.04, 4, 9);
  ctx.fillStyle = '#0f1522';
  ctx.strokeStyle = theme.com;
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.arc(x, y, r, 0, Math.PI * 2);
  ctx.fill();
  ctx.stroke();
  ctx.fillStyle = theme.com;
  for (const start of [0, Math.PI]) {
    ctx.beginPath();
    ctx.moveTo(x, y);
    ctx.arc(x, y, r, start - Math.PI / 2, start);
    ctx.closePath();
    ctx.fill();
  }
}

function clamp(v: number, lo: number, hi: number): number {
  return Math.min(hi, Math.max(lo, v));
}
