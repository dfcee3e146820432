/**
 * The replay as an animated GIF, for sharing where video does not play: the Watch
 * canvas (the same drawing the WebM records) read at each frame's time, scaled to at
 * most {@link GIF_MAX_WIDTH} px wide, one palette for the whole film (so colours do not
 * flicker between frames), encoded with gifenc.
 */
import { applyPalette, GIFEncoder, quantize } from 'gifenc';

import { GIF_FPS, gifFrameCount, gifSize } from './gif-frames';

export { GIF_FPS, GIF_MAX_WIDTH, gifFrameCount, gifSize } from './gif-frames';

/**
 * Encodes the replay: `drawAt(t)` puts the frame of time t on `canvas` (synchronously);
 * `yieldNow` lets the page breathe between frames.
 */
export async function encodeGif(
  canvas: HTMLCanvasElement,
  duration: number,
  drawAt: (t: number) => void,
  yieldNow: () => Promise<void> = () => new Promise((r) => setTimeout(r, 0)),
): Promise<Uint8Array> {
  const { width, height } = gifSize(canvas.width, canvas.height);
  const small = document.createElement('canvas');
  small.width = width;
  small.height = height;
  const ctx = small.getContext('2d', { willReadFrequently: true });
  if (!ctx) throw new Error('this browser cannot read a canvas');
  const n = gifFrameCount(duration);
  const frames: Uint8ClampedArray[] = [];
  for (let i = 0; i < n; i++) {
    drawAt(Math.min(duration, i / GIF_FPS));
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, width, height);
    ctx.drawImage(canvas, 0, 0, width, height);
    frames.push(ctx.getImageData(0, 0, width, height).data);
    if (i % 10 === 9) await yieldNow();
  }
  // One palette from a sample of the frames (first, middle, last).
  const sample = [frames[0]!, frames[Math.floor(n / 2)]!, frames[n - 1]!];
  const joined = new Uint8ClampedArray(sample.reduce((s, f) => s + f.length, 0));
  let o = 0;
  for (const f of sample) {
    joined.set(f, o);
    o += f.length;
  }
  const palette = quantize(joined, 256);
  const gif = GIFEncoder();
  const delay = Math.round(1000 / GIF_FPS);
  for (let i = 0; i < n; i++) {
    gif.writeFrame(applyPalette(frames[i]!, palette), width, height, i === 0 ? { palette, delay, repeat: 0 } : { delay });
    if (i % 10 === 9) await yieldNow();
  }
  gif.finish();
  return gif.bytes();
}
