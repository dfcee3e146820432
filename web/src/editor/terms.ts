/**
 * The fitness term catalogue (MODEL.md §4) as the fitness editor shows it: a label, the
 * unit, a sentence, the parameters each term takes — and the fitness in words, worded
 * as the core's `describe_fitness` words it (tests/wasm checks that they agree).
 * No DOM.
 */
import type { Fitness, FitnessTerm, TermKind } from '../config/schema';

export interface TermInfo {
  kind: TermKind;
  label: string;
  unit: string;
  help: string;
  /** Sensible weight for a new term of this kind (negative for penalties). */
  defaultWeight: number;
}

export const TERM_CATALOGUE: readonly TermInfo[] = [
  { kind: 'maxHeight', label: 'Max height', unit: 'm', help: 'Highest height the centre of mass reaches (jump).', defaultWeight: 1 },
  {
    kind: 'distance',
    label: 'Distance',
    unit: 'm',
    help: 'Final horizontal displacement of the centre of mass, to the right or left (walk).',
    defaultWeight: 1,
  },
  {
    kind: 'clearance',
    label: 'Clearance',
    unit: 'm',
    help: 'Highest height of the lowest node: every node off the ground.',
    defaultWeight: 1,
  },
  { kind: 'airtime', label: 'Airtime', unit: 's', help: 'Time with no node on the ground.', defaultWeight: 1 },
  { kind: 'leap', label: 'Leap', unit: 'm', help: 'Horizontal distance the centre of mass covers while airborne.', defaultWeight: 1 },
  {
    kind: 'rotation',
    label: 'Rotation',
    unit: 'turns',
    help: 'Net turns of the reference rod (somersault), optionally only when it ends upright. With upright-only, a turn that does not land scores nothing, so the search gets no credit on the way to a full one: on Mr. Star-Man no algorithm landed a somersault in 40,000 evaluations (REPORT.md).',
    defaultWeight: 1,
  },
  { kind: 'meanSpeed', label: 'Mean speed', unit: 'm/s', help: 'Mean horizontal speed of the centre of mass.', defaultWeight: 1 },
  {
    kind: 'effort',
    label: 'Effort',
    unit: 'rad',
    help: 'Joint effort ∫Σ|θ̇|dt; give it a negative weight to save energy.',
    defaultWeight: -0.01,
  },
  {
    kind: 'noTouch',
    label: 'No-touch penalty',
    unit: 's',
    help: 'Seconds that must-not-touch nodes (a head) spend on the ground; use a negative weight.',
    defaultWeight: -0.5,
  },
];

export const termInfo = (kind: TermKind): TermInfo => TERM_CATALOGUE.find((t) => t.kind === kind) ?? TERM_CATALOGUE[0]!;

/** A new term of `kind` with its default weight and parameters. */
export function newTerm(kind: TermKind): FitnessTerm {
  const weight = termInfo(kind).defaultWeight;
  switch (kind) {
    case 'distance':
      return { term: 'distance', weight, direction: 1 };
    case 'rotation':
      return { term: 'rotation', weight, direction: 1, uprightOnly: false, uprightTolerance: Math.PI / 4 };
    default:
      return { term: kind, weight };
  }
}

/** Changes the kind of a term, keeping its weight (parameters reset to the kind's defaults). */
export function withKind(term: FitnessTerm, kind: TermKind): FitnessTerm {
  if (term.term === kind) return term;
  return { ...newTerm(kind), weight: term.weight };
}

/** A weight as Rust's `{}` prints an f64 for everyday values ("1", "-0.5", "0.25"). */
export function formatWeight(w: number): string {
  return Object.is(w, -0) ? '-0' : String(w);
}

/** One term in words, as the core's `Fitness::describe` words it. */
export function describeTerm(t: FitnessTerm): string {
  let what: string;
  switch (t.term) {
    case 'maxHeight':
      what = 'highest centre-of-mass height (m)';
      break;
    case 'distance':
      what = `distance travelled ${(t.direction ?? 1) >= 0 ? 'to the right' : 'to the left'} (m)`;
      break;
    case 'clearance':
      what = 'highest clearance of the lowest node (m)';
      break;
    case 'airtime':
      what = 'time in the air (s)';
      break;
    case 'leap':
      what = 'distance covered while airborne (m)';
      break;
    case 'rotation':
      what = `${(t.direction ?? 1) >= 0 ? 'counter-clockwise' : 'clockwise'} turns of the reference rod${t.uprightOnly ? ', if it ends upright' : ''}`;
      break;
    case 'meanSpeed':
      what = 'mean horizontal speed (m/s)';
      break;
    case 'effort':
      what = 'joint effort ∫Σ|θ̇|dt (rad)';
      break;
    case 'noTouch':
      what = 'seconds a must-not-touch node spends on the ground';
      break;
  }
  return `${formatWeight(Math.abs(t.weight))} × ${what}`;
}

/** The whole fitness in words: "1 × highest centre-of-mass height (m) + …". */
export function describeFitness(f: Fitness): string {
  // Signs are words between the terms: "a − 0.5 × b", never "a + -0.5 × b" (as the core writes it).
  return f.terms
    .map((t, i) => {
      const negative = t.weight < 0;
      const sign = i === 0 ? (negative ? '−' : '') : negative ? ' − ' : ' + ';
      return `${sign}${describeTerm(t)}`;
    })
    .join('');
}

/** A friendlier reading for people: "maximise …", "penalise …". */
export function explainFitness(f: Fitness): string {
  if (f.terms.length === 0) return 'No terms yet: add one.';
  const parts = f.terms.map((t) => {
    const words = describeTerm({ ...t, weight: 1 }).replace(/^1 × /, '');
    if (t.weight === 0) return `ignore ${words}`;
    const w = Math.abs(t.weight) === 1 ? '' : ` (× ${formatWeight(Math.abs(t.weight))})`;
    return `${t.weight > 0 ? 'reward' : 'penalise'} ${words}${w}`;
  });
  const text = parts.join(', ');
  return `Higher is better: ${text.charAt(0)}${text.slice(1)}.`;
}
