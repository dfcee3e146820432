/**
 * Statistics against reference values. Mann–Whitney U and t quantiles: computed with
 * SciPy 1.17.1 (`scipy.stats.mannwhitneyu(x, y, alternative='two-sided',
 * method='asymptotic', use_continuity=True)` and `scipy.stats.t.ppf(0.975, df)`),
 * hard-coded here with the inputs.
 */
import { describe, expect, it } from 'vitest';
import { mannWhitneyU, mean, meanCI, median, normalSf, quantile, ranks, sd, summarize, tQuantile } from '../../web/src/stats/index';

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
