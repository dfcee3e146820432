/**
 * The numbers of the Compare view, derived from the finished runs: mean best-so-far
 * curves with 95% confidence bands, final-fitness distributions (for the box plot and the
 * summary table) and pairwise Mann–Whitney U tests. Pure.
 *
 * The statistics themselves (mean, sd, median, confidence interval, Mann–Whitney U) are
 * web/src/stats/, shared with the CLI's reports; {@link StatsLib} is the
 * part used here, passed in so these functions stay testable with any implementation.
 */
import type { CompareRun, CompareState } from './compare';
import { sampleGrid } from './curve';
import {
  fixedTarget,
  holm,
  MIN_RUNS_FOR_TESTS,
  mannWhitneyU,
  mean,
  meanCI,
  median,
  quantile,
  sd,
  type TargetResult,
  targetEcdf,
  type Trajectory,
  varghaDelaneyA,
} from '../stats';

export interface StatsLib {
  mean(xs: readonly number[]): number;
  sd(xs: readonly number[]): number;
  median(xs: readonly number[]): number;
  /** 95% confidence interval of the mean. */
  ci95(xs: readonly number[]): [number, number];
  /** Quantile q ∈ [0, 1], linear interpolation between order statistics (type 7). */
  quantile(xs: readonly number[], q: number): number;
  /** Two-sided p-value of the Mann–Whitney U test of a against b. */
  mannWhitneyP(a: readonly number[], b: readonly number[]): number;
  /** Holm-adjusted p-values of a family of tests, in the order given. */
  holm(p: readonly number[]): ArrayLike<number>;
  /** Vargha–Delaney A of a over b: P(a > b) + ½ P(a = b). */
  a12(a: readonly number[], b: readonly number[]): number;
}

/** The statistics of web/src/stats/, shared with the CLI's reports. */
export const STATS: StatsLib = {
  mean,
  sd,
  median,
  quantile,
  ci95: (xs) => meanCI(xs, 0.95),
  mannWhitneyP: (a, b) => mannWhitneyU(a, b).p,
  holm,
  a12: varghaDelaneyA,
};

export interface PresetSummary {
  preset: string;
  runs: number;
  /** Final fitness of each run (seed order); invalid runs (−∞) excluded from the numbers. */
  finals: number[];
  invalidRuns: number;
  invalidEvaluations: number;
  mean: number;
  sd: number;
  median: number;
  ci: [number, number];
  min: number;
  q1: number;
  q3: number;
  max: number;
}

/** Finished runs grouped by preset, in the order of `presets`. */
export function runsByPreset(state: Pick<CompareState, 'results' | 'presets'>): Map<string, CompareRun[]> {
  const out = new Map<string, CompareRun[]>(state.presets.map((p) => [p, []]));
  for (const r of Object.values(state.results)) out.get(r.preset)?.push(r);
  for (const runs of out.values()) runs.sort((a, b) => a.seed - b.seed);
  return out;
}

export function summarizePresets(groups: Map<string, CompareRun[]>, stats: StatsLib): PresetSummary[] {
  const out: PresetSummary[] = [];
  for (const [preset, runs] of groups) {
    if (runs.length === 0) continue;
    const finals = runs.map((r) => r.bestFitness).filter(Number.isFinite);
    const n = finals.length;
    out.push({
      preset,
      runs: runs.length,
      finals,
      invalidRuns: runs.length - n,
      invalidEvaluations: runs.reduce((s, r) => s + r.invalid, 0),
      mean: n ? stats.mean(finals) : NaN,
      sd: n > 1 ? stats.sd(finals) : NaN,
      median: n ? stats.median(finals) : NaN,
      ci: n > 1 ? stats.ci95(finals) : [NaN, NaN],
      min: n ? Math.min(...finals) : NaN,
      q1: n ? stats.quantile(finals, 0.25) : NaN,
      q3: n ? stats.quantile(finals, 0.75) : NaN,
      max: n ? Math.max(...finals) : NaN,
    });
  }
  return out;
}

/** Best first: by mean final fitness, then by name. */
export const rankSummaries = (s: PresetSummary[]): PresetSummary[] =>
  [...s].sort((a, b) => (b.mean === a.mean ? a.preset.localeCompare(b.preset) : (b.mean || -Infinity) - (a.mean || -Infinity)));

export interface MeanCurve {
  preset: string;
  /** Mean, lower and upper 95% bound at each x of the grid (null where no run is valid yet). */
  mean: (number | null)[];
  lo: (number | null)[];
  hi: (number | null)[];
}

export interface MeanCurves {
  /** Evaluation counts (1-based). */
  x: number[];
  curves: MeanCurve[];
}

/**
 * Mean best-so-far over the runs of each preset at the sample grid, with a 95%
 * confidence band. At each x, runs still at −∞ (nothing valid found yet) are left out;
 * a point with no valid run is null (a gap in the chart). A run shorter than x (stopped
 * early) counts with its last value.
 */
export function meanCurves(groups: Map<string, CompareRun[]>, budget: number, stats: StatsLib, points = 400): MeanCurves {
  const x = sampleGrid(budget, points);
  const curves: MeanCurve[] = [];
  for (const [preset, runs] of groups) {
    if (runs.length === 0) continue;
    const mean: (number | null)[] = [];
    const lo: (number | null)[] = [];
    const hi: (number | null)[] = [];
    for (const n of x) {
      const vals: number[] = [];
      for (const r of runs) {
        if (r.curve.length === 0) continue;
        const v = r.curve[Math.min(n, r.curve.length) - 1]!;
        if (Number.isFinite(v)) vals.push(v);
      }
      if (vals.length === 0) {
        mean.push(null);
        lo.push(null);
        hi.push(null);
        continue;
      }
      const m = stats.mean(vals);
      mean.push(m);
      if (vals.length > 1) {
        const [a, b] = stats.ci95(vals);
        lo.push(a);
        hi.push(b);
      } else {
        lo.push(m);
        hi.push(m);
      }
    }
    curves.push({ preset, mean, lo, hi });
  }
  return { x, curves };
}

export interface PairTest {
  a: string;
  b: string;
  /** Raw two-sided p of the Mann–Whitney U test. */
  p: number;
  /** p adjusted by Holm's method over the k(k − 1)/2 distinct pairs. */
  holm: number;
  /** Vargha–Delaney A of a over b (0.5: no effect). */
  a12: number;
  /** +1 when a's median is higher, −1 when lower, 0 when equal. */
  direction: number;
}

/**
 * Mann–Whitney U between every pair of presets (a ≠ b), on valid final fitness, with the
 * Holm-adjusted p (each unordered pair counted once in the family) and the A12 effect size.
 */
export function pairwiseTests(summaries: PresetSummary[], stats: StatsLib): PairTest[] {
  const out: PairTest[] = [];
  const testable = (x: PresetSummary): boolean => x.finals.length > 0;
  const pairs: [PresetSummary, PresetSummary][] = [];
  summaries.forEach((a, i) => {
    for (const b of summaries.slice(i + 1)) pairs.push([a, b]);
  });
  const raw = pairs.map(([a, b]) => (testable(a) && testable(b) ? stats.mannWhitneyP(a.finals, b.finals) : NaN));
  const adjusted = stats.holm(raw);
  pairs.forEach(([a, b], k) => {
    const a12 = testable(a) && testable(b) ? stats.a12(a.finals, b.finals) : NaN;
    const p = raw[k]!;
    const holmP = adjusted[k]!;
    out.push({ a: a.preset, b: b.preset, p, holm: holmP, a12, direction: Math.sign(a.median - b.median) || 0 });
    out.push({ a: b.preset, b: a.preset, p, holm: holmP, a12: 1 - a12, direction: Math.sign(b.median - a.median) || 0 });
  });
  return out;
}

/**
 * With few runs the rank test cannot find a difference: with n runs on each side the
 * smallest two-sided p is 2 / C(2n, n) (0.1 at n = 3, 0.029 at 4, 0.008 at 5).
 */
export function fewRunsWarning(presets: readonly { runs: number }[]): string {
  const least = Math.min(...presets.map((p) => p.runs));
  if (!(least < MIN_RUNS_FOR_TESTS)) return '';
  return ` Careful: ${least} run${least === 1 ? '' : 's'} per preset is too few for this test (with ${least} against ${least}, even runs that do not overlap at all have an exact p of ${(2 / binomial(2 * least, least)).toPrecision(2)}); run at least 10.`;
}

function binomial(n: number, k: number): number {
  let c = 1;
  for (let i = 1; i <= k; i++) c = (c * (n - k + i)) / i;
  return c;
}

/** The fixed-target view of a comparison: per preset and target, and the ECDF over the targets. */
export interface FixedTargetView {
  targets: number[];
  rows: { preset: string; results: TargetResult[] }[];
  /** Evaluation counts of the ECDF (log-spaced from 1 to the budget). */
  x: number[];
  /** Per preset: the fraction of (run, target) pairs reached by each x. */
  ecdf: { preset: string; y: number[] }[];
}

/**
 * Targets for a comparison when the user names none: the 25th, 50th, 75th and 90th
 * percentiles of every run's final fitness, to 3 significant digits, without repeats.
 */
export function defaultTargets(groups: Map<string, CompareRun[]>, stats: StatsLib): number[] {
  const finals = [...groups.values()]
    .flat()
    .map((r) => r.bestFitness)
    .filter(Number.isFinite);
  if (finals.length === 0) return [];
  const qs = [0.25, 0.5, 0.75, 0.9].map((q) => Number(stats.quantile(finals, q).toPrecision(3)));
  return [...new Set(qs)];
}

/** Fixed-target statistics of every preset's runs (their per-evaluation curves). */
export function fixedTargetView(groups: Map<string, CompareRun[]>, budget: number, targets: number[], points = 200): FixedTargetView {
  const x: number[] = [];
  for (let i = 0; i < points; i++) {
    const v = Math.round(budget ** (i / (points - 1)));
    if (x.length === 0 || v > x[x.length - 1]!) x.push(v);
  }
  const rows: FixedTargetView['rows'] = [];
  const ecdf: FixedTargetView['ecdf'] = [];
  // Every curve has one value per evaluation: their evaluation counts are 1, 2, 3, …
  let longest = 0;
  for (const runs of groups.values()) for (const r of runs) longest = Math.max(longest, r.curve.length);
  const counts = new Float64Array(longest);
  for (let i = 0; i < longest; i++) counts[i] = i + 1;
  for (const [preset, runs] of groups) {
    const trajectories: Trajectory[] = runs.map((r) => ({
      evaluations: counts.subarray(0, r.curve.length),
      best: r.curve,
      budget: r.evaluations,
    }));
    rows.push({ preset, results: fixedTarget(trajectories, targets) });
    ecdf.push({ preset, y: targetEcdf(trajectories, targets, x) });
  }
  return { targets, rows, x, ecdf };
}
