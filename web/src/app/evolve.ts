/**
 * The Evolve view's state: the chosen run and the run in progress (progress, live
 * best-so-far curve, best controller so far). Pure updates.
 */
import type { RunChoice, RunSpecJson } from './catalog';
import { appendCurve, emptyCurve, type LiveCurve } from './curve';
import type { JobProgress, JobResult, Parallelism } from './jobs';

export type RunStatus = 'running' | 'paused' | 'stopping' | 'done' | 'stopped' | 'failed';

export interface EvolveForm extends RunChoice {
  /** How the run uses the workers; 'auto' lets the coordinator choose by algorithm. */
  parallelism: Parallelism | 'auto';
}

export interface BestSoFar {
  genome: Float64Array;
  fitness: number;
  /** Evaluations done when it was found (or reported). */
  evaluations: number;
}

export interface EvolveRun {
  id: string;
  spec: RunSpecJson;
  choice: RunChoice;
  parallelism: Parallelism | 'auto';
  status: RunStatus;
  evaluations: number;
  budget: number;
  bestFitness: number;
  invalid: number;
  evalsPerSecond: number;
  curve: LiveCurve;
  best: BestSoFar | null;
  /** Every improvement of the best, oldest first (at most {@link MAX_IMPROVEMENTS}: the first and the latest). */
  improvements: BestSoFar[];
  error: string | null;
  /** Wall-clock start and end (ms, `Date.now()`), for the elapsed time. */
  startedAt: number;
  endedAt: number | null;
  /** Time spent paused (ms), and when the current pause began (null while not paused). */
  pausedMs: number;
  pausedAt: number | null;
}

export interface EvolveState {
  form: EvolveForm;
  run: EvolveRun | null;
  /** Runs started in this page (run ids are `run-<n>`). */
  started: number;
  /** "Show the search": least ms between two batches (generations) of a run; 0 for full speed. */
  pace: number;
}

/** The paces offered: ms between two batches of evaluations (0: full speed). */
export const PACES: readonly { ms: number; label: string }[] = [
  { ms: 0, label: 'Full speed' },
  { ms: 150, label: 'Slow: a batch every 0.15 s' },
  { ms: 400, label: 'Slower: a batch every 0.4 s' },
  { ms: 1000, label: 'Slowest: a batch every second' },
];

/**
 * What a first run does. Clearance (every node as high off the ground as possible) with EP2-1
 * has the best so far leave the ground — every node 10 cm up or more — within 2,000
 * evaluations for each of seeds 0–9 (tests/wasm/first-run.test.ts), a few seconds in the
 * browser. The study's jump with SPHC-1 first finds the figure raising its arms: only 2 of
 * those seeds leave the ground by 5,000.
 */
export const DEFAULT_FORM: EvolveForm = {
  figure: 'star-man',
  problem: 'clearance',
  algorithm: 'EP2-1',
  seed: 0,
  budget: 10_000,
  parallelism: 'auto',
};

/** The study's own set-up: Mr. Star-Man's jump with its budget of 40,000 evaluations. */
export const STUDY_FORM: Partial<EvolveForm> & { budget: number } = { figure: 'star-man', problem: 'jump', budget: 40_000 };

/** Improvements a run keeps for its film strip (the first, and the latest ones). */
export const MAX_IMPROVEMENTS = 48;

/** `list` with `best` added when it improves on the last; the first is always kept. */
export function withImprovement(list: readonly BestSoFar[], best: BestSoFar): BestSoFar[] {
  const last = list[list.length - 1];
  if (!Number.isFinite(best.fitness) || (last && last.fitness >= best.fitness)) return list as BestSoFar[];
  const next = [...list, best];
  return next.length > MAX_IMPROVEMENTS ? [next[0]!, ...next.slice(next.length - MAX_IMPROVEMENTS + 1)] : next;
}

export const initialEvolve: EvolveState = { form: DEFAULT_FORM, run: null, started: 0, pace: 0 };

export type EvolveAction =
  | { type: 'evolve-form'; patch: Partial<EvolveForm> }
  | { type: 'evolve-started'; id: string; spec: RunSpecJson; at: number }
  | { type: 'evolve-progress'; progress: JobProgress }
  | { type: 'evolve-curve'; id: string; start: number; values: ArrayLike<number> }
  | { type: 'evolve-best'; id: string; best: BestSoFar }
  | { type: 'evolve-paused'; id: string; at: number }
  | { type: 'evolve-resumed'; id: string; at: number }
  | { type: 'evolve-stopping'; id: string }
  | { type: 'evolve-pace'; ms: number }
  | { type: 'evolve-finished'; result: JobResult; at: number }
  | { type: 'evolve-failed'; id: string; message: string; at: number };

export const isActive = (run: EvolveRun | null): boolean =>
  run !== null && (run.status === 'running' || run.status === 'paused' || run.status === 'stopping');

const withRun = (state: EvolveState, id: string, f: (run: EvolveRun) => EvolveRun): EvolveState =>
  state.run && state.run.id === id ? { ...state, run: f(state.run) } : state;

export function updateEvolve(state: EvolveState, action: EvolveAction): EvolveState {
  switch (action.type) {
    case 'evolve-form':
      return { ...state, form: { ...state.form, ...action.patch } };
    case 'evolve-started': {
      const { spec } = action;
      const run: EvolveRun = {
        id: action.id,
        spec,
        choice: { ...state.form, seed: spec.seed, budget: spec.budget },
        parallelism: state.form.parallelism,
        status: 'running',
        evaluations: 0,
        budget: spec.budget,
        bestFitness: -Infinity,
        invalid: 0,
        evalsPerSecond: 0,
        curve: emptyCurve(spec.budget),
        best: null,
        improvements: [],
        error: null,
        startedAt: action.at,
        endedAt: null,
        pausedMs: 0,
        pausedAt: null,
      };
      return { ...state, run, started: state.started + 1 };
    }
    case 'evolve-progress': {
      const p = action.progress;
      return withRun(state, p.id, (run) =>
        run.status === 'done' || run.status === 'stopped' || run.status === 'failed'
          ? run
          : {
              ...run,
              evaluations: Math.max(run.evaluations, p.evaluations),
              budget: p.budget,
              bestFitness: Math.max(run.bestFitness, p.bestFitness),
              invalid: p.invalid,
              evalsPerSecond: p.evalsPerSecond,
            },
      );
    }
    case 'evolve-curve':
      return withRun(state, action.id, (run) => ({ ...run, curve: appendCurve(run.curve, action.start, action.values) }));
    case 'evolve-best':
      return withRun(state, action.id, (run) =>
        run.best && run.best.fitness >= action.best.fitness
          ? run
          : { ...run, best: action.best, improvements: withImprovement(run.improvements, action.best) },
      );
    case 'evolve-paused':
      return withRun(state, action.id, (run) => (run.status === 'running' ? { ...run, status: 'paused', pausedAt: action.at } : run));
    case 'evolve-resumed':
      return withRun(state, action.id, (run) =>
        run.status === 'paused' ? { ...run, status: 'running', ...unpause(run, action.at) } : run,
      );
    case 'evolve-pace':
      return state.pace === action.ms ? state : { ...state, pace: Math.max(0, action.ms) };
    case 'evolve-stopping':
      return withRun(state, action.id, (run) => (isActive(run) ? { ...run, status: 'stopping' } : run));
    case 'evolve-finished': {
      const r = action.result;
      return withRun(state, r.id, (run) => {
        const valid = r.bestGenome.length > 0 && Number.isFinite(r.bestFitness);
        const best = valid ? { genome: r.bestGenome, fitness: r.bestFitness, evaluations: r.evaluations } : run.best;
        return {
          ...run,
          status: r.stopped ? 'stopped' : 'done',
          evaluations: r.evaluations,
          bestFitness: r.bestFitness,
          invalid: r.invalid,
          curve: appendCurve(run.curve, 0, r.curve),
          best,
          improvements: best && valid ? withImprovement(run.improvements, best) : run.improvements,
          endedAt: action.at,
          ...unpause(run, action.at),
        };
      });
    }
    case 'evolve-failed':
      return withRun(state, action.id, (run) => ({
        ...run,
        status: 'failed',
        error: action.message,
        endedAt: action.at,
        ...unpause(run, action.at),
      }));
  }
}

const unpause = (run: EvolveRun, at: number): Pick<EvolveRun, 'pausedMs' | 'pausedAt'> => ({
  pausedMs: run.pausedMs + (run.pausedAt === null ? 0 : Math.max(0, at - run.pausedAt)),
  pausedAt: null,
});

/** Seconds the run has been going (to its end, once it ended), pauses excluded. */
export function elapsedSeconds(run: EvolveRun, now: number): number {
  const end = run.endedAt ?? now;
  const paused = run.pausedMs + (run.pausedAt === null ? 0 : Math.max(0, end - run.pausedAt));
  return Math.max(0, (end - run.startedAt - paused) / 1000);
}

/** Evaluations per second while running (pauses excluded); 0 before the first second's worth. */
export function activeRate(run: EvolveRun, now: number): number {
  const s = elapsedSeconds(run, now);
  return s > 0.05 ? run.evaluations / s : 0;
}
