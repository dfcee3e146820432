/** Shared steps of the app's e2e flows (Evolve, Watch, Compare, faults). */
import { mkdirSync, readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import AxeBuilder from '@axe-core/playwright';
import { expect, type Page } from '@playwright/test';
import * as core from '../../wasm-core/pkg/evomotion_core.js';
import { DEFAULT_FORM } from '../../web/src/app/evolve';
import { encodeSharePayload, type SharedState } from '../../web/src/config/share';
import { LAST_STATE_KEY } from '../../web/src/config/startup';

export const ARTIFACTS = 'test-artifacts';
mkdirSync(ARTIFACTS, { recursive: true });

export interface Debug {
  phase: string;
  tab: string;
  workersStarted: number;
  workersReady: number;
  workersReplaced: number;
  evolve: {
    id: string;
    status: string;
    evaluations: number;
    budget: number;
    bestFitness: number;
    invalid: number;
    curveLength: number;
    bestGenome: number[] | null;
  } | null;
  watch: { origin: string | null; valid: boolean | null; fitness: number | null; time: number; playing: boolean; speed: number };
  compare: { status: string; jobs: number; finished: number; means: Record<string, number> };
  inputLatencyMs: { ms: number; target: string }[];
}

export const debug = (page: Page): Promise<Debug> => page.evaluate(() => (window as unknown as { __evomotion: Debug }).__evomotion);

/** Opens the app (with `query`, e.g. "?workers=1&debug=1") and waits until the engine is ready. */
export async function openApp(page: Page, query = ''): Promise<void> {
  await page.goto(`./${query}`);
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'ready', { timeout: 30_000 });
}

/**
 * Waits until the app has saved its current state as its last state (it saves a moment
 * after the last change): until what localStorage holds is the encoding of the state the
 * page shows now, however long the save takes.
 */
export async function lastStateSaved(page: Page): Promise<void> {
  await expect
    .poll(
      async () => {
        const [state, stored] = await page.evaluate((key) => {
          const share = (window as unknown as { __evomotionShare?: { state(withGenome: boolean): unknown } }).__evomotionShare;
          return [share?.state(false) ?? null, localStorage.getItem(key)] as const;
        }, LAST_STATE_KEY);
        return state !== null && stored === encodeSharePayload(state as SharedState);
      },
      { timeout: 30_000 },
    )
    .toBe(true);
}

/** Collects page errors and console errors, to assert there were none. */
export function collectErrors(page: Page): string[] {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(m.text());
  });
  return errors;
}

/** Sets the Evolve form and starts the run. */
export async function startRun(
  page: Page,
  opts: { algorithm?: string; budget: number; seed?: number; figure?: string; problem?: string; parallelism?: string },
): Promise<void> {
  if (opts.figure) await page.selectOption('#evolve-figure', opts.figure);
  if (opts.problem) await page.selectOption('#evolve-problem', opts.problem);
  if (opts.algorithm) await page.selectOption('#evolve-algorithm', opts.algorithm);
  if (opts.parallelism) {
    await page.locator('.advanced summary').click();
    await page.selectOption('#evolve-parallelism', opts.parallelism);
  }
  await page.fill('#evolve-seed', String(opts.seed ?? 0));
  await page.fill('#evolve-budget', String(opts.budget));
  await page.click('#evolve-start');
}

let loaded = false;
/** The real WASM build, in this Node process (the same file the browser's workers run). */
export function nodeCore(): typeof core {
  if (!loaded) {
    const wasm = fileURLToPath(new URL('../../wasm-core/pkg/evomotion_core_bg.wasm', import.meta.url));
    core.initSync({ module: readFileSync(wasm) });
    loaded = true;
  }
  return core;
}

/** Best fitness and curve of a run computed by one SearchRun in Node (the expected value). */
export function nodeRun(
  preset: string,
  budget: number,
  seed: number,
  figure = DEFAULT_FORM.figure,
  problem = DEFAULT_FORM.problem,
  physics: Record<string, unknown> = {},
): { best: number; genome: number[]; curve: number[] } {
  const c = nodeCore();
  const presets = JSON.parse(c.presets_json()) as {
    figures: { id: string; figure: unknown }[];
    problems: { id: string; fitness: unknown }[];
    physics: unknown;
  };
  const config = {
    figure: presets.figures.find((f) => f.id === figure)!.figure,
    physics: { ...(presets.physics as Record<string, unknown>), ...physics },
    fitness: presets.problems.find((p) => p.id === problem)!.fitness,
  };
  const run = new c.SearchRun(JSON.stringify({ config, algorithm: { preset }, budget, seed }));
  try {
    while (!run.done()) run.step(10_000);
    return { best: run.best_fitness(), genome: Array.from(run.best_genome()), curve: Array.from(run.curve_from(0)) };
  } finally {
    run.free();
  }
}

type WithHooks = { __evomotionTest: import('../../web/src/ui/test-hooks').TestHooks };

/**
 * The app's test hooks (`?debug=1`): a run is held at an exact number of evaluations, and
 * the test knows when it stands still, so that a pause, a stop or a crash comes at a
 * point that no machine's speed can move.
 */
export const runHooks = (page: Page) => ({
  /** The next run that reaches `evaluations` is held there (not paused) until `release`. */
  holdAt: (evaluations: number) => page.evaluate((n) => (window as unknown as WithHooks).__evomotionTest.holdAt(n), evaluations),
  /** Waits until the run is held; its evaluations then. */
  held: async (): Promise<number> => {
    const h = await page.waitForFunction(() => (window as unknown as WithHooks).__evomotionTest.held(), undefined, { timeout: 60_000 });
    return ((await h.jsonValue()) as { evaluations: number }).evaluations;
  },
  release: () => page.evaluate(() => (window as unknown as WithHooks).__evomotionTest.release()),
  /** Waits until a run has come to stand still `n` times in all; the evaluations at the `n`-th. */
  parked: async (n = 1): Promise<number> => {
    const h = await page.waitForFunction((k) => (window as unknown as WithHooks).__evomotionTest.parks()[k - 1], n, { timeout: 60_000 });
    return ((await h.jsonValue()) as { evaluations: number }).evaluations;
  },
  /** The page's own calls of the core's simulating methods. */
  coreCalls: () => page.evaluate(() => (window as unknown as WithHooks).__evomotionTest.coreCalls()),
  /** The most steps of a trace the page computed itself. */
  pageTraceSteps: () => page.evaluate(() => (window as unknown as WithHooks).__evomotionTest.pageTraceSteps()),
});

/** The core's search and evaluation methods: none may run on the page (searches and batches run in workers). */
export const SEARCH_CALLS = [
  'SearchRun.step',
  'SearchRun.next_batch',
  'SearchRun.report',
  'SearchRun.replay',
  'SearchRun.climb',
  'SearchRun.replay_climbed',
  'DemeRun.epoch',
  'DemeRun.receive',
  'Core.evaluate_batch',
  'Core.evaluate_outcomes',
  'Tracer.advance',
];

/** The page's calls of {@link SEARCH_CALLS} (an empty object when there were none). */
export async function pageSearchCalls(page: Page): Promise<Record<string, number>> {
  const calls = await runHooks(page).coreCalls();
  return Object.fromEntries(Object.entries(calls).filter(([k]) => SEARCH_CALLS.includes(k)));
}

/** Page coordinates of node `i` of the rod editor. */
export async function nodeAt(page: Page, i: number): Promise<{ x: number; y: number }> {
  const box = (await page.getByTestId('rod-canvas').boundingBox())!;
  const p = await page.evaluate(
    (k) =>
      (
        window as unknown as { __evomotionShare: { editor: { nodeScreen(i: number): { x: number; y: number } } } }
      ).__evomotionShare.editor.nodeScreen(k),
    i,
  );
  return { x: box.x + p.x, y: box.y + p.y };
}

/** A mouse drag from `from` to `to` in page coordinates. */
export async function drag(page: Page, from: { x: number; y: number }, to: { x: number; y: number }): Promise<void> {
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move(to.x, to.y, { steps: 8 });
  await page.mouse.up();
}

/** The app's views, as their tabs name them. */
export const TABS = ['evolve', 'watch', 'compare', 'atlas', 'editor', 'gallery'] as const;

/** axe-core's serious and critical WCAG 2.1 A/AA violations on the page, one line each. */
export async function seriousViolations(page: Page): Promise<string[]> {
  const result = await new AxeBuilder({ page }).withTags(['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa']).analyze();
  return result.violations
    .filter((v) => v.impact === 'serious' || v.impact === 'critical')
    .map((v) => `${v.id} (${v.impact}): ${v.help}; ${v.nodes.map((n) => n.target.join(' ')).join(', ')}`);
}
