/**
 * The rod editor's side panel, built from the state: the selection's fields and buttons
 * (whose changes go back as actions), and the check's verdict and list of problems.
 */
import { LIMITS } from '../../config/schema';
import { h, short, toDegrees } from '../dom';
import { jointAngles } from '../model';
import { type EditorAction, type EditorState, type RodField, rodFieldText, type Selection } from './state';

type Dispatch = (action: EditorAction) => void;

/** The core's accepted rod lengths (m) and masses (kg). */
const LENGTH = LIMITS.rodLength;
const MASS = LIMITS.rodMass;

function field(
  state: EditorState,
  dispatch: Dispatch,
  labelText: string,
  rod: number,
  name: RodField,
  attrs: Record<string, string>,
  disabled = false,
): HTMLElement {
  const input = h('input', {
    class: 'em-input',
    type: 'number',
    value: rodFieldText(state.history.present, rod, name),
    disabled,
    'aria-label': labelText,
    'data-field': name,
    ...attrs,
  });
  input.addEventListener('change', () => dispatch({ type: 'editRod', rod, field: name, text: input.value }));
  input.addEventListener('keydown', (ev) => ev.stopPropagation());
  return h('label', { class: 'em-field' }, h('span', { text: labelText }), input, h('span', { class: 'em-field-error', role: 'alert' }));
}

/**
 * Marks the fields that refused a value, next to what the figure keeps. `rebuilt`: the
 * form is new, so its inputs show the kept values and get the refused text back.
 */
export function markRefusals(props: HTMLElement, state: EditorState, rebuilt: boolean): void {
  for (const [name, error] of Object.entries(state.fieldErrors)) {
    const input = props.querySelector<HTMLInputElement>(`input[data-field="${name}"]`);
    if (!input || !error) continue;
    if (rebuilt) input.value = error.input;
    input.setAttribute('aria-invalid', 'true');
    const message = input.parentElement?.querySelector('.em-field-error');
    if (message) message.textContent = error.message;
  }
}

/** The selected rod's or node's form, or a word on the figure when nothing is selected. */
export function renderSelection(props: HTMLElement, state: EditorState, dispatch: Dispatch): void {
  const { doc, figure } = state.history.present;
  const selection = state.selection;
  if (!selection) {
    props.replaceChildren(
      h('h3', { text: 'Figure' }),
      h('p', {
        class: 'em-muted',
        text: `${doc.rods.length} rods, ${doc.nodes.length} nodes; reference rod ${doc.reference}. Select a rod or a node to edit it.`,
      }),
      h('p', {
        class: 'em-muted em-small',
        text: 'At t = 0 the figure stands with its lowest node on the ground and its centre of mass (orange cross) at x = 0, as drawn.',
      }),
    );
    return;
  }
  if (selection.kind === 'rod') {
    const i = selection.index;
    const r = doc.rods[i]!;
    const fr = figure.rods[i];
    const isRef = i === doc.reference;
    const angle = jointAngles(doc)[i];
    props.replaceChildren(
      h('h3', {}, `Rod ${i}`, h('span', { class: 'em-muted', text: ` · nodes ${r.a}–${r.b}` })),
      field(state, dispatch, 'Length (m)', i, 'length', { min: String(LENGTH.min), max: String(LENGTH.max), step: '0.05' }),
      field(state, dispatch, 'Mass (kg)', i, 'mass', { min: String(MASS.min), max: String(MASS.max), step: '0.1' }),
      h('p', {
        class: 'em-muted em-small',
        text: isRef
          ? `Reference rod: its angle is absolute, ${toDegrees(fr?.angle ?? 0)}° from the +x axis; it has no joint.`
          : `Joint angle as drawn: ${angle === null || angle === undefined ? '—' : `${toDegrees(angle)}°`} relative to its parent rod.`,
      }),
      field(state, dispatch, 'Joint min (°)', i, 'min', { step: '5' }, isRef),
      field(state, dispatch, 'Joint max (°)', i, 'max', { step: '5' }, isRef),
      h(
        'div',
        { class: 'em-row' },
        h('button', {
          class: 'em-btn',
          type: 'button',
          text: isRef ? 'This is the reference rod' : 'Make reference rod',
          disabled: isRef,
          'data-action': 'make-reference',
          onclick: () => dispatch({ type: 'setReference', rod: i }),
        }),
        h('button', {
          class: 'em-btn em-danger',
          type: 'button',
          text: 'Delete rod',
          disabled: doc.rods.length <= 1,
          'data-action': 'delete-rod',
          onclick: () => dispatch({ type: 'deleteSelection' }),
        }),
      ),
    );
    markRefusals(props, state, true);
    return;
  }
  const k = selection.index;
  const p = doc.nodes[k]!;
  const noTouch = h('input', { type: 'checkbox', checked: doc.noTouch.includes(k), 'data-field': 'no-touch' });
  noTouch.addEventListener('change', () => dispatch({ type: 'toggleNoTouch', node: k }));
  const rodsHere = doc.rods.map((r, i) => (r.a === k || r.b === k ? i : -1)).filter((i) => i >= 0);
  props.replaceChildren(
    h('h3', {}, `Node ${k}`, h('span', { class: 'em-muted', text: ` · rod${rodsHere.length === 1 ? '' : 's'} ${rodsHere.join(', ')}` })),
    h('label', { class: 'em-check-row' }, noTouch, ' Must not touch the ground'),
    h('p', {
      class: 'em-muted em-small',
      text: `At (${short(p.x, 3)}, ${short(p.y, 3)}) m. Must-not-touch nodes (a head) count for the fitness's no-touch penalty.`,
    }),
    h(
      'div',
      { class: 'em-row' },
      h('button', {
        class: 'em-btn',
        type: 'button',
        text: 'Add rod from here',
        'data-action': 'add-from-node',
        onclick: () => dispatch({ type: 'setTool', tool: 'add' }),
      }),
      h('button', {
        class: 'em-btn em-danger',
        type: 'button',
        text: 'Delete node',
        disabled: rodsHere.length >= doc.rods.length,
        'data-action': 'delete-node',
        onclick: () => dispatch({ type: 'deleteSelection' }),
      }),
    ),
  );
}

/** The verdict (or why the last edit was refused) and the problems, each a button that selects what it is about. */
export function renderCheck(verdict: HTMLElement, problems: HTMLElement, state: EditorState, pick: (target: Selection) => void): void {
  const { doc, check } = state.history.present;
  if (state.notice) {
    verdict.dataset.state = 'bad';
    verdict.textContent = state.notice;
  } else {
    verdict.dataset.state = check.ok ? 'ok' : 'bad';
    verdict.textContent = check.ok
      ? `✓ A valid tree: ${doc.rods.length} rods, ${doc.nodes.length} nodes, ${doc.rods.length - 1} joints.`
      : `${check.errors.length} problem${check.errors.length === 1 ? '' : 's'} — the figure cannot be simulated until ${check.errors.length === 1 ? 'it is' : 'they are'} fixed.`;
  }
  problems.replaceChildren(
    ...check.errors.map((e) => {
      const target: Selection = e.rod !== null ? { kind: 'rod', index: e.rod } : e.node !== null ? { kind: 'node', index: e.node } : null;
      const item = h('button', {
        class: 'em-problem',
        type: 'button',
        text: e.message,
        'data-kind': e.kind,
        'data-rod': e.rod === null ? undefined : String(e.rod),
        'data-node': e.node === null ? undefined : String(e.node),
        disabled: !target,
        onclick: () => pick(target),
      });
      return h('li', {}, item);
    }),
  );
}
