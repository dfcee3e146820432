/**
 * The page stays interactive during a long SPHC run because the search never runs on the
 * page: every search and evaluation call of the core is made in the workers, which the
 * page's instrumented core module shows (`?debug=1`: the page counts its own calls of the
 * core's simulating methods). Clicks on the UI meanwhile do what they should, and the
 * search goes on. How quickly clicks are answered is a measurement, not a test: `npm run
 * bench:browser` reports the click latency during a run against its 200 ms target.
 */
import { expect, test } from '@playwright/test';
import { ARTIFACTS, collectErrors, debug, openApp, pageSearchCalls, runHooks, startRun } from './helpers';

test('during a 400,000-evaluation SPHC run the page runs no search, and its clicks work', async ({ page }) => {
  test.setTimeout(180_000);
  const errors = collectErrors(page);
  await openApp(page, '?debug=1');
  const hooks = runHooks(page);
  await hooks.holdAt(500);
  await startRun(page, { algorithm: 'SPHC-1', budget: 400_000, seed: 0 });
  const heldAt = await hooks.held();
  await hooks.release(); // the run goes on from 500 evaluations: the clicks come mid-run

  // Twelve rounds of real clicks on the UI while the search runs: switch views, change
  // the replay speed.
  for (let i = 0; i < 12; i++) {
    const tab = i % 2 ? 'evolve' : 'watch';
    await page.click(`#tab-${tab}`);
    await expect(page.locator(`#tab-${tab}`)).toHaveAttribute('aria-selected', 'true');
    if (i % 3 === 0) {
      const speed = ['0.5', '2', '4'][(i / 3) % 3]!;
      await page.click('#tab-watch');
      await page.click(`#watch-speed [data-speed="${speed}"]`);
      await expect(page.locator('#watch')).toHaveAttribute('data-speed', speed);
      await page.click('#tab-evolve');
    }
  }
  await expect(page.locator('#tab-evolve')).toHaveAttribute('aria-selected', 'true');
  // The search went on (in the workers) …
  await expect.poll(async () => (await debug(page)).evolve!.evaluations, { timeout: 60_000 }).toBeGreaterThan(heldAt);
  // … and the page called none of the core's search or batch methods itself, though the
  // instrumentation does see what it calls (the short replays of the best so far, traced
  // on the page for Watch).
  expect(await pageSearchCalls(page)).toEqual({});
  expect((await hooks.coreCalls())['Core.trace'] ?? 0).toBeGreaterThan(0);
  await page.screenshot({ path: `${ARTIFACTS}/interactive-during-run.png`, fullPage: true });

  await page.click('#evolve-stop');
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', /stopped|done/, { timeout: 60_000 });
  expect(await pageSearchCalls(page)).toEqual({});
  expect(errors).toEqual([]);
});
