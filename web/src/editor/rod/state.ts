/**
 * The rod editor's state and everything that can happen to it: `reduce(state, action)`
 * is pure (no DOM, no canvas) and hands each action to one small function. Pointer
 * positions are canvas CSS pixels; the drawing is in metres, y up (../model.ts).
 */
import { type Figure, LIMITS } from '../../config/schema';
import { type Camera, fitCamera, toScreen, toWorld } from '../../render/camera';
import { checkFigure, type FigureCheck, type ValidateFigure } from '../check';
import { DEG, parseNumber, short, toDegrees } from '../dom';
import { type Hit, hitTest } from '../hit';
import { record, redo, type Timeline, timeline, undo } from '../history';
import type { EditorCommand } from '../keys';
import {
  addRod,
  deleteNode,
  deleteRod,
  docToFigure,
  type EditorDoc,
  figureToDoc,
  MIN_ROD_LENGTH,
  moveNode,
  newDoc,
  type Point,
  placeStanding,
  rename,
  setLength,
  setReference,
  setRod,
  toggleNoTouch,
} from '../model';
import { applyView, panBy, pinch, zoomAt } from '../view';

export type Tool = 'move' | 'add' | 'delete';

export type Selection = { kind: 'rod' | 'node'; index: number } | null;

/** One undo step: the drawing, the figure made from it (kept, so undo restores exact numbers) and its check. */
export interface Snapshot {
  doc: EditorDoc;
  figure: Figure;
  check: FigureCheck;
}

/** One undo step as it is saved: the drawing and its exact figure (the check is recomputed when restored). */
export interface SavedStep {
  doc: EditorDoc;
  figure: Figure;
}

/** The undo history as it is saved (plain JSON). */
export interface SavedHistory {
  past: SavedStep[];
  present: SavedStep;
  future: SavedStep[];
}

export type Drag =
  /** A node being dragged: `doc` is the drawing as dragged so far; it is recorded when the drag ends. */
  | { kind: 'move'; node: number; start: Point; moved: boolean; doc: EditorDoc }
  /** A rod being added from node `from` towards `to` (metres), or onto node `over`. */
  | { kind: 'add'; from: number; to: Point; over: number | null }
  | { kind: 'pan'; last: Point }
  | null;

/** The canvas: its camera, and its size in CSS pixels. */
export interface View {
  camera: Camera;
  width: number;
  height: number;
  pixelRatio: number;
}

/** The numbers of a rod the side form edits. */
export type RodField = 'length' | 'mass' | 'min' | 'max';

/** A value a field refused: the text as typed and what the field says about it. */
export interface FieldError {
  input: string;
  message: string;
}

export interface EditorState {
  history: Timeline<Snapshot>;
  tool: Tool;
  selection: Selection;
  hover: Hit;
  drag: Drag;
  /** Pointers pressed on the canvas, by pointer id (two make a pinch). */
  pointers: Readonly<Record<number, Point>>;
  view: View;
  /** Why the last edit was refused, shown in place of the check's verdict. */
  notice: string | null;
  /** The selected rod's fields that refused a value. */
  fieldErrors: Readonly<Partial<Record<RodField, FieldError>>>;
}

export type EditorAction =
  /** Another figure; the undo history starts afresh. */
  | { type: 'load'; figure: Figure }
  /** A saved undo history (after a reload): its drawings and figures, checked afresh. */
  | { type: 'restore'; history: SavedHistory }
  /** Start again from a single rod, ready to add rods to its top. */
  | { type: 'newFigure' }
  | { type: 'setTool'; tool: Tool }
  | { type: 'select'; target: Selection }
  | { type: 'deleteSelection' }
  | { type: 'rename'; name: string }
  /** A value typed into a rod's field (text as typed; refused values are kept in `fieldErrors`). */
  | { type: 'editRod'; rod: number; field: RodField; text: string }
  | { type: 'setReference'; rod: number }
  | { type: 'toggleNoTouch'; node: number }
  | { type: 'undo' }
  | { type: 'redo' }
  /** A key's command (../keys.ts). */
  | { type: 'command'; command: EditorCommand }
  | { type: 'pointerDown'; id: number; at: Point; button: number }
  | { type: 'pointerMove'; id: number; at: Point }
  | { type: 'pointerUp'; id: number }
  | { type: 'pointerCancel'; id: number }
  | { type: 'pointerLeave' }
  | { type: 'zoom'; at: Point; factor: number }
  /** The canvas' measured size; a new size fits the view again. */
  | { type: 'resize'; width: number; height: number; pixelRatio: number }
  | { type: 'fit' };

/** What the reducer takes from outside: the core's figure check (without it, the editor's own). */
export interface EditorEnv {
  validate?: ValidateFigure;
}

/** The core's accepted rod lengths (m) and masses (kg). */
const LENGTH = LIMITS.rodLength;
const MASS = LIMITS.rodMass;

const NO_ERRORS: EditorState['fieldErrors'] = Object.freeze({});

export const LAST_ROD_NOTICE = 'The last rod cannot be deleted; a figure needs at least one.';

/** Pointer travel (px) before a press on a node becomes a drag. */
const DRAG_SLOP = 3;

// ----- derived values -----

/** The drawing on screen: the node drag in progress, else the recorded one. */
export const shownDoc = (s: EditorState): EditorDoc => (s.drag?.kind === 'move' ? s.drag.doc : s.history.present.doc);

export function screenOf(cam: Camera, p: Point): Point {
  const [x, y] = toScreen(cam, p.x, p.y);
  return { x, y };
}

function worldOf(cam: Camera, p: Point): Point {
  const [x, y] = toWorld(cam, p.x, p.y);
  return { x, y };
}

const screenNodes = (s: EditorState): Point[] => shownDoc(s).nodes.map((p) => screenOf(s.view.camera, p));

/** The canvas cursor for the state. */
export function cursorFor(s: EditorState): string {
  if (s.drag?.kind === 'pan') return 'grabbing';
  if (s.hover) return s.tool === 'delete' ? 'not-allowed' : 'pointer';
  return s.tool === 'add' ? 'crosshair' : 'default';
}

/** A rod field's value as the form shows it (and as a refusal quotes it). */
export function rodFieldText(snap: Snapshot, rod: number, field: RodField): string {
  const r = snap.doc.rods[rod];
  if (!r) return '';
  switch (field) {
    case 'length':
      return short(snap.figure.rods[rod]?.length ?? 0, 4);
    case 'mass':
      return short(r.mass, 4);
    case 'min':
      return toDegrees(r.min);
    case 'max':
      return toDegrees(r.max);
  }
}

/** A camera that shows the whole drawing (and the ground) in a `width` × `height` canvas. */
export function fittedCamera(doc: EditorDoc, width: number, height: number): Camera {
  const xs = doc.nodes.map((p) => p.x);
  const ys = doc.nodes.map((p) => p.y);
  const bounds = xs.length
    ? { minX: Math.min(...xs) - 0.6, maxX: Math.max(...xs) + 0.6, minY: Math.min(0, ...ys), maxY: Math.max(...ys) + 0.6 }
    : { minX: -1, maxX: 1, minY: 0, maxY: 1.5 };
  return fitCamera(bounds, width, height, { minSpan: 2.1, margin: 0.08, below: 0.25 });
}

// ----- building blocks -----

const sameDoc = (a: EditorDoc, b: EditorDoc): boolean => JSON.stringify(a) === JSON.stringify(b);
const sameHit = (a: Hit, b: Hit): boolean => a?.kind === b?.kind && a?.index === b?.index;

function snapshotOf(doc: EditorDoc, figure: Figure, env: EditorEnv): Snapshot {
  return { doc, figure, check: checkFigure(doc, figure, env.validate) };
}

/** A figure as given: its exact numbers are kept, its drawing derived from them. */
function firstSnapshot(figure: Figure, env: EditorEnv): Snapshot {
  const own = structuredClone(figure);
  return snapshotOf(figureToDoc(own), own, env);
}

/** The undo history as it is saved: drawings and figures, without the checks. */
export function savedHistory(s: EditorState): SavedHistory {
  const step = (snap: Snapshot): SavedStep => ({ doc: snap.doc, figure: snap.figure });
  return { past: s.history.past.map(step), present: step(s.history.present), future: s.history.future.map(step) };
}

export function initialState(figure: Figure, env: EditorEnv = {}): EditorState {
  return {
    history: timeline(firstSnapshot(figure, env)),
    tool: 'move',
    selection: null,
    hover: null,
    drag: null,
    pointers: {},
    view: { camera: { scale: 100, originX: 0, originY: 0 }, width: 1, height: 1, pixelRatio: 1 },
    notice: null,
    fieldErrors: NO_ERRORS,
  };
}

/** Records `doc` as one undo step (unless it is the drawing already recorded). */
function commit(s: EditorState, doc: EditorDoc, env: EditorEnv): EditorState {
  const before = s.history.present;
  if (sameDoc(before.doc, doc)) return s;
  return { ...s, history: record(s.history, snapshotOf(doc, docToFigure(doc, before.figure), env)) };
}

const withCamera = (s: EditorState, camera: Camera): EditorState => (camera === s.view.camera ? s : { ...s, view: { ...s.view, camera } });

const fit = (s: EditorState): EditorState => withCamera(s, fittedCamera(shownDoc(s), s.view.width, s.view.height));

const hitAt = (s: EditorState, at: Point): Hit => hitTest(at, screenNodes(s), shownDoc(s).rods);

const valid = (sel: Hit, doc: EditorDoc): boolean => !sel || sel.index < (sel.kind === 'rod' ? doc.rods.length : doc.nodes.length);

function withoutPointer(s: EditorState, id: number): EditorState {
  if (!(id in s.pointers)) return s;
  const { [id]: _, ...pointers } = s.pointers;
  return { ...s, pointers };
}

// ----- one function per action -----

function removeSelection(s: EditorState, env: EditorEnv): EditorState {
  const sel = s.selection;
  if (!sel) return s;
  const doc = s.history.present.doc;
  const next = sel.kind === 'rod' ? deleteRod(doc, sel.index) : deleteNode(doc, sel.index);
  if (next === doc) return { ...s, notice: LAST_ROD_NOTICE };
  return commit({ ...s, selection: null }, placeStanding(next), env);
}

const undoStep = (s: EditorState): EditorState => {
  const history = s.drag ? s.history : undo(s.history);
  return history === s.history ? s : { ...s, history };
};

const redoStep = (s: EditorState): EditorState => {
  const history = s.drag ? s.history : redo(s.history);
  return history === s.history ? s : { ...s, history };
};

/** Each field: the edit it makes, and why it refuses a number (null: it takes it). */
const ROD_FIELDS: Record<RodField, { refusal(v: number): string | null; apply(doc: EditorDoc, rod: number, v: number): EditorDoc }> = {
  length: {
    refusal: (v) => (v >= LENGTH.min && v <= LENGTH.max ? null : `A rod is ${LENGTH.min}–${LENGTH.max} m long.`),
    apply: (doc, rod, v) => placeStanding(setLength(doc, rod, v)),
  },
  mass: {
    refusal: (v) => (v >= MASS.min && v <= MASS.max ? null : `A mass is ${MASS.min}–${MASS.max} kg.`),
    apply: (doc, rod, v) => setRod(doc, rod, { mass: v }),
  },
  min: { refusal: () => null, apply: (doc, rod, v) => setRod(doc, rod, { min: v / DEG }) },
  max: { refusal: () => null, apply: (doc, rod, v) => setRod(doc, rod, { max: v / DEG }) },
};

function editRod(s: EditorState, a: Extract<EditorAction, { type: 'editRod' }>, env: EditorEnv): EditorState {
  const snap = s.history.present;
  if (!snap.doc.rods[a.rod]) return s;
  const refuse = (message: string, notice = s.notice): EditorState => ({
    ...s,
    notice,
    fieldErrors: { ...s.fieldErrors, [a.field]: { input: a.text, message } },
  });
  const v = parseNumber(a.text);
  if (v === null) return refuse('Enter a number.');
  const field = ROD_FIELDS[a.field];
  const refused = field.refusal(v);
  // A refused value stays in its field, marked as refused, next to what the figure keeps.
  if (refused) return refuse(`Refused: ${refused} It stays ${rodFieldText(snap, a.rod, a.field)}.`, refused);
  return commit({ ...s, notice: null, fieldErrors: NO_ERRORS }, field.apply(snap.doc, a.rod, v), env);
}

function command(s: EditorState, c: EditorCommand, env: EditorEnv): EditorState {
  switch (c.kind) {
    case 'undo':
      return undoStep(s);
    case 'redo':
      return redoStep(s);
    case 'delete':
      return removeSelection(s, env);
    case 'cancel':
      // A node drag is dropped, and with it the drawing it showed.
      return s.drag || s.selection ? { ...s, drag: null, selection: null } : s;
    case 'view': {
      const cam = applyView(s.view.camera, c.view, { x: s.view.width / 2, y: s.view.height / 2 });
      return cam ? withCamera(s, cam) : fit(s);
    }
  }
}

function pointerDown(s: EditorState, a: Extract<EditorAction, { type: 'pointerDown' }>, env: EditorEnv): EditorState {
  const t: EditorState = { ...s, pointers: { ...s.pointers, [a.id]: a.at } };
  // A second finger: the gesture is a pinch; a node drag in progress is dropped.
  if (Object.keys(t.pointers).length === 2) return { ...t, drag: null };
  if (a.button === 1) return { ...t, drag: { kind: 'pan', last: a.at } };
  if (a.button !== 0) return t;
  const hit = hitAt(t, a.at);
  if (t.tool === 'delete') return hit ? removeSelection({ ...t, selection: hit }, env) : t;
  if (t.tool === 'add') {
    // From the node under the pointer, or from the selected node when pressing on empty space.
    const from = hit?.kind === 'node' ? hit.index : t.selection?.kind === 'node' && !hit ? t.selection.index : -1;
    if (from < 0) return hit ? { ...t, selection: hit } : t;
    return { ...t, drag: { kind: 'add', from, to: worldOf(t.view.camera, a.at), over: null }, selection: { kind: 'node', index: from } };
  }
  if (hit?.kind === 'node') {
    return { ...t, selection: hit, drag: { kind: 'move', node: hit.index, start: a.at, moved: false, doc: shownDoc(t) } };
  }
  return { ...t, selection: hit, drag: hit ? t.drag : { kind: 'pan', last: a.at } };
}

function pointerMove(s: EditorState, a: Extract<EditorAction, { type: 'pointerMove' }>): EditorState {
  const before = s.pointers[a.id];
  const t: EditorState = before ? { ...s, pointers: { ...s.pointers, [a.id]: a.at } } : s;
  if (before && Object.keys(t.pointers).length === 2) {
    const other = Object.entries(t.pointers).find(([id]) => Number(id) !== a.id)![1];
    return withCamera(t, pinch(t.view.camera, before, other, a.at, other));
  }
  const d = t.drag;
  const cam = t.view.camera;
  if (d?.kind === 'pan') return { ...withCamera(t, panBy(cam, a.at.x - d.last.x, a.at.y - d.last.y)), drag: { ...d, last: a.at } };
  if (d?.kind === 'move') {
    if (!d.moved && Math.hypot(a.at.x - d.start.x, a.at.y - d.start.y) < DRAG_SLOP) return t;
    return { ...t, drag: { ...d, moved: true, doc: moveNode(d.doc, d.node, worldOf(cam, a.at)) } };
  }
  if (d?.kind === 'add') {
    const hit = hitTest(a.at, screenNodes(t), shownDoc(t).rods, 14, 0, d.from);
    return { ...t, drag: { ...d, to: worldOf(cam, a.at), over: hit?.kind === 'node' ? hit.index : null } };
  }
  const hover = hitAt(t, a.at);
  return sameHit(hover, t.hover) ? t : { ...t, hover };
}

function pointerUp(s: EditorState, a: Extract<EditorAction, { type: 'pointerUp' }>, env: EditorEnv): EditorState {
  const d = s.drag;
  if (!d) return withoutPointer(s, a.id);
  const t: EditorState = { ...withoutPointer(s, a.id), drag: null };
  if (d.kind === 'pan') return t;
  if (d.kind === 'move') return d.moved ? commit(t, placeStanding(d.doc), env) : t;
  const doc = t.history.present.doc;
  if (d.over !== null) {
    const next = addRod(doc, d.from, d.over);
    return commit({ ...t, selection: next !== doc ? { kind: 'rod', index: next.rods.length - 1 } : t.selection }, placeStanding(next), env);
  }
  const fromPt = doc.nodes[d.from]!;
  if (Math.hypot(d.to.x - fromPt.x, d.to.y - fromPt.y) < MIN_ROD_LENGTH) return t;
  const next = addRod(doc, d.from, d.to);
  return commit({ ...t, selection: { kind: 'node', index: next.nodes.length - 1 } }, placeStanding(next), env);
}

function resize(s: EditorState, a: Extract<EditorAction, { type: 'resize' }>): EditorState {
  const v = s.view;
  if (v.width === a.width && v.height === a.height && v.pixelRatio === a.pixelRatio) return s;
  const next = { ...s, view: { ...v, width: a.width, height: a.height, pixelRatio: a.pixelRatio } };
  return v.width === a.width && v.height === a.height ? next : fit(next);
}

type Handler<A extends EditorAction> = (s: EditorState, a: A, env: EditorEnv) => EditorState;

const HANDLERS: { [K in EditorAction['type']]: Handler<Extract<EditorAction, { type: K }>> } = {
  load: (s, a, env) => fit({ ...s, history: timeline(firstSnapshot(a.figure, env)), selection: null, drag: null }),
  restore: (s, a, env) => {
    const snap = (step: SavedStep): Snapshot => snapshotOf(step.doc, step.figure, env);
    const history = { past: a.history.past.map(snap), present: snap(a.history.present), future: a.history.future.map(snap) };
    return fit({ ...s, history, selection: null, drag: null, notice: null, fieldErrors: NO_ERRORS });
  },
  newFigure: (s, _, env) =>
    fit({ ...commit(s, placeStanding(newDoc('My figure')), env), selection: { kind: 'node', index: 1 }, tool: 'add', drag: null }),
  setTool: (s, a) => (s.tool === a.tool && !s.drag ? s : { ...s, tool: a.tool, drag: null }),
  select: (s, a) => ({ ...s, selection: a.target }),
  deleteSelection: (s, _, env) => removeSelection(s, env),
  rename: (s, a, env) => commit(s, rename(s.history.present.doc, a.name.trim()), env),
  editRod,
  setReference: (s, a, env) => commit(s, setReference(s.history.present.doc, a.rod), env),
  toggleNoTouch: (s, a, env) => commit(s, toggleNoTouch(s.history.present.doc, a.node), env),
  undo: undoStep,
  redo: redoStep,
  command: (s, a, env) => command(s, a.command, env),
  pointerDown,
  pointerMove,
  pointerUp,
  pointerCancel: (s, a) => (s.drag ? { ...withoutPointer(s, a.id), drag: null } : withoutPointer(s, a.id)),
  pointerLeave: (s) => (s.hover ? { ...s, hover: null } : s),
  zoom: (s, a) => withCamera(s, zoomAt(s.view.camera, a.at, a.factor)),
  resize,
  fit,
};

/**
 * What follows from any change: a selection or hover past the end of a changed drawing
 * goes; a notice and refused fields stand until the drawing, the selection or the tool
 * changes.
 */
function settle(prev: EditorState, next: EditorState): EditorState {
  if (next === prev) return prev;
  let out = next;
  const doc = next.history.present.doc;
  if (next.history.present !== prev.history.present) {
    if (!valid(out.selection, doc)) out = { ...out, selection: null };
    if (!valid(out.hover, doc)) out = { ...out, hover: null };
  }
  if (out.history.present !== prev.history.present || out.selection !== prev.selection || out.tool !== prev.tool) {
    if (out.notice !== null && out.notice === prev.notice) out = { ...out, notice: null };
    if (out.fieldErrors !== NO_ERRORS && out.fieldErrors === prev.fieldErrors) out = { ...out, fieldErrors: NO_ERRORS };
  }
  return out;
}

/** The state after `action`; `state` itself when nothing changes. */
export function reduce(state: EditorState, action: EditorAction, env: EditorEnv = {}): EditorState {
  const handle = HANDLERS[action.type] as Handler<EditorAction>;
  return settle(state, handle(state, action, env));
}
