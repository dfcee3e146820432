/**
 * The Atlas view in headless Chromium on the real WASM core in real workers: a MAP-Elites
 * run fills the map live; a chosen cell plays in Watch, is shared as a link that a fresh
 * page opens to the same motion (its fitness bit for bit), and is saved to the gallery;
 * the archive is saved to a file and opened again; a bad archive file is refused.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { expect, test, type Page } from '@playwright/test';

const ARTIFACTS = 'test-artifacts';
mkdirSync(ARTIFACTS, { recursive: true });

async function ready(page: Page, url = './'): Promise<void> {
  await page.goto(url);
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'ready', { timeout: 30_000 });
}

test('fill a map, watch a cell, share it, open the link fresh: the same motion', async ({ browser }) => {
  const context = await browser.newContext({ permissions: ['clipboard-read', 'clipboard-write'] });
  const page = await context.newPage();
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await ready(page);
  await page.getByRole('tab', { name: 'Atlas' }).click();
  await expect(page.locator('#atlas-algorithm')).toHaveValue('MAP-Elites');
  await page.locator('#atlas-budget').fill('4000');
  await page.locator('#atlas-start').click();

  // Cells fill while the run goes on (heard live, not only at the end).
  const filled = async (): Promise<number> => Number((await page.locator('#atlas-progress').getAttribute('data-cells')) ?? 0);
  await expect.poll(filled, { timeout: 60_000 }).toBeGreaterThan(0);
  const early = await filled();
  await expect(page.locator('#atlas-progress')).toHaveAttribute('data-status', 'done', { timeout: 120_000 });
  const cells = await filled();
  expect(cells).toBeGreaterThan(early);
  await expect(page.locator('#atlas-map rect[data-cell]')).toHaveCount(cells);
  await expect(page.locator('#atlas-strip figure')).toHaveCount(6);

  // Hover shows a cell's values; a click chooses it.
  const fittest = await page.locator('#atlas-strip figure').first().getAttribute('data-cell');
  const rect = page.locator(`#atlas-map rect[data-cell="${fittest}"]`);
  await rect.hover();
  await expect(page.locator('#atlas-tip')).toBeVisible();
  await expect(page.locator('#atlas-tip')).toContainText(`cell ${fittest}`);
  await rect.click();
  await expect(page.locator('#atlas-cell-facts')).toHaveAttribute('data-cell', fittest!);
  const fitness = Number(await page.locator('#atlas-cell-facts').getAttribute('data-fitness'));
  expect(Number.isFinite(fitness)).toBe(true);
  await page.screenshot({ path: `${ARTIFACTS}/atlas.png`, fullPage: true });

  // Watch it: the replay scores what the archive says.
  await page.locator('#atlas-watch').click();
  await expect(page.getByRole('tab', { name: 'Watch' })).toHaveAttribute('aria-selected', 'true');
  await expect(page.locator('#watch-fitness')).toContainText(fitness.toFixed(4));

  // A double click on a cell plays it at once.
  await page.getByRole('tab', { name: 'Atlas' }).click();
  await rect.dblclick();
  await expect(page.getByRole('tab', { name: 'Watch' })).toHaveAttribute('aria-selected', 'true');
  await expect(page.locator('#watch-fitness')).toContainText(fitness.toFixed(4));

  // Share it, and save it to the gallery.
  await page.getByRole('tab', { name: 'Atlas' }).click();
  await page.locator('#atlas-share').click();
  const link = await page.locator('#atlas-link').inputValue();
  expect(link).toMatch(/#share=v\d+\.[A-Za-z0-9_-]+$/);
  await page.locator('#atlas-gallery').click();
  await expect(page.locator('.notice').filter({ hasText: `atlas cell ${fittest}` })).toBeVisible();
  await page.getByRole('tab', { name: 'Gallery' }).click();
  await expect(page.getByText(`atlas cell ${fittest}`).first()).toBeVisible();

  // A fresh page opens the link: the same motion, scoring the same bits.
  const fresh = await (await browser.newContext()).newPage();
  fresh.on('pageerror', (e) => errors.push(e.message));
  await ready(fresh, link);
  await expect(fresh.locator('body')).toHaveAttribute('data-shared-fitness', String(fitness), { timeout: 60_000 });
  await expect(fresh.locator('.notice').filter({ hasText: 'exactly as when it was shared' })).toBeVisible();
  await expect(fresh.getByRole('tab', { name: 'Watch' })).toHaveAttribute('aria-selected', 'true');

  // The archive to a file and back.
  await page.getByRole('tab', { name: 'Atlas' }).click();
  const [download] = await Promise.all([page.waitForEvent('download'), page.locator('#atlas-save-archive').click()]);
  const path = `${ARTIFACTS}/atlas.archive.json`;
  await download.saveAs(path);
  const other = await (await browser.newContext()).newPage();
  other.on('pageerror', (e) => errors.push(e.message));
  await ready(other);
  await other.getByRole('tab', { name: 'Atlas' }).click();
  await other.locator('#atlas-open').setInputFiles(path);
  await expect(other.locator('#atlas-status')).toHaveText('from a file');
  await expect(other.locator('#atlas-map rect[data-cell]')).toHaveCount(cells);
  await other.locator(`#atlas-map rect[data-cell="${fittest}"]`).click();
  await expect(other.locator('#atlas-cell-facts')).toHaveAttribute('data-fitness', String(fitness));

  // A damaged file is refused with its reason; the map keeps what it showed.
  const bad = `${ARTIFACTS}/atlas.bad.json`;
  writeFileSync(bad, JSON.stringify({ format: 'evomotion-archive', version: 1 }));
  await other.locator('#atlas-open').setInputFiles(bad);
  await expect(other.locator('.notice').filter({ hasText: 'atlas.bad.json cannot be opened' })).toBeVisible();
  await expect(other.locator('#atlas-map rect[data-cell]')).toHaveCount(cells);
  expect(errors).toEqual([]);
});
