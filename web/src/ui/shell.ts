/**
 * The page around the views: tabs, notices, the engine status (workers, physics version,
 * the self-test fitness) and the failure card.
 */
import { describeFailure } from '../app/errors';
import { readyCount, TABS, type Action, type AppState, type Tab } from '../app/state';
import { byId, h, setAttr, setText } from './dom';

/** Shortest text that reads back as the same number (what the golden files hold). */
export const exactNumber = (v: number): string => String(v);

export interface Part {
  render(state: AppState, prev: AppState | null): void;
}

export function createShell(dispatch: (a: Action) => void): Part {
  const tabs = TABS.map((t) => ({ tab: t, button: byId(`tab-${t}`), view: byId(`view-${t}`) }));
  for (const { tab, button } of tabs) button.addEventListener('click', () => dispatch({ type: 'tab', tab }));
  // The WAI-ARIA tabs pattern: arrow keys move to the next or previous tab (wrapping),
  // Home and End to the first and last; the tab gets the focus and opens.
  byId('tab-evolve').parentElement!.addEventListener('keydown', (e) => {
    const i = tabs.findIndex((t) => t.button === document.activeElement);
    if (i < 0) return;
    const n = tabs.length;
    const to =
      e.key === 'ArrowRight' || e.key === 'ArrowDown'
        ? (i + 1) % n
        : e.key === 'ArrowLeft' || e.key === 'ArrowUp'
          ? (i + n - 1) % n
          : e.key === 'Home'
            ? 0
            : e.key === 'End'
              ? n - 1
              : -1;
    if (to < 0) return;
    e.preventDefault();
    const next = tabs[to]!;
    next.button.focus();
    dispatch({ type: 'tab', tab: next.tab as Tab });
  });

  const status = byId('status');
  const notices = byId('notices');
  const error = byId('error');

  return {
    render(state, prev) {
      if (state.tab !== prev?.tab) {
        for (const { tab, button, view } of tabs) {
          const on = tab === state.tab;
          setAttr(button, 'aria-selected', String(on));
          button.tabIndex = on ? 0 : -1;
          view.hidden = !on;
        }
        document.body.dataset.tab = state.tab;
        // Each view opens at its top (not at the scroll position of the one before).
        if (prev) window.scrollTo({ top: 0, left: 0 });
      }

      // Engine status (the foundation's checks read these attributes).
      const ready = readyCount(state);
      status.dataset.phase = state.phase;
      status.dataset.workersStarted = String(state.poolSize);
      status.dataset.workersReady = String(ready);
      setText(byId('phase-pill'), state.phase);
      setText(byId('workers-ready'), state.poolSize ? `${ready} / ${state.poolSize}` : '—');
      if (state.workers !== prev?.workers || state.poolSize !== prev?.poolSize) {
        const dots = (id: string): void =>
          byId(id).replaceChildren(
            ...Array.from({ length: state.poolSize }, (_, i) => {
              const s = state.workers[i]?.state ?? 'starting';
              return h('span', { class: `dot ${s}`, title: `worker ${i + 1}: ${s}` });
            }),
          );
        dots('worker-dots');
        dots('chip-dots');
      }
      const chip =
        state.phase === 'failed'
          ? 'engine stopped'
          : state.poolSize
            ? `${ready}/${state.poolSize} workers${state.replacedWorkers ? ` · ${state.replacedWorkers} replaced` : ''}`
            : 'starting…';
      setText(byId('chip-text'), chip);
      byId('engine-chip').dataset.phase = state.phase;

      if (state.core) {
        setText(byId('physics-version'), String(state.core.physicsVersion));
        setText(byId('physics-badge'), `physics v${state.core.physicsVersion}`);
        setText(byId('genome-len'), `${state.core.genomeLen} genes`);
        status.dataset.physicsVersion = String(state.core.physicsVersion);
      }
      if (state.figure) {
        const rods = state.figure.rods.length / 2;
        const nodes = state.figure.nodes.length / 2;
        setText(byId('figure-facts'), `${rods} rods, ${nodes} nodes`);
      }
      const fitness = byId('fitness');
      if (state.evaluation && state.evaluation !== prev?.evaluation) {
        const e = state.evaluation;
        fitness.textContent = Number.isFinite(e.fitness) ? e.fitness.toFixed(4) : String(e.fitness);
        fitness.dataset.value = exactNumber(e.fitness);
        fitness.title = exactNumber(e.fitness);
        status.dataset.fitness = exactNumber(e.fitness);
        setText(
          byId('fitness-note'),
          e.valid
            ? `valid simulation in a worker · ${e.terms.length} fitness term${e.terms.length === 1 ? '' : 's'}`
            : `invalid simulation (reason code ${e.reasonCode})`,
        );
      }

      if (state.notices !== prev?.notices) {
        notices.replaceChildren(
          ...state.notices.map((n) => {
            const close = h('button', { class: 'notice-close', 'aria-label': 'Dismiss', type: 'button' }, '×');
            close.addEventListener('click', () => dispatch({ type: 'dismiss-notice', id: n.id }));
            return h('div', { class: `notice ${n.level}`, role: n.level === 'error' ? 'alert' : 'status' }, h('span', {}, n.text), close);
          }),
        );
      }

      if (state.failure) {
        const msg = describeFailure(state.failure);
        setText(byId('error-title'), msg.title);
        setText(byId('error-detail'), msg.detail);
        if (state.failure !== prev?.failure) {
          byId('error-hints').replaceChildren(
            ...msg.hints.map((hint) => {
              // `text in backticks` is shown as code.
              const li = document.createElement('li');
              hint.split('`').forEach((part, i) => {
                if (i % 2 === 0) li.append(part);
                else li.append(Object.assign(document.createElement('code'), { textContent: part }));
              });
              return li;
            }),
          );
        }
        error.dataset.stage = state.failure.stage;
        error.hidden = false;
      } else {
        error.hidden = true;
      }
    },
  };
}
