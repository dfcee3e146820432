/**
 * The coordinator's workers as the run modes see them: slots to acquire and release, calls
 * that fail cleanly while a worker is being replaced, and retries around crashes.
 */
import type { WorkerPool } from '../pool';
import type { CoreMethod, ParamsOf, ResultOf } from '../protocol';

/** One worker of the coordinator (a one-worker pool, replaced whole when it crashes). */
export interface Slot {
  index: number;
  pool: WorkerPool | null;
  busy: boolean;
  /** Bumped on each replacement. */
  generation: number;
  replacing: Promise<void> | null;
  /** Keys of the state opened on the current worker (lost when it is replaced). */
  opened: Set<string>;
}

/** What a run mode may do with the coordinator's workers. */
export interface Workers {
  /** Target wall time of one step message, ms. */
  readonly stepMs: number;
  /** A free slot (waits for one), marked busy. */
  acquire(): Promise<Slot>;
  /** Every slot free right now, marked busy. */
  grabFree(): Slot[];
  release(slot: Slot): void;
  call<M extends CoreMethod>(slot: Slot, method: M, params: ParamsOf<M>): Promise<ResultOf<M>>;
  /** Runs `body` on `slots`, replacing crashed workers and retrying it up to the coordinator's limit. */
  withRetries<T>(slots: Slot[], body: (attempt: number) => Promise<T>): Promise<T>;
}
