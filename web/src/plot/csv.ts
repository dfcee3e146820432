/** The comparison as CSV (RFC 4180: comma-separated, quoted where needed, CRLF). Pure. */
import type { MeanCurves, PresetSummary } from '../app/summary';
import type { CompareRun } from '../app/compare';

const cell = (v: string | number | null): string => {
  if (v === null) return '';
  if (typeof v === 'number') return Number.isFinite(v) ? String(v) : v === -Infinity ? '-inf' : v > 0 ? 'inf' : '';
  return /[",\r\n]/.test(v) ? `"${v.replace(/"/g, '""')}"` : v;
};

export const csvRows = (rows: (string | number | null)[][]): string => `${rows.map((r) => r.map(cell).join(',')).join('\r\n')}\r\n`;

/**
 * One file for the whole comparison, in long ("tidy") form so any tool can read it:
 * a `runs` section would need a second file, so each row says what it is:
 * - `kind=curve`: mean and 95% band of best-so-far at `evaluations`, per preset;
 * - `kind=run`: each run's final best fitness (seed, invalid evaluations);
 * - `kind=summary`: per preset n, mean, sd, median, ci_low, ci_high.
 */
export function comparisonCsv(curves: MeanCurves, runs: CompareRun[], summaries: PresetSummary[]): string {
  const rows: (string | number | null)[][] = [
    ['kind', 'preset', 'evaluations', 'seed', 'value', 'ci_low', 'ci_high', 'n', 'sd', 'median', 'invalid'],
  ];
  for (const c of curves.curves) {
    curves.x.forEach((x, i) => {
      rows.push(['curve', c.preset, x, null, c.mean[i]!, c.lo[i]!, c.hi[i]!, null, null, null, null]);
    });
  }
  for (const r of [...runs].sort((a, b) => a.preset.localeCompare(b.preset) || a.seed - b.seed)) {
    rows.push(['run', r.preset, r.evaluations, r.seed, r.bestFitness, null, null, null, null, null, r.invalid]);
  }
  for (const s of summaries) {
    rows.push(['summary', s.preset, null, null, s.mean, s.ci[0], s.ci[1], s.finals.length, s.sd, s.median, s.invalidEvaluations]);
  }
  return csvRows(rows);
}
