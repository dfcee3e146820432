/**
 * `window.__evomotion`: a read-only snapshot of the app's state for tests and for
 * curious users in the console. Not an API for the app itself.
 */
import { elapsedSeconds } from './app/evolve';
import { readyCount, type AppState } from './app/state';

export interface DebugInfo {
  phase: AppState['phase'];
  hardwareConcurrency: number | null;
  workersStarted: number;
  workersReady: number;
  workersReplaced: number;
  physicsVersion: number | null;
  genomeLen: number | null;
  figureName: string | null;
  nodes: number[] | null;
  rods: number[] | null;
  fitness: number | null;
  failure: AppState['failure'];
  tab: AppState['tab'];
  evolve: {
    id: string;
    status: string;
    evaluations: number;
    budget: number;
    bestFitness: number;
    invalid: number;
    curveLength: number;
    /** Wall time from Start to the end, pauses excluded (ms; so far, while running). */
    elapsedMs: number;
    /** Best genome found (only once the run ended, or whenever the coordinator reports one). */
    bestGenome: number[] | null;
  } | null;
  watch: { origin: string | null; valid: boolean | null; fitness: number | null; time: number; playing: boolean; speed: number };
  compare: { status: string; jobs: number; finished: number; means: Record<string, number>; evaluations: number; elapsedMs: number };
  /** Latency of the last clicks (ms from the event to the end of its handlers), newest last. */
  inputLatencyMs: { ms: number; target: string }[];
}

declare global {
  interface Window {
    __evomotion?: DebugInfo;
  }
}

const latencies: { ms: number; target: string }[] = [];

export function recordInputLatency(ms: number, target: string): void {
  latencies.push({ ms, target });
  if (latencies.length > 200) latencies.shift();
  if (window.__evomotion) window.__evomotion.inputLatencyMs = [...latencies];
}

export function exposeDebug(state: AppState): void {
  const run = state.evolve.run;
  const c = state.compare;
  const means: Record<string, number> = {};
  for (const r of Object.values(c.results)) means[r.preset] = (means[r.preset] ?? 0) + r.bestFitness;
  const counts: Record<string, number> = {};
  for (const r of Object.values(c.results)) counts[r.preset] = (counts[r.preset] ?? 0) + 1;
  for (const k of Object.keys(means)) means[k] = means[k]! / counts[k]!;
  window.__evomotion = {
    phase: state.phase,
    hardwareConcurrency: navigator.hardwareConcurrency || null,
    workersStarted: state.poolSize,
    workersReady: readyCount(state),
    workersReplaced: state.replacedWorkers,
    physicsVersion: state.core?.physicsVersion ?? null,
    genomeLen: state.core?.genomeLen ?? null,
    figureName: state.core?.figureName ?? null,
    nodes: state.figure ? Array.from(state.figure.nodes) : null,
    rods: state.figure ? Array.from(state.figure.rods) : null,
    fitness: state.evaluation?.fitness ?? null,
    failure: state.failure,
    tab: state.tab,
    evolve: run
      ? {
          id: run.id,
          status: run.status,
          evaluations: run.evaluations,
          budget: run.budget,
          bestFitness: run.bestFitness,
          invalid: run.invalid,
          curveLength: run.curve.length,
          elapsedMs: elapsedSeconds(run, Date.now()) * 1000,
          bestGenome: run.best && run.status !== 'running' ? Array.from(run.best.genome) : null,
        }
      : null,
    watch: {
      origin: state.watch.source?.origin ?? null,
      valid: state.watch.trace ? state.watch.trace.valid : null,
      fitness: state.watch.trace?.fitness ?? null,
      time: state.watch.time,
      playing: state.watch.playing,
      speed: state.watch.speed,
    },
    compare: {
      status: c.status,
      jobs: c.jobs.length,
      finished: Object.keys(c.results).length,
      means,
      evaluations: Object.values(c.results).reduce((n, r) => n + r.evaluations, 0),
      elapsedMs: c.startedAt ? (c.endedAt ?? Date.now()) - c.startedAt : 0,
    },
    inputLatencyMs: [...latencies],
  };
}
