/**
 * Sharding and merging of experiment studies (cli/study.ts, cli/experiment.ts merge):
 * shards are disjoint, cover every job and are deterministic; merging shard outputs
 * writes the same files, byte for byte, as the unsharded run.
 */
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import {
  allJobs,
  finalsCsv,
  parseRecords,
  parseShard,
  shardFromScheduler,
  runsCsv,
  shardJobs,
  summarizeStudy,
  STUDY_FORMAT,
  type RunRecord,
  type Study,
} from '../../cli/study';
import { encodeGenome } from '../../web/src/config/base64url';
import { mergeDirs, UsageError, writeStudyOutputs } from '../../cli/experiment';
import { checkpointCounts } from '../../web/src/workers/coordinator';
import { STAR_MAN } from '../support/shared-state';

const study: Study = {
  format: STUDY_FORMAT,
  title: 'test',
  config: { figure: STAR_MAN, fitness: { terms: [{ term: 'maxHeight', weight: 1 }] } },
  presets: ['RGT', 'SSGA-1', 'SPHC-1'],
  runs: 5,
  evals: 250,
  seedBase: 7,
  checkpoint: 100,
  physicsVersion: 2,
};

/** Deterministic pretend results. */
function record(preset: string, run: number): RunRecord {
  const p = study.presets.indexOf(preset);
  const counts = checkpointCounts(study.evals, study.checkpoint);
  const base = 0.5 + 0.1 * p + 0.01 * run;
  const checkpoints = counts.map((_, i) => (run === 3 && p === 0 && i === 0 ? -Infinity : base + 0.001 * i * (p + 1)));
  const genome = encodeGenome([base, -0, 1e-300, run]);
  return {
    preset,
    run,
    seed: study.seedBase + run,
    evaluations: study.evals,
    invalid: run,
    best: checkpoints[checkpoints.length - 1]!,
    genome,
    checkpoints,
  };
}

const dirs: string[] = [];
const tmp = (): string => {
  const d = mkdtempSync(join(tmpdir(), 'evomotion-study-'));
  dirs.push(d);
  return d;
};
afterAll(() => {
  for (const d of dirs) rmSync(d, { recursive: true, force: true });
});

describe('shards', () => {
  it('parses i/n', () => {
    expect(parseShard('2/8')).toEqual({ index: 2, count: 8 });
    expect(parseShard(' 1 / 1 ')).toEqual({ index: 1, count: 1 });
    for (const bad of ['0/4', '5/4', '1/0', 'a/b', '1', '-1/2', '1/2/3']) expect(parseShard(bad)).toBeNull();
  });

  it('--shard auto reads a Slurm job array or a Kubernetes Indexed Job', () => {
    expect(shardFromScheduler({ SLURM_ARRAY_TASK_ID: '3', SLURM_ARRAY_TASK_MIN: '1', SLURM_ARRAY_TASK_COUNT: '16' })).toEqual({
      index: 3,
      count: 16,
    });
    // --array=0-15 is the same shards.
    expect(shardFromScheduler({ SLURM_ARRAY_TASK_ID: '0', SLURM_ARRAY_TASK_MIN: '0', SLURM_ARRAY_TASK_COUNT: '16' })).toEqual({
      index: 1,
      count: 16,
    });
    expect(shardFromScheduler({ JOB_COMPLETION_INDEX: '7', JOB_COMPLETIONS: '8' })).toEqual({ index: 8, count: 8 });
    expect(() => shardFromScheduler({})).toThrow(/neither a Slurm job array .* nor a Kubernetes Indexed Job/);
    expect(() => shardFromScheduler({ JOB_COMPLETION_INDEX: '2' })).toThrow(/JOB_COMPLETIONS is not set/);
    expect(() => shardFromScheduler({ JOB_COMPLETION_INDEX: '8', JOB_COMPLETIONS: '8' })).toThrow(/shard 9 of 8 is out of range/);
    expect(() =>
      shardFromScheduler({ SLURM_ARRAY_TASK_ID: '3', SLURM_ARRAY_TASK_MIN: '1', SLURM_ARRAY_TASK_COUNT: '8', SLURM_ARRAY_TASK_STEP: '2' }),
    ).toThrow(/step 2/);
    expect(() => shardFromScheduler({ SLURM_ARRAY_TASK_ID: 'x', SLURM_ARRAY_TASK_COUNT: '8' })).toThrow(/"x", not a whole number/);
  });

  it.each([1, 2, 3, 4, 7, 15, 40])('%i shards: disjoint, complete, deterministic', (n) => {
    const jobs = allJobs(study);
    expect(jobs.map((j) => j.index)).toEqual(jobs.map((_, i) => i));
    expect(jobs[6]).toEqual({ index: 6, preset: 'SSGA-1', run: 1, seed: 8 });
    const parts = Array.from({ length: n }, (_, i) => shardJobs(jobs, { index: i + 1, count: n }));
    const all = parts
      .flat()
      .map((j) => j.index)
      .sort((a, b) => a - b);
    expect(all).toEqual(jobs.map((j) => j.index)); // union = every job, each once
    expect(parts).toEqual(Array.from({ length: n }, (_, i) => shardJobs(allJobs(study), { index: i + 1, count: n })));
  });
});

describe('merge', () => {
  const records = allJobs(study).map((j) => record(j.preset, j.run));

  it('reads back what it writes', () => {
    const back = parseRecords(runsCsv(study, records), finalsCsv(study, records), 'x');
    expect(back).toEqual(records);
  });

  it('merging shards gives the unsharded output byte for byte', async () => {
    const whole = tmp();
    await writeStudyOutputs(whole, study, records, null, false);
    const shardDirs = [1, 2, 3].map((i) => {
      const d = tmp();
      const mine = shardJobs(allJobs(study), { index: i, count: 3 });
      return { d, rs: records.filter((r) => mine.some((j) => j.preset === r.preset && j.run === r.run)) };
    });
    for (const { d, rs } of shardDirs) {
      // What a shard writes (study.json, runs.csv, finals.csv), records in any order.
      const { writeFileSync } = await import('node:fs');
      writeFileSync(join(d, 'study.json'), readFileSync(join(whole, 'study.json')));
      writeFileSync(join(d, 'runs.csv'), runsCsv(study, [...rs].reverse()));
      writeFileSync(join(d, 'finals.csv'), finalsCsv(study, rs));
    }
    const merged = tmp();
    // Shard order on the command line does not matter; a shard given twice is harmless.
    await mergeDirs([shardDirs[2]!.d, shardDirs[0]!.d, shardDirs[1]!.d, shardDirs[0]!.d], merged, false);
    for (const f of ['study.json', 'runs.csv', 'finals.csv', 'summary.json', 'comparison.svg']) {
      expect(readFileSync(join(merged, f)).equals(readFileSync(join(whole, f))), f).toBe(true);
    }
    // A missing shard is named, not silently merged.
    await expect(mergeDirs([shardDirs[0]!.d, shardDirs[1]!.d], tmp(), false)).rejects.toThrow(/5 jobs are missing \(RGT run 2, /);
    await expect(mergeDirs([shardDirs[0]!.d, shardDirs[1]!.d], tmp(), false)).rejects.toBeInstanceOf(UsageError);
  });

  it('summarizes: ranking, symmetric p-values, CI bands', () => {
    const s = summarizeStudy(study, records);
    expect(s.ranking).toEqual(['SPHC-1', 'SSGA-1', 'RGT']);
    expect(s.mannWhitney.p[0]![1]).toBe(s.mannWhitney.p[1]![0]);
    expect(s.mannWhitney.p[0]![0]).toBeNull();
    const rgt = s.presets[0]!;
    expect(rgt.curve.evaluations).toEqual([100, 200, 250]);
    expect(rgt.curve.mean[0]).toBe(-Infinity); // one run had nothing valid yet
    expect(rgt.invalid.total).toBe(0 + 1 + 2 + 3 + 4);
  });
});
