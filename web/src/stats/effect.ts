/**
 * The Vargha–Delaney A effect size (Vargha & Delaney 2000, "A critique and improvement of
 * the CL common language effect size statistics of McGraw and Wong"): the probability that
 * a value drawn from `x` is larger than one drawn from `y`, ties counting one half. 0.5 is
 * no effect; the paper's thresholds for |A − 0.5| are 0.06 (small), 0.14 (medium) and 0.21
 * (large).
 */
import { snapTies, TIE_TOLERANCE } from './ties';

/**
 * A₁₂ of `x` over `y` (NaN when either is empty). −∞ counts as the lowest value; values
 * equal up to rounding tie ({@link snapTies}; `tolerance` 0: only equal values).
 */
export function varghaDelaneyA(xs: ArrayLike<number>, ys: ArrayLike<number>, tolerance = TIE_TOLERANCE): number {
  if (xs.length === 0 || ys.length === 0) return Number.NaN;
  const [x, y] = snapTies([xs, ys], tolerance) as [Float64Array, Float64Array];
  let wins = 0;
  for (let i = 0; i < x.length; i++) {
    for (let j = 0; j < y.length; j++) {
      if (x[i]! > y[j]!) wins += 1;
      else if (x[i] === y[j]) wins += 0.5;
    }
  }
  return wins / (x.length * y.length);
}

/** The paper's words for an A₁₂: negligible, small, medium or large. */
export function effectMagnitude(a: number): 'negligible' | 'small' | 'medium' | 'large' | 'unknown' {
  if (Number.isNaN(a)) return 'unknown';
  const d = Math.abs(a - 0.5);
  return d < 0.06 ? 'negligible' : d < 0.14 ? 'small' : d < 0.21 ? 'medium' : 'large';
}
