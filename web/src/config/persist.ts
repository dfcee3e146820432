/**
 * Keeps the user's work across reloads: the app's state as a link carries it (without the
 * controller) is saved to localStorage on every change (synchronously, so a reload right
 * after an edit keeps it), and opened again at the next start (config/startup.ts); leaving
 * during a run asks first. The results and the rest of the work: config/keep.ts.
 */
import { isActive } from '../app/evolve';
import { sharedStateOf } from '../app/sharing';
import type { AppState } from '../app/state';
import { saveLastState, type KeyValueStorage } from './startup';

export interface LastStateSaver {
  /** Call when the shared state may have changed: it is saved now (when it did change). */
  changed(): void;
}

export function saveLastStateOnChange(getState: () => AppState, storage: KeyValueStorage | null): LastStateSaver {
  let lastSaved = '';
  const save = (): void => {
    const state = sharedStateOf(getState(), false);
    if (!state) return;
    const key = JSON.stringify(state);
    if (key !== lastSaved && saveLastState(storage, state)) lastSaved = key;
  };
  return {
    changed: save,
  };
}

/** Leaving during a run asks first (the run's progress lives only in this tab). */
export function askBeforeLeavingARun(getState: () => AppState): void {
  window.addEventListener('beforeunload', (event) => {
    const s = getState();
    if (isActive(s.evolve.run) || s.compare.status === 'running' || s.compare.status === 'stopping') event.preventDefault();
  });
}

/** The page's localStorage, or null where it is disabled. */
export function pageStorage(): KeyValueStorage | null {
  try {
    return globalThis.localStorage ?? null;
  } catch {
    return null;
  }
}
