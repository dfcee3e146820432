/**
 * glTF 2.0 binary (.glb): the figure as a node hierarchy with node animation, and a box
 * for each rod, so it plays in any glTF viewer and imports into Blender and game engines.
 *
 * The hierarchy is the BVH one (web/src/export/bvh.ts): a node per rod at its base node,
 * the reference rod's node the root, nodes `rod_N_end` at the tips that carry no joint.
 * Units are metres, y up, the motion in the xy plane (glTF's own convention: right-handed,
 * +z toward the viewer). The root's translation and every rod node's rotation (about z)
 * are animated, one keyframe per frame, LINEAR; times start at 0 at the range's start.
 * glTF stores 32-bit floats.
 */
import { childrenOf, jointRotation, type Motion, restVector, tipHasJoint } from './motion';

/** Cross-section of a rod's box (m): width in the plane and depth along z. */
const ROD_WIDTH = 0.04;
const ROD_DEPTH = 0.04;

type Vec3 = [number, number, number];

interface Accessor {
  bufferView: number;
  componentType: number;
  count: number;
  type: string;
  min?: number[];
  max?: number[];
}

const sub = (a: Vec3, b: Vec3): Vec3 => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const cross = (a: Vec3, b: Vec3): Vec3 => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const dot = (a: Vec3, b: Vec3): number => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

/** A box from the origin to `(vx, vy, 0)`, `ROD_WIDTH` × `ROD_DEPTH` across: positions, flat normals, indices. */
function rodBox(vx: number, vy: number): { positions: number[]; normals: number[]; indices: number[] } {
  const len = Math.hypot(vx, vy);
  const u: Vec3 = [vx / len, vy / len, 0];
  const n: Vec3 = [-u[1], u[0], 0];
  const z: Vec3 = [0, 0, 1];
  const c: Vec3 = [vx / 2, vy / 2, 0];
  const axes: [Vec3, number][] = [
    [u, len / 2],
    [n, ROD_WIDTH / 2],
    [z, ROD_DEPTH / 2],
  ];
  const positions: number[] = [];
  const normals: number[] = [];
  const indices: number[] = [];
  for (let i = 0; i < 3; i++) {
    for (const s of [1, -1]) {
      const [e, h] = axes[i]!;
      const [a, ha] = axes[(i + 1) % 3]!;
      const [b, hb] = axes[(i + 2) % 3]!;
      const normal: Vec3 = [s * e[0], s * e[1], s * e[2]];
      const at = (p: number, q: number): Vec3 => [0, 1, 2].map((k) => c[k]! + normal[k]! * h + a[k]! * ha * p + b[k]! * hb * q) as Vec3;
      const quad = [at(-1, -1), at(1, -1), at(1, 1), at(-1, 1)];
      const first = positions.length / 3;
      for (const p of quad) positions.push(...p);
      for (let k = 0; k < 4; k++) normals.push(...normal);
      const outward = dot(cross(sub(quad[1]!, quad[0]!), sub(quad[2]!, quad[0]!)), normal) > 0;
      indices.push(...(outward ? [0, 1, 2, 0, 2, 3] : [0, 2, 1, 0, 3, 2]).map((k) => first + k));
    }
  }
  return { positions, normals, indices };
}

/** The motion as a .glb file. */
export function writeGlb(m: Motion, generator = 'EvoMotion'): Uint8Array {
  const { rig } = m;
  const children = childrenOf(rig);
  const chunks: Uint8Array[] = [];
  let byteLength = 0;
  const bufferViews: { buffer: 0; byteOffset: number; byteLength: number; target?: number }[] = [];
  const accessors: Accessor[] = [];
  const addView = (data: Float32Array | Uint16Array, target?: number): number => {
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    bufferViews.push({ buffer: 0, byteOffset: byteLength, byteLength: bytes.byteLength, ...(target ? { target } : {}) });
    chunks.push(bytes);
    byteLength += bytes.byteLength;
    const pad = (4 - (byteLength % 4)) % 4;
    if (pad) {
      chunks.push(new Uint8Array(pad));
      byteLength += pad;
    }
    return bufferViews.length - 1;
  };
  const addAccessor = (data: Float32Array | Uint16Array, type: string, withBounds: boolean, target?: number): number => {
    const size = { SCALAR: 1, VEC3: 3, VEC4: 4 }[type]!;
    const acc: Accessor = {
      bufferView: addView(data, target),
      componentType: data instanceof Float32Array ? 5126 : 5123,
      count: data.length / size,
      type,
    };
    if (withBounds) {
      const min = new Array<number>(size).fill(Infinity);
      const max = new Array<number>(size).fill(-Infinity);
      for (let i = 0; i < data.length; i++) {
        min[i % size] = Math.min(min[i % size]!, data[i]!);
        max[i % size] = Math.max(max[i % size]!, data[i]!);
      }
      acc.min = min;
      acc.max = max;
    }
    accessors.push(acc);
    return accessors.length - 1;
  };

  const meshes = rig.names.map((name, r) => {
    const [vx, vy] = restVector(m, rig.base[r]!, rig.tip[r]!);
    const box = rodBox(vx, vy);
    return {
      name,
      primitives: [
        {
          attributes: {
            POSITION: addAccessor(Float32Array.from(box.positions), 'VEC3', true, 34962),
            NORMAL: addAccessor(Float32Array.from(box.normals), 'VEC3', false, 34962),
          },
          indices: addAccessor(Uint16Array.from(box.indices), 'SCALAR', false, 34963),
          material: 0,
        },
      ],
    };
  });

  interface GltfNode {
    name: string;
    translation?: Vec3;
    mesh?: number;
    children?: number[];
  }
  const nodes: GltfNode[] = [{ name: safeName(m.name), children: [1] }];
  const nodeOfRod = new Array<number>(rig.rodCount).fill(-1);
  const b0 = rig.base[rig.reference]!;
  const addJoint = (r: number): number => {
    const index = nodes.length;
    nodeOfRod[r] = index;
    const p = rig.parent[r]!;
    const [ox, oy] = p < 0 ? [m.rest.nodes[2 * b0]!, m.rest.nodes[2 * b0 + 1]!] : restVector(m, rig.base[p]!, rig.base[r]!);
    const node: GltfNode = { name: rig.names[r]!, translation: [ox, oy, 0], mesh: r };
    nodes.push(node);
    const kids: number[] = [];
    for (const c of children[r]!) kids.push(addJoint(c));
    if (!tipHasJoint(rig, children, r)) {
      const [ex, ey] = restVector(m, rig.base[r]!, rig.tip[r]!);
      kids.push(nodes.length);
      nodes.push({ name: `${rig.names[r]}_end`, translation: [ex, ey, 0] });
    }
    if (kids.length) node.children = kids;
    return index;
  };
  addJoint(rig.reference);

  const frames = m.times.length;
  const times = Float32Array.from(m.times, (t) => t - m.from);
  const input = addAccessor(times, 'SCALAR', true);
  const rootTranslation = new Float32Array(3 * frames);
  for (let k = 0; k < frames; k++) {
    rootTranslation[3 * k] = m.nodes[k]![2 * b0]!;
    rootTranslation[3 * k + 1] = m.nodes[k]![2 * b0 + 1]!;
  }
  const samplers = [{ input, output: addAccessor(rootTranslation, 'VEC3', false), interpolation: 'LINEAR' }];
  const channels = [{ sampler: 0, target: { node: nodeOfRod[rig.reference]!, path: 'translation' } }];
  for (const r of rig.order) {
    const q = new Float32Array(4 * frames);
    for (let k = 0; k < frames; k++) {
      const a = jointRotation(m, k, r) / 2;
      q[4 * k + 2] = Math.sin(a);
      q[4 * k + 3] = Math.cos(a);
    }
    samplers.push({ input, output: addAccessor(q, 'VEC4', false), interpolation: 'LINEAR' });
    channels.push({ sampler: samplers.length - 1, target: { node: nodeOfRod[r]!, path: 'rotation' } });
  }

  const json = {
    asset: { version: '2.0', generator },
    scene: 0,
    scenes: [{ name: safeName(m.name), nodes: [0] }],
    nodes,
    meshes,
    materials: [{ name: 'rod', pbrMetallicRoughness: { baseColorFactor: [0.22, 0.74, 0.97, 1], metallicFactor: 0, roughnessFactor: 0.6 } }],
    animations: [{ name: 'motion', samplers, channels }],
    accessors,
    bufferViews,
    buffers: [{ byteLength }],
  };
  return glb(json, chunks, byteLength);
}

/** A name for a node or scene: ASCII letters, digits and underscores. */
export function safeName(name: string): string {
  return (
    name
      .normalize('NFKD')
      .replace(/[^\w]+/g, '_')
      .replace(/^_+|_+$/g, '') || 'figure'
  );
}

function glb(json: unknown, chunks: Uint8Array[], binLength: number): Uint8Array {
  let text = JSON.stringify(json);
  while (new TextEncoder().encode(text).length % 4) text += ' ';
  const jsonBytes = new TextEncoder().encode(text);
  const total = 12 + 8 + jsonBytes.length + 8 + binLength;
  const out = new Uint8Array(total);
  const view = new DataView(out.buffer);
  view.setUint32(0, 0x46546c67, true); // "glTF"
  view.setUint32(4, 2, true);
  view.setUint32(8, total, true);
  view.setUint32(12, jsonBytes.length, true);
  view.setUint32(16, 0x4e4f534a, true); // "JSON"
  out.set(jsonBytes, 20);
  let at = 20 + jsonBytes.length;
  view.setUint32(at, binLength, true);
  view.setUint32(at + 4, 0x004e4942, true); // "BIN\0"
  at += 8;
  for (const c of chunks) {
    out.set(c, at);
    at += c.length;
  }
  return out;
}
