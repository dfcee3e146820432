/**
 * A study: one configuration, several algorithm presets, several runs of each. Pure
 * logic shared by the experiment command and its merge: the job list, shards, the
 * per-run records and the files written from them (runs.csv, finals.csv, study.json,
 * summary.json, comparison.svg). Everything here is deterministic: equal records give
 * byte-identical files, whichever shards they came from.
 */
import { holmMatrix, MIN_RUNS_FOR_TESTS, mannWhitneyU, meanCI, summarize, type Summary, varghaDelaneyA } from '../web/src/stats/index';
import { renderComparisonSvg, type ComparisonData } from '../web/src/report/comparison-svg';
import { checkpointCounts, type RunSpecJson } from '../web/src/workers/coordinator';
import type { AlgorithmSpec, Config, Grid } from '../web/src/generated/core-types';

/** Format version of study.json and the CSV layouts. */
export const STUDY_FORMAT = 2;

export interface Study {
  format: number;
  /** A label for titles (e.g. "Mr. Star-Man / jump"). */
  title: string;
  /** The configuration as the core took it. */
  config: Config;
  presets: string[];
  runs: number;
  evals: number;
  seedBase: number;
  checkpoint: number;
  physicsVersion: number;
  /** The behaviour grid every run is mapped on (absent: no run is mapped). */
  grid?: Grid;
  /**
   * An ablation of one of the study's defaults (docs/MODEL.md §5.8): its option and value,
   * and the spec each preset runs with (the preset's parameters plus the option).
   */
  ablation?: { name: string; value: unknown; specs: Record<string, AlgorithmSpec> };
}

export interface Job {
  /** Position in the full job list (preset-major). */
  index: number;
  preset: string;
  run: number;
  seed: number;
}

export interface RunRecord {
  preset: string;
  run: number;
  seed: number;
  evaluations: number;
  invalid: number;
  best: number;
  /** The best genome's exact bits (base64url of its little-endian doubles; '' if none), so
   * any run's best motion can be replayed, shared and audited later. */
  genome: string;
  /** Best-so-far at checkpointCounts(evaluations, study.checkpoint). */
  checkpoints: number[];
}

export interface Shard {
  /** 1-based. */
  index: number;
  count: number;
}

/** Every job of the study: preset by preset, runs 0 … runs−1, seeds seedBase + run. */
export function allJobs(study: Pick<Study, 'presets' | 'runs' | 'seedBase'>): Job[] {
  const out: Job[] = [];
  study.presets.forEach((preset, p) => {
    for (let run = 0; run < study.runs; run++) out.push({ index: p * study.runs + run, preset, run, seed: study.seedBase + run });
  });
  return out;
}

/** The jobs of shard i/n: every job whose index ≡ i − 1 (mod n). */
export function shardJobs(jobs: Job[], shard: Shard): Job[] {
  return jobs.filter((j) => j.index % shard.count === shard.index - 1);
}

/** Parses "i/n" (1 ≤ i ≤ n ≤ 100000); null if malformed. */
export function parseShard(text: string): Shard | null {
  const m = /^\s*(\d+)\s*\/\s*(\d+)\s*$/.exec(text);
  if (!m) return null;
  const index = Number(m[1]);
  const count = Number(m[2]);
  if (!(count >= 1 && count <= 100_000 && index >= 1 && index <= count)) return null;
  return { index, count };
}

/**
 * The shard a scheduler gave this process, for `--shard auto` (1-based index):
 * - a Slurm job array: SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN + 1 of
 *   SLURM_ARRAY_TASK_COUNT (an array 1-16 or 0-15 alike);
 * - a Kubernetes Indexed Job: JOB_COMPLETION_INDEX + 1 of JOB_COMPLETIONS (the manifest
 *   sets it to the Job's `completions`; Kubernetes gives only the index).
 * Throws a message naming what is missing or inconsistent.
 */
export function shardFromScheduler(env: Record<string, string | undefined>): Shard {
  const whole = (name: string): number => {
    const v = env[name];
    if (v === undefined || !/^\d+$/.test(v.trim()))
      throw new Error(`${name} is ${v === undefined ? 'not set' : `"${v}", not a whole number`}`);
    return Number(v);
  };
  let shard: Shard;
  if (env.SLURM_ARRAY_TASK_ID !== undefined) {
    const id = whole('SLURM_ARRAY_TASK_ID');
    const min = env.SLURM_ARRAY_TASK_MIN === undefined ? 1 : whole('SLURM_ARRAY_TASK_MIN');
    const step = env.SLURM_ARRAY_TASK_STEP === undefined ? 1 : whole('SLURM_ARRAY_TASK_STEP');
    if (step !== 1) throw new Error(`the Slurm array has step ${step}; use one without a step (e.g. --array=1-16)`);
    shard = { index: id - min + 1, count: whole('SLURM_ARRAY_TASK_COUNT') };
  } else if (env.JOB_COMPLETION_INDEX !== undefined) {
    shard = { index: whole('JOB_COMPLETION_INDEX') + 1, count: whole('JOB_COMPLETIONS') };
  } else {
    throw new Error('neither a Slurm job array (SLURM_ARRAY_TASK_ID) nor a Kubernetes Indexed Job (JOB_COMPLETION_INDEX) is set');
  }
  if (!(shard.count >= 1 && shard.count <= 100_000 && shard.index >= 1 && shard.index <= shard.count)) {
    throw new Error(`the scheduler's shard ${shard.index} of ${shard.count} is out of range`);
  }
  return shard;
}

export function runSpec(study: Study, job: Job): RunSpecJson {
  const algorithm = study.ablation?.specs[job.preset] ?? { preset: job.preset };
  const spec: RunSpecJson = { config: study.config, algorithm, budget: study.evals, seed: job.seed };
  if (study.grid !== undefined) spec.grid = study.grid;
  return spec;
}

/** A number as the CSV writes it (shortest round-trip form; −∞ as "-Infinity"). */
const num = (v: number): string => String(v);

export function recordKey(r: { preset: string; run: number }): string {
  return `${r.preset}#${r.run}`;
}

/** Records sorted in job order (preset order of the study, then run). */
export function sortRecords(study: Study, records: RunRecord[]): RunRecord[] {
  const p = new Map(study.presets.map((name, i) => [name, i]));
  return [...records].sort((a, b) => p.get(a.preset)! - p.get(b.preset)! || a.run - b.run);
}

export function runsCsv(study: Study, records: RunRecord[]): string {
  const lines = ['preset,run,seed,evaluations,best'];
  for (const r of sortRecords(study, records)) {
    const counts = checkpointCounts(r.evaluations, study.checkpoint);
    counts.forEach((n, i) => {
      lines.push(`${r.preset},${r.run},${r.seed},${n},${num(r.checkpoints[i]!)}`);
    });
  }
  return `${lines.join('\n')}\n`;
}

const FINALS_HEADER = 'preset,run,seed,evaluations,best,invalid,genome';

export function finalsCsv(study: Study, records: RunRecord[]): string {
  const lines = [FINALS_HEADER];
  for (const r of sortRecords(study, records))
    lines.push(`${r.preset},${r.run},${r.seed},${r.evaluations},${num(r.best)},${r.invalid},${r.genome}`);
  return `${lines.join('\n')}\n`;
}

/** Reads runs.csv + finals.csv back into records; throws with the line on bad input. */
export function parseRecords(runsText: string, finalsText: string, where: string): RunRecord[] {
  const rows = (text: string, file: string, header: string): string[][] => {
    const lines = text.split('\n').filter((l) => l.length > 0);
    if (lines[0] !== header) throw new Error(`${where}/${file}: the first line is not "${header}"`);
    return lines.slice(1).map((l, i) => {
      const cells = l.split(',');
      if (cells.length !== header.split(',').length)
        throw new Error(`${where}/${file}:${i + 2}: expected ${header.split(',').length} fields`);
      return cells;
    });
  };
  const number = (s: string, file: string, line: number): number => {
    const v = Number(s);
    if (s.trim() === '' || Number.isNaN(v)) throw new Error(`${where}/${file}:${line}: "${s}" is not a number`);
    return v;
  };
  const byKey = new Map<string, RunRecord>();
  rows(finalsText, 'finals.csv', FINALS_HEADER).forEach((c, i) => {
    const line = i + 2;
    const r: RunRecord = {
      preset: c[0]!,
      run: number(c[1]!, 'finals.csv', line),
      seed: number(c[2]!, 'finals.csv', line),
      evaluations: number(c[3]!, 'finals.csv', line),
      best: number(c[4]!, 'finals.csv', line),
      invalid: number(c[5]!, 'finals.csv', line),
      genome: c[6]!,
      checkpoints: [],
    };
    if (!/^[A-Za-z0-9_-]*$/.test(r.genome)) throw new Error(`${where}/finals.csv:${line}: the genome is not base64url`);
    if (byKey.has(recordKey(r))) throw new Error(`${where}/finals.csv:${line}: ${r.preset} run ${r.run} appears twice`);
    byKey.set(recordKey(r), r);
  });
  rows(runsText, 'runs.csv', 'preset,run,seed,evaluations,best').forEach((c, i) => {
    const key = `${c[0]}#${number(c[1]!, 'runs.csv', i + 2)}`;
    const r = byKey.get(key);
    if (!r) throw new Error(`${where}/runs.csv:${i + 2}: ${c[0]} run ${c[1]} is not in finals.csv`);
    r.checkpoints.push(number(c[4]!, 'runs.csv', i + 2));
  });
  return [...byKey.values()];
}

export interface PresetSummary {
  preset: string;
  runs: number;
  final: Summary;
  invalid: { total: number; perRun: number[] };
  /** Mean best-so-far over the runs at each checkpoint, with its 95% CI. */
  curve: { evaluations: number[]; mean: number[]; lo: number[]; hi: number[] };
}

export interface StudySummary {
  format: number;
  title: string;
  presets: PresetSummary[];
  /** Pairwise two-sided Mann–Whitney U tests of the final fitness. */
  mannWhitney: {
    method: string;
    presets: string[];
    /** p[i][j]: presets[i] vs presets[j] (symmetric, diagonal null). */
    p: (number | null)[][];
    /** u[i][j]: U statistic of presets[i]'s sample. */
    u: (number | null)[][];
    /** p adjusted for the k(k − 1)/2 pairs by Holm's step-down method (symmetric). */
    holm: (number | null)[][];
  };
  /** a12[i][j]: Vargha–Delaney A of presets[i] over presets[j] (0.5: no effect). */
  a12: (number | null)[][];
  /** Caveats a reader of the numbers must see (e.g. too few runs for the tests). */
  warnings: string[];
  /** Presets by final mean, best first. */
  ranking: string[];
}

/** Summary of complete records (every preset must have runs). */
export function summarizeStudy(study: Study, records: RunRecord[]): StudySummary {
  const sorted = sortRecords(study, records);
  const presets = study.presets.map((preset): PresetSummary => {
    const rs = sorted.filter((r) => r.preset === preset);
    const finals = rs.map((r) => r.best);
    const counts = checkpointCounts(study.evals, study.checkpoint);
    const mean: number[] = [];
    const lo: number[] = [];
    const hi: number[] = [];
    counts.forEach((_, i) => {
      const xs = rs.map((r) => r.checkpoints[i] ?? NaN);
      const [a, b] = meanCI(xs, 0.95);
      mean.push(xs.reduce((s, x) => s + x, 0) / xs.length);
      lo.push(a);
      hi.push(b);
    });
    return {
      preset,
      runs: rs.length,
      final: summarize(finals),
      invalid: { total: rs.reduce((s, r) => s + r.invalid, 0), perRun: rs.map((r) => r.invalid) },
      curve: { evaluations: counts, mean, lo, hi },
    };
  });
  const k = presets.length;
  const finals = presets.map((p) => sorted.filter((r) => r.preset === p.preset).map((r) => r.best));
  const p: (number | null)[][] = [];
  const u: (number | null)[][] = [];
  for (let i = 0; i < k; i++) {
    p.push([]);
    u.push([]);
    for (let j = 0; j < k; j++) {
      if (i === j) {
        p[i]!.push(null);
        u[i]!.push(null);
      } else {
        const t = mannWhitneyU(finals[i]!, finals[j]!);
        p[i]!.push(t.p);
        u[i]!.push(t.u);
      }
    }
  }
  const a12 = finals.map((x, i) => finals.map((y, j) => (i === j ? null : varghaDelaneyA(x, y))));
  const fewest = Math.min(...presets.map((x) => x.runs));
  const warnings =
    fewest < MIN_RUNS_FOR_TESTS
      ? [
          `only ${fewest} run${fewest === 1 ? '' : 's'} for some preset: with fewer than ${MIN_RUNS_FOR_TESTS} runs the rank tests can hardly reject anything, and the effect sizes are rough`,
        ]
      : [];
  const ranking = presets
    .map((x) => x)
    .sort((a, b) => b.final.mean - a.final.mean || study.presets.indexOf(a.preset) - study.presets.indexOf(b.preset))
    .map((x) => x.preset);
  return {
    format: STUDY_FORMAT,
    title: study.title,
    presets,
    mannWhitney: {
      method: 'two-sided, normal approximation with tie and continuity correction (scipy mannwhitneyu method="asymptotic")',
      presets: study.presets,
      p,
      u,
      holm: holmMatrix(p),
    },
    a12,
    warnings,
    ranking,
  };
}

/** JSON with non-finite numbers kept readable ("-Infinity" strings), 2-space indent. */
export function stableJson(value: unknown): string {
  return `${JSON.stringify(
    value,
    (_k, v: unknown) => (typeof v === 'number' && !Number.isFinite(v) ? (Number.isNaN(v) ? 'NaN' : v > 0 ? 'Infinity' : '-Infinity') : v),
    2,
  )}\n`;
}

export function comparisonData(study: Study, summary: StudySummary): ComparisonData {
  return {
    title: `${study.title}: mean best-so-far of ${study.runs} run${study.runs === 1 ? '' : 's'} per preset`,
    subtitle: `${study.evals.toLocaleString('en-US')} evaluations per run, seeds ${study.seedBase}–${study.seedBase + study.runs - 1}, checkpoints every ${study.checkpoint}, physics version ${study.physicsVersion}`,
    series: summary.presets.map((p) => ({
      preset: p.preset,
      evaluations: p.curve.evaluations,
      mean: p.curve.mean,
      lo: p.curve.lo,
      hi: p.curve.hi,
      final: p.final,
      invalid: p.invalid.total,
    })),
    pValues: summary.mannWhitney.p.map((row) => row.map((v) => (v === null ? NaN : v))),
    adjustedP: summary.mannWhitney.holm.map((row) => row.map((v) => (v === null ? NaN : v))),
  };
}

export function comparisonSvg(study: Study, summary: StudySummary): string {
  return renderComparisonSvg(comparisonData(study, summary));
}

/** Jobs of `study` with no record. */
/**
 * Why `part` is not a part of `whole` (null if it is): a part has the same configuration,
 * budget, seeds, checkpoints and physics, and a subset of the presets and runs, so every
 * run it holds is a job of `whole` and gives the same record there (its seed is
 * `seedBase + run` in both). The title is only a label and may differ.
 */
export function partOfStudy(part: Study, whole: Study): string | null {
  if (part.format !== whole.format) return `format ${part.format} ≠ ${whole.format}`;
  if (stableJson(part.config) !== stableJson(whole.config)) return 'another configuration';
  if (stableJson(part.grid ?? null) !== stableJson(whole.grid ?? null)) return 'another behaviour grid';
  const ablated = (s: Study): string => (s.ablation ? `${s.ablation.name}=${String(s.ablation.value)}` : 'none');
  if (ablated(part) !== ablated(whole)) return `ablation ${ablated(part)} ≠ ${ablated(whole)}`;
  for (const k of ['evals', 'seedBase', 'checkpoint', 'physicsVersion'] as const) {
    if (part[k] !== whole[k]) return `${k} ${part[k]} ≠ ${whole[k]}`;
  }
  const extra = part.presets.filter((p) => !whole.presets.includes(p));
  if (extra.length > 0) return `preset${extra.length === 1 ? '' : 's'} ${extra.join(', ')} not in the study`;
  if (part.runs > whole.runs) return `${part.runs} runs > ${whole.runs}`;
  return null;
}

export function missingJobs(study: Study, records: RunRecord[]): Job[] {
  const have = new Set(records.map(recordKey));
  return allJobs(study).filter((j) => !have.has(recordKey(j)));
}
