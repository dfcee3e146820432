/**
 * Plateaus: a fitness value that many runs of a study stop at, exactly. On the jump it is a
 * neutral network (mostly one rule active for the whole evaluation with every target at a
 * joint limit, the other rules' genes unused; docs/MODEL.md §6): a search either
 * leaves it or spends its budget there, and how often each algorithm escapes tells more
 * than its mean. The plateau is found from the data, not given, so every problem and
 * figure gets the same analysis.
 */
import type { Trajectory } from './fixed-target';

/** A fitness value runs stop at. */
export interface Plateau {
  /** The value (the cluster's median). */
  value: number;
  /** Runs whose final best is on it. */
  runs: number;
  /** Relative width of "on it": |f − value| ≤ tolerance × |value|. */
  tolerance: number;
}

/** Options of [findPlateau]. */
export interface PlateauOptions {
  /** Relative width of a cluster. Usually 1e-4: the plateau's runs agree to ~1e-12. */
  tolerance?: number;
  /** Fewest runs, and least share of all runs, ending on a value for it to be a plateau. */
  minRuns?: number;
  minShare?: number;
}

/**
 * The value the most runs end on (within a relative tolerance), if at least `minRuns` runs
 * and `minShare` of all do; otherwise null (the runs spread out, there is no plateau).
 */
export function findPlateau(finals: readonly number[], options: PlateauOptions = {}): Plateau | null {
  const { tolerance = 1e-4, minRuns = 3, minShare = 0.05 } = options;
  const xs = finals.filter(Number.isFinite).sort((a, b) => a - b);
  let best: number[] = [];
  for (let i = 0, j = 0; i < xs.length; i++) {
    // The widest window [i, j) whose values lie within the tolerance of its first.
    if (j < i) j = i;
    while (j < xs.length && xs[j]! - xs[i]! <= tolerance * Math.abs(xs[i]!)) j++;
    if (j - i > best.length) best = xs.slice(i, j);
  }
  if (best.length < minRuns || best.length < minShare * finals.length) return null;
  const value = best[Math.floor((best.length - 1) / 2)]!;
  return { value, runs: best.length, tolerance };
}

/** What one run did with a plateau. */
export type PlateauFate =
  /** It reached the plateau and ended above it. */
  | { kind: 'escaped'; reached: number; left: number }
  /** It reached the plateau and ended on it. */
  | { kind: 'stuck'; reached: number }
  /** It was never on the plateau at a checkpoint and ended above it. */
  | { kind: 'passed' }
  /** It never reached the plateau. */
  | { kind: 'below' };

/** Whether `f` is on the plateau. */
export function onPlateau(p: Plateau, f: number): boolean {
  return Math.abs(f - p.value) <= p.tolerance * Math.abs(p.value);
}

/**
 * A run's fate: where its best-so-far first sat on the plateau (`reached`, evaluations) and
 * first rose above it after that (`left`), on the run's checkpoint grid.
 */
export function plateauFate(p: Plateau, run: Trajectory): PlateauFate {
  const above = (f: number): boolean => f > p.value && !onPlateau(p, f);
  let reached: number | null = null;
  for (let i = 0; i < run.best.length; i++) {
    const f = run.best[i]!;
    if (reached === null && onPlateau(p, f)) reached = run.evaluations[i]!;
    else if (reached !== null && above(f)) return { kind: 'escaped', reached, left: run.evaluations[i]! };
  }
  if (reached !== null) return { kind: 'stuck', reached };
  const last = run.best.length > 0 ? run.best[run.best.length - 1]! : Number.NEGATIVE_INFINITY;
  return above(last) ? { kind: 'passed' } : { kind: 'below' };
}

/** A preset's runs against a plateau. */
export interface PlateauEscapes {
  runs: number;
  /** Runs that were on it at some checkpoint. */
  reached: number;
  escaped: number;
  stuck: number;
  /** Ended above without being on it at a checkpoint. */
  passed: number;
  below: number;
  /** escaped / reached (null when none reached it). */
  escapeRate: number | null;
  /** Median evaluations spent on the plateau by the runs that left it (null if none did). */
  medianStay: number | null;
}

/** Count the fates of `runs`. */
export function plateauEscapes(p: Plateau, runs: readonly Trajectory[]): PlateauEscapes {
  const fates = runs.map((r) => plateauFate(p, r));
  const count = (k: PlateauFate['kind']): number => fates.filter((f) => f.kind === k).length;
  const stays = fates.flatMap((f) => (f.kind === 'escaped' ? [f.left - f.reached] : [])).sort((a, b) => a - b);
  const escaped = count('escaped');
  const reached = escaped + count('stuck');
  const mid = stays.length / 2;
  return {
    runs: runs.length,
    reached,
    escaped,
    stuck: count('stuck'),
    passed: count('passed'),
    below: count('below'),
    escapeRate: reached > 0 ? escaped / reached : null,
    medianStay: stays.length === 0 ? null : stays.length % 2 ? stays[Math.floor(mid)]! : (stays[mid - 1]! + stays[mid]!) / 2,
  };
}
