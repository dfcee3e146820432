/** The rod editor's document: drawing ↔ figure, edits, structure checks, undo. */
import { describe, expect, it } from 'vitest';
import { canRedo, canUndo, record, redo, timeline, undo } from '../../web/src/editor/history';
import { hitTest } from '../../web/src/editor/hit';
import {
  addRod,
  angleWithin,
  centreOfMass,
  coreCanCheck,
  deleteNode,
  deleteRod,
  docToFigure,
  figureToDoc,
  jointAngles,
  moveNode,
  newDoc,
  placeStanding,
  setLength,
  setReference,
  setRod,
  structuralIssues,
  toggleNoTouch,
  topologyOf,
  wrapAngle,
  type EditorDoc,
} from '../../web/src/editor/model';
import { STAR_MAN } from '../support/shared-state';
import type { Figure } from '../../web/src/config/schema';

const close = (a: number, b: number, eps = 1e-9): void => expect(Math.abs(a - b)).toBeLessThan(eps);
const star = (): Figure => structuredClone(STAR_MAN);

/** A small chain drawn by hand: node 0 on the ground, rods going up and right. */
function chain(): EditorDoc {
  let d = newDoc('chain');
  d = addRod(d, 1, { x: 0.5, y: 0.9 });
  d = addRod(d, 2, { x: 0.9, y: 0.6 });
  return d;
}

describe('angles', () => {
  it('wraps into (−π, π] and picks the representative inside the limits', () => {
    close(wrapAngle(3 * Math.PI), Math.PI);
    close(wrapAngle(-Math.PI), Math.PI);
    close(wrapAngle(0.25), 0.25);
    close(angleWithin(-Math.PI + 0.1, 0, 2 * Math.PI), Math.PI + 0.1);
    close(angleWithin(0.5, -1, 1), 0.5);
    close(angleWithin(0.5 + 2 * Math.PI, -1, 1), 0.5);
    // Outside the limits: the nearest representative, still outside (the core reports it).
    close(angleWithin(2, -1, 1), 2);
  });
});

describe('drawing ↔ figure', () => {
  it('reproduces a preset figure exactly, standing on the ground', () => {
    const fig = star();
    const doc = figureToDoc(fig);
    expect(doc.nodes).toHaveLength(6);
    expect(Math.min(...doc.nodes.map((p) => p.y))).toBeCloseTo(0, 12);
    close(centreOfMass(doc).x, 0, 1e-12);
    // Head straight up from the hub.
    close(doc.nodes[1]!.x - doc.nodes[0]!.x, 0, 1e-12);
    close(doc.nodes[1]!.y - doc.nodes[0]!.y, 0.6, 1e-12);
    const back = docToFigure(doc, fig);
    expect(back).toEqual({ ...fig, noTouch: [1] });
    // Without the prior, numbers agree to rounding.
    const fresh = docToFigure(doc);
    fresh.rods.forEach((r, i) => {
      close(r.length, fig.rods[i]!.length);
      close(r.angle, fig.rods[i]!.angle);
    });
  });

  it('measures lengths and relative joint angles from the drawing', () => {
    const d = chain();
    const fig = docToFigure(d);
    expect(fig.rods).toHaveLength(3);
    close(fig.rods[0]!.angle, Math.PI / 2); // reference: absolute, straight up
    close(fig.rods[1]!.length, Math.hypot(0.5, 0.3));
    close(fig.rods[1]!.angle, Math.atan2(0.3, 0.5) - Math.PI / 2);
    close(fig.rods[2]!.angle, wrapAngle(Math.atan2(-0.3, 0.4) - Math.atan2(0.3, 0.5)));
    // And back: same shape.
    const again = figureToDoc(fig);
    const placed = placeStanding(d);
    again.nodes.forEach((p, i) => {
      close(p.x, placed.nodes[i]!.x, 1e-9);
      close(p.y, placed.nodes[i]!.y, 1e-9);
    });
  });

  it('keeps a rod pointing away from the shared node whichever way it was drawn', () => {
    // Rod 1 drawn from the new node towards the tip of rod 0 (b = 1 is shared).
    const d: EditorDoc = {
      name: 'x',
      nodes: [
        { x: 0, y: 0 },
        { x: 0, y: 1 },
        { x: 1, y: 1 },
      ],
      rods: [
        { a: 0, b: 1, mass: 1, min: 0, max: 0 },
        { a: 2, b: 1, mass: 1, min: -Math.PI, max: Math.PI },
      ],
      reference: 0,
      noTouch: [],
    };
    const topo = topologyOf(d.rods, 0, 3)!;
    expect(topo.base[1]).toBe(1);
    expect(topo.tip[1]).toBe(2);
    close(docToFigure(d).rods[1]!.angle, -Math.PI / 2); // right turn from "up"
  });
});

describe('edits', () => {
  it('adds, moves and deletes, keeping node numbers compact', () => {
    let d = chain();
    expect(d.nodes).toHaveLength(4);
    d = moveNode(d, 3, { x: 1, y: 1 });
    expect(d.nodes[3]).toEqual({ x: 1, y: 1 });
    d = toggleNoTouch(d, 3);
    expect(d.noTouch).toEqual([3]);
    d = deleteRod(d, 2);
    expect(d.rods).toHaveLength(2);
    expect(d.nodes).toHaveLength(3); // node 3 went with its rod
    expect(d.noTouch).toEqual([]);
    d = deleteNode(d, 0); // the reference rod goes; rod 1 (old) becomes the reference
    expect(d.rods).toHaveLength(1);
    expect(d.reference).toBe(0);
    expect(d.nodes).toHaveLength(2);
    expect(deleteRod(d, 0)).toBe(d); // the last rod stays
    expect(deleteNode(d, 0)).toBe(d);
  });

  it('deleting a middle rod disconnects, and the structure check names the loose rod', () => {
    let d = chain();
    d = deleteRod(d, 1);
    expect(d.rods).toHaveLength(2);
    expect(d.nodes).toHaveLength(4);
    expect(coreCanCheck(d)).toBe(false);
    const issues = structuralIssues(d);
    expect(issues).toEqual([{ kind: 'disconnected', rod: 1, node: null, message: 'Rod 1 is not connected to the reference rod 0.' }]);
  });

  it('joining two existing nodes closes a loop', () => {
    let d = chain();
    d = addRod(d, 3, 0);
    expect(d.rods).toHaveLength(4);
    expect(coreCanCheck(d)).toBe(true);
    expect(structuralIssues(d)[0]).toMatchObject({ kind: 'cycle', rod: 3 });
    expect(addRod(d, 3, 0)).toBe(d); // no duplicate rods
    expect(addRod(d, 2, 2)).toBe(d); // no self loops
  });

  it('sets a length by moving the outer end and everything beyond it', () => {
    let d = chain();
    d = setLength(d, 1, 1);
    close(Math.hypot(d.nodes[2]!.x - d.nodes[1]!.x, d.nodes[2]!.y - d.nodes[1]!.y), 1);
    // rod 2 moved along, unchanged
    close(Math.hypot(d.nodes[3]!.x - d.nodes[2]!.x, d.nodes[3]!.y - d.nodes[2]!.y), 0.5);
    expect(d.nodes[0]).toEqual({ x: 0, y: 0 });
    d = setRod(d, 2, { mass: 2.5, min: -1, max: 1 });
    expect(d.rods[2]).toMatchObject({ mass: 2.5, min: -1, max: 1 });
  });

  it('a new reference rod gets a relative angle for the old one, widening limits it would break', () => {
    let d = figureToDoc(star());
    d = setReference(d, 3); // a leg becomes the reference
    expect(d.reference).toBe(3);
    // The old head (limits [0, 0]) is now a joint with the full turn.
    expect(d.rods[0]).toMatchObject({ min: -Math.PI, max: Math.PI });
    const angles = jointAngles(d);
    expect(angles[3]).toBeNull();
    expect(angles.filter((a) => a !== null)).toHaveLength(4);
  });
});

describe('history and hits', () => {
  it('undoes and redoes', () => {
    let h = record(record(timeline(1), 2), 3);
    h = undo(h);
    expect(h.present).toBe(2);
    h = undo(h);
    expect(h.present).toBe(1);
    expect(canUndo(h)).toBe(false);
    h = redo(h);
    expect(h.present).toBe(2);
    h = record(h, 5);
    expect(canRedo(h)).toBe(false);
    h = record(h, 5);
    expect(undo(h).present).toBe(2);
  });

  it('finds nodes before rods', () => {
    const nodes = [
      { x: 0, y: 0 },
      { x: 100, y: 0 },
    ];
    const rods = [{ a: 0, b: 1 }];
    expect(hitTest({ x: 3, y: 2 }, nodes, rods)).toEqual({ kind: 'node', index: 0 });
    expect(hitTest({ x: 50, y: 4 }, nodes, rods)).toEqual({ kind: 'rod', index: 0 });
    expect(hitTest({ x: 50, y: 40 }, nodes, rods)).toBeNull();
    expect(hitTest({ x: 3, y: 2 }, nodes, rods, 12, 8, 0)).toEqual({ kind: 'rod', index: 0 });
  });
});
