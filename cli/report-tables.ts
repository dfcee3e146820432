/**
 * Markdown tables for REPORT.md from a results directory (summary.json + finals.csv):
 *   tsx cli/report-tables.ts results/star-man-jump
 * Ranking with final-fitness statistics, p-values against RGT and against the best
 * preset, the study's three findings checked on the pooled families, and the best
 * parameter set of each algorithm (as the study's Figure 10 shows). When the directory holds
 * an audit (`npm run audit`), also the ranking by the fitness re-simulated at the finer step.
 */
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { mannWhitneyU, mean, median } from '../web/src/stats/index';
import { parseRecords, type StudySummary } from './study';

const dir = process.argv[2];
if (!dir) throw new Error('usage: tsx cli/report-tables.ts RESULTS_DIR');
const summary = JSON.parse(readFileSync(join(dir, 'summary.json'), 'utf8'), (_k, v: unknown) =>
  v === '-Infinity' ? -Infinity : v === 'Infinity' ? Infinity : v,
) as StudySummary;
const records = parseRecords(readFileSync(join(dir, 'runs.csv'), 'utf8'), readFileSync(join(dir, 'finals.csv'), 'utf8'), dir);
const finals = (preset: string): number[] => records.filter((r) => r.preset === preset).map((r) => r.best);
const f = (v: number, d = 4): string => (Number.isFinite(v) ? v.toFixed(d) : String(v));
const p = (v: number): string => (v < 0.001 ? '<0.001' : v.toFixed(3));
const names = summary.presets.map((x) => x.preset);
const best = summary.ranking[0]!;
const pOf = (a: string, b: string): number => summary.mannWhitney.p[names.indexOf(a)]![names.indexOf(b)]!;

console.log(`| rank | preset | mean | sd | median | min | max | invalid evals | p vs RGT | p vs ${best} |`);
console.log('|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|');
summary.ranking.forEach((name, i) => {
  const s = summary.presets.find((x) => x.preset === name)!;
  const vsR = name === 'RGT' || !names.includes('RGT') ? '–' : p(pOf(name, 'RGT'));
  const vsB = name === best ? '–' : p(pOf(name, best));
  console.log(
    `| ${i + 1} | ${name} | ${f(s.final.mean)} | ${f(s.final.sd)} | ${f(s.final.median)} | ${f(s.final.min)} | ${f(s.final.max)} | ${s.invalid.total} | ${vsR} | ${vsB} |`,
  );
});

const family = (name: string): string =>
  name === 'RGT' ? 'RG&T' : /^(GGA|SSGA|DGA|PGA)/.test(name) ? 'GA' : /^(EP1|EP2|SHC|SPHC)/.test(name) ? 'EP' : 'other';
const pooled = (fam: string): number[] => names.filter((n) => family(n) === fam).flatMap(finals);
console.log('\n| family (pooled runs) | presets | runs | mean | median |');
console.log('|---|---|---:|---:|---:|');
for (const fam of ['EP', 'GA', 'RG&T', 'other']) {
  const xs = pooled(fam);
  if (xs.length === 0) continue;
  console.log(`| ${fam} | ${names.filter((n) => family(n) === fam).join(', ')} | ${xs.length} | ${f(mean(xs))} | ${f(median(xs))} |`);
}
if (pooled('EP').length && pooled('GA').length) {
  const t = mannWhitneyU(pooled('EP'), pooled('GA'));
  console.log(`\nEP vs GA (pooled): U = ${t.u}, p = ${p(t.p)}`);
}

// Best parameter set per algorithm (highest mean final fitness), as in Figure 10.
const algo = (name: string): string => name.replace(/-\d+$/, '');
const algos = [...new Set(names.map(algo))];
const bestOf = algos.map((a) => summary.ranking.find((n) => algo(n) === a)!);
console.log("\n| algorithm | best preset | mean | mean above RGT's (p) |");
console.log('|---|---|---:|---:|');
for (const b of [...bestOf].sort((x, y) => summary.ranking.indexOf(x) - summary.ranking.indexOf(y))) {
  const s = summary.presets.find((x) => x.preset === b)!;
  const vsR =
    b === 'RGT'
      ? '–'
      : `${s.final.mean > summary.presets.find((x) => x.preset === 'RGT')!.final.mean ? 'yes' : 'no'} (${p(pOf(b, 'RGT'))})`;
  console.log(`| ${algo(b)} | ${b} | ${f(s.final.mean)} | ${vsR} |`);
}
// Every preset vs RGT.
const rgtMean = summary.presets.find((x) => x.preset === 'RGT')?.final.mean ?? NaN;
const notAbove = names.filter((n) => n !== 'RGT' && !(summary.presets.find((x) => x.preset === n)!.final.mean > rgtMean));
const notSig = names.filter((n) => n !== 'RGT' && !(pOf(n, 'RGT') < 0.05));
console.log(`\npresets whose mean is not above RGT's: ${notAbove.join(', ') || 'none'}`);
console.log(`presets not significantly different from RGT (p ≥ 0.05): ${notSig.join(', ') || 'none'}`);

// The same presets ranked by their best controllers re-simulated at the audit's finer step.
const auditPath = join(dir, 'audit.json');
if (existsSync(auditPath)) {
  interface AuditRun {
    preset: string;
    best: number;
    audit: { variants: { name: string; fitness: number; change: number }[] };
  }
  const audit = JSON.parse(readFileSync(auditPath, 'utf8')) as { refine: number; runs: AuditRun[] };
  const fine = `dt/${audit.refine}`;
  const rows = names.map((name) => {
    const runs = audit.runs.filter((r) => r.preset === name);
    const atFine = runs.map((r) => r.audit.variants.find((v) => v.name === fine)!.fitness);
    const moved = runs.filter((r) => r.audit.variants.find((v) => v.name === fine)!.change >= 0.03).length;
    return { name, atFine, coarse: mean(runs.map((r) => r.best)), moved };
  });
  rows.sort((a, b) => mean(b.atFine) - mean(a.atFine));
  console.log(`\n| rank | preset | mean at ${fine} | median at ${fine} | best at ${fine} | mean as run | runs changing ≥ 3% |`);
  console.log('|---:|---|---:|---:|---:|---:|---:|');
  for (const [i, r] of rows.entries()) {
    console.log(
      `| ${i + 1} | ${r.name} | ${f(mean(r.atFine))} | ${f(median(r.atFine))} | ${f(Math.max(...r.atFine))} | ${f(r.coarse)} | ${r.moved} |`,
    );
  }
}
