/** Undo and redo over immutable snapshots. */
export class History<T> {
  private past: T[] = [];
  private future: T[] = [];

  constructor(
    private current: T,
    private readonly limit = 200,
  ) {}

  get value(): T {
    return this.current;
  }

  get canUndo(): boolean {
    return this.past.length > 0;
  }

  get canRedo(): boolean {
    return this.future.length > 0;
  }

  /** A new state; the redo list is dropped. Equal states (by `same`) are not recorded twice. */
  push(next: T, same: (a: T, b: T) => boolean = Object.is): void {
    if (same(this.current, next)) return;
    this.past.push(this.current);
    if (this.past.length > this.limit) this.past.shift();
    this.current = next;
    this.future = [];
  }

  /** Replaces the current state without a history entry (e.g. while dragging). */
  replace(next: T): void {
    this.current = next;
  }

  undo(): T {
    const prev = this.past.pop();
    if (prev === undefined) return this.current;
    this.future.push(this.current);
    this.current = prev;
    return prev;
  }

  redo(): T {
    const next = this.future.pop();
    if (next === undefined) return this.current;
    this.past.push(this.current);
    this.current = next;
    return next;
  }

  /** Forgets everything before and after: `value` becomes the only state. */
  reset(value: T): void {
    this.past = [];
    this.future = [];
    this.current = value;
  }
}
