/**
 * Undo and redo over immutable snapshots: a {@link Timeline} value with pure steps (for
 * reducers), and {@link History}, the same as a mutable object.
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

export class History<T> {
  private t: Timeline<T>;

  constructor(
    current: T,
    private readonly limit = HISTORY_LIMIT,
  ) {
    this.t = timeline(current);
  }

  get value(): T {
    return this.t.present;
  }

  get canUndo(): boolean {
    return canUndo(this.t);
  }

  get canRedo(): boolean {
    return canRedo(this.t);
  }

  /** A new state; the redo list is dropped. Equal states (by `same`) are not recorded twice. */
  push(next: T, same: (a: T, b: T) => boolean = Object.is): void {
    this.t = record(this.t, next, same, this.limit);
  }

  /** Replaces the current state without a history entry (e.g. while dragging). */
  replace(next: T): void {
    this.t = { ...this.t, present: next };
  }

  undo(): T {
    this.t = undo(this.t);
    return this.t.present;
  }

  redo(): T {
    this.t = redo(this.t);
    return this.t.present;
  }

  /** Forgets everything before and after: `value` becomes the only state. */
  reset(value: T): void {
    this.t = timeline(value);
  }
}
