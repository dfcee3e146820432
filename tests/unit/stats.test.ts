/**
 * Statistics against reference values. Mann–Whitney U and t quantiles: computed with
 * SciPy 1.17.1 (`scipy.stats.mannwhitneyu(x, y, alternative='two-sided',
 * method='asymptotic', use_continuity=True)` and `scipy.stats.t.ppf(0.975, df)`),
 * hard-coded here with the inputs; Holm with statsmodels 0.15.0.
 */
import { describe, expect, it } from 'vitest';
import {
  effectMagnitude,
  fixedTarget,
  hittingTime,
  holm,
  holmMatrix,
  mannWhitneyU,
  mean,
  meanCI,
  median,
  normalSf,
  quantile,
  ranks,
  sd,
  snapTies,
  summarize,
  targetEcdf,
  tQuantile,
  type Trajectory,
  varghaDelaneyA,
} from '../../web/src/stats/index';

describe('Mann–Whitney U (scipy asymptotic, tie + continuity correction)', () => {
  const cases: [number[], number[], number, number][] = [
    [[1, 2, 3, 4, 5], [6, 7, 8, 9, 10], 0.0, 0.012185780355344813],
    [[1.5, 2.5, 2.5, 4, 7, 7], [2.5, 3, 7, 8, 9, 9, 10], 8.0, 0.07057406795683314],
    [[19, 22, 16, 29, 24], [20, 11, 17, 12], 17.0, 0.11134688653314041],
    [[3.1, 2.2, 5.6, 4.4, 1.0, 3.3, 2.9, 4.8, 5.1, 3.7], [2.0, 1.1, 3.0, 2.5, 1.9, 4.0, 0.7, 2.2, 2.8, 1.5], 81.5, 0.019064814681934283],
    [[1, 1, 1, 2, 2], [1, 2, 2, 3, 3, 3], 5.5, 0.08170717972378905],
  ];
  it.each(cases)('%j vs %j', (x, y, u, p) => {
    const r = mannWhitneyU(x, y);
    expect(r.u).toBe(u);
    expect(r.p).toBeCloseTo(p, 12);
    // Symmetric p, complementary U.
    const back = mannWhitneyU(y, x);
    expect(back.p).toBeCloseTo(p, 12);
    expect(back.u).toBe(x.length * y.length - u);
  });

  it('gives p = 1 when every value ties, and handles −∞ (runs with nothing valid)', () => {
    expect(mannWhitneyU([2, 2, 2], [2, 2]).p).toBe(1);
    const r = mannWhitneyU([-Infinity, -Infinity, 1], [2, 3, 4]);
    expect(r.u).toBe(0);
    expect(r.p).toBeGreaterThan(0);
    expect(r.p).toBeLessThan(0.1);
  });
});

describe('t quantiles and confidence intervals', () => {
  it.each([
    [1, 12.706204736174694],
    [2, 4.302652729749462],
    [5, 2.5705818356363146],
    [9, 2.262157162798205],
    [29, 2.045229642132703],
    [100, 1.9839715185235518],
  ])('t(0.975, %i)', (df, q) => {
    expect(tQuantile(0.975, df)).toBeCloseTo(q, 10);
  });

  it('normal tail', () => {
    expect(normalSf(0)).toBeCloseTo(0.5, 15);
    expect(normalSf(1.959963984540054)).toBeCloseTo(0.025, 14);
    expect(normalSf(-1)).toBeCloseTo(0.8413447460685429, 14);
    expect(normalSf(6)).toBeCloseTo(9.865876450376946e-10, 20);
  });

  it('mean CI of 10 values uses t with 9 degrees of freedom', () => {
    const xs = [3.1, 2.2, 5.6, 4.4, 1.0, 3.3, 2.9, 4.8, 5.1, 3.7];
    const [lo, hi] = meanCI(xs);
    const half = (2.262157162798205 * sd(xs)) / Math.sqrt(10);
    expect(lo).toBeCloseTo(mean(xs) - half, 10);
    expect(hi).toBeCloseTo(mean(xs) + half, 10);
    expect(meanCI([4])).toEqual([4, 4]);
  });
});

describe('summaries', () => {
  it('mean, sd (n − 1), median, quantiles (numpy type 7)', () => {
    const xs = [4, 1, 3, 2];
    expect(mean(xs)).toBe(2.5);
    expect(sd(xs)).toBeCloseTo(1.2909944487358056, 14);
    expect(median(xs)).toBe(2.5);
    expect(median([5, 1, 3])).toBe(3);
    expect(quantile(xs, 0.25)).toBe(1.75);
    const s = summarize(xs);
    expect([s.n, s.min, s.max]).toEqual([4, 1, 4]);
  });

  it('ranks average ties', () => {
    expect(Array.from(ranks([10, 20, 10, 30, 20, 20]))).toEqual([1.5, 4, 1.5, 6, 4, 4]);
  });
});

describe('Holm adjustment (reference: statsmodels 0.15.0 multipletests(p, method="holm"), as R p.adjust)', () => {
  it.each([
    [
      [0.01, 0.04, 0.03, 0.005],
      [0.03, 0.06, 0.06, 0.02],
    ],
    [
      [0.2, 0.001, 0.04, 0.04, 0.5, 0.03, 0.9],
      [0.6000000000000001, 0.007, 0.2, 0.2, 1.0, 0.18, 1.0],
    ],
    [
      [0.01, 0.02, 0.03, 0.04, 0.05],
      [0.05, 0.08, 0.09, 0.09, 0.09],
    ],
  ])('%j', (p, want) => {
    const got = Array.from(holm(p));
    for (const [i, v] of got.entries()) expect(v).toBeCloseTo(want[i]!, 14);
  });

  it('leaves NaN out of the family, and adjusts each pair of a matrix once', () => {
    expect(Array.from(holm([0.01, Number.NaN, 0.04]))).toEqual([0.02, Number.NaN, 0.04]);
    const m = holmMatrix([
      [null, 0.01, 0.04],
      [0.01, null, 0.03],
      [0.04, 0.03, null],
    ]);
    expect(m[0]![1]).toBeCloseTo(0.03, 15);
    expect(m[1]![2]).toBeCloseTo(0.06, 15);
    expect(m[2]![0]).toBeCloseTo(0.06, 15);
    expect(m[1]![1]).toBeNull();
  });
});

describe('ties up to rounding', () => {
  // The jump's plateau as runs end on it: the same motion, its height rounded differently.
  const plateau = [0.6577168188550239, 0.6577168188550238, 0.6577168188556075, 0.6577168188550236];
  const above = [0.6577168188550239, 0.6597, 0.7058, 1.5];

  it('groups values within the tolerance of their group’s smallest, keeps −∞ and real differences', () => {
    const [a, b] = snapTies([plateau, [0.65771682, -Infinity, 0.6577168188550236]]);
    expect(Array.from(a!)).toEqual([0.6577168188550236, 0.6577168188550236, 0.6577168188550236, 0.6577168188550236]);
    // 0.65771682 is 1.7e-9 relative above the group: its own value.
    expect(Array.from(b!)).toEqual([0.65771682, -Infinity, 0.6577168188550236]);
    // A chain of small steps does not drift: each is measured from the group's first value.
    const chain = Array.from(snapTies([[1, 1 + 6e-10, 1 + 12e-10, 1 + 18e-10]])[0]!);
    expect(chain).toEqual([1, 1, 1 + 12e-10, 1 + 12e-10]);
  });

  it('the rank test and A12 tie them; tolerance 0 orders them as scipy does', () => {
    const other = [0.6577168188550239, 0.6577168188550239, 0.6577168188550239, 0.6577168188550239];
    expect(mannWhitneyU(plateau, other).p).toBe(1);
    expect(varghaDelaneyA(plateau, other)).toBe(0.5);
    // Exact comparison: ...0239 ties, the rest order by their last bits.
    expect(mannWhitneyU(plateau, other, 0).p).toBeLessThan(1);
    expect(varghaDelaneyA(plateau, other, 0)).toBeCloseTo(0.375, 15);
    // Real differences count as before.
    // The first of `above` ties all four (2 of 16), the other three beat all four (12 of 16).
    expect(varghaDelaneyA(above, plateau)).toBe(14 / 16);
  });
});

describe('Vargha–Delaney A12', () => {
  it('is the Mann–Whitney U over m·n (reference: scipy 1.17.1 mannwhitneyu(x, y).statistic / (m n))', () => {
    const x = [1.2, 3.4, 2.2, 5.0, 2.2];
    const y = [2.2, 0.5, 1.1, 4.0];
    expect(varghaDelaneyA(x, y)).toBeCloseTo(0.7, 15);
    expect(varghaDelaneyA(y, x)).toBeCloseTo(0.3, 15);
    expect(varghaDelaneyA(x, y)).toBeCloseTo(mannWhitneyU(x, y).u / (x.length * y.length), 15);
  });

  it('has the paper’s magnitudes and handles −∞ and empty samples', () => {
    expect(varghaDelaneyA([1, 2], [1, 2])).toBe(0.5);
    expect(varghaDelaneyA([0], [-Infinity])).toBe(1);
    expect(varghaDelaneyA([], [1])).toBeNaN();
    expect([0.5, 0.57, 0.35, 0.8, 0.29].map(effectMagnitude)).toEqual(['negligible', 'small', 'medium', 'large', 'large']);
    expect(effectMagnitude(0.64)).toBe('medium');
  });
});

describe('fixed-target analysis', () => {
  const run = (best: number[], budget = 400): Trajectory => ({ evaluations: [100, 200, 300, 400], best, budget });
  const runs = [run([0.5, 0.7, 1.0, 1.6]), run([0.6, 1.6, 1.7, 1.8]), run([0.5, 0.5, 0.5, 0.5])];

  it('hitting times, hits, median and the expected running time', () => {
    expect(hittingTime(runs[0]!, 1.5)).toBe(400);
    expect(hittingTime(runs[2]!, 1.5)).toBeNull();
    const [leave, high] = fixedTarget(runs, [0.6, 1.5]);
    expect(leave).toEqual({ target: 0.6, hits: 2, runs: 3, medianHit: 150, ert: (200 + 100 + 400) / 2 });
    expect(high).toEqual({ target: 1.5, hits: 2, runs: 3, medianHit: 300, ert: (400 + 200 + 400) / 2 });
    expect(fixedTarget([runs[2]!], [1])[0]!.ert).toBe(Infinity);
  });

  it('hitting times by bisection are the first evaluation at or above the target, on plateaus and −∞ starts', () => {
    let seed = 7;
    const next = (): number => {
      seed = (seed * 1103515245 + 12345) % 2 ** 31;
      return seed / 2 ** 31;
    };
    for (let trial = 0; trial < 200; trial++) {
      const n = 1 + Math.floor(next() * 60);
      const best: number[] = [];
      let v = next() < 0.3 ? -Infinity : next();
      for (let i = 0; i < n; i++) {
        if (next() < 0.3) v = Math.max(v, 0) + Math.round(next() * 4) / 4; // plateaus, repeated values
        best.push(v);
      }
      const r: Trajectory = { evaluations: best.map((_, i) => 10 * (i + 1)), best, budget: 10 * n };
      const linear = (t: number): number | null => {
        const i = best.findIndex((b) => b >= t);
        return i < 0 ? null : r.evaluations[i]!;
      };
      for (const t of [...best, -Infinity, -1, 0, 0.1, 2, 100, Infinity])
        expect(hittingTime(r, t), `trial ${trial}, target ${t}`).toBe(linear(t));
    }
    expect(hittingTime({ evaluations: [], best: [], budget: 0 }, 0)).toBeNull();
  });

  it('the ECDF over (run, target) pairs', () => {
    // Pairs: 6; hits at 200 (run 0, 0.6), 100 (run 1, 0.6), 400 (run 0, 1.5), 200 (run 1, 1.5).
    expect(targetEcdf(runs, [0.6, 1.5], [50, 100, 200, 399, 400])).toEqual([0, 1 / 6, 3 / 6, 3 / 6, 4 / 6]);
  });
});
