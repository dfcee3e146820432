/** Hit testing in screen space (CSS pixels): the node or rod under the pointer. */
import type { Point } from './model';

export type Hit = { kind: 'node'; index: number } | { kind: 'rod'; index: number } | null;

/** Squared distance from p to the segment a–b. */
export function segmentDistance2(p: Point, a: Point, b: Point): number {
  const dx = b.x - a.x;
  const dy = b.y - a.y;
  const len2 = dx * dx + dy * dy;
  const t = len2 > 0 ? Math.max(0, Math.min(1, ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2)) : 0;
  const x = a.x + t * dx - p.x;
  const y = a.y + t * dy - p.y;
  return x * x + y * y;
}

/**
 * Nodes win over rods (a node sits on its rods' ends); the nearest within the radius
 * wins. `nodes` and `p` are in the same (screen) coordinates.
 */
export function hitTest(
  p: Point,
  nodes: readonly Point[],
  rods: readonly { a: number; b: number }[],
  nodeRadius = 12,
  rodRadius = 8,
  exclude: number | null = null,
): Hit {
  let best = -1;
  let bestD = nodeRadius * nodeRadius;
  nodes.forEach((n, i) => {
    if (i === exclude) return;
    const d = (n.x - p.x) ** 2 + (n.y - p.y) ** 2;
    if (d <= bestD) {
      bestD = d;
      best = i;
    }
  });
  if (best >= 0) return { kind: 'node', index: best };
  let rod = -1;
  let rodD = rodRadius * rodRadius;
  rods.forEach((r, i) => {
    const a = nodes[r.a];
    const b = nodes[r.b];
    if (!a || !b) return;
    const d = segmentDistance2(p, a, b);
    if (d <= rodD) {
      rodD = d;
      rod = i;
    }
  });
  return rod >= 0 ? { kind: 'rod', index: rod } : null;
}
