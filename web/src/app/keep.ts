/**
 * What the app keeps across reloads, beside the configuration a link carries (which the
 * last state holds, config/startup.ts): the results — the Evolve run with its best
 * controller and best-so-far curve, the Compare results, the Atlas archive and the
 * controller Watch replays — and the work in progress: the Compare and Atlas forms, the
 * chart choices, the open view, the rod editor's drawing and undo history. Pure: records
 * from a state, and the state a record restores. Storage is config/keep.ts's.
 *
 * A run that was under way when the page went comes back stopped where it was last
 * saved, with its best so far; nothing is resumed behind the user's back.
 */
import { type ArchiveElite, type Grid, GridSchema } from '../config/archive';
import { parseWith } from '../config/schema';
import type { SavedHistory } from '../editor/rod/state';
import { type AtlasForm, type AtlasShown, type AtlasState, DEFAULT_ATLAS_FORM } from './atlas';
import { MAX_UI_BUDGET, type Catalog } from './catalog';
import {
  COMPARE_FIELDS,
  type CompareForm,
  type CompareJob,
  type CompareRun,
  type CompareState,
  type CompareStatus,
  DEFAULT_COMPARE_FORM,
} from './compare';
import { appendCurve, curveValues, emptyCurve } from './curve';
import type { EvolveRun, EvolveState } from './evolve';
import { count, fitness as fitnessText } from './format';
import type { WatchSource } from './watch';

/** The version of both records; another version is not read back. */
export const KEEP_VERSION = 1;

/** A best-so-far curve as its steps: value k is y[j] for x[j] ≤ k+1 < x[j+1]; −∞ before x[0]. */
export interface PackedCurve {
  n: number;
  x: number[];
  y: number[];
}

/** A best-so-far curve packed as its steps (a curve of 40,000 values is usually a few dozen). */
export function packCurve(values: ArrayLike<number>): PackedCurve {
  const x: number[] = [];
  const y: number[] = [];
  let last = Number.NaN;
  for (let i = 0; i < values.length; i++) {
    const v = values[i]!;
    if (!Object.is(v, last)) {
      x.push(i + 1);
      y.push(v);
      last = v;
    }
  }
  return { n: values.length, x, y };
}

/** The values of a packed curve, exactly as they were; null when the record is not one. */
export function unpackCurve(p: unknown, capacity = 0): Float64Array | null {
  const c = p as PackedCurve | null;
  if (!c || !Number.isSafeInteger(c.n) || c.n < 0 || !Array.isArray(c.x) || !Array.isArray(c.y) || c.x.length !== c.y.length) return null;
  const out = new Float64Array(Math.max(c.n, capacity)).fill(Number.NEGATIVE_INFINITY);
  for (let j = 0; j < c.x.length; j++) {
    const from = c.x[j]! - 1;
    const to = j + 1 < c.x.length ? c.x[j + 1]! - 1 : c.n;
    const v = c.y[j]!;
    if (!Number.isInteger(from) || from < 0 || to > c.n || from >= to || typeof v !== 'number') return null;
    out.fill(v, from, to);
  }
  return out;
}

export type KeptEvolveRun = Omit<EvolveRun, 'curve'> & { curve: PackedCurve };
export type KeptCompareRun = Omit<CompareRun, 'curve'> & { curve: PackedCurve };

export interface KeptCompare {
  status: CompareStatus;
  jobs: CompareJob[];
  presets: string[];
  budget: number;
  results: Record<string, KeptCompareRun>;
  error: string | null;
  startedAt: number;
  endedAt: number | null;
}

export type KeptAtlasShown = Omit<AtlasShown, 'elites'> & { elites: ArchiveElite[] };

/** The results: kept in IndexedDB (they hold genomes and curves). */
export interface KeptResults {
  v: typeof KEEP_VERSION;
  savedAt: number;
  /** The physics they were made with: results of another version are not brought back. */
  physicsVersion: number;
  evolve: { run: KeptEvolveRun | null; started: number };
  compare: KeptCompare | null;
  atlas: { shown: KeptAtlasShown | null; selected: number | null; started: number };
  /** What Watch replayed (its trace is computed again from it). */
  watch: WatchSource | null;
}

/** The work in progress: small, kept synchronously (localStorage), so a reload a moment after an edit keeps it. */
export interface KeptWork {
  v: typeof KEEP_VERSION;
  savedAt: number;
  tab: string;
  compare: { form: CompareForm; hidden: string[]; logX: boolean; targets: number[] | null };
  atlas: { form: AtlasForm };
  /** The rod editor's drawing and history, and the figure (canonical JSON) the app had then. */
  editor: { figureKey: string; history: SavedHistory } | null;
}

const isEnded = (status: string): boolean => status === 'done' || status === 'stopped' || status === 'failed' || status === 'opened';

/** The results of `state` as a record. */
export function resultsOf(
  s: { evolve: EvolveState; compare: CompareState; atlas: AtlasState; watch: { source: WatchSource | null } },
  physicsVersion: number,
  savedAt: number,
): KeptResults {
  const run = s.evolve.run;
  const c = s.compare;
  const shown = s.atlas.shown;
  const results: Record<string, KeptCompareRun> = {};
  for (const [id, r] of Object.entries(c.results)) results[id] = { ...r, curve: packCurve(r.curve) };
  return {
    v: KEEP_VERSION,
    savedAt,
    physicsVersion,
    evolve: { run: run ? { ...run, curve: packCurve(curveValues(run.curve)) } : null, started: s.evolve.started },
    compare:
      c.status === 'idle'
        ? null
        : {
            status: c.status,
            jobs: c.jobs,
            presets: c.presets,
            budget: c.budget,
            results,
            error: c.error,
            startedAt: c.startedAt,
            endedAt: c.endedAt,
          },
    atlas: { shown: shown ? { ...shown, elites: [...shown.elites.values()] } : null, selected: s.atlas.selected, started: s.atlas.started },
    watch: s.watch.source,
  };
}

const isF64 = (x: unknown): x is Float64Array => x instanceof Float64Array;

/** What a results record brings back, checked; the notices say what was set aside or stopped. */
export interface Restored {
  run: EvolveRun | null;
  started: number;
  compare: Partial<CompareState> | null;
  atlas: { shown: AtlasShown | null; selected: number | null; started: number } | null;
  watch: WatchSource | null;
  notices: string[];
}

/** Reads a results record back (null when it is none, of another version, or of other physics). */
export function restoredFrom(raw: unknown, physicsVersion: number): Restored | null {
  const r = raw as KeptResults | null;
  if (!r || typeof r !== 'object' || r.v !== KEEP_VERSION) return null;
  if (r.physicsVersion !== physicsVersion) return null;
  const notices: string[] = [];
  const when = Number.isFinite(r.savedAt) ? r.savedAt : 0;

  let run: EvolveRun | null = null;
  const kr = r.evolve?.run;
  if (kr && typeof kr.id === 'string' && kr.spec && typeof kr.budget === 'number') {
    const values = unpackCurve(kr.curve);
    const bestOk = kr.best === null || (kr.best && isF64(kr.best.genome) && typeof kr.best.fitness === 'number');
    if (values && bestOk) {
      const curve = appendCurve(emptyCurve(Math.max(kr.budget, values.length)), 0, values);
      const improvements = Array.isArray(kr.improvements)
        ? kr.improvements.filter((b) => b && isF64(b.genome) && typeof b.fitness === 'number' && typeof b.evaluations === 'number')
        : kr.best
          ? [kr.best]
          : [];
      run = { ...kr, curve, improvements };
      if (!isEnded(kr.status)) {
        run = { ...run, status: 'stopped', endedAt: when, pausedAt: null, evalsPerSecond: 0 };
        notices.push(
          run.best
            ? `The run under way when the page closed stopped after ${count(run.evaluations)} of ${count(run.budget)} evaluations; its best so far (fitness ${fitnessText(run.best.fitness)}) is kept.`
            : `The run under way when the page closed stopped after ${count(run.evaluations)} of ${count(run.budget)} evaluations, before it found a valid controller.`,
        );
      }
    }
  }

  let compare: Partial<CompareState> | null = null;
  const kc = r.compare;
  if (kc && Array.isArray(kc.jobs) && kc.results && typeof kc.results === 'object') {
    const results: Record<string, CompareRun> = {};
    let ok = true;
    for (const [id, k] of Object.entries(kc.results)) {
      const curve = unpackCurve(k.curve);
      if (!curve) ok = false;
      else results[id] = { ...k, curve };
    }
    if (ok) {
      const interrupted = !isEnded(kc.status);
      compare = {
        status: interrupted ? 'stopped' : kc.status,
        jobs: kc.jobs,
        presets: kc.presets,
        budget: kc.budget,
        results,
        error: kc.error,
        startedAt: kc.startedAt,
        endedAt: interrupted ? when : kc.endedAt,
      };
      if (interrupted)
        notices.push(
          `The comparison under way when the page closed stopped with ${count(Object.keys(results).length)} of ${count(kc.jobs.length)} runs finished; those are kept.`,
        );
    }
  }

  let atlas: Restored['atlas'] = null;
  const ka = r.atlas;
  if (ka && typeof ka === 'object') {
    let shown: AtlasShown | null = null;
    const ks = ka.shown;
    if (ks && Array.isArray(ks.elites) && ks.elites.every((e) => isF64(e.genome) && isF64(e.descriptors))) {
      shown = { ...ks, elites: new Map(ks.elites.map((e) => [e.cell, e])) };
      if (!isEnded(ks.status)) {
        shown = { ...shown, status: 'stopped', endedAt: when, evalsPerSecond: 0 };
        notices.push(
          `The Atlas run under way when the page closed stopped after ${count(shown.evaluations)} evaluations; its archive of ${count(shown.elites.size)} cells is kept.`,
        );
      }
    }
    atlas = { shown, selected: shown && typeof ka.selected === 'number' ? ka.selected : null, started: Number(ka.started) || 0 };
  }

  const w = r.watch;
  const watch = w && typeof w.origin === 'string' && isF64(w.genome) && w.config ? w : null;
  return { run, started: Math.max(0, Number(r.evolve?.started) || 0), compare, atlas, watch, notices };
}

const whole = (x: unknown, lo: number, hi: number): x is number => typeof x === 'number' && Number.isSafeInteger(x) && x >= lo && x <= hi;

/**
 * Reads a work record back against the catalogue: each form field that no longer fits
 * (a preset that is gone, a number out of range) keeps its default; null when it is no
 * work record of this version.
 */
export function parseWork(raw: unknown, catalog: Catalog): KeptWork | null {
  const w = raw as KeptWork | null;
  if (!w || typeof w !== 'object' || w.v !== KEEP_VERSION || !w.compare || !w.atlas) return null;
  const figures = new Set(catalog.figures.map((f) => f.id));
  const problems = new Set(catalog.problems.map((p) => p.id));
  const algorithms = new Set(catalog.algorithms.map((a) => a.name));
  const cf = (w.compare.form ?? {}) as Partial<CompareForm>;
  const d = DEFAULT_COMPARE_FORM;
  const form: CompareForm = {
    presets: Array.isArray(cf.presets) ? [...new Set(cf.presets.filter((p) => typeof p === 'string' && algorithms.has(p)))] : d.presets,
    runs: whole(cf.runs, COMPARE_FIELDS.runs.lo, COMPARE_FIELDS.runs.hi) ? cf.runs : d.runs,
    budget: whole(cf.budget, COMPARE_FIELDS.budget.lo, COMPARE_FIELDS.budget.hi) ? cf.budget : d.budget,
    seed0: whole(cf.seed0, 0, Number.MAX_SAFE_INTEGER) ? cf.seed0 : d.seed0,
    figure: typeof cf.figure === 'string' && figures.has(cf.figure) ? cf.figure : d.figure,
    problem: typeof cf.problem === 'string' && problems.has(cf.problem) ? cf.problem : d.problem,
  };
  const af = (w.atlas.form ?? {}) as Partial<AtlasForm>;
  const a = DEFAULT_ATLAS_FORM;
  const grid = parseWith(GridSchema, af.grid);
  const atlasForm: AtlasForm = {
    figure: typeof af.figure === 'string' && figures.has(af.figure) ? af.figure : a.figure,
    problem: typeof af.problem === 'string' && problems.has(af.problem) ? af.problem : a.problem,
    algorithm: typeof af.algorithm === 'string' && algorithms.has(af.algorithm) ? af.algorithm : a.algorithm,
    seed: whole(af.seed, 0, Number.MAX_SAFE_INTEGER) ? af.seed : a.seed,
    budget: whole(af.budget, 1, MAX_UI_BUDGET) ? af.budget : a.budget,
    grid: grid.ok ? (grid.value as Grid) : a.grid,
  };
  const hidden = Array.isArray(w.compare.hidden) ? w.compare.hidden.filter((x) => typeof x === 'string') : [];
  const targets =
    Array.isArray(w.compare.targets) && w.compare.targets.every((t) => typeof t === 'number' && Number.isFinite(t))
      ? w.compare.targets
      : null;
  return {
    v: KEEP_VERSION,
    savedAt: Number(w.savedAt) || 0,
    tab: typeof w.tab === 'string' ? w.tab : 'evolve',
    compare: { form, hidden, logX: w.compare.logX === true, targets },
    atlas: { form: atlasForm },
    editor: w.editor && typeof w.editor.figureKey === 'string' ? w.editor : null,
  };
}
