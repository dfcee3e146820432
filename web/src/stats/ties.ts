/**
 * Ties up to rounding. Two runs that end in the same motion reached by different genomes
 * score the same fitness up to the last few bits (the jump's plateau ends on
 * 0.6577168188550239, …238, …6075): a rank test that orders such values counts rounding as
 * a difference. Every test here first puts values within a relative `TIE_TOLERANCE` of each
 * other into one group (docs/MODEL.md §6).
 */

/** Values within this relative distance are one value: far above rounding (~1e-16 per
 * operation, some thousand operations per evaluation), far below any difference of motion
 * the fitness terms resolve (a micrometre of height is ~1e-6 of it). */
export const TIE_TOLERANCE = 1e-9;

/**
 * The samples with every value replaced by the smallest of its group: sorted together, a
 * value joins the group of the one before if it is within `tolerance` (relative) of the
 * group's smallest value, so a group never drifts further than that. Non-finite values
 * (−∞ for an invalid run) keep their own value.
 */
export function snapTies(samples: readonly ArrayLike<number>[], tolerance = TIE_TOLERANCE): Float64Array[] {
  const all: { v: number; s: number; i: number }[] = [];
  samples.forEach((xs, s) => {
    for (let i = 0; i < xs.length; i++) all.push({ v: xs[i]!, s, i });
  });
  all.sort((a, b) => (a.v === b.v ? 0 : a.v - b.v));
  const out = samples.map((xs) => new Float64Array(xs.length));
  let first = Number.NaN;
  for (const { v, s, i } of all) {
    const joins = Number.isFinite(v) && Number.isFinite(first) && v - first <= tolerance * Math.max(Math.abs(first), Math.abs(v));
    if (!joins) first = v;
    out[s]![i] = joins ? first : v;
  }
  return out;
}
