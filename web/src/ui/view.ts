/**
 * Renders an {@link AppState} into the page shell of index.html: the shell (tabs,
 * notices, engine status) and the four views. Each part compares the new state with the
 * previous one and touches only what changed, so rendering on every action (including
 * the replay clock's 60 ticks a second) stays cheap.
 */
import type { Action, AppState } from '../app/state';
import type { Lens } from '../render/lens';
import { createAtlasView } from './atlas';
import { createCompareView } from './compare';
import { createEvolveView } from './evolve';
import { createFilmStrip } from './film';
import type { Session } from './session';
import { createShell, type Part } from './shell';
import { createWatchView } from './watch';

export { exactNumber } from './shell';

export interface View {
  render(state: AppState): void;
}

export interface ViewDeps {
  dispatch: (a: Action) => void;
  getState: () => AppState;
  session: Session;
  lens: () => Lens | null;
}

export function createView(deps: ViewDeps): View {
  const parts: Part[] = [
    createShell(deps.dispatch),
    createEvolveView(deps),
    createWatchView(deps),
    createCompareView(deps),
    createAtlasView(deps),
    createFilmStrip(deps),
  ];
  let prev: AppState | null = null;
  // The button last focused: when a render disables it (Start while the run goes on), the
  // focus goes to an enabled button of its own row (Pause, Stop), not to the page; when
  // none is enabled yet (Stop while the run stops), it waits for one, or for the button
  // itself to come back.
  let focused: HTMLElement | null = null;
  document.addEventListener('focusin', (e) => {
    focused = e.target instanceof HTMLElement ? e.target : null;
  });
  // The user moved the focus away (a click elsewhere): nothing to keep.
  document.addEventListener('focusout', (e) => {
    if (e.target === focused && !(focused instanceof HTMLButtonElement && focused.disabled)) focused = null;
  });
  const keepFocus = (): void => {
    const b = focused;
    if (!(b instanceof HTMLButtonElement)) return;
    const active = document.activeElement;
    if (active !== b && active !== document.body && active !== null) return;
    if (!b.disabled) {
      if (active !== b && b.isConnected) b.focus({ preventScroll: true });
      return;
    }
    const row = b.parentElement;
    const next = row ? [...row.querySelectorAll<HTMLButtonElement>(':scope > button')].find((x) => !x.disabled && !x.hidden) : undefined;
    next?.focus({ preventScroll: true });
  };
  return {
    render(state) {
      for (const p of parts) p.render(state, prev);
      keepFocus();
      prev = state;
    },
  };
}

/**
 * Latency of the page's answers to clicks: from the event's creation (its timeStamp, on
 * the same clock as performance.now()) to the end of its handlers, i.e. how long the
 * click waited for the main thread plus what the handlers took. Kept for tests and the
 * console (`__evomotion.inputLatencyMs`).
 */
export function watchInputLatency(target: Document, record: (ms: number, what: string) => void): void {
  // Registered on window in the bubbling phase: runs after every handler on the target.
  const w = target.defaultView ?? window;
  w.addEventListener('click', (e) => {
    const el = e.target instanceof Element ? e.target.closest('[id]') : null;
    record(performance.now() - e.timeStamp, el?.id ?? 'page');
  });
}
