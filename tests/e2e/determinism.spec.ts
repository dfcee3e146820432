/**
 * The same configuration and seed give the same best fitness in the browser as the WASM
 * core in Node, whatever the number of workers (`?workers=N`) and however the run is
 * spread over them. The expected values are computed here, in Node, with the same
 * wasm-core/pkg build (one SearchRun stepped alone).
 */
import { expect, test } from '@playwright/test';
import { debug, nodeRun, openApp, startRun } from './helpers';

const BUDGET = 800;
const cases = [
  { workers: 1, parallelism: 'whole' },
  { workers: 2, parallelism: 'sliced' },
  { workers: 3, parallelism: 'sliced' },
  { workers: 2, parallelism: 'lineages' },
  { workers: 3, parallelism: 'lineages' },
  { workers: 2, parallelism: 'whole' },
] as const;

for (const { workers, parallelism } of cases) {
  test(`SPHC-1, seed 4, ${BUDGET} evaluations on ${workers} worker(s), ${parallelism}: the best fitness of Node's WASM`, async ({
    page,
  }) => {
    const expected = nodeRun('SPHC-1', BUDGET, 4);
    await openApp(page, `?workers=${workers}`);
    await expect(page.locator('#status')).toHaveAttribute('data-workers-started', String(workers));
    await expect(page.locator('#status')).toHaveAttribute('data-workers-ready', String(workers));
    await startRun(page, { algorithm: 'SPHC-1', budget: BUDGET, seed: 4, parallelism });
    await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'done', { timeout: 45_000 });
    const d = await debug(page);
    expect(d.evolve!.bestFitness).toBe(expected.best);
    expect(d.evolve!.bestGenome).toEqual(expected.genome);
    expect(d.evolve!.curveLength).toBe(BUDGET);
    expect(Number(await page.locator('#evolve-progress').getAttribute('data-best'))).toBe(expected.best);
  });
}

test('a DGA run spread as islands over 2 workers matches Node too', async ({ page }) => {
  const expected = nodeRun('DGA-1', 600, 2);
  await openApp(page, '?workers=2');
  await startRun(page, { algorithm: 'DGA-1', budget: 600, seed: 2, parallelism: 'demes' });
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'done', { timeout: 45_000 });
  expect((await debug(page)).evolve!.bestFitness).toBe(expected.best);
});
