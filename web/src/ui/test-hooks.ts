/**
 * `window.__evomotionTest`, only with `?debug=1`: what the e2e tests need to cause faults
 * and bad input on purpose, to act on a run at an exact point (hold it after so many
 * evaluations, know when it stands still) and to see which core functions the page itself
 * calls. Not an API for the app.
 */
import type * as Pkg from '@core/evomotion_core.js';
import { configFor } from '../app/catalog';
import type { CoordinatorHooks } from '../workers/coordinator';
import type { Action, AppState } from '../app/state';
import type { PhysicsSettings } from '../config/schema';
import type { WorkerTracker } from './engine';
import type { Session } from './session';

export interface TestHooks {
  /** Kills worker `index` as a crash would; false if there is none. */
  crashWorker(index: number): boolean;
  /** Replays `genome` on the Evolve form's figure and problem, physics settings patched by `physics`. */
  watch(genome: number[], label?: string, physics?: PhysicsSettings): void;
  /** The next run that reaches `evaluations` stands still there (held, not paused) until {@link release}. */
  holdAt(evaluations: number): void;
  /** The run held by {@link holdAt}, once it is: its id and evaluations then. */
  held(): { id: string; evaluations: number } | null;
  /** Lets the held run go on. */
  release(): void;
  /** Every time a run came to stand still (paused or held), with its evaluations then, in order. */
  parks(): { id: string; evaluations: number }[];
  /** The page's own calls of the core's simulating methods ("Class.method" → calls), since the page loaded. */
  coreCalls(): Record<string, number>;
  /** The most simulation steps of any replay trace the page computed itself (0 if none). */
  pageTraceSteps(): number;
  /** True while a worker trace stands held after its first piece (see {@link traceTestHook}). */
  traceHeld(): boolean;
  /** Lets a held worker trace go on. */
  releaseTrace(): void;
}

/**
 * Set before the page's script runs (Playwright's `addInitScript`), since a shared link's
 * replay starts as the page boots: `holdTrace` holds the first worker trace after its
 * first piece, until `releaseTrace()`.
 */
interface TestInit {
  holdTrace?: boolean;
}

/** What the coordinator's hooks saw (module state: the coordinator is built before the hooks are installed). */
const runs = {
  holdAt: null as number | null,
  held: null as { id: string; evaluations: number; release: () => void } | null,
  parks: [] as { id: string; evaluations: number }[],
};

/** The coordinator's test hooks, for `new Coordinator(…, { hooks })` with `?debug=1`. */
export const coordinatorTestHooks: CoordinatorHooks = {
  onStep(at) {
    if (runs.holdAt === null || runs.held || at.evaluations < runs.holdAt) return;
    runs.holdAt = null;
    runs.held = { id: at.id, evaluations: at.evaluations, release: at.hold() };
  },
  onParked(at) {
    runs.parks.push({ id: at.id, evaluations: at.evaluations });
  },
};

/** The core's methods that simulate (searches, evaluations, traces): the page should call only short traces. */
const SIMULATING: Record<string, string[]> = {
  Core: ['evaluate', 'evaluate_batch', 'evaluate_outcomes', 'trace', 'tracer', 'audit'],
  Tracer: ['advance'],
  SearchRun: ['step', 'next_batch', 'report', 'replay', 'climb', 'replay_climbed'],
  DemeRun: ['epoch', 'receive'],
};
const calls: Record<string, number> = {};
let pageTraceSteps = 0;

/**
 * Counts the page's calls of the core's simulating methods (wrapping the classes'
 * prototypes, so every instance counts, however the page made it) and the steps of each
 * trace it computes. Call before anything uses the core.
 */
export function instrumentCore(pkg: typeof Pkg): void {
  for (const [name, methods] of Object.entries(SIMULATING)) {
    const cls = (pkg as unknown as Record<string, { prototype: Record<string, unknown> } | undefined>)[name];
    if (!cls) continue;
    for (const m of methods) {
      const original = cls.prototype[m];
      if (typeof original !== 'function') continue;
      const key = `${name}.${m}`;
      cls.prototype[m] = function (this: { steps?: () => number }, ...args: unknown[]) {
        calls[key] = (calls[key] ?? 0) + 1;
        if (key === 'Core.trace' && typeof this.steps === 'function') pageTraceSteps = Math.max(pageTraceSteps, this.steps());
        return (original as (...a: unknown[]) => unknown).apply(this, args);
      };
    }
  }
}

declare global {
  interface Window {
    __evomotionTest?: TestHooks;
    __evomotionTestInit?: TestInit;
  }
}

const traceHold = { held: false, release: null as (() => void) | null };

/** The trace worker's test hook (`createTraces({ afterPiece })`) with `?debug=1`. */
export function traceTestHook(): Promise<void> | void {
  const init = window.__evomotionTestInit;
  if (!init?.holdTrace) return;
  init.holdTrace = false; // once
  traceHold.held = true;
  return new Promise<void>((resolve) => {
    traceHold.release = () => {
      traceHold.held = false;
      traceHold.release = null;
      resolve();
    };
  });
}

export function installTestHooks(deps: {
  tracker: WorkerTracker;
  session: Session;
  getState: () => AppState;
  dispatch: (a: Action) => void;
}): void {
  window.__evomotionTest = {
    crashWorker: (index) => deps.tracker.crash(index),
    watch(genome, label = 'test genome', physics = {}) {
      const state = deps.getState();
      if (!state.catalog) throw new Error('the app is not ready yet');
      const base = configFor(state.catalog, state.evolve.form.figure, state.evolve.form.problem);
      const config = { ...base, physics: { ...base.physics, ...physics } };
      deps.session.watch({ origin: 'test', label, genome: Float64Array.from(genome), config, fitness: NaN, noTouch: [] });
      deps.dispatch({ type: 'tab', tab: 'watch' });
    },
    holdAt(evaluations) {
      runs.held?.release();
      runs.held = null;
      runs.holdAt = evaluations;
    },
    held: () => (runs.held ? { id: runs.held.id, evaluations: runs.held.evaluations } : null),
    release() {
      runs.held?.release();
      runs.held = null;
    },
    parks: () => runs.parks.map((p) => ({ ...p })),
    coreCalls: () => ({ ...calls }),
    pageTraceSteps: () => pageTraceSteps,
    traceHeld: () => traceHold.held,
    releaseTrace: () => traceHold.release?.(),
  };
}
