import { describe, expect, it } from 'vitest';
import { boundsOf, fitCamera, toScreen, toWorld } from '../../web/src/render/camera';

describe('camera', () => {
  it('maps y up in the world to y down on screen, and back', () => {
    const cam = { scale: 100, originX: 50, originY: 300 };
    expect(toScreen(cam, 0, 0)).toEqual([50, 300]);
    expect(toScreen(cam, 1, 1)).toEqual([150, 200]);
    const [x, y] = toWorld(cam, ...toScreen(cam, 0.37, -1.25));
    expect(x).toBeCloseTo(0.37, 12);
    expect(y).toBeCloseTo(-1.25, 12);
  });

  it('bounds interleaved points, and refuses empty or non-finite input', () => {
    expect(boundsOf([0, 0.5, -1, 2, 3, 0])).toEqual({ minX: -1, minY: 0, maxX: 3, maxY: 2 });
    expect(boundsOf([])).toBeNull();
    expect(boundsOf([0, NaN])).toBeNull();
  });

  it('fits the content and the ground inside the viewport with a margin', () => {
    const content = { minX: -0.5, minY: 0, maxX: 0.5, maxY: 1.2 };
    const w = 800;
    const h = 400;
    const cam = fitCamera(content, w, h, { margin: 0.1, minSpan: 0, below: 0.2 });
    for (const [x, y] of [
      [content.minX, content.maxY],
      [content.maxX, -0.2],
    ] as const) {
      const [px, py] = toScreen(cam, x, y);
      expect(px).toBeGreaterThanOrEqual(w * 0.1 - 1e-9);
      expect(px).toBeLessThanOrEqual(w * 0.9 + 1e-9);
      expect(py).toBeGreaterThanOrEqual(h * 0.1 - 1e-9);
      expect(py).toBeLessThanOrEqual(h * 0.9 + 1e-9);
    }
    // Height is the tight direction here: 1.4 m over 320 px.
    expect(cam.scale).toBeCloseTo(320 / 1.4, 9);
    // Centred horizontally.
    expect(toScreen(cam, 0, 0)[0]).toBeCloseTo(w / 2, 9);
  });

  it('rests the view on the bottom margin, so spare height goes above the figure', () => {
    const cam = fitCamera({ minX: -0.5, minY: 0, maxX: 0.5, maxY: 1 }, 400, 1000, { margin: 0.1, minSpan: 0, below: 0.2 });
    expect(toScreen(cam, 0, -0.2)[1]).toBeCloseTo(900, 9);
    expect(toScreen(cam, 0, 1)[1]).toBeGreaterThan(100);
  });

  it('keeps a minimum span so a tiny figure is not blown up', () => {
    const cam = fitCamera({ minX: 0, minY: 0, maxX: 0.01, maxY: 0.01 }, 500, 500, { margin: 0, minSpan: 2, below: 0 });
    expect(cam.scale).toBeCloseTo(250, 9);
  });
});
