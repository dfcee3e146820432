/**
 * The Editor tab: the rod editor and the fitness editor on the app state's edited figure
 * and fitness (`state.editor`). Every edit is dispatched (`editor-figure`,
 * `editor-fitness`); a figure or fitness chosen elsewhere (the Evolve form, a link) is
 * shown afresh.
 */
import { CUSTOM_PROBLEM, figureOf, fitnessOf, type EditedFigure, type EditedFitness } from '../app/editor';
import type { Action, AppState, Tab } from '../app/state';
import { parseFigure, parseFitness, type Figure, type Fitness } from '../config/schema';
import type { Lens } from '../render/lens';
import { h } from './dom';
import { mountFitnessEditor, type FitnessEditor } from './fitness-editor';
import { mountPhysicsEditor } from './physics-editor';
import { mountRodEditor, type LayoutInfo, type RodEditor } from './rod-editor';
import { describeFitness } from './terms';

export interface EditorTabDeps {
  getState(): AppState;
  dispatch(action: Action): void;
  lens(): Lens | null;
  /** The core's `validate_figure`. */
  validateFigure(json: string): string;
  /** After every change of the drawing or its undo history. */
  onHistory?(): void;
}

export interface EditorTab {
  readonly rodEditor: RodEditor;
  /** Call on every state change. */
  render(state: AppState): void;
}

/** A titled block of the tab. */
const card = (title: string, hint: string): HTMLElement =>
  h(
    'section',
    { class: 'em-card-block' },
    h('div', { class: 'card-head' }, h('h2', { text: title }), h('span', { class: 'muted small', text: hint })),
  );

/** The controller layout the core gives `figure` with the form's physics and fitness. */
function layoutOf(lens: Lens | null, state: AppState, figure: Figure): LayoutInfo | null {
  if (!lens || !state.catalog) return null;
  const facts = lens.facts({
    figure,
    physics: state.catalog.physics,
    fitness: fitnessOf(state.catalog, state.evolve.form.problem) ?? { terms: [{ term: 'maxHeight', weight: 1 }] },
  });
  const { layout } = facts;
  return {
    genomeLen: facts.genomeLen,
    joints: layout.joints,
    senses: layout.senses,
    rules: layout.rules,
    signature: JSON.stringify([layout.ruleLen, layout.jointRods, layout.jointLimits]),
  };
}

/** The core's words for `fitness` on the form's figure and physics; local wording without the core. */
function fitnessTextOf(lens: Lens | null, state: AppState, fitness: Fitness): string {
  const figure = figureOf(state.catalog, state.evolve.form.figure);
  if (!lens || !state.catalog || !figure) return describeFitness(fitness);
  return lens.facts({ figure, physics: state.catalog.physics, fitness }).fitnessText;
}

/** Mounts the editors into `#editor-mount`; null when the page has none or the state has no valid figure and fitness yet. */
export function mountEditorTab(deps: EditorTabDeps): EditorTab | null {
  const { getState, dispatch } = deps;
  const mount = document.getElementById('editor-mount');
  const { editor, catalog } = getState();
  const figure = parseFigure(editor.figure?.json);
  const fitness = parseFitness(editor.fitness?.json);
  if (!mount || !figure.ok || !fitness.ok) return null;
  const rodCard = card('Figure', 'Draw the rods; the drawing is the pose at t = 0. Valid edits go straight to the Evolve form.');
  const fxCard = card('Fitness', 'A weighted sum of terms, higher is better; the five problems are presets.');
  const physicsCard = card('Physics', 'How the joints move: the study’s servos, or motors with a strength that can yield.');
  mount.replaceChildren(rodCard, fxCard, physicsCard);
  const rodEditor = mountRodEditor(rodCard, {
    figure: figure.value,
    validate: deps.validateFigure,
    layout: (f) => layoutOf(deps.lens(), getState(), f),
    onChange: (f, check) => dispatch({ type: 'editor-figure', figure: f, check }),
    onHistory: () => deps.onHistory?.(),
  });
  const fitnessEditor: FitnessEditor = mountFitnessEditor(fxCard, {
    fitness: fitness.value,
    problems: (catalog?.problems ?? []).filter((p) => p.id !== CUSTOM_PROBLEM),
    describe: (f) => fitnessTextOf(deps.lens(), getState(), f),
    onChange: (f) => dispatch({ type: 'editor-fitness', fitness: f }),
  });

  const physicsEditor = catalog
    ? mountPhysicsEditor(physicsCard, {
        physics: catalog.physics,
        onChange: (physics) => dispatch({ type: 'editor-physics', physics }),
      })
    : null;
  let shownPhysics = catalog?.physics ?? null;

  /** What the editors show now (to tell their own edits from a figure or fitness chosen elsewhere). */
  let shownFigure: EditedFigure | null = editor.figure;
  let shownFitness: EditedFitness | null = editor.fitness;
  let tab: Tab | null = null;
  return {
    rodEditor,
    render(state) {
      const { figure: f, fitness: fx } = state.editor;
      if (f && f !== shownFigure) {
        shownFigure = f;
        const parsed = parseFigure(f.json);
        if (!f.byEditor && parsed.ok) rodEditor.setFigure(parsed.value);
      }
      if (fx && fx !== shownFitness) {
        shownFitness = fx;
        const parsed = parseFitness(fx.json);
        if (!fx.byEditor && parsed.ok) fitnessEditor.setFitness(parsed.value);
      }
      if (state.catalog && state.catalog.physics !== shownPhysics) {
        shownPhysics = state.catalog.physics;
        physicsEditor?.setPhysics(shownPhysics);
      }
      if (state.tab === 'editor' && tab !== 'editor') rodEditor.refresh();
      tab = state.tab;
    },
  };
}
