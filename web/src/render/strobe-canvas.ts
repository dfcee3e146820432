/**
 * The strobe picture on the Watch canvas: the poses every k ms from the start up to the
 * replay's time, older ones fainter, and the path of the centre of mass — the same poses
 * as the exported strobe (web/src/export/strobe.ts), sampled by the same code.
 */
import { type FigureSpec, type Motion, sampleMotion } from '../export/motion';
import { toScreen, type Camera } from './camera';
import { DARK_THEME, drawFigure } from './figure';
import type { Trace } from './trace';

let cached: { trace: Trace; everyMs: number; motion: Motion | null } | null = null;

/** Poses every `everyMs` over the whole trace (cached per trace and interval); null if it cannot be sampled. */
function strobeMotion(trace: Trace, figure: FigureSpec, everyMs: number): Motion | null {
  if (cached?.trace === trace && cached.everyMs === everyMs) return cached.motion;
  let motion: Motion | null = null;
  try {
    motion = sampleMotion(trace, figure, { fps: 1000 / everyMs, from: 0, to: trace.duration }, { fps: [0.2, 100], maxFrames: 100_000 });
  } catch {
    motion = null;
  }
  cached = { trace, everyMs, motion };
  return motion;
}

/** Draws the strobe up to `time` (draw it before the current pose). */
export function drawStrobe(
  ctx: CanvasRenderingContext2D,
  cam: Camera,
  trace: Trace,
  figure: FigureSpec,
  rods: Uint32Array,
  time: number,
  everyMs: number,
): number {
  const m = strobeMotion(trace, figure, everyMs);
  if (!m) return 0;
  let last = -1;
  while (last + 1 < m.times.length && m.times[last + 1]! <= time + 1e-9) last++;
  // At most 200 poses on screen: the newest ones.
  const first = Math.max(0, last - 199);
  for (let k = first; k <= last; k++) {
    const age = last > first ? (last - k) / (last - first) : 0;
    drawFigure(ctx, cam, { nodes: m.nodes[k]!, rods }, DARK_THEME, { alpha: 0.08 + 0.42 * (1 - age) ** 1.5 });
  }
  ctx.strokeStyle = DARK_THEME.com;
  ctx.lineWidth = 2;
  ctx.beginPath();
  for (let f = 0; f < trace.frameCount && trace.frames[f * trace.stride]! <= time; f++) {
    const [x, y] = toScreen(cam, trace.frames[f * trace.stride + 2]!, trace.frames[f * trace.stride + 3]!);
    if (f === 0) ctx.moveTo(x, y);
    else ctx.lineTo(x, y);
  }
  ctx.stroke();
  return last - first + 1;
}
