/**
 * The Editor tab's state: the figure and the fitness the editors show, the check of the
 * drawing, and whether each is the catalogue's custom entry. A valid edit becomes that
 * entry and the Evolve form selects it; when the form picks another figure or problem,
 * the editors follow. Pure updates over the catalogue, the Evolve form and this slice.
 */
import { canonicalJson } from '../config/canonical';
import type { Figure, Fitness, PhysicsSettings } from '../config/schema';
import type { FigureCheck } from '../editor/check';
import { describeFitness } from '../editor/terms';
import type { Catalog, FigurePreset, ProblemPreset } from './catalog';
import type { EvolveForm } from './evolve';

/** Catalogue ids of the edited (or opened) figure and fitness. */
export const CUSTOM_FIGURE = 'custom-figure';
export const CUSTOM_PROBLEM = 'custom-fitness';

export interface EditedFigure {
  /** The last valid figure, which the Evolve form evolves: the catalogue's own object. */
  json: Figure;
  /** The rod editor's check of its drawing at the last edit; null while it shows `json` as given. */
  check: FigureCheck | null;
  /** True when `json` is the catalogue's custom entry (drawn here, or opened). */
  custom: boolean;
  /** True when the rod editor made it; otherwise the editor shows it afresh (its undo history restarts). */
  byEditor: boolean;
}

export interface EditedFitness {
  /** The fitness the Evolve form uses: the catalogue's own object (the editor reports only valid ones). */
  json: Fitness;
  /** True when `json` is the catalogue's custom entry; false for a problem preset. */
  custom: boolean;
  /** True when the fitness editor made it; otherwise the editor shows it afresh. */
  byEditor: boolean;
}

export interface EditorState {
  /** Null until the catalogue is known. */
  figure: EditedFigure | null;
  fitness: EditedFitness | null;
}

export const initialEditor: EditorState = { figure: null, fitness: null };

export type EditorAction =
  /** After every edit of the drawing, with its check (only a valid figure reaches the form). */
  | { type: 'editor-figure'; figure: Figure; check: FigureCheck }
  /** After every valid composition of the fitness editor. */
  | { type: 'editor-fitness'; fitness: Fitness }
  /** After every accepted change of the physics editor: the fields it changed. */
  | { type: 'editor-physics'; physics: Partial<PhysicsSettings> };

/** The parts of the app state the editors change. */
export interface Editing {
  catalog: Catalog | null;
  form: EvolveForm;
  editor: EditorState;
}

/** The catalogue's figure with id `id`. */
export const figureOf = (catalog: Catalog | null, id: string): Figure | null => catalog?.figures.find((f) => f.id === id)?.figure ?? null;

/** The catalogue's fitness of the problem with id `id`. */
export const fitnessOf = (catalog: Catalog | null, id: string): Fitness | null =>
  catalog?.problems.find((p) => p.id === id)?.fitness ?? null;

/** The problem preset (not the custom entry) whose fitness is `fitness`. */
export const problemPresetOf = (catalog: Catalog, fitness: Fitness): ProblemPreset | undefined =>
  catalog.problems.find((p) => p.id !== CUSTOM_PROBLEM && canonicalJson(p.fitness) === canonicalJson(fitness));

/** The figure preset (not the custom entry) that is `figure`. */
export const figurePresetOf = (catalog: Catalog, figure: Figure): FigurePreset | undefined =>
  catalog.figures.find((p) => p.id !== CUSTOM_FIGURE && canonicalJson(p.figure) === canonicalJson(figure));

/** The catalogue with `figure` as its custom entry (added, or replacing the one there). */
export function withCustomFigure(catalog: Catalog, figure: Figure): Catalog {
  const entry: FigurePreset = {
    id: CUSTOM_FIGURE,
    name: figure.name ? `${figure.name} (edited)` : 'Edited figure',
    figure: structuredClone(figure),
    rods: figure.rods.length,
  };
  return { ...catalog, figures: withEntry(catalog.figures, entry) };
}

/** The catalogue with `fitness` as its custom problem (added, or replacing the one there). */
export function withCustomProblem(catalog: Catalog, fitness: Fitness): Catalog {
  const entry: ProblemPreset = {
    id: CUSTOM_PROBLEM,
    name: 'Custom fitness',
    description: describeFitness(fitness),
    fitness: structuredClone(fitness),
  };
  return { ...catalog, problems: withEntry(catalog.problems, entry) };
}

const withEntry = <T extends { id: string }>(list: T[], entry: T): T[] =>
  list.some((x) => x.id === entry.id) ? list.map((x) => (x.id === entry.id ? entry : x)) : [...list, entry];

/** An edit: a valid one becomes the catalogue's custom entry (or the problem preset it is) and the form's choice. */
export function updateEditing(s: Editing, action: EditorAction): Editing {
  const { catalog, form, editor } = s;
  if (!catalog) return s;
  switch (action.type) {
    case 'editor-figure': {
      // An invalid drawing stays in the editor; the form keeps the last valid figure.
      if (!action.check.ok)
        return editor.figure ? { ...s, editor: { ...editor, figure: { ...editor.figure, check: action.check, byEditor: true } } } : s;
      const next = withCustomFigure(catalog, action.figure);
      const figure: EditedFigure = {
        json: figureOf(next, CUSTOM_FIGURE)!,
        check: action.check,
        custom: true,
        byEditor: true,
      };
      return { catalog: next, form: { ...form, figure: CUSTOM_FIGURE }, editor: { ...editor, figure } };
    }
    case 'editor-physics':
      return { ...s, catalog: { ...catalog, physics: { ...catalog.physics, ...action.physics } } };
    case 'editor-fitness': {
      const preset = problemPresetOf(catalog, action.fitness);
      if (preset) {
        return {
          catalog,
          form: { ...form, problem: preset.id },
          editor: { ...editor, fitness: { json: preset.fitness, custom: false, byEditor: true } },
        };
      }
      const next = withCustomProblem(catalog, action.fitness);
      const fitness: EditedFitness = { json: fitnessOf(next, CUSTOM_PROBLEM)!, custom: true, byEditor: true };
      return { catalog: next, form: { ...form, problem: CUSTOM_PROBLEM }, editor: { ...editor, fitness } };
    }
  }
}

/**
 * The editors on the Evolve form's figure and fitness: unchanged while they show them,
 * else showing them afresh. With `afresh`, the figure is shown again even if it is the
 * one on show (an opened state replaces whatever is drawn).
 */
export function followForm({ catalog, form, editor }: Editing, afresh = false): EditorState {
  const figure = figureOf(catalog, form.figure);
  const fitness = fitnessOf(catalog, form.problem);
  const newFigure = figure !== null && (afresh || figure !== editor.figure?.json);
  const newFitness = fitness !== null && fitness !== editor.fitness?.json;
  if (!newFigure && !newFitness) return editor;
  return {
    figure: newFigure ? { json: figure, check: null, custom: form.figure === CUSTOM_FIGURE, byEditor: false } : editor.figure,
    fitness: newFitness ? { json: fitness, custom: form.problem === CUSTOM_PROBLEM, byEditor: false } : editor.fitness,
  };
}
