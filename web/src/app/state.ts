/**
 * The application's one state object and its pure updates. The view renders a state;
 * main.ts feeds actions in. Later views (Evolve, Watch, Compare) extend this.
 */
import type { CoreInfo, FailureInfo, FigureGeometry } from '../workers/protocol';
import type { WorkerStatus } from '../workers/pool';

export type Phase = 'starting' | 'ready' | 'failed';

export interface Evaluation {
  seed: number;
  fitness: number;
  valid: boolean;
  reasonCode: number;
  terms: number[];
}

export interface AppState {
  phase: Phase;
  poolSize: number;
  workers: WorkerStatus[];
  core: CoreInfo | null;
  figure: FigureGeometry | null;
  evaluation: Evaluation | null;
  failure: FailureInfo | null;
}

export type Action =
  | { type: 'pool-starting'; size: number }
  | { type: 'workers'; workers: WorkerStatus[] }
  | { type: 'core-ready'; core: CoreInfo }
  | { type: 'figure'; figure: FigureGeometry }
  | { type: 'evaluation'; evaluation: Evaluation }
  | { type: 'ready' }
  | { type: 'failed'; failure: FailureInfo };

export const initialState: AppState = {
  phase: 'starting',
  poolSize: 0,
  workers: [],
  core: null,
  figure: null,
  evaluation: null,
  failure: null,
};

export function update(state: AppState, action: Action): AppState {
  switch (action.type) {
    case 'pool-starting':
      return { ...state, poolSize: action.size, workers: [] };
    case 'workers':
      return { ...state, workers: action.workers };
    case 'core-ready':
      return { ...state, core: action.core };
    case 'figure':
      return { ...state, figure: action.figure };
    case 'evaluation':
      return { ...state, evaluation: action.evaluation };
    case 'ready':
      return state.phase === 'failed' ? state : { ...state, phase: 'ready' };
    case 'failed':
      // The first failure is the one worth explaining; later ones are consequences.
      return state.failure ? { ...state, phase: 'failed' } : { ...state, phase: 'failed', failure: action.failure };
  }
}

export const readyCount = (state: AppState): number => state.workers.filter((w) => w.state === 'ready').length;

/** Splits the core's `evaluate` output `[fitness, valid, reasonCode, ...terms]`. */
export function parseEvaluation(seed: number, values: ArrayLike<number>): Evaluation {
  if (values.length < 3) throw new Error(`evaluate returned ${values.length} values, expected at least 3`);
  return {
    seed,
    fitness: values[0]!,
    valid: values[1] === 1,
    reasonCode: values[2]!,
    terms: Array.from(values).slice(3),
  };
}
