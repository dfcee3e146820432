/**
 * Keeps the user's work across reloads: the app's state as a link carries it (without the
 * controller) is saved to localStorage shortly after it changes, and opened again at the
 * next start (config/startup.ts); leaving during a run asks first.
 */
import { isActive } from '../app/evolve';
import { sharedStateOf } from '../app/sharing';
import type { AppState } from '../app/state';
import { saveLastState, type KeyValueStorage } from './startup';

/** Quiet time after the last change before the state is saved (ms). */
const SAVE_DELAY = 400;

export interface LastStateSaver {
  /** Call when the shared state may have changed: it is saved once things settle. */
  changed(): void;
}

export function saveLastStateOnChange(getState: () => AppState, storage: KeyValueStorage | null): LastStateSaver {
  let timer: ReturnType<typeof setTimeout> | null = null;
  let lastSaved = '';
  const save = (): void => {
    timer = null;
    const state = sharedStateOf(getState(), false);
    if (!state) return;
    const key = JSON.stringify(state);
    if (key !== lastSaved && saveLastState(storage, state)) lastSaved = key;
  };
  return {
    changed() {
      if (timer) clearTimeout(timer);
      timer = setTimeout(save, SAVE_DELAY);
    },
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
