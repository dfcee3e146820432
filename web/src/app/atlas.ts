/**
 * The Atlas view's state: a behaviour grid to fill (MAP-Elites, or any search mapped on
 * the grid), the archive as it fills — live during a run, or opened from a file — and the
 * selected cell. Pure updates.
 */
import type { Archive, ArchiveElite, Grid } from '../config/archive';
import { CATALOGUE } from '../generated/catalogue';
import type { ConfigJson, RunSpecJson } from './catalog';
import type { ArchiveReport, JobProgress, JobResult } from './jobs';

export interface AtlasForm {
  figure: string;
  problem: string;
  /** Algorithm preset: MAP-Elites fills the grid; any other is mapped on it as it searches. */
  algorithm: string;
  seed: number;
  budget: number;
  grid: Grid;
}

export type AtlasStatus = 'running' | 'stopping' | 'done' | 'stopped' | 'failed' | 'opened';

/** One point of the coverage and QD-score curves. */
export interface AtlasPoint {
  evaluations: number;
  coverage: number;
  qdScore: number;
}

/** The archive on show: a run's (live) or one opened from a file. */
export interface AtlasShown {
  id: string;
  title: string;
  config: ConfigJson;
  algorithm: RunSpecJson['algorithm'];
  budget: number;
  seed: number;
  grid: Grid;
  status: AtlasStatus;
  evaluations: number;
  evalsPerSecond: number;
  elites: ReadonlyMap<number, ArchiveElite>;
  coverage: number;
  qdScore: number;
  history: AtlasPoint[];
  error: string | null;
  startedAt: number;
  endedAt: number | null;
}

export interface AtlasState {
  form: AtlasForm;
  shown: AtlasShown | null;
  selected: number | null;
  /** Atlas runs started in this page (ids `atlas-<n>`). */
  started: number;
}

/** The core's default grid (airtime × distance, 20 × 20). */
export const DEFAULT_GRID = CATALOGUE.grid.default as Grid;

export const DEFAULT_ATLAS_FORM: AtlasForm = {
  figure: 'star-man',
  problem: 'jump',
  algorithm: 'MAP-Elites',
  seed: 0,
  budget: 20_000,
  grid: DEFAULT_GRID,
};

export const initialAtlas: AtlasState = { form: DEFAULT_ATLAS_FORM, shown: null, selected: null, started: 0 };

export type AtlasAction =
  | { type: 'atlas-form'; patch: Partial<AtlasForm> }
  | { type: 'atlas-started'; id: string; spec: RunSpecJson & { grid: Grid }; title: string; at: number }
  | { type: 'atlas-progress'; progress: JobProgress }
  | { type: 'atlas-archive'; id: string; update: ArchiveReport }
  | { type: 'atlas-stopping'; id: string }
  | { type: 'atlas-finished'; result: JobResult; at: number }
  | { type: 'atlas-failed'; id: string; message: string; at: number }
  | { type: 'atlas-opened'; archive: Archive; title: string; at: number }
  | { type: 'atlas-select'; cell: number | null };

export const atlasActive = (s: AtlasShown | null): boolean => s !== null && (s.status === 'running' || s.status === 'stopping');

const withShown = (state: AtlasState, id: string, f: (s: AtlasShown) => AtlasShown): AtlasState =>
  state.shown && state.shown.id === id ? { ...state, shown: f(state.shown) } : state;

/** The shown archive with `update`'s elites merged in (an elite replaces an older one of its cell). */
function merge(s: AtlasShown, update: ArchiveReport): AtlasShown {
  const { evaluations } = update;
  const elites = new Map(s.elites);
  for (const e of update.elites) {
    const known = elites.get(e.cell);
    if (!known || known.foundAt < e.foundAt) elites.set(e.cell, e);
  }
  const last = s.history[s.history.length - 1];
  const point = { evaluations, coverage: update.coverage, qdScore: update.qdScore };
  const history = last && last.evaluations >= evaluations ? s.history : [...s.history, point];
  return { ...s, elites, coverage: update.coverage, qdScore: update.qdScore, history, evaluations: Math.max(s.evaluations, evaluations) };
}

export function updateAtlas(state: AtlasState, action: AtlasAction): AtlasState {
  switch (action.type) {
    case 'atlas-form':
      return { ...state, form: { ...state.form, ...action.patch } };
    case 'atlas-started': {
      const { spec } = action;
      const shown: AtlasShown = {
        id: action.id,
        title: action.title,
        config: spec.config,
        algorithm: spec.algorithm,
        budget: spec.budget,
        seed: spec.seed,
        grid: spec.grid,
        status: 'running',
        evaluations: 0,
        evalsPerSecond: 0,
        elites: new Map(),
        coverage: 0,
        qdScore: 0,
        history: [{ evaluations: 0, coverage: 0, qdScore: 0 }],
        error: null,
        startedAt: action.at,
        endedAt: null,
      };
      return { ...state, shown, selected: null, started: state.started + 1 };
    }
    case 'atlas-progress': {
      const p = action.progress;
      return withShown(state, p.id, (s) =>
        atlasActive(s) ? { ...s, evaluations: Math.max(s.evaluations, p.evaluations), evalsPerSecond: p.evalsPerSecond } : s,
      );
    }
    case 'atlas-archive':
      return withShown(state, action.id, (s) => merge(s, action.update));
    case 'atlas-stopping':
      return withShown(state, action.id, (s) => (atlasActive(s) ? { ...s, status: 'stopping' } : s));
    case 'atlas-finished': {
      const r = action.result;
      return withShown(state, r.id, (s) => {
        const merged = r.archive ? merge(s, r.archive) : s;
        return { ...merged, status: r.stopped ? 'stopped' : 'done', evaluations: r.evaluations, endedAt: action.at };
      });
    }
    case 'atlas-failed':
      return withShown(state, action.id, (s) => ({ ...s, status: 'failed', error: action.message, endedAt: action.at }));
    case 'atlas-opened': {
      const a = action.archive;
      const shown: AtlasShown = {
        id: `file-${action.at}`,
        title: action.title,
        config: a.config,
        algorithm: a.algorithm,
        budget: a.budget,
        seed: a.seed,
        grid: a.grid,
        status: 'opened',
        evaluations: a.budget,
        evalsPerSecond: 0,
        elites: new Map(a.elites.map((e) => [e.cell, e])),
        coverage: a.coverage,
        qdScore: a.qdScore,
        history: [],
        error: null,
        startedAt: action.at,
        endedAt: action.at,
      };
      return { ...state, shown, selected: null };
    }
    case 'atlas-select':
      return state.selected === action.cell ? state : { ...state, selected: action.cell };
  }
}

/** The `n` fittest elites, best first (ties: the lower cell first). */
export function topElites(elites: ReadonlyMap<number, ArchiveElite>, n: number): ArchiveElite[] {
  return [...elites.values()].sort((a, b) => b.fitness - a.fitness || a.cell - b.cell).slice(0, n);
}

/** Lowest and highest elite fitness (for the colour scale); null when empty. */
export function fitnessRange(elites: ReadonlyMap<number, ArchiveElite>): [number, number] | null {
  let lo = Infinity;
  let hi = -Infinity;
  for (const e of elites.values()) {
    lo = Math.min(lo, e.fitness);
    hi = Math.max(hi, e.fitness);
  }
  return lo <= hi ? [lo, hi] : null;
}
