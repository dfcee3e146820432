/**
 * `window.__evomotion`: a read-only snapshot of the app's state for tests and for
 * curious users in the console. Not an API for the app itself.
 */
import { readyCount, type AppState } from './app/state';

export interface DebugInfo {
  phase: AppState['phase'];
  hardwareConcurrency: number | null;
  workersStarted: number;
  workersReady: number;
  physicsVersion: number | null;
  genomeLen: number | null;
  figureName: string | null;
  nodes: number[] | null;
  rods: number[] | null;
  fitness: number | null;
  failure: AppState['failure'];
}

declare global {
  interface Window {
    __evomotion?: DebugInfo;
  }
}

export function exposeDebug(state: AppState): void {
  window.__evomotion = {
    phase: state.phase,
    hardwareConcurrency: navigator.hardwareConcurrency || null,
    workersStarted: state.poolSize,
    workersReady: readyCount(state),
    physicsVersion: state.core?.physicsVersion ?? null,
    genomeLen: state.core?.genomeLen ?? null,
    figureName: state.core?.figureName ?? null,
    nodes: state.figure ? Array.from(state.figure.nodes) : null,
    rods: state.figure ? Array.from(state.figure.rods) : null,
    fitness: state.evaluation?.fitness ?? null,
    failure: state.failure,
  };
}
