/**
 * The fitness editor: a weighted sum of terms from the catalogue, each with its
 * parameters; the five problems as presets; the fitness shown in words.
 *
 *     const ed = mountFitnessEditor(el, { fitness, onChange: (f) => …, problems });
 *
 * `onChange` gets every valid composition (checked against the schema); while the form
 * holds something invalid (an empty weight, say) the editor says what and waits.
 */
import './editor.css';
import { parseFitness, type Fitness, type FitnessTerm, type TermKind } from '../config/schema';
import { DEG, h, readNumber, toDegrees } from './dom';
import { describeFitness, explainFitness, newTerm, TERM_CATALOGUE, termInfo, withKind } from './terms';
import { canonicalJson } from '../config/canonical';

export interface ProblemOption {
  id: string;
  name: string;
  fitness: Fitness;
}

export interface FitnessEditorOptions {
  fitness: Fitness;
  onChange(fitness: Fitness): void;
  /** The problem presets (the core's `presets_json().problems`); the five problems by default. */
  problems?: readonly ProblemOption[];
  /** The core's words for a fitness (`Core.describe_fitness`); local wording otherwise. */
  describe?(fitness: Fitness): string;
}

export interface FitnessEditor {
  readonly element: HTMLElement;
  getFitness(): Fitness;
  /** Shows `fitness` (e.g. after a link was opened) without calling onChange. */
  setFitness(fitness: Fitness): void;
  destroy(): void;
}

/** The five problems of MODEL.md §4, as the core defines them (tests/wasm checks they agree). */
export const DEFAULT_PROBLEMS: readonly ProblemOption[] = [
  { id: 'jump', name: 'Jump', fitness: { terms: [{ term: 'maxHeight', weight: 1 }] } },
  {
    id: 'walk',
    name: 'Walk',
    fitness: {
      terms: [
        { term: 'distance', weight: 1, direction: 1 },
        { term: 'noTouch', weight: -0.5 },
      ],
    },
  },
  { id: 'clearance', name: 'Clearance', fitness: { terms: [{ term: 'clearance', weight: 1 }] } },
  {
    id: 'somersault',
    name: 'Somersault',
    fitness: {
      terms: [
        { term: 'rotation', weight: 1, direction: 1, uprightOnly: true, uprightTolerance: Math.PI / 4 },
        { term: 'noTouch', weight: -0.2 },
      ],
    },
  },
  { id: 'leap', name: 'Leap', fitness: { terms: [{ term: 'leap', weight: 1 }] } },
];

/** Which preset a fitness is, if any. */
export function matchProblem(f: Fitness, problems: readonly ProblemOption[]): ProblemOption | null {
  const want = canonicalJson(parseFitness(f).ok ? normalise(f) : f);
  return (
    problems.find((p) => {
      const parsed = parseFitness(p.fitness);
      return parsed.ok && canonicalJson(normalise(parsed.value)) === want;
    }) ?? null
  );
}

/** Defaults made explicit, so `{term:'distance'}` equals `{term:'distance', direction: 1}`. */
function normalise(f: Fitness): Fitness {
  return {
    terms: f.terms.map((t) => {
      if (t.term === 'distance') return { ...t, direction: t.direction ?? 1 };
      if (t.term === 'rotation') {
        return {
          ...t,
          direction: t.direction ?? 1,
          uprightOnly: t.uprightOnly ?? false,
          uprightTolerance: t.uprightTolerance ?? Math.PI / 4,
        };
      }
      return t;
    }),
  };
}

export function mountFitnessEditor(container: HTMLElement, opts: FitnessEditorOptions): FitnessEditor {
  const problems = (opts.problems ?? DEFAULT_PROBLEMS).filter((p) => parseFitness(p.fitness).ok);
  let terms: FitnessTerm[] = structuredClone(opts.fitness.terms);
  /** Per-row text the user is typing that is not (yet) a number. */
  let rowErrors = new Map<number, string>();

  const root = h('div', { class: 'em-fx', 'data-testid': 'fitness-editor' });
  const presetBar = h('div', { class: 'em-fx-presets', role: 'group', 'aria-label': 'Problem presets' });
  const list = h('ol', { class: 'em-fx-terms' });
  const addKind = h(
    'select',
    { class: 'em-select', 'aria-label': 'Term to add' },
    ...TERM_CATALOGUE.map((t) => h('option', { value: t.kind, text: `${t.label} (${t.unit})` })),
  );
  const addButton = h('button', { class: 'em-btn', type: 'button', text: 'Add term' });
  const words = h('p', { class: 'em-fx-words', 'data-testid': 'fitness-words' });
  const explain = h('p', { class: 'em-fx-explain em-muted' });
  const error = h('p', { class: 'em-error', role: 'alert', hidden: true });

  root.append(
    h('div', { class: 'em-fx-row' }, h('span', { class: 'em-label', text: 'Problems' }), presetBar),
    list,
    h('div', { class: 'em-fx-add' }, addKind, addButton),
    h('div', { class: 'em-fx-summary' }, h('span', { class: 'em-label', text: 'The fitness in words' }), words, explain),
    error,
  );
  container.append(root);

  const presetButtons = problems.map((p) =>
    h('button', {
      class: 'em-chip',
      type: 'button',
      text: p.name,
      'data-problem': p.id,
      onclick: () => {
        const parsed = parseFitness(p.fitness);
        if (!parsed.ok) return;
        terms = structuredClone(parsed.value.terms);
        rowErrors = new Map();
        render();
        emit();
      },
    }),
  );
  presetBar.append(...presetButtons);

  addButton.addEventListener('click', () => {
    terms = [...terms, newTerm(addKind.value as TermKind)];
    render();
    emit();
  });

  const current = (): Fitness => ({ terms: structuredClone(terms) });

  function validity(): string | null {
    const firstRow = [...rowErrors.entries()].sort(([a], [b]) => a - b)[0];
    if (firstRow) return `Term ${firstRow[0] + 1}: ${firstRow[1]}`;
    const parsed = parseFitness(current());
    return parsed.ok ? null : `The fitness is not valid: ${parsed.error}.`;
  }

  function emit(): void {
    const problem = validity();
    showSummary(problem);
    if (!problem) opts.onChange(current());
  }

  function showSummary(problem: string | null): void {
    error.hidden = !problem;
    error.textContent = problem ?? '';
    root.dataset.valid = String(!problem);
    const f = current();
    const parsed = parseFitness(f);
    if (parsed.ok) {
      let text = describeFitness(parsed.value);
      try {
        if (opts.describe) text = opts.describe(parsed.value);
      } catch {
        /* keep the local wording */
      }
      words.textContent = text;
      explain.textContent = explainFitness(parsed.value);
    } else {
      words.textContent = terms.length ? '—' : 'No terms: add one, or pick a problem.';
      explain.textContent = '';
    }
    const match = parsed.ok ? matchProblem(parsed.value, problems) : null;
    presetButtons.forEach((b) => {
      b.setAttribute('aria-pressed', String(b.dataset.problem === match?.id));
    });
  }

  function row(t: FitnessTerm, i: number): HTMLLIElement {
    const info = termInfo(t.term);
    const update = (next: FitnessTerm): void => {
      terms = terms.map((x, k) => (k === i ? next : x));
      emit();
    };
    const weight = h('input', {
      class: 'em-input em-fx-weight',
      type: 'number',
      step: '0.1',
      value: String(t.weight),
      'aria-label': `Weight of term ${i + 1}`,
    });
    weight.addEventListener('input', () => {
      const w = readNumber(weight);
      if (w === null) {
        rowErrors.set(i, 'the weight must be a number.');
        showSummary(validity());
        return;
      }
      rowErrors.delete(i);
      update({ ...terms[i]!, weight: w });
    });
    const kind = h(
      'select',
      { class: 'em-select em-fx-kind', 'aria-label': `Kind of term ${i + 1}` },
      ...TERM_CATALOGUE.map((c) => h('option', { value: c.kind, text: c.label, selected: c.kind === t.term })),
    );
    kind.addEventListener('change', () => {
      terms = terms.map((x, k) => (k === i ? withKind(x, kind.value as TermKind) : x));
      rowErrors.delete(i);
      render();
      emit();
    });
    const params: HTMLElement[] = [];
    if (t.term === 'distance' || t.term === 'rotation') {
      const labels = t.term === 'distance' ? ['to the right', 'to the left'] : ['counter-clockwise', 'clockwise'];
      const dir = h(
        'select',
        { class: 'em-select', 'aria-label': `Direction of term ${i + 1}` },
        h('option', { value: '1', text: labels[0]!, selected: (t.direction ?? 1) >= 0 }),
        h('option', { value: '-1', text: labels[1]!, selected: (t.direction ?? 1) < 0 }),
      );
      dir.addEventListener('change', () => update({ ...terms[i]!, direction: dir.value === '-1' ? -1 : 1 } as FitnessTerm));
      params.push(dir);
    }
    if (t.term === 'rotation') {
      const upright = h('input', {
        type: 'checkbox',
        checked: t.uprightOnly ?? false,
        'aria-label': `Count term ${i + 1} only when upright`,
      });
      const tol = h('input', {
        class: 'em-input em-fx-tol',
        type: 'number',
        min: '0',
        max: '180',
        step: '5',
        value: toDegrees(t.uprightTolerance ?? Math.PI / 4),
        disabled: !(t.uprightOnly ?? false),
        'aria-label': `Upright tolerance of term ${i + 1} (degrees)`,
      });
      upright.addEventListener('change', () => {
        tol.disabled = !upright.checked;
        update({ ...(terms[i] as Extract<FitnessTerm, { term: 'rotation' }>), uprightOnly: upright.checked });
      });
      tol.addEventListener('input', () => {
        const d = readNumber(tol);
        if (d === null || d < 0 || d > 180) {
          rowErrors.set(i, 'the upright tolerance must be between 0° and 180°.');
          showSummary(validity());
          return;
        }
        rowErrors.delete(i);
        update({ ...(terms[i] as Extract<FitnessTerm, { term: 'rotation' }>), uprightTolerance: d / DEG });
      });
      params.push(
        h('label', { class: 'em-inline' }, upright, ' only if it ends upright, within '),
        h('label', { class: 'em-inline' }, tol, '°'),
      );
    }
    const remove = h('button', {
      class: 'em-btn em-icon',
      type: 'button',
      title: 'Remove this term',
      'aria-label': `Remove term ${i + 1}`,
      text: '✕',
      onclick: () => {
        terms = terms.filter((_, k) => k !== i);
        rowErrors = new Map([...rowErrors].filter(([k]) => k !== i).map(([k, m]) => [k > i ? k - 1 : k, m]));
        render();
        emit();
      },
    });
    return h(
      'li',
      { class: 'em-fx-term', 'data-term': t.term },
      h('div', { class: 'em-fx-line' }, weight, h('span', { class: 'em-muted', text: '×' }), kind, ...params, remove),
      h('div', { class: 'em-fx-help em-muted', text: `${info.help} Unit: ${info.unit}.` }),
    );
  }

  function render(): void {
    list.replaceChildren(...terms.map(row));
    showSummary(validity());
  }

  render();

  return {
    element: root,
    getFitness: current,
    setFitness(f) {
      terms = structuredClone(f.terms);
      rowErrors = new Map();
      render();
    },
    destroy() {
      root.remove();
    },
  };
}
