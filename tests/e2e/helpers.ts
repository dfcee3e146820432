/** Shared steps of the app's e2e flows (Evolve, Watch, Compare, faults). */
import { mkdirSync, readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { expect, type Page } from '@playwright/test';
import * as core from '../../wasm-core/pkg/evomotion_core.js';
import { DEFAULT_FORM } from '../../web/src/app/evolve';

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

/** Waits until the app has saved its last state (it saves 400 ms after the last change). */
export async function lastStateSaved(page: Page): Promise<void> {
  await page.waitForTimeout(700);
  await page.waitForFunction(() => (localStorage.getItem('evomotion.lastState.v1') ?? '').length > 0);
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
