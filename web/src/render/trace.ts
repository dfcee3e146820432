/**
 * Replay frames from the core's flat trace (`Core.trace`, layout in wasm-core/src/api.rs):
 * header `[nodeCount, senseLen, frameCount, frameStride, valid, reasonCode, fitness,
 * termCount]`, the term values, then per frame `[time, rule, comX, comY, x₀, y₀, …, S₀, …]`.
 */

export const TRACE_HEADER = 8;
const FRAME_FIXED = 4;

export interface Trace {
  nodeCount: number;
  senseLen: number;
  frameCount: number;
  stride: number;
  valid: boolean;
  reasonCode: number;
  fitness: number;
  terms: number[];
  /** The frames, `stride` values each. */
  frames: Float64Array;
  /** Time of the last frame (s); 0 when there is at most one frame. */
  duration: number;
}

/** Parses and checks a flat trace; throws if its sizes do not add up. */
export function parseTrace(flat: Float64Array): Trace {
  if (flat.length < TRACE_HEADER) throw new Error(`trace has ${flat.length} values, fewer than its header`);
  const [nodeCount, senseLen, frameCount, stride, valid, reasonCode, fitness, termCount] = Array.from(flat.subarray(0, TRACE_HEADER)) as [
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
  ];
  if (stride !== FRAME_FIXED + 2 * nodeCount + senseLen) {
    throw new Error(`trace frame stride ${stride} does not match ${nodeCount} nodes and ${senseLen} senses`);
  }
  const start = TRACE_HEADER + termCount;
  if (flat.length !== start + frameCount * stride) {
    throw new Error(`trace has ${flat.length} values, expected ${start + frameCount * stride}`);
  }
  const frames = flat.subarray(start);
  const duration = frameCount > 1 ? frames[(frameCount - 1) * stride]! : 0;
  return {
    nodeCount,
    senseLen,
    frameCount,
    stride,
    valid: valid === 1,
    reasonCode,
    fitness,
    terms: Array.from(flat.subarray(TRACE_HEADER, start)),
    frames,
    duration,
  };
}

/** One moment of a replay. */
export interface Pose {
  time: number;
  /** Active rule, 0-based. */
  rule: number;
  com: [number, number];
  /** x₀, y₀, x₁, y₁, … (m). */
  nodes: Float64Array;
  /** Normalised sense values, each in [0, 1]. */
  senses: Float64Array;
  /** Index of the frame at or before `time`. */
  frame: number;
}

/** Index of the last frame whose time is ≤ t (binary search; frames are in time order). */
export function frameIndexAt(trace: Trace, t: number): number {
  const { frames, stride, frameCount } = trace;
  if (frameCount === 0) return -1;
  let lo = 0;
  let hi = frameCount - 1;
  if (t >= frames[hi * stride]!) return hi;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (frames[mid * stride]! <= t) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

/**
 * The pose at time `t` (clamped to the trace): positions interpolated linearly between
 * the two frames around `t` (frames are 10 ms apart, so a 60 Hz replay stays smooth at
 * any speed); the rule and the senses are those of the frame at or before `t`.
 */
export function poseAt(trace: Trace, t: number): Pose | null {
  const { frames, stride, nodeCount, senseLen, frameCount } = trace;
  if (frameCount === 0) return null;
  const i = Math.max(0, frameIndexAt(trace, t));
  const j = Math.min(frameCount - 1, i + 1);
  const a = i * stride;
  const b = j * stride;
  const ta = frames[a]!;
  const tb = frames[b]!;
  const u = j > i && tb > ta ? Math.min(1, Math.max(0, (t - ta) / (tb - ta))) : 0;
  const lerp = (k: number): number => frames[a + k]! + (frames[b + k]! - frames[a + k]!) * u;
  const nodes = new Float64Array(2 * nodeCount);
  for (let k = 0; k < 2 * nodeCount; k++) nodes[k] = lerp(FRAME_FIXED + k);
  const s0 = a + FRAME_FIXED + 2 * nodeCount;
  return {
    time: Math.min(Math.max(t, frames[0]!), frames[(frameCount - 1) * stride]!),
    rule: frames[a + 1]!,
    com: [lerp(2), lerp(3)],
    nodes,
    senses: frames.slice(s0, s0 + senseLen),
    frame: i,
  };
}

/** Centre-of-mass positions of frames 0…`upTo` (interleaved x, y), for the trail. */
export function comTrail(trace: Trace, upTo: number, maxPoints = 400): number[] {
  const out: number[] = [];
  const last = Math.min(upTo, trace.frameCount - 1);
  if (last < 0) return out;
  const step = Math.max(1, Math.ceil((last + 1) / maxPoints));
  for (let i = 0; i <= last; i += step) {
    out.push(trace.frames[i * trace.stride + 2]!, trace.frames[i * trace.stride + 3]!);
  }
  if (last % step !== 0) out.push(trace.frames[last * trace.stride + 2]!, trace.frames[last * trace.stride + 3]!);
  return out;
}

/** Bounds of every node over the whole trace (for a camera that shows all of the motion). */
export function traceExtent(trace: Trace): { minX: number; maxX: number; minY: number; maxY: number } | null {
  let minX = Infinity;
  let maxX = -Infinity;
  let minY = Infinity;
  let maxY = -Infinity;
  for (let f = 0; f < trace.frameCount; f++) {
    const base = f * trace.stride + FRAME_FIXED;
    for (let k = 0; k < trace.nodeCount; k++) {
      const x = trace.frames[base + 2 * k]!;
      const y = trace.frames[base + 2 * k + 1]!;
      if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
      minX = Math.min(minX, x);
      maxX = Math.max(maxX, x);
      minY = Math.min(minY, y);
      maxY = Math.max(maxY, y);
    }
  }
  return Number.isFinite(minX) ? { minX, maxX, minY, maxY } : null;
}

/**
 * Which nodes press on the ground in a pose: the sense vector holds the n−1 joint
 * angles, then the n+1 nodes' normalised contact forces, then height and vertical speed.
 */
export function contactsOf(trace: Pick<Trace, 'nodeCount' | 'senseLen'>, senses: ArrayLike<number>): boolean[] {
  const joints = trace.senseLen - trace.nodeCount - 2;
  return Array.from({ length: trace.nodeCount }, (_, i) => (senses[joints + i] ?? 0) > 0);
}
