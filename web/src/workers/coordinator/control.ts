/**
 * What every run mode shares: pause and stop ({@link Control}), the listeners and the
 * best-so-far curve of a job ({@link Sink}), and what a worker failure means.
 */
import { WorkerFailure, type RunStatus } from '../protocol';
import { CATALOGUE } from '../../generated/catalogue';
import { checkpointsOf, type ArchiveReport, type BestReport, type Elite, type JobProgress, type JobResult } from './jobs';

/** A pace for {@link Control.pace}. */
export interface Pace {
  /** Evaluations per step at most. */
  evaluations: number;
  /** Least time between two steps, ms. */
  ms: number;
}

/**
 * Pause / stop state of one job. A hold ({@link Control.hold}, the coordinator's test
 * hooks) stands the job still as a pause does, without being the user's pause.
 */
export class Control {
  private userPaused = false;
  private holds = 0;
  stopped = false;
  private wake: (() => void)[] = [];

  /** `onPark`: called once each time the job comes to stand still at its gate. */
  constructor(private readonly onPark?: () => void) {}

  /** Paused or held: no new request is sent. */
  get paused(): boolean {
    return !this.stopped && (this.userPaused || this.holds > 0);
  }
  pause(): void {
    if (!this.stopped) this.userPaused = true;
  }
  resume(): void {
    this.userPaused = false;
    this.flush();
  }
  stop(): void {
    this.stopped = true;
    this.userPaused = false;
    this.flush();
  }
  /** Stands the job still until the returned function is called (once; later calls do nothing). */
  hold(): () => void {
    this.holds++;
    let released = false;
    return () => {
      if (released) return;
      released = true;
      this.holds--;
      this.flush();
    };
  }
  /**
   * "Show the search": a run steps at most `evaluations` at a time (whole runs; the
   * other modes step a generation, an epoch or an exchange anyway) and waits at its gate
   * until `ms` have passed since its last step, so a person can follow it. The steps are
   * the same requests as at full speed, only smaller and spaced: the run's results are
   * identical bit for bit. Null: full speed.
   */
  pace: Pace | null = null;
  private lastBeat = -Infinity;
  setPace(pace: Pace | null): void {
    this.pace = pace && pace.ms > 0 ? { evaluations: Math.max(1, Math.floor(pace.evaluations)), ms: pace.ms } : null;
    this.flush();
  }
  /** Waits out the pace (ends early when the pace changes or the job stops). */
  private async beat(): Promise<void> {
    while (this.pace && !this.stopped) {
      const wait = this.lastBeat + this.pace.ms - Date.now();
      if (wait <= 0) break;
      await new Promise<void>((resolve) => {
        const timer = setTimeout(resolve, wait);
        this.wake.push(() => {
          clearTimeout(timer);
          resolve();
        });
      });
    }
    this.lastBeat = Date.now();
  }
  /** Resolves when neither paused nor held (at once if running or stopped), and the pace is waited out. */
  async gate(): Promise<void> {
    await this.beat();
    let parked = false;
    while (this.paused) {
      if (!parked) {
        parked = true;
        this.onPark?.();
      }
      await new Promise<void>((resolve) => this.wake.push(resolve));
    }
  }
  private flush(): void {
    const w = this.wake;
    this.wake = [];
    for (const f of w) f();
  }
}

/** Listeners and the best-so-far curve of one job; dedups values redone after a crash. */
export class Sink {
  readonly curve: Float64Array;
  /** Values known so far (a prefix of the curve). */
  known = 0;
  /** Values already passed to curve listeners. */
  private emitted = 0;
  private lastFlush = 0;
  private lastProgress = 0;
  /** Progress of a flush whose task has not run yet. */
  private pending: Omit<JobProgress, 'id' | 'budget' | 'evalsPerSecond'> | null = null;
  readonly curveCbs: ((start: number, values: Float64Array) => void)[] = [];
  readonly progressCbs: ((p: JobProgress) => void)[] = [];
  readonly bestCbs: ((best: BestReport) => void)[] = [];
  readonly archiveCbs: ((update: ArchiveReport) => void)[] = [];
  /** Called with the evaluations so far after each reply a run mode takes in (the coordinator's test hook). */
  onStep: ((evaluations: number) => void) | null = null;
  /** The progress last passed to {@link flush}. */
  private latest: Omit<JobProgress, 'id' | 'budget' | 'evalsPerSecond'> | null = null;
  /** A mapped run's archive as far as known, the cells changed since the last flush, its measures. */
  private readonly elites = new Map<number, Elite>();
  private readonly changed = new Set<number>();
  private measures: { coverage: number; qdScore: number } | null = null;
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

  /**
   * Elites of a mapped run (rows of `eliteHeader + dim`, as `RunStatus.archive` has them);
   * an elite replaces the known one of its cell when found later (a replay after a crash
   * resends elites already known: they change nothing).
   */
  archive(update: { elites: Float64Array; coverage: number; qdScore: number }, dim: number): void {
    this.measures = { coverage: update.coverage, qdScore: update.qdScore };
    const header = CATALOGUE.grid.eliteHeader;
    const d = CATALOGUE.grid.descriptorCount;
    const stride = header + dim;
    for (let at = 0; at + stride <= update.elites.length; at += stride) {
      const row = update.elites.subarray(at, at + stride);
      const cell = row[0]!;
      const foundAt = row[2]!;
      const known = this.elites.get(cell);
      if (known && known.foundAt >= foundAt) continue;
      this.elites.set(cell, { cell, fitness: row[1]!, foundAt, descriptors: row.slice(3, 3 + d), genome: row.slice(header) });
      this.changed.add(cell);
    }
  }

  /**
   * Passes new curve values, the best and progress to the listeners: throttled, and in a
   * task of its own, so that the coordinator sends the workers their next request before
   * the page redraws; `force` passes everything at once (a pause, the end). A run mode
   * calls it (unforced) after every reply it takes in, which is when `onStep` hears of it.
   */
  flush(progress: Omit<JobProgress, 'id' | 'budget' | 'evalsPerSecond'>, force = false): void {
    const t = now();
    this.latest = progress;
    if (!force) this.onStep?.(progress.evaluations);
    if (force || this.intervalMs <= 0) {
      // An interval of 0 (tests): every reply is passed on at once, none coalesced.
      this.pending = null;
      this.lastFlush = t;
      this.emit(progress, force, t);
      return;
    }
    if (t - this.lastFlush < this.intervalMs) return;
    this.lastFlush = t;
    const scheduled = this.pending !== null;
    this.pending = progress;
    if (scheduled) return;
    setTimeout(() => {
      const p = this.pending;
      this.pending = null;
      if (p) this.emit(p, false, now());
    }, 0);
  }

  /** Passes on at once everything known (a run that comes to stand still shows where it stands). */
  flushNow(): void {
    if (this.latest) this.flush(this.latest, true);
  }

  /** The job is over (ended or failed): a flush still waiting passes nothing on. */
  close(): void {
    this.pending = null;
  }

  private emit(progress: Omit<JobProgress, 'id' | 'budget' | 'evalsPerSecond'>, force: boolean, t: number): void {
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
    if (this.measures && (this.changed.size > 0 || force)) {
      const elites = [...this.changed].sort((a, b) => a - b).map((c) => this.elites.get(c)!);
      this.changed.clear();
      for (const cb of this.archiveCbs) cb({ elites, ...this.measures, evaluations: this.known });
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
    if (this.measures) {
      const elites = [...this.elites.values()].sort((a, b) => a.cell - b.cell);
      r.archive = { elites, ...this.measures, evaluations: this.known };
    }
    return r;
  }
}

export const now = (): number => (typeof performance !== 'undefined' ? performance.now() : Date.now());

/** A failure that means the worker is gone (its state with it), not a bad request. */
export function isCrash(error: unknown): boolean {
  if (error instanceof WorkerFailure) return error.stage === 'worker' || error.stage === 'timeout';
  return error instanceof Error && /worker pool has been terminated|no worker is available|failed to start/.test(error.message);
}

export class StoppedError extends Error {
  constructor() {
    super('the coordinator was closed');
    this.name = 'StoppedError';
  }
}

export function progressOf(s: RunStatus): Omit<JobProgress, 'id' | 'budget' | 'evalsPerSecond'> {
  return { evaluations: s.evaluations, bestFitness: s.bestFitness, invalid: s.invalid };
}

let keySeq = 0;
/** A key for a run's state on a worker, unique in this page or process. */
export const nextKey = (): number => ++keySeq;
