/**
 * Wires the editing and sharing parts into the app: the Editor tab (rod and fitness
 * editors), opening a shared link (or the last state), and keeping the last state in
 * localStorage; and mounts the Share card (config/share-card.ts), the Gallery tab
 * (gallery/tab.ts) and the Watch view's PNG and WebM export (media/watch-export.ts),
 * which see the app's state through the functions given to them.
 *
 * It talks to the rest of the app only through its public actions (`catalog`,
 * `evolve-form`, `tab`, `notice`, `watch-*`) and the session's `watch`: an edited figure
 * or fitness becomes a "custom" entry of the catalogue that the Evolve form selects.
 *
 * main.ts calls {@link wireEditorAndSharing} once the app is ready and `render(state)` on every
 * state change.
 */
import { configFor, MAX_UI_BUDGET, type Catalog, type ConfigJson, type FigurePreset, type ProblemPreset } from '../app/catalog';
import { isActive } from '../app/evolve';
import { fitnessInWords } from '../app/format';
import type { Action, AppState } from '../app/state';
import type { CoreForCheck } from '../config/run';
import { parseFigure, parseFitness, parseSharedState, SCHEMA_VERSION, type Figure, type Fitness, type SharedState } from '../config/schema';
import { mountShareCard } from '../config/share-card';
import { hasSharePayload } from '../config/share';
import { checkLink, resolveStartup, saveLastState, type KeyValueStorage, type Notice } from '../config/startup';
import { mountGalleryTab } from '../gallery/tab';
import { mountWatchExport } from '../media/watch-export';
import type { Lens } from '../render/lens';
import type { Session } from '../ui/session';
import { h } from './dom';
import { mountFitnessEditor, type FitnessEditor } from './fitness-editor';
import { mountRodEditor, type RodEditor } from './rod-editor';
import { describeFitness } from './terms';
import { canonicalJson } from '../config/canonical';

/** Catalogue ids of the edited (or opened) figure and fitness. */
export const CUSTOM_FIGURE = 'custom-figure';
export const CUSTOM_PROBLEM = 'custom-fitness';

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

const byIdOrNull = <T extends HTMLElement>(id: string): T | null => document.getElementById(id) as T | null;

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
    deps.dispatch({
      type: 'notice',
      level: 'error',
      text: `The editor, gallery and share link could not be set up: ${error instanceof Error ? error.message : String(error)}`,
      at: Date.now(),
    });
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
        deps.dispatch({
          type: 'notice',
          level: 'error',
          text: `The editor, gallery or share link failed: ${error instanceof Error ? error.message : String(error)}`,
          at: Date.now(),
        });
      }
    },
  };
}

function wire(deps: EditorAndSharingDeps): EditorAndSharing {
  const { dispatch, getState, core } = deps;
  const storage = deps.storage === undefined ? safeLocalStorage() : deps.storage;
  const physicsVersion = core.physics_version();
  const notice = (level: 'info' | 'warn' | 'error', text: string): void => dispatch({ type: 'notice', level, text, at: Date.now() });

  // ----- the shared state of the app -----
  const catalog = (): Catalog | null => getState().catalog;

  /** The run when the form still describes it (then its best controller belongs to the link). */
  function matchingRun(state: AppState) {
    const run = state.evolve.run;
    const cat = state.catalog;
    if (!run || !cat) return null;
    const f = state.evolve.form;
    const c = run.choice;
    if (f.figure !== c.figure || f.problem !== c.problem || f.algorithm !== c.algorithm || f.seed !== c.seed || f.budget !== c.budget)
      return null;
    try {
      if (canonicalJson(configFor(cat, f.figure, f.problem)) !== canonicalJson(run.spec.config)) return null;
    } catch {
      return null;
    }
    return run;
  }

  function currentState(withGenome: boolean): SharedState | null {
    const state = getState();
    const cat = state.catalog;
    if (!cat) return null;
    const run = matchingRun(state);
    let draft: Record<string, unknown>;
    if (run) {
      draft = {
        v: SCHEMA_VERSION,
        physicsVersion,
        config: run.spec.config,
        algorithm: run.spec.algorithm,
        budget: run.spec.budget,
        seed: run.spec.seed,
      };
      if (withGenome && run.best && run.best.genome.length > 0) {
        draft.genome = Array.from(run.best.genome);
        draft.fitness = Number.isFinite(run.best.fitness) ? run.best.fitness : null;
      }
    } else {
      const f = state.evolve.form;
      let config: ConfigJson;
      try {
        config = configFor(cat, f.figure, f.problem);
      } catch {
        return null;
      }
      draft = { v: SCHEMA_VERSION, physicsVersion, config, algorithm: { preset: f.algorithm }, budget: f.budget, seed: f.seed };
      // No run of this configuration, but Watch replays a controller for it (one opened
      // from a link or the gallery): re-sharing keeps that controller.
      const watched = state.watch.source;
      if (withGenome && watched && watched.genome.length > 0 && canonicalJson(watched.config) === canonicalJson(config)) {
        draft.genome = Array.from(watched.genome);
        draft.fitness = Number.isFinite(watched.fitness) ? watched.fitness : null;
      }
    }
    const parsed = parseSharedState(draft);
    return parsed.ok ? parsed.value : null;
  }

  // ----- applying a shared state (link, gallery, last state) -----
  function open(shared: SharedState, how: string): void {
    const cat = catalog();
    if (!cat) return;
    const figure = shared.config.figure;
    const fitness = shared.config.fitness;
    const figurePreset = cat.figures.find((p) => p.id !== CUSTOM_FIGURE && canonicalJson(p.figure) === canonicalJson(figure));
    const problemPreset = cat.problems.find((p) => p.id !== CUSTOM_PROBLEM && canonicalJson(p.fitness) === canonicalJson(fitness));
    let next: Catalog = { ...cat, physics: { ...cat.physics, ...shared.config.physics } };
    if (!figurePreset) next = withCustomFigure(next, figure);
    if (!problemPreset) next = withCustomProblem(next, fitness);
    const patch: Partial<AppState['evolve']['form']> = {
      figure: figurePreset?.id ?? CUSTOM_FIGURE,
      problem: problemPreset?.id ?? CUSTOM_PROBLEM,
      seed: shared.seed,
      budget: shared.budget,
    };
    const algo = shared.algorithm;
    if ('preset' in algo) {
      const known = cat.algorithms.find((a) => a.name.toLowerCase() === algo.preset.toLowerCase());
      if (known) patch.algorithm = known.name;
      else
        notice(
          'warn',
          `The algorithm preset “${algo.preset}” is not known here; the Evolve form keeps ${getState().evolve.form.algorithm}.`,
        );
    } else {
      const same = cat.algorithms.find((a) => canonicalJson(a.spec) === canonicalJson(algo));
      if (same) patch.algorithm = same.name;
      else
        notice(
          'warn',
          `The link's algorithm (${algo.algorithm} with its own parameters) is not one of the presets the Evolve form offers; the form keeps ${getState().evolve.form.algorithm}. The CLI runs it as given.`,
        );
    }
    if (shared.budget > MAX_UI_BUDGET) {
      notice(
        'warn',
        `The link's budget of ${shared.budget.toLocaleString('en')} evaluations is more than a browser run allows (${MAX_UI_BUDGET.toLocaleString('en')}); lower it in the Evolve form, or run the link with the CLI.`,
      );
    }
    dispatch({ type: 'catalog', catalog: next });
    dispatch({ type: 'evolve-form', patch });
    shownFigure = null; // the editors follow the form at the next render
    if (shared.genome) {
      const config: ConfigJson = {
        figure: figure as unknown as Record<string, unknown>,
        physics: next.physics,
        fitness: fitness as unknown as Record<string, unknown>,
      };
      const genome = Float64Array.from(shared.genome);
      const replay = deps.session.watch(
        {
          origin: 'link',
          label: `${figure.name} · controller ${how}`,
          genome,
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
        if (trace) reportReplay(trace.fitness, shared.fitness, shared.physicsVersion);
      });
    }
  }

  /** Says whether the shared controller scores here as recorded. */
  function reportReplay(here: number, recorded: number | null | undefined, madeWith: number): void {
    lastReplay = { fitness: here, recorded: recorded ?? null };
    document.body.dataset.sharedFitness = String(here);
    if (recorded === undefined || recorded === null) {
      notice(
        'info',
        Number.isFinite(here)
          ? `The shared controller scores ${fitnessInWords(here)} here.`
          : 'The shared controller is invalid here (the physics refused the motion).',
      );
    } else if (Object.is(recorded, here)) {
      notice('info', `The shared controller scores ${fitnessInWords(here)} here — exactly as when it was shared.`);
    } else {
      notice(
        'warn',
        `The shared controller scores ${fitnessInWords(here)} here, but scored ${fitnessInWords(recorded)} when it was shared${madeWith !== physicsVersion ? ` (with physics version ${madeWith}; this app runs ${physicsVersion})` : ''}.`,
      );
    }
  }
  let lastReplay: { fitness: number; recorded: number | null } | null = null;

  function withCustomFigure(cat: Catalog, figure: Figure): Catalog {
    const entry: FigurePreset = {
      id: CUSTOM_FIGURE,
      name: figure.name ? `${figure.name} (edited)` : 'Edited figure',
      figure: structuredClone(figure) as unknown as Record<string, unknown>,
      rods: figure.rods.length,
    };
    const figures = cat.figures.some((f) => f.id === CUSTOM_FIGURE)
      ? cat.figures.map((f) => (f.id === CUSTOM_FIGURE ? entry : f))
      : [...cat.figures, entry];
    return { ...cat, figures };
  }

  function withCustomProblem(cat: Catalog, fitness: Fitness): Catalog {
    const entry: ProblemPreset = {
      id: CUSTOM_PROBLEM,
      name: 'Custom fitness',
      description: describeFitness(fitness),
      fitness: structuredClone(fitness) as unknown as Record<string, unknown>,
    };
    const problems = cat.problems.some((p) => p.id === CUSTOM_PROBLEM)
      ? cat.problems.map((p) => (p.id === CUSTOM_PROBLEM ? entry : p))
      : [...cat.problems, entry];
    return { ...cat, problems };
  }

  // ----- Editor tab -----
  const editorMount = byIdOrNull('editor-mount');
  let rodEditor: RodEditor | null = null;
  let fitnessEditor: FitnessEditor | null = null;
  /** The catalogue figure / fitness objects the editors show (to notice outside changes). */
  let shownFigure: unknown = null;
  let shownFitness: unknown = null;

  const formFigure = (state: AppState): Record<string, unknown> | null =>
    state.catalog?.figures.find((f) => f.id === state.evolve.form.figure)?.figure ?? null;
  const formFitness = (state: AppState): Record<string, unknown> | null =>
    state.catalog?.problems.find((p) => p.id === state.evolve.form.problem)?.fitness ?? null;

  if (editorMount) {
    const state = getState();
    const fig = parseFigure(formFigure(state));
    const fit = parseFitness(formFitness(state));
    if (fig.ok && fit.ok) {
      const rodCard = h(
        'section',
        { class: 'em-card-block' },
        h(
          'div',
          { class: 'card-head' },
          h('h2', { text: 'Figure' }),
          h('span', {
            class: 'muted small',
            text: 'Draw the rods; the drawing is the pose at t = 0. Valid edits go straight to the Evolve form.',
          }),
        ),
      );
      const fxCard = h(
        'section',
        { class: 'em-card-block' },
        h(
          'div',
          { class: 'card-head' },
          h('h2', { text: 'Fitness' }),
          h('span', { class: 'muted small', text: 'A weighted sum of terms, higher is better; the five problems are presets.' }),
        ),
      );
      editorMount.replaceChildren(rodCard, fxCard);
      rodEditor = mountRodEditor(rodCard, {
        figure: fig.value,
        validate: (json) => core.validate_figure(json),
        layout: (figure) => {
          const lens = deps.lens();
          const cat = catalog();
          if (!lens || !cat) return null;
          const facts = lens.facts({
            figure: figure as unknown as Record<string, unknown>,
            physics: cat.physics,
            fitness: formFitness(getState()) ?? { terms: [{ term: 'maxHeight', weight: 1 }] },
          });
          const { layout } = facts;
          return {
            genomeLen: facts.genomeLen,
            joints: layout.joints,
            senses: layout.senses,
            rules: layout.rules,
            signature: JSON.stringify([layout.ruleLen, layout.jointRods, layout.jointLimits]),
          };
        },
        onChange: (figure, check) => {
          if (!check.ok) return;
          const cat = catalog();
          if (!cat) return;
          const next = withCustomFigure(cat, figure);
          shownFigure = next.figures.find((f) => f.id === CUSTOM_FIGURE)!.figure;
          dispatch({ type: 'catalog', catalog: next });
          dispatch({ type: 'evolve-form', patch: { figure: CUSTOM_FIGURE } });
        },
      });
      fitnessEditor = mountFitnessEditor(fxCard, {
        fitness: fit.value,
        problems: (catalog()?.problems ?? []).filter((p) => p.id !== CUSTOM_PROBLEM),
        describe: (f) => {
          const lens = deps.lens();
          const state = getState();
          const figure = formFigure(state);
          if (!lens || !state.catalog || !figure) return describeFitness(f);
          return lens.facts({ figure, physics: state.catalog.physics, fitness: f as unknown as Record<string, unknown> }).fitnessText;
        },
        onChange: (f) => {
          const cat = catalog();
          if (!cat) return;
          const preset = cat.problems.find((p) => p.id !== CUSTOM_PROBLEM && canonicalJson(p.fitness) === canonicalJson(f));
          if (preset) {
            shownFitness = preset.fitness;
            dispatch({ type: 'evolve-form', patch: { problem: preset.id } });
            return;
          }
          const next = withCustomProblem(cat, f);
          shownFitness = next.problems.find((p) => p.id === CUSTOM_PROBLEM)!.fitness;
          dispatch({ type: 'catalog', catalog: next });
          dispatch({ type: 'evolve-form', patch: { problem: CUSTOM_PROBLEM } });
        },
      });
      shownFigure = formFigure(state);
      shownFitness = formFitness(state);
    }
  }

  // ----- share box (Evolve view) -----
  const shareBox = mountShareCard(() => currentState(true));

  // ----- gallery tab -----
  const gallery = mountGalleryTab({
    catalog,
    currentState,
    hasBest: () => !!matchingRun(getState())?.best,
    open,
    notice,
    dispatch,
    core,
  });

  // ----- PNG and WebM export (Watch view) -----
  const media = mountWatchExport({ getState, dispatch, notice });

  // ----- startup: the link, else the last state (a plain reload keeps the user's work) -----
  const startup = resolveStartup(deps.url ?? location.href, storage, core);
  const linkFailed = startup.notices.some((n) => n.level === 'error');
  if (startup.state && startup.source === 'link') {
    openLink(startup.state, startup.notices);
  } else {
    for (const n of startup.notices) if (n.level !== 'info') notice(levelOf(n), n.text);
    if (startup.state) open(startup.state, 'from your last session');
  }
  if (!deps.url) forgetLinkInAddressBar();

  /** Opens a checked link's state with its notices (its own "opened" one worded here). */
  function openLink(state: SharedState, notices: readonly Notice[]): void {
    for (const n of notices) if (n.level !== 'info') notice(levelOf(n), n.text);
    open(state, 'from the link');
    notice('info', state.genome ? 'Opened the configuration and controller from the link.' : 'Opened the configuration from the link.');
  }

  /**
   * Once a link is opened (or refused), the address bar drops it, so a later reload
   * restores the user's own last state instead of the old link over their edits.
   */
  function forgetLinkInAddressBar(): void {
    if (hasSharePayload(location.href)) history.replaceState(history.state, '', location.href.split('#')[0]);
  }

  // A link pasted into the address bar of an open tab changes only the fragment.
  window.addEventListener('hashchange', () => {
    if (!hasSharePayload(location.href)) return;
    const pasted = checkLink(location.href, core);
    forgetLinkInAddressBar();
    if ('problem' in pasted) notice('error', `${pasted.problem} Your current state is kept.`);
    else openLink(pasted.state, pasted.notices);
  });

  // Leaving during a run asks first (the run's progress lives only in this tab).
  window.addEventListener('beforeunload', (event) => {
    const s = getState();
    if (isActive(s.evolve.run) || s.compare.status === 'running' || s.compare.status === 'stopping') event.preventDefault();
  });
  document.body.dataset.linkStatus = startup.source === 'link' ? 'opened' : linkFailed ? 'refused' : 'none';

  // ----- every state change -----
  let saveTimer: ReturnType<typeof setTimeout> | null = null;
  let lastSaved = '';
  let prev: AppState | null = null;

  function render(state: AppState): void {
    // Progress ticks change `evolve` often; what is shared changes only with these.
    const run = state.evolve.run;
    const was = prev?.evolve.run;
    const changed =
      !prev ||
      state.catalog !== prev.catalog ||
      state.evolve.form !== prev.evolve.form ||
      run?.id !== was?.id ||
      run?.status !== was?.status ||
      run?.best !== was?.best ||
      state.watch.source !== prev.watch.source;
    if (changed) {
      shareBox?.update();
      gallery?.update();
      followForm(state);
      scheduleSave();
    }
    media?.render(state);
    if (state.tab === 'editor' && prev?.tab !== 'editor') rodEditor?.refresh();
    // Other views save to the gallery too (the Atlas view's cells): show what is there now.
    if (state.tab === 'gallery' && prev?.tab !== 'gallery') void gallery?.refresh();
    prev = state;
  }

  /** When the Evolve form picks another figure or problem, the editors show it. */
  function followForm(state: AppState): void {
    const figure = formFigure(state);
    if (rodEditor && figure && figure !== shownFigure) {
      shownFigure = figure;
      const parsed = parseFigure(figure);
      if (parsed.ok) rodEditor.setFigure(parsed.value);
    }
    const fitness = formFitness(state);
    if (fitnessEditor && fitness && fitness !== shownFitness) {
      shownFitness = fitness;
      const parsed = parseFitness(fitness);
      if (parsed.ok) fitnessEditor.setFitness(parsed.value);
    }
  }

  function scheduleSave(): void {
    if (saveTimer) clearTimeout(saveTimer);
    saveTimer = setTimeout(() => {
      saveTimer = null;
      const s = currentState(false);
      if (!s) return;
      const key = JSON.stringify(s);
      if (key !== lastSaved && saveLastState(storage, s)) lastSaved = key;
    }, 400);
  }

  render(getState());
  (window as unknown as { __evomotionShare?: unknown }).__evomotionShare = {
    link: () => shareBox?.link() ?? null,
    state: (withGenome = true) => currentState(withGenome),
    lastReplay: () => lastReplay,
    editor: rodEditor,
  };
  return { render, open, currentState };
}

function levelOf(n: Notice): 'info' | 'warn' | 'error' {
  return n.level === 'warning' ? 'warn' : n.level;
}

function safeLocalStorage(): KeyValueStorage | null {
  try {
    const s = globalThis.localStorage;
    return s ?? null;
  } catch {
    return null;
  }
}
