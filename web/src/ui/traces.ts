/**
 * Replay traces at any cost without blocking the page. A trace of up to
 * {@link PAGE_TRACE_STEPS} simulation steps is computed on the page (the lens core, a
 * few tens of milliseconds at most); a longer one — physics at the core's limits runs to
 * millions of steps — goes to a worker of its own, in pieces of {@link WORKER_PIECE_STEPS},
 * with progress after each piece and a cancel that takes effect at the next one. Both
 * give the same trace, bit for bit (`Core.tracer` equals `Core.trace`).
 */
import type { ConfigJson } from '../app/catalog';
import type { Lens } from '../render/lens';
import { parseTrace, type Trace } from '../render/trace';
import type { WorkerPool } from '../workers/pool';

/** Longest trace computed on the page: about 50 ms of simulation in WASM on a slow machine. */
export const PAGE_TRACE_STEPS = 100_000;
/** Steps per request to the trace worker: small enough that progress moves and cancel answers. */
export const WORKER_PIECE_STEPS = 100_000;

/** Thrown (as the rejection of {@link TraceJob.result}) when a trace was cancelled. */
export class TraceCancelled extends Error {
  constructor() {
    super('the replay was cancelled');
    this.name = 'TraceCancelled';
  }
}

export interface TraceJob {
  result: Promise<Trace>;
  cancel(): void;
}

export interface Traces {
  /** True when `config`'s trace is too long for the page. */
  heavy(config: ConfigJson): boolean;
  /** Computes a trace in the trace worker, reporting progress (0–1) after every piece. */
  inWorker(config: ConfigJson, genome: Float64Array, onProgress: (progress: number) => void): TraceJob;
}

export function createTraces(deps: {
  lens: () => Lens | null;
  startWorker: () => Promise<WorkerPool>;
  /** A test hook: heard after every piece, before the next; the trace waits for what it returns. */
  afterPiece?: (progress: number) => Promise<void> | void;
}): Traces {
  let worker: Promise<WorkerPool> | null = null;
  let next = 0;
  return {
    heavy(config) {
      const facts = deps.lens()?.factsOrNull(config);
      return facts !== null && facts !== undefined && facts.steps > PAGE_TRACE_STEPS;
    },
    inWorker(config, genome, onProgress) {
      let cancelled = false;
      const key = `trace-${++next}`;
      const result = (async () => {
        worker ??= deps.startWorker();
        let pool: WorkerPool;
        try {
          pool = await worker;
        } catch (error) {
          worker = null; // try again next time
          throw error;
        }
        await pool.call('traceOpen', { key, configJson: JSON.stringify(config), genome: genome.slice() });
        let done = false;
        try {
          while (!done) {
            if (cancelled) throw new TraceCancelled();
            const step = await pool.call('traceStep', { key, maxSteps: WORKER_PIECE_STEPS });
            done = step.done;
            onProgress(step.progress);
            await deps.afterPiece?.(step.progress);
          }
        } catch (error) {
          await pool.call('traceClose', { key, keep: false }).catch(() => {});
          throw error;
        }
        const { trace } = await pool.call('traceClose', { key, keep: true });
        return parseTrace(trace);
      })();
      return {
        result,
        cancel: () => {
          cancelled = true;
        },
      };
    },
  };
}
