/**
 * The Compare view's state (the study's Figure 10): which presets, how many runs, what
 * budget; the jobs and their progress; the finished runs' curves; chart options. Pure.
 */
import { DEFAULT_COMPARE_PRESETS, runSpecFor, type Catalog } from './catalog';
import type { JobProgress, JobResult, RunJob } from './jobs';

export interface CompareForm {
  presets: string[];
  runs: number;
  budget: number;
  /** Run r uses seed `seed0 + r` (the study: seeds 0–9). */
  seed0: number;
  figure: string;
  problem: string;
}

export type CompareStatus = 'idle' | 'running' | 'stopping' | 'done' | 'stopped' | 'failed';

export interface CompareJob {
  id: string;
  preset: string;
  run: number;
  seed: number;
  budget: number;
  evaluations: number;
  bestFitness: number;
  invalid: number;
  evalsPerSecond: number;
}

export interface CompareRun {
  preset: string;
  seed: number;
  curve: Float64Array;
  bestFitness: number;
  invalid: number;
  evaluations: number;
}

export interface CompareState {
  form: CompareForm;
  status: CompareStatus;
  /** The jobs of the comparison that is running or was run last. */
  jobs: CompareJob[];
  /** Presets, runs and budget of that comparison (the form may have changed since). */
  presets: string[];
  budget: number;
  /** Finished runs by job id. */
  results: Record<string, CompareRun>;
  error: string | null;
  startedAt: number;
  endedAt: number | null;
  /** Presets hidden from the chart (legend toggles). */
  hidden: string[];
  logX: boolean;
}

export const DEFAULT_COMPARE_FORM: CompareForm = {
  presets: [...DEFAULT_COMPARE_PRESETS],
  runs: 10,
  budget: 40_000,
  seed0: 0,
  figure: 'star-man',
  problem: 'jump',
};

export const initialCompare: CompareState = {
  form: DEFAULT_COMPARE_FORM,
  status: 'idle',
  jobs: [],
  presets: [],
  budget: 0,
  results: {},
  error: null,
  startedAt: 0,
  endedAt: null,
  hidden: [],
  logX: false,
};

export type CompareAction =
  | { type: 'compare-form'; patch: Partial<CompareForm> }
  | { type: 'compare-toggle-preset'; preset: string; on: boolean }
  | { type: 'compare-started'; jobs: CompareJob[]; at: number }
  | { type: 'compare-progress'; progress: JobProgress }
  | { type: 'compare-result'; result: JobResult }
  | { type: 'compare-results'; results: JobResult[]; at: number }
  | { type: 'compare-stopping' }
  | { type: 'compare-failed'; message: string; at: number }
  | { type: 'compare-legend'; preset: string; visible: boolean }
  | { type: 'compare-hidden'; hidden: string[] }
  | { type: 'compare-logx'; logX: boolean };

export const jobId = (preset: string, run: number): string => `${preset}#${run + 1}`;

/** The jobs of a comparison: every preset × every run, preset-major (the order of the results). */
export function compareJobs(catalog: Catalog, form: CompareForm): { job: RunJob; info: CompareJob }[] {
  const out: { job: RunJob; info: CompareJob }[] = [];
  for (const preset of form.presets) {
    for (let run = 0; run < form.runs; run++) {
      const seed = form.seed0 + run;
      const id = jobId(preset, run);
      const spec = runSpecFor(catalog, {
        figure: form.figure,
        problem: form.problem,
        algorithm: preset,
        seed,
        budget: form.budget,
      });
      out.push({
        job: { id, spec },
        info: { id, preset, run, seed, budget: form.budget, evaluations: 0, bestFitness: -Infinity, invalid: 0, evalsPerSecond: 0 },
      });
    }
  }
  return out;
}

export function updateCompare(state: CompareState, action: CompareAction): CompareState {
  switch (action.type) {
    case 'compare-form':
      return { ...state, form: { ...state.form, ...action.patch } };
    case 'compare-toggle-preset': {
      const set = new Set(state.form.presets);
      if (action.on) set.add(action.preset);
      else set.delete(action.preset);
      return { ...state, form: { ...state.form, presets: [...set] } };
    }
    case 'compare-started':
      return {
        ...state,
        status: 'running',
        jobs: action.jobs,
        presets: [...new Set(action.jobs.map((j) => j.preset))],
        budget: action.jobs[0]?.budget ?? 0,
        results: {},
        error: null,
        startedAt: action.at,
        endedAt: null,
      };
    case 'compare-progress': {
      const p = action.progress;
      const i = state.jobs.findIndex((j) => j.id === p.id);
      if (i < 0 || state.results[p.id]) return state;
      const jobs = state.jobs.slice();
      const j = jobs[i]!;
      jobs[i] = {
        ...j,
        evaluations: Math.max(j.evaluations, p.evaluations),
        bestFitness: Math.max(j.bestFitness, p.bestFitness),
        invalid: p.invalid,
        evalsPerSecond: p.evalsPerSecond,
      };
      return { ...state, jobs };
    }
    case 'compare-result':
      return state.status === 'running' || state.status === 'stopping' ? withResults(state, [action.result]) : state;
    case 'compare-results': {
      const next = withResults(state, action.results);
      const stopped = action.results.some((r) => r.stopped);
      const all = next.jobs.every((j) => next.results[j.id] && next.results[j.id]!.evaluations >= j.budget);
      return {
        ...next,
        status: stopped || !all || state.status === 'stopping' ? 'stopped' : 'done',
        endedAt: action.at,
      };
    }
    case 'compare-stopping':
      return state.status === 'running' ? { ...state, status: 'stopping' } : state;
    case 'compare-failed':
      return { ...state, status: 'failed', error: action.message, endedAt: action.at };
    case 'compare-legend': {
      const hidden = new Set(state.hidden);
      if (action.visible) hidden.delete(action.preset);
      else hidden.add(action.preset);
      return { ...state, hidden: [...hidden] };
    }
    case 'compare-hidden':
      return { ...state, hidden: [...new Set(action.hidden)] };
    case 'compare-logx':
      return { ...state, logX: action.logX };
  }
}

function withResults(state: CompareState, list: JobResult[]): CompareState {
  const results: Record<string, CompareRun> = { ...state.results };
  const byId = new Map(state.jobs.map((j) => [j.id, j]));
  for (const r of list) {
    const job = byId.get(r.id);
    if (!job) continue;
    results[r.id] = {
      preset: job.preset,
      seed: job.seed,
      curve: r.curve,
      bestFitness: r.bestFitness,
      invalid: r.invalid,
      evaluations: r.evaluations,
    };
  }
  const jobs = state.jobs.map((j) => {
    const r = results[j.id];
    return r && r !== state.results[j.id] ? { ...j, evaluations: r.evaluations, bestFitness: r.bestFitness, invalid: r.invalid } : j;
  });
  return { ...state, jobs, results };
}

/** Evaluations done and budget over all jobs. */
export function compareTotals(state: CompareState): { done: number; total: number; perSecond: number; finished: number } {
  let done = 0;
  let total = 0;
  let perSecond = 0;
  let finished = 0;
  for (const j of state.jobs) {
    done += Math.min(j.evaluations, j.budget);
    total += j.budget;
    if (state.results[j.id] || j.evaluations >= j.budget) finished++;
    else if (j.evaluations > 0) perSecond += j.evalsPerSecond;
  }
  return { done, total, perSecond, finished };
}
