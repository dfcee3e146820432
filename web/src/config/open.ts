/**
 * Opening a shared state in the running app: the page's link at startup (else the user's
 * last state), a link pasted into the address bar of the open tab, a gallery entry. Each
 * is checked first; a bad one becomes a notice and the state stays. The configuration
 * goes into the app state (`share-open`); a controller is replayed in Watch and its
 * fitness here reported (`share-replayed`).
 */
import type { ConfigJson } from '../app/catalog';
import { noticeAction, type Action, type AppState, type Notice } from '../app/state';
import type { Session } from '../ui/session';
import type { CoreForCheck } from './run';
import type { SharedState } from './schema';
import { hasSharePayload } from './share';
import { checkLink, resolveStartup, type KeyValueStorage, type Notice as CheckNotice } from './startup';

export interface OpenDeps {
  getState(): AppState;
  dispatch(action: Action): void;
  session: Pick<Session, 'watch'>;
  core: CoreForCheck;
}

/** Opens a checked shared state; `how` ends the replay's title ("from the link"). */
export function openShared(deps: OpenDeps, shared: SharedState, how: string): void {
  const { getState, dispatch } = deps;
  dispatch({ type: 'share-open', shared, at: Date.now() });
  const catalog = getState().catalog;
  if (!shared.genome || !catalog) return;
  const { figure, fitness } = shared.config;
  const config: ConfigJson = { figure, physics: catalog.physics, fitness };
  const replay = deps.session.watch(
    {
      origin: 'link',
      label: `${figure.name} · controller ${how}`,
      genome: Float64Array.from(shared.genome),
      config,
      fitness: shared.fitness ?? Number.NaN,
      noTouch: figure.noTouch ?? [],
    },
    true,
  );
  dispatch({ type: 'tab', tab: 'watch' });
  // The replay is the evaluation: its fitness is what the controller scores here (a long
  // one is computed off the page, so this may come later, or not at all if cancelled).
  void replay.then((trace) => {
    if (trace)
      dispatch({
        type: 'share-replayed',
        fitness: trace.fitness,
        recorded: shared.fitness ?? null,
        madeWith: shared.physicsVersion,
        at: Date.now(),
        from: how === 'from the gallery' ? 'gallery' : 'link',
      });
  });
}

/**
 * At startup: opens the link in `url` (default: the page's), else the last state in
 * `storage` (a plain reload keeps the user's work); says what became of the link.
 */
export function openAtStartup(deps: OpenDeps & { storage: KeyValueStorage | null; url?: string }): void {
  const startup = resolveStartup(deps.url ?? location.href, deps.storage, deps.core);
  if (startup.state && startup.source === 'link') {
    openLink(deps, startup.state, startup.notices);
  } else {
    showNotices(deps, startup.notices);
    if (startup.state) openShared(deps, startup.state, 'from your last session');
  }
  if (!deps.url) forgetLinkInAddressBar();
  const refused = startup.notices.some((n) => n.level === 'error');
  deps.dispatch({ type: 'share-link', link: startup.source === 'link' ? 'opened' : refused ? 'refused' : 'none' });
}

/** Opens a link pasted into the address bar of the open tab (only its fragment changes). */
export function openPastedLinks(deps: OpenDeps): void {
  window.addEventListener('hashchange', () => {
    if (!hasSharePayload(location.href)) return;
    const pasted = checkLink(location.href, deps.core);
    forgetLinkInAddressBar();
    if ('problem' in pasted) deps.dispatch(noticeAction('error', `${pasted.problem} Your current state is kept.`));
    else openLink(deps, pasted.state, pasted.notices);
  });
}

/** Opens a checked link's state with its notices (its own "opened" one worded here). */
function openLink(deps: OpenDeps, state: SharedState, notices: readonly CheckNotice[]): void {
  showNotices(deps, notices);
  openShared(deps, state, 'from the link');
  deps.dispatch(
    noticeAction(
      'info',
      state.genome ? 'Opened the configuration and controller from the link.' : 'Opened the configuration from the link.',
    ),
  );
}

/** The check's warnings and errors (its "opened" info is worded by the caller). */
function showNotices(deps: OpenDeps, notices: readonly CheckNotice[]): void {
  for (const n of notices) if (n.level !== 'info') deps.dispatch(noticeAction(levelOf(n), n.text));
}

const levelOf = (n: CheckNotice): Notice['level'] => (n.level === 'warning' ? 'warn' : n.level);

/**
 * Once a link is opened (or refused), the address bar drops it, so a later reload
 * restores the user's own last state instead of the old link over their edits.
 */
function forgetLinkInAddressBar(): void {
  if (hasSharePayload(location.href)) history.replaceState(history.state, '', location.href.split('#')[0]);
}
