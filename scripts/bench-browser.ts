/**
 * Browser throughput against the core's own single-thread rate, in one run:
 *
 *   npm run bench:browser [-- --budget 40000 --reps 2 --compare-runs 4 --compare-budget 5000 --study-budget 4000 --figure10]
 *
 * Workloads (Mr. Star-Man jump, default physics, SPHC-1, seed 0):
 * - "Evolve, 1 worker" and "Evolve, 2 workers": one run of `budget` evaluations started
 *   from the Evolve view's own controls (parallelism left on Automatic), dist/ served by
 *   `vite preview`, `?workers=N`; timed by the page from Start to the end, so the page's
 *   live chart, replay and progress are included;
 * - "Compare, 2 workers": `compare-runs` runs of `compare-budget` from the Compare view;
 * - in Node, on 2 worker_threads through the coordinator: the same run of `budget` twice
 *   at once (`runJobs`, whole runs: what two threads give this core on this host, the
 *   ceiling for any 2-worker run), and the run once in lineages (the Evolve view's mode);
 * - what the lineage split itself costs, timed in this one thread: two replicas each
 *   climbing its half of the rows (five of SPHC-1's ten a round)
 *   against one climbing all ten, and how unequal the two halves' climbs are.
 * Each beside the core's single-thread rate in Node: the same runs stepped by a
 * `SearchRun` in this process (direct evaluation, no coordinator, no workers), measured
 * right before and right after each browser run, so a ratio compares rates of the same
 * minutes on a shared machine whose speed drifts. Every workload runs `reps` times; each
 * rep's ratio is printed, and the best rates. Also printed: the page's main-thread task
 * time during each run (Chrome's `Performance.getMetrics`), the messages per 1,000
 * evaluations of each parallelism on the Node coordinator, and the speed goals (a
 * 40,000-evaluation run in under 2 s; the study's Figure 10, 19 presets × 10 runs ×
 * 40,000, in under 5 minutes, extrapolated from each study preset's own rate in Node, one run
 * of `study-budget`, times the Compare view's gain on 2 workers; with `--figure10` also run
 * in the Compare view, 19 presets × 10 runs × 40,000, and timed). The browser's
 * best fitness must equal the direct run's, or the benchmark fails; the rates themselves
 * never fail it.
 *
 * Responsiveness (the timings the e2e tests do not assert, reported with their targets):
 * - click latency during a 400,000-evaluation SPHC-1 run on 2 workers: twelve rounds of
 *   clicks (switching views, changing the replay speed), each click's time from the
 *   event's creation to the end of its handlers (`__evomotion.inputLatencyMs`, which
 *   includes any wait for a busy main thread); target: every click under 200 ms;
 * - the page's longest main-thread task (the long-task observer) while a link with the
 *   heaviest legal physics (10 million steps) opens and its replay is computed on the
 *   trace worker, from the moment the app is ready to the replay shown; target: none over
 *   200 ms.
 */
import { existsSync } from 'node:fs';
import { availableParallelism, cpus } from 'node:os';
import { parseArgs } from 'node:util';
import { chromium, type Page } from '@playwright/test';
import { preview } from 'vite';
import type { WorkerEndpoint } from '../web/src/workers/endpoint';
import { Coordinator, type Parallelism } from '../web/src/workers/coordinator';
import { startCoreNodeWorker } from '../web/src/workers/node-endpoint';
import { transferablesOf } from '../web/src/workers/protocol';
import type { CoreModule, SearchModule } from '../web/src/wasm/core';
import { loadCoreNode } from '../web/src/wasm/node';
import { encodeShareUrl, type SharedState } from '../web/src/config/share';
import { CATALOGUE } from '../web/src/generated/catalogue';

const { values } = parseArgs({
  options: {
    budget: { type: 'string' },
    reps: { type: 'string' },
    'compare-runs': { type: 'string' },
    'compare-budget': { type: 'string' },
    'study-budget': { type: 'string' },
    figure10: { type: 'boolean' },
    port: { type: 'string' },
  },
  strict: true,
});
const budget = Number(values.budget ?? 40_000);
const reps = Number(values.reps ?? 2);
const compareRuns = Number(values['compare-runs'] ?? 4);
const compareBudget = Number(values['compare-budget'] ?? 5000);
const studyBudget = Number(values['study-budget'] ?? 4000);
const runFigure10 = values.figure10 === true;
const port = Number(values.port ?? 4181);
const PRESET = 'SPHC-1';

if (!existsSync('dist/index.html')) {
  console.error('dist/ is missing: run `npm run build:web` (or `npx vite build`) first.');
  process.exit(1);
}

const core = loadCoreNode() as CoreModule & SearchModule;
const presets = JSON.parse(core.presets_json()) as {
  figures: { id: string; figure: unknown }[];
  problems: { id: string; fitness: unknown }[];
  physics: unknown;
};
const config = {
  figure: presets.figures.find((f) => f.id === 'star-man')!.figure,
  physics: presets.physics,
  fitness: presets.problems.find((p) => p.id === 'jump')!.fitness,
};
const spec = (seed: number, b: number) => ({ config, algorithm: { preset: PRESET }, budget: b, seed });

interface Sample {
  evalsPerSecond: number;
  /** Best fitness of each run, for the cross-check. */
  best: number[];
  /** Page main-thread task time as a share of the run's wall time (browser only). */
  mainThread?: number;
}

// ---------- Node, direct: one SearchRun in this process ----------
function nodeDirect(runs: number, b: number): Sample {
  const best: number[] = [];
  const t0 = performance.now();
  for (let seed = 0; seed < runs; seed++) {
    const run = new core.SearchRun(JSON.stringify(spec(seed, b)));
    while (!run.done()) run.step(1000);
    best.push(run.best_fitness());
    run.free();
  }
  const ms = performance.now() - t0;
  return { evalsPerSecond: (runs * b) / (ms / 1000), best };
}

/**
 * Each of the study's 19 presets (the first 19 of the preset list: RG&T and Table 2), one
 * run of `b` (seed 0) stepped in this thread: its evaluations/s and the share of them
 * recalled from a parent's motion (docs/physics.md §10), which differs widely between
 * algorithms, so that no single preset's rate stands for Figure 10.
 */
function studyRates(b: number): { preset: string; rate: number; recalled: number }[] {
  const names = (JSON.parse(core.algorithm_presets_json()) as { name: string }[]).map((p) => p.name).slice(0, 19);
  return names.map((preset) => {
    const run = new core.SearchRun(JSON.stringify({ config, algorithm: { preset }, budget: b, seed: 0 }));
    const t0 = performance.now();
    while (!run.done()) run.step(1000);
    const ms = performance.now() - t0;
    const [recalled = 0] = run.recall_counts();
    run.free();
    return { preset, rate: b / (ms / 1000), recalled: recalled / b };
  });
}

// ---------- Node coordinator: messages per parallelism ----------
async function messageProfile(mode: Parallelism, workers: number, b: number): Promise<{ messages: number; bytes: number; rate: number }> {
  let messages = 0;
  let bytes = 0;
  const counted = (): WorkerEndpoint => {
    const ep = startCoreNodeWorker();
    return {
      ...ep,
      post(message, transfer) {
        messages++;
        for (const buf of transferablesOf(message)) bytes += buf.byteLength;
        ep.post(message, transfer);
      },
      listen(onMessage, onError) {
        ep.listen((data) => {
          messages++;
          for (const buf of transferablesOf(data)) bytes += buf.byteLength;
          onMessage(data);
        }, onError);
      },
    };
  };
  const c = new Coordinator(counted, workers);
  await c.start();
  try {
    messages = 0;
    bytes = 0;
    const t0 = performance.now();
    await c.runSearch({ id: `profile-${mode}`, spec: spec(0, b) }, mode).result;
    const ms = performance.now() - t0;
    return { messages: (1000 * messages) / b, bytes: (1000 * bytes) / b, rate: b / (ms / 1000) };
  } finally {
    c.close();
  }
}

// ---------- Node, 2 worker threads through the coordinator ----------
/**
 * The run twice at once (whole runs), or once in lineages; worker start-up is not timed,
 * and the workers warm up as the app's do.
 */
async function nodeThreads(kind: 'pair' | 'lineages'): Promise<Sample> {
  const c = new Coordinator(startCoreNodeWorker, 2, { warmUp: true });
  await c.start();
  try {
    const t0 = performance.now();
    const results =
      kind === 'pair'
        ? await c.runJobs([0, 1].map((i) => ({ id: `pair-${i}`, spec: spec(0, budget) })))
        : [await c.runSearch({ id: 'lineages', spec: spec(0, budget) }, 'lineages').result];
    const ms = performance.now() - t0;
    return { evalsPerSecond: (results.length * budget) / (ms / 1000), best: [results[0]!.bestFitness] };
  } finally {
    c.close();
  }
}

// ---------- the lineage split, in this thread ----------
/**
 * Two replicas climb their shares of every exchange of the run one after the other, and a
 * third climbs the whole rows; `share` is the whole climb's time over the mean share's ×2
 * (below 1 when half the rows use the lanes worse), `imbalance` the sum of each exchange's
 * slower share over the sum of its mean share; 2 · share / imbalance is the speed-up 2
 * workers could give on ideal cores.
 */
function lineageSplit(b: number, rounds: number): { share: number; imbalance: number; exchanges: number } {
  const json = JSON.stringify(spec(0, b));
  const replicas = [new core.SearchRun(json), new core.SearchRun(json)];
  const whole = new core.SearchRun(json);
  let slower = 0;
  let mean = 0;
  let alone = 0;
  let exchanges = 0;
  try {
    while (!replicas[0]!.done()) {
      const ms: number[] = [];
      const parts = replicas.map((r, shard) => {
        const t0 = performance.now();
        const f = r.climb(shard, 2, rounds);
        ms.push(performance.now() - t0);
        return f;
      });
      const climbed = replicas[0]!.climbed_rounds();
      const lengths = Uint32Array.from(parts, (f) => f.length);
      const flat = new Float64Array(lengths[0]! + lengths[1]!);
      flat.set(parts[0]!);
      flat.set(parts[1]!, lengths[0]);
      for (const r of replicas) r.replay_climbed(climbed, flat, lengths);
      const t0 = performance.now();
      const f = whole.climb(0, 1, climbed);
      alone += performance.now() - t0;
      whole.replay_climbed(climbed, f, Uint32Array.of(f.length));
      slower += Math.max(ms[0]!, ms[1]!);
      mean += (ms[0]! + ms[1]!) / 2;
      exchanges++;
    }
  } finally {
    for (const r of [...replicas, whole]) r.free();
  }
  return { share: alone / (2 * mean), imbalance: slower / mean, exchanges };
}

// ---------- Chromium, through the app's UI ----------
interface PageDebug {
  evolve: { status: string; evaluations: number; bestFitness: number; elapsedMs: number } | null;
  compare: { status: string; evaluations: number; elapsedMs: number; finished: number; means: Record<string, number> };
}
const pageDebug = (page: Page): Promise<PageDebug> => page.evaluate(() => (window as unknown as { __evomotion: PageDebug }).__evomotion);

/**
 * Waits for `#id[data-status="done"]`, looking twice a second: Playwright's
 * `waitForSelector` queries the page on every DOM change, which during a run is main-thread
 * time taken from the workers on a 2-core machine (the page's own clock times the run).
 */
async function waitDone(page: Page, id: string, timeout: number): Promise<void> {
  await page.waitForFunction((id) => document.getElementById(id)?.dataset.status === 'done', id, { polling: 500, timeout });
}

async function openPage(page: Page, workers: number): Promise<void> {
  await page.goto(`http://127.0.0.1:${port}/?workers=${workers}`);
  await page.waitForSelector('#status[data-phase="ready"]', { timeout: 60_000 });
}

/** Main-thread task seconds of the page since `Performance.enable` (Chrome's own counter). */
async function mainThreadMeter(page: Page): Promise<() => Promise<number>> {
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Performance.enable');
  return async () => {
    const { metrics } = await cdp.send('Performance.getMetrics');
    return metrics.find((m) => m.name === 'TaskDuration')?.value ?? Number.NaN;
  };
}

async function browserEvolve(page: Page, workers: number): Promise<Sample> {
  await openPage(page, workers);
  await page.selectOption('#evolve-problem', 'jump');
  await page.selectOption('#evolve-algorithm', PRESET);
  await page.fill('#evolve-seed', '0');
  await page.fill('#evolve-budget', String(budget));
  const taskSeconds = await mainThreadMeter(page);
  const busy0 = await taskSeconds();
  await page.click('#evolve-start');
  await waitDone(page, 'evolve-progress', 1_800_000);
  const busy = (await taskSeconds()) - busy0;
  const d = (await pageDebug(page)).evolve!;
  return { evalsPerSecond: d.evaluations / (d.elapsedMs / 1000), best: [d.bestFitness], mainThread: busy / (d.elapsedMs / 1000) };
}

async function browserCompare(page: Page, workers: number): Promise<Sample> {
  await openPage(page, workers);
  await page.click('#tab-compare');
  await page.click('[data-select="none"]');
  await page.check(`#compare-presets input[data-preset="${PRESET}"]`);
  await page.fill('#compare-runs', String(compareRuns));
  await page.fill('#compare-budget', String(compareBudget));
  const taskSeconds = await mainThreadMeter(page);
  const busy0 = await taskSeconds();
  await page.click('#compare-start');
  await waitDone(page, 'compare-progress', 1_800_000);
  const busy = (await taskSeconds()) - busy0;
  const d = await pageDebug(page);
  return {
    evalsPerSecond: d.compare.evaluations / (d.compare.elapsedMs / 1000),
    best: Object.values(d.compare.means),
    mainThread: busy / (d.compare.elapsedMs / 1000),
  };
}

/** The study's Figure 10 itself in the Compare view on 2 workers: every study preset, 10 runs of 40,000. */
async function browserFigure10(page: Page): Promise<{ seconds: number; evaluations: number }> {
  await openPage(page, 2);
  await page.click('#tab-compare');
  await page.click('[data-select="none"]');
  const names = (JSON.parse(core.algorithm_presets_json()) as { name: string }[]).map((p) => p.name).slice(0, 19);
  for (const name of names) await page.check(`#compare-presets input[data-preset="${name}"]`);
  await page.fill('#compare-runs', '10');
  await page.fill('#compare-budget', '40000');
  await page.click('#compare-start');
  await waitDone(page, 'compare-progress', 3_600_000);
  const d = await pageDebug(page);
  return { seconds: d.compare.elapsedMs / 1000, evaluations: d.compare.evaluations };
}

// ---------- responsiveness ----------
interface Responsiveness {
  clicks: number[];
  longTasks: number[];
  replaySeconds: number;
}

/** Click latencies (ms) during a long SPHC-1 run on 2 workers. */
async function clickLatency(page: Page): Promise<number[]> {
  await openPage(page, 2);
  await page.selectOption('#evolve-algorithm', PRESET);
  await page.fill('#evolve-seed', '0');
  await page.fill('#evolve-budget', '400000');
  await page.click('#evolve-start');
  await page.waitForFunction(
    () => ((window as unknown as { __evomotion: PageDebug }).__evomotion.evolve?.evaluations ?? 0) > 500,
    undefined,
    {
      polling: 200,
      timeout: 120_000,
    },
  );
  const before = await page.evaluate(
    () => (window as unknown as { __evomotion: { inputLatencyMs: unknown[] } }).__evomotion.inputLatencyMs.length,
  );
  for (let i = 0; i < 12; i++) {
    await page.click(i % 2 ? '#tab-evolve' : '#tab-watch');
    if (i % 3 === 0) {
      await page.click('#tab-watch');
      await page.click(`#watch-speed [data-speed="${['0.5', '2', '4'][(i / 3) % 3]}"]`);
      await page.click('#tab-evolve');
    }
    await page.waitForTimeout(250);
  }
  const lat = await page.evaluate(
    (from) =>
      (window as unknown as { __evomotion: { inputLatencyMs: { ms: number }[] } }).__evomotion.inputLatencyMs.slice(from).map((x) => x.ms),
    before,
  );
  await page.click('#evolve-stop');
  return lat;
}

/** The longest main-thread tasks (ms) while the heaviest legal link opens and replays. */
async function heavyLinkTasks(page: Page): Promise<{ tasks: number[]; seconds: number }> {
  await openPage(page, 2);
  const state = (await page.evaluate(() =>
    (window as unknown as { __evomotionShare: { state(g: boolean): unknown } }).__evomotionShare.state(false),
  )) as SharedState;
  const range = (name: string) => CATALOGUE.physics.ranges.find((r) => r.name === name)!;
  const dt = range('dt').min;
  const physics = { ...state.config.physics, dt, duration: Math.min(range('duration').max, CATALOGUE.physics.maxSteps * dt) };
  const config = { ...state.config, physics };
  const c = new core.Core(JSON.stringify(config));
  const genome = Array.from(c.random_genome(5));
  c.free();
  const link = encodeShareUrl({ ...state, config, genome } as SharedState, page.url());
  const fresh = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  try {
    await fresh.addInitScript(() => {
      const w = window as unknown as { __longTasks: number[]; __readyAt: number };
      w.__longTasks = [];
      w.__readyAt = Number.POSITIVE_INFINITY;
      const ready = (): boolean => document.querySelector('#status')?.getAttribute('data-phase') === 'ready';
      new MutationObserver(() => {
        if (ready() && !Number.isFinite(w.__readyAt)) w.__readyAt = performance.now();
      }).observe(document, { subtree: true, attributes: true, attributeFilter: ['data-phase'] });
      new PerformanceObserver((list) => {
        for (const e of list.getEntries()) if (e.startTime >= w.__readyAt) w.__longTasks.push(e.duration);
      }).observe({ type: 'longtask', buffered: true });
    });
    await fresh.goto(link);
    await fresh.waitForSelector('#status[data-phase="ready"]', { state: 'attached', timeout: 60_000 });
    const t0 = Date.now();
    await fresh.waitForFunction(() => /^(valid|invalid)$/.test(document.getElementById('watch')?.dataset.state ?? ''), undefined, {
      polling: 500,
      timeout: 600_000,
    });
    const seconds = (Date.now() - t0) / 1000;
    const tasks = await fresh.evaluate(() => (window as unknown as { __longTasks: number[] }).__longTasks);
    return { tasks, seconds };
  } finally {
    await fresh.close();
  }
}

// ---------- run ----------
const server = await preview({ preview: { port, strictPort: true, host: '127.0.0.1' }, logLevel: 'warn' });
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM_PATH ?? '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update'],
});
type Key = 'direct' | 'evolve1' | 'evolve2' | 'pair' | 'lineages' | 'directCompare' | 'compare2';
const samples: Record<Key, Sample[]> = { direct: [], evolve1: [], evolve2: [], pair: [], lineages: [], directCompare: [], compare2: [] };
/** Per bracketed workload and rep: its rate over the mean of the direct rates measured right before and after. */
type BrowserKey = 'evolve1' | 'evolve2' | 'pair' | 'lineages' | 'compare2';
const ratios: Record<BrowserKey, number[]> = { evolve1: [], evolve2: [], pair: [], lineages: [], compare2: [] };
const bracket = (k: BrowserKey, before: Sample, browserSample: Sample, after: Sample): void => {
  ratios[k].push(browserSample.evalsPerSecond / ((before.evalsPerSecond + after.evalsPerSecond) / 2));
};
/** Per rep: the Evolve view's 2-worker ratio over the two-threads ratio. */
const ceiling: number[] = [];
let study: { preset: string; rate: number; recalled: number }[] = [];
let figure10Run: { seconds: number; evaluations: number } | undefined;
let split: ReturnType<typeof lineageSplit> | undefined;
const profiles: { mode: Parallelism; workers: number; messages: number; bytes: number; rate: number }[] = [];
let responsiveness: Responsiveness | undefined;
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  // Each run between two direct runs: D E1 D E2 D P D L D, then Dc C2 Dc.
  const direct = (): Sample => {
    const s = nodeDirect(1, budget);
    samples.direct.push(s);
    return s;
  };
  const directCompare = (): Sample => {
    const s = nodeDirect(compareRuns, compareBudget);
    samples.directCompare.push(s);
    return s;
  };
  for (let rep = 0; rep < reps; rep++) {
    const d0 = direct();
    const e1 = await browserEvolve(page, 1);
    const d1 = direct();
    const e2 = await browserEvolve(page, 2);
    const d2 = direct();
    const p2 = await nodeThreads('pair');
    const d3 = direct();
    const l2 = await nodeThreads('lineages');
    const d4 = direct();
    const c0 = directCompare();
    const c2 = await browserCompare(page, 2);
    const c1 = directCompare();
    samples.evolve1.push(e1);
    samples.evolve2.push(e2);
    samples.pair.push(p2);
    samples.lineages.push(l2);
    samples.compare2.push(c2);
    bracket('evolve1', d0, e1, d1);
    bracket('evolve2', d1, e2, d2);
    bracket('pair', d2, p2, d3);
    bracket('lineages', d3, l2, d4);
    // The browser's 2 workers against two threads' ceiling, each at its own minutes.
    ceiling.push(ratios.evolve2.at(-1)! / ratios.pair.at(-1)!);
    bracket('compare2', c0, c2, c1);
    const r = (s: Sample): number => Math.round(s.evalsPerSecond);
    console.error(
      `rep ${rep + 1}: direct ${r(d0)}, Evolve 1 worker ${r(e1)}, direct ${r(d1)}, 2 workers ${r(e2)}, direct ${r(d2)}, ` +
        `Node pair ${r(p2)}, direct ${r(d3)}, Node lineages ${r(l2)}, direct ${r(d4)}; ` +
        `direct ×${compareRuns} ${r(c0)}, Compare 2 workers ${r(c2)}, direct ×${compareRuns} ${r(c1)} evaluations/s`,
    );
  }
  const clicks = await clickLatency(page);
  const heavy = await heavyLinkTasks(page);
  responsiveness = { clicks, longTasks: heavy.tasks, replaySeconds: heavy.seconds };
  // The lineage split: ~40 rounds (about 100 ms of a worker's work) per exchange.
  split = lineageSplit(Math.min(budget, 20_000), 40);
  study = studyRates(studyBudget);
  if (runFigure10) figure10Run = await browserFigure10(page);
  // Messages per parallelism, on the Node coordinator (a shorter run: the counts scale).
  const profileBudget = Math.min(budget, 10_000);
  for (const [mode, workers] of [
    ['whole', 1],
    ['sliced', 2],
    ['lineages', 2],
  ] as [Parallelism, number][]) {
    profiles.push({ mode, workers, ...(await messageProfile(mode, workers, profileBudget)) });
  }
} finally {
  await browser.close();
  await new Promise((resolve) => server.httpServer.close(resolve));
}

const best = (k: Key): Sample => samples[k].reduce((a, b) => (b.evalsPerSecond > a.evalsPerSecond ? b : a));
let agree = true;
const same = (a: number[], b: number[]): boolean => a.length === b.length && a.every((v, i) => Object.is(v, b[i]));
const directMean = samples.directCompare[0]!.best.reduce((a, b) => a + b, 0) / compareRuns;
for (const k of ['evolve1', 'evolve2', 'pair', 'lineages'] as const) {
  for (const s of samples[k]) {
    if (!same(s.best, samples.direct[0]!.best)) {
      agree = false;
      console.error(`MISMATCH: ${k} best ${s.best.join(', ')} vs direct ${samples.direct[0]!.best.join(', ')}`);
    }
  }
}
for (const s of samples.compare2) {
  if (Math.abs(s.best[0]! - directMean) > 1e-12 * Math.max(1, Math.abs(directMean))) {
    agree = false;
    console.error(`MISMATCH: Compare mean best ${s.best[0]} vs direct ${directMean}`);
  }
}

const n = (v: number): string => Math.round(v).toLocaleString('en-US');
const pct = (v: number | undefined): string => (v === undefined ? '–' : `${Math.round(100 * v)} %`);
console.log(`## Browser throughput\n`);
console.log(
  `Command: \`npm run bench:browser\` (${new Date().toISOString().slice(0, 16).replace('T', ' ')} UTC): ${cpus()[0]?.model ?? 'CPU'}, ${availableParallelism()} hardware threads; Chromium ${browser.version()} (headless), Node ${process.version}; Mr. Star-Man jump, ${PRESET}; best of ${reps}.\n`,
);
console.log(
  '| workload | Chromium, best (eval/s) | Node direct, 1 thread, best (eval/s) | Chromium / Node, each rep (direct before and after) | page main thread busy | target |',
);
console.log('|---|---:|---:|---:|---:|---:|');
const row = (what: string, k: BrowserKey, ref: Key, target: string): void => {
  const s = best(k);
  console.log(
    `| ${what} | ${n(s.evalsPerSecond)} | ${n(best(ref).evalsPerSecond)} | ${ratios[k].map((v) => `${v.toFixed(2)}×`).join(', ')} | ${pct(s.mainThread)} | ${target} |`,
  );
};
row(`Evolve, 1 worker: one run of ${n(budget)}`, 'evolve1', 'direct', '≥ 0.90×');
row(`Evolve, 2 workers: one run of ${n(budget)}`, 'evolve2', 'direct', '≥ 1.70×');
row(`Compare, 2 workers: ${compareRuns} runs of ${n(compareBudget)}`, 'compare2', 'directCompare', '–');
row(`Node, 2 worker threads: the run of ${n(budget)} twice at once`, 'pair', 'direct', '–');
row(`Node, 2 worker threads: the run of ${n(budget)} in lineages`, 'lineages', 'direct', '–');
console.log(
  `\nTwo threads at once, with no exchange at all, give this core ${ratios.pair.map((v) => `${v.toFixed(2)}×`).join(', ')} ` +
    `its single-thread rate in Node (two runs on 2 worker threads) and ${ratios.compare2.map((v) => `${v.toFixed(2)}×`).join(', ')} ` +
    `in Chromium (the Compare view): that is the most a 2-worker run can reach on this host. The Evolve view's 2 workers reach ` +
    `${ceiling.map((v) => `${Math.round(100 * v)} %`).join(', ')} of the Node pair and ` +
    `${ratios.evolve2.map((v, i) => `${Math.round((100 * v) / ratios.compare2[i]!)} %`).join(', ')} of the Compare view.`,
);
const figure10 = 19 * 10 * 40_000;
// Figure 10's time: every preset's 400,000 evaluations at its own single-thread rate, times
// what the Compare view's 2 workers gave over one thread (the median rep).
const compareGain = [...ratios.compare2].sort((a, b) => a - b)[Math.floor(ratios.compare2.length / 2)] ?? 1;
const figure10Seconds = study.reduce((t, p) => t + (10 * 40_000) / p.rate, 0) / compareGain;
console.log(`\nThe study's presets, one run of ${n(studyBudget)} each (seed 0), direct in Node, one thread:\n`);
console.log('| preset | eval/s | recalled |');
console.log('|---|---:|---:|');
for (const p of study) console.log(`| ${p.preset} | ${n(p.rate)} | ${pct(p.recalled)} |`);
console.log(
  `\nGoals: one 40,000-evaluation run on 2 workers took ${(40_000 / best('evolve2').evalsPerSecond).toFixed(1)} s (goal: under 2 s); ` +
    `Figure 10 (19 presets × 10 runs × 40,000 = ${n(figure10)} evaluations), each preset at its own rate above times the ` +
    `Compare view's ${compareGain.toFixed(2)}× on 2 workers, would take ${(figure10Seconds / 60).toFixed(1)} min ` +
    `(goal: under 5 min; extrapolated, not run${studyBudget < 40_000 ? `; runs of ${n(studyBudget)} recall less than runs of 40,000, so this errs long` : ''}).`,
);
if (figure10Run)
  console.log(
    `\nFigure 10 run in the Compare view on 2 workers (--figure10): ${n(figure10Run.evaluations)} evaluations in ` +
      `${(figure10Run.seconds / 60).toFixed(1)} min (${n(figure10Run.evaluations / figure10Run.seconds)} evaluations/s; goal: under 5 min).`,
  );
if (split)
  console.log(
    `\nThe lineage split itself (one thread, ${split.exchanges} exchanges of 40 rounds): all ten rows climbed by one replica take ` +
      `${split.share.toFixed(3)}× twice a half's time (a half is five rows a round), and the slower half of ` +
      `an exchange takes ${split.imbalance.toFixed(3)}× the mean half: on ideal cores 2 workers would give ` +
      `${((split.share / split.imbalance) * 2).toFixed(2)}×.`,
  );
console.log(`\nBest fitness identical in Chromium and in the direct runs: ${agree ? 'yes' : 'NO'}.`);
if (responsiveness) {
  const { clicks, longTasks, replaySeconds } = responsiveness;
  const sorted = [...clicks].sort((a, b) => a - b);
  const median = sorted[Math.floor(sorted.length / 2)] ?? Number.NaN;
  const worst = Math.max(0, ...clicks);
  const longest = Math.max(0, ...longTasks);
  const met = (v: number): string => (v <= 200 ? 'met' : 'MISSED');
  console.log('\n## Responsiveness\n');
  console.log('| measure | value | target | |');
  console.log('|---|---:|---:|---|');
  console.log(
    `| click latency during a 400,000-evaluation ${PRESET} run, 2 workers (${clicks.length} clicks) | median ${median.toFixed(1)} ms, max ${worst.toFixed(1)} ms | every click ≤ 200 ms | ${met(worst)} |`,
  );
  console.log(
    `| longest main-thread task while the heaviest legal link opens and replays (${longTasks.length} over 50 ms; replay ${replaySeconds.toFixed(1)} s) | ${longest.toFixed(0)} ms | ≤ 200 ms | ${met(longest)} |`,
  );
}
console.log(`\nMessages on the Node coordinator (one ${PRESET} run; both directions; typed-array bytes moved):\n`);
console.log('| parallelism | workers | messages per 1,000 evaluations | kB per 1,000 evaluations | eval/s |');
console.log('|---|---:|---:|---:|---:|');
for (const p of profiles)
  console.log(`| ${p.mode} | ${p.workers} | ${p.messages.toFixed(1)} | ${(p.bytes / 1024).toFixed(1)} | ${n(p.rate)} |`);
process.exit(agree ? 0 : 1);
