/**
 * The coordinator: runs searches on a pool of core workers, written once for every
 * runtime. The browser hands it Web Workers (`startCoreWebWorker`), the CLI and the
 * Node tests hand it worker_threads (`startCoreNodeWorker`); it only sees the
 * {@link WorkerEndpoint} interface.
 *
 * ## Public API
 * ```ts
 * const c = new Coordinator(() => startCoreWebWorker(0), 4);
 * await c.start();                                   // every worker loads the WASM core
 * // One run over the whole pool, with live progress and a live best-so-far curve:
 * const h = c.runSearch({ id: 'a', spec: { config, algorithm: { preset: 'GGA-1' }, budget: 40000, seed: 0 } });
 * h.onProgress((p) => …);                            // ~every 100 ms
 * h.onCurve((start, values) => …);                   // best-so-far for evaluations start … start+values.length−1
 * h.onBest(({ genome, fitness, evaluations }) => …); // the best controller, whenever it improves
 * h.onArchive(({ elites, coverage, qdScore }) => …); // a run with a behaviour grid: elites that changed
 * h.pause(); h.resume(); h.stop();                   // stop keeps what was found
 * const r = await h.result;                          // JobResult
 * // A comparison: whole runs spread over the workers, results in job order.
 * const rs = await c.runJobs(jobs, (p) => …, abortSignal);
 * c.close();
 * ```
 * - {@link RunJob}: `{ id, spec: RunSpecJson, checkpointEvery? }`; `spec` is the core's
 *   RunSpec `{config: {figure, physics, fitness}, algorithm: {preset} | {algorithm, …}, budget, seed}`.
 * - {@link JobResult}: `{ id, curve (best-so-far after every evaluation), bestFitness,
 *   bestGenome, invalid, evaluations, stopped }`, plus `checkpoints` (best-so-far after
 *   every `checkpointEvery` evaluations and at the end, when asked for) and `elapsedMs`.
 * - {@link Parallelism} of `runSearch` (default: by algorithm, {@link defaultParallelism}):
 *   - `'whole'`: the run on one worker, stepping ~100 ms of evaluations per message, the
 *     next step always queued behind the running one (steady-state algorithms: ssga, ep2,
 *     shc; batches of 1–2 do not pay to split).
 *   - `'sliced'`: one worker holds the `SearchRun`; each batch (a generation) is cut into
 *     contiguous row slices, one per worker, evaluated there (`evaluateRows`), and the
 *     fitness collected by row index is reported back (gga, ep1, pga, cmaes).
 *   - `'lineages'`: every worker holds a replica of the run and evaluates its share of the
 *     rows over the run's lineage-independent rounds (sphc between reseeds, rgt), ~3 ×
 *     `stepMs` at a time; then every replica replays those rounds with all the shares as
 *     it starts its next climb (`runClimb`; `runSync` before a pause or the end; the core's
 *     `Driver::climb`).
 *   With a single worker, `'sliced'` and `'lineages'` run as `'whole'` (the same result,
 *   without the exchanges).
 *   - `'demes'`: dga with demes spread over the workers (deme d on worker d mod k); each
 *     worker runs one epoch of its demes per message; the coordinator routes the migrants
 *     at every epoch boundary (every deme's migrants, in deme order, go to every worker,
 *     whose `DemeRun.receive` keeps its share via the core's `route_migrants`), and puts
 *     the evaluations in the global order of `DgaParams::evaluation_index`.
 *
 * ## Guarantees
 * - Results depend only on the RunSpec (configuration, algorithm, budget, seed), never on
 *   the number of workers, the parallelism, step sizes or timing: every mode gives the
 *   same curve, best fitness and genome, bit for bit, as one `SearchRun` stepped alone.
 * - A worker that crashes (script error, exit, no answer) is replaced by a new one (at
 *   once if it was idle, `onWorkerReplaced` tells) and its work redone with the same result: a whole run restarts from scratch (its
 *   best-so-far callbacks resume where they were, nothing is reported twice), a sliced
 *   run's holder is rebuilt by replaying the fitness values so far, a slice is evaluated
 *   again, a deme run restarts. After `maxRetries` crashes of one job it fails.
 * - Messages: a whole run steps ~`stepMs` (100 ms) of evaluations per message (two in
 *   flight: the worker never waits for the page; a stop or pause ends after the queued one), a
 *   lineage run climbs ~3 × `stepMs` per exchange (one round trip), a sliced run one generation, a deme run one epoch; `Float64Array`s are transferred.
 *   Progress, curve and best callbacks fire at most every ~`stepMs` (and at the end; after
 *   every reply with `stepMs: 0`, whose whole runs then step one evaluation at a time). A
 *   worker sends the best genome only with a step reply after the best improved.
 * - `onBest` hears strictly better bests only (the last one is the result's best, genome
 *   bit for bit); `evaluations` is the count after which that best was first found.
 * - A paused run stands still once the requests in flight have landed, and its listeners
 *   then hear all it knows (`hooks.onParked` tells when).
 * - Test hooks (`hooks`): `onStep` hears every reply a run takes in, with its evaluations,
 *   and may pause, stop or hold the run right there; so a test acts at an exact point,
 *   whatever the machine's speed.
 * - `runJobs(…, signal)`: aborting stops the running jobs (they keep what they found)
 *   and skips the rest; every job still resolves, with `stopped: true`.
 */
import type { WorkerEndpoint } from '../endpoint';
import { WorkerPool } from '../pool';
import { WorkerFailure, type CoreMethod, type ParamsOf, type ResultOf } from '../protocol';
import { Control, isCrash, Sink, StoppedError } from './control';
import { runDemes } from './demes';
import {
  defaultParallelism,
  usableParallelism,
  type CoordinatorHooks,
  type CoordinatorOptions,
  type JobProgress,
  type JobResult,
  type Parallelism,
  type RunHandle,
  type RunJob,
} from './jobs';
import { runLineages } from './lineages';
import { runSliced } from './sliced';
import { runWhole } from './whole';
import type { Slot, Workers } from './workers';

export * from './jobs';
export { joinMigrants } from './demes';

export class Coordinator {
  private readonly slots: Slot[] = [];
  private readonly waiting: ((slot: Slot) => void)[] = [];
  private readonly controls = new Set<Control>();
  private readonly stepMs: number;
  private readonly maxRetries: number;
  private readonly initTimeoutMs: number;
  private readonly warmUp: boolean;
  private readonly onWorkerReplaced: ((index: number, reason: string) => void) | undefined;
  private readonly hooks: CoordinatorHooks;
  private closed = false;
  /** The workers as the run modes use them. */
  private readonly workers: Workers;

  constructor(
    private readonly makeEndpoint: () => WorkerEndpoint,
    size: number,
    options: CoordinatorOptions = {},
  ) {
    if (!Number.isInteger(size) || size < 1) throw new RangeError(`coordinator size must be a positive integer, got ${size}`);
    this.stepMs = options.stepMs ?? 100;
    this.workers = {
      stepMs: this.stepMs,
      acquire: () => this.acquire(),
      grabFree: () => this.grabFree(),
      release: (slot) => this.release(slot),
      call: (slot, method, params) => this.call(slot, method, params),
      withRetries: (slots, body) => this.withRetries(slots, body),
    };
    this.maxRetries = options.maxRetries ?? 3;
    this.initTimeoutMs = options.initTimeoutMs ?? 30_000;
    this.onWorkerReplaced = options.onWorkerReplaced;
    this.warmUp = options.warmUp === true;
    this.hooks = options.hooks ?? {};
    for (let index = 0; index < size; index++) {
      this.slots.push({ index, pool: null, busy: true, generation: 0, replacing: null, opened: new Set() });
    }
  }

  /** Number of workers. */
  get size(): number {
    return this.slots.length;
  }

  /** Starts every worker and loads the core in each; rejects if any cannot start. */
  async start(): Promise<void> {
    const pools = await Promise.allSettled(this.slots.map((slot) => this.startPool(slot)));
    const failed = pools.find((p): p is PromiseRejectedResult => p.status === 'rejected');
    if (failed) {
      for (const p of pools) if (p.status === 'fulfilled') p.value.terminate();
      throw failed.reason;
    }
    pools.forEach((p, i) => {
      const slot = this.slots[i]!;
      slot.pool = (p as PromiseFulfilledResult<WorkerPool>).value;
      this.release(slot);
    });
  }

  /** One run over the pool. */
  runSearch(job: RunJob, parallelism: Parallelism = defaultParallelism(job.spec)): RunHandle {
    const { ctl, sink } = this.track(job);
    this.controls.add(ctl);
    const usable = usableParallelism(job.spec, parallelism);
    const mode = this.slots.length === 1 && (usable === 'sliced' || usable === 'lineages') ? 'whole' : usable;
    const run =
      mode === 'demes'
        ? runDemes(this.workers, job, ctl, sink)
        : mode === 'sliced'
          ? runSliced(this.workers, job, ctl, sink)
          : mode === 'lineages'
            ? runLineages(this.workers, job, ctl, sink)
            : runWhole(this.workers, job, ctl, sink);
    const result = run.finally(() => {
      this.controls.delete(ctl);
      sink.close();
    });
    return {
      pause: () => ctl.pause(),
      resume: () => ctl.resume(),
      stop: () => ctl.stop(),
      setPace: (pace) => ctl.setPace(pace),
      result,
      onProgress: (cb) => void sink.progressCbs.push(cb),
      onCurve: (cb) => void sink.curveCbs.push(cb),
      onBest: (cb) => void sink.bestCbs.push(cb),
      onArchive: (cb) => void sink.archiveCbs.push(cb),
    };
  }

  /**
   * A comparison: every job a whole run on one worker, as many at once as there are
   * workers, started in job order. Resolves with the results in job order. `onResult`
   * (an extension) hears each result as soon as its job ends.
   */
  async runJobs(
    jobs: RunJob[],
    onProgress?: (p: JobProgress) => void,
    signal?: AbortSignal,
    onResult?: (result: JobResult, index: number) => void,
  ): Promise<JobResult[]> {
    const tracked = jobs.map((job) => this.track(job));
    const ctls = tracked.map((t) => t.ctl);
    for (const c of ctls) this.controls.add(c);
    const abort = (): void =>
      ctls.forEach((c) => {
        c.stop();
      });
    if (signal?.aborted) abort();
    signal?.addEventListener('abort', abort, { once: true });
    try {
      return await Promise.all(
        jobs.map(async (job, i) => {
          const sink = tracked[i]!.sink;
          if (onProgress) sink.progressCbs.push(onProgress);
          try {
            const r = await runWhole(this.workers, job, ctls[i]!, sink);
            onResult?.(r, i);
            return r;
          } catch (error) {
            abort(); // one job failed: the comparison is void, stop the others
            throw error;
          } finally {
            sink.close();
          }
        }),
      );
    } finally {
      signal?.removeEventListener('abort', abort);
      for (const c of ctls) this.controls.delete(c);
    }
  }

  /** A job's control and sink, wired to the test hooks. */
  private track(job: RunJob): { ctl: Control; sink: Sink } {
    const { onStep, onParked } = this.hooks;
    const sink = new Sink(job.id, job.spec.budget, this.stepMs);
    const ctl = new Control(() => {
      sink.flushNow(); // a run that stands still shows where it stands
      onParked?.({ id: job.id, evaluations: sink.known });
    });
    if (onStep) {
      sink.onStep = (evaluations) =>
        onStep({ id: job.id, evaluations, pause: () => ctl.pause(), stop: () => ctl.stop(), hold: () => ctl.hold() });
    }
    return { ctl, sink };
  }

  /** Terminates every worker; running jobs end as stopped or fail. */
  close(): void {
    if (this.closed) return;
    this.closed = true;
    for (const c of this.controls) c.stop();
    for (const slot of this.slots) {
      slot.pool?.terminate();
      slot.pool = null;
    }
    this.waiting.length = 0;
  }

  // --- workers --------------------------------------------------------------------

  /** A one-worker pool for `slot`; if that worker dies while idle, it is replaced at once. */
  private startPool(slot: Slot): Promise<WorkerPool> {
    let pool: WorkerPool | null = null;
    return WorkerPool.start({
      size: 1,
      createEndpoint: () => this.makeEndpoint(),
      initTimeoutMs: this.initTimeoutMs,
      init: { warmUp: this.warmUp },
      onStatus: (statuses) => {
        const s = statuses[0];
        if (s?.state !== 'failed' || !pool || slot.pool !== pool || slot.busy || this.closed) return;
        void this.replace(slot, slot.generation, s.failure?.message ?? 'the worker stopped').catch(() => {});
      },
    }).then((p) => (pool = p));
  }

  private acquire(): Promise<Slot> {
    if (this.closed) return Promise.reject(new StoppedError());
    const free = this.slots.find((s) => !s.busy);
    if (free) {
      free.busy = true;
      return Promise.resolve(free);
    }
    return new Promise((resolve) => this.waiting.push(resolve));
  }

  /** Every slot free right now (marked busy). */
  private grabFree(): Slot[] {
    const out = this.slots.filter((s) => !s.busy);
    for (const s of out) s.busy = true;
    return out;
  }

  private release(slot: Slot): void {
    const next = this.waiting.shift();
    if (next) next(slot);
    else slot.busy = false;
  }

  private async call<M extends CoreMethod>(slot: Slot, method: M, params: ParamsOf<M>): Promise<ResultOf<M>> {
    if (slot.replacing) await slot.replacing.catch(() => {});
    if (this.closed) return Promise.reject(new StoppedError());
    if (!slot.pool) return Promise.reject(new WorkerFailure({ stage: 'worker', message: 'the worker is being replaced' }, slot.index));
    return slot.pool.call(method, params, { worker: 0 });
  }

  private isDead(slot: Slot): boolean {
    return !slot.pool || slot.pool.statuses[0]?.state === 'failed';
  }

  /** Replaces the slot's worker unless that already happened since `generation`. */
  private async replace(slot: Slot, generation: number, reason: string): Promise<void> {
    if (this.closed) throw new StoppedError();
    if (slot.generation !== generation) return (await slot.replacing) ?? undefined;
    if (slot.replacing) return slot.replacing;
    slot.replacing = (async () => {
      slot.pool?.terminate();
      slot.pool = null;
      slot.opened.clear();
      slot.generation++;
      this.onWorkerReplaced?.(slot.index, reason);
      const pool = await this.startPool(slot);
      if (this.closed) {
        pool.terminate();
        throw new StoppedError();
      }
      slot.pool = pool;
    })().finally(() => {
      slot.replacing = null;
    });
    return slot.replacing;
  }

  /** Replaces every dead slot among `slots`. */
  private async replaceDead(slots: Slot[], generations: number[], reason: string): Promise<void> {
    await Promise.all(slots.map((s, i) => (this.isDead(s) ? this.replace(s, generations[i]!, reason) : undefined)));
  }

  /** Runs `body` on `slots`, replacing crashed workers and retrying it up to maxRetries. */
  private async withRetries<T>(slots: Slot[], body: (attempt: number) => Promise<T>): Promise<T> {
    for (let attempt = 0; ; attempt++) {
      const generations = slots.map((s) => s.generation);
      try {
        return await body(attempt);
      } catch (error) {
        if (this.closed || !isCrash(error) || attempt >= this.maxRetries) throw error;
        await this.replaceDead(slots, generations, error instanceof Error ? error.message : String(error));
      }
    }
  }
}
