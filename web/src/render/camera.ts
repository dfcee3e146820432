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

/**
 * A camera that follows a moving figure: a fixed zoom for the whole replay (so speed and
 * height read true), the ground near the bottom edge, and the view's centre `centerX`
 * (world metres) tracking the figure.
 */
export interface FollowOptions {
  /** Metres of ground shown below y = 0. */
  below?: number;
  /** Fraction of the viewport kept free at the top and at the sides. */
  margin?: number;
  /** The view always spans at least this many metres across and up. */
  minSpan?: number;
}

/**
 * Zoom (pixels per metre) that fits the vertical range of a whole replay (`extent`, from
 * the ground up to its highest node) and a window `spanX` metres wide.
 */
export function replayScale(extent: Bounds, width: number, height: number, options: FollowOptions = {}): number {
  const below = options.below ?? 0.3;
  const margin = options.margin ?? 0.1;
  const minSpan = options.minSpan ?? 2;
  const spanY = Math.max(Math.max(extent.maxY, 0) - Math.min(extent.minY, 0) + below, minSpan);
  const spanX = Math.max(Math.min(extent.maxX - extent.minX, 6), minSpan);
  const usableW = Math.max(width * (1 - 2 * margin), 1);
  const usableH = Math.max(height * (1 - 2 * margin), 1);
  return Math.min(usableW / spanX, usableH / spanY);
}

/** The camera with zoom `scale` centred on world x = `centerX`, ground `below` m above the bottom margin. */
export function followCamera(centerX: number, scale: number, width: number, height: number, options: FollowOptions = {}): Camera {
  const below = options.below ?? 0.3;
  const margin = options.margin ?? 0.1;
  return { scale, originX: width / 2 - centerX * scale, originY: height * (1 - margin) - below * scale };
}

/**
 * One step of the follow: move `current` towards `target` with a half-life of
 * `halfLife` seconds (frame-rate independent); a jump of more than `snapAt` metres (a
 * scrub, a new replay) snaps at once.
 */
export function followStep(current: number, target: number, dt: number, halfLife = 0.35, snapAt = 3): number {
  if (!Number.isFinite(current) || Math.abs(target - current) > snapAt) return target;
  if (dt <= 0) return current;
  const keep = 0.5 ** (dt / Math.max(halfLife, 1e-6));
  return target + (current - target) * keep;
}
