import { describe, expect, it } from 'vitest';
import { toScreen, toWorld } from '../../web/src/render/camera';
import {
  applyView,
  MAX_SCALE,
  MIN_SCALE,
  panBy,
  pinch,
  VIEW_KEYS,
  wheelEventFactor,
  wheelFactor,
  ZOOM_STEP,
  zoomAt,
} from '../../web/src/editor/view';

const cam = { scale: 100, originX: 200, originY: 300 };

describe('editor view', () => {
  it('zooms about a point that stays where it is', () => {
    const at = { x: 250, y: 120 };
    const [wx, wy] = toWorld(cam, at.x, at.y);
    const next = zoomAt(cam, at, 2);
    expect(next.scale).toBe(200);
    const [sx, sy] = toScreen(next, wx, wy);
    expect(sx).toBeCloseTo(at.x, 9);
    expect(sy).toBeCloseTo(at.y, 9);
  });

  it('keeps the scale within its bounds and ignores nonsense factors', () => {
    expect(zoomAt(cam, { x: 0, y: 0 }, 1e9).scale).toBe(MAX_SCALE);
    expect(zoomAt(cam, { x: 0, y: 0 }, 1e-9).scale).toBe(MIN_SCALE);
    for (const f of [0, -1, Number.NaN, Infinity]) expect(zoomAt(cam, { x: 0, y: 0 }, f)).toBe(cam);
  });

  it('pans by screen pixels; a wheel notch is one zoom step each way', () => {
    expect(panBy(cam, 10, -5)).toEqual({ scale: 100, originX: 210, originY: 295 });
    expect(panBy(cam, Number.NaN, 0)).toBe(cam);
    expect(wheelFactor(-100)).toBeCloseTo(ZOOM_STEP, 12);
    expect(wheelFactor(100)).toBeCloseTo(1 / ZOOM_STEP, 12);
    expect(wheelFactor(1e6)).toBeCloseTo(ZOOM_STEP ** -5, 12);
  });

  it('a pinch follows the midpoint and scales with the fingers’ distance', () => {
    const a0 = { x: 100, y: 100 };
    const b0 = { x: 200, y: 100 };
    const a1 = { x: 60, y: 120 };
    const b1 = { x: 260, y: 120 };
    const [wx, wy] = toWorld(cam, 150, 100); // under the first midpoint
    const next = pinch(cam, a0, b0, a1, b1);
    expect(next.scale).toBeCloseTo(200, 9);
    const [sx, sy] = toScreen(next, wx, wy);
    expect(sx).toBeCloseTo(160, 9); // the second midpoint
    expect(sy).toBeCloseTo(120, 9);
  });

  it('keys: + and = zoom in, − out, arrows pan, 0 fits', () => {
    const centre = { x: 200, y: 300 };
    expect(applyView(cam, VIEW_KEYS['+']!, centre)!.scale).toBeCloseTo(100 * ZOOM_STEP, 9);
    expect(applyView(cam, VIEW_KEYS['=']!, centre)!.scale).toBeCloseTo(100 * ZOOM_STEP, 9);
    expect(applyView(cam, VIEW_KEYS['-']!, centre)!.scale).toBeCloseTo(100 / ZOOM_STEP, 9);
    expect(applyView(cam, VIEW_KEYS.ArrowLeft!, centre)!.originX).toBeGreaterThan(cam.originX);
    expect(applyView(cam, VIEW_KEYS.ArrowDown!, centre)!.originY).toBeLessThan(cam.originY);
    expect(applyView(cam, VIEW_KEYS['0']!, centre)).toBeNull();
  });

  it('a wheel event: line deltas count 40 px a line, a Ctrl pinch four times its delta', () => {
    expect(wheelEventFactor({ deltaY: -100, deltaMode: 0, ctrlKey: false })).toBeCloseTo(ZOOM_STEP, 12);
    expect(wheelEventFactor({ deltaY: -3, deltaMode: 1, ctrlKey: false })).toBeCloseTo(wheelFactor(-120), 12);
    expect(wheelEventFactor({ deltaY: 10, deltaMode: 0, ctrlKey: true })).toBeCloseTo(wheelFactor(40), 12);
  });
});
