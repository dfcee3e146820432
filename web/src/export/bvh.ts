/**
 * BVH (Biovision hierarchy), the motion-capture format Blender, MotionBuilder and most
 * retargeting tools import.
 *
 * One joint per rod, at the rod's base node (the node it shares with its parent rod); the
 * reference rod is the ROOT, at its node a. A joint's OFFSET is the rest-pose vector from its
 * parent joint (zero for rods on the reference rod's node a, the reference rod itself for
 * rods on its node b); a rod with nothing on its tip ends in an End Site at the rod's rest
 * vector. The rest pose is the figure at t = 0. Units are metres, y up, the motion in the
 * xy plane: the ROOT carries Xposition Yposition Zposition (z = 0) and every joint
 * Zrotation Xrotation Yrotation (x and y always 0), degrees, counter-clockwise seen from +z.
 */
import { childrenOf, jointRotation, type Motion, restVector, tipHasJoint } from './motion';

const num = (x: number, digits: number): string => {
  const s = x.toFixed(digits);
  return /^-0\.?0*$/.test(s) ? s.slice(1) : s;
};
const POS = 9;
const DEG = 9;

export function writeBvh(m: Motion): string {
  const { rig } = m;
  const children = childrenOf(rig);
  const lines: string[] = ['HIERARCHY'];
  const ind = (d: number): string => '  '.repeat(d);
  const channelOrder: number[] = [];
  const joint = (r: number, depth: number): void => {
    const isRoot = rig.parent[r]! < 0;
    const p = rig.parent[r]!;
    const [ox, oy] = isRoot ? [0, 0] : restVector(m, rig.base[p]!, rig.base[r]!);
    lines.push(`${ind(depth)}${isRoot ? 'ROOT' : 'JOINT'} ${rig.names[r]}`, `${ind(depth)}{`);
    lines.push(`${ind(depth + 1)}OFFSET ${num(ox, POS)} ${num(oy, POS)} ${num(0, POS)}`);
    lines.push(
      `${ind(depth + 1)}CHANNELS ${isRoot ? '6 Xposition Yposition Zposition Zrotation Xrotation Yrotation' : '3 Zrotation Xrotation Yrotation'}`,
    );
    channelOrder.push(r);
    for (const c of children[r]!) joint(c, depth + 1);
    if (!tipHasJoint(rig, children, r)) {
      const [ex, ey] = restVector(m, rig.base[r]!, rig.tip[r]!);
      lines.push(`${ind(depth + 1)}End Site`, `${ind(depth + 1)}{`);
      lines.push(`${ind(depth + 2)}OFFSET ${num(ex, POS)} ${num(ey, POS)} ${num(0, POS)}`, `${ind(depth + 1)}}`);
    }
    lines.push(`${ind(depth)}}`);
  };
  joint(rig.reference, 0);
  lines.push('MOTION', `Frames: ${m.times.length}`, `Frame Time: ${num(1 / m.fps, 9)}`);
  const b0 = rig.base[rig.reference]!;
  const deg = 180 / Math.PI;
  for (let k = 0; k < m.times.length; k++) {
    const n = m.nodes[k]!;
    const row: string[] = [num(n[2 * b0]!, POS), num(n[2 * b0 + 1]!, POS), num(0, POS)];
    for (const r of channelOrder) row.push(num(jointRotation(m, k, r) * deg, DEG), '0', '0');
    lines.push(row.join(' '));
  }
  return `${lines.join('\n')}\n`;
}
