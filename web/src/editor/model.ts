/**
 * The rod editor's document and its pure edits, and the two-way translation between a
 * drawing (node positions) and the core's figure model (rod lengths and angles).
 *
 * A drawing is nodes at positions (metres, y up) and rods between them. The figure the
 * core takes has, per rod, a length (= the drawn distance) and an angle: absolute for
 * the reference rod (from node a to node b), otherwise the joint angle relative to the
 * parent rod (the neighbour one step closer to the reference rod), measured pointing
 * away from the node the two share. The core places the pose standing on y = 0 with its
 * centre of mass at x = 0; {@link placeStanding} does the same here, so the drawn pose
 * is the initial pose.
 *
 * No DOM: the rod editor (rod/) and the unit tests use this.
 */
import type { Figure, Rod } from '../config/schema';
import type { FigureError } from '../generated/core-types';

export interface Point {
  x: number;
  y: number;
}

export interface EditorRod {
  a: number;
  b: number;
  mass: number;
  /** Joint limits, rad (ignored for the reference rod). */
  min: number;
  max: number;
}

export interface EditorDoc {
  name: string;
  nodes: Point[];
  rods: EditorRod[];
  reference: number;
  /** Must-not-touch nodes, ascending. */
  noTouch: number[];
}

/** An editor-side problem, shaped like the core's `validate_figure` errors. */
export type FigureIssue = FigureError;

/** Largest figure the editor lets one draw (the core accepts 16 rods; more is shown as an error). */
export const EDITOR_MAX_RODS = 24;
export const DEFAULT_MASS = 1;
export const FULL_TURN: [number, number] = [-Math.PI, Math.PI];
/** Shortest rod the editor makes (m): shorter drags do not add a rod. */
export const MIN_ROD_LENGTH = 0.05;

const TAU = 2 * Math.PI;

/** Wraps an angle into (−π, π]. */
export function wrapAngle(a: number): number {
  let r = a % TAU;
  if (r <= -Math.PI) r += TAU;
  else if (r > Math.PI) r -= TAU;
  return r;
}

/**
 * The representative of angle `a` (mod 2π) that lies in [min, max] if one does, else the
 * one closest to that interval. Keeps a drawn joint inside its limits whatever way round.
 */
export function angleWithin(a: number, min: number, max: number): number {
  const lo = Math.min(min, max);
  const hi = Math.max(min, max);
  const mid = (lo + hi) / 2;
  // The representative nearest the middle of the limits.
  const k = Math.round((mid - a) / TAU);
  const cand = a + k * TAU;
  if (cand >= lo - 1e-12 && cand <= hi + 1e-12) return cand;
  const dist = (x: number): number => (x < lo ? lo - x : x > hi ? x - hi : 0);
  const best = [cand - TAU, cand, cand + TAU].reduce((p, q) => (dist(q) < dist(p) ? q : p));
  return best;
}

/** Kinematic order of a figure's tree: what the core's `Figure::validate` computes. */
export interface Topology {
  order: number[];
  parent: number[];
  /** Node each rod shares with its parent (reference rod: node a). */
  base: number[];
  /** Other node of each rod (reference rod: node b). */
  tip: number[];
}

/**
 * The breadth-first tree from the reference rod, exactly as the core builds it; null if
 * the rods do not form one tree around the reference rod.
 */
export function topologyOf(rods: readonly { a: number; b: number }[], reference: number, nodeCount: number): Topology | null {
  const t = partialTopology(rods, reference, nodeCount);
  return t && t.order.length === rods.length ? t : null;
}

/**
 * The same breadth-first walk, stopping where the tree does: rods it cannot reach (loose
 * parts, rods that close a loop) are left out of `order` and have parent −1.
 */
export function partialTopology(rods: readonly { a: number; b: number }[], reference: number, nodeCount: number): Topology | null {
  const n = rods.length;
  if (n === 0 || reference < 0 || reference >= n) return null;
  const NONE = -1;
  const parent = new Array<number>(n).fill(NONE);
  const base = new Array<number>(n).fill(NONE);
  const tip = new Array<number>(n).fill(NONE);
  const nodeParent = new Array<number>(nodeCount).fill(NONE);
  const ref = rods[reference]!;
  if (ref.a >= nodeCount || ref.b >= nodeCount || ref.a === ref.b) return null;
  parent[reference] = reference;
  base[reference] = ref.a;
  tip[reference] = ref.b;
  nodeParent[ref.a] = reference;
  nodeParent[ref.b] = reference;
  const order = [reference];
  for (let head = 0; head < order.length; head++) {
    const p = order[head]!;
    for (let i = 0; i < n; i++) {
      if (parent[i] !== NONE) continue;
      const r = rods[i]!;
      let shared: [number, number] | null = null;
      if (r.a === tip[p] || (r.a === base[p] && p === reference)) shared = [r.a, r.b];
      else if (r.b === tip[p] || (r.b === base[p] && p === reference)) shared = [r.b, r.a];
      if (!shared) continue;
      const [s, t] = shared;
      if (t >= nodeCount || nodeParent[t] !== NONE) continue; // a loop
      parent[i] = nodeParent[s]!;
      base[i] = s;
      tip[i] = t;
      nodeParent[t] = i;
      order.push(i);
    }
  }
  return { order, parent, base, tip };
}

const angleOf = (from: Point, to: Point): number => Math.atan2(to.y - from.y, to.x - from.x);
const dist = (p: Point, q: Point): number => Math.hypot(q.x - p.x, q.y - p.y);

/**
 * Problems the editor finds itself: those the core cannot be asked about, because a
 * figure of n rods numbers its nodes 0…n and a drawing with loose parts has more nodes.
 * Messages follow the core's wording.
 */
export function structuralIssues(doc: EditorDoc): FigureIssue[] {
  const issues: FigureIssue[] = [];
  const n = doc.rods.length;
  if (n === 0) return [{ kind: 'empty', rod: null, node: null, message: 'The figure has no rods; add at least one.' }];
  const v = doc.nodes.length;
  // Union-find: cycles and components.
  const root = Array.from({ length: v }, (_, i) => i);
  const find = (k: number): number => {
    while (root[k] !== k) {
      root[k] = root[root[k]!]!;
      k = root[k]!;
    }
    return k;
  };
  doc.rods.forEach((r, i) => {
    const x = find(r.a);
    const y = find(r.b);
    if (x === y) {
      issues.push({
        kind: 'cycle',
        rod: i,
        node: null,
        message: `Rod ${i} closes a loop: nodes ${r.a} and ${r.b} are already connected. Figures must be trees.`,
      });
    } else root[x] = y;
  });
  const ref = doc.rods[doc.reference];
  const refRoot = ref ? find(ref.a) : -1;
  doc.rods.forEach((r, i) => {
    if (find(r.a) !== refRoot && !issues.some((e) => e.rod === i)) {
      issues.push({
        kind: 'disconnected',
        rod: i,
        node: null,
        message: `Rod ${i} is not connected to the reference rod ${doc.reference}.`,
      });
    }
  });
  return issues;
}

/** True when the core can be asked about the drawing (its nodes number at most rods + 1). */
export const coreCanCheck = (doc: EditorDoc): boolean => doc.rods.length > 0 && doc.nodes.length <= doc.rods.length + 1;

/**
 * The figure the drawing stands for. Rod lengths are the drawn distances; angles come
 * from the drawing through the tree from the reference rod.
 */
export function docToFigure(doc: EditorDoc, prior?: Figure): Figure {
  const topo = partialTopology(doc.rods, doc.reference, doc.nodes.length);
  const abs = doc.rods.map((r) => angleOf(doc.nodes[r.a]!, doc.nodes[r.b]!));
  if (topo) {
    for (const i of topo.order) abs[i] = angleOf(doc.nodes[topo.base[i]!]!, doc.nodes[topo.tip[i]!]!);
  }
  const rods: Rod[] = doc.rods.map((r, i) => {
    let angle: number;
    if (i === doc.reference) angle = abs[i]!;
    else if (topo && topo.parent[i]! >= 0) angle = angleWithin(abs[i]! - abs[topo.parent[i]!]!, r.min, r.max);
    // Outside the tree (a loose part, a rod closing a loop) an angle means nothing; keep
    // it inside the limits so the check reports the real problem.
    else angle = Math.min(Math.max(angleWithin(abs[i]!, r.min, r.max), Math.min(r.min, r.max)), Math.max(r.min, r.max));
    let length = Math.round(dist(doc.nodes[r.a]!, doc.nodes[r.b]!) * 1e9) / 1e9;
    // A rod the edit did not touch keeps its exact numbers (drawing and measuring again
    // would change the last bits, and with them the simulation).
    const old = prior?.rods[i];
    if (old && old.a === r.a && old.b === r.b && Math.abs(old.length - length) < 1e-9 && Math.abs(old.angle - angle) < 1e-9) {
      length = old.length;
      angle = old.angle;
    }
    return { a: r.a, b: r.b, length, mass: r.mass, angle, min: r.min, max: r.max };
  });
  return { name: doc.name, rods, reference: doc.reference, noTouch: [...doc.noTouch] };
}

/**
 * A drawing of a figure in its initial pose (the core's `initial_nodes`, computed the
 * same way). A figure whose rods do not form a tree is drawn rod by rod with absolute
 * angles, so the editor can still show and fix it.
 */
export function figureToDoc(figure: Figure): EditorDoc {
  const nodeCount = Math.max(figure.rods.length + 1, ...figure.rods.flatMap((r) => [r.a + 1, r.b + 1]));
  const nodes: Point[] = Array.from({ length: nodeCount }, () => ({ x: 0, y: 0 }));
  const topo = topologyOf(figure.rods, figure.reference, nodeCount);
  if (topo) {
    const abs = new Array<number>(figure.rods.length).fill(0);
    for (const i of topo.order) {
      const rod = figure.rods[i]!;
      abs[i] = i === figure.reference ? rod.angle : abs[topo.parent[i]!]! + rod.angle;
      const b = nodes[topo.base[i]!]!;
      nodes[topo.tip[i]!] = { x: b.x + Math.cos(abs[i]!) * rod.length, y: b.y + Math.sin(abs[i]!) * rod.length };
    }
  } else {
    const placed = new Set<number>([figure.rods[0]?.a ?? 0]);
    for (let pass = 0; pass < figure.rods.length; pass++) {
      for (const rod of figure.rods) {
        const [from, to] = placed.has(rod.a) ? [rod.a, rod.b] : placed.has(rod.b) ? [rod.b, rod.a] : [-1, -1];
        if (from < 0 || placed.has(to)) continue;
        const sign = from === rod.a ? 1 : -1;
        const p = nodes[from]!;
        nodes[to] = { x: p.x + sign * Math.cos(rod.angle) * rod.length, y: p.y + sign * Math.sin(rod.angle) * rod.length };
        placed.add(to);
      }
    }
  }
  const doc: EditorDoc = {
    name: figure.name,
    nodes,
    rods: figure.rods.map((r) => ({ a: r.a, b: r.b, mass: r.mass, min: r.min ?? -Math.PI, max: r.max ?? Math.PI })),
    reference: figure.reference,
    noTouch: [...new Set(figure.noTouch ?? [])].filter((k) => k < nodeCount).sort((p, q) => p - q),
  };
  return placeStanding(doc);
}

/** Centre of mass of the rods (uniform bars); (0, 0) for no rods. */
export function centreOfMass(doc: EditorDoc): Point {
  let m = 0;
  let x = 0;
  let y = 0;
  for (const r of doc.rods) {
    const a = doc.nodes[r.a]!;
    const b = doc.nodes[r.b]!;
    m += r.mass;
    x += (r.mass * (a.x + b.x)) / 2;
    y += (r.mass * (a.y + b.y)) / 2;
  }
  return m > 0 ? { x: x / m, y: y / m } : { x: 0, y: 0 };
}

/** The pose as the core places it: lowest node on y = 0, centre of mass at x = 0. */
export function placeStanding(doc: EditorDoc): EditorDoc {
  if (doc.nodes.length === 0) return doc;
  const used = new Set(doc.rods.flatMap((r) => [r.a, r.b]));
  const ys = doc.nodes.filter((_, i) => used.has(i) || used.size === 0).map((p) => p.y);
  const low = Math.min(...ys);
  const com = centreOfMass(doc);
  if (Math.abs(low) < 1e-12 && Math.abs(com.x) < 1e-12) return doc;
  return { ...doc, nodes: doc.nodes.map((p) => ({ x: p.x - com.x, y: p.y - low })) };
}

// ----- edits (pure: each returns a new document) -----

/** A rod from node `from` to a new node at `to`, or to an existing node (which may close a loop). */
export function addRod(doc: EditorDoc, from: number, to: Point | number): EditorDoc {
  if (from < 0 || from >= doc.nodes.length) return doc;
  const nodes = [...doc.nodes];
  let target: number;
  if (typeof to === 'number') {
    if (to < 0 || to >= nodes.length || to === from) return doc;
    if (doc.rods.some((r) => (r.a === from && r.b === to) || (r.a === to && r.b === from))) return doc;
    target = to;
  } else {
    target = nodes.length;
    nodes.push({ x: to.x, y: to.y });
  }
  const rods = [...doc.rods, { a: from, b: target, mass: DEFAULT_MASS, min: FULL_TURN[0], max: FULL_TURN[1] }];
  return { ...doc, nodes, rods };
}

export function moveNode(doc: EditorDoc, node: number, to: Point): EditorDoc {
  if (node < 0 || node >= doc.nodes.length) return doc;
  const nodes = doc.nodes.map((p, i) => (i === node ? { x: to.x, y: to.y } : p));
  return { ...doc, nodes };
}

/** Removes nodes that no rod uses, renumbering the rest (and noTouch). */
function pruneNodes(doc: EditorDoc): EditorDoc {
  const used = new Set(doc.rods.flatMap((r) => [r.a, r.b]));
  if (used.size === doc.nodes.length) return doc;
  const map = new Map<number, number>();
  const nodes: Point[] = [];
  doc.nodes.forEach((p, i) => {
    if (used.has(i)) {
      map.set(i, nodes.length);
      nodes.push(p);
    }
  });
  return {
    ...doc,
    nodes,
    rods: doc.rods.map((r) => ({ ...r, a: map.get(r.a)!, b: map.get(r.b)! })),
    noTouch: doc.noTouch.filter((k) => map.has(k)).map((k) => map.get(k)!),
  };
}

/** Deletes a rod (and nodes it leaves loose). The last rod cannot be deleted. */
export function deleteRod(doc: EditorDoc, rod: number): EditorDoc {
  if (rod < 0 || rod >= doc.rods.length || doc.rods.length <= 1) return doc;
  const rods = doc.rods.filter((_, i) => i !== rod);
  let reference = doc.reference;
  if (rod === doc.reference) {
    // The rod that took the reference rod's place in the tree: one sharing its node a, else b, else the first.
    const gone = doc.rods[rod]!;
    const next = rods.findIndex((r) => r.a === gone.a || r.b === gone.a);
    reference =
      next >= 0
        ? next
        : Math.max(
            0,
            rods.findIndex((r) => r.a === gone.b || r.b === gone.b),
          );
  } else if (rod < doc.reference) reference--;
  return pruneNodes({ ...doc, rods, reference });
}

/** Deletes a node and every rod at it (unless that would delete every rod). */
export function deleteNode(doc: EditorDoc, node: number): EditorDoc {
  if (node < 0 || node >= doc.nodes.length) return doc;
  const touching = (r: EditorRod): boolean => r.a === node || r.b === node;
  const rods = doc.rods.filter((r) => !touching(r));
  if (rods.length === 0) return doc;
  let reference: number;
  const ref = doc.rods[doc.reference]!;
  if (touching(ref)) {
    const other = ref.a === node ? ref.b : ref.a;
    reference = Math.max(
      0,
      rods.findIndex((r) => r.a === other || r.b === other),
    );
  } else {
    reference = rods.indexOf(ref);
  }
  return pruneNodes({ ...doc, rods, reference });
}

export interface RodPatch {
  mass?: number;
  min?: number;
  max?: number;
}

export function setRod(doc: EditorDoc, rod: number, patch: RodPatch): EditorDoc {
  if (rod < 0 || rod >= doc.rods.length) return doc;
  return { ...doc, rods: doc.rods.map((r, i) => (i === rod ? { ...r, ...patch } : r)) };
}

/** Nodes on the far side of `rod` from `from` (the rod's other end and all beyond it). */
function sideBeyond(doc: EditorDoc, rod: number, from: number): Set<number> {
  const r = doc.rods[rod]!;
  const start = r.a === from ? r.b : r.a;
  const seen = new Set<number>([start]);
  const stack = [start];
  while (stack.length) {
    const k = stack.pop()!;
    doc.rods.forEach((q, i) => {
      if (i === rod) return;
      const other = q.a === k ? q.b : q.b === k ? q.a : -1;
      if (other >= 0 && !seen.has(other) && other !== from) {
        seen.add(other);
        stack.push(other);
      }
    });
  }
  return seen;
}

/**
 * Sets a rod's length by moving its outer end (away from the reference rod) along the
 * rod, carrying everything attached beyond it.
 */
export function setLength(doc: EditorDoc, rod: number, length: number): EditorDoc {
  if (rod < 0 || rod >= doc.rods.length || !(length > 0) || !Number.isFinite(length)) return doc;
  const r = doc.rods[rod]!;
  const topo = topologyOf(doc.rods, doc.reference, doc.nodes.length);
  const baseNode = topo ? topo.base[rod]! : r.a;
  const tipNode = baseNode === r.a ? r.b : r.a;
  const p = doc.nodes[baseNode]!;
  const q = doc.nodes[tipNode]!;
  const d = dist(p, q);
  const ux = d > 0 ? (q.x - p.x) / d : 1;
  const uy = d > 0 ? (q.y - p.y) / d : 0;
  const dx = p.x + ux * length - q.x;
  const dy = p.y + uy * length - q.y;
  const moving = sideBeyond(doc, rod, baseNode);
  if (moving.has(baseNode)) {
    // A loop: move the end only.
    moving.clear();
    moving.add(tipNode);
  }
  return { ...doc, nodes: doc.nodes.map((n, i) => (moving.has(i) ? { x: n.x + dx, y: n.y + dy } : n)) };
}

/**
 * Makes `rod` the reference rod. A rod that becomes a joint and whose drawn angle lies
 * outside its limits (the old reference rod's limits are unused, often [0, 0]) gets the
 * full turn, so the figure stays valid.
 */
export function setReference(doc: EditorDoc, rod: number): EditorDoc {
  if (rod < 0 || rod >= doc.rods.length || rod === doc.reference) return doc;
  const next = { ...doc, reference: rod };
  const topo = topologyOf(next.rods, rod, next.nodes.length);
  if (!topo) return next;
  const abs = next.rods.map((_, i) => angleOf(next.nodes[topo.base[i]!]!, next.nodes[topo.tip[i]!]!));
  const rods = next.rods.map((r, i) => {
    if (i === rod) return r;
    const rel = angleWithin(abs[i]! - abs[topo.parent[i]!]!, r.min, r.max);
    return rel < Math.min(r.min, r.max) - 1e-9 || rel > Math.max(r.min, r.max) + 1e-9 ? { ...r, min: FULL_TURN[0], max: FULL_TURN[1] } : r;
  });
  return { ...next, rods };
}

export function toggleNoTouch(doc: EditorDoc, node: number): EditorDoc {
  if (node < 0 || node >= doc.nodes.length) return doc;
  const has = doc.noTouch.includes(node);
  const noTouch = has ? doc.noTouch.filter((k) => k !== node) : [...doc.noTouch, node].sort((p, q) => p - q);
  return { ...doc, noTouch };
}

export function rename(doc: EditorDoc, name: string): EditorDoc {
  return { ...doc, name };
}

/** The drawn joint angle of each rod (rad; null for the reference rod or outside a tree). */
export function jointAngles(doc: EditorDoc): (number | null)[] {
  const fig = docToFigure(doc);
  const topo = topologyOf(doc.rods, doc.reference, doc.nodes.length);
  return fig.rods.map((r, i) => (topo && i !== doc.reference ? r.angle : null));
}

/** A one-rod start: a vertical 0.6 m rod. */
export function newDoc(name = 'My figure'): EditorDoc {
  return {
    name,
    nodes: [
      { x: 0, y: 0 },
      { x: 0, y: 0.6 },
    ],
    rods: [{ a: 0, b: 1, mass: DEFAULT_MASS, min: 0, max: 0 }],
    reference: 0,
    noTouch: [],
  };
}
