/** The GIF export's frame times and size (no encoder: Node tests import this). */

/** Frames per second of the GIF (GIF delays are whole hundredths of a second). */
export const GIF_FPS = 20;
/** Widest GIF made, px: a phone-sized file. */
export const GIF_MAX_WIDTH = 480;

/** The frame count of a replay of `duration` s: one at t = 0, then every 1/fps s, the last at the end. */
export function gifFrameCount(duration: number, fps = GIF_FPS): number {
  return Math.max(1, Math.ceil(duration * fps - 1e-9) + 1);
}

/** The size a `w`×`h` canvas becomes. */
export function gifSize(w: number, h: number, maxWidth = GIF_MAX_WIDTH): { width: number; height: number } {
  const k = w > maxWidth ? maxWidth / w : 1;
  return { width: Math.max(1, Math.round(w * k)), height: Math.max(1, Math.round(h * k)) };
}
