import { describe, expect, it } from 'vitest';
import { canRedo, canUndo, record, redo, timeline, undo } from '../../web/src/editor/history';

describe('editor history timeline', () => {
  it('records, undoes and redoes without touching the timelines it came from', () => {
    const t0 = timeline(1);
    const t1 = record(t0, 2);
    const t2 = record(t1, 3);
    expect(t0).toEqual({ past: [], present: 1, future: [] });
    expect(t2).toEqual({ past: [1, 2], present: 3, future: [] });
    const back = undo(t2);
    expect(back).toEqual({ past: [1], present: 2, future: [3] });
    expect(t2.present).toBe(3);
    expect(redo(back)).toEqual(t2);
    expect(record(back, 9)).toEqual({ past: [1, 2], present: 9, future: [] });
  });

  it('gives the same timeline back when nothing changes', () => {
    const t = timeline({ n: 1 });
    expect(undo(t)).toBe(t);
    expect(redo(t)).toBe(t);
    expect(record(t, t.present)).toBe(t);
    expect(record(t, { n: 1 }, (a, b) => a.n === b.n)).toBe(t);
    expect(canUndo(t) || canRedo(t)).toBe(false);
  });

  it('keeps at most `limit` undo steps, dropping the oldest', () => {
    let t = timeline(0);
    for (let i = 1; i <= 5; i++) t = record(t, i, Object.is, 3);
    expect(t.past).toEqual([2, 3, 4]);
    let h = timeline(0);
    for (let i = 1; i <= 4; i++) h = record(h, i, Object.is, 2);
    const presents: number[] = [];
    for (let k = 0; k < 3; k++) {
      h = undo(h);
      presents.push(h.present);
    }
    expect(presents).toEqual([3, 2, 2]);
  });
});
