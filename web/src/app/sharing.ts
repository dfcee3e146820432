/**
 * Sharing in the app state. Opening a shared state (a link, a gallery entry, the last
 * state): the catalogue takes its physics, and its figure and fitness as custom entries
 * unless they are presets; the Evolve form takes its choice. What became of the page's
 * link at startup, and how an opened controller scores here. And the other way: the app's
 * state now, as a link carries it. Pure.
 */
import { canonicalJson } from '../config/canonical';
import { parseSharedState, SCHEMA_VERSION, type SharedState } from '../config/schema';
import { configFor, MAX_UI_BUDGET, type Catalog, type ConfigJson } from './catalog';
import { CUSTOM_FIGURE, CUSTOM_PROBLEM, figurePresetOf, problemPresetOf, withCustomFigure, withCustomProblem } from './editor';
import type { EvolveForm, EvolveRun } from './evolve';
import { fitnessInWords } from './format';
import type { AppState, Notice } from './state';

export interface ShareState {
  /** What became of a link in the page's address at startup. */
  link: 'none' | 'opened' | 'refused';
  /** The fitness the last opened controller scores here, and the one it was shared with. */
  replay: { fitness: number; recorded: number | null } | null;
}

export const initialShare: ShareState = { link: 'none', replay: null };

export type ShareAction =
  /** Opens a checked shared state's configuration and choice (its controller is replayed apart). */
  | { type: 'share-open'; shared: SharedState; at: number }
  | { type: 'share-link'; link: ShareState['link'] }
  /** The replay of an opened controller gave `fitness` here; it was shared with `recorded`, made with physics `madeWith`. */
  | { type: 'share-replayed'; fitness: number; recorded: number | null; madeWith: number; at: number; from?: ReplayedFrom };

/** Where an opened controller came from: a link someone shared, or the user's own gallery. */
export type ReplayedFrom = 'link' | 'gallery';

export interface Opening {
  catalog: Catalog;
  form: EvolveForm;
  /** What of the shared state the form cannot take. */
  warnings: string[];
}

/** What opening `shared` makes of the catalogue and the Evolve form. */
export function opening(catalog: Catalog, form: EvolveForm, shared: SharedState): Opening {
  const { figure, fitness } = shared.config;
  const figurePreset = figurePresetOf(catalog, figure);
  const problemPreset = problemPresetOf(catalog, fitness);
  let next: Catalog = { ...catalog, physics: { ...catalog.physics, ...shared.config.physics } };
  if (!figurePreset) next = withCustomFigure(next, figure);
  if (!problemPreset) next = withCustomProblem(next, fitness);
  const patch: Partial<EvolveForm> = {
    figure: figurePreset?.id ?? CUSTOM_FIGURE,
    problem: problemPreset?.id ?? CUSTOM_PROBLEM,
    seed: shared.seed,
    budget: shared.budget,
  };
  const warnings: string[] = [];
  const algo = shared.algorithm;
  if ('preset' in algo) {
    const known = catalog.algorithms.find((a) => a.name.toLowerCase() === algo.preset.toLowerCase());
    if (known) patch.algorithm = known.name;
    else warnings.push(`The algorithm preset “${algo.preset}” is not known here; the Evolve form keeps ${form.algorithm}.`);
  } else {
    const same = catalog.algorithms.find((a) => canonicalJson(a.spec) === canonicalJson(algo));
    if (same) patch.algorithm = same.name;
    else
      warnings.push(
        `The link's algorithm (${algo.algorithm} with its own parameters) is not one of the presets the Evolve form offers; the form keeps ${form.algorithm}. The CLI runs it as given.`,
      );
  }
  if (shared.budget > MAX_UI_BUDGET) {
    warnings.push(
      `The link's budget of ${shared.budget.toLocaleString('en')} evaluations is more than a browser run allows (${MAX_UI_BUDGET.toLocaleString('en')}); lower it in the Evolve form, or run the link with the CLI.`,
    );
  }
  return { catalog: next, form: { ...form, ...patch }, warnings };
}

/** Says whether a shared controller scores `here` as `recorded` (physics `madeWith`; this app runs `physicsVersion`). */
export function replayNotice(
  here: number,
  recorded: number | null,
  madeWith: number,
  physicsVersion: number,
  from: ReplayedFrom = 'link',
): { level: Notice['level']; text: string } {
  const what = from === 'gallery' ? 'The saved controller' : 'The shared controller';
  const when = from === 'gallery' ? 'when it was saved' : 'when it was shared';
  if (recorded === null) {
    return {
      level: 'info',
      text: Number.isFinite(here)
        ? `${what} scores ${fitnessInWords(here)} here.`
        : `${what} is invalid here (the physics refused the motion).`,
    };
  }
  if (Object.is(recorded, here)) {
    return { level: 'info', text: `${what} scores ${fitnessInWords(here)} here — exactly as ${when}.` };
  }
  const versions = madeWith !== physicsVersion ? ` (with physics version ${madeWith}; this app runs ${physicsVersion})` : '';
  return {
    level: 'warn',
    text: `${what} scores ${fitnessInWords(here)} here, but scored ${fitnessInWords(recorded)} ${when}${versions}.`,
  };
}

/** The run when the Evolve form still describes it (then its best controller belongs to the link). */
export function matchingRun(state: AppState): EvolveRun | null {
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

/**
 * The app's state as a link carries it: the matching run's specification (with its best
 * controller if `withGenome`), else the Evolve form's (with the controller Watch replays
 * for that configuration, if any); null before the core and the catalogue are known.
 */
export function sharedStateOf(state: AppState, withGenome: boolean): SharedState | null {
  const cat = state.catalog;
  if (!cat || !state.core) return null;
  const physicsVersion = state.core.physicsVersion;
  const run = matchingRun(state);
  // The app's configuration is the core's; the schema's is stricter (a direction of exactly ±1), so it checks the draft.
  let draft: Omit<SharedState, 'config'> & { config: ConfigJson };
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

/**
 * True when what a link carries may have changed from `prev` to `state` (progress ticks
 * change `evolve` often; the shared state changes only with these).
 */
export function sharedPartsChanged(prev: AppState, state: AppState): boolean {
  const run = state.evolve.run;
  const was = prev.evolve.run;
  return (
    state.catalog !== prev.catalog ||
    state.core !== prev.core ||
    state.evolve.form !== prev.evolve.form ||
    run?.id !== was?.id ||
    run?.status !== was?.status ||
    run?.best !== was?.best ||
    state.watch.source !== prev.watch.source
  );
}
