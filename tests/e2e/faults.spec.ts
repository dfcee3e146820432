/**
 * Bad input and faults in the browser: a worker that crashes mid-run is replaced, the
 * page says so and the run ends with the same result; a physics-invalid controller is
 * shown as invalid, not as a crash; a genome or configuration the core refuses is
 * explained.
 */
import { expect, test, type Page } from '@playwright/test';
import type { PhysicsSettings } from '../../web/src/config/schema';
import type { TestHooks } from '../../web/src/ui/test-hooks';
import { ARTIFACTS, collectErrors, debug, nodeCore, nodeRun, openApp, runHooks, startRun } from './helpers';

const hooks = (page: Page) => ({
  crash: (i: number) => page.evaluate((i) => (window as unknown as { __evomotionTest: TestHooks }).__evomotionTest.crashWorker(i), i),
  watch: (genome: number[], label: string, physics: PhysicsSettings = {}) =>
    page.evaluate(([g, l, p]) => (window as unknown as { __evomotionTest: TestHooks }).__evomotionTest.watch(g, l, p), [
      genome,
      label,
      physics,
    ] as const),
});

test('a worker that crashes mid-run is replaced, shown, and the run ends with the same result', async ({ page }) => {
  await openApp(page, '?debug=1&workers=2');
  // Held after 500 evaluations, so that the crash comes mid-run on any machine.
  await runHooks(page).holdAt(500);
  await startRun(page, { algorithm: 'SPHC-1', budget: 20_000, seed: 7, parallelism: 'sliced' });
  await runHooks(page).held();
  expect(await hooks(page).crash(1)).toBe(true);
  await runHooks(page).release();
  // The page says what happened, and keeps going.
  await expect(page.locator('#notices .notice.warn')).toContainText('Worker 2 stopped', { timeout: 60_000 });
  await expect(page.locator('#notices')).toContainText('replaced');
  await expect(page.locator('#chip-text')).toContainText('1 replaced');
  await page.screenshot({ path: `${ARTIFACTS}/fault-worker-replaced.png`, fullPage: true });
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'done', { timeout: 60_000 });
  const d = await debug(page);
  expect(d.workersReplaced).toBe(1);
  expect(d.evolve!.bestFitness).toBe(nodeRun('SPHC-1', 20_000, 7).best);
  await expect(page.locator('#worker-dots .dot.ready')).toHaveCount(2);
});

test('a physics-invalid controller is shown as invalid, not as a crash', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page, '?debug=1');
  const core = nodeCore();
  const genome = Array.from(new core.Core(core.default_config_json()).random_genome(3));
  // A speed guard of 1% of the figure's characteristic speed (0.17 m/s): the simulation
  // breaks it and ends as invalid.
  await hooks(page).watch(genome, 'a controller that breaks the speed guard', { speedGuard: 0.01 });
  const watch = page.locator('#watch');
  await expect(watch).toHaveAttribute('data-state', 'invalid');
  await expect(page.locator('#watch-validity')).toHaveText(/invalid: a node moved faster than the speed limit/);
  await expect(page.locator('#watch-fitness')).toContainText('fitness invalid');
  // It still replays up to where the simulation stopped.
  await expect(page.locator('#watch-play')).toBeEnabled();
  await expect(page.locator('#watch-rules tbody tr')).toHaveCount(10);
  await page.screenshot({ path: `${ARTIFACTS}/watch-invalid.png`, fullPage: true });

  // Non-finite genes: invalid too, with its own reason.
  genome[5] = Number.NaN;
  await hooks(page).watch(genome, 'a genome with a NaN gene');
  await expect(page.locator('#watch-validity')).toHaveText(/invalid: the genome contains non-finite genes/);

  // A genome of the wrong length: explained, nothing to play.
  await hooks(page).watch([1, 2, 3], 'a genome for another figure');
  await expect(watch).toHaveAttribute('data-state', 'error');
  await expect(page.locator('#watch-fitness')).toContainText('genome has 3 genes');
  await expect(page.locator('#watch-play')).toBeDisabled();
  await expect(page.locator('#error')).toBeHidden();
  expect(errors).toEqual([]);
});

test('bad numbers in the forms are refused with a message, not sent to the workers', async ({ page }) => {
  await openApp(page);
  await page.fill('#evolve-budget', '12abc');
  await expect(page.locator('#evolve-form-error')).toContainText('The budget must be a whole number');
  await expect(page.locator('#evolve-start')).toBeDisabled();
  await page.fill('#evolve-budget', '0');
  await expect(page.locator('#evolve-start')).toBeDisabled();
  await page.fill('#evolve-budget', '500');
  await expect(page.locator('#evolve-form-error')).toBeHidden();
  await expect(page.locator('#evolve-start')).toBeEnabled();
  await page.fill('#evolve-seed', '-1');
  await expect(page.locator('#evolve-form-error')).toContainText('The seed must be a whole number');
  await page.click('#tab-compare');
  await page.fill('#compare-runs', '1000');
  await expect(page.locator('#compare-form-error')).toContainText('Runs must be a whole number from 1 to 100');
});

test('Watch offers a random controller before any run', async ({ page }) => {
  await openApp(page, '?tab=watch');
  await expect(page.locator('#watch')).toHaveAttribute('data-state', 'empty');
  await page.click('#watch-random');
  await expect(page.locator('#watch')).toHaveAttribute('data-state', /valid|invalid/);
  await expect(page.locator('#watch-title')).toContainText('Mr. Star-Man');
  await expect(page.locator('#watch-gauges .gauge')).toHaveCount(12);
});
