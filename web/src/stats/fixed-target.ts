/**
 * Fixed-target analysis of best-so-far curves, as IOHprofiler and COCO report it (Doerr et
 * al. 2018, "IOHprofiler: a benchmarking and profiling tool for iterative optimization
 * heuristics"; Hansen et al., COCO's expected running time): for a target fitness, how
 * many runs reach it, after how many evaluations, and the empirical cumulative
 * distribution of those hitting times, aggregated over several targets.
 */

/** A run's best-so-far at given evaluation counts (ascending), e.g. a study's checkpoints. */
export interface Trajectory {
  evaluations: ArrayLike<number>;
  best: ArrayLike<number>;
  /** Evaluations the run was given (its budget). */
  budget: number;
}

/**
 * Evaluations after which the run's best first reaches `target` (≥), or null if it never
 * does. With checkpoints every c evaluations the answer is rounded up to a checkpoint.
 * A best-so-far never falls, so the first value at or above the target is found by
 * bisection (a comparison's curves hold a value per evaluation, 40,000 and more).
 */
export function hittingTime(run: Trajectory, target: number): number | null {
  let lo = 0;
  let hi = run.best.length; // the first index at or above the target is in [lo, hi]
  while (lo < hi) {
    const mid = (lo + hi) >>> 1;
    if (run.best[mid]! >= target) hi = mid;
    else lo = mid + 1;
  }
  return lo < run.best.length ? run.evaluations[lo]! : null;
}

export interface TargetResult {
  target: number;
  /** Runs that reached the target, and all runs. */
  hits: number;
  runs: number;
  /** Median hitting time of the runs that reached it (null if none did). */
  medianHit: number | null;
  /**
   * Expected running time (COCO's ERT): evaluations spent by all runs until they hit the
   * target or used their budget, divided by the hits; ∞ when none hit.
   */
  ert: number;
}

/** Per target: how many runs reach it, their median hitting time and the ERT. */
export function fixedTarget(runs: readonly Trajectory[], targets: readonly number[]): TargetResult[] {
  return targets.map((target) => {
    const times = runs.map((r) => hittingTime(r, target));
    const hit = times.filter((t): t is number => t !== null).sort((a, b) => a - b);
    const spent = runs.reduce((s, r, i) => s + (times[i] ?? r.budget), 0);
    const medianHit =
      hit.length === 0 ? null : hit.length % 2 ? hit[(hit.length - 1) / 2]! : (hit[hit.length / 2 - 1]! + hit[hit.length / 2]!) / 2;
    return { target, hits: hit.length, runs: runs.length, medianHit, ert: hit.length > 0 ? spent / hit.length : Number.POSITIVE_INFINITY };
  });
}

/**
 * The ECDF of hitting times aggregated over (run, target) pairs, as IOHprofiler draws it:
 * at each of `at` (evaluation counts), the fraction of pairs whose target was reached by
 * then.
 */
export function targetEcdf(runs: readonly Trajectory[], targets: readonly number[], at: readonly number[]): number[] {
  const times: number[] = [];
  let pairs = 0;
  for (const r of runs) {
    for (const t of targets) {
      pairs++;
      const h = hittingTime(r, t);
      if (h !== null) times.push(h);
    }
  }
  times.sort((a, b) => a - b);
  let k = 0;
  return at.map((e) => {
    while (k < times.length && times[k]! <= e) k++;
    return pairs === 0 ? Number.NaN : k / pairs;
  });
}
