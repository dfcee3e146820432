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
 *   - `'whole'`: the run on one worker, stepping ~100 ms of evaluations per message
 *     (steady-state algorithms: ssga, ep2, shc; batches of 1–2 do not pay to split).
 *   - `'sliced'`: one worker holds the `SearchRun`; each batch (a generation) is cut into
 *     contiguous row slices, one per worker, evaluated there (`evaluateRows`), and the
 *     fitness collected by row index is reported back (gga, ep1, sphc, pga, cmaes, rgt).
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
 * - Messages: a whole run steps ~`stepMs` (100 ms) of evaluations per round trip, a
 *   sliced run one generation, a deme run one epoch; `Float64Array`s are transferred.
 *   Progress, curve and best callbacks fire at most every ~`stepMs` (and at the end). A
 *   worker sends the best genome only with a step reply after the best improved.
 * - `onBest` hears strictly better bests only (the last one is the result's best, genome
 *   bit for bit); `evaluations` is the count after which that best was first found.
 * - `runJobs(…, signal)`: aborting stops the running jobs (they keep what they found)
 *   and skips the rest; every job still resolves, with `stopped: true`.
 */
import { CATALOGUE } from '../generated/catalogue';
import type { AlgorithmJson, RunSpec } from '../config/run';
import type { WorkerEndpoint } from './endpoint';
import { WorkerPool } from './pool';
import { WorkerFailure, type CoreMethod, type ParamsOf, type ResultOf, type RunStatus } from './protocol';

/** A run as the coordinator passes it on: the configuration is the core's business. */
export type RunSpecJson = RunSpec<unknown, AlgorithmJson>;

export interface RunJob {
  id: string;
  spec: RunSpecJson;
  /** If set, the result also holds the best-so-far every this many evaluations. */
  checkpointEvery?: number;
}

export interface JobProgress {
  id: string;
  evaluations: number;
  budget: number;
  bestFitness: number;
  invalid: number;
  evalsPerSecond: number;
}

export interface JobResult {
  id: string;
  /** Best-so-far after every evaluation (length = evaluations). */
  curve: Float64Array;
  bestFitness: number;
  /** Empty when nothing valid was found. */
  bestGenome: Float64Array;
  invalid: number;
  evaluations: number;
  /** True when stopped (stop(), abort, close) before the budget was spent. */
  stopped: boolean;
  /** Best-so-far after `checkpointEvery`, 2·`checkpointEvery`, … and at the end (if asked). */
  checkpoints?: Float64Array;
  /** Wall time of the job, from getting its worker(s) to its result (queueing excluded). */
  elapsedMs: number;
}

export type Parallelism = 'whole' | 'sliced' | 'demes';

/** A run's best controller so far. */
export interface BestReport {
  genome: Float64Array;
  fitness: number;
  /** Evaluations after which it was first found. */
  evaluations: number;
}

export interface RunHandle {
  pause(): void;
  resume(): void;
  /** Ends the run at the next step boundary; the result keeps what was found. */
  stop(): void;
  readonly result: Promise<JobResult>;
  onProgress(cb: (p: JobProgress) => void): void;
  /** Incremental best-so-far for live charts: values for evaluations start, start+1, … */
  onCurve(cb: (start: number, values: Float64Array) => void): void;
  /** The best genome whenever the best fitness improves (and at the end, if not yet heard). */
  onBest(cb: (best: BestReport) => void): void;
}

export interface CoordinatorOptions {
  /** Target wall time of one step message and the callback interval, ms (default 100). */
  stepMs?: number;
  /** Crashes of one job's workers tolerated before the job fails (default 3). */
  maxRetries?: number;
  /** A worker that has not loaded its core by then counts as failed (default 30 s). */
  initTimeoutMs?: number;
  /** Called with the worker index and the reason whenever a crashed worker is replaced. */
  onWorkerReplaced?: (index: number, reason: string) => void;
}

/** The parallelism `runSearch` uses when none is given: the algorithm's, as the core's catalogue says. */
export function defaultParallelism(spec: RunSpecJson): Parallelism {
  const a = spec.algorithm as { preset?: unknown; algorithm?: unknown };
  return parallelismOf(typeof a.preset === 'string' ? a.preset : null, typeof a.algorithm === 'string' ? a.algorithm : null);
}

/** How a preset's (or an algorithm id's) runs spread over workers; 'whole' when unknown. */
export function parallelismOf(preset: string | null, algorithm: string | null = null): Parallelism {
  // Preset names are case-insensitive, as in the core.
  const wanted = preset?.toUpperCase();
  const id = preset !== null ? CATALOGUE.presets.find((p) => p.name === wanted)?.algorithm : algorithm;
  return CATALOGUE.algorithms.find((x) => x.id === id)?.parallelism ?? 'whole';
}

/**
 * Evaluation counts of the checkpoints of a curve of `length`: `every`, `2·every`, …,
 * plus `length` itself when it is not a multiple (the core's `checkpoints`).
 */
export function checkpointCounts(length: number, every: number): number[] {
  const out: number[] = [];
  if (!(every >= 1) || length <= 0) return out;
  for (let n = every; n <= length; n += every) out.push(n);
  if (length % every !== 0) out.push(length);
  return out;
}

/** Best-so-far at {@link checkpointCounts}. */
export function checkpointsOf(curve: Float64Array, every: number): Float64Array {
  return Float64Array.from(checkpointCounts(curve.length, every), (n) => curve[n - 1]!);
}

/** Pause / stop state of one job. */
class Control {
  paused = false;
  stopped = false;
  private wake: (() => void)[] = [];

  pause(): void {
    if (!this.stopped) this.paused = true;
  }
  resume(): void {
    this.paused = false;
    this.flush();
  }
  stop(): void {
    this.stopped = true;
    this.paused = false;
    this.flush();
  }
  /** Resolves when not paused (immediately if running or stopped). */
  gate(): Promise<void> {
    if (!this.paused) return Promise.resolve();
    return new Promise((resolve) => this.wake.push(resolve));
  }
  private flush(): void {
    const w = this.wake;
    this.wake = [];
    for (const f of w) f();
  }
}

/** Listeners and the best-so-far curve of one job; dedups values redone after a crash. */
class Sink {
  readonly curve: Float64Array;
  /** Values known so far (a prefix of the curve). */
  known = 0;
  /** Values already passed to curve listeners. */
  private emitted = 0;
  private lastFlush = 0;
  private lastProgress = 0;
  readonly curveCbs: ((start: number, values: Float64Array) => void)[] = [];
  readonly progressCbs: ((p: JobProgress) => void)[] = [];
  readonly bestCbs: ((best: BestReport) => void)[] = [];
  /** The best so far, and whether listeners have heard it. */
  private best: BestReport | null = null;
  private bestHeard = true;
  /** When the job got its worker(s) (not when it was queued). */
  private started = now();

  constructor(
    readonly id: string,
    readonly budget: number,
    private readonly intervalMs: number,
  ) {
    this.curve = new Float64Array(Math.max(0, budget));
  }

  /** The job got its worker(s): its time and rate count from now. */
  begin(): void {
    this.started = now();
  }

  /** Best-so-far values for evaluations `from …` (may repeat known ones after a crash). */
  accept(from: number, values: Float64Array): void {
    const end = Math.min(from + values.length, this.budget);
    if (end <= from) return;
    this.curve.set(values.subarray(0, end - from), from);
    if (end > this.known) this.known = end;
  }

  /**
   * The best so far, found after `evaluations` (by default: where the known curve first
   * reaches `fitness`, looking back from `upTo`); kept when strictly better (or as good and
   * found earlier), passed on at the next flush. Values redone after a crash repeat.
   */
  improve(fitness: number, genome: Float64Array, evaluations: number): void {
    if (!(fitness > -Infinity) || genome.length === 0) return;
    const b = this.best;
    if (b && !(fitness > b.fitness || (fitness === b.fitness && evaluations < b.evaluations))) return;
    this.best = { genome, fitness, evaluations };
    this.bestHeard = false;
  }

  /** Passes new curve values, the best and progress to the listeners (throttled unless `force`). */
  flush(progress: Omit<JobProgress, 'id' | 'budget' | 'evalsPerSecond'>, force = false): void {
    const t = now();
    if (!force && t - this.lastFlush < this.intervalMs) return;
    this.lastFlush = t;
    if (this.known > this.emitted) {
      const values = this.curve.slice(this.emitted, this.known);
      const start = this.emitted;
      this.emitted = this.known;
      for (const cb of this.curveCbs) cb(start, values);
    }
    if (!this.bestHeard && this.best) {
      this.bestHeard = true;
      for (const cb of this.bestCbs) cb(this.best);
    }
    if (force || t - this.lastProgress >= this.intervalMs) {
      this.lastProgress = t;
      const seconds = (t - this.started) / 1000;
      const p: JobProgress = {
        id: this.id,
        budget: this.budget,
        ...progress,
        evalsPerSecond: seconds > 0 ? progress.evaluations / seconds : 0,
      };
      for (const cb of this.progressCbs) cb(p);
    }
  }

  result(
    final: { bestFitness: number; bestGenome: Float64Array; invalid: number; evaluations: number },
    stopped: boolean,
    every?: number,
  ): JobResult {
    // A run redone after a crash may have stopped before the first attempt got as far.
    this.known = Math.min(this.known, final.evaluations);
    const curve = this.curve.slice(0, this.known);
    const r: JobResult = {
      id: this.id,
      curve,
      bestFitness: final.bestFitness,
      bestGenome: final.bestGenome,
      invalid: final.invalid,
      evaluations: this.known,
      stopped,
      elapsedMs: now() - this.started,
    };
    if (every && every >= 1) r.checkpoints = checkpointsOf(curve, every);
    return r;
  }
}

const now = (): number => (typeof performance !== 'undefined' ? performance.now() : Date.now());

/** One worker of the coordinator (a one-worker pool, replaced whole when it crashes). */
interface Slot {
  index: number;
  pool: WorkerPool | null;
  busy: boolean;
  /** Bumped on each replacement. */
  generation: number;
  replacing: Promise<void> | null;
  /** Keys of the state opened on the current worker (lost when it is replaced). */
  opened: Set<string>;
}

/** A failure that means the worker is gone (its state with it), not a bad request. */
function isCrash(error: unknown): boolean {
  if (error instanceof WorkerFailure) return error.stage === 'worker' || error.stage === 'timeout';
  return error instanceof Error && /worker pool has been terminated|no worker is available|failed to start/.test(error.message);
}

class StoppedError extends Error {
  constructor() {
    super('the coordinator was closed');
    this.name = 'StoppedError';
  }
}

let keySeq = 0;

export class Coordinator {
  private readonly slots: Slot[] = [];
  private readonly waiting: ((slot: Slot) => void)[] = [];
  private readonly controls = new Set<Control>();
  private readonly stepMs: number;
  private readonly maxRetries: number;
  private readonly initTimeoutMs: number;
  private readonly onWorkerReplaced: ((index: number, reason: string) => void) | undefined;
  private closed = false;

  constructor(
    private readonly makeEndpoint: () => WorkerEndpoint,
    size: number,
    options: CoordinatorOptions = {},
  ) {
    if (!Number.isInteger(size) || size < 1) throw new RangeError(`coordinator size must be a positive integer, got ${size}`);
    this.stepMs = options.stepMs ?? 100;
    this.maxRetries = options.maxRetries ?? 3;
    this.initTimeoutMs = options.initTimeoutMs ?? 30_000;
    this.onWorkerReplaced = options.onWorkerReplaced;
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
    const ctl = new Control();
    const sink = new Sink(job.id, job.spec.budget, this.stepMs);
    this.controls.add(ctl);
    const run =
      parallelism === 'demes'
        ? this.runDemes(job, ctl, sink)
        : parallelism === 'sliced'
          ? this.runSliced(job, ctl, sink)
          : this.runWhole(job, ctl, sink);
    const result = run.finally(() => this.controls.delete(ctl));
    return {
      pause: () => ctl.pause(),
      resume: () => ctl.resume(),
      stop: () => ctl.stop(),
      result,
      onProgress: (cb) => void sink.progressCbs.push(cb),
      onCurve: (cb) => void sink.curveCbs.push(cb),
      onBest: (cb) => void sink.bestCbs.push(cb),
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
    const ctls = jobs.map(() => new Control());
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
          const sink = new Sink(job.id, job.spec.budget, this.stepMs);
          if (onProgress) sink.progressCbs.push(onProgress);
          try {
            const r = await this.runWhole(job, ctls[i]!, sink);
            onResult?.(r, i);
            return r;
          } catch (error) {
            abort(); // one job failed: the comparison is void, stop the others
            throw error;
          }
        }),
      );
    } finally {
      signal?.removeEventListener('abort', abort);
      for (const c of ctls) this.controls.delete(c);
    }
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

  // --- whole runs -----------------------------------------------------------------

  private async runWhole(job: RunJob, ctl: Control, sink: Sink): Promise<JobResult> {
    const empty = { bestFitness: -Infinity, bestGenome: new Float64Array(0), invalid: 0, evaluations: 0 };
    if (ctl.stopped) return sink.result(empty, true, job.checkpointEvery);
    const slot = await this.acquire();
    sink.begin();
    try {
      if (ctl.stopped) return sink.result(empty, true, job.checkpointEvery);
      const specJson = JSON.stringify(job.spec);
      return await this.withRetries([slot], async () => {
        const key = `run:${job.id}:${++keySeq}`;
        await this.call(slot, 'runOpen', { key, specJson });
        let evaluations = 0;
        let chunk = 8;
        let status: RunStatus | null = null;
        try {
          while (!status?.done) {
            await ctl.gate();
            if (ctl.stopped) break;
            const t0 = now();
            status = await this.call(slot, 'runStep', { key, maxEvaluations: chunk, curveFrom: evaluations });
            const done = status.evaluations - evaluations;
            sink.accept(evaluations, status.curve);
            evaluations = status.evaluations;
            if (status.bestGenome) sink.improve(status.bestFitness, status.bestGenome, status.bestAt ?? evaluations);
            const ms = now() - t0;
            // Aim at ~stepMs per step; grow at most 2× a step (smooth early progress).
            if (done > 0) chunk = Math.max(1, Math.min(2 * chunk, 1_000_000, Math.round((done * this.stepMs) / Math.max(ms, 1))));
            sink.flush(progressOf(status));
          }
        } catch (error) {
          if (!isCrash(error)) void this.call(slot, 'runClose', { key }).catch(() => {});
          throw error;
        }
        const final = await this.call(slot, 'runClose', { key });
        sink.flush({ evaluations, bestFitness: final.bestFitness, invalid: final.invalid }, true);
        return sink.result(final, !status?.done, job.checkpointEvery);
      });
    } finally {
      this.release(slot);
    }
  }

  // --- sliced generations ---------------------------------------------------------

  private async runSliced(job: RunJob, ctl: Control, sink: Sink): Promise<JobResult> {
    const first = await this.acquire();
    const slots = [first, ...this.grabFree()];
    sink.begin();
    const holder = first;
    const id = ++keySeq;
    const runKey = `run:${job.id}:${id}`;
    const coreKey = `core:${job.id}:${id}`;
    const specJson = JSON.stringify(job.spec);
    const configJson = JSON.stringify(job.spec.config);
    const budget = job.spec.budget;
    // Every fitness value reported so far, in order: replays a lost holder.
    const log = new Float64Array(Math.max(0, budget));
    let logged = 0;
    let dim = 0;
    let genes: Float64Array | null = null; // the pending batch
    let fitness: Float64Array | null = null; // its fitness, once evaluated
    let status: RunStatus | null = null;

    const ensure = async (s: Slot): Promise<void> => {
      if (s === holder && !s.opened.has(runKey)) {
        const replay = logged > 0 ? log.slice(0, logged) : undefined;
        const opened = await this.call(s, 'runOpen', replay ? { key: runKey, specJson, replay } : { key: runKey, specJson });
        dim = opened.genomeLen;
        s.opened.add(runKey);
      }
      if (!s.opened.has(coreKey)) {
        await this.call(s, 'coreOpen', { key: coreKey, configJson });
        s.opened.add(coreKey);
      }
    };

    try {
      const final = await this.withRetries(slots, async () => {
        while (true) {
          await ctl.gate();
          if (ctl.stopped || status?.done) break;
          await Promise.all(slots.map(ensure));
          if (!genes) {
            const next = await this.call(holder, 'runBatch', { key: runKey, curveFrom: logged });
            status = next;
            if (next.done || next.genes.length === 0) break;
            genes = next.genes;
            fitness = null;
          }
          if (!fitness) fitness = await this.evaluateSliced(slots, coreKey, genes, dim);
          const next = await this.call(holder, 'runBatch', { key: runKey, fitness: fitness.slice(), curveFrom: logged });
          log.set(fitness, logged);
          sink.accept(logged, next.curve);
          logged = next.evaluations;
          if (next.bestGenome) sink.improve(next.bestFitness, next.bestGenome, next.bestAt ?? logged);
          status = next;
          genes = next.genes.length > 0 ? next.genes : null;
          fitness = null;
          sink.flush(progressOf(next));
        }
        return this.call(holder, 'runClose', { key: runKey });
      });
      for (const s of slots) void this.call(s, 'coreClose', { key: coreKey }).catch(() => {});
      sink.flush({ evaluations: logged, bestFitness: final.bestFitness, invalid: final.invalid }, true);
      return sink.result(final, !(status as RunStatus | null)?.done, job.checkpointEvery);
    } finally {
      for (const s of slots) this.release(s);
    }
  }

  /** Fitness of the batch's rows: contiguous slices, one per worker, joined by row. */
  private async evaluateSliced(slots: Slot[], coreKey: string, genes: Float64Array, dim: number): Promise<Float64Array> {
    const rows = dim > 0 ? genes.length / dim : 0;
    const k = Math.max(1, Math.min(slots.length, rows));
    const parts = await Promise.all(
      Array.from({ length: k }, (_, i) => {
        const a = Math.floor((i * rows) / k);
        const b = Math.floor(((i + 1) * rows) / k);
        return this.call(slots[i]!, 'evaluateRows', { key: coreKey, genes: genes.slice(a * dim, b * dim) }).then((r) => ({
          a,
          f: r.fitness,
        }));
      }),
    );
    const out = new Float64Array(rows);
    for (const { a, f } of parts) out.set(f, a);
    return out;
  }

  // --- dga demes on workers -------------------------------------------------------

  private async runDemes(job: RunJob, ctl: Control, sink: Sink): Promise<JobResult> {
    const first = await this.acquire();
    let slots = [first, ...this.grabFree()];
    sink.begin();
    const specJson = JSON.stringify(job.spec);
    const budget = job.spec.budget;
    try {
      // The deme count, from an empty group.
      const probeKey = `demes:${job.id}:${++keySeq}:probe`;
      const probe = await this.withRetries([first], async () => {
        const info = await this.call(first, 'demeOpen', { key: probeKey, specJson, demes: [] });
        await this.call(first, 'demeClose', { key: probeKey });
        return info;
      });
      const k = Math.min(slots.length, probe.demes);
      for (const s of slots.slice(k)) this.release(s);
      slots = slots.slice(0, k);
      const stride = 3 + probe.genomeLen;

      let best: GroupBest = { fitness: -Infinity, index: -1, genome: new Float64Array(0) };
      let known = 0;
      let invalid = 0;
      let done = false;
      const result = await this.withRetries(slots, async () => {
        // Each attempt starts the run afresh (the sink skips values it already passed on).
        const key = `demes:${job.id}:${++keySeq}`;
        const fitness = new Float64Array(budget);
        const have = new Uint8Array(budget);
        const curve = new Float64Array(budget);
        let prefix = 0;
        let running = -Infinity;
        let live: GroupBest = { fitness: -Infinity, index: -1, genome: new Float64Array(0) };
        invalid = 0;
        done = false;
        try {
          await Promise.all(
            slots.map((s, j) => this.call(s, 'demeOpen', { key, specJson, demes: range(probe.demes).filter((d) => d % k === j) })),
          );
          let inbound: Float64Array = new Float64Array(0);
          while (!done) {
            await ctl.gate();
            if (ctl.stopped) break;
            const epoch = await Promise.all(slots.map((s) => this.call(s, 'demeEpoch', { key, inbound: inbound.slice() })));
            for (const r of epoch) {
              for (let i = 0; i + 1 < r.evals.length; i += 2) {
                const at = r.evals[i]!;
                fitness[at] = r.evals[i + 1]!;
                have[at] = 1;
              }
            }
            const start = prefix;
            while (prefix < budget && have[prefix]) {
              const f = fitness[prefix]!;
              if (f === -Infinity) invalid++;
              else if (f > running) running = f; // like the core's driver: strictly better only
              curve[prefix] = running;
              prefix++;
            }
            sink.accept(start, curve.subarray(start, prefix));
            for (const r of epoch) if (r.best) live = betterBest(live, r.best);
            if (live.index >= 0 && live.index < prefix) sink.improve(live.fitness, live.genome, live.index + 1);
            inbound = joinMigrants(
              epoch.map((r) => r.migrants),
              stride,
            );
            done = epoch.every((r) => r.done);
            known = prefix;
            sink.flush({ evaluations: prefix, bestFitness: running, invalid });
          }
        } catch (error) {
          if (!isCrash(error)) for (const s of slots) void this.call(s, 'demeClose', { key }).catch(() => {});
          throw error;
        }
        const bests = await Promise.all(slots.map((s) => this.call(s, 'demeClose', { key })));
        best = { fitness: -Infinity, index: -1, genome: new Float64Array(0) };
        for (const { best: b } of bests) best = betterBest(best, b);
        if (best.index >= 0) sink.improve(best.fitness, best.genome, best.index + 1);
        return best;
      });
      sink.flush({ evaluations: known, bestFitness: result.fitness, invalid }, true);
      return sink.result(
        { bestFitness: result.fitness, bestGenome: result.genome, invalid, evaluations: known },
        !done,
        job.checkpointEvery,
      );
    } finally {
      for (const s of slots) this.release(s);
    }
  }
}

function progressOf(s: RunStatus): Omit<JobProgress, 'id' | 'budget' | 'evalsPerSecond'> {
  return { evaluations: s.evaluations, bestFitness: s.bestFitness, invalid: s.invalid };
}

/** A deme run's best: its global evaluation index (−1: none yet) and genes. */
interface GroupBest {
  fitness: number;
  index: number;
  genome: Float64Array;
}

/** The better of `best` and a group's `[fitness, globalIndex (−1: none), genes…]`: higher fitness, then lower index. */
function betterBest(best: GroupBest, b: Float64Array): GroupBest {
  const f = b[0]!;
  const index = b[1]!;
  if (index < 0) return best;
  if (best.index < 0 || f > best.fitness || (f === best.fitness && index < best.index)) return { fitness: f, index, genome: b.slice(2) };
  return best;
}

function range(n: number): number[] {
  return Array.from({ length: n }, (_, i) => i);
}

/**
 * Every worker's migrant rows (`[from, to, fitness, genes…]`, each worker's in its deme
 * order) joined in deme index order, each deme's rows in emission order: the input the
 * core's `route_migrants` expects.
 */
export function joinMigrants(parts: Float64Array[], stride: number): Float64Array {
  const rows: { from: number; part: Float64Array; at: number }[] = [];
  for (const part of parts) {
    for (let at = 0; at + stride <= part.length; at += stride) rows.push({ from: part[at]!, part, at });
  }
  rows.sort((a, b) => a.from - b.from); // stable: emission order kept within a deme
  const out = new Float64Array(rows.length * stride);
  rows.forEach((r, i) => {
    out.set(r.part.subarray(r.at, r.at + stride), i * stride);
  });
  return out;
}
