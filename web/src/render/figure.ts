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

/** Rods as thick rounded strokes, nodes as dots. Sizes scale with the camera, within limits. */
export function drawFigure(
  ctx: CanvasRenderingContext2D,
  cam: Camera,
  figure: FigureGeometry,
  theme: SceneTheme = DARK_THEME,
): void {
  const { nodes, rods } = figure;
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

  ctx.fillStyle = theme.node;
  ctx.strokeStyle = theme.nodeOutline;
  ctx.lineWidth = 2;
  for (let i = 0; 2 * i + 1 < nodes.length; i++) {
    const [x, y] = point(i);
    ctx.beginPath();
    ctx.arc(x, y, nodeRadius, 0, Math.PI * 2);
    ctx.fill();
    ctx.stroke();
  }
}

function clamp(v: number, lo: number, hi: number): number {
  return Math.min(hi, Math.max(lo, v));
}
