/**
 * A motion ready to export: the core's trace sampled at a frame rate over a time range, as
 * the figure's rod tree (a joint hierarchy) and per-frame rod angles, node positions and
 * centre of mass. Every writer in this folder starts from a {@link Motion}.
 *
 * Conventions (stated in docs/export.md): metres, seconds; x to the right, y up, the motion
 * in the xy plane (z toward the viewer); angles counter-clockwise from +x. The rest pose of
 * the hierarchy is the figure's pose at t = 0 (the trace's first frame), so a rotation of
 * zero means "as at the start".
 *
 * Sampling: a frame time that falls on one of the trace's frames (10 ms apart) is that frame,
 * exactly; between two frames the pose is interpolated rigidly — the reference rod's base
 * node linearly, every rod's angle linearly — so rods keep their lengths (as every
 * rotation-based format interpolates too).
 */
import { frameIndexAt, type Trace } from '../render/trace';

/** Frame rates an export accepts (frames per second). */
export const FPS_RANGE = [1, 240] as const;
/** At most this many frames in one export (a 5 s motion at 240 fps is 1,201). */
export const MAX_FRAMES = 20_000;

export interface RodSpec {
  a: number;
  b: number;
  length: number;
}

export interface FigureSpec {
  name: string;
  rods: readonly RodSpec[];
  reference: number;
  noTouch?: readonly number[];
}

/** The rod tree as a hierarchy: the core's breadth-first walk from the reference rod. */
export interface Rig {
  nodeCount: number;
  rodCount: number;
  reference: number;
  /** Rods in walk order (reference first); a rod's parent comes before it. */
  order: number[];
  /** Parent rod of each rod; −1 for the reference rod. */
  parent: number[];
  /** Node each rod shares with its parent (for the reference rod: its node a). */
  base: number[];
  /** The rod's other node. */
  tip: number[];
  length: number[];
  /** Joint names that survive import anywhere (ASCII letters, digits, underscore). */
  names: string[];
}

/** Builds the rig the same way the core walks a figure (wasm-core/src/figure/mod.rs). */
export function rigOf(figure: FigureSpec): Rig {
  const n = figure.rods.length;
  const nodes = n + 1;
  const ref = figure.reference;
  if (!(ref >= 0 && ref < n)) throw new Error(`the reference rod ${ref} does not exist`);
  const parent = new Array<number>(n).fill(-2);
  const base = new Array<number>(n).fill(-1);
  const tip = new Array<number>(n).fill(-1);
  const nodeParent = new Array<number>(nodes).fill(-1);
  const r0 = figure.rods[ref]!;
  parent[ref] = -1;
  base[ref] = r0.a;
  tip[ref] = r0.b;
  nodeParent[r0.a] = ref;
  nodeParent[r0.b] = ref;
  const order = [ref];
  for (let head = 0; head < order.length; head++) {
    const p = order[head]!;
    figure.rods.forEach((r, i) => {
      if (parent[i] !== -2) return;
      const atBase = (k: number): boolean => k === tip[p] || (k === base[p] && p === ref);
      const shared = atBase(r.a) ? [r.a, r.b] : atBase(r.b) ? [r.b, r.a] : null;
      if (!shared || nodeParent[shared[1]!] !== -1) return;
      parent[i] = nodeParent[shared[0]!]!;
      base[i] = shared[0]!;
      tip[i] = shared[1]!;
      nodeParent[shared[1]!] = i;
      order.push(i);
    });
  }
  if (order.length !== n) throw new Error('the figure is not one tree of rods');
  return {
    nodeCount: nodes,
    rodCount: n,
    reference: ref,
    order,
    parent,
    base,
    tip,
    length: figure.rods.map((r) => r.length),
    names: figure.rods.map((_, i) => `rod_${i}`),
  };
}

export interface SampleOptions {
  /** Frames per second. */
  fps: number;
  /** Start of the range (s). */
  from: number;
  /** End of the range (s), included when a frame falls on it. */
  to: number;
}

export interface Motion {
  /** The figure's name (plain text). */
  name: string;
  rig: Rig;
  fps: number;
  from: number;
  to: number;
  /** Time of each frame (s, on the trace's clock). */
  times: Float64Array;
  /** Per frame, the absolute angle of each rod (rad, continuous over time: a somersault
   * turns through 2π instead of jumping back). */
  angles: Float64Array[];
  /** Per frame, the node positions `x₀, y₀, x₁, y₁, …` (m). */
  nodes: Float64Array[];
  /** Per frame, the centre of mass (m). */
  com: Float64Array[];
  /** Per frame, which nodes press on the ground. */
  contacts: boolean[][];
  /** The rest pose: the figure at t = 0. */
  rest: { angles: Float64Array; nodes: Float64Array };
  noTouch: number[];
  /** Whether the simulation stayed valid (an invalid one ends early). */
  valid: boolean;
}

export interface Limits {
  fps: readonly [number, number];
  maxFrames: number;
}
export const DEFAULT_LIMITS: Limits = { fps: FPS_RANGE, maxFrames: MAX_FRAMES };

/** What is wrong with a frame rate and range for this trace, or null. */
export function checkSampling(
  trace: Pick<Trace, 'duration' | 'frameCount'>,
  o: SampleOptions,
  limits: Limits = DEFAULT_LIMITS,
): string | null {
  if (trace.frameCount < 1) return 'The replay has no frames to export.';
  const [lo, hi] = limits.fps;
  if (!Number.isFinite(o.fps) || o.fps < lo || o.fps > hi) {
    return `The frame rate must be a number from ${lo} to ${hi} frames per second (it is ${String(o.fps)}).`;
  }
  if (!Number.isFinite(o.from) || !Number.isFinite(o.to)) return 'The start and end of the range must be numbers of seconds.';
  const d = trace.duration;
  if (o.from < 0 || o.from > d)
    return `The range must start between 0 and ${d.toFixed(2)} s, the replay's length (it starts at ${o.from} s).`;
  if (o.to > d + 1e-9) return `The range must end by ${d.toFixed(2)} s, the replay's length (it ends at ${o.to} s).`;
  if (o.to < o.from) return `The range ends (${o.to} s) before it starts (${o.from} s).`;
  const n = frameCountOf(o);
  if (n > limits.maxFrames) {
    return `${n.toLocaleString('en')} frames is too many for one export (at most ${limits.maxFrames.toLocaleString('en')}): choose a lower frame rate or a shorter range.`;
  }
  return null;
}

/** Frames from `from` to `to` at `fps`: t_k = from + k / fps. */
export function frameCountOf(o: SampleOptions): number {
  return Math.floor((o.to - o.from) * o.fps + 1e-9) + 1;
}

const wrap = (a: number): number => a - 2 * Math.PI * Math.round(a / (2 * Math.PI));

/** The trace's rod angles per trace frame, unwrapped so that each is continuous in time. */
function traceAngles(trace: Trace, rig: Rig): Float64Array {
  const { frames, stride, frameCount } = trace;
  const out = new Float64Array(frameCount * rig.rodCount);
  for (let f = 0; f < frameCount; f++) {
    const p = f * stride + 4;
    for (let r = 0; r < rig.rodCount; r++) {
      const b = rig.base[r]!;
      const t = rig.tip[r]!;
      const a = Math.atan2(frames[p + 2 * t + 1]! - frames[p + 2 * b + 1]!, frames[p + 2 * t]! - frames[p + 2 * b]!);
      out[f * rig.rodCount + r] = f === 0 ? a : out[(f - 1) * rig.rodCount + r]! + wrap(a - out[(f - 1) * rig.rodCount + r]!);
    }
  }
  return out;
}

/** Node positions from the reference rod's base node and every rod's angle (forward kinematics). */
export function poseFromAngles(rig: Rig, baseX: number, baseY: number, angles: ArrayLike<number>): Float64Array {
  const nodes = new Float64Array(2 * rig.nodeCount);
  const b0 = rig.base[rig.reference]!;
  nodes[2 * b0] = baseX;
  nodes[2 * b0 + 1] = baseY;
  for (const r of rig.order) {
    const b = rig.base[r]!;
    const t = rig.tip[r]!;
    nodes[2 * t] = nodes[2 * b]! + rig.length[r]! * Math.cos(angles[r]!);
    nodes[2 * t + 1] = nodes[2 * b + 1]! + rig.length[r]! * Math.sin(angles[r]!);
  }
  return nodes;
}

/** Samples `trace` (of `figure`) at `o.fps` over `o.from`…`o.to`; check the options first ({@link checkSampling}). */
export function sampleMotion(trace: Trace, figure: FigureSpec, o: SampleOptions, limits: Limits = DEFAULT_LIMITS): Motion {
  const problem = checkSampling(trace, o, limits);
  if (problem) throw new RangeError(problem);
  const rig = rigOf(figure);
  if (rig.nodeCount !== trace.nodeCount) throw new Error(`the trace has ${trace.nodeCount} nodes; the figure has ${rig.nodeCount}`);
  const all = traceAngles(trace, rig);
  const { frames, stride, frameCount } = trace;
  const rods = rig.rodCount;
  const b0 = rig.base[rig.reference]!;
  const joints = trace.senseLen - trace.nodeCount - 2;
  const count = frameCountOf(o);
  const times = new Float64Array(count);
  const angles: Float64Array[] = [];
  const nodes: Float64Array[] = [];
  const com: Float64Array[] = [];
  const contacts: boolean[][] = [];
  for (let k = 0; k < count; k++) {
    const t = Math.min(o.from + k / o.fps, trace.duration);
    times[k] = t;
    const i = Math.max(0, frameIndexAt(trace, t));
    const j = Math.min(frameCount - 1, i + 1);
    const ta = frames[i * stride]!;
    const tb = frames[j * stride]!;
    const u = j > i && tb > ta ? Math.min(1, Math.max(0, (t - ta) / (tb - ta))) : 0;
    const at = (f: number, q: number): number => frames[f * stride + q]!;
    const lerp = (q: number): number => (u === 0 ? at(i, q) : at(i, q) + (at(j, q) - at(i, q)) * u);
    const ang = new Float64Array(rods);
    for (let r = 0; r < rods; r++) {
      const a = all[i * rods + r]!;
      ang[r] = u === 0 ? a : a + (all[j * rods + r]! - a) * u;
    }
    angles.push(ang);
    if (u === 0) nodes.push(frames.slice(i * stride + 4, i * stride + 4 + 2 * rig.nodeCount));
    else nodes.push(poseFromAngles(rig, lerp(4 + 2 * b0), lerp(5 + 2 * b0), ang));
    com.push(Float64Array.of(lerp(2), lerp(3)));
    const s0 = i * stride + 4 + 2 * trace.nodeCount + joints;
    contacts.push(Array.from({ length: trace.nodeCount }, (_, n) => frames[s0 + n]! > 0));
  }
  return {
    name: figure.name,
    rig,
    fps: o.fps,
    from: o.from,
    to: o.to,
    times,
    angles,
    nodes,
    com,
    contacts,
    rest: { angles: all.slice(0, rods), nodes: frames.slice(4, 4 + 2 * rig.nodeCount) },
    noTouch: [...(figure.noTouch ?? [])],
    valid: trace.valid,
  };
}

/** Rest-pose vector from node `from` to node `to` (m). */
export function restVector(m: Motion, from: number, to: number): [number, number] {
  const n = m.rest.nodes;
  return [n[2 * to]! - n[2 * from]!, n[2 * to + 1]! - n[2 * from + 1]!];
}

/** A rod's joint rotation in frame `k` relative to its parent's, both measured from the rest pose (rad). */
export function jointRotation(m: Motion, k: number, rod: number): number {
  const d = (r: number): number => m.angles[k]![r]! - m.rest.angles[r]!;
  const p = m.rig.parent[rod]!;
  return p < 0 ? d(rod) : d(rod) - d(p);
}

/** Children of each rod in the hierarchy, in walk order. */
export function childrenOf(rig: Rig): number[][] {
  const out = rig.parent.map(() => [] as number[]);
  for (const r of rig.order) if (rig.parent[r]! >= 0) out[rig.parent[r]!]!.push(r);
  return out;
}

/** Whether a joint sits on the rod's tip (else the rod ends in an end site). */
export function tipHasJoint(rig: Rig, children: number[][], rod: number): boolean {
  return children[rod]!.some((c) => rig.base[c] === rig.tip[rod]);
}

/** The bounds of every node over the motion's frames (m). */
export function motionExtent(m: Motion): { minX: number; maxX: number; minY: number; maxY: number } {
  let minX = Infinity;
  let maxX = -Infinity;
  let minY = 0;
  let maxY = -Infinity;
  for (const n of m.nodes) {
    for (let i = 0; i + 1 < n.length; i += 2) {
      minX = Math.min(minX, n[i]!);
      maxX = Math.max(maxX, n[i]!);
      minY = Math.min(minY, n[i + 1]!);
      maxY = Math.max(maxY, n[i + 1]!);
    }
  }
  return { minX, maxX, minY, maxY };
}
