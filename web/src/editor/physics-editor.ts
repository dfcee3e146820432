/**
 * The physics editor: which model moves the figure (the study's servos, or joints with a
 * strength on the full articulated dynamics) and, for the latter, the figure's strength.
 * Bounds and units are the core's (the catalogue's physics ranges); a value outside them
 * is refused with the range, and the last accepted settings stay in force.
 */
import { CATALOGUE } from '../generated/catalogue';
import type { PhysicsModel, PhysicsSettings } from '../config/schema';
import { h, readNumber } from './dom';

export interface PhysicsEditorOptions {
  physics: PhysicsSettings;
  /** After every accepted change: only the fields the editor changed. */
  onChange(change: Partial<PhysicsSettings>): void;
}

export interface PhysicsEditor {
  /** Show `physics` (chosen elsewhere: a link, a reset). */
  setPhysics(physics: PhysicsSettings): void;
}

const MODELS: { id: PhysicsModel; label: string }[] = [
  { id: 'kinematicShape', label: 'The study’s servos: joints of unlimited strength' },
  { id: 'dynamic', label: 'Joints with a strength: full articulated dynamics' },
];

const STRENGTHS = [
  {
    name: 'jointStrength',
    label: 'Joint strength',
    hint: 'Most torque of a joint, in the figure’s weight × the rod’s length (0.8 ≈ a person’s knee).',
  },
  {
    name: 'jointPower',
    label: 'Joint power',
    hint: 'Most power a joint delivers, in weight × √(g × rod length) (1.0 ≈ a jumper’s knee).',
  },
] as const;

const rangeOf = (name: string) => CATALOGUE.physics.ranges.find((r) => r.name === name);

/** Mounts the physics editor into `root`. */
export function mountPhysicsEditor(root: HTMLElement, opts: PhysicsEditorOptions): PhysicsEditor {
  const model = h('select', { 'aria-label': 'Physics model', 'data-testid': 'physics-model' });
  for (const m of MODELS) model.append(h('option', { value: m.id, text: m.label }));
  const status = h('p', { class: 'muted small', role: 'status', 'aria-live': 'polite' });
  const inputs = new Map<string, HTMLInputElement>();
  const rows = STRENGTHS.map((s) => {
    const r = rangeOf(s.name);
    const input = h('input', {
      type: 'number',
      step: 'any',
      min: r?.min,
      max: r?.max,
      'aria-label': s.label,
      'data-testid': `physics-${s.name}`,
    });
    inputs.set(s.name, input);
    input.addEventListener('change', () => {
      const value = readNumber(input);
      if (value === null || (r && (value < r.min || value > r.max))) {
        status.textContent = `${s.label} must be a number from ${r?.min} to ${r?.max}; the last accepted value stays in force.`;
        return;
      }
      status.textContent = '';
      opts.onChange({ [s.name]: value });
    });
    return h(
      'label',
      { class: 'em-field', title: s.hint },
      h('span', { text: s.label }),
      input,
      h('span', { class: 'muted small', text: s.hint }),
    );
  });
  model.addEventListener('change', () => {
    opts.onChange({ model: model.value as PhysicsModel });
    show({ ...current, model: model.value as PhysicsModel });
  });
  root.append(h('label', { class: 'em-field' }, h('span', { text: 'Model' }), model), ...rows, status);
  let current = opts.physics;
  function show(physics: PhysicsSettings) {
    current = physics;
    const chosen = physics.model ?? 'kinematicShape';
    model.value = chosen;
    for (const s of STRENGTHS) {
      const input = inputs.get(s.name)!;
      const value = physics[s.name];
      if (document.activeElement !== input) input.value = value === undefined ? '' : String(value);
      input.disabled = chosen !== 'dynamic';
    }
  }
  show(opts.physics);
  return { setPhysics: show };
}
