/**
 * The rod editor's view: zoom and pan of its camera as pure functions, and the keys that
 * drive them as data. Zoom keeps the point under the pointer (or the pinch's midpoint)
 * still; the scale stays within {@link MIN_SCALE}–{@link MAX_SCALE} pixels per metre.
 */
import type { Camera } from '../render/camera';
import type { Point } from './model';

/** Fewest pixels per metre: a 100 m rod (the longest the core accepts) still fits a wide screen. */
export const MIN_SCALE = 2;
/** Most pixels per metre: a 1 cm rod (the shortest) is 30 px long. */
export const MAX_SCALE = 3000;
/** Zoom factor of one key press or one wheel notch (100 px of wheel delta). */
export const ZOOM_STEP = 1.25;
/** Pan of one arrow key press, in CSS pixels. */
export const PAN_STEP = 40;

/** The camera scaled by `factor` about the screen point `at` (which stays where it is). */
export function zoomAt(cam: Camera, at: Point, factor: number): Camera {
  if (!(factor > 0) || !Number.isFinite(factor)) return cam;
  const scale = Math.min(Math.max(cam.scale * factor, MIN_SCALE), MAX_SCALE);
  const k = scale / cam.scale;
  return { scale, originX: at.x - (at.x - cam.originX) * k, originY: at.y - (at.y - cam.originY) * k };
}

/** The camera moved so that the content moves by (dx, dy) screen pixels. */
export function panBy(cam: Camera, dx: number, dy: number): Camera {
  if (!Number.isFinite(dx) || !Number.isFinite(dy)) return cam;
  return { ...cam, originX: cam.originX + dx, originY: cam.originY + dy };
}

/** Zoom factor for a wheel event's vertical delta (pixels; negative: zoom in). */
export function wheelFactor(deltaY: number): number {
  return ZOOM_STEP ** -Math.max(-5, Math.min(5, deltaY / 100));
}

/**
 * Zoom factor of a wheel event: line deltas (`deltaMode` 1) count 40 px a line; a trackpad
 * pinch arrives as a wheel with Ctrl held, in smaller steps, so it counts four times.
 */
export function wheelEventFactor(ev: { deltaY: number; deltaMode: number; ctrlKey: boolean }): number {
  const delta = ev.deltaMode === 1 ? ev.deltaY * 40 : ev.deltaY;
  return wheelFactor(ev.ctrlKey ? delta * 4 : delta);
}

/**
 * One step of a two-finger pinch: the fingers went from `a0`, `b0` to `a1`, `b1`. The
 * content under the midpoint follows the midpoint and scales with the fingers' distance.
 */
export function pinch(cam: Camera, a0: Point, b0: Point, a1: Point, b1: Point): Camera {
  const d0 = Math.hypot(b0.x - a0.x, b0.y - a0.y);
  const d1 = Math.hypot(b1.x - a1.x, b1.y - a1.y);
  const m0 = { x: (a0.x + b0.x) / 2, y: (a0.y + b0.y) / 2 };
  const m1 = { x: (a1.x + b1.x) / 2, y: (a1.y + b1.y) / 2 };
  const moved = panBy(cam, m1.x - m0.x, m1.y - m0.y);
  return d0 > 1 && d1 > 1 ? zoomAt(moved, m1, d1 / d0) : moved;
}

/** What a view key does. */
export type ViewCommand = { kind: 'zoom'; factor: number } | { kind: 'pan'; dx: number; dy: number } | { kind: 'fit' };

/** The view's keys (without Ctrl or Meta, which belong to the browser's own zoom). */
export const VIEW_KEYS: Readonly<Record<string, ViewCommand>> = {
  '+': { kind: 'zoom', factor: ZOOM_STEP },
  '=': { kind: 'zoom', factor: ZOOM_STEP },
  '-': { kind: 'zoom', factor: 1 / ZOOM_STEP },
  '0': { kind: 'fit' },
  ArrowLeft: { kind: 'pan', dx: PAN_STEP, dy: 0 },
  ArrowRight: { kind: 'pan', dx: -PAN_STEP, dy: 0 },
  ArrowUp: { kind: 'pan', dx: 0, dy: PAN_STEP },
  ArrowDown: { kind: 'pan', dx: 0, dy: -PAN_STEP },
};

/** The camera after a zoom or pan command (about `centre`, the view's middle); null for fit. */
export function applyView(cam: Camera, command: ViewCommand, centre: Point): Camera | null {
  switch (command.kind) {
    case 'zoom':
      return zoomAt(cam, centre, command.factor);
    case 'pan':
      return panBy(cam, command.dx, command.dy);
    case 'fit':
      return null;
  }
}
