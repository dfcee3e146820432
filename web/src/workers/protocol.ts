/**
 * The one message protocol between the coordinator (page or CLI) and a core worker.
 *
 * Every message that crosses a worker boundary is a member of {@link WorkerMessage}, a
 * discriminated union on `type`. Requests carry a `method` from {@link CoreMethods};
 * the response to a request carries the same `id`. Typed-array results travel as
 * transferables (see {@link transferablesOf}), so large buffers are moved, not copied.
 *
 * Adding a method: add one entry to {@link CoreMethods} and one case to the worker's
 * handler (web/src/workers/handler.ts); the compiler checks both sides.
 */

/** What a worker reports once its core is built. */
export interface CoreInfo {
  physicsVersion: number;
  genomeLen: number;
  nodeCount: number;
  /** Name of the preset figure the configuration uses, or null for a custom figure. */
  figureName: string | null;
}

/** Geometry of a figure: node coordinates (x0,y0,x1,y1,… metres, y up) and rods (a0,b0,…). */
export interface FigureGeometry {
  nodes: Float64Array;
  rods: Uint32Array;
}

/** Output of one evaluation: `[fitness, valid (1|0), reasonCode, ...per-term values]`. */
export interface EvaluationResult {
  values: Float64Array;
}

/** Request parameters and result type of each method a core worker serves. */
export interface CoreMethods {
  /**
   * Load the WASM core (if not loaded) and build the core object (default configuration if
   * none); with `warmUp`, a module loaded now first runs a short search (handler.ts).
   */
  init: { params: { configJson?: string; wasmUrl?: string; warmUp?: boolean }; result: CoreInfo };
  /** Initial pose of the configured figure. */
  figure: { params: Record<string, never>; result: FigureGeometry };
  /** A random genome, deterministic from the seed. */
  randomGenome: { params: { seed: number }; result: { genome: Float64Array } };
  /** Simulate one genome and score it. */
  evaluate: { params: { genome: Float64Array }; result: EvaluationResult };
  /** `randomGenome(seed)` then `evaluate` in one round trip. */
  evaluateRandom: { params: { seed: number }; result: EvaluationResult };

  // --- Search runs (used by the coordinator, web/src/workers/coordinator/). A worker
  // keeps any number of runs, cores and deme groups by `key`; each lives until closed.

  /**
   * Start a `SearchRun` from a RunSpec JSON. With `replay`, feed it these fitness values
   * (every evaluation so far, in order) batch by batch first: the run is then exactly
   * where the lost one was (the coordinator uses it to replace a crashed worker).
   */
  runOpen: { params: { key: string; specJson: string; replay?: Float64Array }; result: RunOpened };
  // Outcomes: per evaluation its fitness, then (a run that maps behaviours,
  // `outcomeStride` > 1) its behaviour descriptors; what `replay`, `runBatch` and
  // `evaluateRows` carry.
  /** Evaluate up to `maxEvaluations` more here (whole batches); curve values from `curveFrom` on. */
  runStep: { params: { key: string; maxEvaluations: number; curveFrom: number }; result: RunStatus };
  /**
   * Sliced runs: report the `outcomes` of the pending batch (if given), then hand out the
   * next batch (the pending one again if nothing was reported; empty when done).
   */
  runBatch: {
    params: { key: string; outcomes?: Float64Array; curveFrom: number };
    result: RunStatus & { genes: Float64Array };
  };
  /**
   * Lineage runs: first move the run over the last climb when `sync` is given (as
   * `runSync` does; its status in `synced`), then evaluate shard `shard` of `shards`'s rows
   * of up to `maxRounds` of the run's lineage-independent rounds ahead (SPHC's climbers
   * between reseeds), without moving the run; no rounds once the run is done. Every shard
   * climbing from the same point climbs the same `rounds`. One round trip per exchange.
   */
  runClimb: {
    params: { key: string; shard: number; shards: number; maxRounds: number; sync?: ClimbSync };
    result: { rounds: number; fitness: Float64Array; synced?: SyncedStatus };
  };
  /** Move the run over the last climb (before a pause or the end, with no climb after it). */
  runSync: { params: { key: string } & ClimbSync; result: SyncedStatus };
  /** The run's best genome and final counts; frees the run. */
  runClose: { params: { key: string }; result: RunFinal };
  /** Build a core for a configuration, to evaluate rows of other workers' batches. */
  coreOpen: { params: { key: string; configJson: string }; result: { genomeLen: number } };
  /** Outcomes of each row (genes laid end to end) under core `key`: the fitness, then with `describe` the descriptors. */
  evaluateRows: { params: { key: string; genes: Float64Array; describe?: boolean }; result: { outcomes: Float64Array } };
  /** Free core `key` (no error if unknown). */
  coreClose: { params: { key: string }; result: Record<string, never> };
  /** Some demes (`demes`, ascending) of a dga RunSpec, on this worker. */
  demeOpen: { params: { key: string; specJson: string; demes: number[] }; result: { demes: number; genomeLen: number } };
  /**
   * Deliver `inbound` (every deme's migrants of the last epoch, deme index order; rows
   * `[from, to, fitness, genes…]`), then run one epoch (the initial populations first).
   */
  demeEpoch: { params: { key: string; inbound: Float64Array }; result: DemeEpochResult };
  /** The group's best `[fitness, globalIndex (−1: none), genes…]`; frees it. */
  demeClose: { params: { key: string }; result: { best: Float64Array } };

  // --- Replay traces too long to compute on the page, in pieces (web/src/ui/traces.ts).
  /** Start tracing `genome` under a configuration; `steps` is the whole motion's. */
  traceOpen: { params: { key: string; configJson: string; genome: Float64Array }; result: { steps: number } };
  /** Simulate up to `maxSteps` more steps of trace `key`. */
  traceStep: { params: { key: string; maxSteps: number }; result: { progress: number; done: boolean } };
  /** The trace (the layout of `Core.trace`; empty unless `keep`); frees it. */
  traceClose: { params: { key: string; keep: boolean }; result: { trace: Float64Array } };
}

/** A run just opened. */
export interface RunOpened {
  genomeLen: number;
  budget: number;
  evaluations: number;
  /** Values per evaluation in outcomes: 1, or 1 + the descriptors for a run that maps behaviours. */
  outcomeStride: number;
}

/** Where a run stands, with the best-so-far values from the requested index on. */
export interface RunStatus {
  evaluations: number;
  budget: number;
  invalid: number;
  bestFitness: number;
  done: boolean;
  /** Best-so-far after evaluations `curveFrom … evaluations − 1`. */
  curve: Float64Array;
  /** The best genome, only when the best fitness improved since this run's last status. */
  bestGenome?: Float64Array;
  /** With `bestGenome`: which evaluation found it (1-based, `SearchRun.best_at`). */
  bestAt?: number;
  /**
   * A run that maps behaviours: the elites found since this run's last status, rows of
   * `eliteHeader + genomeLen` (`SearchRun.archive_since`), with the archive's coverage
   * and QD-score.
   */
  archive?: { elites: Float64Array; coverage: number; qdScore: number };
}

/**
 * A lineage climb to replay: its `rounds`, every shard's fitness end to end (`parts`,
 * `lengths` theirs), and where the status's curve starts.
 */
export interface ClimbSync {
  rounds: number;
  parts: Float64Array;
  lengths: Uint32Array;
  curveFrom: number;
}

/** The status after a replayed climb, with the climb's fitness in evaluation order. */
export type SyncedStatus = RunStatus & { fitness: Float64Array };

export interface RunFinal {
  evaluations: number;
  invalid: number;
  bestFitness: number;
  /** Empty while nothing valid was found. */
  bestGenome: Float64Array;
}

export interface DemeEpochResult {
  /** `[globalIndex, fitness]` pairs of this epoch's evaluations. */
  evals: Float64Array;
  /** Migrants this worker's demes emitted (rows `[from, to, fitness, genes…]`, deme order). */
  migrants: Float64Array;
  done: boolean;
  /** The group's best `[fitness, globalIndex, genes…]`, only when it changed since its last epoch. */
  best?: Float64Array;
}

export type CoreMethod = keyof CoreMethods;
export type ParamsOf<M extends CoreMethod> = CoreMethods[M]['params'];
export type ResultOf<M extends CoreMethod> = CoreMethods[M]['result'];

/** Where a failure happened, so the page can say what failed in plain words. */
export type FailureStage =
  /** The worker script itself could not be loaded or crashed. */
  | 'worker'
  /** The .wasm file could not be fetched (network, 404). */
  | 'wasm-fetch'
  /** The .wasm file was fetched but could not be compiled or instantiated. */
  | 'wasm-compile'
  /** The core rejected the configuration. */
  | 'config'
  /** A request failed after the core was ready. */
  | 'request'
  /** The worker did not answer in time. */
  | 'timeout';

export interface FailureInfo {
  stage: FailureStage;
  message: string;
}

/** coordinator → worker: call `method` with `params`. */
export type RequestMessage = {
  [M in CoreMethod]: { type: 'request'; id: number; method: M; params: ParamsOf<M> };
}[CoreMethod];

/** worker → coordinator: the successful result of request `id`. */
export type ResultMessage = {
  [M in CoreMethod]: { type: 'result'; id: number; method: M; result: ResultOf<M> };
}[CoreMethod];

/** worker → coordinator: request `id` failed. */
export interface FailureMessage {
  type: 'failure';
  id: number;
  method: CoreMethod;
  failure: FailureInfo;
}

/** worker → coordinator: the worker script is running (sent once, unprompted). */
export interface HelloMessage {
  type: 'hello';
}

/** Every message either side can send. */
export type WorkerMessage = RequestMessage | ResultMessage | FailureMessage | HelloMessage;
/** Messages a worker sends. */
export type FromWorker = ResultMessage | FailureMessage | HelloMessage;

export const CORE_METHODS: readonly CoreMethod[] = [
  'init',
  'figure',
  'randomGenome',
  'evaluate',
  'evaluateRandom',
  'runOpen',
  'runStep',
  'runBatch',
  'runClimb',
  'runSync',
  'runClose',
  'coreOpen',
  'evaluateRows',
  'coreClose',
  'demeOpen',
  'demeEpoch',
  'demeClose',
  'traceOpen',
  'traceStep',
  'traceClose',
];

export function isCoreMethod(value: unknown): value is CoreMethod {
  return typeof value === 'string' && (CORE_METHODS as readonly string[]).includes(value);
}

/** Builds a request message; the params type follows the method. */
export function makeRequest<M extends CoreMethod>(id: number, method: M, params: ParamsOf<M>): RequestMessage {
  return { type: 'request', id, method, params } as RequestMessage;
}

/** Builds a result message; the result type follows the method. */
export function makeResult<M extends CoreMethod>(id: number, method: M, result: ResultOf<M>): ResultMessage {
  return { type: 'result', id, method, result } as ResultMessage;
}

const isRecord = (v: unknown): v is Record<string, unknown> => typeof v === 'object' && v !== null;

/**
 * Checks the envelope of a message received from the other side (structured clone gives
 * `unknown`). Payloads are typed by the method; the envelope is what routing relies on.
 */
export function isWorkerMessage(value: unknown): value is WorkerMessage {
  if (!isRecord(value)) return false;
  switch (value.type) {
    case 'hello':
      return true;
    case 'request':
      return Number.isSafeInteger(value.id) && isCoreMethod(value.method) && isRecord(value.params);
    case 'result':
      return Number.isSafeInteger(value.id) && isCoreMethod(value.method) && 'result' in value;
    case 'failure':
      return (
        Number.isSafeInteger(value.id) &&
        isCoreMethod(value.method) &&
        isRecord(value.failure) &&
        typeof value.failure.stage === 'string' &&
        typeof value.failure.message === 'string'
      );
    default:
      return false;
  }
}

/**
 * The buffers of every typed array found in `value` (one level into plain objects and
 * arrays is enough for this protocol's payloads, but nesting is followed anyway), each
 * buffer once. Pass them as the transfer list of `postMessage`.
 */
export function transferablesOf(value: unknown): ArrayBuffer[] {
  const out = new Set<ArrayBuffer>();
  const seen = new Set<unknown>();
  const visit = (v: unknown): void => {
    if (v === null || typeof v !== 'object' || seen.has(v)) return;
    seen.add(v);
    if (ArrayBuffer.isView(v)) {
      if (v.buffer instanceof ArrayBuffer) out.add(v.buffer);
      return;
    }
    if (v instanceof ArrayBuffer) {
      out.add(v);
      return;
    }
    for (const child of Array.isArray(v) ? v : Object.values(v)) visit(child);
  };
  visit(value);
  return [...out];
}

/** Error thrown to callers when a request fails; keeps the stage for the UI. */
export class WorkerFailure extends Error {
  readonly stage: FailureStage;
  readonly workerIndex: number | undefined;

  constructor(failure: FailureInfo, workerIndex?: number) {
    super(failure.message);
    this.name = 'WorkerFailure';
    this.stage = failure.stage;
    this.workerIndex = workerIndex;
  }
}
