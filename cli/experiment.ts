/**
 * Headless experiments: `npm run experiment -- [options]` and `npm run experiment -- merge …`.
 * The same WASM core and the same coordinator as the app, on Node worker_threads.
 *
 *   npm run experiment -- --config <file | share URL> --presets SPHC-1,SSGA-1 --runs 10 \
 *       --evals 40000 --out results/x
 *   npm run experiment -- --shard 2/8 --out results/x/shard-2      (one slice of the jobs)
 *   npm run experiment -- merge results/x/shard-* --out results/x   (join the slices)
 *
 * Writes to --out: study.json, runs.csv (preset, run, seed, evaluations, best at every
 * checkpoint), finals.csv (plus invalid counts and the best genome's exact bits), summary.json (statistics and pairwise
 * Mann–Whitney U p-values), comparison.svg/.png, timing.json (wall times: the only file
 * that depends on the machine). A shard writes study.json, runs.csv, finals.csv,
 * timing.json and shard.json; merging all shards gives the files of an unsharded run,
 * byte for byte (timing.json aside).
 *
 * Bad input (unknown preset, budget out of range, malformed config or URL, …) prints one
 * line naming the problem and exits with code 2.
 */
import { availableParallelism } from 'node:os';
import { copyFileSync, existsSync, mkdirSync, readdirSync, readFileSync, renameSync, statSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import cliProgress from 'cli-progress';
import { Coordinator, type JobProgress } from '../web/src/workers/coordinator';
import { startCoreNodeWorker } from '../web/src/workers/node-endpoint';
import { loadCoreNode } from '../web/src/wasm/node';
import type { CoreModule, SearchModule } from '../web/src/wasm/core';
import {
  comparisonSvg,
  finalsCsv,
  missingJobs,
  parseRecords,
  parseShard,
  partOfStudy,
  recordKey,
  runSpec,
  runsCsv,
  shardFromScheduler,
  shardJobs,
  sortRecords,
  stableJson,
  summarizeStudy,
  STUDY_FORMAT,
  type Job,
  type RunRecord,
  type Shard,
  type Study,
  type StudySummary,
} from './study';
import { checkpointCounts } from '../web/src/workers/coordinator';
import { encodeGenome } from '../web/src/config/base64url';
import { archiveFileJson, GridSchema, parseArchiveFile, type Grid } from '../web/src/config/archive';
import { parseWith, type AlgorithmSpec, type Config } from '../web/src/config/schema';
import { renderAtlasSvg } from '../web/src/report/atlas-svg';
import type { ArchiveReport } from '../web/src/workers/coordinator';
import { CATALOGUE } from '../web/src/generated/catalogue';
import { parseAlgorithmPresets, parsePresets as parseCorePresets } from '../web/src/wasm/core-json';
import { EXPERIMENT_HELP as HELP } from './help';
import { intOption, parseOptions, runCommand as run, UsageError } from './usage';

export { UsageError };

const MAX_BUDGET = CATALOGUE.limits.maxBudget;

/** The study's presets (RGT + Table 2) and CMA-ES: the default list (the core's). */
export const DEFAULT_PRESETS: readonly string[] = CATALOGUE.defaultComparison;

type CoreAll = CoreModule & SearchModule;

/** Line and column (1-based) of a character position. */
function lineCol(text: string, pos: number): string {
  const before = text.slice(0, pos);
  const line = before.split('\n').length;
  const col = pos - before.lastIndexOf('\n');
  return `line ${line}, column ${col}`;
}

function parseJsonFile(path: string): unknown {
  let text: string;
  try {
    text = readFileSync(path, 'utf8');
  } catch (error) {
    const code = (error as NodeJS.ErrnoException).code;
    throw new UsageError(`cannot read the config file ${path}: ${code === 'ENOENT' ? 'no such file' : (error as Error).message}`);
  }
  try {
    return JSON.parse(text);
  } catch (error) {
    const msg = (error as Error).message;
    const m = /position (\d+)/.exec(msg);
    const where = m ? ` at ${lineCol(text, Number(m[1]))}` : text.trim() === '' ? ' (the file is empty)' : '';
    throw new UsageError(`${path}: malformed JSON${where}: ${msg.replace(/ in JSON at position \d+.*$/, '')}`);
  }
}

const isUrlLike = (s: string): boolean => /^[a-z][a-z0-9+.-]*:\/\//i.test(s) || s.includes('#share=') || /^v\d+\./.test(s);

interface ConfigChoice {
  config: Config;
  title: string;
  budget?: number;
}

/** Refuses what the core does not take; what it takes is a {@link Config} (it refuses any other shape, unknown fields too). */
function assertCoreConfig(core: CoreAll, config: unknown): asserts config is Config {
  try {
    new core.Core(JSON.stringify(config)).free();
  } catch (error) {
    throw new UsageError(`the configuration is not valid: ${(error as Error).message}`);
  }
}

async function loadConfig(core: CoreAll, opts: { config?: string; figure?: string; problem?: string }): Promise<ConfigChoice> {
  const presets = parseCorePresets(core.presets_json());
  // A file's configuration is checked by the core below, as are the others.
  let choice: Omit<ConfigChoice, 'config'> & { config: unknown };
  if (opts.config !== undefined) {
    if (opts.figure || opts.problem) throw new UsageError('use either --config or --figure/--problem, not both');
    if (isUrlLike(opts.config)) {
      let share: typeof import('../web/src/config/share');
      try {
        share = await import('../web/src/config/share');
      } catch {
        throw new UsageError('share links need web/src/config/share.ts, which this checkout does not have; pass a JSON file');
      }
      const decoded = share.decodeShareUrl(opts.config);
      if (!decoded.ok) throw new UsageError(`the share link cannot be used: ${decoded.error}`);
      choice = {
        config: decoded.value.config,
        title: decoded.value.title ?? decoded.value.config.figure.name,
        budget: decoded.value.budget,
      };
    } else {
      const json = parseJsonFile(opts.config);
      if (!json || typeof json !== 'object' || Array.isArray(json)) {
        throw new UsageError(`${opts.config}: expected an object {figure, physics, fitness} or {config, …}`);
      }
      const obj = json as Record<string, unknown>;
      const config = 'config' in obj ? obj.config : obj;
      if (!config || typeof config !== 'object' || !('figure' in config) || !('fitness' in config)) {
        throw new UsageError(`${opts.config}: the configuration needs "figure" and "fitness" (and optionally "physics")`);
      }
      const budget = typeof obj.budget === 'number' ? obj.budget : undefined;
      const name = (config as { figure: { name?: string } }).figure?.name;
      choice = { config, title: typeof obj.title === 'string' ? obj.title : (name ?? opts.config), ...(budget ? { budget } : {}) };
    }
  } else {
    const figId = opts.figure ?? 'star-man';
    const probId = opts.problem ?? 'jump';
    const fig = presets.figures.find((f) => f.id === figId);
    if (!fig) throw new UsageError(`unknown figure "${figId}"; known figures: ${presets.figures.map((f) => f.id).join(', ')}`);
    const prob = presets.problems.find((p) => p.id === probId);
    if (!prob) throw new UsageError(`unknown problem "${probId}"; known problems: ${presets.problems.map((p) => p.id).join(', ')}`);
    choice = {
      config: { figure: fig.figure, physics: presets.physics, fitness: prob.fitness },
      title: `${fig.figure.name} / ${prob.name}`,
    };
  }
  const { config } = choice;
  assertCoreConfig(core, config);
  return { ...choice, config };
}

/**
 * The presets to run; with `only` (an ablation's algorithms) the default is those of the
 * default list that take it, and a named preset that does not is refused.
 */
function parsePresets(core: CoreAll, text: string | undefined, only?: readonly string[]): string[] {
  const all = parseAlgorithmPresets(core.algorithm_presets_json());
  const known = all.map((p) => p.name);
  const takes = (name: string): boolean => !only || only.includes(all.find((p) => p.name === name)?.spec.algorithm ?? '');
  if (text === undefined) return DEFAULT_PRESETS.filter((p) => known.includes(p) && takes(p));
  const names = text
    .split(',')
    .map((s) => s.trim())
    .filter(Boolean);
  if (names.length === 0) throw new UsageError('--presets is empty');
  const out: string[] = [];
  for (const n of names) {
    const canonical = known.find((k) => k.toUpperCase() === n.toUpperCase());
    if (!canonical) throw new UsageError(`unknown preset "${n}"; known presets: ${known.join(', ')}`);
    if (out.includes(canonical)) throw new UsageError(`preset "${canonical}" is listed twice`);
    if (!takes(canonical)) throw new UsageError(`preset "${canonical}" does not take this ablation (it applies to ${only!.join(', ')})`);
    out.push(canonical);
  }
  return out;
}

/** Writes a file atomically (a dying run never leaves half a file). */
function writeAtomic(path: string, data: string | Uint8Array): void {
  const tmp = `${path}.tmp-${process.pid}`;
  writeFileSync(tmp, data);
  renameSync(tmp, path);
}

async function renderPng(svg: string): Promise<Uint8Array | null> {
  try {
    const { Resvg } = await import('@resvg/resvg-js');
    const r = new Resvg(svg, { font: { loadSystemFonts: true, defaultFontFamily: 'DejaVu Sans' }, fitTo: { mode: 'original' } });
    return r.render().asPng();
  } catch (error) {
    console.error(`experiment: warning: comparison.png not written (${(error as Error).message})`);
    return null;
  }
}

export interface Timing {
  wallSeconds: number;
  workers: number[];
  shards: number;
  /** Sum of the job wall times per preset, s. */
  presetSeconds: Record<string, number>;
  jobs: { preset: string; run: number; seconds: number }[];
}

/** Writes the complete outputs of a study (also what merge writes). */
/** Writes a study's files; returns its summary (what summary.json holds). */
export async function writeStudyOutputs(
  dir: string,
  study: Study,
  records: RunRecord[],
  timing: Timing | null,
  png = true,
): Promise<StudySummary> {
  mkdirSync(dir, { recursive: true });
  const summary = summarizeStudy(study, records);
  writeAtomic(join(dir, 'study.json'), stableJson(study));
  writeAtomic(join(dir, 'runs.csv'), runsCsv(study, records));
  writeAtomic(join(dir, 'finals.csv'), finalsCsv(study, records));
  writeAtomic(join(dir, 'summary.json'), stableJson(summary));
  const svg = comparisonSvg(study, summary);
  writeAtomic(join(dir, 'comparison.svg'), svg);
  if (png) {
    const bytes = await renderPng(svg);
    if (bytes) writeAtomic(join(dir, 'comparison.png'), bytes);
  }
  if (timing) writeAtomic(join(dir, 'timing.json'), stableJson(timing));
  if (study.grid !== undefined) writeAtomic(join(dir, 'atlas.csv'), atlasCsv(dir, study, records));
  return summary;
}

/** Where a run's archive and map go. */
const archiveName = (r: { preset: string; run: number }): string => `${r.preset}-${r.run}`;

/** Writes `archives/<preset>-<run>.json` (every elite, exactly) and `.svg` (the map) for each mapped run. */
function writeArchives(out: string, study: Study, records: RunRecord[], archives: Map<string, ArchiveReport>): void {
  if (archives.size === 0) return;
  const dir = join(out, 'archives');
  mkdirSync(dir, { recursive: true });
  for (const r of records) {
    const a = archives.get(recordKey(r));
    if (!a) continue;
    const title = `${study.title} · ${r.preset}, run ${r.run}`;
    const file = archiveFileJson({
      physicsVersion: study.physicsVersion,
      title,
      config: study.config,
      algorithm: { preset: r.preset },
      budget: study.evals,
      seed: r.seed,
      grid: study.grid as Grid,
      coverage: a.coverage,
      qdScore: a.qdScore,
      elites: a.elites,
    });
    writeAtomic(join(dir, `${archiveName(r)}.json`), file);
    const subtitle = `${a.elites.length} cells · coverage ${(a.coverage * 100).toFixed(1)}% · QD-score ${a.qdScore.toFixed(3)} · ${study.evals.toLocaleString('en-US')} evaluations, seed ${r.seed}`;
    writeAtomic(join(dir, `${archiveName(r)}.svg`), renderAtlasSvg(study.grid as Grid, a.elites, { title, subtitle }));
  }
}

/** atlas.csv: per mapped run its cells filled, coverage, QD-score and best fitness (read from archives/). */
function atlasCsv(dir: string, study: Study, records: RunRecord[]): string {
  const lines = ['preset,run,seed,cells,coverage,qdScore,best'];
  for (const r of sortRecords(study, records)) {
    const path = join(dir, 'archives', `${archiveName(r)}.json`);
    if (!existsSync(path)) continue;
    const parsed = parseArchiveFile(readFileSync(path, 'utf8'));
    if (!parsed.ok) throw new UsageError(`${path}: ${parsed.error}`);
    const a = parsed.value;
    lines.push(`${r.preset},${r.run},${r.seed},${a.elites.length},${a.coverage},${a.qdScore},${r.best}`);
  }
  return `${lines.join('\n')}\n`;
}

/** `--ablation NAME=VALUE`: one of the core's ablations and one of its values. */
function parseAblation(text: string): { name: string; value: unknown; algorithms: readonly string[] } {
  const [name, raw, extra] = text.split('=');
  const a = CATALOGUE.ablations.find((x) => x.name === name);
  const list = CATALOGUE.ablations.map((x) => `${x.name}=${x.values.slice(1).join('|')}`).join(', ');
  if (!a || raw === undefined || extra !== undefined)
    throw new UsageError(`--ablation must be NAME=VALUE, one of: ${list} (got "${text}")`);
  if (!(a.values as readonly string[]).includes(raw))
    throw new UsageError(`--ablation ${name} takes ${a.values.join(', ')} (got "${raw}")`);
  const value = raw === 'true' || raw === 'false' ? raw === 'true' : Number.isNaN(Number(raw)) ? raw : Number(raw);
  return ablationNamed(a.name, value);
}

/** An ablation of the core's list, with the algorithms that take it. */
function ablationNamed(name: string, value: unknown): { name: string; value: unknown; algorithms: readonly string[] } {
  const a = CATALOGUE.ablations.find((x) => x.name === name);
  if (!a) throw new UsageError(`unknown ablation "${name}"; known: ${CATALOGUE.ablations.map((x) => x.name).join(', ')}`);
  return { name, value, algorithms: a.algorithms };
}

/** The study's record of an ablation: every preset's spec with the option set. */
function ablationOf(core: CoreAll, a: { name: string; value: unknown }, presets: string[]): NonNullable<Study['ablation']> {
  const all = parseAlgorithmPresets(core.algorithm_presets_json());
  const specs: Record<string, AlgorithmSpec> = {};
  for (const p of presets) specs[p] = { ...all.find((x) => x.name === p)!.spec, [a.name]: a.value };
  return { name: a.name, value: a.value, specs };
}

/** `--grid X,Y`: each axis DESCRIPTOR[:MIN:MAX[:BINS]] (the descriptor's usual range and 20 bins by default). */
function parseGrid(text: string): Grid {
  const parts = text.split(',').map((p) => p.trim());
  if (parts.length !== 2) throw new UsageError(`--grid needs two axes, X,Y (e.g. airtime,distance), got "${text}"`);
  const axis = (p: string): unknown => {
    const [descriptor, min, max, bins] = p.split(':');
    const d = CATALOGUE.descriptors.find((x) => x.id === descriptor);
    if (!d) throw new UsageError(`--grid: unknown descriptor "${descriptor}"; known: ${CATALOGUE.descriptors.map((x) => x.id).join(', ')}`);
    const n = (s: string | undefined, fallback: number): number => (s === undefined || s === '' ? fallback : Number(s));
    return { descriptor: d.id, min: n(min, d.min), max: n(max, d.max), bins: n(bins, 20) };
  };
  const parsed = parseWith(GridSchema, { x: axis(parts[0]!), y: axis(parts[1]!) });
  if (!parsed.ok) throw new UsageError(`--grid: ${parsed.error}`);
  return parsed.value;
}

function formatDuration(s: number): string {
  if (!Number.isFinite(s)) return '?';
  const h = Math.floor(s / 3600);
  const m = Math.floor((s % 3600) / 60);
  const sec = Math.floor(s % 60);
  return h > 0 ? `${h}h${String(m).padStart(2, '0')}m` : m > 0 ? `${m}m${String(sec).padStart(2, '0')}s` : `${sec}s`;
}

async function runCommand(argv: string[]): Promise<number> {
  const { values } = parseOptions(argv, {
    config: { type: 'string' },
    figure: { type: 'string' },
    problem: { type: 'string' },
    presets: { type: 'string' },
    runs: { type: 'string' },
    evals: { type: 'string' },
    'seed-base': { type: 'string' },
    checkpoint: { type: 'string' },
    workers: { type: 'string' },
    shard: { type: 'string' },
    out: { type: 'string' },
    title: { type: 'string' },
    quiet: { type: 'boolean' },
    force: { type: 'boolean' },
    extend: { type: 'string' },
    grid: { type: 'string' },
    ablation: { type: 'string' },
    help: { type: 'boolean', short: 'h' },
  });
  if (values.help) {
    console.log(HELP);
    return 0;
  }
  if (!values.out) throw new UsageError('--out DIR is required (where the results go)');
  refuseToOverwrite(values.out, Boolean(values.force));
  const core = loadCoreNode() as CoreAll;
  const extended = values.extend === undefined ? [] : extendedDirs(values.extend, values);
  const base = extended[0]?.study;
  const choice: ConfigChoice = base ? { config: base.config, title: base.title } : await loadConfig(core, values);
  const ablation = base
    ? base.ablation && ablationNamed(base.ablation.name, base.ablation.value)
    : values.ablation !== undefined
      ? parseAblation(values.ablation)
      : undefined;
  const presets = parsePresets(core, values.presets ?? (base ? unionPresets(extended).join(',') : undefined), ablation?.algorithms);
  const evals = base ? base.evals : intOption('evals', values.evals, choice.budget ?? 40_000, 1, MAX_BUDGET);
  const runs = intOption('runs', values.runs, Math.max(10, ...extended.map((e) => e.study.runs)), 1, 10_000);
  const seedBase = base ? base.seedBase : intOption('seed-base', values['seed-base'], 0, 0, 2 ** 52);
  const checkpoint = base ? base.checkpoint : intOption('checkpoint', values.checkpoint, Math.min(100, evals), 1, evals);
  const workers = intOption('workers', values.workers, Math.max(1, availableParallelism()), 1, 256);
  const qd = presets.some((p) => CATALOGUE.presets.find((x) => x.name === p)?.algorithm === 'mapelites');
  const grid: Grid | undefined = base
    ? base.grid
    : values.grid !== undefined
      ? parseGrid(values.grid)
      : qd
        ? CATALOGUE.grid.default
        : undefined;
  let shard: Shard | null = null;
  if (values.shard === 'auto') {
    try {
      shard = shardFromScheduler(process.env);
    } catch (error) {
      throw new UsageError(`--shard auto: ${(error as Error).message}`);
    }
  } else if (values.shard !== undefined) {
    shard = parseShard(values.shard);
    if (!shard) throw new UsageError(`--shard must be I/N with 1 ≤ I ≤ N (e.g. 2/8) or auto, got "${values.shard}"`);
  }
  const study: Study = {
    format: STUDY_FORMAT,
    title: values.title ?? choice.title,
    config: choice.config,
    presets,
    runs,
    evals,
    seedBase,
    checkpoint,
    physicsVersion: core.physics_version(),
    ...(grid !== undefined ? { grid } : {}),
    ...(ablation ? { ablation: ablationOf(core, ablation, presets) } : {}),
  };
  if (ablation && !base && values.title === undefined) study.title = `${choice.title} · ${ablation.name}=${String(ablation.value)}`;
  for (const e of extended) {
    const why = partOfStudy(e.study, study);
    if (why) throw new UsageError(`--extend: ${e.dir} is not a part of this study (${why})`);
  }
  const kept = unionRecords(extended, '--extend');
  const everything = missingJobs(study, kept);
  const jobs: Job[] = shard ? shardJobs(everything, shard) : everything;
  const out = resolve(values.out);
  mkdirSync(out, { recursive: true });
  const quiet = Boolean(values.quiet);

  const log = (s: string): void => {
    if (!quiet) console.error(s);
  };
  log(
    `experiment: ${jobs.length} job${jobs.length === 1 ? '' : 's'}${shard ? ` (shard ${shard.index}/${shard.count} of ${everything.length})` : ''}` +
      `${kept.length > 0 ? `, ${kept.length} runs kept from ${extended.map((e) => e.dir).join(', ')}` : ''}: ` +
      `${presets.length} preset${presets.length === 1 ? '' : 's'} × ${runs} run${runs === 1 ? '' : 's'} × ${evals.toLocaleString('en-US')} evaluations, ${workers} worker${workers === 1 ? '' : 's'} → ${out}`,
  );
  const started = performance.now();
  const records: RunRecord[] = [];
  const archives = new Map<string, ArchiveReport>();
  const timingJobs: Timing['jobs'] = [];
  if (jobs.length > 0) {
    const coordinator = new Coordinator(() => startCoreNodeWorker(), Math.min(workers, jobs.length), {
      onWorkerReplaced: (i, reason) => log(`experiment: worker ${i + 1} crashed (${reason}); replaced, its job runs again`),
    });
    const total = jobs.length * evals;
    const done = new Map<string, number>();
    let finished = 0;
    const tty = process.stderr.isTTY && !quiet;
    const bar = quiet
      ? null
      : new cliProgress.SingleBar(
          {
            format: 'experiment {bar} {percentage}% | {jobs} jobs | {rate} eval/s | ETA {etaText}',
            barsize: 30,
            stream: process.stderr,
            noTTYOutput: !tty,
            notTTYSchedule: 15_000,
            hideCursor: tty,
            etaBuffer: 50,
          },
          cliProgress.Presets.shades_classic,
        );
    const payload = (): Record<string, string> => {
      const sum = [...done.values()].reduce((a, b) => a + b, 0);
      const secs = (performance.now() - started) / 1000;
      const rate = secs > 0 ? sum / secs : 0;
      return {
        jobs: `${finished}/${jobs.length}`,
        rate: Math.round(rate).toLocaleString('en-US'),
        etaText: rate > 0 ? formatDuration((total - sum) / rate) : '?',
      };
    };
    bar?.start(total, 0, payload());
    const onProgress = (p: JobProgress): void => {
      done.set(p.id, p.evaluations);
      bar?.update(
        [...done.values()].reduce((a, b) => a + b, 0),
        payload(),
      );
    };
    const stop = (): void => {
      bar?.stop();
      coordinator.close();
      console.error('experiment: interrupted; nothing written for the unfinished jobs (run the same command again)');
      process.exit(130);
    };
    process.once('SIGINT', stop);
    process.once('SIGTERM', stop);
    try {
      await coordinator.start();
      await coordinator.runJobs(
        jobs.map((j) => ({ id: `${j.preset}#${j.run}`, spec: runSpec(study, j), checkpointEvery: checkpoint })),
        onProgress,
        undefined,
        (r, i) => {
          const j = jobs[i]!;
          finished++;
          done.set(r.id, r.evaluations);
          records.push({
            preset: j.preset,
            run: j.run,
            seed: j.seed,
            evaluations: r.evaluations,
            invalid: r.invalid,
            best: r.bestFitness,
            genome: encodeGenome(r.bestGenome),
            checkpoints: Array.from(r.checkpoints ?? []),
          });
          if (r.archive) archives.set(recordKey(j), r.archive);
          timingJobs.push({ preset: j.preset, run: j.run, seconds: Math.round(r.elapsedMs) / 1000 });
          bar?.update(
            [...done.values()].reduce((a, b) => a + b, 0),
            payload(),
          );
        },
      );
    } finally {
      bar?.stop();
      coordinator.close();
      process.removeListener('SIGINT', stop);
      process.removeListener('SIGTERM', stop);
    }
  }
  const wallSeconds = Math.round((performance.now() - started) / 10) / 100;
  const timing: Timing = {
    wallSeconds,
    workers: [Math.min(workers, Math.max(1, jobs.length))],
    shards: 1,
    presetSeconds: presetSeconds(presets, timingJobs),
    jobs: sortTiming(presets, timingJobs),
  };
  writeArchives(out, study, records, archives);
  if (shard && shard.count > 1) {
    mkdirSync(out, { recursive: true });
    writeAtomic(join(out, 'study.json'), stableJson(study));
    writeAtomic(join(out, 'runs.csv'), runsCsv(study, records));
    writeAtomic(join(out, 'finals.csv'), finalsCsv(study, records));
    writeAtomic(join(out, 'timing.json'), stableJson(timing));
    writeAtomic(join(out, 'shard.json'), stableJson({ index: shard.index, count: shard.count, jobs: jobs.map((j) => j.index) }));
    const parts = extended.length > 0 ? `${extended.map((e) => e.dir).join(' ')} <shard dirs…>` : '<shard dirs…>';
    log(
      `experiment: shard ${shard.index}/${shard.count} done in ${formatDuration(wallSeconds)}; merge the shards with: npm run experiment -- merge ${parts} --out DIR`,
    );
  } else {
    copyArchives(extended, out);
    const summary = await writeStudyOutputs(out, study, [...kept, ...records], timing);
    for (const w of summary.warnings) console.error(`experiment: warning: ${w}`);
    log(
      `experiment: done in ${formatDuration(wallSeconds)} (${wallSeconds} s); wrote ${out}/{runs.csv,finals.csv,summary.json,comparison.svg,comparison.png,timing.json}`,
    );
  }
  return 0;
}

/**
 * The directories of `--extend A,B,…`: studies (or shards) whose runs are kept, so that
 * only the missing jobs run. The configuration, budget, seeds and checkpoints are theirs,
 * so the options that would set them are refused.
 */
function extendedDirs(list: string, values: Record<string, unknown>): StudyDir[] {
  for (const k of ['config', 'figure', 'problem', 'evals', 'seed-base', 'checkpoint', 'grid', 'ablation']) {
    if (values[k] !== undefined)
      throw new UsageError(`--extend takes the configuration, budget and seeds of the study it extends; drop --${k}`);
  }
  const dirs = list
    .split(',')
    .map((d) => d.trim())
    .filter(Boolean);
  if (dirs.length === 0) throw new UsageError('--extend is empty; name a study directory');
  const read = dirs.map((d) => readStudyDir(resolve(d), '--extend'));
  for (const e of read.slice(1)) {
    const first = read[0]!.study;
    const why = partOfStudy({ ...e.study, presets: [], runs: 0 }, first);
    if (why) throw new UsageError(`--extend: ${e.dir} and ${read[0]!.dir} are different studies (${why})`);
  }
  return read;
}

/** The presets of several studies, first seen first. */
function unionPresets(dirs: StudyDir[]): string[] {
  return [...new Set(dirs.flatMap((d) => d.study.presets))];
}

/** Nothing is written over by accident: `--out` must be new or empty, unless `--force`. */
function refuseToOverwrite(out: string, force: boolean): void {
  if (force || !existsSync(out)) return;
  if (!statSync(out).isDirectory()) throw new UsageError(`--out ${out} is a file, not a directory`);
  const held = readdirSync(out);
  if (held.length === 0) return;
  const shown = held.slice(0, 4).join(', ') + (held.length > 4 ? `, … (${held.length} entries)` : '');
  throw new UsageError(`--out ${out} is not empty (${shown}); name a new directory, or add --force to write over it`);
}

function presetSeconds(presets: string[], jobs: Timing['jobs']): Record<string, number> {
  const out: Record<string, number> = {};
  for (const p of presets) out[p] = Math.round(jobs.filter((j) => j.preset === p).reduce((s, j) => s + j.seconds, 0) * 100) / 100;
  return out;
}

function sortTiming(presets: string[], jobs: Timing['jobs']): Timing['jobs'] {
  return [...jobs].sort((a, b) => presets.indexOf(a.preset) - presets.indexOf(b.preset) || a.run - b.run);
}

/** One experiment output directory (a whole study or a shard) as read back. */
interface StudyDir {
  dir: string;
  study: Study;
  records: RunRecord[];
  timing: Timing | null;
}

/** Reads and checks an output directory; `command` starts the messages ("merge", "--extend"). */
function readStudyDir(dir: string, command: string): StudyDir {
  if (!existsSync(dir) || !statSync(dir).isDirectory()) throw new UsageError(`${command}: ${dir} is not a directory`);
  for (const f of ['study.json', 'runs.csv', 'finals.csv']) {
    if (!existsSync(join(dir, f))) throw new UsageError(`${command}: ${dir} has no ${f} (is it an experiment output?)`);
  }
  let study: Study;
  try {
    study = JSON.parse(readFileSync(join(dir, 'study.json'), 'utf8')) as Study;
  } catch (error) {
    throw new UsageError(`${command}: ${dir}/study.json: malformed JSON: ${(error as Error).message}`);
  }
  if (study.format !== STUDY_FORMAT)
    throw new UsageError(`${command}: ${dir}/study.json has format ${study.format}, expected ${STUDY_FORMAT}`);
  let records: RunRecord[];
  try {
    records = parseRecords(readFileSync(join(dir, 'runs.csv'), 'utf8'), readFileSync(join(dir, 'finals.csv'), 'utf8'), dir);
  } catch (error) {
    throw new UsageError(`${command}: ${(error as Error).message}`);
  }
  for (const r of records) {
    if (!study.presets.includes(r.preset) || r.run < 0 || r.run >= study.runs) {
      throw new UsageError(`${command}: ${dir} has ${r.preset} run ${r.run}, which is not a job of its study`);
    }
    const expected = checkpointCounts(r.evaluations, study.checkpoint).length;
    if (r.checkpoints.length !== expected)
      throw new UsageError(`${command}: ${dir}: ${r.preset} run ${r.run} has ${r.checkpoints.length} checkpoints, expected ${expected}`);
  }
  let timing: Timing | null = null;
  if (existsSync(join(dir, 'timing.json'))) {
    try {
      timing = JSON.parse(readFileSync(join(dir, 'timing.json'), 'utf8')) as Timing;
    } catch {
      /* timing is informative only */
    }
  }
  return { dir, study, records, timing };
}

/** The records of several directories, one per job; two different records of one job are refused. */
function unionRecords(inputs: StudyDir[], command: string): RunRecord[] {
  const records = new Map<string, RunRecord>();
  for (const { dir, records: rs } of inputs) {
    for (const r of rs) {
      const key = recordKey(r);
      const prior = records.get(key);
      if (prior && JSON.stringify(prior) !== JSON.stringify(r)) {
        throw new UsageError(`${command}: ${r.preset} run ${r.run} differs between two inputs (${dir} and an earlier one)`);
      }
      records.set(key, r);
    }
  }
  return [...records.values()];
}

/**
 * Joins shard directories (or complete result directories) into one result. The inputs
 * may be parts of a larger study (a 10-run study and the shards that extend it to 30
 * runs or to more presets): the result is the study every input is a part of.
 */
export async function mergeDirs(dirs: string[], out: string, png = true): Promise<{ study: Study; records: RunRecord[] }> {
  if (dirs.length === 0) throw new UsageError('merge: name the shard directories to merge');
  const inputs = dirs.map((d) => readStudyDir(d, 'merge'));
  const whole = inputs.find((w) => inputs.every((i) => partOfStudy(i.study, w.study) === null));
  if (!whole) {
    const widest = inputs.reduce((a, b) => (b.study.runs * b.study.presets.length > a.study.runs * a.study.presets.length ? b : a));
    const other = inputs.find((i) => partOfStudy(i.study, widest.study) !== null)!;
    throw new UsageError(`merge: ${other.dir} belongs to a different study than ${widest.dir} (${partOfStudy(other.study, widest.study)})`);
  }
  const study = whole.study;
  const all = unionRecords(inputs, 'merge');
  const missing = missingJobs(study, all);
  if (missing.length > 0) {
    const list = missing
      .slice(0, 5)
      .map((j) => `${j.preset} run ${j.run}`)
      .join(', ');
    throw new UsageError(
      `merge: ${missing.length} job${missing.length === 1 ? ' is' : 's are'} missing (${list}${missing.length > 5 ? ', …' : ''}); re-run the shard that holds ${missing.length === 1 ? 'it' : 'them'}`,
    );
  }
  const timings = inputs.flatMap((i) => (i.timing ? [i.timing] : []));
  const jobs = timings.flatMap((t) => t.jobs ?? []);
  const timing: Timing = {
    wallSeconds: Math.max(0, ...timings.map((t) => t.wallSeconds ?? 0)),
    workers: timings.flatMap((t) => t.workers ?? []),
    shards: timings.reduce((s, t) => s + (t.shards ?? 1), 0),
    presetSeconds: presetSeconds(study.presets, jobs),
    jobs: sortTiming(study.presets, jobs),
  };
  copyArchives(inputs, out);
  await writeStudyOutputs(out, study, all, timing, png);
  return { study, records: all };
}

/** The inputs' archives/ files, in the output's archives/ (the same file twice must be the same bytes). */
function copyArchives(inputs: StudyDir[], out: string): void {
  const seen = new Map<string, string>();
  for (const { dir } of inputs) {
    const from = join(dir, 'archives');
    if (!existsSync(from)) continue;
    mkdirSync(join(out, 'archives'), { recursive: true });
    for (const name of readdirSync(from).sort()) {
      const text = readFileSync(join(from, name), 'utf8');
      const prior = seen.get(name);
      if (prior !== undefined && prior !== text)
        throw new UsageError(`merge: archives/${name} differs between two inputs (${dir} and an earlier one)`);
      seen.set(name, text);
      if (resolve(from) !== resolve(join(out, 'archives'))) copyFileSync(join(from, name), join(out, 'archives', name));
    }
  }
}

async function mergeCommand(argv: string[]): Promise<number> {
  const { values, positionals } = parseOptions(
    argv,
    { out: { type: 'string' }, quiet: { type: 'boolean' }, 'no-png': { type: 'boolean' }, force: { type: 'boolean' } },
    true,
  );
  if (!values.out) throw new UsageError('merge: --out DIR is required');
  refuseToOverwrite(values.out, Boolean(values.force));
  const { study, records } = await mergeDirs(positionals, resolve(values.out), !values['no-png']);
  if (!values.quiet)
    console.error(
      `experiment: merged ${records.length} runs of ${study.presets.length} presets from ${positionals.length} director${positionals.length === 1 ? 'y' : 'ies'} → ${values.out}`,
    );
  return 0;
}

export async function main(argv: string[]): Promise<number> {
  return run('experiment', () => (argv[0] === 'merge' ? mergeCommand(argv.slice(1)) : runCommand(argv)), ' (see --help)');
}

const isEntry = process.argv[1] && resolve(process.argv[1]).endsWith(join('cli', 'experiment.ts'));
if (isEntry) {
  void main(process.argv.slice(2)).then((code) => process.exit(code));
}
