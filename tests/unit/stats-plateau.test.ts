/**
 * Plateau escapes, Kendall's τ-b (reference: scipy 1.17.1 `scipy.stats.kendalltau`) and the
 * comparison of an ablation with its base study.
 */
import { describe, expect, it } from 'vitest';
import {
  compareAblation,
  findPlateau,
  holm,
  kendallTauB,
  type Plateau,
  plateauEscapes,
  plateauFate,
  type RunFinal,
  type Trajectory,
} from '../../web/src/stats/index';

const grid = [100, 200, 300, 400, 500];
const run = (...best: number[]): Trajectory => ({ evaluations: grid, best, budget: 500 });

describe('plateaus', () => {
  it('is the value most runs end on, within the tolerance', () => {
    const finals = [0.6577, 0.6577000001, 0.65769999, 1.7, 1.76, 0.9, 0.6577, 1.2, 1.1, 0.3];
    const p = findPlateau(finals)!;
    expect(p.runs).toBe(4);
    expect(Math.abs(p.value - 0.6577)).toBeLessThan(1e-7);
  });

  it('is none when no value gathers enough runs', () => {
    expect(findPlateau([1, 2, 3, 4, 5, 1.0000001])).toBeNull(); // two runs
    const spread = (n: number): number[] => Array.from({ length: n }, (_, i) => i + 1);
    expect(findPlateau([...spread(100), 7, 7, 7])).toBeNull(); // 4 of 103 runs, under 5%
    expect(findPlateau([...spread(100), 7, 7, 7], { minShare: 0.03 })!.runs).toBe(4);
    expect(findPlateau([...spread(40), 7, 7])!.runs).toBe(3); // 3 of 42 runs
    expect(findPlateau([Number.NEGATIVE_INFINITY, Number.NEGATIVE_INFINITY, Number.NEGATIVE_INFINITY])).toBeNull();
  });

  it('tells each run apart: escaped, stuck, passed, below', () => {
    const p: Plateau = { value: 0.66, runs: 3, tolerance: 1e-4 };
    expect(plateauFate(p, run(0.5, 0.66, 0.66, 0.9, 1.2))).toEqual({ kind: 'escaped', reached: 200, left: 400 });
    expect(plateauFate(p, run(0.66, 0.66, 0.66, 0.66, 0.66))).toEqual({ kind: 'stuck', reached: 100 });
    expect(plateauFate(p, run(0.5, 0.6, 0.9, 1, 1))).toEqual({ kind: 'passed' });
    expect(plateauFate(p, run(0.5, 0.6, 0.6, 0.6, 0.65))).toEqual({ kind: 'below' });
    // Within the tolerance is on it; just beyond is above.
    expect(plateauFate(p, run(0.660001, 0.66 * (1 + 2e-4)))).toEqual({ kind: 'escaped', reached: 100, left: 200 });
  });

  it('counts the fates, the escape rate and the median stay of a preset', () => {
    const p: Plateau = { value: 0.66, runs: 3, tolerance: 1e-4 };
    const e = plateauEscapes(p, [
      run(0.66, 0.9, 0.9, 0.9, 0.9), // stays 100
      run(0.66, 0.66, 0.66, 0.9, 0.9), // stays 300
      run(0.66, 0.66, 0.66, 0.66, 0.66),
      run(0.7, 0.8, 0.9, 1, 1),
      run(0.1, 0.1, 0.1, 0.1, 0.1),
    ]);
    expect(e).toEqual({ runs: 5, reached: 3, escaped: 2, stuck: 1, passed: 1, below: 1, escapeRate: 2 / 3, medianStay: 200 });
    expect(plateauEscapes(p, [run(0.1, 0.2, 0.3, 0.4, 0.5)]).escapeRate).toBeNull();
  });
});

describe("Kendall's τ-b (scipy.stats.kendalltau)", () => {
  const cases: [number[], number[], number][] = [
    [[1, 2, 3, 4, 5], [1, 2, 3, 4, 5], 0.9999999999999999],
    [[1, 2, 3, 4, 5], [5, 4, 3, 2, 1], -0.9999999999999999],
    [[1, 2, 3, 4, 5, 6], [2, 1, 4, 3, 6, 5], 0.6],
    [[1, 2, 2, 3, 4], [1, 3, 2, 2, 5], 0.6666666666666666],
    [[3, 1, 4, 1, 5, 9, 2, 6], [2, 7, 1, 8, 2, 8, 1, 8], 0.16051447078102563],
  ];
  it.each(cases)('%j against %j', (x, y, want) => {
    expect(kendallTauB(x, y)).toBeCloseTo(want, 14);
  });
  it('is NaN when an ordering is all ties', () => {
    expect(kendallTauB([1, 1, 1], [1, 2, 3])).toBeNaN();
  });
});

describe('ablation against its base study', () => {
  const study = (preset: string, bests: number[], seed0 = 0): RunFinal[] => bests.map((best, i) => ({ preset, seed: seed0 + i, best }));
  const base = [
    ...study('A', [3, 3.1, 2.9, 3.2, 9]), // seed 4 is not in the ablation
    ...study('B', [2, 2.1, 1.9, 2.2, 9]),
    ...study('C', [1, 1.1, 0.9, 1.2, 9]),
  ];

  it('compares each ablated preset with its base runs of the same seeds', () => {
    const c = compareAblation(base, study('C', [4, 4.1, 3.9, 4.2]));
    expect(c.seeds).toEqual([0, 1, 2, 3]);
    expect(c.presets).toHaveLength(1);
    const [p] = c.presets;
    expect(p!.base.mean).toBeCloseTo(1.05, 12);
    expect(p!.ablated.median).toBeCloseTo(4.05, 12);
    expect(p!.a12).toBe(1);
    expect(p!.holm).toBe(p!.p);
    // C moves from last to first, the others one down each.
    expect(c.baseRanking).toEqual(['A', 'B', 'C']);
    expect(c.ablatedRanking).toEqual(['C', 'A', 'B']);
    expect(c.moved).toEqual([
      { preset: 'C', from: 3, to: 1 },
      { preset: 'A', from: 1, to: 2 },
      { preset: 'B', from: 2, to: 3 },
    ]);
    expect(c.tau).toBeCloseTo(-1 / 3, 12);
  });

  it('finds no change when the option changes nothing', () => {
    const c = compareAblation(base, study('B', [2, 2.1, 1.9, 2.2]));
    expect(c.moved).toEqual([]);
    expect(c.tau).toBeCloseTo(1, 12);
    expect(c.presets[0]!.a12).toBe(0.5);
  });

  it('adjusts over the ablated presets', () => {
    const c = compareAblation(base, [...study('A', [0, 0.1, 0.2, 0.3]), ...study('B', [5, 5, 5, 5])]);
    const raw = c.presets.map((x) => x.p);
    expect(raw.every((p) => p < 0.05)).toBe(true);
    expect(c.presets.map((x) => x.holm)).toEqual(Array.from(holm(raw)));
  });

  it('names the pairs whose significant verdict the ablation changes', () => {
    const range = (from: number): number[] => Array.from({ length: 8 }, (_, i) => from + i);
    const eight = [...study('A', range(10)), ...study('B', range(0)), ...study('C', range(20))];
    // B ablated lands among A's runs: A–B loses its verdict, B–C keeps C ahead.
    const c = compareAblation(
      eight,
      study(
        'B',
        range(10).map((v, i) => v + (i % 2 ? 0.5 : -0.5)),
      ),
    );
    expect(c.significant).toEqual({ base: 3, ablated: 2, pairs: 3 });
    expect(c.verdicts).toEqual([{ pair: ['A', 'B'], base: 'A', ablated: null }]);
    // Ablated above everything: the verdict turns round.
    const turned = compareAblation(eight, study('B', range(30)));
    expect(turned.verdicts).toEqual([
      { pair: ['A', 'B'], base: 'A', ablated: 'B' },
      { pair: ['B', 'C'], base: 'C', ablated: 'B' },
    ]);
  });

  it('refuses seeds or presets the base study does not hold', () => {
    expect(() => compareAblation(base, study('C', [1, 2], 7))).toThrow(/0 of the 2 runs of C on seeds 7, 8/);
    expect(() => compareAblation(base, study('D', [1]))).toThrow(/runs of D/);
  });
});
