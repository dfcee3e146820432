/**
 * Wires the editing and sharing parts into the app: the Editor tab (editor/tab.ts), the
 * Share card (config/share-card.ts), the Gallery tab (gallery/tab.ts), the Watch view's
 * PNG and WebM export (media/watch-export.ts); opening a shared link or the last state
 * (config/open.ts) and saving the last state (config/persist.ts). Their state is the app's
 * (`state.editor`, `state.share`); this file only mounts them and passes state changes on.
 *
 * main.ts calls {@link wireEditorAndSharing} once the app is ready and `render(state)` on every
 * state change.
 */
import { sharedPartsChanged, sharedStateOf } from '../app/sharing';
import { noticeAction, type Action, type AppState } from '../app/state';
import { openAtStartup, openPastedLinks, openShared, type OpenDeps } from '../config/open';
import { mountKeeper, openResultsDb, type Keeper } from '../config/keep';
import { askBeforeLeavingARun, pageStorage, saveLastStateOnChange } from '../config/persist';
import type { CoreForCheck } from '../config/run';
import type { SharedState } from '../config/schema';
import { mountShareCard } from '../config/share-card';
import type { KeyValueStorage } from '../config/startup';
import { newTabId, openTabChannel, tabIdOf, tabStorage, type TabMessage, type TabStorage } from '../config/tabs';
import { mountGalleryTab } from '../gallery/tab';
import { mountWatchExport } from '../media/watch-export';
import { errorMessage } from '../wasm/core';
import type { Lens } from '../render/lens';
import type { Session } from '../ui/session';
import { mountEditorTab } from './tab';

/** The WASM module's parts used here (the real module has them all). */
export interface EditorAndSharingCore extends CoreForCheck {
  validate_figure(json: string): string;
  Core: new (configJson: string) => { genome_len(): number; evaluate(genome: Float64Array): Float64Array; free(): void };
}

export interface EditorAndSharingDeps {
  getState(): AppState;
  dispatch(action: Action): void;
  session: Session;
  lens(): Lens | null;
  core: EditorAndSharingCore;
  storage?: KeyValueStorage | null;
  /** This tab's own storage (default: the page's localStorage and sessionStorage, by tab). */
  tabStorage?: TabStorage | null;
  /** The page's URL (default: location.href). */
  url?: string;
}

export interface EditorAndSharing {
  render(state: AppState): void;
  /** Opens a shared state as a link would (tests, the gallery). */
  open(state: SharedState, how: string): void;
  currentState(withGenome: boolean): SharedState | null;
}

const messageOf = (error: unknown): string => errorMessage(error);

/**
 * Never lets a failure here break the rest of the app: a problem while wiring or
 * rendering becomes a notice, and the other views go on.
 */
export function wireEditorAndSharing(deps: EditorAndSharingDeps): EditorAndSharing {
  let inner: EditorAndSharing;
  try {
    inner = wire(deps);
  } catch (error) {
    console.error('EvoMotion: the editor, gallery and share link could not be set up:', error);
    deps.dispatch(noticeAction('error', `The editor, gallery and share link could not be set up: ${messageOf(error)}`));
    return { render() {}, open() {}, currentState: () => null };
  }
  let reported = false;
  return {
    ...inner,
    render(state) {
      try {
        inner.render(state);
      } catch (error) {
        if (reported) return;
        reported = true;
        console.error('EvoMotion: the editor, gallery or share link failed:', error);
        deps.dispatch(noticeAction('error', `The editor, gallery or share link failed: ${messageOf(error)}`));
      }
    },
  };
}

/** The page's sessionStorage, or null where it is disabled. */
function sessionStore(): KeyValueStorage | null {
  try {
    return globalThis.sessionStorage ?? null;
  } catch {
    return null;
  }
}

function wire(deps: EditorAndSharingDeps): EditorAndSharing {
  const { getState, dispatch, core } = deps;
  const local = pageStorage();
  const tabs =
    deps.tabStorage !== undefined ? deps.tabStorage : local ? tabStorage(local, sessionStore(), tabIdOf(sessionStore()).id) : null;
  const storage = deps.storage === undefined ? tabs : deps.storage;
  const opener: OpenDeps = { getState, dispatch, session: deps.session, core };
  const open = (state: SharedState, how: string): void => openShared(opener, state, how);
  const currentState = (withGenome: boolean): SharedState | null => sharedStateOf(getState(), withGenome);

  let keeper: Keeper | null = null;
  const editorTab = mountEditorTab({
    getState,
    dispatch,
    lens: deps.lens,
    validateFigure: (json) => core.validate_figure(json),
    onHistory: () => keeper?.editorChanged(),
  });
  const shareCard = mountShareCard(getState);
  const gallery = mountGalleryTab({ getState, dispatch, open, core, lens: deps.lens });
  const media = mountWatchExport({ getState, dispatch });
  const saver = saveLastStateOnChange(getState, storage);

  openAtStartup({ ...opener, storage, url: deps.url });
  openPastedLinks(opener);
  askBeforeLeavingARun(getState);

  // Other tabs: each keeps its own work; the gallery list follows their saves, and the
  // user hears once that another tab is open.
  let toldOfOthers = false;
  const channel = openTabChannel((m: TabMessage) => {
    if (!tabs) return;
    if (m.kind === 'gallery') void gallery?.refresh();
    else if (m.kind === 'hello' && m.from === tabs.tabId) channel?.post({ kind: 'taken', from: tabs.tabId, id: m.from });
    else if (m.kind === 'taken' && m.id === tabs.tabId && m.from === tabs.tabId) tabs.rename(newTabId());
    else if (m.kind === 'saved' && m.from !== tabs.tabId && !toldOfOthers) {
      toldOfOthers = true;
      dispatch(
        noticeAction(
          'info',
          'EvoMotion is open in another tab too. Each tab keeps its own work, so neither overwrites the other; a new tab starts from whatever was saved last.',
        ),
      );
    }
  });
  // A duplicated tab starts with its original's id: asking first gives it one of its own.
  if (tabs) channel?.post({ kind: 'hello', from: tabs.tabId });
  keeper = mountKeeper(
    {
      getState,
      dispatch,
      storage: tabs,
      editor: editorTab ? { saved: () => editorTab.rodEditor.savedHistory(), restore: (h) => editorTab.rodEditor.restoreHistory(h) } : null,
      watch: (source) => void deps.session.watch(source, false),
      onSaved: (what) => tabs && channel?.post({ kind: 'saved', from: tabs.tabId, what }),
    },
    openResultsDb(),
  );

  let prev: AppState | null = null;
  function render(state: AppState): void {
    if (!prev || sharedPartsChanged(prev, state)) {
      shareCard?.update();
      gallery?.update();
      saver.changed();
    }
    editorTab?.render(state);
    media?.render(state);
    keeper?.render(state);
    // Other views save to the gallery too (the Atlas view's cells): show what is there now.
    if (state.tab === 'gallery' && prev?.tab !== 'gallery') void gallery?.refresh();
    if (state.share !== prev?.share) {
      document.body.dataset.linkStatus = state.share.link;
      if (state.share.replay) document.body.dataset.sharedFitness = String(state.share.replay.fitness);
    }
    prev = state;
  }

  render(getState());
  void keeper.restore();
  (window as unknown as { __evomotionShare?: unknown }).__evomotionShare = {
    link: () => shareCard?.link() ?? null,
    state: (withGenome = true) => currentState(withGenome),
    lastReplay: () => getState().share.replay,
    editor: editorTab?.rodEditor ?? null,
    keep: () => keeper?.status() ?? null,
    tabId: () => tabs?.tabId ?? null,
  };
  return { render, open, currentState };
}
