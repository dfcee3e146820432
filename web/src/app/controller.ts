/**
 * A genome read as the controller it encodes (MODEL.md §3): per rule, a box over the sense
 * vector, joint-angle targets and a time constant — clipped and sorted the way the core
 * reads them (wasm-core/src/controller/genome.rs). Pure.
 */
import type { GenomeLayout } from '../render/lens';

/** Box bounds live in [−0.1, 1.1]; sense values in [0, 1]. */
export const BOX_RANGE: readonly [number, number] = [-0.1, 1.1];
/** A rule's time constant τ in seconds. */
export const TAU_RANGE: readonly [number, number] = [0.1, 1.0];

export interface RuleView {
  index: number;
  /** Per sense: [lo, hi], clipped to {@link BOX_RANGE} and sorted. */
  boxes: [number, number][];
  /** Per sense: true when the box covers all of [0, 1] (the rule does not look at it). */
  dontCare: boolean[];
  /** Joint-angle targets (rad), clipped to the joint limits. */
  targets: number[];
  tau: number;
}

const clip = (x: number, [lo, hi]: readonly [number, number]): number => Math.min(hi, Math.max(lo, x));

export function rulesOf(layout: GenomeLayout, genome: ArrayLike<number>): RuleView[] {
  const { rules, senses, joints, ruleLen } = layout;
  if (genome.length !== rules * ruleLen) {
    throw new Error(`genome has ${genome.length} genes; the layout needs ${rules * ruleLen}`);
  }
  const out: RuleView[] = [];
  for (let r = 0; r < rules; r++) {
    const base = r * ruleLen;
    const boxes: [number, number][] = [];
    const dontCare: boolean[] = [];
    for (let k = 0; k < senses; k++) {
      const a = clip(genome[base + k]!, BOX_RANGE);
      const b = clip(genome[base + senses + k]!, BOX_RANGE);
      const box: [number, number] = a <= b ? [a, b] : [b, a];
      boxes.push(box);
      dontCare.push(box[0] <= 0 && box[1] >= 1);
    }
    const targets: number[] = [];
    for (let j = 0; j < joints; j++) {
      targets.push(clip(genome[base + 2 * senses + j]!, layout.jointLimits[j] ?? [-Math.PI, Math.PI]));
    }
    out.push({ index: r, boxes, dontCare, targets, tau: clip(genome[base + 2 * senses + joints]!, TAU_RANGE) });
  }
  return out;
}

/** How many senses a rule actually looks at. */
export const sensesUsed = (rule: RuleView): number => rule.dontCare.filter((d) => !d).length;

/** True when sense value `s` lies inside the rule's box on that sense. */
export const inBox = (rule: RuleView, k: number, s: number): boolean => {
  const b = rule.boxes[k];
  return b !== undefined && s >= b[0] && s <= b[1];
};

/** Short sense labels for narrow columns: "θ1", "F0", "y", "ẏ". */
export function shortSenseName(name: string): string {
  let m = /angle of rod (\d+)/.exec(name);
  if (m) return `θ${m[1]}`;
  m = /force on node (\d+)/.exec(name);
  if (m) return `F${m[1]}`;
  if (/height/.test(name)) return 'y';
  if (/vertical speed/.test(name)) return 'ẏ';
  return name.slice(0, 4);
}
