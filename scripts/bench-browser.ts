/**
 * Browser throughput: evaluations per second in headless Chromium with the full worker
 * pool, driven through the app's own UI (dist/ served by `vite preview`), against the
 * same work in Node (the same coordinator on worker_threads, the same WASM build).
 *
 *   npm run bench:browser [-- --workers 2 --runs 4 --budget 5000 --reps 2]
 *
 * Workloads (Mr. Star-Man jump, 5 s motions, default physics):
 * - "comparison": `runs` whole SPHC-1 runs (seeds 0…), spread over the workers — the
 *   Compare view's work, started with its Start button;
 * - "one sliced run": one SPHC-1 run of `2 × budget` evaluations, each generation cut
 *   over all workers — the Evolve view's work.
 * Browser and Node alternate, `reps` times each; the best rate of each counts (the
 * machine is shared, so the best is the least disturbed). The browser's and Node's best
 * fitness must agree, or the benchmark fails.
 */
import { existsSync } from 'node:fs';
import { availableParallelism, cpus } from 'node:os';
import { parseArgs } from 'node:util';
import { chromium, type Page } from '@playwright/test';
import { preview } from 'vite';
import { Coordinator, type RunJob } from '../web/src/workers/coordinator';
import { startCoreNodeWorker } from '../web/src/workers/node-endpoint';
import { loadCoreNode } from '../web/src/wasm/node';

const { values } = parseArgs({
  options: {
    workers: { type: 'string' },
    runs: { type: 'string' },
    budget: { type: 'string' },
    reps: { type: 'string' },
    port: { type: 'string' },
  },
  strict: true,
});
const workers = Number(values.workers ?? Math.min(availableParallelism(), 8));
const runs = Number(values.runs ?? 2 * workers);
const budget = Number(values.budget ?? 5000);
const reps = Number(values.reps ?? 2);
const port = Number(values.port ?? 4181);
const TARGET = 0.9;

if (!existsSync('dist/index.html')) {
  console.error('dist/ is missing: run `npm run build:web` (or `npx vite build`) first.');
  process.exit(1);
}

const core = loadCoreNode();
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
const spec = (seed: number, b: number) => ({ config, algorithm: { preset: 'SPHC-1' }, budget: b, seed });

interface Sample {
  evalsPerSecond: number;
  /** Best fitness of each run, for the cross-check. */
  best: number[];
}

// ---------- Node ----------
async function nodeComparison(): Promise<Sample> {
  const c = new Coordinator(() => startCoreNodeWorker(), workers);
  await c.start();
  try {
    const jobs: RunJob[] = Array.from({ length: runs }, (_, i) => ({ id: `SPHC-1#${i + 1}`, spec: spec(i, budget) }));
    const t0 = Date.now();
    const results = await c.runJobs(jobs);
    const ms = Date.now() - t0;
    return { evalsPerSecond: (runs * budget) / (ms / 1000), best: results.map((r) => r.bestFitness) };
  } finally {
    c.close();
  }
}

async function nodeSliced(): Promise<Sample> {
  const c = new Coordinator(() => startCoreNodeWorker(), workers);
  await c.start();
  try {
    const t0 = Date.now();
    const r = await c.runSearch({ id: 'run-1', spec: spec(0, 2 * budget) }, 'sliced').result;
    const ms = Date.now() - t0;
    return { evalsPerSecond: (2 * budget) / (ms / 1000), best: [r.bestFitness] };
  } finally {
    c.close();
  }
}

// ---------- Chromium, through the app's UI ----------
interface PageDebug {
  evolve: { status: string; evaluations: number; bestFitness: number; elapsedMs: number } | null;
  compare: { status: string; evaluations: number; elapsedMs: number; finished: number };
}
const pageDebug = (page: Page): Promise<PageDebug> => page.evaluate(() => (window as unknown as { __evomotion: PageDebug }).__evomotion);

async function openPage(page: Page): Promise<void> {
  await page.goto(`http://127.0.0.1:${port}/?workers=${workers}`);
  await page.waitForSelector('#status[data-phase="ready"]', { timeout: 60_000 });
}

async function browserComparison(page: Page): Promise<Sample> {
  await openPage(page);
  await page.click('#tab-compare');
  await page.click('[data-select="none"]');
  await page.check('#compare-presets input[data-preset="SPHC-1"]');
  await page.fill('#compare-runs', String(runs));
  await page.fill('#compare-budget', String(budget));
  await page.click('#compare-start');
  await page.waitForSelector('#compare-progress[data-status="done"]', { timeout: 600_000 });
  const d = await pageDebug(page);
  const best = await page.evaluate(() =>
    Object.values((window as unknown as { __evomotion: { compare: { means: Record<string, number> } } }).__evomotion.compare.means),
  );
  return { evalsPerSecond: d.compare.evaluations / (d.compare.elapsedMs / 1000), best };
}

async function browserSliced(page: Page): Promise<Sample> {
  await openPage(page);
  await page.locator('.advanced summary').click();
  await page.selectOption('#evolve-algorithm', 'SPHC-1');
  await page.selectOption('#evolve-parallelism', 'sliced');
  await page.fill('#evolve-seed', '0');
  await page.fill('#evolve-budget', String(2 * budget));
  await page.click('#evolve-start');
  await page.waitForSelector('#evolve-progress[data-status="done"]', { timeout: 600_000 });
  const d = (await pageDebug(page)).evolve!;
  return { evalsPerSecond: d.evaluations / (d.elapsedMs / 1000), best: [d.bestFitness] };
}

// ---------- run ----------
const server = await preview({ preview: { port, strictPort: true, host: '127.0.0.1' }, logLevel: 'warn' });
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM_PATH ?? '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update'],
});
const best = { browserCmp: 0, nodeCmp: 0, browserOne: 0, nodeOne: 0 };
const checks: { what: string; browser: number[]; node: number[] }[] = [];
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  for (let rep = 0; rep < reps; rep++) {
    const bc = await browserComparison(page);
    const nc = await nodeComparison();
    const bs = await browserSliced(page);
    const ns = await nodeSliced();
    best.browserCmp = Math.max(best.browserCmp, bc.evalsPerSecond);
    best.nodeCmp = Math.max(best.nodeCmp, nc.evalsPerSecond);
    best.browserOne = Math.max(best.browserOne, bs.evalsPerSecond);
    best.nodeOne = Math.max(best.nodeOne, ns.evalsPerSecond);
    const nodeMean = nc.best.reduce((a, b) => a + b, 0) / nc.best.length;
    checks.push(
      { what: 'comparison mean best', browser: bc.best, node: [nodeMean] },
      { what: 'sliced best', browser: bs.best, node: ns.best },
    );
    console.error(
      `rep ${rep + 1}: comparison ${Math.round(bc.evalsPerSecond)} (browser) vs ${Math.round(nc.evalsPerSecond)} (node); ` +
        `sliced ${Math.round(bs.evalsPerSecond)} vs ${Math.round(ns.evalsPerSecond)} evaluations/s`,
    );
  }
} finally {
  await browser.close();
  await new Promise((resolve) => server.httpServer.close(resolve));
}

let agree = true;
for (const c of checks) {
  if (c.browser.length !== c.node.length || c.browser.some((v, i) => Math.abs(v - c.node[i]!) > 1e-12 * Math.max(1, Math.abs(v)))) {
    agree = false;
    console.error(`MISMATCH in ${c.what}: browser ${c.browser.join(', ')} vs node ${c.node.join(', ')}`);
  }
}

const ratio = (a: number, b: number): string => `${((100 * a) / b).toFixed(1)} %`;
const chromeVersion = browser.version();
console.log(`## Browser throughput\n`);
console.log(
  `Command: \`npm run bench:browser\` (${new Date().toISOString().slice(0, 10)}): ${cpus()[0]?.model ?? 'CPU'}, ${availableParallelism()} hardware threads; Chromium ${chromeVersion} (headless), Node ${process.version}; ${workers} workers in both; best of ${reps}.\n`,
);
console.log(`| workload | Chromium (eval/s) | Node (eval/s) | Chromium / Node |`);
console.log(`|---|---:|---:|---:|`);
console.log(
  `| comparison: ${runs} whole SPHC-1 runs × ${budget.toLocaleString('en-US')} evaluations (Compare view) | ${Math.round(best.browserCmp)} | ${Math.round(best.nodeCmp)} | ${ratio(best.browserCmp, best.nodeCmp)} |`,
);
console.log(
  `| one SPHC-1 run of ${(2 * budget).toLocaleString('en-US')}, generations sliced over the workers (Evolve view) | ${Math.round(best.browserOne)} | ${Math.round(best.nodeOne)} | ${ratio(best.browserOne, best.nodeOne)} |`,
);
console.log(`\nTarget: ≥ ${TARGET * 100} % of Node's throughput. Best fitness identical in Chromium and Node: ${agree ? 'yes' : 'NO'}.`);
const ok = agree && best.browserCmp >= TARGET * best.nodeCmp;
process.exit(ok ? 0 : 1);
