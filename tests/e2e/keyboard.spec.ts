/**
 * Keyboard and phone: the tab bar follows the WAI-ARIA tabs pattern (arrows, Home, End),
 * Start keeps the focus on a button, the Atlas map and "Open archive…" work by keys, a
 * view opens at its top; at 390 px the tab labels fit, Start is on the first screen and
 * the Atlas map is wide enough to touch; axe-core finds nothing serious in the Compare
 * and Atlas views with results, at both widths. Screenshots of every view at 390 px go
 * to test-artifacts/.
 */
import { expect, type Page, test } from '@playwright/test';
import { ARTIFACTS, openApp, seriousViolations, TABS } from './helpers';

const focusedId = (page: Page) => page.evaluate(() => document.activeElement?.id ?? document.activeElement?.tagName ?? null);

test('the tab bar: arrows, Home and End move and open; each view opens at its top', async ({ page }) => {
  await openApp(page);
  await page.locator('#tab-evolve').focus();
  await page.keyboard.press('End');
  await expect(page.locator('#tab-gallery')).toHaveAttribute('aria-selected', 'true');
  expect(await focusedId(page)).toBe('tab-gallery');
  await page.keyboard.press('Home');
  await expect(page.locator('#tab-evolve')).toHaveAttribute('aria-selected', 'true');
  await page.keyboard.press('ArrowLeft');
  await expect(page.locator('#tab-gallery')).toHaveAttribute('aria-selected', 'true');
  await page.keyboard.press('ArrowRight');
  await expect(page.locator('#tab-evolve')).toHaveAttribute('aria-selected', 'true');
  await page.keyboard.press('ArrowRight');
  await expect(page.locator('#tab-watch')).toHaveAttribute('aria-selected', 'true');
  expect(await focusedId(page)).toBe('tab-watch');
  // Only the selected tab is in the Tab order.
  await expect(page.locator('[role=tab][tabindex="0"]')).toHaveCount(1);

  await page.locator('#tab-evolve').click();
  await page.evaluate(() => window.scrollTo(0, document.body.scrollHeight));
  await expect.poll(() => page.evaluate(() => window.scrollY)).toBeGreaterThan(0);
  await page.locator('#tab-compare').click();
  await expect.poll(() => page.evaluate(() => window.scrollY)).toBe(0);
});

test('Enter on Start keeps the focus on the run’s buttons', async ({ page }) => {
  await openApp(page, '?workers=1');
  await page.fill('#evolve-budget', '400000');
  await page.locator('#evolve-start').focus();
  await page.keyboard.press('Enter');
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'running');
  await expect.poll(() => focusedId(page)).toBe('evolve-pause');
  await page.keyboard.press('Enter');
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'paused');
  await expect.poll(() => focusedId(page)).toMatch(/^evolve-(pause|stop)$/);
  await page.locator('#evolve-stop').focus();
  await page.keyboard.press('Enter');
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'stopped', { timeout: 30_000 });
  await expect.poll(() => focusedId(page)).toBe('evolve-start');
});

for (const size of [
  { name: 'desktop', width: 1400, height: 900 },
  { name: 'phone', width: 390, height: 844 },
]) {
  test(`the Atlas map and "Open archive…" by keys; Compare and Atlas with results pass axe-core at ${size.name} width`, async ({
    page,
  }) => {
    test.setTimeout(150_000);
    await page.setViewportSize({ width: size.width, height: size.height });
    await openApp(page, '?workers=2');
    await page.locator('#tab-compare').click();
    await page.click('[data-select="none"]');
    for (const p of ['RGT', 'SHC', 'EP2-1']) await page.check(`#compare-presets input[data-preset="${p}"]`);
    await page.fill('#compare-runs', '3');
    await page.fill('#compare-budget', '150');
    await page.click('#compare-start');
    await expect(page.locator('#compare-progress')).toHaveAttribute('data-status', 'done', { timeout: 90_000 });
    expect(await seriousViolations(page), `compare at ${size.width} px`).toEqual([]);

    await page.locator('#tab-atlas').click();
    await page.fill('#atlas-budget', '1500');
    await page.click('#atlas-start');
    await expect(page.locator('#atlas-progress')).toHaveAttribute('data-status', 'done', { timeout: 90_000 });
    const map = page.locator('#atlas-map');
    const box = (await map.boundingBox())!;
    expect(box.width).toBeGreaterThanOrEqual(300);
    await map.focus();
    await page.keyboard.press('Home');
    await expect(page.locator('#atlas-cell-facts')).toBeVisible();
    const first = await page.locator('#atlas-map rect.selected').count();
    expect(first).toBe(1);
    expect(await seriousViolations(page), `atlas at ${size.width} px`).toEqual([]);
    await page.keyboard.press('Enter');
    await expect(page.locator('#tab-watch')).toHaveAttribute('aria-selected', 'true');
    await expect.poll(async () => (await page.locator('#watch-canvas').boundingBox())?.width ?? 0).toBeGreaterThan(0);

    await page.locator('#tab-atlas').click();
    const open = page.locator('#atlas-open-button');
    await open.focus();
    await expect(open).toBeFocused();
    // Enter presses it, and it opens the file input (whose dialog is the browser's).
    await page.evaluate(() =>
      document.getElementById('atlas-open')!.addEventListener('click', (e) => {
        e.preventDefault();
        document.body.dataset.archiveChooser = 'opened';
      }),
    );
    await page.keyboard.press('Enter');
    await expect(page.locator('body')).toHaveAttribute('data-archive-chooser', 'opened');
  });
}

test('at 390 px: tab labels fit, Start is on the first screen; a screenshot of every view', async ({ page }) => {
  await page.setViewportSize({ width: 390, height: 844 });
  await openApp(page);
  for (const tab of TABS) {
    const fits = await page.locator(`#tab-${tab}`).evaluate((el) => el.scrollWidth <= el.clientWidth);
    expect(fits, `${tab} label fits its tab`).toBe(true);
  }
  const start = (await page.locator('#evolve-start').boundingBox())!;
  expect(start.y + start.height).toBeLessThanOrEqual(844);
  for (const tab of TABS) {
    await page.locator(`#tab-${tab}`).click();
    await expect(page.locator(`#view-${tab}`)).toBeVisible();
    await page.screenshot({ path: `${ARTIFACTS}/phone-${tab}.png` });
  }
});
