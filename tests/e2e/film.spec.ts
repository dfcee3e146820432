/**
 * "How it got here": a run's improvements as a film strip of strobe pictures, live and
 * kept; each frame replays its controller in Watch with the fitness the search gave it.
 */
import { expect, test } from '@playwright/test';
import { debug, openApp, startRun } from './helpers';

test('every improvement of the best is a frame that replays its controller, and the strip survives a reload', async ({ page }) => {
  test.setTimeout(120_000);
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await openApp(page, '?workers=2');
  await startRun(page, { budget: 2000, seed: 1 });
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'done', { timeout: 60_000 });
  const frames = page.locator('#evolve-film-list .film-frame');
  await expect(page.locator('#evolve-film')).toBeVisible();
  const n = await frames.count();
  expect(n).toBeGreaterThan(1);
  // Oldest first, each better than the one before; the last is the run's best.
  const fitness = (await frames.evaluateAll((els) => els.map((e) => Number(e.getAttribute('data-fitness'))))) as number[];
  for (let k = 1; k < n; k++) expect(fitness[k]!).toBeGreaterThan(fitness[k - 1]!);
  expect(fitness[n - 1]).toBe((await debug(page)).evolve!.bestFitness);
  await expect(frames.first().locator('img')).toHaveAttribute('src', /^data:image\/svg\+xml/);

  // A middle frame plays in Watch, scoring what the search said.
  const k = Math.floor(n / 2);
  await frames.nth(k).click();
  await expect(page.locator('#tab-watch')).toHaveAttribute('aria-selected', 'true');
  await expect.poll(async () => (await debug(page)).watch.origin).toBe(`film-run-1-${k}`);
  expect((await debug(page)).watch.fitness).toBe(fitness[k]);

  await page.reload();
  await expect(page.locator('html')).toHaveAttribute('data-kept-restored', 'true', { timeout: 30_000 });
  await page.locator('#tab-evolve').click();
  await expect(frames).toHaveCount(n);
  expect(errors).toEqual([]);
});
