/**
 * Undo and redo over immutable snapshots: a {@link Timeline} value and pure steps on it,
 * which the rod editor's reducer keeps in its state.
 */

/** The states before and after the present one, nearest last in both lists. */
export interface Timeline<T> {
  readonly past: readonly T[];
  readonly present: T;
  readonly future: readonly T[];
}

/** Most undo steps a timeline keeps. */
export const HISTORY_LIMIT = 200;

export const timeline = <T>(present: T): Timeline<T> => ({ past: [], present, future: [] });

export const canUndo = (t: Timeline<unknown>): boolean => t.past.length > 0;
export const canRedo = (t: Timeline<unknown>): boolean => t.future.length > 0;

/** A new present; the redo list is dropped. Equal states (by `same`) are not recorded twice: `t` comes back. */
export function record<T>(t: Timeline<T>, next: T, same: (a: T, b: T) => boolean = Object.is, limit = HISTORY_LIMIT): Timeline<T> {
  if (same(t.present, next)) return t;
  const past = [...t.past, t.present];
  return { past: past.length > limit ? past.slice(past.length - limit) : past, present: next, future: [] };
}

/** One step back; `t` itself when there is nothing to undo. */
export function undo<T>(t: Timeline<T>): Timeline<T> {
  if (!t.past.length) return t;
  return { past: t.past.slice(0, -1), present: t.past[t.past.length - 1]!, future: [...t.future, t.present] };
}

/** One step forward; `t` itself when there is nothing to redo. */
export function redo<T>(t: Timeline<T>): Timeline<T> {
  if (!t.future.length) return t;
  return { past: [...t.past, t.present], present: t.future[t.future.length - 1]!, future: t.future.slice(0, -1) };
}
