/**
 * Lottie JSON (Bodymovin), for web and motion designers: plays in lottie-web and the
 * other Lottie players.
 *
 * The figure as parented shape layers, one per rod (named `rod_N`, also its layer id), in
 * the rod hierarchy of the BVH and glTF exports: each layer draws its rod along its own
 * +x axis from its anchor (a round-capped stroke and a dot at the tip), the reference rod's
 * layer carries the position (split x/y) and the absolute rotation, every other layer its
 * joint angle relative to its parent (so an animator can re-pose a joint). One keyframe
 * per frame, linear. Lottie's space is pixels with y down and clockwise rotation; the
 * export maps metres at `scale` px/m (the composition's size follows the motion's extent)
 * and turns angles into −degrees. A static ground line is the bottom layer.
 */
import { motionExtent, type Motion } from './motion';

export interface LottieOptions {
  /** Pixels per metre (default: 200, less if the motion would not fit 2,048 px). */
  scale?: number;
}

/** Where the motion's metres land in the composition: px = (x − x0)·s, py = (y1 − y)·s. */
export interface LottieView {
  width: number;
  height: number;
  scale: number;
  x0: number;
  y1: number;
}

const MARGIN = 0.3;
const MAX_SIDE = 2048;

export function lottieView(m: Motion, options: LottieOptions = {}): LottieView {
  const e = motionExtent(m);
  const spanX = e.maxX - e.minX + 2 * MARGIN;
  const spanY = e.maxY - e.minY + 2 * MARGIN;
  const scale = options.scale ?? Math.min(200, MAX_SIDE / spanX, MAX_SIDE / spanY);
  return { width: Math.ceil(spanX * scale), height: Math.ceil(spanY * scale), scale, x0: e.minX - MARGIN, y1: e.maxY + MARGIN };
}

const ROD = [0.22, 0.74, 0.97, 1];
const NODE = [0.97, 0.98, 0.99, 1];
const GROUND = [0.39, 0.45, 0.55, 1];
const round = (x: number): number => Math.round(x * 1e9) / 1e9;

const still = (k: unknown) => ({ a: 0, k });

/** Keyframes of one value per frame, linear between them. */
function keyed(values: number[]) {
  if (values.length === 1) return still(round(values[0]!));
  return {
    a: 1,
    k: values.map((v, t) =>
      t + 1 < values.length ? { t, s: [round(v)], i: { x: [1], y: [1] }, o: { x: [0], y: [0] } } : { t, s: [round(v)] },
    ),
  };
}

const transform = (extra: Record<string, unknown>) => ({
  o: still(100),
  r: still(0),
  p: still([0, 0, 0]),
  a: still([0, 0, 0]),
  s: still([100, 100, 100]),
  ...extra,
});

const groupTransform = () => ({
  ty: 'tr',
  p: still([0, 0]),
  a: still([0, 0]),
  s: still([100, 100]),
  r: still(0),
  o: still(100),
  sk: still(0),
  sa: still(0),
  nm: 'Transform',
});

const line = (x0: number, y0: number, x1: number, y1: number, width: number, color: number[], cap: number) => ({
  ty: 'gr',
  nm: 'line',
  it: [
    {
      ty: 'sh',
      nm: 'path',
      ks: still({
        i: [
          [0, 0],
          [0, 0],
        ],
        o: [
          [0, 0],
          [0, 0],
        ],
        v: [
          [round(x0), round(y0)],
          [round(x1), round(y1)],
        ],
        c: false,
      }),
    },
    { ty: 'st', nm: 'stroke', c: still(color), o: still(100), w: still(width), lc: cap, lj: 2, ml: 4 },
    groupTransform(),
  ],
});

const dot = (x: number, d: number) => ({
  ty: 'gr',
  nm: 'node',
  it: [
    { ty: 'el', nm: 'dot', p: still([round(x), 0]), s: still([d, d]), d: 1 },
    { ty: 'fl', nm: 'fill', c: still(NODE), o: still(100), r: 1 },
    groupTransform(),
  ],
});

export function writeLottie(m: Motion, options: LottieOptions = {}): { json: string; view: LottieView } {
  const view = lottieView(m, options);
  const { rig } = m;
  const s = view.scale;
  const frames = m.times.length;
  const deg = 180 / Math.PI;
  const b0 = rig.base[rig.reference]!;
  const rodWidth = Math.max(2, Math.min(14, 0.05 * s));
  const layerIndex = (r: number): number => r + 1;
  const layers: unknown[] = [];
  for (const r of rig.order) {
    const p = rig.parent[r]!;
    const ks =
      p < 0
        ? transform({
            p: {
              s: true,
              x: keyed(m.nodes.map((n) => (n[2 * b0]! - view.x0) * s)),
              y: keyed(m.nodes.map((n) => (view.y1 - n[2 * b0 + 1]!) * s)),
            },
            r: keyed(m.angles.map((a) => -a[r]! * deg)),
          })
        : transform({
            // A child sits on its parent's tip, or on the reference rod's node a.
            p: still([rig.base[r] === rig.tip[p] ? round(rig.length[p]! * s) : 0, 0, 0]),
            r: keyed(m.angles.map((a) => -(a[r]! - a[p]!) * deg)),
          });
    layers.push({
      ddd: 0,
      ind: layerIndex(r),
      ty: 4,
      nm: rig.names[r],
      ln: rig.names[r],
      ...(p < 0 ? {} : { parent: layerIndex(p) }),
      sr: 1,
      ks,
      ao: 0,
      shapes: [dot(rig.length[r]! * s, rodWidth * 1.4), line(0, 0, rig.length[r]! * s, 0, rodWidth, ROD, 2)],
      ip: 0,
      op: frames,
      st: 0,
      bm: 0,
    });
  }
  const gy = view.y1 * s;
  layers.push({
    ddd: 0,
    ind: rig.rodCount + 1,
    ty: 4,
    nm: 'ground',
    ln: 'ground',
    sr: 1,
    ks: transform({}),
    ao: 0,
    shapes: [line(0, gy, view.width, gy, 2, GROUND, 1)],
    ip: 0,
    op: frames,
    st: 0,
    bm: 0,
  });
  const doc = {
    v: '5.7.4',
    fr: m.fps,
    ip: 0,
    op: frames,
    w: view.width,
    h: view.height,
    nm: m.name,
    ddd: 0,
    assets: [],
    layers,
    meta: {
      g: 'EvoMotion',
      d: `${m.name}: t = ${m.from}–${m.times.at(-1)} s of the motion at ${m.fps} fps, ${round(s)} px per metre; frame 0 is t = ${m.from} s.`,
    },
  };
  return { json: JSON.stringify(doc), view };
}
