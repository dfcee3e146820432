/**
 * The rod editor's canvas in two layers, each a function of the state alone. The static
 * layer (backdrop, rods, nodes, labels, centre of mass, the check's offenders) changes
 * only with the drawing, its check or the view, so it is drawn once into a cache; the
 * interactive layer (hover and selection highlights, the rod being added) goes over it
 * on every pointer move. Both are one scene in one order (rods with their highlights,
 * the new rod, nodes, labels, centre of mass): the interactive layer draws that scene
 * with its highlights only inside the few rectangles they touch, so a highlight stays
 * under what the scene draws after it, exactly as on a single canvas.
 */
import type { Camera } from '../../render/camera';
import { drawBackdrop } from '../../render/figure';
import { type FigureCheck, offenders } from '../check';
import { centreOfMass, type EditorDoc, type Point } from '../model';
import { type EditorState, screenOf, shownDoc, type View } from './state';

const COLORS = {
  rod: '#38bdf8',
  rodOutline: '#0c4a6e',
  reference: '#a78bfa',
  bad: '#f87171',
  selected: '#f8fafc',
  rodHover: 'rgba(248, 250, 252, 0.35)',
  nodeHover: 'rgba(248, 250, 252, 0.45)',
  node: '#f8fafc',
  nodeOutline: '#0f1522',
  noTouch: '#f472b6',
  preview: '#fbbf24',
  label: 'rgba(203, 213, 225, 0.8)',
  nodeLabel: 'rgba(148, 163, 184, 0.75)',
  labelBack: 'rgba(15, 21, 34, 0.7)',
  com: '#f97316',
};

const LABEL_FONT = '11px ui-sans-serif, system-ui, sans-serif';

/** What the static layer shows. */
export interface StaticScene {
  doc: EditorDoc;
  check: FigureCheck;
  view: View;
}

export const staticScene = (s: EditorState): StaticScene => ({ doc: shownDoc(s), check: s.history.present.check, view: s.view });

/**
 * Whether the static layer showing `drawn` must be drawn again for `next`. The reducer
 * keeps the drawing, its check and the view by reference unless they change, so a hover
 * or a selection never redraws it.
 */
export const staticLayerStale = (drawn: StaticScene | null, next: StaticScene): boolean =>
  !drawn || drawn.doc !== next.doc || drawn.check !== next.check || drawn.view !== next.view;

export type Tone = 'selected' | 'hover';

/** What the interactive layer adds to the scene. */
export interface Marks {
  /** Highlighted rods and nodes (a selected one is not also hovered). */
  rods: { index: number; tone: Tone }[];
  nodes: { index: number; tone: Tone }[];
  /** The rod being added, in canvas pixels. */
  newRod: { from: Point; to: Point } | null;
}

const NO_MARKS: Marks = { rods: [], nodes: [], newRod: null };

export function marksOf(s: EditorState): Marks {
  const doc = shownDoc(s);
  const marked = (kind: 'rod' | 'node', count: number): Marks['rods'] => {
    const out: Marks['rods'] = [];
    const { selection: sel, hover } = s;
    if (sel?.kind === kind && sel.index < count) out.push({ index: sel.index, tone: 'selected' });
    if (hover?.kind === kind && hover.index < count && !out.some((m) => m.index === hover.index))
      out.push({ index: hover.index, tone: 'hover' });
    return out;
  };
  const d = s.drag;
  let newRod: Marks['newRod'] = null;
  if (d?.kind === 'add' && doc.nodes[d.from]) {
    const cam = s.view.camera;
    newRod = { from: screenOf(cam, doc.nodes[d.from]!), to: screenOf(cam, (d.over === null ? undefined : doc.nodes[d.over]) ?? d.to) };
  }
  return { rods: marked('rod', doc.rods.length), nodes: marked('node', doc.nodes.length), newRod };
}

/** Screen positions and sizes shared by both layers. */
interface Geometry {
  pts: Point[];
  rodWidth: number;
  nodeR: number;
  bad: { rods: Set<number>; nodes: Set<number> };
}

function geometry(scene: StaticScene): Geometry {
  const cam = scene.view.camera;
  return {
    pts: scene.doc.nodes.map((p) => screenOf(cam, p)),
    rodWidth: Math.max(4, Math.min(12, cam.scale * 0.045)),
    nodeR: Math.max(5, Math.min(10, cam.scale * 0.032)),
    bad: offenders(scene.check, scene.doc.rods.length),
  };
}

interface Label {
  text: string;
  x: number;
  y: number;
  color: string;
}

/** Rod numbers beside their midpoints, node numbers beside the nodes. */
function labelsOf(doc: EditorDoc, g: Geometry): Label[] {
  const rods = doc.rods.map((r, i): Label => {
    const a = g.pts[r.a]!;
    const b = g.pts[r.b]!;
    const dx = b.y - a.y;
    const dy = a.x - b.x;
    const len = Math.hypot(dx, dy) || 1;
    const off = g.rodWidth / 2 + 13;
    return {
      text: `${i === doc.reference ? 'ref ' : ''}${i}`,
      x: (a.x + b.x) / 2 + (dx / len) * off,
      y: (a.y + b.y) / 2 + (dy / len) * off,
      color: g.bad.rods.has(i) ? COLORS.bad : i === doc.reference ? COLORS.reference : COLORS.label,
    };
  });
  const nodes = g.pts.map((s, i): Label => {
    const noTouch = doc.noTouch.includes(i);
    return {
      text: noTouch ? `n${i} ⊘` : `n${i}`,
      x: s.x + g.nodeR + 10,
      y: s.y - g.nodeR - 4,
      color: g.bad.nodes.has(i) ? COLORS.bad : noTouch ? COLORS.noTouch : COLORS.nodeLabel,
    };
  });
  return [...rods, ...nodes];
}

function line(ctx: CanvasRenderingContext2D, a: Point, b: Point): void {
  ctx.beginPath();
  ctx.moveTo(a.x, a.y);
  ctx.lineTo(b.x, b.y);
  ctx.stroke();
}

function drawRod(ctx: CanvasRenderingContext2D, doc: EditorDoc, g: Geometry, i: number): void {
  const r = doc.rods[i]!;
  const a = g.pts[r.a]!;
  const b = g.pts[r.b]!;
  ctx.strokeStyle = COLORS.rodOutline;
  ctx.lineWidth = g.rodWidth + 3;
  line(ctx, a, b);
  ctx.strokeStyle = g.bad.rods.has(i) ? COLORS.bad : i === doc.reference ? COLORS.reference : COLORS.rod;
  ctx.lineWidth = g.rodWidth;
  line(ctx, a, b);
}

/** A node, with a ring when it is highlighted or an offender (the offence wins). */
function drawNode(ctx: CanvasRenderingContext2D, doc: EditorDoc, g: Geometry, i: number, tone: Tone | null): void {
  const p = g.pts[i]!;
  const bad = g.bad.nodes.has(i);
  if (tone || bad) {
    ctx.strokeStyle = bad ? COLORS.bad : tone === 'selected' ? COLORS.selected : COLORS.nodeHover;
    ctx.lineWidth = 3;
    ctx.beginPath();
    ctx.arc(p.x, p.y, g.nodeR + 5, 0, Math.PI * 2);
    ctx.stroke();
  }
  ctx.fillStyle = doc.noTouch.includes(i) ? COLORS.noTouch : COLORS.node;
  ctx.strokeStyle = COLORS.nodeOutline;
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.arc(p.x, p.y, g.nodeR, 0, Math.PI * 2);
  ctx.fill();
  ctx.stroke();
}

function drawLabel(ctx: CanvasRenderingContext2D, l: Label): void {
  const w = ctx.measureText(l.text).width + 6;
  ctx.fillStyle = COLORS.labelBack;
  ctx.fillRect(l.x - w / 2, l.y - 7, w, 14);
  ctx.fillStyle = l.color;
  ctx.fillText(l.text, l.x, l.y);
}

/** The centre of mass, an orange cross in a ring (the figure is placed with it at x = 0). */
function drawCentreOfMass(ctx: CanvasRenderingContext2D, doc: EditorDoc, cam: Camera): void {
  if (!doc.rods.length) return;
  const c = screenOf(cam, centreOfMass(doc));
  ctx.strokeStyle = COLORS.com;
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.arc(c.x, c.y, 5, 0, Math.PI * 2);
  ctx.moveTo(c.x - 8, c.y);
  ctx.lineTo(c.x + 8, c.y);
  ctx.moveTo(c.x, c.y - 8);
  ctx.lineTo(c.x, c.y + 8);
  ctx.stroke();
}

/** The whole scene with `marks`, in CSS pixels (the context's transform maps them to the canvas). */
function drawScene(ctx: CanvasRenderingContext2D, scene: StaticScene, marks: Marks): void {
  const { doc, view } = scene;
  drawBackdrop(ctx, view.camera, view.width, view.height);
  const g = geometry(scene);
  const toneOf = (list: Marks['rods'], i: number): Tone | null => list.find((m) => m.index === i)?.tone ?? null;
  ctx.lineCap = 'round';
  doc.rods.forEach((r, i) => {
    const tone = toneOf(marks.rods, i);
    if (tone) {
      ctx.strokeStyle = tone === 'selected' ? COLORS.selected : COLORS.rodHover;
      ctx.lineWidth = g.rodWidth + 8;
      line(ctx, g.pts[r.a]!, g.pts[r.b]!);
    }
    drawRod(ctx, doc, g, i);
  });
  if (marks.newRod) {
    const { from, to } = marks.newRod;
    ctx.save();
    ctx.setLineDash([8, 6]);
    ctx.strokeStyle = COLORS.preview;
    ctx.lineWidth = g.rodWidth;
    line(ctx, from, to);
    ctx.restore();
    ctx.fillStyle = COLORS.preview;
    ctx.beginPath();
    ctx.arc(to.x, to.y, g.nodeR, 0, Math.PI * 2);
    ctx.fill();
  }
  doc.nodes.forEach((_, i) => {
    drawNode(ctx, doc, g, i, toneOf(marks.nodes, i));
  });
  ctx.font = LABEL_FONT;
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  for (const l of labelsOf(doc, g)) drawLabel(ctx, l);
  drawCentreOfMass(ctx, doc, view.camera);
}

export interface Rect {
  x: number;
  y: number;
  w: number;
  h: number;
}

/** Whole-pixel rectangles (CSS pixels) that hold everything `marks` draw: halos, rings, the new rod. */
export function marksRegion(scene: StaticScene, marks: Marks): Rect[] {
  const g = geometry(scene);
  const around = (a: Point, b: Point, r: number): Rect => {
    // One pixel more for antialiasing; whole pixels, so the clip has no soft edge.
    const x = Math.floor(Math.min(a.x, b.x) - r - 1);
    const y = Math.floor(Math.min(a.y, b.y) - r - 1);
    return { x, y, w: Math.ceil(Math.max(a.x, b.x) + r + 1) - x, h: Math.ceil(Math.max(a.y, b.y) + r + 1) - y };
  };
  const rects = marks.rods.map(({ index }) => {
    const r = scene.doc.rods[index]!;
    return around(g.pts[r.a]!, g.pts[r.b]!, (g.rodWidth + 8) / 2);
  });
  for (const { index } of marks.nodes) rects.push(around(g.pts[index]!, g.pts[index]!, g.nodeR + 5 + 1.5));
  if (marks.newRod) rects.push(around(marks.newRod.from, marks.newRod.to, Math.max(g.rodWidth / 2, g.nodeR)));
  return rects;
}

/** The static layer: the scene without highlights. */
export function drawStatic(ctx: CanvasRenderingContext2D, scene: StaticScene): void {
  drawScene(ctx, scene, NO_MARKS);
}

/** The interactive layer over the static one (`scene` is what the static layer shows): the scene with `marks`, where they are. */
export function drawInteractive(ctx: CanvasRenderingContext2D, scene: StaticScene, marks: Marks): void {
  const region = marksRegion(scene, marks);
  if (!region.length) return;
  ctx.save();
  ctx.beginPath();
  for (const r of region) ctx.rect(r.x, r.y, r.w, r.h);
  ctx.clip();
  drawScene(ctx, scene, marks);
  ctx.restore();
}
