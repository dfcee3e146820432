/**
 * What the coordinator runs and reports: jobs, progress, results, handles, options, and
 * how a run spreads over workers ({@link Parallelism}).
 */
import { CATALOGUE } from '../../generated/catalogue';
import type { Pace } from './control';
import type { ArchiveElite } from '../../config/archive';
import type { RunSpec } from '../../config/run';
import type { AlgorithmChoice } from '../../config/schema';

/** The best motion found for one cell of a behaviour grid. */
export type Elite = ArchiveElite;

/** A run as the coordinator passes it on: the configuration is the core's business. */
export type RunSpecJson = RunSpec<unknown, AlgorithmChoice>;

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
  /** A run that maps behaviours: every elite of its archive, in cell order. */
  archive?: ArchiveReport;
}

/** A behaviour archive as far as it is known: its elites and the core's measures of it. */
export interface ArchiveReport {
  /** Elites in cell order (all of them in a result; the changed ones in `onArchive`). */
  elites: Elite[];
  coverage: number;
  qdScore: number;
  /** Evaluations done when the archive stood like this. */
  evaluations: number;
}

export type Parallelism = 'whole' | 'sliced' | 'lineages' | 'demes';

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
  /** "Show the search": steps of at most `evaluations`, `ms` apart; null for full speed. Same results either way. */
  setPace(pace: Pace | null): void;
  readonly result: Promise<JobResult>;
  onProgress(cb: (p: JobProgress) => void): void;
  /** Incremental best-so-far for live charts: values for evaluations start, start+1, … */
  onCurve(cb: (start: number, values: Float64Array) => void): void;
  /** The best genome whenever the best fitness improves (and at the end, if not yet heard). */
  onBest(cb: (best: BestReport) => void): void;
  /** A run that maps behaviours: the elites that changed since the last call (cell order), with the archive's measures. */
  onArchive(cb: (update: ArchiveReport) => void): void;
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
  /**
   * Each worker runs a short search when it loads the core, so that its first real run
   * does not wait for the engine's optimising compiler (default false; see `warmUp` in
   * workers/handler.ts).
   */
  warmUp?: boolean;
  /** Points where a test acts on a run at an exact place, whatever the machine's speed. */
  hooks?: CoordinatorHooks;
}

/** Where a run stands after one of its replies was taken in, before its next request. */
export interface StepPoint {
  id: string;
  /** Evaluations known so far. */
  evaluations: number;
  pause(): void;
  stop(): void;
  /** Stands the run still, as a pause does (without being one), until the returned function is called. */
  hold(): () => void;
}

/**
 * Test hooks: they let a test pause, stop, hold or abort a run after an exact number of
 * evaluations (or replies), and know when it stands still, instead of waiting for wall time.
 */
export interface CoordinatorHooks {
  /** After every reply a run takes in (a step, a generation, an exchange, an epoch). */
  onStep?(at: StepPoint): void;
  /** The run stands still (paused or held) and its listeners have heard all it knows. */
  onParked?(at: { id: string; evaluations: number }): void;
}

/**
 * What a run can use of `wanted`: a run that maps behaviours reports descriptors with
 * every evaluation, which climbs and deme epochs do not carry, so it runs sliced instead.
 */
export function usableParallelism(spec: RunSpecJson, wanted: Parallelism): Parallelism {
  return spec.grid && (wanted === 'lineages' || wanted === 'demes') ? 'sliced' : wanted;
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
  const id = preset !== null ? CATALOGUE.presets.find((p) => p.name.toUpperCase() === wanted)?.algorithm : algorithm;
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
