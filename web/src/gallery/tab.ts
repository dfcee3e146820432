/**
 * The Gallery tab: saved figures and controllers of the app's current state, opened back
 * through the same checks as a link.
 */
import { matchingRun, sharedStateOf } from '../app/sharing';
import { noticeAction, type Action, type AppState } from '../app/state';
import { canonicalJson } from '../config/canonical';
import { checkWithCore, type CoreForCheck } from '../config/run';
import type { SharedState } from '../config/schema';
import { mountGallery, type GalleryView } from './gallery-view';
import type { GalleryDraft, GalleryEntry } from './store';
import { figureThumbnail } from './thumbnail';
import type { ConfigJson } from '../app/catalog';
import type { ExportSubject } from '../export/panel';
import type { Lens } from '../render/lens';
import { PAGE_TRACE_STEPS } from '../ui/traces';

export interface GalleryTabDeps {
  getState(): AppState;
  dispatch(action: Action): void;
  /** Opens a saved state as a link would be opened. */
  open(state: SharedState, how: string): void;
  core: CoreForCheck;
  /** The page's core, for the traces that exports start from. */
  lens?(): Lens | null;
}

/** The motion of a saved controller, for the export form (or why there is none). */
function exportSubjectOf(deps: GalleryTabDeps, entry: GalleryEntry): ExportSubject | string {
  const lens = deps.lens?.();
  const physics = deps.getState().catalog?.physics;
  if (!lens || !physics) return 'The core is not ready yet.';
  if (!entry.state.genome) return 'A saved figure has no motion; save a controller to export one.';
  const { figure, fitness } = entry.state.config;
  const config: ConfigJson = { figure, physics, fitness };
  const facts = lens.factsOrNull(config);
  if (!facts) return 'The core refuses this entry’s configuration.';
  if (facts.steps > PAGE_TRACE_STEPS) return 'This motion is too long to compute here: open it in Watch and export it from there.';
  try {
    return { trace: lens.trace(config, Float64Array.from(entry.state.genome)), figure, title: entry.name };
  } catch (error) {
    return `The motion could not be computed: ${error instanceof Error ? error.message : String(error)}`;
  }
}

/** Mounts the gallery into `#gallery-mount`; null when the page has none. */
export function mountGalleryTab(deps: GalleryTabDeps): GalleryView | null {
  const mount = document.getElementById('gallery-mount');
  if (!mount) return null;
  mount.replaceChildren();
  const { getState, dispatch } = deps;
  const currentState = (withGenome: boolean): SharedState | null => sharedStateOf(getState(), withGenome);
  const draftFor = (kind: 'figure' | 'controller'): GalleryDraft | null => {
    const state = currentState(kind === 'controller');
    if (!state || (kind === 'controller' && !state.genome)) return null;
    const fig = state.config.figure;
    const problem =
      getState().catalog?.problems.find((p) => canonicalJson(p.fitness) === canonicalJson(state.config.fitness))?.name ?? 'custom fitness';
    const algo = 'preset' in state.algorithm ? state.algorithm.preset : state.algorithm.algorithm;
    const name = kind === 'figure' ? fig.name : `${fig.name} · ${problem} · ${algo} seed ${state.seed}`;
    return {
      kind,
      name: name.slice(0, 80).replace(/[<>]/g, ''),
      state: kind === 'figure' ? { ...state, genome: undefined, fitness: undefined } : state,
      fitness: kind === 'controller' ? (state.fitness ?? null) : null,
      thumbnail: figureThumbnail(fig),
    };
  };
  return mountGallery(mount, {
    onOpen: (entry: GalleryEntry) => {
      const checked = checkWithCore(entry.state, deps.core);
      if (!checked.ok) {
        dispatch(noticeAction('error', `“${entry.name}” cannot be opened: ${checked.error}.`));
        return;
      }
      deps.open(entry.state, 'from the gallery');
      dispatch(noticeAction('info', `Opened “${entry.name}” from the gallery.`));
      if (!entry.state.genome) dispatch({ type: 'tab', tab: 'evolve' });
    },
    exportOf: (entry) => exportSubjectOf(deps, entry),
    source: {
      figure: () => draftFor('figure'),
      controller: () => draftFor('controller'),
      available: () => ({ figure: currentState(false) !== null, controller: !!matchingRun(getState())?.best }),
    },
  });
}
