/**
 * Statistics for comparisons of search runs: summaries, 95% confidence intervals of a
 * mean (Student's t), and the Mann–Whitney U test (two-sided, normal approximation with
 * tie and continuity correction — what scipy's `mannwhitneyu(x, y,
 * method='asymptotic')` computes). Runtime-agnostic, no dependencies.
 *
 * Values may include −∞ (a run that found nothing valid): order statistics and ranks
 * handle it; means then are −∞. The rank tests tie values equal up to rounding (ties.ts).
 */
import { snapTies, TIE_TOLERANCE } from './ties';

export function mean(xs: ArrayLike<number>): number {
  if (xs.length === 0) return NaN;
  let s = 0;
  for (let i = 0; i < xs.length; i++) s += xs[i]!;
  return s / xs.length;
}

/** Sample variance (n − 1 in the denominator); 0 for a single value. */
export function variance(xs: ArrayLike<number>): number {
  const n = xs.length;
  if (n === 0) return NaN;
  if (n === 1) return 0;
  const m = mean(xs);
  if (!Number.isFinite(m)) return NaN;
  let s = 0;
  for (let i = 0; i < n; i++) s += (xs[i]! - m) ** 2;
  return s / (n - 1);
}

/** Sample standard deviation. */
export function sd(xs: ArrayLike<number>): number {
  return Math.sqrt(variance(xs));
}

/** Quantile by linear interpolation between order statistics (numpy's default, type 7). */
export function quantile(xs: ArrayLike<number>, q: number): number {
  const s = Array.from(xs).sort((a, b) => a - b);
  if (s.length === 0) return NaN;
  const h = (s.length - 1) * Math.min(1, Math.max(0, q));
  const lo = Math.floor(h);
  const hi = Math.ceil(h);
  if (lo === hi) return s[lo]!;
  return s[lo]! + (h - lo) * (s[hi]! - s[lo]!);
}

export function median(xs: ArrayLike<number>): number {
  return quantile(xs, 0.5);
}

export interface Summary {
  n: number;
  mean: number;
  sd: number;
  median: number;
  min: number;
  max: number;
  /** 95% confidence interval of the mean (t distribution); both = mean when n = 1. */
  ci95: [number, number];
}

export function summarize(xs: ArrayLike<number>): Summary {
  const n = xs.length;
  const m = mean(xs);
  const ci = meanCI(xs, 0.95);
  let min = Infinity;
  let max = -Infinity;
  for (let i = 0; i < n; i++) {
    min = Math.min(min, xs[i]!);
    max = Math.max(max, xs[i]!);
  }
  return { n, mean: m, sd: sd(xs), median: median(xs), min: n ? min : NaN, max: n ? max : NaN, ci95: ci };
}

/** Confidence interval of the mean at `level` (Student's t with n − 1 degrees of freedom). */
export function meanCI(xs: ArrayLike<number>, level = 0.95): [number, number] {
  const n = xs.length;
  const m = mean(xs);
  if (n < 2 || !Number.isFinite(m)) return [m, m];
  const half = tQuantile(0.5 + level / 2, n - 1) * (sd(xs) / Math.sqrt(n));
  return [m - half, m + half];
}

// --- special functions ----------------------------------------------------------

/** ln Γ(x), Lanczos approximation (g = 7, n = 9), |relative error| < 1e-15. */
export function logGamma(x: number): number {
  const c = [
    0.99999999999980993, 676.5203681218851, -1259.1392167224028, 771.32342877765313, -176.61502916214059, 12.507343278686905,
    -0.13857109526572012, 9.9843695780195716e-6, 1.5056327351493116e-7,
  ];
  if (x < 0.5) return Math.log(Math.PI / Math.abs(Math.sin(Math.PI * x))) - logGamma(1 - x);
  x -= 1;
  let a = c[0]!;
  const t = x + 7.5;
  for (let i = 1; i < 9; i++) a += c[i]! / (x + i);
  return 0.5 * Math.log(2 * Math.PI) + (x + 0.5) * Math.log(t) - t + Math.log(a);
}

/** Continued fraction of the regularized incomplete beta (Numerical Recipes, Lentz). */
function betaCf(a: number, b: number, x: number): number {
  const tiny = 1e-300;
  let c = 1;
  let d = 1 - ((a + b) * x) / (a + 1);
  if (Math.abs(d) < tiny) d = tiny;
  d = 1 / d;
  let h = d;
  for (let m = 1; m <= 500; m++) {
    const m2 = 2 * m;
    let aa = (m * (b - m) * x) / ((a + m2 - 1) * (a + m2));
    d = 1 + aa * d;
    if (Math.abs(d) < tiny) d = tiny;
    c = 1 + aa / c;
    if (Math.abs(c) < tiny) c = tiny;
    d = 1 / d;
    h *= d * c;
    aa = (-(a + m) * (a + b + m) * x) / ((a + m2) * (a + m2 + 1));
    d = 1 + aa * d;
    if (Math.abs(d) < tiny) d = tiny;
    c = 1 + aa / c;
    if (Math.abs(c) < tiny) c = tiny;
    d = 1 / d;
    const del = d * c;
    h *= del;
    if (Math.abs(del - 1) < 1e-16) break;
  }
  return h;
}

/** Regularized incomplete beta I_x(a, b). */
export function incompleteBeta(x: number, a: number, b: number): number {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const lbt = logGamma(a + b) - logGamma(a) - logGamma(b) + a * Math.log(x) + b * Math.log(1 - x);
  if (x < (a + 1) / (a + b + 2)) return (Math.exp(lbt) * betaCf(a, b, x)) / a;
  return 1 - (Math.exp(lbt) * betaCf(b, a, 1 - x)) / b;
}

/** CDF of Student's t with `df` degrees of freedom. */
export function tCdf(t: number, df: number): number {
  const x = df / (df + t * t);
  const tail = 0.5 * incompleteBeta(x, df / 2, 0.5);
  return t >= 0 ? 1 - tail : tail;
}

/** Quantiles already found, by p then df: a comparison's mean curves ask for the same few at hundreds of points. */
const tQuantiles = new Map<number, Map<number, number>>();

/** Quantile of Student's t (bisection on the CDF, to ~1e-12; each (p, df) computed once). */
export function tQuantile(p: number, df: number): number {
  if (p <= 0) return -Infinity;
  if (p >= 1) return Infinity;
  if (p === 0.5) return 0;
  let byDf = tQuantiles.get(p);
  if (!byDf) {
    byDf = new Map();
    tQuantiles.set(p, byDf);
  }
  let q = byDf.get(df);
  if (q === undefined) {
    q = tQuantileBisect(p, df);
    byDf.set(df, q);
  }
  return q;
}

function tQuantileBisect(p: number, df: number): number {
  let lo = -1e3;
  let hi = 1e3;
  for (let i = 0; i < 200 && hi - lo > 1e-13; i++) {
    const mid = (lo + hi) / 2;
    if (tCdf(mid, df) < p) lo = mid;
    else hi = mid;
  }
  return (lo + hi) / 2;
}

/** Regularized upper incomplete gamma Q(a, x) (series / continued fraction). */
function gammaQ(a: number, x: number): number {
  if (x <= 0) return 1;
  const gln = logGamma(a);
  if (x < a + 1) {
    let ap = a;
    let sum = 1 / a;
    let del = sum;
    for (let n = 0; n < 1000; n++) {
      ap += 1;
      del *= x / ap;
      sum += del;
      if (Math.abs(del) < Math.abs(sum) * 1e-17) break;
    }
    return 1 - sum * Math.exp(-x + a * Math.log(x) - gln);
  }
  const tiny = 1e-300;
  let b = x + 1 - a;
  let c = 1 / tiny;
  let d = 1 / b;
  let h = d;
  for (let i = 1; i < 1000; i++) {
    const an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (Math.abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (Math.abs(c) < tiny) c = tiny;
    d = 1 / d;
    const del = d * c;
    h *= del;
    if (Math.abs(del - 1) < 1e-17) break;
  }
  return Math.exp(-x + a * Math.log(x) - gln) * h;
}

/** Upper tail of the standard normal, P(Z > z). */
export function normalSf(z: number): number {
  if (z < 0) return 1 - normalSf(-z);
  return 0.5 * gammaQ(0.5, (z * z) / 2); // erfc(z/√2) / 2
}

// --- ranks and the Mann–Whitney U test ----------------------------------------

/** Ranks (1-based) of `xs`, ties getting the average of their ranks. */
export function ranks(xs: ArrayLike<number>): Float64Array {
  const idx = Array.from({ length: xs.length }, (_, i) => i).sort((a, b) => xs[a]! - xs[b]! || 0);
  const out = new Float64Array(xs.length);
  for (let i = 0; i < idx.length; ) {
    let j = i;
    while (j + 1 < idx.length && xs[idx[j + 1]!] === xs[idx[i]!]) j++;
    const r = (i + j) / 2 + 1;
    for (let k = i; k <= j; k++) out[idx[k]!] = r;
    i = j + 1;
  }
  return out;
}

export interface MannWhitney {
  /** U of the first sample (scipy's `statistic`). */
  u: number;
  /** Standardised statistic (with continuity correction); 0 when all values tie. */
  z: number;
  /** Two-sided p-value; 1 when every value ties (scipy gives NaN there). */
  p: number;
}

/**
 * Mann–Whitney U test of `x` against `y`, two-sided, normal approximation with the tie
 * correction of the variance and a continuity correction of 0.5 (scipy.stats.mannwhitneyu
 * with method='asymptotic', use_continuity=True), values equal up to rounding tied
 * ({@link snapTies}; `tolerance` 0 ties only equal values, as scipy does).
 */
export function mannWhitneyU(x: ArrayLike<number>, y: ArrayLike<number>, tolerance = TIE_TOLERANCE): MannWhitney {
  const n1 = x.length;
  const n2 = y.length;
  if (n1 === 0 || n2 === 0) return { u: NaN, z: NaN, p: NaN };
  const [xs, ys] = snapTies([x, y], tolerance) as [Float64Array, Float64Array];
  const all = new Float64Array(n1 + n2);
  all.set(xs);
  all.set(ys, n1);
  // −∞ ranks below everything; compare as numbers (−∞ − −∞ is NaN, handled by ===).
  const r = ranks(all);
  let r1 = 0;
  for (let i = 0; i < n1; i++) r1 += r[i]!;
  const u1 = r1 - (n1 * (n1 + 1)) / 2;
  const u2 = n1 * n2 - u1;
  const n = n1 + n2;
  // Tie correction: Σ (t³ − t) over groups of tied values.
  const sorted = Array.from(all).sort((a, b) => (a === b ? 0 : a - b));
  let ties = 0;
  for (let i = 0; i < sorted.length; ) {
    let j = i;
    while (j + 1 < sorted.length && sorted[j + 1] === sorted[i]) j++;
    const t = j - i + 1;
    ties += t * t * t - t;
    i = j + 1;
  }
  const mu = (n1 * n2) / 2;
  const sigma = Math.sqrt(((n1 * n2) / 12) * (n + 1 - ties / (n * (n - 1))));
  if (!(sigma > 0)) return { u: u1, z: 0, p: 1 };
  const u = Math.max(u1, u2);
  const z = (u - mu - 0.5) / sigma;
  const p = Math.min(1, 2 * normalSf(z));
  return { u: u1, z, p };
}

/** Below this many runs per sample the rank tests can hardly reject anything: reports warn. */
export const MIN_RUNS_FOR_TESTS = 5;

export { holm, holmMatrix } from './holm';
export { snapTies, TIE_TOLERANCE } from './ties';
export { effectMagnitude, varghaDelaneyA } from './effect';
export { fixedTarget, hittingTime, targetEcdf, type TargetResult, type Trajectory } from './fixed-target';
export { kendallTauB } from './kendall';
export { findPlateau, onPlateau, type Plateau, type PlateauEscapes, type PlateauFate, plateauEscapes, plateauFate } from './plateau';
export {
  type AblatedPreset,
  type AblationComparison,
  compareAblation,
  type RankChange,
  type RunFinal,
  type VerdictChange,
} from './ablation';
