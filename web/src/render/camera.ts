/**
 * World ↔ screen mapping. World: metres, y up, ground at y = 0. Screen: CSS pixels,
 * y down. Uniform scale (a metre is as long across as it is up).
 */

export interface Bounds {
  minX: number;
  minY: number;
  maxX: number;
  maxY: number;
}

export interface Camera {
  /** Pixels per metre. */
  scale: number;
  /** Screen position of the world origin. */
  originX: number;
  originY: number;
}

export function toScreen(cam: Camera, x: number, y: number): [number, number] {
  return [cam.originX + x * cam.scale, cam.originY - y * cam.scale];
}

export function toWorld(cam: Camera, px: number, py: number): [number, number] {
  return [(px - cam.originX) / cam.scale, (cam.originY - py) / cam.scale];
}

/** Bounds of interleaved points x0,y0,x1,y1,…; null when there are none or any is not finite. */
export function boundsOf(xy: ArrayLike<number>): Bounds | null {
  if (xy.length < 2) return null;
  let minX = Infinity;
  let minY = Infinity;
  let maxX = -Infinity;
  let maxY = -Infinity;
  for (let i = 0; i + 1 < xy.length; i += 2) {
    const x = xy[i]!;
    const y = xy[i + 1]!;
    if (!Number.isFinite(x) || !Number.isFinite(y)) return null;
    minX = Math.min(minX, x);
    maxX = Math.max(maxX, x);
    minY = Math.min(minY, y);
    maxY = Math.max(maxY, y);
  }
  return { minX, minY, maxX, maxY };
}

export interface FitOptions {
  /** Free space around the content, as a fraction of the view (each side). */
  margin?: number;
  /** The view always spans at least this many metres in both directions. */
  minSpan?: number;
  /** Always show this much ground below y = 0 (metres). */
  below?: number;
}

/**
 * A camera that shows `content` (and the ground line under it) in a `width` × `height`
 * viewport: centred horizontally, resting on the bottom margin.
 */
export function fitCamera(content: Bounds, width: number, height: number, options: FitOptions = {}): Camera {
  const margin = options.margin ?? 0.12;
  const minSpan = options.minSpan ?? 2;
  const below = options.below ?? 0.3;
  const minY = Math.min(content.minY, 0) - below;
  const maxY = Math.max(content.maxY, 0);
  const spanX = Math.max(content.maxX - content.minX, minSpan);
  const spanY = Math.max(maxY - minY, minSpan);
  const usableW = Math.max(width * (1 - 2 * margin), 1);
  const usableH = Math.max(height * (1 - 2 * margin), 1);
  const scale = Math.min(usableW / spanX, usableH / spanY);
  const cx = (content.minX + content.maxX) / 2;
  // Centred across; bottom-aligned vertically, so spare height goes to the sky, not the ground.
  const bottom = height - (height - usableH) / 2;
  return { scale, originX: width / 2 - cx * scale, originY: bottom + minY * scale };
}
