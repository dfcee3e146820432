/**
 * The whole chain in headless Chromium: page → pool of module workers → WASM core in
 * each → figure and fitness computed by the core → drawn and shown on the page.
 */
import { mkdirSync } from 'node:fs';
import { expect, test, type Page } from '@playwright/test';
import { goldenFitness } from '../support/golden';

const ARTIFACTS = 'test-artifacts';
mkdirSync(ARTIFACTS, { recursive: true });

interface DebugInfo {
  phase: string;
  hardwareConcurrency: number | null;
  workersStarted: number;
  workersReady: number;
  physicsVersion: number | null;
  nodes: number[] | null;
  rods: number[] | null;
  fitness: number | null;
}

const debugInfo = (page: Page): Promise<DebugInfo> => page.evaluate(() => (window as unknown as { __evomotion: DebugInfo }).__evomotion);

/** Pixels of the canvas close to the rod colour (#38bdf8), i.e. the drawn figure. */
const figurePixels = (page: Page): Promise<number> =>
  page.evaluate(() => {
    const canvas = document.querySelector<HTMLCanvasElement>('#scene')!;
    const data = canvas.getContext('2d')!.getImageData(0, 0, canvas.width, canvas.height).data;
    let n = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (Math.abs(data[i]! - 0x38) < 24 && Math.abs(data[i + 1]! - 0xbd) < 24 && Math.abs(data[i + 2]! - 0xf8) < 24) n++;
    }
    return n;
  });

test('the page runs the WASM core in a pool of workers and draws the default figure', async ({ page }) => {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(m.text());
  });

  await page.goto('./');
  const status = page.locator('#status');
  await expect(status).toHaveAttribute('data-phase', 'ready', { timeout: 30_000 });

  // Workers: as many as min(hardwareConcurrency, 8) were started and all became ready.
  const hc = await page.evaluate(() => navigator.hardwareConcurrency || 2);
  const expected = Math.min(hc, 8);
  await expect(status).toHaveAttribute('data-workers-started', String(expected));
  await expect(status).toHaveAttribute('data-workers-ready', String(expected));
  await expect(page.locator('#worker-dots .dot.ready')).toHaveCount(expected);
  const info = await debugInfo(page);
  expect(info.workersStarted).toBe(expected);
  expect(info.workersReady).toBe(expected);

  // A value only the core can produce: the fitness of random_genome(1), equal to the golden.
  const golden = goldenFitness();
  expect(Number(await status.getAttribute('data-fitness'))).toBe(golden);
  expect(info.fitness).toBe(golden);
  await expect(page.locator('#fitness')).toHaveText(golden.toFixed(4));
  expect(info.physicsVersion).toBeGreaterThanOrEqual(1);
  await expect(page.locator('#physics-version')).toHaveText(String(info.physicsVersion));

  // The figure from the core's coordinates: a tree standing on the ground, drawn on the canvas.
  expect(info.nodes!.length).toBeGreaterThanOrEqual(4);
  expect(info.rods!.length).toBe(info.nodes!.length - 2);
  expect(await figurePixels(page)).toBeGreaterThan(300);
  await expect(page.locator('#error')).toBeHidden();

  await page.screenshot({ path: `${ARTIFACTS}/app.png`, fullPage: true });
  expect(errors).toEqual([]);
});

test('a host that serves .wasm with a generic MIME type still works', async ({ page }) => {
  await page.route('**/*.wasm', async (route) => {
    const response = await route.fetch();
    await route.fulfill({
      status: 200,
      headers: { 'content-type': 'application/octet-stream' },
      body: await response.body(),
    });
  });
  await page.goto('./');
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'ready', { timeout: 30_000 });
  expect(Number(await page.locator('#status').getAttribute('data-fitness'))).toBe(goldenFitness());
});

test('a missing .wasm file is explained in plain words, not a blank page', async ({ page }) => {
  await page.route('**/*.wasm', (route) => route.fulfill({ status: 404, contentType: 'text/plain', body: 'Not Found' }));
  await page.goto('./');
  const error = page.locator('#error');
  await expect(error).toBeVisible({ timeout: 30_000 });
  await expect(error).toHaveAttribute('data-stage', 'wasm-fetch');
  await expect(error).toContainText('could not be downloaded');
  await expect(error).toContainText('HTTP 404');
  await expect(error.locator('li').first()).toBeVisible(); // what to try
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'failed');
  await expect(page.locator('#canvas-note')).toContainText('not running');
  await page.screenshot({ path: `${ARTIFACTS}/error-wasm-404.png`, fullPage: true });
});

test('a broken .wasm file is reported as a core that could not start', async ({ page }) => {
  await page.route('**/*.wasm', (route) =>
    route.fulfill({ status: 200, contentType: 'application/wasm', body: Buffer.from('definitely not wasm') }),
  );
  await page.goto('./');
  const error = page.locator('#error');
  await expect(error).toBeVisible({ timeout: 30_000 });
  await expect(error).toHaveAttribute('data-stage', 'wasm-compile');
  await expect(error).toContainText('could not be started');
});

test('a worker script that fails to load is explained in plain words', async ({ page }) => {
  await page.route(/core\.worker[^/]*\.(js|ts)(\?.*)?$/, (route) =>
    route.fulfill({ status: 404, contentType: 'text/plain', body: 'Not Found' }),
  );
  await page.goto('./');
  const error = page.locator('#error');
  await expect(error).toBeVisible({ timeout: 30_000 });
  await expect(error).toHaveAttribute('data-stage', 'worker');
  await expect(error).toContainText('background workers could not be started');
  await page.screenshot({ path: `${ARTIFACTS}/error-worker-404.png`, fullPage: true });
});

test('a newcomer is told what the app does; the study’s jump is one click away; hiding the intro sticks', async ({ page }) => {
  await page.goto('./');
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'ready', { timeout: 30_000 });
  const intro = page.locator('#intro');
  await expect(intro).toBeVisible();
  await expect(intro).toContainText('Press Start');
  await expect(page.locator('#evolve-problem')).toHaveValue('clearance');
  await page.locator('#intro-study').click();
  await expect(page.locator('#evolve-problem')).toHaveValue('jump');
  await expect(page.locator('#evolve-problem option:checked')).toHaveText("Jump (the study's)");
  await expect(page.locator('#evolve-budget')).toHaveValue('40000');
  await page.locator('#intro-hide').click();
  await expect(intro).toBeHidden();
  await expect(page.locator('#evolve-start')).toBeFocused();
  await page.reload();
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'ready', { timeout: 30_000 });
  await expect(intro).toBeHidden();
});
