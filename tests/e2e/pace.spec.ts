/**
 * "Show the search": a run slowed to a batch at a time, then back to full speed, ends
 * exactly where the same run at full speed ends (real WASM in real workers). The paced
 * part is seen as many small steps: the progress the page shows while paced takes many
 * values, each at most one generation past the last.
 */
import { expect, test, type Page } from '@playwright/test';
import { openApp } from './helpers';

const BUDGET = 600;

async function runTo(page: Page, paced: boolean): Promise<{ best: string; evaluations: string; seen: number[] }> {
  await page.getByRole('tab', { name: 'Evolve' }).click();
  await page.locator('#evolve-seed').fill('3');
  await page.locator('#evolve-budget').fill(String(BUDGET));
  await page.locator('#evolve-pace').selectOption(paced ? '150' : '0');
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-pace', paced ? '150' : '0');
  // Every evaluation count the page shows, as it shows it.
  await page.evaluate(() => {
    const w = window as unknown as { __seen: number[] };
    w.__seen = [];
    const el = document.getElementById('evolve-progress')!;
    new MutationObserver(() => {
      const n = Number(el.dataset.evaluations);
      if (w.__seen.at(-1) !== n) w.__seen.push(n);
    }).observe(el, { attributes: true, attributeFilter: ['data-evaluations'] });
  });
  await page.locator('#evolve-start').click();
  if (paced) {
    await expect
      .poll(async () => Number(await page.locator('#evolve-progress').getAttribute('data-evaluations')), { timeout: 60_000 })
      .toBeGreaterThanOrEqual(200);
    await page.locator('#evolve-pace').selectOption('0');
  }
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'done', { timeout: 60_000 });
  const seen = await page.evaluate(() => (window as unknown as { __seen: number[] }).__seen);
  return {
    best: (await page.locator('#evolve-progress').getAttribute('data-best'))!,
    evaluations: (await page.locator('#evolve-progress').getAttribute('data-evaluations'))!,
    seen,
  };
}

test('a run shown at a person’s pace, then at full speed, ends bit for bit as a full-speed run', async ({ page }) => {
  await openApp(page);
  const full = await runTo(page, false);
  const paced = await runTo(page, true);
  expect(full.evaluations).toBe(String(BUDGET));
  expect(paced.evaluations).toBe(String(BUDGET));
  // data-best is the best fitness as String(number): the exact double.
  expect(paced.best).toBe(full.best);
  // While paced (up to 200 evaluations), the run moved a batch at a time.
  const slow = paced.seen.filter((n) => n > 0 && n <= 200);
  // (Measured: 36, 76, 116, …: EP2-1's generations of 40 spread over the workers; at full
  // speed the page saw 20 and then 600.)
  expect(slow.length).toBeGreaterThanOrEqual(5);
  for (let i = 1; i < slow.length; i++) expect(slow[i]! - slow[i - 1]!).toBeLessThanOrEqual(40);
});
