/**
 * The Compare view's state (the study's Figure 10): which presets, how many runs, what
 * budget and what is wrong with the form; the jobs and their progress; the finished runs'
 * curves; chart options, fixed targets and the chart's cursor. Pure.
 */
import { DEFAULT_COMPARE_PRESETS, MAX_UI_BUDGET, parseWhole, runSpecFor, wholeNumberError, type Catalog } from './catalog';
import * as fmt from './format';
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
  /**
   * Why the form cannot start (a refused field, `runs` or `budget`, or a `total` that is
   * too large), in the order the problems arose; empty when it can.
   */
  formErrors: Record<string, string>;
  /** Fixed targets the user typed, ascending; null for the default percentiles. */
  targets: number[] | null;
  /** The target list last typed when it was not a list of numbers (the targets stay as they were). */
  targetsRefused: string | null;
  /** The pointer over the chart: the x index it reads out and its left offset (px); null elsewhere. */
  cursor: CompareCursor | null;
}

export interface CompareCursor {
  index: number;
  left: number;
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
  formErrors: {},
  targets: null,
  targetsRefused: null,
  cursor: null,
};

/** The form's whole-number fields and the range each accepts. */
export const COMPARE_FIELDS = {
  runs: { lo: 1, hi: 100, what: 'Runs' },
  budget: { lo: 10, hi: MAX_UI_BUDGET, what: 'The budget' },
} as const;

export type CompareField = keyof typeof COMPARE_FIELDS;

/** Largest comparison the form accepts (jobs × budget), to keep a typo from starting days of work. */
export const MAX_COMPARE_EVALUATIONS = 50_000_000;

/** The chips above the preset list: the study's selection, every preset, none. */
export type PresetSelection = 'study' | 'all' | 'none';

export type CompareAction =
  | { type: 'compare-form'; patch: Partial<CompareForm> }
  | { type: 'compare-field'; field: CompareField; text: string }
  | { type: 'compare-toggle-preset'; preset: string; on: boolean }
  | { type: 'compare-select'; selection: PresetSelection; algorithms: readonly string[] }
  | { type: 'compare-started'; jobs: CompareJob[]; at: number }
  | { type: 'compare-progress'; progress: JobProgress }
  | { type: 'compare-result'; result: JobResult }
  | { type: 'compare-results'; results: JobResult[]; at: number }
  | { type: 'compare-stopping' }
  | { type: 'compare-failed'; message: string; at: number }
  | { type: 'compare-legend'; preset: string; visible: boolean }
  | { type: 'compare-hidden'; hidden: string[] }
  | { type: 'compare-logx'; logX: boolean }
  | { type: 'compare-targets'; text: string }
  | { type: 'compare-cursor'; cursor: CompareCursor | null };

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

type Handler<T extends CompareAction['type']> = (state: CompareState, action: Extract<CompareAction, { type: T }>) => CompareState;

/** One pure update per action. */
const handlers: { [T in CompareAction['type']]: Handler<T> } = {
  'compare-form': (s, a) => withForm(s, { ...s.form, ...a.patch }),
  'compare-field': (s, a) => {
    const { lo, hi, what } = COMPARE_FIELDS[a.field];
    const v = parseWhole(a.text, lo, hi);
    if (v === null) return { ...s, formErrors: { ...s.formErrors, [a.field]: wholeNumberError(what, lo, hi) } };
    return withForm({ ...s, formErrors: without(s.formErrors, a.field) }, { ...s.form, [a.field]: v });
  },
  'compare-toggle-preset': (s, a) => {
    const set = new Set(s.form.presets);
    if (a.on) set.add(a.preset);
    else set.delete(a.preset);
    return withForm(s, { ...s.form, presets: [...set] });
  },
  'compare-select': (s, a) => {
    const presets =
      a.selection === 'all'
        ? [...a.algorithms]
        : a.selection === 'none'
          ? []
          : a.algorithms.filter((n) => DEFAULT_COMPARE_PRESETS.includes(n));
    return withForm(s, { ...s.form, presets });
  },
  'compare-started': (s, a) => ({
    ...s,
    status: 'running',
    jobs: a.jobs,
    presets: [...new Set(a.jobs.map((j) => j.preset))],
    budget: a.jobs[0]?.budget ?? 0,
    results: {},
    error: null,
    startedAt: a.at,
    endedAt: null,
    cursor: null,
  }),
  'compare-progress': (s, a) => {
    const p = a.progress;
    const i = s.jobs.findIndex((j) => j.id === p.id);
    if (i < 0 || s.results[p.id]) return s;
    const jobs = s.jobs.slice();
    const j = jobs[i]!;
    jobs[i] = {
      ...j,
      evaluations: Math.max(j.evaluations, p.evaluations),
      bestFitness: Math.max(j.bestFitness, p.bestFitness),
      invalid: p.invalid,
      evalsPerSecond: p.evalsPerSecond,
    };
    return { ...s, jobs };
  },
  'compare-result': (s, a) => (s.status === 'running' || s.status === 'stopping' ? withResults(s, [a.result]) : s),
  'compare-results': (s, a) => {
    const next = withResults(s, a.results);
    const stopped = a.results.some((r) => r.stopped);
    const all = next.jobs.every((j) => next.results[j.id] && next.results[j.id]!.evaluations >= j.budget);
    return { ...next, status: stopped || !all || s.status === 'stopping' ? 'stopped' : 'done', endedAt: a.at };
  },
  'compare-stopping': (s) => (s.status === 'running' ? { ...s, status: 'stopping' } : s),
  'compare-failed': (s, a) => ({ ...s, status: 'failed', error: a.message, endedAt: a.at }),
  'compare-legend': (s, a) => {
    const hidden = new Set(s.hidden);
    if (a.visible) hidden.delete(a.preset);
    else hidden.add(a.preset);
    return { ...s, hidden: [...hidden], cursor: null };
  },
  'compare-hidden': (s, a) => ({ ...s, hidden: [...new Set(a.hidden)], cursor: null }),
  'compare-logx': (s, a) => ({ ...s, logX: a.logX, cursor: null }),
  'compare-targets': (s, a) => {
    const text = a.text.trim();
    if (text === '') return { ...s, targets: null, targetsRefused: null };
    const targets = parseTargets(text);
    return targets ? { ...s, targets, targetsRefused: null } : { ...s, targetsRefused: text };
  },
  'compare-cursor': (s, a) =>
    s.cursor === a.cursor || (s.cursor && a.cursor && s.cursor.index === a.cursor.index && s.cursor.left === a.cursor.left)
      ? s
      : { ...s, cursor: a.cursor },
};

/**
 * The Compare view's reducer. Actions that redraw the chart (new results, other lines or
 * x scale) forget the cursor: a read-out belongs to the chart as it was drawn.
 */
export function updateCompare(state: CompareState, action: CompareAction): CompareState {
  return (handlers[action.type] as Handler<CompareAction['type']>)(state, action);
}

/** `form` in place of the state's, and the check of its total against {@link MAX_COMPARE_EVALUATIONS}. */
function withForm(state: CompareState, form: CompareForm): CompareState {
  const total = form.presets.length * form.runs * form.budget;
  const formErrors =
    total > MAX_COMPARE_EVALUATIONS
      ? { ...state.formErrors, total: `That is ${fmt.count(total)} evaluations; at most ${fmt.count(MAX_COMPARE_EVALUATIONS)} at once.` }
      : without(state.formErrors, 'total');
  return { ...state, form, formErrors };
}

function without(errors: Record<string, string>, key: string): Record<string, string> {
  if (!(key in errors)) return errors;
  const { [key]: _, ...rest } = errors;
  return rest;
}

/** "0.7, 1.5 1.7" → [0.7, 1.5, 1.7]; null if any part is not a number. */
export function parseTargets(text: string): number[] | null {
  const parts = text.split(/[\s,;]+/).filter((p) => p !== '');
  const values = parts.map(Number);
  return values.every(Number.isFinite) ? [...new Set(values)].sort((a, b) => a - b) : null;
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
  return { ...state, jobs, results, cursor: null };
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

/**
 * The order the jobs are run in: run-major (the first run of every preset, then the
 * second, …), so every preset's rate is measured early and the time-left estimate
 * (app/eta.ts) prices the rest from measurements rather than from a guess.
 */
export function runOrder<T extends { run: number }>(jobs: readonly T[]): T[] {
  return jobs
    .map((j, i) => ({ j, i }))
    .sort((a, b) => a.j.run - b.j.run || a.i - b.i)
    .map(({ j }) => j);
}
