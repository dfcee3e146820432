/**
 * The experiment CLI (cli/experiment.ts) end to end on the WASM build and worker_threads:
 * bad input gives one line and exit code 2; a sharded study merged gives the files of
 * the unsharded study byte for byte (whatever the worker counts); a shard re-run alone
 * gives the same files again.
 */
import { execFileSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it, vi } from 'vitest';
import { main } from '../../cli/experiment';
import { main as audit } from '../../cli/audit';
import { decodeShareUrl, encodeShareUrl } from '../../web/src/config/share';
import { parseSharedState, SCHEMA_VERSION } from '../../web/src/config/schema';
import { decodeGenome } from '../../web/src/config/base64url';
import { parseArchiveFile } from '../../web/src/config/archive';
import { loadCoreNode } from '../../web/src/wasm/node';
import { parseCoreConfig } from '../../web/src/wasm/core-json';
import type { SearchModule } from '../../web/src/wasm/core';

const root = mkdtempSync(join(tmpdir(), 'evomotion-cli-'));
const core = loadCoreNode() as ReturnType<typeof loadCoreNode> & SearchModule;
let configFile = '';
let shareUrl = '';

beforeAll(() => {
  const c = parseCoreConfig(core.default_config_json());
  c.physics.duration = 0.3;
  configFile = join(root, 'config.json');
  writeFileSync(configFile, JSON.stringify(c, null, 2));
  const state = parseSharedState({
    v: SCHEMA_VERSION,
    physicsVersion: core.physics_version(),
    config: c,
    algorithm: { preset: 'SHC' },
    budget: 200,
    seed: 0,
  });
  if (!state.ok) throw new Error(state.error);
  shareUrl = encodeShareUrl(state.value, 'https://example.org/app/');
});
afterAll(() => rmSync(root, { recursive: true, force: true }));

/** Runs main() and returns its exit code and what it printed to stderr. */
async function cli(args: string[]): Promise<{ code: number; err: string[] }> {
  const err: string[] = [];
  const spy = vi.spyOn(console, 'error').mockImplementation((...a: unknown[]) => void err.push(a.join(' ')));
  try {
    return { code: await main(args), err };
  } finally {
    spy.mockRestore();
  }
}

describe('experiment CLI: bad input → one line, exit code 2', () => {
  const out = (): string => join(root, 'bad');
  it.each([
    [['--presets', 'SPHC-1,FOO'], /^experiment: unknown preset "FOO"; known presets: RGT, GGA-1, .*sep-CMA-ES, MAP-Elites$/],
    [['--evals', '0'], /^experiment: --evals must be a whole number from 1 to 100,000,000, got 0$/],
    [['--evals', '100000001'], /--evals must be a whole number from 1 to 100,000,000, got 100000001/],
    [['--evals', '1e9'], /--evals must be a whole number from 1 to 100,000,000, got 1e9/],
    [['--evals', '-5'], /^experiment: --evals must be a whole number from 1 to 100,000,000, got -5$/],
    [['--evals', '12k'], /--evals must be a whole number from 1 to 100,000,000, got "12k"/],
    [['--evals', '2.5'], /--evals must be a whole number from 1 to 100,000,000, got "2.5"/],
    [['--runs', '0'], /--runs must be a whole number from 1/],
    [['--runs', '2', '--runs', '3'], /^experiment: --runs was given 2 times \("2", "3"\); give it once$/],
    [['--shard', '5/4'], /--shard must be I\/N with 1 ≤ I ≤ N/],
    [['--config', '/nonexistent/x.json'], /cannot read the config file \/nonexistent\/x.json: no such file/],
    [['--config', 'https://example.org/app/#share=v1.%%%'], /^experiment: the share link cannot be used: /],
    [['--config', 'https://example.org/app/'], /^experiment: the share link cannot be used: .*no #share/],
    [['--problem', 'fly'], /unknown problem "fly"; known problems: jump, /],
    [['--bogus'], /Unknown option '--bogus'/],
  ])('%j', async (args, message) => {
    const r = await cli([...args, '--out', out()]);
    expect(r.code).toBe(2);
    expect(r.err).toHaveLength(1);
    expect(r.err[0]).toMatch(message);
  });

  it('names the file and position of malformed JSON', async () => {
    const f = join(root, 'broken.json');
    writeFileSync(f, '{\n  "figure": {,\n}');
    const r = await cli(['--config', f, '--out', out()]);
    expect(r.code).toBe(2);
    expect(r.err).toHaveLength(1);
    expect(r.err[0]).toContain(`${f}: malformed JSON at line 2, column 14`);
  });

  it('refuses a configuration the core rejects', async () => {
    const f = join(root, 'nofit.json');
    writeFileSync(f, JSON.stringify({ figure: { rods: [] }, fitness: { terms: [] } }));
    const r = await cli(['--config', f, '--out', out()]);
    expect(r.code).toBe(2);
    expect(r.err[0]).toMatch(/^experiment: the configuration is not valid: /);
  });

  it('refuses to write into a non-empty --out unless --force, and leaves what is there', async () => {
    const dir = join(root, 'taken');
    mkdirSync(dir, { recursive: true });
    writeFileSync(join(dir, 'study.json'), 'an earlier study');
    const args = ['--config', configFile, '--presets', 'SHC', '--runs', '1', '--evals', '1e2', '--quiet', '--out', dir];
    const r = await cli(args);
    expect(r.code).toBe(2);
    expect(r.err).toEqual([`experiment: --out ${dir} is not empty (study.json); name a new directory, or add --force to write over it`]);
    expect(readFileSync(join(dir, 'study.json'), 'utf8')).toBe('an earlier study');
    const merged = await cli(['merge', join(root, 'nothing-here'), '--out', dir]);
    expect(merged.err[0]).toMatch(/is not empty/);
    // With --force it runs, and `1e2` is 100 evaluations.
    expect((await cli([...args, '--force'])).code).toBe(0);
    expect(JSON.parse(readFileSync(join(dir, 'study.json'), 'utf8')).evals).toBe(100);
  });

  it('--help lists the presets, problems and figures', async () => {
    const lines: string[] = [];
    const spy = vi.spyOn(console, 'log').mockImplementation((...a: unknown[]) => void lines.push(a.join(' ')));
    try {
      expect(await main(['--help'])).toBe(0);
    } finally {
      spy.mockRestore();
    }
    const text = lines.join('\n');
    expect(text).toMatch(/presets: {2}RGT, GGA-1, .*SPHC-5.*CMA-ES/);
    expect(text).toMatch(/problems: jump, walk, clearance, somersault, leap/);
    expect(text).toMatch(/figures: {2}star-man, /);
  });

  it('merge names a missing shard', async () => {
    const r = await cli(['merge', join(root, 'nothing-here'), '--out', out()]);
    expect(r.code).toBe(2);
    expect(r.err[0]).toMatch(/is not a directory/);
  });
});

describe('experiment CLI: configuration sources', () => {
  it('a share link gives the same study as the same configuration in a file', async () => {
    const args = ['--presets', 'SHC', '--runs', '1', '--evals', '120', '--quiet'];
    const fromUrl = join(root, 'from-url');
    const fromFile = join(root, 'from-file');
    expect((await cli(['--config', shareUrl, ...args, '--title', 't', '--out', fromUrl])).code).toBe(0);
    expect((await cli(['--config', configFile, ...args, '--title', 't', '--out', fromFile])).code).toBe(0);
    for (const f of ['runs.csv', 'finals.csv']) {
      expect(readFileSync(join(fromUrl, f), 'utf8'), f).toBe(readFileSync(join(fromFile, f), 'utf8'));
    }
    // The same configuration (the link's decoder may order keys differently).
    const study = (d: string): unknown => JSON.parse(readFileSync(join(d, 'study.json'), 'utf8'));
    expect(study(fromUrl)).toEqual(study(fromFile));
    // Without --evals the link's own budget is used.
    const own = join(root, 'own-budget');
    expect((await cli(['--config', shareUrl, '--presets', 'SHC', '--runs', '1', '--quiet', '--out', own])).code).toBe(0);
    expect(readFileSync(join(own, 'finals.csv'), 'utf8')).toMatch(/^SHC,0,0,200,/m);
  }, 60_000);
});

describe('experiment CLI: shards merge into the unsharded result', () => {
  const base = (): string[] => [
    '--config',
    configFile,
    '--presets',
    'SHC,GGA-1,DGA-1',
    '--runs',
    '2',
    '--evals',
    '300',
    '--checkpoint',
    '50',
    '--quiet',
  ];
  const files = ['study.json', 'runs.csv', 'finals.csv', 'summary.json', 'comparison.svg', 'comparison.png'];

  it('byte for byte, and a re-run shard is identical', async () => {
    const whole = join(root, 'whole');
    expect((await cli([...base(), '--workers', '1', '--out', whole])).code).toBe(0);
    const shards = [1, 2, 3].map((i) => join(root, `shard-${i}`));
    for (const [i, d] of shards.entries()) {
      expect((await cli([...base(), '--workers', String(i + 1), '--shard', `${i + 1}/3`, '--out', d])).code).toBe(0);
    }
    const shard2 = readFileSync(join(shards[1]!, 'runs.csv'));
    // "The shard died": run it again alone; same bytes.
    expect((await cli([...base(), '--workers', '2', '--shard', '2/3', '--out', shards[1]!, '--force'])).code).toBe(0);
    expect(readFileSync(join(shards[1]!, 'runs.csv')).equals(shard2)).toBe(true);
    // Four shards as separate processes started by xargs -P, as a scheduler would: two as
    // tasks of a Slurm array, two as pods of a Kubernetes Indexed Job (`--shard auto`).
    const procs = join(root, 'processes');
    const quoted = base()
      .map((a) => `'${a}'`)
      .join(' ');
    execFileSync(
      'bash',
      [
        '-c',
        `printf '%s\\n' 1 2 3 4 | xargs -P 4 -I{} bash -c '` +
          `if [ {} -le 2 ]; then export SLURM_ARRAY_TASK_ID={} SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_COUNT=4; ` +
          `else export JOB_COMPLETION_INDEX=$(({} - 1)) JOB_COMPLETIONS=4; fi; ` +
          `exec npx --no-install tsx cli/experiment.ts ${quoted.replace(/'/g, '"')} --workers 1 --shard auto --out "${procs}/shard-{}"'`,
      ],
      { cwd: fileURLToPath(new URL('../..', import.meta.url)), stdio: 'pipe' },
    );
    const fromProcesses = join(root, 'merged-processes');
    expect((await cli(['merge', ...[1, 2, 3, 4].map((i) => join(procs, `shard-${i}`)), '--out', fromProcesses, '--quiet'])).code).toBe(0);
    for (const f of files) expect(readFileSync(join(fromProcesses, f)).equals(readFileSync(join(whole, f))), f).toBe(true);
    const merged = join(root, 'merged');
    expect((await cli(['merge', ...shards, '--out', merged, '--quiet'])).code).toBe(0);
    for (const f of files) expect(readFileSync(join(merged, f)).equals(readFileSync(join(whole, f))), f).toBe(true);
    const csv = readFileSync(join(whole, 'runs.csv'), 'utf8').trim().split('\n');
    expect(csv[0]).toBe('preset,run,seed,evaluations,best');
    expect(csv).toHaveLength(1 + 3 * 2 * 6);
    expect(csv[1]).toMatch(/^SHC,0,0,50,/);
    // Every run's best genome is stored exactly: it replays its recorded fitness bit for bit.
    const finals = readFileSync(join(whole, 'finals.csv'), 'utf8')
      .trim()
      .split('\n')
      .slice(1)
      .map((l) => l.split(','));
    const replay = new core.Core(JSON.stringify(JSON.parse(readFileSync(configFile, 'utf8'))));
    for (const [, , , , best, , genome] of finals) {
      expect(replay.evaluate(decodeGenome(genome!, 10_000))[0]).toBe(Number(best));
    }
    const summary = JSON.parse(readFileSync(join(whole, 'summary.json'), 'utf8')) as {
      presets: { preset: string }[];
      mannWhitney: { p: unknown[][] };
    };
    expect(summary.presets.map((p) => p.preset)).toEqual(['SHC', 'GGA-1', 'DGA-1']);
    expect(summary.mannWhitney.p).toHaveLength(3);
  }, 120_000);

  it('a study extended to more runs and presets, in shards, merges into the study run whole', async () => {
    const whole = join(root, 'extend-whole');
    expect((await cli([...base(), '--workers', '2', '--out', whole])).code).toBe(0);
    const first = join(root, 'extend-first');
    const small = base().map((a) => (a === 'SHC,GGA-1,DGA-1' ? 'GGA-1,SHC' : a === '2' ? '1' : a));
    expect((await cli([...small, '--workers', '1', '--out', first])).code).toBe(0);
    // Only the 4 missing jobs run, split over two shards; the first study's configuration is used.
    const shards = [1, 2].map((i) => join(root, `extend-shard-${i}`));
    for (const [i, d] of shards.entries()) {
      const args = ['--extend', first, '--presets', 'SHC,GGA-1,DGA-1', '--runs', '2', '--shard', `${i + 1}/2`, '--quiet', '--out', d];
      expect((await cli(args)).code).toBe(0);
    }
    const ran = shards.flatMap((d) => readFileSync(join(d, 'finals.csv'), 'utf8').trim().split('\n').slice(1));
    expect(ran.map((l) => l.split(',').slice(0, 2).join(' ')).sort()).toEqual(['DGA-1 0', 'DGA-1 1', 'GGA-1 1', 'SHC 1']);
    const merged = join(root, 'extend-merged');
    expect((await cli(['merge', first, ...shards, '--out', merged, '--quiet'])).code).toBe(0);
    for (const f of files) expect(readFileSync(join(merged, f)).equals(readFileSync(join(whole, f))), f).toBe(true);
    // Unsharded, the extension writes the whole study at once.
    const direct = join(root, 'extend-direct');
    expect((await cli(['--extend', first, '--presets', 'SHC,GGA-1,DGA-1', '--runs', '2', '--quiet', '--out', direct])).code).toBe(0);
    for (const f of files) expect(readFileSync(join(direct, f)).equals(readFileSync(join(whole, f))), f).toBe(true);
    // What cannot be a part of the study is named.
    const drop = await cli(['--extend', first, '--presets', 'SHC', '--out', join(root, 'extend-bad')]);
    expect(drop.code).toBe(2);
    expect(drop.err.join('\n')).toMatch(/--extend: .*extend-first is not a part of this study \(preset GGA-1 not in the study\)/);
    const evals = await cli(['--extend', first, '--evals', '500', '--out', join(root, 'extend-bad')]);
    expect(evals.err.join('\n')).toMatch(/drop --evals/);
    const cheaper = join(root, 'extend-cheaper');
    expect((await cli([...small.map((a) => (a === '300' ? '200' : a)), '--out', cheaper])).code).toBe(0);
    const other = await cli(['merge', first, cheaper, '--out', join(root, 'extend-bad'), '--quiet']);
    expect(other.code).toBe(2);
    expect(other.err.join('\n')).toMatch(/belongs to a different study than .* \(evals 200 ≠ 300\)/);
  }, 120_000);
});

const replayCore = (config: unknown): InstanceType<typeof core.Core> => new core.Core(JSON.stringify(config));

describe('audit CLI', () => {
  it('re-simulates every best controller of a study and reports its physics', async () => {
    const dir = join(root, 'audited');
    expect(
      (await cli(['--config', configFile, '--presets', 'SHC,SPHC-1', '--runs', '2', '--evals', '150', '--quiet', '--out', dir])).code,
    ).toBe(0);
    const err: string[] = [];
    const out: string[] = [];
    const spyErr = vi.spyOn(console, 'error').mockImplementation((...a: unknown[]) => void err.push(a.join(' ')));
    const spyOut = vi.spyOn(process.stdout, 'write').mockImplementation((chunk: string | Uint8Array) => {
      out.push(String(chunk));
      return true;
    });
    try {
      expect(await audit([dir, '--quiet', '--refine', '2'])).toBe(0);
      // Bad input: one line, exit code 2.
      expect(await audit([join(root, 'no-such-study')])).toBe(2);
      expect(await audit([dir, '--refine', 'x'])).toBe(2);
    } finally {
      spyErr.mockRestore();
      spyOut.mockRestore();
    }
    expect(err[0]).toMatch(/^audit: .*no-such-study has no study.json/);
    expect(err[1]).toMatch(/^audit: --refine must be a whole number/);
    const csv = readFileSync(join(dir, 'audit.csv'), 'utf8').trim().split('\n');
    expect(csv[0]).toMatch(/^preset,run,seed,best,replayed,fitness dt\/2,fitness contactTolerance×¼,/);
    expect(csv).toHaveLength(1 + 4);
    for (const line of csv.slice(1)) {
      const cells = line.split(',');
      expect(cells[3]).toBe(cells[4]); // the stored genome replays its recorded best exactly
    }
    // Every best motion opens as a share link with its exact genome.
    const runs = (JSON.parse(readFileSync(join(dir, 'audit.json'), 'utf8')) as { runs: { best: number; share: string }[] }).runs;
    for (const r of runs) {
      const opened = decodeShareUrl(`https://example.org/app/${r.share}`);
      expect(opened.ok).toBe(true);
      if (opened.ok) expect(replayCore(opened.value.config).evaluate(Float64Array.from(opened.value.genome!))[0]).toBe(r.best);
    }
    expect(out.join('')).toMatch(/\| SHC \| 2 \|/);
    expect(out.join('')).toMatch(/All 4 runs: at dt\/2 the median change is/);
  }, 120_000);
});

describe('experiment CLI: runs mapped on a behaviour grid', () => {
  const args = (out: string, extra: string[] = []): string[] => [
    '--config',
    configFile,
    '--presets',
    'MAP-Elites,SPHC-1',
    '--runs',
    '2',
    '--evals',
    '400',
    '--grid',
    'airtime:0:0.2:8,distance:-0.1:0.1:6',
    '--quiet',
    ...extra,
    '--out',
    out,
  ];

  it('writes every run’s archive and map; sharded and merged, the same bytes; each elite replays its fitness', async () => {
    const whole = join(root, 'atlas-whole');
    expect((await cli(args(whole, ['--workers', '2']))).code).toBe(0);
    const shards = [1, 2].map((i) => join(root, `atlas-shard-${i}`));
    for (const [i, d] of shards.entries()) expect((await cli(args(d, ['--workers', '1', '--shard', `${i + 1}/2`]))).code).toBe(0);
    const merged = join(root, 'atlas-merged');
    expect((await cli(['merge', ...shards, '--out', merged, '--quiet', '--no-png'])).code).toBe(0);
    const names = ['MAP-Elites-0', 'MAP-Elites-1', 'SPHC-1-0', 'SPHC-1-1'];
    for (const f of ['atlas.csv', 'study.json', 'finals.csv', ...names.flatMap((n) => [`archives/${n}.json`, `archives/${n}.svg`])]) {
      expect(readFileSync(join(merged, f)).equals(readFileSync(join(whole, f))), f).toBe(true);
    }
    const csv = readFileSync(join(whole, 'atlas.csv'), 'utf8').trim().split('\n');
    expect(csv[0]).toBe('preset,run,seed,cells,coverage,qdScore,best');
    expect(csv).toHaveLength(5);
    const config = JSON.parse(readFileSync(configFile, 'utf8'));
    const replay = replayCore(config);
    for (const n of names) {
      const parsed = parseArchiveFile(readFileSync(join(whole, 'archives', `${n}.json`), 'utf8'));
      expect(parsed.ok, n).toBe(true);
      if (!parsed.ok) continue;
      expect(parsed.value.elites.length).toBeGreaterThan(0);
      expect(parsed.value.grid.x.descriptor).toBe('airtime');
      for (const e of parsed.value.elites) expect(replay.evaluate(e.genome)[0], `${n} cell ${e.cell}`).toBe(e.fitness);
      expect(readFileSync(join(whole, 'archives', `${n}.svg`), 'utf8')).toMatch(/^<svg[\s\S]*data-cell=/);
    }
    replay.free();
    // MAP-Elites fills more of the grid than a search for one best motion on the same budget.
    const cells = (p: string): number => csv.filter((l) => l.startsWith(`${p},`)).reduce((s, l) => s + Number(l.split(',')[3]), 0);
    expect(cells('MAP-Elites')).toBeGreaterThan(cells('SPHC-1'));
  }, 120_000);

  it.each([
    [['--grid', 'airtime'], /--grid needs two axes, X,Y/],
    [['--grid', 'airtime,height'], /--grid: unknown descriptor "height"; known: airtime, distance, peakHeight, contacts, rotation/],
    [['--grid', 'airtime,airtime'], /--grid: the two axes need different descriptors/],
    [['--grid', 'airtime:1:0,distance'], /--grid: each axis needs min < max/],
    [['--grid', 'airtime:0:1:500,distance'], /--grid: .*bins/],
  ])('refuses %j', async (extra, message) => {
    const r = await cli(['--config', configFile, '--presets', 'SHC', '--evals', '10', ...extra, '--out', join(root, 'atlas-bad')]);
    expect(r.code).toBe(2);
    expect(r.err.join('\n')).toMatch(message);
  });
});

describe('experiment CLI: ablations', () => {
  it('runs the presets that take one with the option set, recorded in study.json; bad ones are named', async () => {
    const out = join(root, 'ablation');
    const args = ['--config', configFile, '--ablation', 'acceptEqual=true', '--runs', '1', '--evals', '200', '--quiet', '--out', out];
    expect((await cli(args)).code).toBe(0);
    const study = JSON.parse(readFileSync(join(out, 'study.json'), 'utf8')) as {
      presets: string[];
      title: string;
      ablation: { name: string; value: unknown; specs: Record<string, Record<string, unknown>> };
    };
    expect(study.presets).toEqual(['SHC', 'SPHC-1', 'SPHC-2', 'SPHC-3', 'SPHC-4', 'SPHC-5']);
    expect(study.title).toMatch(/acceptEqual=true$/);
    expect(study.ablation.specs['SPHC-1']).toMatchObject({ algorithm: 'sphc', reseedInterval: 100, acceptEqual: true });
    // The run is the core's with that spec.
    const finals = readFileSync(join(out, 'finals.csv'), 'utf8').trim().split('\n');
    const line = finals.find((l) => l.startsWith('SPHC-1,0,'))!.split(',');
    const run = new core.SearchRun(
      JSON.stringify({
        config: JSON.parse(readFileSync(configFile, 'utf8')),
        algorithm: study.ablation.specs['SPHC-1'],
        budget: 200,
        seed: 0,
      }),
    );
    run.step(200);
    expect(run.best_fitness()).toBe(Number(line[4]));
    run.free();
    for (const [extra, message] of [
      [['--ablation', 'acceptEqual'], /--ablation must be NAME=VALUE, one of: acceptEqual=true, roulette=raw/],
      [['--ablation', 'roulette=fancy'], /--ablation roulette takes shifted, raw \(got "fancy"\)/],
      [['--ablation', 'roulette=raw', '--presets', 'SHC'], /preset "SHC" does not take this ablation \(it applies to gga, ep1\)/],
    ] as [string[], RegExp][]) {
      const r = await cli(['--config', configFile, ...extra, '--out', join(root, 'ablation-bad')]);
      expect(r.code).toBe(2);
      expect(r.err.join('\n')).toMatch(message);
    }
  }, 60_000);
});
