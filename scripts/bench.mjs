#!/usr/bin/env node
// `npm run bench`: evaluations per second of the default problem (Mr. Star-Man jump,
// default physics) in one run, for
//   1. the native core        (wasm-core/examples/bench_native.rs, cargo --release): one
//                               genome at a time (scalar), and batches evaluated two at a
//                               time in SIMD lanes (`--lanes`, docs/physics.md §9),
//   2. the WASM core in Node   (wasm-core/pkg): `Core.evaluate`, one genome per call
//                               (scalar), and `Core.evaluate_batch`, batches in lanes; and
//                               `Core.evaluate` of the v3 scalar core as it was before the
//                               lane work (commit BASELINE_COMMIT, built once from `git
//                               archive` into the cargo target dir; the lanes' bar is twice
//                               its rate),
//   3. rapier2d-f64            (bench/rapier-star, the same figure and controller in a
//                               general engine; rapier's default solver, and one tuned
//                               for joint tracking),
//   4. the strength-limited articulated model (docs/physics.md §11) in the native and the WASM
//                               core (one genome per call), and its SPHC-1 run with recall,
// all on the same genomes (`random_genome(seed)`, seeds 0..N-1), each engine single-threaded.
// Prints a table with the ratios and the speed targets, and writes it to
// bench/results/latest.json. Expects `npm run build:wasm` to have run (the npm script does).
//
//   node scripts/bench.mjs [--genomes N] [--min-seconds S] [--rounds R] [--no-rapier] [--wait-idle MINUTES]
//
// --wait-idle waits (up to MINUTES) until less than a quarter of a core is busy before
// measuring: other builds and tests share this machine.
//
// The host's speed drifts by tens of per cent within minutes (a shared VM), and the engines
// are measured one after another, so one pass can catch rapier in a slow spell and the
// WASM core in a fast one. The whole sequence therefore runs R times (default 3): every
// rate reported is the median over the rounds, and every ratio the median of the ratios
// measured within each round; the per-round values are printed alongside.
//
// Every engine evaluates the whole genome set again and again until S seconds (default 3)
// have passed, after an untimed pass that gives the fitness values (and, for WASM, a second
// of warm-up per call pattern). The CPU use of
// the whole machine is sampled from /proc/stat during each measurement: one core is ours,
// so "other load" is what else ran at normal priority, "niced load" what ran niced
// (background jobs, which yield to the benchmark but share caches and memory bandwidth).

import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, renameSync, rmSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const CORE_DIR = path.join(ROOT, 'wasm-core');
const RAPIER_DIR = path.join(ROOT, 'bench', 'rapier-star');
const PKG_DIR = path.join(CORE_DIR, 'pkg');
const RESULTS = path.join(ROOT, 'bench', 'results', 'latest.json');

const TARGET_WASM_EVALS = 5000; // evaluations/s, one core, default settings
const TARGET_RAPIER_RATIO = 50; // WASM ÷ rapier2d at the same settings
const BATCH = 100; // genomes per evaluate_batch call
const WARM_UP_SECONDS = 1; // untimed WASM calls before measuring
const BASELINE_COMMIT = '78647e7'; // main before evaluation in lanes: the v3 scalar core
// Its full id: a shallow clone lacks the commit, and fetches it by this id (git cannot fetch an abbreviation).
const BASELINE_SHA = '78647e719d85798d10975ad6e5fcbc0d1b4d09ce';
const TARGET_LANES_OVER_BASELINE = 2; // WASM lanes ÷ the v3 scalar core
const SEARCH_PRESET = 'SPHC-1'; // the search workload: the Evolve view's default run
const SEARCH_BUDGET = 2000; // evaluations per timed search run (seed 0)
const TARGET_DYNAMIC_OVER_STUDY = 0.5; // WASM: the strength-limited model ÷ the study's servos, one genome per call
const TARGET_DYNAMIC_RECALL = 10; // WASM, strength-limited model: a SPHC-1 run with recall ÷ its simulated rate

function option(name, fallback) {
  const i = process.argv.indexOf(name);
  if (i < 0) return fallback;
  const next = process.argv[i + 1];
  if (next === undefined || next.startsWith('--')) return fallback;
  const v = Number(next);
  if (!Number.isFinite(v) || v <= 0) throw new Error(`${name} needs a positive number`);
  return v;
}
const GENOMES = Math.round(option('--genomes', 200));
const MIN_SECONDS = option('--min-seconds', 3);
const ROUNDS = Math.round(option('--rounds', 3));
const WITH_RAPIER = !process.argv.includes('--no-rapier');
const WAIT_IDLE_MINUTES = process.argv.includes('--wait-idle') ? option('--wait-idle', 10) : 0;

const env = { ...process.env, PATH: `${os.homedir()}/.cargo/bin:${process.env.PATH ?? ''}` };
const say = (msg) => console.error(`\x1b[1;36m[bench]\x1b[0m ${msg}`);

// --- machine and load -------------------------------------------------------------------

function cpuModel() {
  try {
    const out = execFileSync('lscpu', { encoding: 'utf8' });
    const line = out.split('\n').find((l) => l.startsWith('Model name:'));
    if (line) return line.slice('Model name:'.length).trim();
  } catch {
    /* fall through */
  }
  return os.cpus()[0]?.model ?? 'unknown';
}

/** Jiffies from /proc/stat: all, idle, and spent at a nice level above 0. */
function cpuTimes() {
  const line = readFileSync('/proc/stat', 'utf8').split('\n')[0];
  const v = line.trim().split(/\s+/).slice(1).map(Number);
  const idle = v[3] + (v[4] ?? 0);
  const total = v.slice(0, 8).reduce((a, b) => a + b, 0);
  return { idle, nice: v[1], total };
}

/** Cores kept busy between two samples: at normal priority, and niced (background jobs,
 * which yield to this benchmark's processes). */
function busyBetween(a, b) {
  const total = Math.max(1, b.total - a.total);
  const cores = os.cpus().length;
  const nice = ((b.nice - a.nice) / total) * cores;
  const busy = ((total - (b.idle - a.idle)) / total) * cores;
  return { normal: busy - nice, nice };
}

/** Runs `fn` (which keeps one core busy) and reports what else ran meanwhile. */
function sampled(fn) {
  const a = cpuTimes();
  const result = fn();
  const busy = busyBetween(a, cpuTimes());
  return { result, otherLoad: Math.max(0, busy.normal - 1), nicedLoad: busy.nice };
}

function version(cmd, args) {
  try {
    return execFileSync(cmd, args, { encoding: 'utf8', env }).trim();
  } catch {
    return 'unknown';
  }
}

// --- builds (before any measurement) ----------------------------------------------------

function cargo(args, cwd) {
  const r = spawnSync('cargo', args, { cwd, env, stdio: ['ignore', 'inherit', 'inherit'] });
  if (r.status !== 0) throw new Error(`cargo ${args.join(' ')} failed in ${cwd}`);
}

function targetDir(cwd) {
  const meta = JSON.parse(
    execFileSync('cargo', ['metadata', '--format-version', '1', '--no-deps', '--offline'], { cwd, env, encoding: 'utf8' }),
  );
  return meta.target_directory;
}

say('building the native bench (cargo --release)');
cargo(['build', '--release', '--locked', '--example', 'bench_native'], CORE_DIR);
const NATIVE_BIN = path.join(targetDir(CORE_DIR), 'release', 'examples', 'bench_native');
const BASELINE_PKG = baselinePkg();
let RAPIER_BIN = null;
if (WITH_RAPIER) {
  say('building the rapier2d bench (cargo --release; the first build takes a few minutes)');
  // No --locked: the lock file also pins the core's dependencies, which may move on.
  cargo(['build', '--release'], RAPIER_DIR);
  RAPIER_BIN = path.join(targetDir(RAPIER_DIR), 'release', 'rapier-star');
}

/**
 * Makes sure BASELINE_COMMIT is in the local history: a shallow clone (`git clone --depth 1`,
 * as CI makes) lacks it, and fetches that one commit from `origin` (depth 1: only its tree).
 */
function ensureBaselineCommit() {
  const have = () => spawnSync('git', ['-C', ROOT, 'cat-file', '-e', `${BASELINE_SHA}^{commit}`], { env, stdio: 'ignore' }).status === 0;
  if (have()) return;
  say(`fetching commit ${BASELINE_COMMIT} (not in this clone's history) from origin`);
  const r = spawnSync('git', ['-C', ROOT, 'fetch', '--quiet', '--depth', '1', 'origin', BASELINE_SHA], {
    env,
    stdio: ['ignore', 'inherit', 'inherit'],
  });
  if (r.status !== 0 || !have()) {
    throw new Error(
      `commit ${BASELINE_COMMIT} (the v3 scalar core the bench compares against) is not in this clone and could not be fetched ` +
        `from origin; run \`git fetch origin ${BASELINE_SHA}\` (or \`git fetch --unshallow\`) where origin is reachable`,
    );
  }
}

/** The WASM package of the core at BASELINE_COMMIT, built as scripts/build-wasm.sh builds it
 * (wasm-pack, then wasm-opt -O3) on the first run and kept in the target dir. */
function baselinePkg() {
  const dir = path.join(targetDir(CORE_DIR), `baseline-${BASELINE_COMMIT}`);
  const pkg = path.join(dir, 'wasm-core', 'pkg');
  if (existsSync(path.join(pkg, 'evomotion_core_bg.wasm'))) return pkg;
  say(`building the v3 scalar core of ${BASELINE_COMMIT} to WebAssembly (once; cached in ${path.relative(ROOT, dir)})`);
  // Built aside and moved in at the end, so that an interrupted build is not taken for one.
  const work = `${dir}.partial`;
  rmSync(work, { recursive: true, force: true });
  mkdirSync(work, { recursive: true });
  ensureBaselineCommit();
  execFileSync('bash', ['-c', `git -C "${ROOT}" archive ${BASELINE_SHA} wasm-core | tar -x -C "${work}"`], { env });
  const wasmPack = ['--log-level', 'warn', 'build', 'wasm-core', '--release', '--target', 'web', '--out-dir', 'pkg'];
  const r = spawnSync('wasm-pack', [...wasmPack, '--out-name', 'evomotion_core', '--', '--locked'], {
    cwd: work,
    env,
    stdio: ['ignore', 'inherit', 'inherit'],
  });
  if (r.status !== 0) throw new Error(`wasm-pack failed for ${BASELINE_COMMIT}`);
  const wasm = path.join(work, 'wasm-core', 'pkg', 'evomotion_core_bg.wasm');
  execFileSync(path.join(ROOT, 'node_modules', '.bin', 'wasm-opt'), ['-O3', wasm, '-o', wasm], { env });
  rmSync(dir, { recursive: true, force: true });
  renameSync(work, dir);
  return pkg;
}

// --- measurements -----------------------------------------------------------------------

function runJson(bin, args) {
  const out = execFileSync(bin, args, { env, encoding: 'utf8', stdio: ['ignore', 'pipe', 'inherit'] });
  const line = out.trim().split('\n').pop();
  return JSON.parse(line);
}

/** FNV-1a 64 over the little-endian bytes of f64 values (as `scenario::fnv1a_f64`). */
function fnv1a(values) {
  const bytes = new Uint8Array(Float64Array.from(values).buffer);
  let h = 0xcbf29ce484222325n;
  for (const b of bytes) {
    h ^= BigInt(b);
    h = (h * 0x100000001b3n) & 0xffffffffffffffffn;
  }
  return h.toString(16).padStart(16, '0');
}

/** A `Core` of the default problem from the WASM package in `dir`. */
async function loadCore(dir) {
  const pkg = await import(pathToFileURL(path.join(dir, 'evomotion_core.js')).href);
  pkg.initSync({ module: readFileSync(path.join(dir, 'evomotion_core_bg.wasm')) });
  return { pkg, core: new pkg.Core(pkg.default_config_json()) };
}

async function wasmBench() {
  const { pkg, core } = await loadCore(PKG_DIR);
  const { pkg: baselinePkgModule, core: baseline } = await loadCore(BASELINE_PKG);
  const config = JSON.parse(pkg.default_config_json());
  const stride = core.eval_stride();
  const dim = core.genome_len();
  const genomes = [];
  for (let seed = 0; seed < GENOMES; seed++) genomes.push(core.random_genome(seed));
  const batches = [];
  for (let i = 0; i < GENOMES; i += BATCH) {
    const chunk = genomes.slice(i, i + BATCH);
    const flat = new Float64Array(chunk.length * dim);
    chunk.forEach((g, k) => {
      flat.set(g, k * dim);
    });
    batches.push(flat);
  }
  // Untimed: the fitness values, then a second of each call pattern, so that V8 has
  // tiered the module up from its baseline compiler (Liftoff) to TurboFan; wasm has no
  // on-stack replacement, so a long call started in Liftoff code stays there.
  const fits = genomes.map((g) => core.evaluate(g)[0]);
  const baselineFits = genomes.map((g) => baseline.evaluate(g)[0]);
  if (fnv1a(baselineFits) !== fnv1a(fits)) throw new Error(`WASM: evaluate differs from the core of ${BASELINE_COMMIT}`);
  const batchFits = batches.flatMap((b) => {
    const out = core.evaluate_batch(b);
    return Array.from({ length: out.length / stride }, (_, k) => out[k * stride] ?? Number.NaN);
  });
  if (fnv1a(batchFits) !== fnv1a(fits)) throw new Error('WASM: evaluate_batch (lanes) and evaluate (scalar) differ');
  for (const warm of [
    () =>
      genomes.forEach((g) => {
        baseline.evaluate(g);
      }),
    () =>
      genomes.forEach((g) => {
        core.evaluate(g);
      }),
    () =>
      batches.forEach((b) => {
        core.evaluate_batch(b);
      }),
  ]) {
    const t0 = process.hrtime.bigint();
    do warm();
    while (Number(process.hrtime.bigint() - t0) / 1e9 < WARM_UP_SECONDS);
  }
  const valid = fits.filter(Number.isFinite);
  const mean = valid.reduce((a, b) => a + b, 0) / Math.max(1, valid.length);

  const timed = (label, pass) =>
    sampled(() => {
      let evals = 0;
      let passes = 0;
      let sink = 0;
      const cpu0 = process.cpuUsage();
      const t0 = process.hrtime.bigint();
      let seconds = 0;
      do {
        const r = pass();
        sink += r.sink;
        evals += r.evals;
        passes++;
        seconds = Number(process.hrtime.bigint() - t0) / 1e9;
      } while (seconds < MIN_SECONDS);
      const cpu = process.cpuUsage(cpu0);
      const cpuSeconds = (cpu.user + cpu.system) / 1e6; // includes V8's helper threads
      if (Number.isNaN(sink)) say(`${label}: NaN fitness`);
      return { evaluations: evals, seconds, passes, evalsPerSec: evals / seconds, cpuSeconds, evalsPerCpuSec: evals / cpuSeconds };
    });

  say(`WASM in Node ${process.version}: Core.evaluate of ${BASELINE_COMMIT}, one genome per call (the v3 scalar core)`);
  const before = timed('evaluate (v3)', () => {
    let sink = 0;
    for (const g of genomes) sink += baseline.evaluate(g)[0];
    return { sink, evals: genomes.length };
  });
  say('WASM in Node: Core.evaluate, one genome per call (scalar)');
  const single = timed('evaluate', () => {
    let sink = 0;
    for (const g of genomes) sink += core.evaluate(g)[0];
    return { sink, evals: genomes.length };
  });
  say(`WASM in Node: Core.evaluate_batch, ${BATCH} genomes per call (two at a time in SIMD lanes)`);
  const batch = timed('evaluate_batch', () => {
    let sink = 0;
    let evals = 0;
    for (const b of batches) {
      const out = core.evaluate_batch(b);
      sink += out[0];
      evals += out.length / stride;
    }
    return { sink, evals };
  });
  // The product's workload: a search, whose children are near copies of their parents, so
  // the two lanes part ways less often than with random genomes, and most children are
  // recalled from their parents' motions (docs/physics.md §10) unless `recall` is false.
  const searchSpec = JSON.stringify({ config, algorithm: { preset: SEARCH_PRESET }, budget: SEARCH_BUDGET, seed: 0 });
  let recallCounts = null;
  // The core of BASELINE_COMMIT predates the joints' strength settings (they only act on the
  // strength-limited model): its run leaves them out.
  const { jointStrength: _strength, jointPower: _power, ...baselinePhysics } = config.physics;
  const baselineSpec = JSON.stringify({
    config: { ...config, physics: baselinePhysics },
    algorithm: { preset: SEARCH_PRESET },
    budget: SEARCH_BUDGET,
    seed: 0,
  });
  const search = (module, recall = true) => {
    const run = new module.SearchRun(module === baselinePkgModule ? baselineSpec : searchSpec);
    if (!recall) run.set_recall(false);
    while (!run.done()) run.step(1000);
    const best = run.best_fitness();
    if (recall && run.recall_counts) recallCounts = Array.from(run.recall_counts());
    run.free();
    return best;
  };
  const searchBest = search(baselinePkgModule);
  if (searchBest !== search(pkg) || searchBest !== search(pkg, false))
    throw new Error(`WASM: the ${SEARCH_PRESET} run differs from the core of ${BASELINE_COMMIT}`);
  say(`WASM in Node: a ${SEARCH_PRESET} run of ${SEARCH_BUDGET} evaluations, core of ${BASELINE_COMMIT} (v3 scalar)`);
  const searchBefore = timed('search (v3)', () => ({ sink: search(baselinePkgModule), evals: SEARCH_BUDGET }));
  say(`WASM in Node: a ${SEARCH_PRESET} run of ${SEARCH_BUDGET} evaluations (its generations in lanes, nothing recalled)`);
  const searchLanes = timed('search', () => ({ sink: search(pkg, false), evals: SEARCH_BUDGET }));
  say(`WASM in Node: a ${SEARCH_PRESET} run of ${SEARCH_BUDGET} evaluations (in lanes, children recalled)`);
  const searchRecall = timed('search (recall)', () => ({ sink: search(pkg), evals: SEARCH_BUDGET }));
  // The strength-limited articulated model (docs/physics.md §11): the same genomes, one per
  // call (its step has no lane form yet), and the search with its children recalled.
  const dynamicConfig = { ...config, physics: { ...config.physics, model: 'dynamic' } };
  const dynamicCore = new pkg.Core(JSON.stringify(dynamicConfig));
  const dynamicFits = genomes.map((g) => dynamicCore.evaluate(g)[0]);
  const t0 = process.hrtime.bigint();
  do
    genomes.forEach((g) => {
      dynamicCore.evaluate(g);
    });
  while (Number(process.hrtime.bigint() - t0) / 1e9 < WARM_UP_SECONDS);
  say('WASM in Node: Core.evaluate on the strength-limited model, one genome per call');
  const dynamicSingle = timed('evaluate (dynamic)', () => {
    let sink = 0;
    for (const g of genomes) sink += dynamicCore.evaluate(g)[0];
    return { sink, evals: genomes.length };
  });
  const dynamicSpec = JSON.stringify({ config: dynamicConfig, algorithm: { preset: SEARCH_PRESET }, budget: SEARCH_BUDGET, seed: 0 });
  const dynamicSearch = () => {
    const run = new pkg.SearchRun(dynamicSpec);
    while (!run.done()) run.step(1000);
    const best = run.best_fitness();
    run.free();
    return best;
  };
  say(`WASM in Node: a ${SEARCH_PRESET} run of ${SEARCH_BUDGET} evaluations on the strength-limited model (children recalled)`);
  const dynamicSearchRecall = timed('search (dynamic, recall)', () => ({ sink: dynamicSearch(), evals: SEARCH_BUDGET }));
  const common = {
    genomes: GENOMES,
    stepsPerEval: Math.round(config.physics.duration / config.physics.dt),
    dt: config.physics.dt,
    duration: config.physics.duration,
    meanFitness: mean,
    invalid: fits.length - valid.length,
    fitnessHash: fnv1a(fits),
  };
  return [
    {
      engine: `wasm ${BASELINE_COMMIT} (evaluate, v3 scalar core)`,
      ...before.result,
      ...common,
      fitnessHash: fnv1a(baselineFits),
      otherLoad: before.otherLoad,
      nicedLoad: before.nicedLoad,
    },
    { engine: 'wasm (evaluate)', ...single.result, ...common, otherLoad: single.otherLoad, nicedLoad: single.nicedLoad },
    {
      engine: `wasm (evaluate_batch ×${BATCH}, lanes)`,
      ...batch.result,
      ...common,
      otherLoad: batch.otherLoad,
      nicedLoad: batch.nicedLoad,
    },
    {
      engine: `wasm ${BASELINE_COMMIT} (${SEARCH_PRESET} run, v3 scalar core)`,
      ...searchBefore.result,
      ...common,
      meanFitness: Number.NaN,
      fitnessHash: null,
      otherLoad: searchBefore.otherLoad,
      nicedLoad: searchBefore.nicedLoad,
    },
    {
      engine: `wasm (${SEARCH_PRESET} run, lanes)`,
      ...searchLanes.result,
      ...common,
      meanFitness: Number.NaN,
      fitnessHash: null,
      otherLoad: searchLanes.otherLoad,
      nicedLoad: searchLanes.nicedLoad,
    },
    {
      engine: `wasm (${SEARCH_PRESET} run, lanes and recall)`,
      ...searchRecall.result,
      ...common,
      meanFitness: Number.NaN,
      fitnessHash: null,
      recalled: recallCounts ? recallCounts[0] : null,
      otherLoad: searchRecall.otherLoad,
      nicedLoad: searchRecall.nicedLoad,
    },
    {
      engine: 'wasm dynamic (evaluate)',
      ...dynamicSingle.result,
      ...common,
      meanFitness: dynamicFits.filter(Number.isFinite).reduce((a, b) => a + b, 0) / Math.max(1, dynamicFits.filter(Number.isFinite).length),
      fitnessHash: fnv1a(dynamicFits),
      otherLoad: dynamicSingle.otherLoad,
      nicedLoad: dynamicSingle.nicedLoad,
    },
    {
      engine: `wasm dynamic (${SEARCH_PRESET} run, recall)`,
      ...dynamicSearchRecall.result,
      ...common,
      meanFitness: Number.NaN,
      fitnessHash: null,
      otherLoad: dynamicSearchRecall.otherLoad,
      nicedLoad: dynamicSearchRecall.nicedLoad,
    },
  ];
}

const sleep = (ms) => Atomics.wait(new Int32Array(new SharedArrayBuffer(4)), 0, 0, ms);

/** Cores busy over `seconds`, niced jobs included (they yield the CPU to us, but they
 * still slow the benchmark down through shared caches and memory). */
function busyCores(seconds) {
  const a = cpuTimes();
  sleep(seconds * 1000);
  const busy = busyBetween(a, cpuTimes());
  return busy.normal + busy.nice;
}

if (WAIT_IDLE_MINUTES > 0) {
  const deadline = Date.now() + WAIT_IDLE_MINUTES * 60_000;
  for (;;) {
    const busy = busyCores(3);
    if (busy < 0.25) break;
    if (Date.now() > deadline) {
      say(`still ${busy.toFixed(2)} cores busy after ${WAIT_IDLE_MINUTES} min: measuring anyway`);
      break;
    }
    say(`waiting for an idle machine (${busy.toFixed(2)} cores busy)`);
    sleep(10_000);
  }
}

const load0 = os.loadavg();
say(`load average before measuring: ${load0.map((x) => x.toFixed(2)).join(' ')} (${os.cpus().length} cores)`);
const args = ['--genomes', String(GENOMES), '--min-seconds', String(MIN_SECONDS)];

/** One round: every engine once, in the same order. */
async function round() {
  say('native core, one genome at a time (scalar)');
  const nativeRun = sampled(() => runJson(NATIVE_BIN, args));
  const native = { ...nativeRun.result, otherLoad: nativeRun.otherLoad, nicedLoad: nativeRun.nicedLoad };
  say('native core, batches in SIMD lanes');
  const lanesRun = sampled(() => runJson(NATIVE_BIN, [...args, '--lanes']));
  const nativeLanes = { ...lanesRun.result, otherLoad: lanesRun.otherLoad, nicedLoad: lanesRun.nicedLoad };
  say('native core, the strength-limited model, one genome at a time');
  const dynamicRun = sampled(() => runJson(NATIVE_BIN, [...args, '--dynamic']));
  const nativeDynamic = { ...dynamicRun.result, otherLoad: dynamicRun.otherLoad, nicedLoad: dynamicRun.nicedLoad };
  const [wasmBaseline, wasm, wasmBatch, searchBaseline, searchLanes, searchRecall, wasmDynamic, dynamicSearchRecall] = await wasmBench();
  const rapier = [];
  if (RAPIER_BIN) {
    say('rapier2d-f64, default solver');
    const a = sampled(() => runJson(RAPIER_BIN, args));
    rapier.push({ ...a.result, label: 'rapier2d (default solver)', otherLoad: a.otherLoad, nicedLoad: a.nicedLoad });
    say('rapier2d-f64, 4 PGS iterations per substep (joints track the servo better)');
    const b = sampled(() => runJson(RAPIER_BIN, [...args, '--pgs-iterations', '4']));
    rapier.push({ ...b.result, label: 'rapier2d (4 PGS iterations)', otherLoad: b.otherLoad, nicedLoad: b.nicedLoad });
  }
  return {
    native,
    nativeLanes,
    wasmBaseline,
    wasm,
    wasmBatch,
    searchBaseline,
    searchLanes,
    searchRecall,
    nativeDynamic,
    wasmDynamic,
    dynamicSearchRecall,
    rapier,
  };
}

const rounds = [];
for (let k = 0; k < ROUNDS; k++) {
  say(`round ${k + 1} of ${ROUNDS}`);
  rounds.push(await round());
}
const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
};
/** One engine across the rounds: median rates, the worst load seen, the first round's
 * fitness and sanity figures (identical in every round). */
function acrossRounds(pick) {
  const list = rounds.map(pick);
  return {
    ...list[0],
    evalsPerSec: median(list.map((r) => r.evalsPerSec)),
    evalsPerCpuSec: median(list.map((r) => r.evalsPerCpuSec)),
    perRound: list.map((r) => r.evalsPerSec),
    otherLoad: Math.max(...list.map((r) => r.otherLoad)),
    nicedLoad: Math.max(...list.map((r) => r.nicedLoad)),
  };
}
const native = acrossRounds((r) => r.native);
const nativeLanes = acrossRounds((r) => r.nativeLanes);
const wasmBaseline = acrossRounds((r) => r.wasmBaseline);
const wasm = acrossRounds((r) => r.wasm);
const wasmBatch = acrossRounds((r) => r.wasmBatch);
const searchBaseline = acrossRounds((r) => r.searchBaseline);
const searchLanes = acrossRounds((r) => r.searchLanes);
const searchRecall = acrossRounds((r) => r.searchRecall);
const nativeDynamic = acrossRounds((r) => r.nativeDynamic);
const wasmDynamic = acrossRounds((r) => r.wasmDynamic);
const dynamicSearchRecall = acrossRounds((r) => r.dynamicSearchRecall);
const rapier = rounds[0].rapier.map((_, i) => acrossRounds((r) => r.rapier[i]));
const load1 = os.loadavg();

// --- report -----------------------------------------------------------------------------

const rows = [
  { label: 'native core, scalar', ...native },
  { label: 'native core, lanes', ...nativeLanes },
  { label: `WASM core of ${BASELINE_COMMIT}, evaluate (v3 scalar)`, ...wasmBaseline },
  { label: 'WASM core, evaluate (scalar)', ...wasm },
  { label: `WASM core, evaluate_batch ×${BATCH} (lanes)`, ...wasmBatch },
  { label: `WASM core of ${BASELINE_COMMIT}, a ${SEARCH_PRESET} run (v3 scalar)`, ...searchBaseline },
  { label: `WASM core, a ${SEARCH_PRESET} run (lanes)`, ...searchLanes },
  { label: `WASM core, a ${SEARCH_PRESET} run (lanes and recall)`, ...searchRecall },
  { label: 'native core, strength-limited model', ...nativeDynamic },
  { label: 'WASM core, strength-limited model, evaluate', ...wasmDynamic },
  { label: `WASM core, strength-limited model, a ${SEARCH_PRESET} run (recall)`, ...dynamicSearchRecall },
  ...rapier,
];
const rapierDefault = rapier[0];
/** Per-round ratios of engine a to engine b (`key` = evalsPerSec or evalsPerCpuSec) and
 * their median. */
function ratioAcross(a, b, key = 'evalsPerSec') {
  const values = rounds.map((r) => (a(r) && b(r) ? a(r)[key] / b(r)[key] : null));
  return values.includes(null) ? null : { median: median(values), perRound: values };
}
const R = {
  native: (r) => r.native,
  nativeLanes: (r) => r.nativeLanes,
  wasmBaseline: (r) => r.wasmBaseline,
  wasm: (r) => r.wasm,
  wasmBatch: (r) => r.wasmBatch,
  searchBaseline: (r) => r.searchBaseline,
  searchLanes: (r) => r.searchLanes,
  searchRecall: (r) => r.searchRecall,
  nativeDynamic: (r) => r.nativeDynamic,
  wasmDynamic: (r) => r.wasmDynamic,
  dynamicSearchRecall: (r) => r.dynamicSearchRecall,
  rapier: (r) => r.rapier[0],
  rapierTuned: (r) => r.rapier[1],
};
const ratioDetail = {
  wasmLanesOverScalar: ratioAcross(R.wasmBatch, R.wasm),
  wasmLanesOverBaseline: ratioAcross(R.wasmBatch, R.wasmBaseline),
  wasmScalarOverBaseline: ratioAcross(R.wasm, R.wasmBaseline),
  searchLanesOverBaseline: ratioAcross(R.searchLanes, R.searchBaseline),
  searchRecallOverBaseline: ratioAcross(R.searchRecall, R.searchBaseline),
  nativeLanesOverScalar: ratioAcross(R.nativeLanes, R.native),
  wasmLanesOverRapier: ratioAcross(R.wasmBatch, R.rapier),
  wasmOverNative: ratioAcross(R.wasm, R.native),
  wasmBatchOverNative: ratioAcross(R.wasmBatch, R.native),
  wasmOverRapier: ratioAcross(R.wasm, R.rapier),
  nativeOverRapier: ratioAcross(R.native, R.rapier),
  wasmOverRapierTuned: ratioAcross(R.wasm, R.rapierTuned),
  nativeOverRapierTuned: ratioAcross(R.native, R.rapierTuned),
  dynamicOverStudyWasm: ratioAcross(R.wasmDynamic, R.wasm),
  dynamicOverStudyNative: ratioAcross(R.nativeDynamic, R.native),
  dynamicRecallOverScalar: ratioAcross(R.dynamicSearchRecall, R.wasmDynamic),
  dynamicWasmOverRapier: ratioAcross(R.wasmDynamic, R.rapier),
};
const ratios = Object.fromEntries(Object.entries(ratioDetail).map(([k, v]) => [k, v ? v.median : null]));
const ratiosPerCpuSecond = Object.fromEntries(
  Object.entries({
    wasmLanesOverScalar: ratioAcross(R.wasmBatch, R.wasm, 'evalsPerCpuSec'),
    wasmLanesOverBaseline: ratioAcross(R.wasmBatch, R.wasmBaseline, 'evalsPerCpuSec'),
    nativeLanesOverScalar: ratioAcross(R.nativeLanes, R.native, 'evalsPerCpuSec'),
    wasmOverNative: ratioAcross(R.wasm, R.native, 'evalsPerCpuSec'),
    wasmOverRapier: ratioAcross(R.wasm, R.rapier, 'evalsPerCpuSec'),
    nativeOverRapier: ratioAcross(R.native, R.rapier, 'evalsPerCpuSec'),
  }).map(([k, v]) => [k, v ? v.median : null]),
);
// The targets are the product's path: batches in lanes (searches evaluate batches).
const targets = {
  wasmLanesOverBaseline: {
    target: TARGET_LANES_OVER_BASELINE,
    value: ratios.wasmLanesOverBaseline,
    met: ratios.wasmLanesOverBaseline >= TARGET_LANES_OVER_BASELINE,
  },
  searchRecallOverBaseline: {
    target: TARGET_LANES_OVER_BASELINE,
    value: ratios.searchRecallOverBaseline,
    met: ratios.searchRecallOverBaseline >= TARGET_LANES_OVER_BASELINE,
  },
  wasmEvalsPerSec: {
    target: TARGET_WASM_EVALS,
    value: wasmBatch.evalsPerSec,
    met: wasmBatch.evalsPerSec >= TARGET_WASM_EVALS,
  },
  wasmOverRapier:
    ratios.wasmLanesOverRapier === null
      ? null
      : {
          target: TARGET_RAPIER_RATIO,
          value: ratios.wasmLanesOverRapier,
          met: ratios.wasmLanesOverRapier >= TARGET_RAPIER_RATIO,
        },
};
targets.dynamicOverStudy = {
  target: TARGET_DYNAMIC_OVER_STUDY,
  value: ratios.dynamicOverStudyWasm,
  met: ratios.dynamicOverStudyWasm >= TARGET_DYNAMIC_OVER_STUDY,
};
targets.dynamicRecall = {
  target: TARGET_DYNAMIC_RECALL,
  value: ratios.dynamicRecallOverScalar,
  met: ratios.dynamicRecallOverScalar >= TARGET_DYNAMIC_RECALL,
};
const sameDynamicFitness = rounds.every((r) => r.wasmDynamic.fitnessHash === r.nativeDynamic.fitnessHash);
const sameFitness = rounds.every((r) =>
  [r.nativeLanes, r.wasmBaseline, r.wasm, r.wasmBatch].every((e) => e.fitnessHash === r.native.fitnessHash),
);

const fmt = (x, d = 0) =>
  x === null || x === undefined || Number.isNaN(x)
    ? '—'
    : x.toLocaleString('en-US', { minimumFractionDigits: d, maximumFractionDigits: d });
const lines = [];
lines.push('');
lines.push(
  `Evaluation throughput, Mr. Star-Man jump, dt ${native.dt} s × ${native.duration} s = ${native.stepsPerEval} steps, ${GENOMES} genomes, single thread`,
);
lines.push(
  `${cpuModel()}, ${os.cpus().length} cores; load average ${load0.map((x) => x.toFixed(2)).join(' ')} before, ${load1.map((x) => x.toFixed(2)).join(' ')} after`,
);
lines.push('');
lines.push(`Medians over ${ROUNDS} rounds (each round measures every engine once, in the order below).`);
lines.push('');
lines.push(
  '| engine | evaluations/s | per round | µs/evaluation | evaluations per CPU-s | mean fitness (m) | other load (cores) | niced load (cores) |',
);
lines.push('| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |');
for (const r of rows) {
  lines.push(
    `| ${r.label} | ${fmt(r.evalsPerSec)} | ${r.perRound.map((x) => fmt(x)).join(' / ')} | ${fmt(1e6 / r.evalsPerSec, 1)} | ${fmt(r.evalsPerCpuSec)} | ${fmt(r.meanFitness, 4)} | ${fmt(r.otherLoad, 2)} | ${fmt(r.nicedLoad, 2)} |`,
  );
}
lines.push('');
const rounded = (d, digits) => (d ? `${fmt(d.median, digits)}× (rounds: ${d.perRound.map((x) => fmt(x, digits)).join(', ')})` : '—');
lines.push(`lanes / scalar, WASM     ${rounded(ratioDetail.wasmLanesOverScalar, 2)}`);
lines.push(
  `lanes / v3 scalar, WASM  ${rounded(ratioDetail.wasmLanesOverBaseline, 2)}; scalar / v3 scalar ${rounded(ratioDetail.wasmScalarOverBaseline, 2)}`,
);
lines.push(`${SEARCH_PRESET} run, lanes / v3 scalar, WASM  ${rounded(ratioDetail.searchLanesOverBaseline, 2)}`);
lines.push(
  `${SEARCH_PRESET} run, lanes and recall / v3 scalar, WASM  ${rounded(ratioDetail.searchRecallOverBaseline, 2)}; ` +
    `${fmt(rounds[0].searchRecall.recalled)} of ${fmt(SEARCH_BUDGET)} evaluations recalled`,
);
lines.push(`lanes / scalar, native   ${rounded(ratioDetail.nativeLanesOverScalar, 2)}`);
lines.push(`WASM lanes / rapier2d    ${rounded(ratioDetail.wasmLanesOverRapier, 1)}`);
lines.push(`WASM / native            ${rounded(ratioDetail.wasmOverNative, 2)}; batch: ${rounded(ratioDetail.wasmBatchOverNative, 2)}`);
lines.push(
  `WASM / rapier2d          ${rounded(ratioDetail.wasmOverRapier, 1)}; against rapier with 4 PGS iterations: ${rounded(ratioDetail.wasmOverRapierTuned, 1)}`,
);
lines.push(
  `native / rapier2d        ${rounded(ratioDetail.nativeOverRapier, 1)}; against rapier with 4 PGS iterations: ${rounded(ratioDetail.nativeOverRapierTuned, 1)}`,
);
lines.push(
  `per CPU-second           lanes/scalar WASM ${fmt(ratiosPerCpuSecond.wasmLanesOverScalar, 2)}×, lanes/v3 scalar WASM ${fmt(ratiosPerCpuSecond.wasmLanesOverBaseline, 2)}×, native ${fmt(ratiosPerCpuSecond.nativeLanesOverScalar, 2)}×; WASM/native ${fmt(ratiosPerCpuSecond.wasmOverNative, 2)}×, WASM/rapier2d ${fmt(ratiosPerCpuSecond.wasmOverRapier, 1)}×, native/rapier2d ${fmt(ratiosPerCpuSecond.nativeOverRapier, 1)}×`,
);
lines.push(
  `strength-limited model   WASM / study's servos WASM ${rounded(ratioDetail.dynamicOverStudyWasm, 2)}; native ${rounded(ratioDetail.dynamicOverStudyNative, 2)}; ` +
    `WASM / rapier2d ${rounded(ratioDetail.dynamicWasmOverRapier, 1)}; fitness native and WASM ${sameDynamicFitness ? 'bit-identical' : 'DIFFER'}`,
);
lines.push(
  `fitness, every path      ${sameFitness ? `bit-identical (native and WASM, scalar and lanes, and the core of ${BASELINE_COMMIT})` : `DIFFER (native ${native.fitnessHash}, WASM ${wasm.fitnessHash})`}`,
);
lines.push('');
const verdict = (ok) => (ok ? 'MET' : 'NOT MET');
lines.push(
  `target: WASM lanes ≥ ${TARGET_LANES_OVER_BASELINE}× v3 scalar     ${verdict(targets.wasmLanesOverBaseline.met)} (${fmt(ratios.wasmLanesOverBaseline, 2)}×; against this build's scalar ${fmt(ratios.wasmLanesOverScalar, 2)}×)`,
);
lines.push(
  `target: a ${SEARCH_PRESET} run ≥ ${TARGET_LANES_OVER_BASELINE}× v3 scalar    ${verdict(targets.searchRecallOverBaseline.met)} (${fmt(ratios.searchRecallOverBaseline, 2)}×, lanes and recall; ${fmt(ratios.searchLanesOverBaseline, 2)}× with nothing recalled)`,
);
lines.push(
  `target: WASM ≥ ${fmt(TARGET_WASM_EVALS)} evaluations/s     ${verdict(targets.wasmEvalsPerSec.met)} (${fmt(wasmBatch.evalsPerSec)}/s, lanes; ${fmt(searchRecall.evalsPerSec)}/s in a ${SEARCH_PRESET} run)`,
);
lines.push(
  `target: strength-limited ≥ ${TARGET_DYNAMIC_OVER_STUDY}× the study's servos, WASM  ${verdict(targets.dynamicOverStudy.met)} (${fmt(ratios.dynamicOverStudyWasm, 2)}×, one genome per call)`,
);
lines.push(
  `target: strength-limited ${SEARCH_PRESET} run with recall ≥ ${TARGET_DYNAMIC_RECALL}× its simulated rate  ${verdict(targets.dynamicRecall.met)} (${fmt(ratios.dynamicRecallOverScalar, 2)}×)`,
);
if (targets.wasmOverRapier) {
  lines.push(
    `target: WASM ≥ ${TARGET_RAPIER_RATIO}× rapier2d             ${verdict(targets.wasmOverRapier.met)} (${fmt(ratios.wasmLanesOverRapier, 1)}×, lanes)`,
  );
}
if (rapier.length) {
  const t = rapierDefault.tracking;
  lines.push('');
  lines.push(
    `rapier sanity: standing COM ${rapierDefault.standing.initialComHeight.toFixed(4)} → ${rapierDefault.standing.finalComHeight.toFixed(4)} m, ground force (last second) ${rapierDefault.standing.groundForce.toFixed(1)} N vs weight ${rapierDefault.standing.weight.toFixed(1)} N; joint rate error (rms) ${t.rmsRateError.toFixed(3)} of ${t.rmsCommandedRate.toFixed(3)} rad/s commanded (tuned: ${rapier[1].tracking.rmsRateError.toFixed(3)} of ${rapier[1].tracking.rmsCommandedRate.toFixed(3)})`,
  );
}
const busy = rows.some((r) => r.otherLoad > 0.25);
if (busy)
  lines.push('\nWARNING: other processes used more than a quarter of a core during a measurement; re-run when the machine is idle.');
else if (rows.some((r) => r.nicedLoad > 0.25))
  lines.push('\nNote: niced background jobs ran meanwhile (they yield the CPU, but share caches and memory).');
console.log(lines.join('\n'));

const result = {
  date: new Date().toISOString(),
  command: 'npm run bench',
  machine: {
    cpu: cpuModel(),
    cores: os.cpus().length,
    node: process.version,
    rustc: version('rustc', ['--version']),
  },
  loadAverage: { before: load0, after: load1 },
  settings: {
    genomes: GENOMES,
    minSeconds: MIN_SECONDS,
    rounds: ROUNDS,
    dt: native.dt,
    duration: native.duration,
    stepsPerEval: native.stepsPerEval,
  },
  engines: rows,
  ratios,
  ratiosPerRound: Object.fromEntries(Object.entries(ratioDetail).map(([k, v]) => [k, v ? v.perRound : null])),
  ratiosPerCpuSecond,
  targets,
  nativeWasmFitnessIdentical: sameFitness,
  busyDuringMeasurement: busy,
};
mkdirSync(path.dirname(RESULTS), { recursive: true });
writeFileSync(RESULTS, `${JSON.stringify(result, null, 2)}\n`);
say(`wrote ${path.relative(ROOT, RESULTS)}`);
