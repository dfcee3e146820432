/** The Compare view's numbers and exports: mean curves, summaries, tests, SVG and CSV. */
import { describe, expect, it } from 'vitest';
import type { CompareRun } from '../../web/src/app/compare';
import {
  defaultTargets,
  fewRunsWarning,
  fixedTargetView,
  meanCurves,
  pairwiseTests,
  rankSummaries,
  runsByPreset,
  STATS,
  summarizePresets,
} from '../../web/src/app/summary';
import { renderEcdfSvg } from '../../web/src/report/ecdf-svg';
import { parseTargets } from '../../web/src/ui/compare-targets';
import { comparisonCsv, csvRows } from '../../web/src/plot/csv';
import { boxPlotSvg, comparisonFigureSvg, escapeXml, logTicks, meanChartSvg, niceTicks, shortCount } from '../../web/src/plot/svg';

const run = (preset: string, seed: number, values: number[]): CompareRun => ({
  preset,
  seed,
  curve: Float64Array.from(values),
  bestFitness: values.at(-1)!,
  invalid: values.filter((v) => v === -Infinity).length,
  evaluations: values.length,
});

const results: Record<string, CompareRun> = {
  'A#1': run('A', 0, [-Infinity, 1, 2, 3]),
  'A#2': run('A', 1, [1, 1, 3, 5]),
  'A#3': run('A', 2, [2, 2, 2, 4]),
  'B#1': run('B', 0, [0, 0, 1, 1]),
  'B#2': run('B', 1, [0, 1, 1, 1]),
  'B#3': run('B', 2, [0, 0, 0, 2]),
};
const state = { results, presets: ['A', 'B'] };

describe('comparison numbers', () => {
  it('group runs by preset in seed order and summarise the final fitness', () => {
    const groups = runsByPreset(state);
    expect(groups.get('A')!.map((r) => r.seed)).toEqual([0, 1, 2]);
    const [a, b] = summarizePresets(groups, STATS);
    expect(a).toMatchObject({
      preset: 'A',
      runs: 3,
      finals: [3, 5, 4],
      mean: 4,
      median: 4,
      min: 3,
      max: 5,
      q1: 3.5,
      q3: 4.5,
      invalidEvaluations: 1,
    });
    expect(a!.sd).toBeCloseTo(1, 12);
    expect(a!.ci[0]).toBeLessThan(4);
    expect(a!.ci[1]).toBeGreaterThan(4);
    expect(b!.mean).toBeCloseTo(4 / 3, 12);
    expect(rankSummaries([b!, a!]).map((s) => s.preset)).toEqual(['A', 'B']);
  });

  it('average best-so-far curves at the sample grid, leaving out runs still at −∞', () => {
    const m = meanCurves(runsByPreset(state), 4, STATS);
    expect(m.x).toEqual([1, 2, 3, 4]);
    const a = m.curves[0]!;
    expect(a.mean[0]).toBe(1.5); // (1 + 2) / 2: run 1 has nothing valid yet
    expect(a.mean[3]).toBe(4);
    expect(a.lo[3]!).toBeLessThan(4);
    expect(a.hi[3]!).toBeGreaterThan(4);
    const none = meanCurves(new Map([['C', [run('C', 0, [-Infinity, -Infinity])]]]), 2, STATS);
    expect(none.curves[0]!.mean).toEqual([null, null]);
  });

  it('tests every pair with Mann–Whitney U and says which way it goes', () => {
    const s = summarizePresets(runsByPreset(state), STATS);
    const t = pairwiseTests(s, STATS);
    expect(t).toHaveLength(2);
    const ab = t.find((x) => x.a === 'A')!;
    expect(ab.direction).toBe(1);
    expect(ab.p).toBeGreaterThan(0);
    expect(ab.p).toBeLessThan(0.2);
    expect(t.find((x) => x.a === 'B')!.p).toBe(ab.p);
    // One pair: Holm leaves its p as it is; A12 of B over A is 1 − A12 of A over B.
    expect(ab.holm).toBe(ab.p);
    expect(ab.a12).toBeGreaterThan(0.5);
    expect(t.find((x) => x.a === 'B')!.a12).toBeCloseTo(1 - ab.a12, 15);
  });

  it('adjusts the p of k presets over the k(k − 1)/2 pairs by Holm', () => {
    const three = [
      { preset: 'A', finals: [1, 2, 3, 4, 5, 6] },
      { preset: 'B', finals: [7, 8, 9, 10, 11, 12] },
      { preset: 'C', finals: [1.5, 2.5, 3.5, 4.5, 5.5, 6.5] },
    ].map((x) => ({ ...x, runs: 6, median: STATS.median(x.finals) })) as unknown as Parameters<typeof pairwiseTests>[0];
    const t = pairwiseTests(three, STATS);
    expect(t).toHaveLength(6);
    const raw = ['A|B', 'A|C', 'B|C'].map((k) => t.find((x) => `${x.a}|${x.b}` === k)!.p);
    const adjusted = Array.from(STATS.holm(raw));
    expect(['A|B', 'A|C', 'B|C'].map((k) => t.find((x) => `${x.a}|${x.b}` === k)!.holm)).toEqual(adjusted);
    expect(adjusted[0]).toBeCloseTo(Math.min(1, 3 * raw[0]!), 15);
    expect(t.find((x) => x.a === 'B' && x.b === 'A')!.a12).toBe(1);
  });
});

describe('fixed targets', () => {
  const groups = runsByPreset(state);

  it('default targets are percentiles of the final fitness; typed ones are parsed or refused', () => {
    // Finals: 3, 5, 4, 1, 1, 2 → quantiles 0.25 → 1.25, 0.5 → 2.5, 0.75 → 3.75, 0.9 → 4.5.
    expect(defaultTargets(groups, STATS)).toEqual([1.25, 2.5, 3.75, 4.5]);
    expect(parseTargets('0.7, 1.5 1.7;1.5')).toEqual([0.7, 1.5, 1.7]);
    expect(parseTargets('1, x')).toBeNull();
  });

  it('per preset and target: hits, median evaluations, ERT and the ECDF', () => {
    const v = fixedTargetView(groups, 4, [2, 5], 4);
    expect(v.x).toEqual([1, 2, 3, 4]);
    const a = v.rows.find((r) => r.preset === 'A')!.results;
    // A's runs reach 2 after 3, 3 and 1 evaluations; only run 2 reaches 5 (after 4).
    expect(a[0]).toEqual({ target: 2, hits: 3, runs: 3, medianHit: 3, ert: 7 / 3 });
    expect(a[1]).toEqual({ target: 5, hits: 1, runs: 3, medianHit: 4, ert: (4 + 4 + 4) / 1 });
    // Six (run, target) pairs: reached by 1: one, by 3: three, by 4: four.
    expect(v.ecdf.find((e) => e.preset === 'A')!.y).toEqual([1 / 6, 1 / 6, 3 / 6, 4 / 6]);
    const svg = renderEcdfSvg({ title: 'T', x: v.x, series: v.ecdf });
    expect(svg).toMatch(/^<svg /);
    expect(svg).toContain('A (0.67)');
    expect((svg.match(/<path /g) ?? []).length).toBe(2);
  });
});

describe('exports', () => {
  const groups = runsByPreset(state);
  const curves = meanCurves(groups, 4, STATS);
  const summaries = rankSummaries(summarizePresets(groups, STATS));

  it('CSV: one tidy file with curves, runs and summaries, quoted where needed', () => {
    const csv = comparisonCsv(curves, Object.values(results), summaries);
    const lines = csv.trimEnd().split('\r\n');
    expect(lines[0]).toBe('kind,preset,evaluations,seed,value,ci_low,ci_high,n,sd,median,invalid');
    expect(lines.filter((l) => l.startsWith('curve,A,')).length).toBe(4);
    expect(lines).toContain('run,A,4,0,3,,,,,,1');
    expect(lines.some((l) => l.startsWith('summary,A,,,4,'))).toBe(true);
    expect(csvRows([['a,b', 'say "hi"', -Infinity, null]])).toBe('"a,b","say ""hi""",-inf,\r\n');
  });

  it('SVG: the chart, the box plot and the export figure are well-formed and escape names', () => {
    const chart = meanChartSvg(curves, { title: 'T<1>' });
    expect(chart.startsWith('<svg')).toBe(true);
    expect(chart).toContain('T&lt;1&gt;');
    expect((chart.match(/<path /g) ?? []).length).toBeGreaterThanOrEqual(4); // 2 bands + 2 lines
    const hidden = meanChartSvg(curves, { hidden: ['B'] });
    expect((hidden.match(/<path /g) ?? []).length).toBeLessThan((chart.match(/<path /g) ?? []).length);
    expect(meanChartSvg(curves, { logX: true })).toContain('log scale');
    const box = boxPlotSvg(summaries);
    expect((box.match(/<rect x=/g) ?? []).length).toBe(2);
    const fig = comparisonFigureSvg(curves, summaries, { title: 'Study & co', subtitle: 'sub' });
    expect(fig).toMatch(/^<\?xml/);
    expect(fig).toContain('Study &amp; co');
    expect(fig.endsWith('</svg>')).toBe(true);
    expect(escapeXml(`<a href="x">'&'</a>`)).toBe('&lt;a href=&quot;x&quot;&gt;&#39;&amp;&#39;&lt;/a&gt;');
  });

  it('ticks and labels', () => {
    expect(niceTicks(0, 1, 5)).toEqual([0, 0.2, 0.4, 0.6, 0.8, 1]);
    expect(niceTicks(0, 40000, 8)).toEqual([0, 5000, 10000, 15000, 20000, 25000, 30000, 35000, 40000]);
    expect(logTicks(1, 40000)).toEqual([1, 10, 100, 1000, 10000]);
    expect(shortCount(40000)).toBe('40k');
    expect(shortCount(1500)).toBe('1.5k');
    expect(shortCount(2_000_000)).toBe('2M');
    expect(shortCount(12)).toBe('12');
  });
});

describe('few runs', () => {
  it('warns when a preset has fewer than 5 runs, with the least exact p its test could give', () => {
    expect(fewRunsWarning([{ runs: 10 }, { runs: 10 }])).toBe('');
    expect(fewRunsWarning([{ runs: 10 }, { runs: 3 }])).toContain('3 runs per preset is too few');
    expect(fewRunsWarning([{ runs: 3 }])).toContain('exact p of 0.10');
    expect(fewRunsWarning([{ runs: 4 }])).toContain('exact p of 0.029');
  });
});
