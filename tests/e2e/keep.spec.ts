/**
 * Nothing lost, on the real WASM core in real workers: every finished result (the Evolve
 * run's best controller and curve, the Compare results, the Atlas archive), the forms,
 * the open view and the rod editor's drawing — invalid or not — with its undo history
 * come back after a reload; a reload in the middle of a run keeps its best so far; two
 * tabs on one origin each keep their own work and hear of each other's gallery saves.
 *
 * Every wait is for a state the page shows (attributes, counts), never for a time.
 */
import { expect, test, type Page } from '@playwright/test';
import { debug, drag, nodeAt, openApp, startRun } from './helpers';

/** Waits until the page has read back what it kept (restoring it, if anything). */
const restored = (page: Page) => expect(page.locator('html')).toHaveAttribute('data-kept-restored', 'true', { timeout: 30_000 });

/** Waits until the results were written at least `n` times since the page opened. */
async function resultsWritten(page: Page, n = 1): Promise<void> {
  await expect
    .poll(async () => Number((await page.locator('html').getAttribute('data-kept-results')) ?? 0), { timeout: 30_000 })
    .toBeGreaterThanOrEqual(n);
}

async function reload(page: Page): Promise<void> {
  await page.reload();
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'ready', { timeout: 30_000 });
  await restored(page);
}

const chartState = (page: Page) =>
  page.evaluate(() => {
    const d = (
      window as unknown as { __evomotion: { compare: { status: string; jobs: number; finished: number; means: Record<string, number> } } }
    ).__evomotion;
    return d.compare;
  });

test('finished results, forms and the open view come back after a reload', async ({ page }) => {
  test.setTimeout(180_000);
  await openApp(page, '?workers=2');
  await restored(page);

  // An Evolve run.
  await startRun(page, { budget: 300, seed: 3 });
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'done', { timeout: 60_000 });
  const before = (await debug(page)).evolve!;
  expect(before.bestGenome?.length).toBeGreaterThan(0);

  // A comparison.
  await page.click('#tab-compare');
  await page.click('[data-select="none"]');
  for (const p of ['RGT', 'SHC']) await page.check(`#compare-presets input[data-preset="${p}"]`);
  await page.fill('#compare-runs', '2');
  await page.fill('#compare-budget', '150');
  await page.locator('#compare-budget').blur();
  await page.click('#compare-start');
  await expect(page.locator('#compare-progress')).toHaveAttribute('data-status', 'done', { timeout: 90_000 });
  const compared = await chartState(page);
  expect(Object.keys(compared.means)).toHaveLength(2);

  // An Atlas run.
  await page.getByRole('tab', { name: 'Atlas' }).click();
  await page.locator('#atlas-budget').fill('1200');
  await page.locator('#atlas-budget').blur();
  await page.locator('#atlas-start').click();
  await expect(page.locator('#atlas-progress')).toHaveAttribute('data-status', 'done', { timeout: 90_000 });
  const cells = await page.locator('#atlas-progress').getAttribute('data-cells');
  expect(Number(cells)).toBeGreaterThan(0);
  const writes = Number((await page.locator('html').getAttribute('data-kept-results')) ?? 0);
  await resultsWritten(page, writes);

  await reload(page);
  // The open view, and each result as it was.
  await expect(page.locator('#tab-atlas')).toHaveAttribute('aria-selected', 'true');
  await expect(page.locator('#atlas-progress')).toHaveAttribute('data-status', 'done');
  await expect(page.locator('#atlas-progress')).toHaveAttribute('data-cells', cells!);
  await expect(page.locator('#atlas-map rect[data-cell]')).toHaveCount(Number(cells));
  await expect(page.locator('#atlas-budget')).toHaveValue('1200');

  const after = (await debug(page)).evolve!;
  expect(after.status).toBe('done');
  expect(after.bestFitness).toBe(before.bestFitness);
  expect(after.evaluations).toBe(before.evaluations);
  expect(after.curveLength).toBe(before.curveLength);
  expect(after.bestGenome).toEqual(before.bestGenome);

  await page.click('#tab-compare');
  await expect(page.locator('#compare-progress')).toHaveAttribute('data-status', 'done');
  expect(await chartState(page)).toEqual(compared);
  await expect(page.locator('#compare-runs')).toHaveValue('2');
  await expect(page.locator('#compare-budget')).toHaveValue('150');
  await expect(page.locator('#compare-presets input:checked')).toHaveCount(2);

  // The best controller is there to save and to watch, replayed with its own fitness.
  await page.getByRole('tab', { name: 'Evolve' }).click();
  await expect(page.locator('#evolve-watch')).toBeEnabled();
  await expect.poll(async () => (await debug(page)).watch.fitness).toBe(before.bestFitness);
  await page.getByRole('tab', { name: 'Gallery' }).click();
  await expect(page.locator('[data-action=save-controller]')).toBeEnabled();
});

test('a reload during a run keeps its best so far, and says the run stopped', async ({ page }) => {
  test.setTimeout(120_000);
  await openApp(page, '?workers=1');
  await restored(page);
  await startRun(page, { budget: 400_000, seed: 5 });
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'running');
  // Wait until a best so far was written.
  const written = () =>
    page.evaluate(
      () => (window as unknown as { __evomotionShare: { keep(): { runBest: number | null } } }).__evomotionShare.keep().runBest,
    );
  await expect.poll(written, { timeout: 60_000 }).not.toBeNull();
  page.on('dialog', (d) => void d.accept());
  await reload(page);
  const after = (await debug(page)).evolve!;
  expect(after.status).toBe('stopped');
  expect(after.bestGenome?.length).toBeGreaterThan(0);
  await expect(page.locator('#notices')).toContainText('The run under way when the page closed stopped after');
  await expect(page.locator('#evolve-watch')).toBeEnabled();
});

test('an invalid drawing and its undo history come back after a reload right after the edit', async ({ page }) => {
  await openApp(page);
  await restored(page);
  await page.getByRole('tab', { name: 'Editor' }).click();
  const canvas = page.getByTestId('rod-canvas');
  await page.locator('[data-action=new]').click();
  await page.locator('[data-tool=add]').click();
  const top = await nodeAt(page, 1);
  await drag(page, top, { x: top.x - 90, y: top.y + 40 });
  const top2 = await nodeAt(page, 1);
  await drag(page, top2, { x: top2.x + 90, y: top2.y + 40 });
  await expect(canvas).toHaveAttribute('data-rods', '3');
  await expect(canvas).toHaveAttribute('data-valid', 'true');
  // Join the two tips: a loop, so the drawing is invalid (the form keeps the 3-rod figure).
  await drag(page, await nodeAt(page, 2), await nodeAt(page, 3));
  await expect(canvas).toHaveAttribute('data-rods', '4');
  await expect(canvas).toHaveAttribute('data-valid', 'false');

  // Reload at once: no waiting for a save.
  await reload(page);
  await expect(page.locator('#tab-editor')).toHaveAttribute('aria-selected', 'true');
  await expect(canvas).toHaveAttribute('data-rods', '4');
  await expect(canvas).toHaveAttribute('data-valid', 'false');
  await expect(page.getByTestId('figure-problems')).toContainText('closes a loop');
  expect(await page.locator('#evolve-figure option:checked').textContent()).toContain('(3 rods)');
  // The undo history came back too: back to the valid drawing, and on to the first rod.
  await page.getByRole('button', { name: 'Undo', exact: true }).click();
  await expect(canvas).toHaveAttribute('data-rods', '3');
  await expect(canvas).toHaveAttribute('data-valid', 'true');
  await page.getByRole('button', { name: 'Undo', exact: true }).click();
  await page.getByRole('button', { name: 'Undo', exact: true }).click();
  await expect(canvas).toHaveAttribute('data-rods', '1');
  await page.getByRole('button', { name: 'Redo', exact: true }).click();
  await expect(canvas).toHaveAttribute('data-rods', '2');
});

test('two tabs on one origin keep their own work, and the gallery list follows the other tab', async ({ browser }) => {
  test.setTimeout(120_000);
  const context = await browser.newContext();
  const a = await context.newPage();
  const b = await context.newPage();
  await openApp(a);
  await restored(a);
  await openApp(b);
  await restored(b);
  await a.locator('#evolve-seed').fill('11');
  await a.locator('#evolve-seed').blur();
  await b.locator('#evolve-seed').fill('22');
  await b.locator('#evolve-seed').blur();
  // Each hears that the other keeps its own work.
  await expect(a.locator('#notices')).toContainText('EvoMotion is open in another tab too');

  // A's save shows in B's gallery list without a reload.
  await b.getByRole('tab', { name: 'Gallery' }).click();
  const listB = b.getByTestId('gallery-list');
  await expect(listB.locator('li')).toHaveCount(0);
  await a.getByRole('tab', { name: 'Gallery' }).click();
  await a.locator('[data-action=save-figure]').click();
  await expect(a.getByTestId('gallery-list').locator('li')).toHaveCount(1);
  await expect(listB.locator('li')).toHaveCount(1);
  // Saving the same figure again makes no duplicate.
  await a.locator('[data-action=save-figure]').click();
  await expect(a.locator('.em-gallery')).toContainText('already in the gallery');
  await expect(a.getByTestId('gallery-list').locator('li')).toHaveCount(1);

  // Each tab's reload finds its own work, whoever saved last.
  await reload(a);
  await expect(a.locator('#evolve-seed')).toHaveValue('11');
  await reload(b);
  await expect(b.locator('#evolve-seed')).toHaveValue('22');
  // A new tab starts from the latest save.
  const c = await context.newPage();
  await openApp(c);
  await expect(c.locator('#evolve-seed')).toHaveValue('22');
  await context.close();
});
