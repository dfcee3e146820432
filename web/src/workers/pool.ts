/**
 * A pool of core workers: starts them, initialises each core, routes requests and
 * responses by id, and reports failures (a worker that cannot load, a core that cannot
 * start, a worker that stops answering).
 *
 * It knows no runtime: it drives {@link WorkerEndpoint}s made by `createEndpoint`, so
 * browser Web Workers and Node worker_threads share it.
 */
import type { WorkerEndpoint } from './endpoint';
import {
  isWorkerMessage,
  makeRequest,
  transferablesOf,
  WorkerFailure,
  type CoreInfo,
  type CoreMethod,
  type FailureInfo,
  type FromWorker,
  type ParamsOf,
  type ResultOf,
} from './protocol';

/** Upper bound on the pool size, whatever the machine reports. */
export const MAX_POOL_SIZE = 8;

/** `min(hardwareConcurrency || 2, cap)`, at least 1. */
export function defaultPoolSize(hardwareConcurrency: number | undefined, cap: number = MAX_POOL_SIZE): number {
  const hc = hardwareConcurrency && hardwareConcurrency > 0 ? Math.floor(hardwareConcurrency) : 2;
  return Math.max(1, Math.min(hc, cap));
}

export type WorkerState = 'starting' | 'ready' | 'failed';

export interface WorkerStatus {
  index: number;
  state: WorkerState;
  info?: CoreInfo;
  failure?: FailureInfo;
}

export interface PoolOptions {
  size: number;
  createEndpoint: (index: number) => WorkerEndpoint;
  /** Sent to every worker as its `init` request. */
  init?: ParamsOf<'init'>;
  /** A worker that has not become ready by then counts as failed. */
  initTimeoutMs?: number;
  /** Called whenever a worker's state changes (a fresh array each time). */
  onStatus?: (statuses: WorkerStatus[]) => void;
}

/** Thrown by {@link WorkerPool.start} when any worker fails to start. */
export class PoolStartError extends Error {
  readonly statuses: WorkerStatus[];
  /** The first failure, which the UI explains. */
  readonly failure: FailureInfo;

  constructor(statuses: WorkerStatus[]) {
    const failed = statuses.filter((s) => s.state === 'failed');
    const first = failed[0]?.failure ?? { stage: 'worker', message: 'a worker failed to start' };
    super(`${failed.length} of ${statuses.length} workers failed to start: ${first.message}`);
    this.name = 'PoolStartError';
    this.statuses = statuses;
    this.failure = first;
  }
}

interface Pending {
  worker: number;
  method: CoreMethod;
  resolve: (value: never) => void;
  reject: (error: Error) => void;
}

interface Slot {
  endpoint: WorkerEndpoint;
  status: WorkerStatus;
  pending: number;
}

export interface CallOptions {
  /** Send to this worker instead of the least busy one. */
  worker?: number;
}

export class WorkerPool {
  private readonly slots: Slot[] = [];
  private readonly pending = new Map<number, Pending>();
  private readonly onStatus: ((statuses: WorkerStatus[]) => void) | undefined;
  private nextId = 1;
  private closed = false;

  private constructor(options: PoolOptions) {
    this.onStatus = options.onStatus;
    for (let index = 0; index < options.size; index++) {
      const status: WorkerStatus = { index, state: 'starting' };
      let endpoint: WorkerEndpoint;
      try {
        endpoint = options.createEndpoint(index);
      } catch (error) {
        // e.g. the runtime has no Worker at all: the slot is failed from the start.
        const message = error instanceof Error ? error.message : String(error);
        endpoint = { post() {}, listen() {}, terminate() {} };
        status.state = 'failed';
        status.failure = { stage: 'worker', message: `the worker could not be created: ${message}` };
      }
      const slot: Slot = { endpoint, status, pending: 0 };
      this.slots.push(slot);
      endpoint.listen(
        (data) => this.receive(index, data),
        (message) => this.workerDied(index, { stage: 'worker', message }),
      );
    }
  }

  /**
   * Starts `size` workers and sends each its `init`. Resolves when all are ready; if any
   * fails (or times out), terminates them all and rejects with a {@link PoolStartError}.
   */
  static async start(options: PoolOptions): Promise<WorkerPool> {
    if (!Number.isInteger(options.size) || options.size < 1) {
      throw new RangeError(`pool size must be a positive integer, got ${options.size}`);
    }
    const pool = new WorkerPool(options);
    pool.emitStatus();
    const timeoutMs = options.initTimeoutMs ?? 30_000;
    const inits = pool.slots.map((slot, index) => {
      if (slot.status.state === 'failed') return Promise.reject(new WorkerFailure(slot.status.failure!, index));
      return withTimeout(pool.call('init', options.init ?? {}, { worker: index }), timeoutMs, () => {
        const failure: FailureInfo = {
          stage: 'timeout',
          message: `worker ${index + 1} did not start its core within ${Math.round(timeoutMs / 1000)} s`,
        };
        pool.workerDied(index, failure);
        return new WorkerFailure(failure, index);
      }).then(
        (info) => {
          slot.status = { index, state: 'ready', info };
          pool.emitStatus();
          return info;
        },
        (error: unknown) => {
          if (slot.status.state !== 'failed') {
            slot.status = { index, state: 'failed', failure: failureOf(error) };
            pool.emitStatus();
          }
          throw error;
        },
      );
    });
    const outcomes = await Promise.allSettled(inits);
    if (outcomes.some((o) => o.status === 'rejected')) {
      const statuses = pool.statuses;
      pool.terminate();
      throw new PoolStartError(statuses);
    }
    return pool;
  }

  get size(): number {
    return this.slots.length;
  }

  get readyCount(): number {
    return this.slots.filter((s) => s.status.state === 'ready').length;
  }

  /** A snapshot of every worker's state. */
  get statuses(): WorkerStatus[] {
    return this.slots.map((s) => ({ ...s.status }));
  }

  /** Calls `method` on one worker (the least busy ready one unless `options.worker`). */
  call<M extends CoreMethod>(method: M, params: ParamsOf<M>, options: CallOptions = {}): Promise<ResultOf<M>> {
    if (this.closed) return Promise.reject(new Error('the worker pool has been terminated'));
    const index = options.worker ?? this.leastBusy();
    const slot = index === undefined ? undefined : this.slots[index];
    if (index === undefined || !slot) {
      return Promise.reject(new WorkerFailure({ stage: 'worker', message: 'no worker is available' }));
    }
    if (slot.status.state === 'failed') {
      return Promise.reject(new WorkerFailure(slot.status.failure!, index));
    }
    const id = this.nextId++;
    return new Promise<ResultOf<M>>((resolve, reject) => {
      this.pending.set(id, { worker: index, method, resolve: resolve as (v: never) => void, reject });
      slot.pending++;
      try {
        slot.endpoint.post(makeRequest(id, method, params), transferablesOf(params));
      } catch (error) {
        this.settle(id);
        reject(new WorkerFailure({ stage: 'request', message: failureOf(error).message }, index));
      }
    });
  }

  /**
   * Calls `method` once per item, spread over the ready workers, and returns the results
   * in the order of `items` — never in the order workers happen to finish.
   */
  map<M extends CoreMethod>(method: M, items: readonly ParamsOf<M>[]): Promise<ResultOf<M>[]> {
    return Promise.all(items.map((params) => this.call(method, params)));
  }

  /** Stops every worker; pending calls reject. */
  terminate(): void {
    if (this.closed) return;
    this.closed = true;
    for (const slot of this.slots) slot.endpoint.terminate();
    for (const [id, p] of [...this.pending]) {
      this.settle(id);
      p.reject(new Error('the worker pool has been terminated'));
    }
  }

  private leastBusy(): number | undefined {
    let best: Slot | undefined;
    for (const slot of this.slots) {
      if (slot.status.state !== 'ready') continue;
      if (!best || slot.pending < best.pending) best = slot;
    }
    return best?.status.index;
  }

  private settle(id: number): Pending | undefined {
    const p = this.pending.get(id);
    if (!p) return undefined;
    this.pending.delete(id);
    const slot = this.slots[p.worker];
    if (slot) slot.pending--;
    return p;
  }

  private receive(index: number, data: unknown): void {
    // A Node worker thread may still deliver a reply it posted before terminate() stopped
    // it; its call has already been rejected.
    if (this.closed) return;
    if (!isWorkerMessage(data)) {
      console.warn(`worker ${index}: ignored a malformed message`, data);
      return;
    }
    const message = data as FromWorker;
    if (message.type === 'hello') return;
    if (message.type !== 'result' && message.type !== 'failure') return;
    const p = this.pending.get(message.id);
    if (!p || p.worker !== index) {
      console.warn(`worker ${index}: reply to unknown request ${message.id}`);
      return;
    }
    this.settle(message.id);
    if (message.type === 'result') p.resolve(message.result as never);
    else p.reject(new WorkerFailure(message.failure, index));
  }

  private workerDied(index: number, failure: FailureInfo): void {
    const slot = this.slots[index];
    if (!slot || slot.status.state === 'failed') return;
    slot.status = { index, state: 'failed', failure };
    for (const [id, p] of [...this.pending]) {
      if (p.worker !== index) continue;
      this.settle(id);
      p.reject(new WorkerFailure(failure, index));
    }
    this.emitStatus();
  }

  private emitStatus(): void {
    if (!this.closed) this.onStatus?.(this.statuses);
  }
}

function failureOf(reason: unknown): FailureInfo {
  if (reason instanceof WorkerFailure) return { stage: reason.stage, message: reason.message };
  return { stage: 'worker', message: reason instanceof Error ? reason.message : String(reason) };
}

function withTimeout<T>(promise: Promise<T>, ms: number, onTimeout: () => Error): Promise<T> {
  return new Promise<T>((resolve, reject) => {
    const timer = setTimeout(() => reject(onTimeout()), ms);
    promise.then(
      (value) => {
        clearTimeout(timer);
        resolve(value);
      },
      (error: unknown) => {
        clearTimeout(timer);
        reject(error);
      },
    );
  });
}
