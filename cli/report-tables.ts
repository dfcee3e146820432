/**
 * Markdown tables for REPORT.md from a results directory (summary.json, runs.csv, finals.csv):
 *   tsx cli/report-tables.ts results/star-man-jump [--targets 0.7,1.5,1.7]
 * - the ranking with final-fitness statistics, raw and Holm-adjusted p-values and the
 *   Vargha–Delaney A12 against RG&T and against the best preset other than RG&T;
 * - the study's families pooled (presets with identical runs, such as SPHC-3 and SPHC-4,
 *   counted once);
 * - the best parameter set of each algorithm (as the study's Figure 10 shows);
 * - with `--targets`, the fixed-target view: per preset and target the runs that reach it,
 *   their median evaluations and the expected running time (ERT); with `--ecdf FILE.svg`
 *   also IOHprofiler's ECDF over the targets as a figure;
 * - the plateau, if one holds many runs: per preset the runs that reached it, escaped it
 *   (and how long they stayed), ended on it, passed it or stayed below;
 * - with `--baseline BASE_DIR`, for an ablation study: each ablated preset against its base
 *   runs of the same seeds, and the ranking of all presets with the ablated ones
 *   substituted (which orderings the option changes);
 * - when the directory holds an audit (`npm run audit`), the ranking by the fitness
 *   re-simulated at the finer step.
 */
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { checkpointCounts } from '../web/src/workers/coordinator';
import { renderEcdfSvg } from '../web/src/report/ecdf-svg';
import {
  compareAblation,
  effectMagnitude,
  findPlateau,
  fixedTarget,
  holm,
  mannWhitneyU,
  mean,
  median,
  plateauEscapes,
  type Trajectory,
  targetEcdf,
  varghaDelaneyA,
} from '../web/src/stats/index';
import { parseRecords, type RunRecord, type Study, type StudySummary } from './study';
import { parseOptions, runCommand, UsageError } from './usage';

function report(argv: string[]): void {
  const { values, positionals } = parseOptions(
    argv,
    { targets: { type: 'string' }, ecdf: { type: 'string' }, baseline: { type: 'string' } },
    true,
  );
  const dir = positionals[0];
  if (!dir || positionals.length > 1)
    throw new UsageError('usage: tsx cli/report-tables.ts RESULTS_DIR [--targets A,B,… [--ecdf FILE.svg]] [--baseline BASE_DIR]');
  const targets = (values.targets ?? '')
    .split(',')
    .filter((t) => t.trim() !== '')
    .map((t) => {
      const v = Number(t);
      if (!Number.isFinite(v)) throw new UsageError(`--targets: "${t}" is not a number`);
      return v;
    });
  requireStudy(dir);
  if (values.baseline !== undefined) requireStudy(values.baseline);
  const summary = JSON.parse(readFileSync(join(dir, 'summary.json'), 'utf8'), (_k, v: unknown) =>
    v === '-Infinity' ? -Infinity : v === 'Infinity' ? Infinity : v,
  ) as StudySummary;
  const study = JSON.parse(readFileSync(join(dir, 'study.json'), 'utf8')) as { evals: number; checkpoint: number };
  const records = readRecords(dir);
  const finals = (preset: string): number[] => records.filter((r) => r.preset === preset).map((r) => r.best);
  const f = (v: number, d = 4): string => (Number.isFinite(v) ? v.toFixed(d) : String(v));
  const p = (v: number | null | undefined): string => (v === null || v === undefined ? '–' : v < 0.001 ? '<0.001' : v.toFixed(3));
  const a = (v: number | null | undefined): string => (v === null || v === undefined ? '–' : v.toFixed(2));
  const names = summary.presets.map((x) => x.preset);
  // The second comparison is against the best search; when RG&T ranks first, the one after it.
  const best = summary.ranking.find((n) => n !== 'RGT') ?? summary.ranking[0]!;
  const at = (m: (number | null)[][], x: string, y: string): number | null => m[names.indexOf(x)]?.[names.indexOf(y)] ?? null;
  const hasRgt = names.includes('RGT');

  for (const w of summary.warnings ?? []) console.log(`> **Warning:** ${w}\n`);
  const vs = (x: string, y: string): string =>
    x === y || !names.includes(y)
      ? '– | – | –'
      : `${p(at(summary.mannWhitney.p, x, y))} | ${p(at(summary.mannWhitney.holm, x, y))} | ${a(at(summary.a12, x, y))}`;
  console.log(
    `| rank | preset | mean | sd | median | min | max | invalid evals | p vs RGT | Holm | A12 vs RGT | p vs ${best} | Holm | A12 vs ${best} |`,
  );
  console.log('|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|');
  summary.ranking.forEach((name, i) => {
    const s = summary.presets.find((x) => x.preset === name)!;
    console.log(
      `| ${i + 1} | ${name} | ${f(s.final.mean)} | ${f(s.final.sd)} | ${f(s.final.median)} | ${f(s.final.min)} | ${f(s.final.max)} | ${s.invalid.total} | ${hasRgt ? vs(name, 'RGT') : '– | – | –'} | ${vs(name, best)} |`,
    );
  });
  const k = names.length;
  console.log(
    `\np: two-sided Mann–Whitney U; Holm: adjusted over all ${(k * (k - 1)) / 2} pairs; A12: Vargha–Delaney, P(row > column) (|A12 − 0.5| ≥ 0.06 small, 0.14 medium, 0.21 large).`,
  );

  // Families, each run counted once: a preset whose runs are bit-identical to an earlier
  // preset's (the same parameter set under two names) is left out of the pool.
  const same = (x: number[], y: number[]): boolean => x.length === y.length && x.every((v, i) => Object.is(v, y[i]));
  const duplicates = names.filter((n, i) => names.slice(0, i).some((m) => same(finals(m), finals(n))));
  const family = (name: string): string =>
    name === 'RGT' ? 'RG&T' : /^(GGA|SSGA|DGA|PGA)/.test(name) ? 'GA' : /^(EP1|EP2|SHC|SPHC)/.test(name) ? 'EP' : 'other';
  const members = (fam: string): string[] => names.filter((n) => family(n) === fam && !duplicates.includes(n));
  const pooled = (fam: string): number[] => members(fam).flatMap(finals);
  console.log('\n| family (pooled runs) | presets | runs | mean | median |');
  console.log('|---|---|---:|---:|---:|');
  for (const fam of ['EP', 'GA', 'RG&T', 'other']) {
    const xs = pooled(fam);
    if (xs.length === 0) continue;
    console.log(`| ${fam} | ${members(fam).join(', ')} | ${xs.length} | ${f(mean(xs))} | ${f(median(xs))} |`);
  }
  if (duplicates.length > 0) console.log(`\n(${duplicates.join(', ')}: the same runs as an earlier preset, counted once.)`);
  if (pooled('EP').length && pooled('GA').length) {
    const t = mannWhitneyU(pooled('EP'), pooled('GA'));
    const e = varghaDelaneyA(pooled('EP'), pooled('GA'));
    console.log(`\nEP vs GA (pooled): U = ${t.u}, p = ${p(t.p)}, A12 = ${a(e)} (${effectMagnitude(e)})`);
  }

  // Best parameter set per algorithm (highest mean final fitness), as in Figure 10.
  const algo = (name: string): string => name.replace(/-\d+$/, '');
  const algos = [...new Set(names.map(algo))];
  const bestOf = algos.map((x) => summary.ranking.find((n) => algo(n) === x)!);
  console.log("\n| algorithm | best preset | mean | mean above RGT's | p vs RGT | Holm | A12 |");
  console.log('|---|---|---:|---|---:|---:|---:|');
  const rgtMean = summary.presets.find((x) => x.preset === 'RGT')?.final.mean ?? NaN;
  for (const b of [...bestOf].sort((x, y) => summary.ranking.indexOf(x) - summary.ranking.indexOf(y))) {
    const s = summary.presets.find((x) => x.preset === b)!;
    const above = b === 'RGT' || !hasRgt ? '–' : s.final.mean > rgtMean ? 'yes' : 'no';
    console.log(`| ${algo(b)} | ${b} | ${f(s.final.mean)} | ${above} | ${b === 'RGT' || !hasRgt ? '– | – | –' : vs(b, 'RGT')} |`);
  }
  if (hasRgt) {
    const others = names.filter((n) => n !== 'RGT');
    const notAbove = others.filter((n) => !(summary.presets.find((x) => x.preset === n)!.final.mean > rgtMean));
    const sig = (n: string): boolean => (at(summary.mannWhitney.holm, n, 'RGT') ?? 1) < 0.05;
    const mean_ = (n: string): number => summary.presets.find((x) => x.preset === n)!.final.mean;
    console.log(`\npresets whose mean is not above RGT's: ${notAbove.join(', ') || 'none'}`);
    console.log(
      `significantly ahead of RGT after Holm (adjusted p < 0.05): ${others.filter((n) => sig(n) && mean_(n) > rgtMean).join(', ') || 'none'}`,
    );
    console.log(`significantly behind RGT after Holm: ${others.filter((n) => sig(n) && mean_(n) < rgtMean).join(', ') || 'none'}`);
  }

  // Each preset's runs as trajectories on the checkpoint grid.
  const counts = checkpointCounts(study.evals, study.checkpoint);
  const trajectories = new Map<string, Trajectory[]>(
    summary.ranking.map((name) => [
      name,
      records.filter((r) => r.preset === name).map((r) => ({ evaluations: counts, best: r.checkpoints, budget: r.evaluations })),
    ]),
  );

  if (targets.length > 0) {
    console.log(
      `\nFixed targets (from the checkpoints, every ${study.checkpoint} evaluations): runs reaching the target, median evaluations to reach it, ERT.\n`,
    );
    console.log(`| preset | ${targets.map((t) => `≥ ${t}: runs | median | ERT`).join(' | ')} |`);
    console.log(`|---|${targets.map(() => '---:|---:|---:').join('|')}|`);
    for (const name of summary.ranking) {
      const cells = fixedTarget(trajectories.get(name)!, targets).map(
        (t) =>
          `${t.hits}/${t.runs} | ${t.medianHit === null ? '–' : t.medianHit.toLocaleString('en-US')} | ${Number.isFinite(t.ert) ? Math.round(t.ert).toLocaleString('en-US') : '∞'}`,
      );
      console.log(`| ${name} | ${cells.join(' | ')} |`);
    }
    if (values.ecdf) {
      // IOHprofiler's aggregated ECDF over the targets, on the checkpoint grid.
      const series = summary.ranking.map((name) => ({
        preset: name,
        y: targetEcdf(trajectories.get(name)!, targets, counts),
      }));
      writeFileSync(
        values.ecdf,
        renderEcdfSvg({
          title: `${summary.title}: fixed-target ECDF`,
          subtitle: `targets ${targets.join(', ')}; ${records.length} runs; checkpoints every ${study.checkpoint} evaluations`,
          x: counts,
          series,
        }),
      );
      console.log(`\n(ECDF written to ${values.ecdf})`);
    }
  }

  const plateau = findPlateau(records.map((r) => r.best));
  if (plateau) {
    console.log(
      `\nThe plateau: ${plateau.runs} of ${records.length} runs end at ${f(plateau.value)} (within ${plateau.tolerance} relative). Per preset: runs on it at a checkpoint, of those the ones that left it (escape rate) and the median evaluations they stayed, the ones that ended on it, and the runs never seen on it, ending above it (passed) or below.\n`,
    );
    console.log('| preset | runs | reached | escaped | escape rate | median stay | stuck | passed | below |');
    console.log('|---|---:|---:|---:|---:|---:|---:|---:|---:|');
    for (const name of summary.ranking) {
      const e = plateauEscapes(plateau, trajectories.get(name)!);
      const rate = e.escapeRate === null ? '–' : `${Math.round(100 * e.escapeRate)}%`;
      const stay = e.medianStay === null ? '–' : e.medianStay.toLocaleString('en-US');
      console.log(`| ${name} | ${e.runs} | ${e.reached} | ${e.escaped} | ${rate} | ${stay} | ${e.stuck} | ${e.passed} | ${e.below} |`);
    }
  }

  if (values.baseline !== undefined) ablationTables(values.baseline, dir, records, f, p, a);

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
    rows.sort((x, y) => mean(y.atFine) - mean(x.atFine));
    console.log(`\n| rank | preset | mean at ${fine} | median at ${fine} | best at ${fine} | mean as run | runs changing ≥ 3% |`);
    console.log('|---:|---|---:|---:|---:|---:|---:|');
    for (const [i, r] of rows.entries()) {
      console.log(
        `| ${i + 1} | ${r.name} | ${f(mean(r.atFine))} | ${f(median(r.atFine))} | ${f(Math.max(...r.atFine))} | ${f(r.coarse)} | ${r.moved} |`,
      );
    }
    // Holm over the pairs at the finer step too: does the order survive both the step and the correction?
    const byName = new Map(rows.map((r) => [r.name, r.atFine]));
    const pairs: [string, string][] = [];
    names.forEach((x, i) => {
      for (const y of names.slice(i + 1)) pairs.push([x, y]);
    });
    const adjusted = holm(pairs.map(([x, y]) => mannWhitneyU(byName.get(x)!, byName.get(y)!).p));
    const significant = pairs.filter((_, i) => adjusted[i]! < 0.05).map(([x, y]) => `${x}–${y}`);
    console.log(
      `\nPairs different at ${fine} after Holm: ${significant.length} of ${pairs.length}${significant.length ? ` (${significant.join(', ')})` : ''}`,
    );
  }
}

/** Refuse, in one line, a directory that is not a whole study (a shard, a typo). */
function requireStudy(dir: string): void {
  const missing = ['study.json', 'summary.json', 'runs.csv', 'finals.csv'].filter((f) => !existsSync(join(dir, f)));
  if (missing.length === 0) return;
  const shard = existsSync(join(dir, 'shard.json'));
  throw new UsageError(
    `${dir} is not a study's results directory (no ${missing.join(', ')})${shard ? ': it is one shard; merge the shards first (npm run experiment -- merge DIR… --out DIR)' : ''}`,
  );
}

/** A results directory's runs. */
function readRecords(dir: string): RunRecord[] {
  return parseRecords(readFileSync(join(dir, 'runs.csv'), 'utf8'), readFileSync(join(dir, 'finals.csv'), 'utf8'), dir);
}

/** An ablation study's runs against the base study in `baseDir` (same seeds). */
function ablationTables(
  baseDir: string,
  dir: string,
  records: RunRecord[],
  f: (v: number) => string,
  p: (v: number) => string,
  a: (v: number) => string,
): void {
  const studyOf = (d: string): Study => JSON.parse(readFileSync(join(d, 'study.json'), 'utf8')) as Study;
  const ablation = studyOf(dir).ablation;
  const option = ablation ? `${ablation.name}=${String(ablation.value)}` : 'the changed option';
  const baseRecords = readRecords(baseDir);
  let c: ReturnType<typeof compareAblation>;
  try {
    c = compareAblation(baseRecords, records);
  } catch (e) {
    throw new UsageError(`--baseline ${baseDir}: ${(e as Error).message}`);
  }
  // The base study's plateau, and each side's escapes from it on the compared seeds.
  const plateau = findPlateau(baseRecords.map((r) => r.best));
  const grid = (d: string): number[] => {
    const st = studyOf(d);
    return checkpointCounts(st.evals, st.checkpoint);
  };
  const grids = new Map([baseDir, dir].map((d) => [d, grid(d)]));
  const escapes = (d: string, runs: RunRecord[], preset: string): string => {
    if (!plateau) return '–';
    const counts = grids.get(d)!;
    const mine = runs.filter((r) => r.preset === preset && c.seeds.includes(r.seed));
    const e = plateauEscapes(
      plateau,
      mine.map((r) => ({ evaluations: counts, best: r.checkpoints, budget: r.evaluations })),
    );
    return `${e.escaped}/${e.reached}`;
  };
  console.log(
    `\nAblation ${option} against ${baseDir}, seeds ${c.seeds[0]}–${c.seeds[c.seeds.length - 1]} (${c.seeds.length} runs each):\n`,
  );
  const plateauHead = plateau ? `plateau ${f(plateau.value)}: escaped/reached, base → ablated` : 'plateau';
  console.log(`| preset | base mean | ablated mean | base median | ablated median | p | Holm | A12 (ablated > base) | ${plateauHead} |`);
  console.log('|---|---:|---:|---:|---:|---:|---:|---:|---:|');
  for (const x of c.presets)
    console.log(
      `| ${x.preset} | ${f(x.base.mean)} | ${f(x.ablated.mean)} | ${f(x.base.median)} | ${f(x.ablated.median)} | ${p(x.p)} | ${p(x.holm)} | ${a(x.a12)} | ${escapes(baseDir, baseRecords, x.preset)} → ${escapes(dir, records, x.preset)} |`,
    );
  const moves = c.moved.map((m) => `${m.preset} ${m.from}→${m.to}`).join(', ');
  console.log(
    `\nRanking of all ${c.baseRanking.length} presets by mean on these seeds, with the ablated ones substituted: ${moves ? `moved ${moves}` : 'unchanged'}; Kendall τ-b with the base ordering ${f(c.tau)}.`,
  );
  const word = (v: string | null): string => v ?? 'no difference';
  const changed = c.verdicts.map((v) => `${v.pair.join('–')}: ${word(v.base)} → ${word(v.ablated)}`).join('; ');
  console.log(
    `Pairs significant after Holm over all ${c.significant.pairs} pairs (these seeds): ${c.significant.base} in the base runs, ${c.significant.ablated} with the ablation${changed ? `; verdicts changed: ${changed}` : '; no verdict changed'}.`,
  );
}

/** The command: prints the tables to stdout; exit code 0, or 2 with one line for bad input. */
export async function main(argv: string[]): Promise<number> {
  return runCommand('report-tables', async () => {
    report(argv);
    return 0;
  });
}

const isEntry = process.argv[1] && resolve(process.argv[1]).endsWith(join('cli', 'report-tables.ts'));
if (isEntry) {
  void main(process.argv.slice(2)).then((code) => process.exit(code));
}
