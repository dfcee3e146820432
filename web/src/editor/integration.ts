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
import { askBeforeLeavingARun, pageStorage, saveLastStateOnChange } from '../config/persist';
import type { CoreForCheck } from '../config/run';
import type { SharedState } from '../config/schema';
import { mountShareCard } from '../config/share-card';
import type { KeyValueStorage } from '../config/startup';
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

function wire(deps: EditorAndSharingDeps): EditorAndSharing {
  const { getState, dispatch, core } = deps;
  const storage = deps.storage === undefined ? pageStorage() : deps.storage;
  const opener: OpenDeps = { getState, dispatch, session: deps.session, core };
  const open = (state: SharedState, how: string): void => openShared(opener, state, how);
  const currentState = (withGenome: boolean): SharedState | null => sharedStateOf(getState(), withGenome);

  const editorTab = mountEditorTab({ getState, dispatch, lens: deps.lens, validateFigure: (json) => core.validate_figure(json) });
  const shareCard = mountShareCard(getState);
  const gallery = mountGalleryTab({ getState, dispatch, open, core, lens: deps.lens });
  const media = mountWatchExport({ getState, dispatch });
  const saver = saveLastStateOnChange(getState, storage);

  openAtStartup({ ...opener, storage, url: deps.url });
  openPastedLinks(opener);
  askBeforeLeavingARun(getState);

  let prev: AppState | null = null;
  function render(state: AppState): void {
    if (!prev || sharedPartsChanged(prev, state)) {
      shareCard?.update();
      gallery?.update();
      saver.changed();
    }
    editorTab?.render(state);
    media?.render(state);
    // Other views save to the gallery too (the Atlas view's cells): show what is there now.
    if (state.tab === 'gallery' && prev?.tab !== 'gallery') void gallery?.refresh();
    if (state.share !== prev?.share) {
      document.body.dataset.linkStatus = state.share.link;
      if (state.share.replay) document.body.dataset.sharedFitness = String(state.share.replay.fitness);
    }
    prev = state;
  }

  render(getState());
  (window as unknown as { __evomotionShare?: unknown }).__evomotionShare = {
    link: () => shareCard?.link() ?? null,
    state: (withGenome = true) => currentState(withGenome),
    lastReplay: () => getState().share.replay,
    editor: editorTab?.rodEditor ?? null,
  };
  return { render, open, currentState };
}
