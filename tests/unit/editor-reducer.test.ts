import { describe, expect, it } from 'vitest';
import type { Figure } from '../../web/src/config/schema';
import { DEG } from '../../web/src/editor/dom';
import { canRedo, canUndo } from '../../web/src/editor/history';
import { commandFor, type KeyPress } from '../../web/src/editor/keys';
import { centreOfMass, docToFigure, type EditorDoc, FULL_TURN, newDoc, placeStanding, type Point } from '../../web/src/editor/model';
import { marksOf, marksRegion, staticLayerStale, staticScene } from '../../web/src/editor/rod/draw';
import {
  cursorFor,
  type EditorAction,
  type EditorEnv,
  type EditorState,
  fittedCamera,
  initialState,
  LAST_ROD_NOTICE,
  reduce,
  screenOf,
  shownDoc,
} from '../../web/src/editor/rod/state';
import { ZOOM_STEP } from '../../web/src/editor/view';

/** A "T": the vertical reference rod 0 (nodes 0–1) and two arms from its top, rod 1 to node 2 (left) and rod 2 to node 3 (right). */
const T_DOC: EditorDoc = placeStanding({
  name: 'T',
  nodes: [
    { x: 0, y: 0 },
    { x: 0, y: 0.6 },
    { x: -0.4, y: 0.8 },
    { x: 0.4, y: 0.8 },
  ],
  rods: [
    { a: 0, b: 1, mass: 1, min: 0, max: 0 },
    { a: 1, b: 2, mass: 1, min: FULL_TURN[0], max: FULL_TURN[1] },
    { a: 1, b: 3, mass: 1, min: FULL_TURN[0], max: FULL_TURN[1] },
  ],
  reference: 0,
  noTouch: [],
});
const T: Figure = docToFigure(T_DOC);
const STICK: Figure = docToFigure(placeStanding(newDoc('Stick')));

const run = (s: EditorState, ...actions: EditorAction[]): EditorState => actions.reduce((t, a) => reduce(t, a), s);

/** The editor on an 800 × 600 canvas, the figure fitted to it. */
const start = (figure: Figure = T, env?: EditorEnv): EditorState =>
  reduce(initialState(figure, env), { type: 'resize', width: 800, height: 600, pixelRatio: 1 }, env);

const doc = (s: EditorState): EditorDoc => s.history.present.doc;
const nodeAt = (s: EditorState, i: number): Point => screenOf(s.view.camera, shownDoc(s).nodes[i]!);
const rodMid = (s: EditorState, i: number): Point => {
  const r = shownDoc(s).rods[i]!;
  const [a, b] = [nodeAt(s, r.a), nodeAt(s, r.b)];
  return { x: (a.x + b.x) / 2, y: (a.y + b.y) / 2 };
};
const plus = (p: Point, dx: number, dy: number): Point => ({ x: p.x + dx, y: p.y + dy });
const EMPTY: Point = { x: 10, y: 10 };

const down = (at: Point, button = 0, id = 1): EditorAction => ({ type: 'pointerDown', id, at, button });
const move = (at: Point, id = 1): EditorAction => ({ type: 'pointerMove', id, at });
const up = (id = 1): EditorAction => ({ type: 'pointerUp', id });
/** A press, a move in steps, and a release. */
const drag = (from: Point, to: Point): EditorAction[] => [
  down(from),
  ...[0.25, 0.5, 0.75, 1].map((t) => move({ x: from.x + (to.x - from.x) * t, y: from.y + (to.y - from.y) * t })),
  up(),
];
const key = (k: string, mods: Partial<KeyPress> = {}): EditorAction => {
  const command = commandFor({ key: k, ctrlKey: false, metaKey: false, shiftKey: false, altKey: false, ...mods });
  if (!command) throw new Error(`no command for ${k}`);
  return { type: 'command', command };
};

describe('editor reducer: start and view', () => {
  it('keeps the given figure’s exact numbers and checks it', () => {
    const s = start();
    expect(s.history.present.figure).toEqual(T);
    expect(s.history.present.figure).not.toBe(T);
    expect(s.history.present.check).toEqual({ ok: true, errors: [] });
    expect(doc(s).rods).toHaveLength(3);
    expect(s.tool).toBe('move');
    expect(canUndo(s.history)).toBe(false);
  });

  it('asks the core’s check when it has one', () => {
    const validate = () =>
      JSON.stringify({ ok: false, errors: [{ kind: 'jointLimits', rod: 2, node: null, message: 'Rod 2 is out of its limits.' }] });
    const s = start(T, { validate });
    expect(s.history.present.check.ok).toBe(false);
    expect(s.history.present.check.errors[0]).toMatchObject({ rod: 2, message: 'Rod 2 is out of its limits.' });
  });

  it('a new canvas size fits the figure inside it; the same size changes nothing', () => {
    const s = start();
    expect(s.view).toMatchObject({ width: 800, height: 600 });
    expect(s.view.camera).toEqual(fittedCamera(doc(s), 800, 600));
    for (let i = 0; i < 4; i++) {
      const p = nodeAt(s, i);
      expect(p.x).toBeGreaterThan(0);
      expect(p.x).toBeLessThan(800);
      expect(p.y).toBeGreaterThan(0);
      expect(p.y).toBeLessThan(600);
    }
    expect(reduce(s, { type: 'resize', width: 800, height: 600, pixelRatio: 1 })).toBe(s);
    const sharper = reduce(s, { type: 'resize', width: 800, height: 600, pixelRatio: 2 });
    expect(sharper.view.pixelRatio).toBe(2);
    expect(sharper.view.camera).toBe(s.view.camera);
  });

  it('zooms about the pointer, which stays over the same point of the figure', () => {
    const s = start();
    const p = nodeAt(s, 1);
    const z = reduce(s, { type: 'zoom', at: p, factor: 2 });
    expect(z.view.camera.scale).toBeCloseTo(s.view.camera.scale * 2, 9);
    expect(nodeAt(z, 1).x).toBeCloseTo(p.x, 9);
    expect(nodeAt(z, 1).y).toBeCloseTo(p.y, 9);
    expect(doc(z)).toBe(doc(s));
  });

  it('a drag on the background pans; nothing is selected or moved', () => {
    const s = run(start(), down(nodeAt(start(), 1)), up());
    expect(s.selection).toEqual({ kind: 'node', index: 1 });
    const pressed = reduce(s, down(EMPTY));
    expect(pressed.drag).toEqual({ kind: 'pan', last: EMPTY });
    expect(cursorFor(pressed)).toBe('grabbing');
    const panned = run(pressed, move(plus(EMPTY, 20, 10)), move(plus(EMPTY, 60, 30)), up());
    expect(nodeAt(panned, 0).x - nodeAt(s, 0).x).toBeCloseTo(60, 9);
    expect(nodeAt(panned, 0).y - nodeAt(s, 0).y).toBeCloseTo(30, 9);
    expect(panned.selection).toBeNull();
    expect(panned.history).toBe(s.history);
    expect(panned.drag).toBeNull();
  });

  it('the middle button pans whatever is under it', () => {
    const s = start();
    const p = run(s, down(nodeAt(s, 1), 1), move(plus(nodeAt(s, 1), 20, 0)), up());
    expect(nodeAt(p, 1).x - nodeAt(s, 1).x).toBeCloseTo(20, 9);
    expect(doc(p)).toBe(doc(s));
  });

  it('two fingers spreading apart zoom in about their midpoint and drop a node drag', () => {
    const s = start();
    const n = nodeAt(s, 3);
    const dragging = run(s, down(n, 0, 1), move(plus(n, 30, 0), 1));
    expect(dragging.drag?.kind).toBe('move');
    const pinching = reduce(dragging, down(plus(n, 100, 0), 0, 2));
    expect(pinching.drag).toBeNull();
    expect(shownDoc(pinching)).toBe(doc(s));
    const spread = run(pinching, move(plus(n, -20, 0), 1), up(1), up(2));
    expect(spread.view.camera.scale).toBeCloseTo(s.view.camera.scale * (120 / 70), 6);
    expect(spread.history).toBe(s.history);
    expect(spread.pointers).toEqual({});
  });

  it('fit brings the zoomed and panned view back', () => {
    const s = start();
    const moved = run(s, { type: 'zoom', at: EMPTY, factor: 3 }, ...drag(EMPTY, plus(EMPTY, 50, 50)));
    expect(moved.view.camera).not.toEqual(s.view.camera);
    expect(reduce(moved, { type: 'fit' }).view.camera).toEqual(s.view.camera);
  });
});

describe('editor reducer: pointer edits', () => {
  it('hovers the rod or node under the pointer; the same hover is no change', () => {
    const s = start();
    const overRod = reduce(s, move(rodMid(s, 1)));
    expect(overRod.hover).toEqual({ kind: 'rod', index: 1 });
    expect(cursorFor(overRod)).toBe('pointer');
    expect(reduce(overRod, move(plus(rodMid(s, 1), 1, 0)))).toBe(overRod);
    const overNode = reduce(overRod, move(nodeAt(s, 2)));
    expect(overNode.hover).toEqual({ kind: 'node', index: 2 });
    expect(reduce(overNode, move(EMPTY)).hover).toBeNull();
    expect(reduce(overNode, { type: 'pointerLeave' }).hover).toBeNull();
    expect(reduce(s, { type: 'pointerLeave' })).toBe(s);
  });

  it('a click selects a rod or a node', () => {
    const s = start();
    const rod = run(s, down(rodMid(s, 2)), up());
    expect(rod.selection).toEqual({ kind: 'rod', index: 2 });
    expect(rod.drag).toBeNull();
    const node = run(rod, down(nodeAt(s, 3)), up());
    expect(node.selection).toEqual({ kind: 'node', index: 3 });
    expect(node.history).toBe(s.history); // a click without a move records nothing
    expect(reduce(node, { type: 'select', target: { kind: 'rod', index: 0 } }).selection).toEqual({ kind: 'rod', index: 0 });
  });

  it('drags a node: shown while dragging, one undo step when released, standing on the ground', () => {
    const s = start();
    const from = nodeAt(s, 3);
    const to = plus(from, 60, -100);
    const pressed = reduce(s, down(from));
    expect(reduce(pressed, move(plus(from, 2, 0))).drag).toBe(pressed.drag); // under 3 px: not a drag yet
    const dragging = run(pressed, move(plus(from, 0, -50)), move(to));
    expect(dragging.drag).toMatchObject({ kind: 'move', node: 3, moved: true });
    expect(doc(dragging)).toBe(doc(s)); // nothing recorded yet
    const dragged = shownDoc(dragging);
    expect(dragged.nodes[3]!.y - doc(s).nodes[3]!.y).toBeCloseTo(100 / s.view.camera.scale, 9);
    expect(dragged.nodes[2]).toEqual(doc(s).nodes[2]);

    const done = reduce(dragging, up());
    expect(done.drag).toBeNull();
    expect(canUndo(done.history)).toBe(true);
    const d = doc(done);
    const rise = (k: number) => d.nodes[k]!.y - d.nodes[1]!.y;
    expect(rise(3) - rise(2)).toBeCloseTo(100 / s.view.camera.scale, 9);
    expect(Math.min(...d.nodes.map((p) => p.y))).toBeCloseTo(0, 12);
    expect(centreOfMass(d).x).toBeCloseTo(0, 12);
    expect(done.history.present.figure.rods[2]!.length).toBeGreaterThan(T.rods[2]!.length);
    expect(reduce(done, { type: 'undo' }).history.present.doc).toBe(doc(s));
  });

  it('a cancelled drag (pointer cancel or Escape) leaves the drawing as it was', () => {
    const s = start();
    const dragging = run(s, down(nodeAt(s, 2)), move(plus(nodeAt(s, 2), -80, 40)));
    expect(shownDoc(dragging)).not.toBe(doc(s));
    for (const cancel of [{ type: 'pointerCancel', id: 1 } as const, key('Escape')]) {
      const after = reduce(dragging, cancel);
      expect(after.drag).toBeNull();
      expect(shownDoc(after)).toBe(doc(s));
      expect(after.history).toBe(s.history);
    }
    expect(reduce(dragging, key('Escape')).selection).toBeNull();
  });

  it('adds a rod from a node to an empty spot, and selects its new node', () => {
    const s = reduce(start(), { type: 'setTool', tool: 'add' });
    const from = nodeAt(s, 3);
    const to = plus(from, 80, -60);
    const dragging = run(s, down(from), move(to));
    expect(dragging.drag).toMatchObject({ kind: 'add', from: 3, over: null });
    const preview = marksOf(dragging).newRod!;
    for (const [p, q] of [
      [preview.from, from],
      [preview.to, to],
    ] as const) {
      expect(p.x).toBeCloseTo(q.x, 6);
      expect(p.y).toBeCloseTo(q.y, 6);
    }
    const added = reduce(dragging, up());
    const d = doc(added);
    expect(d.rods).toHaveLength(4);
    expect(d.nodes).toHaveLength(5);
    expect(d.rods[3]).toMatchObject({ a: 3, b: 4 });
    expect(added.selection).toEqual({ kind: 'node', index: 4 });
    expect(added.history.present.figure.rods[3]!.length).toBeCloseTo(100 / s.view.camera.scale, 6);
    expect(added.history.present.check.ok).toBe(true);
    expect(canUndo(added.history)).toBe(true);
  });

  it('adds a rod onto another node: a loop, reported on the new rod, which is selected', () => {
    const s = reduce(start(), { type: 'setTool', tool: 'add' });
    const joining = run(s, down(nodeAt(s, 2)), move(plus(nodeAt(s, 3), 3, 3)));
    expect(joining.drag).toMatchObject({ kind: 'add', from: 2, over: 3 });
    expect(marksOf(joining).newRod?.to).toEqual(nodeAt(s, 3));
    const joined = reduce(joining, up());
    expect(doc(joined).rods[3]).toMatchObject({ a: 2, b: 3 });
    expect(doc(joined).nodes).toHaveLength(4);
    expect(joined.selection).toEqual({ kind: 'rod', index: 3 });
    expect(joined.history.present.check.ok).toBe(false);
    expect(joined.history.present.check.errors[0]).toMatchObject({ kind: 'cycle', rod: 3 });
  });

  it('a drag shorter than the shortest rod adds nothing; pressing empty space adds from the selected node', () => {
    const s = reduce(start(), { type: 'setTool', tool: 'add' });
    const short = run(s, ...drag(nodeAt(s, 3), plus(nodeAt(s, 3), 2, 0)));
    expect(doc(short).rods).toHaveLength(3);
    expect(short.history.past).toHaveLength(0);
    const picked = reduce(s, { type: 'select', target: { kind: 'node', index: 2 } });
    const added = run(picked, ...drag(EMPTY, plus(nodeAt(s, 2), -60, 0)));
    expect(doc(added).rods[3]).toMatchObject({ a: 2, b: 4 });
  });

  it('the delete tool deletes what is clicked: a rod with its loose node, a node with its rods', () => {
    const s = reduce(start(), { type: 'setTool', tool: 'delete' });
    const noRod = reduce(s, down(rodMid(s, 1)));
    expect(doc(noRod).rods.map((r) => [r.a, r.b])).toEqual([
      [0, 1],
      [1, 2],
    ]);
    expect(doc(noRod).nodes).toHaveLength(3);
    expect(noRod.selection).toBeNull();
    const noNode = reduce(s, down(nodeAt(s, 3)));
    expect(doc(noNode).rods.map((r) => [r.a, r.b])).toEqual([
      [0, 1],
      [1, 2],
    ]);
    expect(noNode.history.present.check.ok).toBe(true);
    // Node 1 holds every rod: deleting it would leave none.
    expect(reduce(s, down(nodeAt(s, 1))).notice).toBe(LAST_ROD_NOTICE);
    expect(reduce(s, down(EMPTY)).history).toBe(s.history);
  });

  it('the last rod is not deleted, and says why', () => {
    const s = reduce(start(STICK), { type: 'setTool', tool: 'delete' });
    const refused = reduce(s, down(rodMid(s, 0)));
    expect(doc(refused).rods).toHaveLength(1);
    expect(refused.notice).toBe(LAST_ROD_NOTICE);
    expect(refused.selection).toEqual({ kind: 'rod', index: 0 });
    expect(reduce(refused, { type: 'setTool', tool: 'move' }).notice).toBeNull();
  });
});

describe('editor reducer: the side form', () => {
  const rod0 = (s: EditorState = start()) => reduce(s, { type: 'select', target: { kind: 'rod', index: 0 } });

  it('sets a rod’s length (the figure stays standing) and mass', () => {
    const s = run(
      rod0(),
      { type: 'editRod', rod: 0, field: 'length', text: '0.9' },
      { type: 'editRod', rod: 0, field: 'mass', text: '2.5' },
    );
    expect(s.history.present.figure.rods[0]).toMatchObject({ length: 0.9, mass: 2.5 });
    expect(Math.min(...doc(s).nodes.map((p) => p.y))).toBeCloseTo(0, 12);
    expect(s.history.past).toHaveLength(2);
    expect(s.selection).toEqual({ kind: 'rod', index: 0 });
  });

  it('refuses an impossible value: the field keeps what was typed, the verdict says why, the figure keeps its value', () => {
    const s = rod0();
    const refused = reduce(s, { type: 'editRod', rod: 0, field: 'mass', text: '-2' });
    expect(refused.history).toBe(s.history);
    expect(refused.notice).toBe('A mass is 0.01–1000 kg.');
    expect(refused.fieldErrors.mass).toEqual({ input: '-2', message: 'Refused: A mass is 0.01–1000 kg. It stays 1.' });
    const long = reduce(refused, { type: 'editRod', rod: 0, field: 'length', text: '1e6' });
    expect(long.fieldErrors.length?.message).toBe('Refused: A rod is 0.01–100 m long. It stays 0.6.');
    expect(long.fieldErrors.mass).toBeDefined();
    const nan = reduce(s, { type: 'editRod', rod: 0, field: 'mass', text: '' });
    expect(nan.fieldErrors.mass?.message).toBe('Enter a number.');
    expect(nan.notice).toBeNull();
    // A good value clears the refusals; so does selecting something else.
    const fixed = reduce(long, { type: 'editRod', rod: 0, field: 'mass', text: '2.5' });
    expect(fixed.fieldErrors).toEqual({});
    expect(fixed.notice).toBeNull();
    expect(fixed.history.present.figure.rods[0]!.mass).toBe(2.5);
    expect(reduce(long, { type: 'select', target: null }).fieldErrors).toEqual({});
  });

  it('sets joint limits in degrees', () => {
    const s = run(start(), { type: 'editRod', rod: 1, field: 'min', text: '-45' }, { type: 'editRod', rod: 1, field: 'max', text: '170' });
    expect(doc(s).rods[1]!.min).toBeCloseTo(-45 / DEG, 12);
    expect(doc(s).rods[1]!.max).toBeCloseTo(170 / DEG, 12);
    expect(s.history.present.figure.rods[1]).toMatchObject({ min: doc(s).rods[1]!.min, max: doc(s).rods[1]!.max });
  });

  it('toggles a node’s no-touch mark', () => {
    const s = reduce(start(), { type: 'toggleNoTouch', node: 3 });
    expect(doc(s).noTouch).toEqual([3]);
    expect(s.history.present.figure.noTouch).toEqual([3]);
    expect(doc(reduce(s, { type: 'toggleNoTouch', node: 3 })).noTouch).toEqual([]);
  });

  it('makes another rod the reference rod', () => {
    const s = reduce(start(), { type: 'setReference', rod: 2 });
    expect(doc(s).reference).toBe(2);
    expect(s.history.present.figure.reference).toBe(2);
    expect(s.history.present.check.ok).toBe(true);
    expect(reduce(s, { type: 'setReference', rod: 2 })).toBe(s);
  });

  it('renames the figure (trimmed); the same name records nothing', () => {
    const s = reduce(start(), { type: 'rename', name: '  Tee ' });
    expect(s.history.present.figure.name).toBe('Tee');
    expect(reduce(s, { type: 'rename', name: 'Tee' })).toBe(s);
  });

  it('deletes the selection: a rod, or a node with its rods', () => {
    const rod = run(start(), { type: 'select', target: { kind: 'rod', index: 2 } }, { type: 'deleteSelection' });
    expect(doc(rod).rods).toHaveLength(2);
    expect(rod.selection).toBeNull();
    const node = run(start(), { type: 'select', target: { kind: 'node', index: 2 } }, { type: 'deleteSelection' });
    expect(doc(node).rods.map((r) => [r.a, r.b])).toEqual([
      [0, 1],
      [1, 2],
    ]);
    expect(reduce(start(), { type: 'deleteSelection' })).toEqual(start());
  });
});

describe('editor reducer: history, tools, keys, figures', () => {
  it('undoes and redoes edits; a selection past the end of the drawing goes', () => {
    const s0 = start();
    const s1 = run(s0, { type: 'setTool', tool: 'add' }, ...drag(nodeAt(s0, 3), plus(nodeAt(s0, 3), 80, 0)));
    expect(s1.selection).toEqual({ kind: 'node', index: 4 });
    const s2 = reduce(s1, { type: 'toggleNoTouch', node: 4 });
    const back = reduce(s2, { type: 'undo' });
    expect(doc(back)).toBe(doc(s1));
    const back2 = reduce(back, { type: 'undo' });
    expect(doc(back2)).toBe(doc(s0));
    expect(back2.selection).toBeNull();
    expect(canRedo(back2.history)).toBe(true);
    expect(reduce(back2, { type: 'undo' })).toBe(back2);
    const again = run(back2, { type: 'redo' }, { type: 'redo' });
    expect(doc(again)).toBe(doc(s2));
    expect(again.history.present.figure.noTouch).toEqual([4]);
    expect(reduce(again, { type: 'redo' })).toBe(again);
  });

  it('no undo in the middle of a drag', () => {
    const s = reduce(start(), { type: 'toggleNoTouch', node: 2 });
    const dragging = run(s, down(nodeAt(s, 3)), move(plus(nodeAt(s, 3), 40, 0)));
    expect(reduce(dragging, { type: 'undo' })).toBe(dragging);
  });

  it('switches tools; a switch drops a drag in progress', () => {
    const s = start();
    const add = reduce(s, { type: 'setTool', tool: 'add' });
    expect(add.tool).toBe('add');
    expect(cursorFor(add)).toBe('crosshair');
    expect(reduce(add, { type: 'setTool', tool: 'add' })).toBe(add);
    const adding = run(add, down(nodeAt(s, 2)), move(EMPTY));
    const del = reduce(adding, { type: 'setTool', tool: 'delete' });
    expect(del.drag).toBeNull();
    expect(doc(del)).toBe(doc(s));
    expect(cursorFor(reduce(del, move(nodeAt(s, 2))))).toBe('not-allowed');
  });

  it('key commands: Ctrl+Z, Ctrl+Shift+Z, Delete, Escape', () => {
    const s = run(start(), { type: 'select', target: { kind: 'rod', index: 1 } }, key('Delete'));
    expect(doc(s).rods).toHaveLength(2);
    const undone = reduce(s, key('z', { ctrlKey: true }));
    expect(doc(undone).rods).toHaveLength(3);
    expect(doc(reduce(undone, key('Z', { ctrlKey: true, shiftKey: true })))).toBe(doc(s));
    const picked = reduce(undone, { type: 'select', target: { kind: 'node', index: 2 } });
    expect(reduce(picked, key('Escape')).selection).toBeNull();
    expect(reduce(undone, key('Backspace'))).toBe(undone); // nothing selected
  });

  it('view keys: + and − zoom about the middle, arrows pan, 0 fits', () => {
    const s = start();
    const zoomed = reduce(s, key('+'));
    expect(zoomed.view.camera.scale).toBeCloseTo(s.view.camera.scale * ZOOM_STEP, 9);
    const out = run(zoomed, key('-'), key('-'));
    expect(out.view.camera.scale).toBeCloseTo(s.view.camera.scale / ZOOM_STEP, 9);
    const panned = reduce(out, key('ArrowLeft'));
    expect(panned.view.camera.originX).toBeGreaterThan(out.view.camera.originX);
    expect(reduce(panned, key('0')).view.camera).toEqual(s.view.camera);
  });

  it('a new figure is one rod, with the add tool ready at its top', () => {
    const s = reduce(start(), { type: 'newFigure' });
    expect(doc(s).rods).toHaveLength(1);
    expect(doc(s).name).toBe('My figure');
    expect(s.tool).toBe('add');
    expect(s.selection).toEqual({ kind: 'node', index: 1 });
    expect(canUndo(s.history)).toBe(true);
    expect(s.view.camera).toEqual(fittedCamera(doc(s), 800, 600));
  });

  it('loading another figure starts the history afresh', () => {
    const edited = run(start(), { type: 'toggleNoTouch', node: 1 }, { type: 'select', target: { kind: 'rod', index: 2 } });
    const s = reduce(edited, { type: 'load', figure: STICK });
    expect(s.history.present.figure).toEqual(STICK);
    expect(canUndo(s.history)).toBe(false);
    expect(s.selection).toBeNull();
    expect(s.view.camera).toEqual(fittedCamera(doc(s), 800, 600));
  });
});

describe('editor drawing: what each layer shows', () => {
  it('hover, selection and the rod being added leave the static layer as drawn', () => {
    const s = start();
    const drawn = staticScene(s);
    const hovered = reduce(s, move(rodMid(s, 1)));
    const selected = run(hovered, down(rodMid(s, 2)), up());
    const adding = run(selected, { type: 'setTool', tool: 'add' }, down(nodeAt(s, 3)), move(EMPTY));
    for (const t of [hovered, selected, adding]) expect(staticLayerStale(drawn, staticScene(t))).toBe(false);
  });

  it('a node drag, an edit, undo and the view redraw it', () => {
    const s = start();
    const drawn = staticScene(s);
    expect(staticLayerStale(null, drawn)).toBe(true);
    const dragging = run(s, down(nodeAt(s, 3)), move(plus(nodeAt(s, 3), 20, 0)));
    const edited = reduce(s, { type: 'toggleNoTouch', node: 2 });
    const zoomed = reduce(s, { type: 'zoom', at: EMPTY, factor: 1.5 });
    const resized = reduce(s, { type: 'resize', width: 640, height: 480, pixelRatio: 1 });
    for (const t of [dragging, edited, zoomed, resized]) expect(staticLayerStale(drawn, staticScene(t))).toBe(true);
    expect(staticLayerStale(staticScene(edited), staticScene(reduce(edited, { type: 'undo' })))).toBe(true);
  });

  it('marks the selection and the hover, and draws them only around themselves', () => {
    const s = start();
    expect(marksOf(s)).toEqual({ rods: [], nodes: [], newRod: null });
    expect(marksRegion(staticScene(s), marksOf(s))).toEqual([]);
    const t = run(s, down(rodMid(s, 1)), up(), move(nodeAt(s, 3)));
    const marks = marksOf(t);
    expect(marks.rods).toEqual([{ index: 1, tone: 'selected' }]);
    expect(marks.nodes).toEqual([{ index: 3, tone: 'hover' }]);
    const region = marksRegion(staticScene(t), marks);
    const inside = (p: Point) => region.some((r) => p.x >= r.x && p.x <= r.x + r.w && p.y >= r.y && p.y <= r.y + r.h);
    for (const p of [nodeAt(s, 1), nodeAt(s, 2), rodMid(s, 1), nodeAt(s, 3)]) expect(inside(p)).toBe(true);
    expect(inside(nodeAt(s, 0))).toBe(false);
    expect(inside(EMPTY)).toBe(false);
    // Selected and hovered at once: one mark, the selection's.
    expect(marksOf(reduce(t, move(rodMid(s, 1)))).rods).toEqual([{ index: 1, tone: 'selected' }]);
  });
});
