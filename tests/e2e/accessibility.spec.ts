/**
 * Accessibility and phone width: axe-core over every view at desktop and phone width, after
 * a run (no serious or critical violations), every tab reachable at 390 px, the figure near the top,
 * one h1 and a skip link that moves focus to the content.
 */
import { expect, test } from '@playwright/test';
import { openApp, seriousViolations, startRun, TABS } from './helpers';

for (const size of [
  { name: 'desktop', width: 1400, height: 900 },
  { name: 'phone', width: 390, height: 844 },
]) {
  test(`every view passes axe-core at ${size.name} width`, async ({ page }) => {
    await page.setViewportSize({ width: size.width, height: size.height });
    await openApp(page);
    // With content: a finished run's chart and best, its replay in Watch.
    await startRun(page, { budget: 300 });
    await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'done', { timeout: 60_000 });
    for (const tab of TABS) {
      await page.locator(`#tab-${tab}`).click();
      await expect(page.locator(`#view-${tab}`)).toBeVisible();
      expect(await seriousViolations(page), `${tab} at ${size.width} px`).toEqual([]);
    }
  });
}

test('at 390 px every tab is on screen, the figure is near the top, and nothing scrolls sideways', async ({ page }) => {
  await page.setViewportSize({ width: 390, height: 844 });
  await openApp(page);
  for (const tab of TABS) {
    const box = await page.locator(`#tab-${tab}`).boundingBox();
    expect(box, tab).not.toBeNull();
    expect(box!.x, `${tab} tab starts on screen`).toBeGreaterThanOrEqual(0);
    expect(box!.x + box!.width, `${tab} tab ends on screen`).toBeLessThanOrEqual(390);
  }
  const sideways = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
  expect(sideways).toBeLessThanOrEqual(0);
  for (const [tab, canvas] of [
    ['evolve', '#scene'],
    ['watch', '#watch-canvas'],
  ] as const) {
    await page.locator(`#tab-${tab}`).click();
    const box = await page.locator(canvas).boundingBox();
    expect(box, canvas).not.toBeNull();
    expect(box!.y, `${canvas} starts within the first screen`).toBeLessThan(844 * 0.6);
  }
  await expect(page.locator('#physics-badge')).toBeVisible();
});

test('one h1, and the skip link moves focus to the content', async ({ page }) => {
  await openApp(page);
  await expect(page.locator('h1')).toHaveCount(1);
  await page.keyboard.press('Tab');
  const skip = page.locator('a.skip-link');
  await expect(skip).toBeFocused();
  await page.keyboard.press('Enter');
  const focused = await page.evaluate(() => document.activeElement?.id ?? '');
  expect(focused).toBe('main');
});
