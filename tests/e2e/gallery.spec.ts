/**
 * The gallery (IndexedDB) in headless Chromium: save a figure and an evolved
 * controller, reload, find them again, open, export, import, delete — and the replay's
 * PNG and WebM export.
 */
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { expect, test, type Page } from '@playwright/test';

const ARTIFACTS = 'test-artifacts';
mkdirSync(ARTIFACTS, { recursive: true });

async function ready(page: Page, url = './'): Promise<void> {
  await page.goto(url);
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'ready', { timeout: 30_000 });
}

async function evolveBriefly(page: Page, budget = 200): Promise<string> {
  await page.getByRole('tab', { name: 'Evolve' }).click();
  await page.locator('#evolve-budget').fill(String(budget));
  await page.locator('#evolve-start').click();
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'done', { timeout: 60_000 });
  return (await page.locator('#evolve-best').textContent())!;
}

test('save a figure and a controller, reload, find them, open one, export, import and delete', async ({ page }) => {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await ready(page);
  // A figure preset other than the default, then a short run on it.
  await page.locator('#evolve-figure').selectOption('lamp');
  const best = await evolveBriefly(page);

  await page.getByRole('tab', { name: 'Gallery' }).click();
  const gallery = page.getByTestId('gallery');
  await expect(gallery).toHaveAttribute('data-count', '0');
  await page.locator('[data-action=save-figure]').click();
  await expect(page.getByTestId('gallery-status')).toHaveText('Saved “Lamp”.');
  await page.locator('[data-action=save-controller]').click();
  await expect(gallery).toHaveAttribute('data-count', '2');
  const controllerCard = page.locator('.em-gal-card[data-kind=controller]');
  await expect(controllerCard.locator('.em-gal-fitness')).toHaveText(`fitness ${best}`);
  await expect(controllerCard.locator('.em-gal-thumb')).toHaveAttribute('src', /^data:image\/png;base64,/);

  // They survive a reload.
  await ready(page, './?tab=gallery');
  await expect(gallery).toHaveAttribute('data-count', '2');
  await expect(page.locator('.em-gal-card[data-kind=figure] .em-gal-name')).toHaveText('Lamp');
  await expect(page.locator('.em-gal-card[data-kind=controller] .em-gal-name')).toHaveText('Lamp · Clearance · EP2-1 seed 0');
  await page.screenshot({ path: `${ARTIFACTS}/gallery.png`, fullPage: true });

  // Opening the controller replays it, with the saved fitness.
  await page.locator('.em-gal-card[data-kind=controller] [data-action=open]').click();
  await expect(page.getByRole('tab', { name: 'Watch' })).toHaveAttribute('aria-selected', 'true');
  await expect(page.locator('#watch-fitness')).toContainText(best);
  await expect(page.locator('.notice').filter({ hasText: 'The saved controller scores' })).toContainText('exactly as when it was saved');
  await expect(page.locator('#evolve-figure')).toHaveValue('lamp');

  // Export to a file, delete everything, import the file back.
  await page.getByRole('tab', { name: 'Gallery' }).click();
  const [download] = await Promise.all([page.waitForEvent('download'), page.locator('[data-action=export]').click()]);
  expect(download.suggestedFilename()).toMatch(/^evomotion-gallery-\d{4}-\d{2}-\d{2}\.json$/);
  const file = `${ARTIFACTS}/gallery-export.json`;
  await download.saveAs(file);
  const exported = JSON.parse(readFileSync(file, 'utf8')) as { format: string; entries: unknown[] };
  expect(exported.format).toBe('evomotion-gallery');
  expect(exported.entries).toHaveLength(2);
  for (const kind of ['figure', 'controller']) {
    await page.locator(`.em-gal-card[data-kind=${kind}] [data-action=delete]`).click();
    await expect(page.locator(`.em-gal-card[data-kind=${kind}] [data-action=delete]`)).toHaveText('Really delete?');
    await page.locator(`.em-gal-card[data-kind=${kind}] [data-action=delete]`).click();
  }
  await expect(gallery).toHaveAttribute('data-count', '0');
  await page.getByTestId('gallery-import-file').setInputFiles(file);
  await expect(page.getByTestId('gallery-status')).toHaveText('Imported 2 entries.');
  await expect(gallery).toHaveAttribute('data-count', '2');

  // A hostile file: markup in a name is refused, the good entry is kept, nothing runs.
  const hostile = JSON.parse(readFileSync(file, 'utf8')) as { entries: Record<string, unknown>[] };
  hostile.entries = [
    { ...hostile.entries[0]!, id: 'evil1', name: '<img src=x onerror="window.__pwned=1">' },
    { ...hostile.entries[0]!, id: 'fine1', name: 'Imported again' },
  ];
  writeFileSync(`${ARTIFACTS}/gallery-hostile.json`, JSON.stringify(hostile));
  await page.getByTestId('gallery-import-file').setInputFiles(`${ARTIFACTS}/gallery-hostile.json`);
  await expect(page.getByTestId('gallery-status')).toContainText('Imported 1 entry; 1 refused — Entry 1: the entry name contains markup');
  await expect(gallery).toHaveAttribute('data-count', '3');
  expect(await page.evaluate(() => (window as unknown as { __pwned?: number }).__pwned)).toBeUndefined();
  expect(await page.locator('img[src="x"]').count()).toBe(0);
  expect(errors).toEqual([]);
});

test('the replay exports as a PNG frame and a WebM video', async ({ page }) => {
  await ready(page);
  await evolveBriefly(page, 100);
  await page.getByRole('tab', { name: 'Watch' }).click();
  await expect(page.locator('[data-action=export-png]')).toBeEnabled();
  const [png] = await Promise.all([page.waitForEvent('download'), page.locator('[data-action=export-png]').click()]);
  expect(png.suggestedFilename()).toMatch(/\.png$/);
  const pngPath = `${ARTIFACTS}/replay-frame.png`;
  await png.saveAs(pngPath);
  const pngBytes = readFileSync(pngPath);
  expect(pngBytes.subarray(1, 4).toString('latin1')).toBe('PNG');
  expect(pngBytes.length).toBeGreaterThan(2000);

  const [webm] = await Promise.all([page.waitForEvent('download', { timeout: 30_000 }), page.locator('[data-action=export-webm]').click()]);
  expect(webm.suggestedFilename()).toMatch(/\.webm$/);
  const webmPath = `${ARTIFACTS}/replay.webm`;
  await webm.saveAs(webmPath);
  const video = readFileSync(webmPath);
  expect(video.subarray(0, 4).toString('hex')).toBe('1a45dfa3'); // EBML: a WebM/Matroska file
  expect(video.length).toBeGreaterThan(10_000);
  // The header carries the duration (EBML element 0x4489, an 8-byte float in ms), so a
  // player shows the length and can seek without reading the whole file first.
  const at = video.subarray(0, 4096).indexOf(Buffer.from([0x44, 0x89, 0x88]));
  expect(at, 'a Duration element in the header').toBeGreaterThan(0);
  expect(video.readDoubleBE(at + 3)).toBeGreaterThan(1000);
  await expect(page.locator('.notice').filter({ hasText: 'saved as a WebM video' })).toBeVisible();
  await expect(page.locator('#watch-loop')).toBeChecked(); // the replay settings are restored
});
