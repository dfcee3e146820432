/**
 * The application's one state object and its pure updates. The view renders a state;
 * main.ts feeds actions in. Each view's part lives in its own module (evolve.ts,
 * watch.ts, compare.ts, atlas.ts, editor.ts, sharing.ts) with its own reducer; this file
 * composes them.
 */
import { initialAtlas, updateAtlas, type AtlasAction, type AtlasState } from './atlas';
import type { Catalog } from './catalog';
import { initialCompare, updateCompare, type CompareAction, type CompareState } from './compare';
import { followForm, initialEditor, updateEditing, type EditorAction, type EditorState } from './editor';
import { initialEvolve, updateEvolve, type EvolveAction, type EvolveState } from './evolve';
import { initialShare, opening, replayNotice, type ShareAction, type ShareState } from './sharing';
import type { KeptWork, Restored } from './keep';
import { initialWatch, updateWatch, type WatchAction, type WatchState } from './watch';
import type { CoreInfo, FailureInfo, FigureGeometry } from '../workers/protocol';
import type { WorkerStatus } from '../workers/pool';

export const TABS = ['evolve', 'watch', 'compare', 'atlas', 'editor', 'gallery'] as const;
export type Tab = (typeof TABS)[number];

export const isTab = (v: unknown): v is Tab => typeof v === 'string' && (TABS as readonly string[]).includes(v);

/** Something the user should know that is not a failure (a worker replaced, a run refused). */
export interface Notice {
  id: number;
  level: 'info' | 'warn' | 'error';
  text: string;
  at: number;
}

/** Notices kept (the oldest go first). */
export const MAX_NOTICES = 6;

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
  tab: Tab;
  catalog: Catalog | null;
  evolve: EvolveState;
  watch: WatchState;
  compare: CompareState;
  atlas: AtlasState;
  /** The figure and fitness in the Editor tab. */
  editor: EditorState;
  share: ShareState;
  notices: Notice[];
  /** Workers that crashed and were replaced since the page started. */
  replacedWorkers: number;
}

export type Action =
  | { type: 'pool-starting'; size: number }
  | { type: 'workers'; workers: WorkerStatus[] }
  | { type: 'core-ready'; core: CoreInfo }
  | { type: 'figure'; figure: FigureGeometry }
  | { type: 'evaluation'; evaluation: Evaluation }
  | { type: 'ready' }
  | { type: 'failed'; failure: FailureInfo }
  | { type: 'tab'; tab: Tab }
  | { type: 'catalog'; catalog: Catalog }
  | { type: 'notice'; level: Notice['level']; text: string; at: number }
  | { type: 'dismiss-notice'; id: number }
  | { type: 'worker-replaced'; index: number; message: string; at: number }
  /** The results kept from the last visit (each part only where nothing newer is there). */
  | { type: 'keep-results'; restored: Restored; at: number }
  /** The work in progress kept from the last visit: the forms, the chart choices, the open view. */
  | { type: 'keep-work'; work: KeptWork }
  | EvolveAction
  | WatchAction
  | CompareAction
  | AtlasAction
  | EditorAction
  | ShareAction;

export const initialState: AppState = {
  phase: 'starting',
  poolSize: 0,
  workers: [],
  core: null,
  figure: null,
  evaluation: null,
  failure: null,
  tab: 'evolve',
  catalog: null,
  evolve: initialEvolve,
  watch: initialWatch,
  compare: initialCompare,
  atlas: initialAtlas,
  editor: initialEditor,
  share: initialShare,
  notices: [],
  replacedWorkers: 0,
};

/** The action that shows a notice, stamped now. */
export const noticeAction = (level: Notice['level'], text: string, at = Date.now()): Action => ({ type: 'notice', level, text, at });

const addNotice = (state: AppState, level: Notice['level'], text: string, at: number): AppState => {
  const id = (state.notices[state.notices.length - 1]?.id ?? 0) + 1;
  return { ...state, notices: [...state.notices, { id, level, text, at }].slice(-MAX_NOTICES) };
};

export function update(state: AppState, action: Action): AppState {
  const next = step(state, action);
  if (next.catalog === state.catalog && next.evolve.form === state.evolve.form) return next;
  // The editors show the Evolve form's figure and fitness, whoever chose them.
  const editor = followForm({ catalog: next.catalog, form: next.evolve.form, editor: next.editor });
  return editor === next.editor ? next : { ...next, editor };
}

/** One action's update, before the editors follow the form. */
function step(state: AppState, action: Action): AppState {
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
    case 'tab':
      return state.tab === action.tab ? state : { ...state, tab: action.tab };
    case 'catalog':
      return { ...state, catalog: action.catalog };
    case 'notice':
      return addNotice(state, action.level, action.text, action.at);
    case 'dismiss-notice':
      return { ...state, notices: state.notices.filter((n) => n.id !== action.id) };
    case 'worker-replaced':
      return {
        ...addNotice(
          state,
          'warn',
          `Worker ${action.index + 1} stopped (${action.message}). It was replaced and its work is being redone; results are unaffected.`,
          action.at,
        ),
        replacedWorkers: state.replacedWorkers + 1,
      };
    case 'keep-results':
      return restoreResults(state, action.restored, action.at);
    case 'keep-work':
      return restoreWork(state, action.work);
    case 'editor-figure':
    case 'editor-physics':
    case 'editor-fitness': {
      const edited = updateEditing({ catalog: state.catalog, form: state.evolve.form, editor: state.editor }, action);
      return { ...state, catalog: edited.catalog, evolve: { ...state.evolve, form: edited.form }, editor: edited.editor };
    }
    case 'share-open': {
      if (!state.catalog) return state;
      const opened = opening(state.catalog, state.evolve.form, action.shared);
      // The opened figure replaces whatever is drawn, even when it is the one on show.
      const editor = followForm({ catalog: opened.catalog, form: opened.form, editor: state.editor }, true);
      const next: AppState = { ...state, catalog: opened.catalog, evolve: { ...state.evolve, form: opened.form }, editor };
      return opened.warnings.reduce((s, text) => addNotice(s, 'warn', text, action.at), next);
    }
    case 'share-link':
      return { ...state, share: { ...state.share, link: action.link } };
    case 'share-replayed': {
      const { fitness, recorded, madeWith } = action;
      const notice = replayNotice(fitness, recorded, madeWith, state.core?.physicsVersion ?? madeWith, action.from);
      return addNotice({ ...state, share: { ...state.share, replay: { fitness, recorded } } }, notice.level, notice.text, action.at);
    }
    default:
      break;
  }
  if (action.type.startsWith('evolve-')) return { ...state, evolve: updateEvolve(state.evolve, action as EvolveAction) };
  if (action.type.startsWith('watch-')) return { ...state, watch: updateWatch(state.watch, action as WatchAction) };
  if (action.type.startsWith('compare-')) return { ...state, compare: updateCompare(state.compare, action as CompareAction) };
  if (action.type.startsWith('atlas-')) return { ...state, atlas: updateAtlas(state.atlas, action as AtlasAction) };
  return state;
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

function restoreResults(state: AppState, r: Restored, at: number): AppState {
  let next = state;
  if (r.run && !state.evolve.run)
    next = { ...next, evolve: { ...next.evolve, run: r.run, started: Math.max(next.evolve.started, r.started) } };
  if (r.compare && state.compare.status === 'idle') next = { ...next, compare: { ...next.compare, ...r.compare, cursor: null } };
  if (r.atlas && !state.atlas.shown)
    next = {
      ...next,
      atlas: { ...next.atlas, shown: r.atlas.shown, selected: r.atlas.selected, started: Math.max(next.atlas.started, r.atlas.started) },
    };
  return r.notices.reduce((s, text) => addNotice(s, 'info', text, at), next);
}

function restoreWork(state: AppState, w: KeptWork): AppState {
  const c = w.compare;
  let compare = updateCompare(state.compare, { type: 'compare-form', patch: c.form });
  compare = { ...compare, hidden: [...c.hidden], logX: c.logX === true, targets: c.targets };
  const atlas = { ...state.atlas, form: { ...state.atlas.form, ...w.atlas.form } };
  const tab = state.tab === 'evolve' && isTab(w.tab) ? w.tab : state.tab;
  return { ...state, compare, atlas, tab };
}
