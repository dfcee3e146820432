/**
 * The page stays interactive during a 400,000-evaluation SPHC run (long enough to outlast
 * the clicks; 40,000 now take about a second): the search runs in the
 * workers, so clicks are answered at once. Measured in the page, not guessed from wall
 * time: each click's latency is the time from the event's creation to the end of its
 * handlers (window.__evomotion.inputLatencyMs), which includes any wait for a busy main
 * thread. The bound is generous (200 ms; a blocked page would take seconds).
 */
import { expect, test } from '@playwright/test';
import { ARTIFACTS, collectErrors, debug, openApp, startRun } from './helpers';

test('clicks are answered quickly during a 400,000-evaluation SPHC run', async ({ page }) => {
  test.setTimeout(180_000);
  const errors = collectErrors(page);
  await openApp(page);
  await startRun(page, { algorithm: 'SPHC-1', budget: 400_000, seed: 0 });
  await expect.poll(async () => (await debug(page)).evolve!.evaluations, { timeout: 20_000 }).toBeGreaterThan(500);

  const before = (await debug(page)).inputLatencyMs.length;
  const seen: number[] = [];
  // Twelve rounds of real clicks on the UI while the search runs: switch views, change
  // the replay speed, open the advanced settings.
  for (let i = 0; i < 12; i++) {
    await page.click(i % 2 ? '#tab-evolve' : '#tab-watch');
    if (i % 3 === 0) {
      await page.click('#tab-watch');
      await page.click(`#watch-speed [data-speed="${['0.5', '2', '4'][(i / 3) % 3]}"]`);
      await page.click('#tab-evolve');
    }
    seen.push((await debug(page)).evolve!.evaluations);
    await page.waitForTimeout(250);
  }
  const d = await debug(page);
  const lat = d.inputLatencyMs.slice(before).map((x) => x.ms);
  expect(lat.length).toBeGreaterThanOrEqual(12);
  const max = Math.max(...lat);
  const median = [...lat].sort((a, b) => a - b)[Math.floor(lat.length / 2)]!;
  test.info().annotations.push({
    type: 'click latency',
    description: `median ${median.toFixed(1)} ms, max ${max.toFixed(1)} ms over ${lat.length} clicks`,
  });
  console.log(`click latency during the run: median ${median.toFixed(1)} ms, max ${max.toFixed(1)} ms (${lat.length} clicks)`);
  expect(max).toBeLessThan(200);
  // The search kept going meanwhile, and the views answered (the tab did switch).
  expect(seen.at(-1)!).toBeGreaterThan(seen[0]!);
  await expect(page.locator('#tab-evolve')).toHaveAttribute('aria-selected', 'true');
  // Animation frames keep coming at a usable rate while the workers are busy.
  const fps = await page.evaluate(
    () =>
      new Promise<number>((resolve) => {
        let n = 0;
        const t0 = performance.now();
        const f = (): void => {
          n++;
          if (performance.now() - t0 < 1000) requestAnimationFrame(f);
          else resolve(n);
        };
        requestAnimationFrame(f);
      }),
  );
  expect(fps).toBeGreaterThan(20);
  await page.screenshot({ path: `${ARTIFACTS}/interactive-during-run.png`, fullPage: true });

  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'done', { timeout: 150_000 });
  expect((await debug(page)).evolve!.evaluations).toBe(400_000);
  expect(errors).toEqual([]);
});
