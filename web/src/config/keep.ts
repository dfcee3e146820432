/**
 * Keeps the user's results and work across reloads (the records are app/keep.ts's):
 *
 * - the work in progress (forms, chart choices, the open view, the rod editor's drawing
 *   and undo history) in localStorage, written synchronously on every change, so a reload
 *   right after an edit keeps it;
 * - the results (the Evolve run and its best controller, the Compare results, the Atlas
 *   archive, what Watch replays) in IndexedDB (`idb`; database `evomotion-work`), written
 *   when a result arrives, every few seconds while a search goes on, and when the page is
 *   hidden or left (`visibilitychange`, `pagehide`);
 *
 * each under this tab's name (config/tabs.ts), so two tabs never overwrite each other.
 */
import { openDB, type IDBPDatabase } from 'idb';
import { atlasActive } from '../app/atlas';
import type { Catalog } from '../app/catalog';
import { isActive } from '../app/evolve';
import { KEEP_VERSION, type KeptResults, type KeptWork, parseWork, restoredFrom, resultsOf } from '../app/keep';
import type { Action, AppState } from '../app/state';
import { canonicalJson } from './canonical';
import type { SavedHistory } from '../editor/rod/state';
import { parseSavedHistory } from '../editor/saved';
import type { TabStorage } from './tabs';

export const WORK_KEY = 'evomotion.work.v1';
export const RESULTS_DB = 'evomotion-work';
export const RESULTS_STORE = 'results';
/** localStorage key: the tab whose results were saved last (a new tab starts from them). */
export const LATEST_RESULTS_KEY = 'evomotion.results.latest';
/** While a search goes on, its results so far are saved at most this often (ms). */
const RUNNING_SAVE_MS = 3000;

export interface ResultsDb {
  get(id: string): Promise<unknown>;
  put(id: string, record: KeptResults): Promise<void>;
  remove(id: string): Promise<void>;
}

export async function openResultsDb(name = RESULTS_DB): Promise<ResultsDb | null> {
  if (!(globalThis as { indexedDB?: IDBFactory }).indexedDB) return null;
  let db: IDBPDatabase;
  try {
    db = await openDB(name, 1, {
      upgrade(d) {
        d.createObjectStore(RESULTS_STORE);
      },
    });
  } catch {
    return null;
  }
  return {
    get: (id) => db.get(RESULTS_STORE, id),
    put: async (id, record) => {
      await db.put(RESULTS_STORE, record, id);
    },
    remove: (id) => db.delete(RESULTS_STORE, id),
  };
}

export interface KeeperDeps {
  getState(): AppState;
  dispatch(action: Action): void;
  storage: TabStorage | null;
  /** The rod editor's saved history, and restoring one (null without the Editor tab). */
  editor: { saved(): SavedHistory; restore(h: SavedHistory): void } | null;
  /** Replays what Watch showed (its trace is computed again). */
  watch(source: NonNullable<AppState['watch']['source']>): void;
  /** Told after each save (the tabs' channel). */
  onSaved?(what: 'work' | 'results'): void;
  now?(): number;
}

export interface Keeper {
  /** Call after every state change. */
  render(state: AppState): void;
  /** The rod editor's history changed. */
  editorChanged(): void;
  /** Saves everything now (the page is being hidden or left). */
  flush(): void;
  /** Brings back what was kept (call once, after the views show the state); resolves when done. */
  restore(): Promise<void>;
  /** How many result records were written, whether a write is under way, and the last written run's best (tests). */
  status(): { writes: number; pending: boolean; runBest: number | null };
}

const workOf = (s: AppState, editor: KeeperDeps['editor'], now: number): KeptWork => ({
  v: KEEP_VERSION,
  savedAt: now,
  tab: s.tab,
  compare: { form: s.compare.form, hidden: s.compare.hidden, logX: s.compare.logX, targets: s.compare.targets },
  atlas: { form: s.atlas.form },
  editor: editor && s.editor.figure ? { figureKey: canonicalJson(s.editor.figure.json), history: trimmed(editor.saved()) } : null,
});

/** Undo steps kept across a reload on each side of the present (localStorage is small and shared by the tabs). */
export const KEPT_UNDO_STEPS = 50;

const trimmed = (h: SavedHistory): SavedHistory => ({
  past: h.past.slice(-KEPT_UNDO_STEPS),
  present: h.present,
  future: h.future.slice(-KEPT_UNDO_STEPS),
});

const resultParts = (s: AppState): unknown[] => [
  s.evolve.run?.id,
  s.evolve.run?.status,
  s.evolve.run?.best,
  s.compare.results,
  s.compare.status,
  s.atlas.shown,
  s.atlas.selected,
  s.watch.source,
];
const workParts = (s: AppState): unknown[] => [
  s.tab,
  s.compare.form,
  s.compare.hidden,
  s.compare.logX,
  s.compare.targets,
  s.atlas.form,
  s.editor.figure,
];

const sameParts = (a: unknown[], b: unknown[]): boolean => a.length === b.length && a.every((x, i) => x === b[i]);

const searching = (s: AppState): boolean =>
  isActive(s.evolve.run) || s.compare.status === 'running' || s.compare.status === 'stopping' || atlasActive(s.atlas.shown);

export function mountKeeper(deps: KeeperDeps, db: Promise<ResultsDb | null>): Keeper {
  const { getState, storage } = deps;
  const now = deps.now ?? (() => Date.now());
  let writes = 0;
  let pending = false;
  let runBest: number | null = null;
  let dirty = false;
  let lastWork: unknown[] = [];
  let lastResults: unknown[] = [];
  let lastResultsAt = 0;
  let timer: ReturnType<typeof setTimeout> | null = null;
  let ready = false;
  let editorDirty = false;

  const saveWork = (): void => {
    if (!storage || !ready) return;
    try {
      storage.setItem(WORK_KEY, JSON.stringify(workOf(getState(), deps.editor, now())));
      deps.onSaved?.('work');
    } catch {
      // storage full or disabled: nothing more can be done here
    }
  };

  const saveResults = (): void => {
    if (!ready) return;
    const s = getState();
    if (!s.core) return;
    dirty = false;
    lastResultsAt = now();
    const record = resultsOf(s, s.core.physicsVersion, lastResultsAt);
    const id = storage?.tabId;
    if (!id) return;
    pending = true;
    void db
      .then(async (d) => {
        if (!d) return;
        await d.put(id, record);
        runBest = record.evolve.run?.best?.fitness ?? null;
        storage?.setItem(LATEST_RESULTS_KEY, id);
        for (const old of storage?.forgotten() ?? []) await d.remove(old);
        deps.onSaved?.('results');
      })
      .catch(() => undefined)
      .finally(() => {
        writes++;
        pending = false;
        document.documentElement.dataset.keptResults = String(writes);
      });
  };

  const schedule = (): void => {
    if (timer) return;
    const wait = Math.max(0, lastResultsAt + RUNNING_SAVE_MS - now());
    timer = setTimeout(() => {
      timer = null;
      if (dirty) saveResults();
    }, wait);
  };

  const flush = (): void => {
    if (!ready) return;
    saveWork();
    if (dirty) saveResults();
  };

  const restore = async (): Promise<void> => {
    const s = getState();
    const catalog: Catalog | null = s.catalog;
    // The work: synchronously, before anything else can change.
    try {
      const raw = storage?.getItem(WORK_KEY);
      const work = raw && catalog ? parseWork(JSON.parse(raw), catalog) : null;
      if (work) {
        // A link opened at startup shows its own view, not the one the last visit ended on.
        deps.dispatch({ type: 'keep-work', work: s.share.link === 'opened' ? { ...work, tab: s.tab } : work });
        const fig = getState().editor.figure;
        const h = work.editor && fig && work.editor.figureKey === canonicalJson(fig.json) ? parseSavedHistory(work.editor.history) : null;
        if (h && deps.editor) deps.editor.restore(h);
      }
    } catch {
      // unreadable: start from the defaults
    }
    lastWork = workParts(getState());
    const d = await db;
    const physics = getState().core?.physicsVersion;
    if (d && storage && physics !== undefined) {
      try {
        let raw = await d.get(storage.tabId);
        if (raw === undefined) {
          const latest = storage.getItem(LATEST_RESULTS_KEY);
          if (latest) raw = await d.get(latest);
        }
        const r = restoredFrom(raw, physics);
        if (r) {
          deps.dispatch({ type: 'keep-results', restored: r, at: now() });
          if (r.watch && !getState().watch.source) deps.watch(r.watch);
        }
      } catch {
        // unreadable: nothing to bring back
      }
    }
    ready = true;
    lastResults = resultParts(getState());
    document.documentElement.dataset.keptRestored = 'true';
  };

  const onHidden = (): void => {
    if (document.visibilityState === 'hidden') flush();
  };
  document.addEventListener('visibilitychange', onHidden);
  window.addEventListener('pagehide', flush);

  return {
    render(state) {
      if (!ready) return;
      const w = workParts(state);
      if (editorDirty || !sameParts(w, lastWork)) {
        lastWork = w;
        editorDirty = false;
        saveWork();
      }
      const r = resultParts(state);
      if (!sameParts(r, lastResults)) {
        lastResults = r;
        dirty = true;
        // While a search goes on, its results so far every few seconds; a finished one at once.
        if (searching(state)) schedule();
        else saveResults();
      }
    },
    editorChanged() {
      editorDirty = true;
      if (ready) {
        editorDirty = false;
        saveWork();
      }
    },
    flush,
    restore,
    status: () => ({ writes, pending, runBest }),
  };
}
