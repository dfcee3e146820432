/**
 * Evolve and Watch in headless Chromium with the real WASM in real workers: a run with
 * Start, Pause, Resume; the live progress and chart; the best controller replayed with
 * its controls; a run stopped halfway keeps what it found. Runs are held at an exact
 * number of evaluations by the app's test hooks (`?debug=1`), so a click lands mid-run on
 * any machine, and a paused run is looked at once it stands still.
 */
import { expect, test } from '@playwright/test';
import { ARTIFACTS, collectErrors, debug, nodeRun, openApp, runHooks, startRun } from './helpers';

test('Evolve: start, pause, resume and finish a run, with live progress and chart', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page, '?debug=1');
  const hooks = runHooks(page);
  const progress = page.locator('#evolve-progress');
  await expect(progress).toHaveAttribute('data-status', 'idle');
  await expect(page.locator('#evolve-figure option')).toHaveCount(5);
  await expect(page.locator('#evolve-algorithm option')).toHaveCount(23);
  await expect(page.locator('#evolve-problem-hint')).toHaveText('1 × highest clearance of the lowest node (m)');

  // Held once 300 evaluations are known, so that the pause comes part-way on any machine.
  const budget = 100_000;
  await hooks.holdAt(300);
  await startRun(page, { algorithm: 'SPHC-1', budget, seed: 3 });
  await expect(progress).toHaveAttribute('data-status', 'running');
  await expect(page.locator('#evolve-start')).toBeDisabled();
  await expect(page.locator('#evolve-figure')).toBeDisabled();
  expect(await hooks.held()).toBeGreaterThanOrEqual(300);
  await expect.poll(async () => (await debug(page)).evolve!.evaluations).toBeGreaterThanOrEqual(300);
  // Live figures: evaluations/s and a time estimate, and the chart drawn by uPlot.
  await expect(page.locator('#evolve-rate')).toHaveText(/\/s$/);
  await expect(page.locator('#evolve-eta')).toHaveText(/\d+(\.\d)? (s|min)/);
  await expect(page.locator('#evolve-chart canvas')).toHaveCount(1);
  await page.screenshot({ path: `${ARTIFACTS}/evolve-running.png`, fullPage: true });

  // Pause (while held; then the hold is let go): the run stands still where it stopped,
  // and the page shows that count; Resume: it grows again.
  await page.click('#evolve-pause');
  await expect(progress).toHaveAttribute('data-status', 'paused');
  await expect(page.locator('#evolve-pause')).toHaveText('Resume');
  await expect(page.locator('#evolve-eta')).toHaveText('paused');
  await hooks.release();
  const paused = await hooks.parked();
  await expect.poll(async () => (await debug(page)).evolve!.evaluations).toBe(paused);
  expect(paused).toBeLessThan(budget);
  expect((await runHooks(page).coreCalls())['SearchRun.step'] ?? 0).toBe(0); // the search ran in the workers
  expect((await debug(page)).evolve!.evaluations).toBe(paused); // still standing
  await page.click('#evolve-pause');
  await expect(progress).toHaveAttribute('data-status', 'running');
  await expect.poll(async () => (await debug(page)).evolve!.evaluations).toBeGreaterThan(paused);

  await expect(progress).toHaveAttribute('data-status', 'done', { timeout: 60_000 });
  const d = await debug(page);
  expect(d.evolve!.evaluations).toBe(budget);
  expect(d.evolve!.curveLength).toBe(budget);
  // Same configuration and seed: the same best fitness as the WASM core in Node.
  const expected = nodeRun('SPHC-1', budget, 3);
  expect(d.evolve!.bestFitness).toBe(expected.best);
  expect(d.evolve!.bestGenome).toEqual(expected.genome);
  await expect(page.locator('#evolve-best')).toHaveText(expected.best.toFixed(4));
  await expect(page.locator('#evolve-bar')).toHaveAttribute('aria-valuenow', '100');
  // The preview now replays the best controller (the figure moves).
  await expect(page.locator('#figure-title')).toContainText('best so far');
  await expect(page.locator('#evolve-watch')).toBeEnabled();
  await page.screenshot({ path: `${ARTIFACTS}/evolve-done.png`, fullPage: true });
  expect(errors).toEqual([]);
});

test('Watch: the best controller replayed with play/pause, speed, scrubber, rules and gauges', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page);
  await startRun(page, { algorithm: 'SPHC-1', budget: 2000, seed: 1 });
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'done', { timeout: 60_000 });
  const best = (await debug(page)).evolve!.bestFitness;
  await page.click('#evolve-watch');

  const watch = page.locator('#watch');
  await expect(page.locator('#view-watch')).toBeVisible();
  await expect(watch).toHaveAttribute('data-state', 'valid');
  // The replay is the search's best: its trace scores the same fitness, in words too.
  expect(Number(await watch.getAttribute('data-fitness'))).toBe(best);
  await expect(page.locator('#watch-fitness')).toContainText('1 × highest clearance of the lowest node (m)');
  await expect(page.locator('#watch-rules tbody tr')).toHaveCount(10);
  await expect(page.locator('#watch-gauges .gauge')).toHaveCount(12);

  // Playback: the time moves (how fast against the wall clock depends on the frames a
  // machine draws; the player's clock is the unit tests' business).
  await expect(watch).toHaveAttribute('data-playing', 'true');
  const t0 = await watch.getAttribute('data-time');
  await expect.poll(async () => watch.getAttribute('data-time')).not.toBe(t0);
  await expect(page.locator('#watch-rules tbody tr.active')).toHaveCount(1);
  await expect(page.locator('#watch-rule-chip')).toHaveText(/active rule \d+/);
  await page.screenshot({ path: `${ARTIFACTS}/watch-playing.png`, fullPage: true });

  // Pause holds the time; the scrubber moves it; the active rule follows the frame.
  await page.click('#watch-play');
  await expect(watch).toHaveAttribute('data-playing', 'false');
  const held = await watch.getAttribute('data-time');
  await page.waitForTimeout(300);
  await expect(watch).toHaveAttribute('data-time', held!);
  await page.locator('#watch-scrub').fill('2.5');
  await expect(watch).toHaveAttribute('data-time', '2.500');
  await expect(page.locator('#watch-time')).toHaveText('2.50 / 5.00 s');
  // The camera follows the figure: the view is centred on the centre of mass.
  const canvas = page.locator('#watch-canvas');
  expect(Number(await canvas.getAttribute('data-camera-x'))).toBeCloseTo(Number(await canvas.getAttribute('data-com-x')), 3);
  // The figure (rod colour) and its centre of mass (orange) are drawn.
  const colours = await canvas.evaluate((c: HTMLCanvasElement) => {
    const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
    let rod = 0;
    let com = 0;
    const near = (i: number, r: number, g: number, b: number): boolean =>
      Math.abs(d[i]! - r) < 24 && Math.abs(d[i + 1]! - g) < 24 && Math.abs(d[i + 2]! - b) < 24;
    for (let i = 0; i < d.length; i += 4) {
      if (near(i, 0x38, 0xbd, 0xf8)) rod++;
      if (near(i, 0xf9, 0x73, 0x16)) com++;
    }
    return { rod, com };
  });
  expect(colours.rod).toBeGreaterThan(300);
  expect(colours.com).toBeGreaterThan(10);
  await page.click('#watch-follow'); // off: the whole motion in view, the camera no longer on the figure
  await page.locator('#watch-scrub').fill('0');
  await expect(watch).toHaveAttribute('data-time', '0.000');
  await page.click('#watch-follow');
  await expect(page.locator('#watch-rules tbody tr.active')).toHaveAttribute('data-rule', '0'); // rule 1 at t = 0

  // Speeds 0.25× … 4×: at 4×, four times as fast.
  await page.click('#watch-speed [data-speed="4"]');
  await expect(watch).toHaveAttribute('data-speed', '4');
  await page.click('#watch-speed [data-speed="0.25"]');
  await expect(watch).toHaveAttribute('data-speed', '0.25');
  await page.click('#watch-speed [data-speed="4"]');
  await page.click('#watch-loop'); // off: stops at the end
  await page.click('#watch-play');
  await expect(watch).toHaveAttribute('data-playing', 'false', { timeout: 60_000 }); // 5 s at 4× ≈ 1.25 s (a safety net)
  await expect(watch).toHaveAttribute('data-time', '5.000');
  expect(errors).toEqual([]);
});

test('a run stopped halfway keeps what it found, and Watch shows it', async ({ page }) => {
  await openApp(page, '?debug=1');
  const hooks = runHooks(page);
  await hooks.holdAt(200); // the stop comes after 200 evaluations at least, long before the end
  await startRun(page, { algorithm: 'SHC', budget: 200_000, seed: 0 });
  await hooks.held();
  await page.click('#evolve-stop');
  await hooks.release();
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'stopped', { timeout: 60_000 });
  const d = await debug(page);
  expect(d.evolve!.evaluations).toBeLessThan(200_000);
  expect(Number.isFinite(d.evolve!.bestFitness)).toBe(true);
  // The search's result equals the first `evaluations` of an uninterrupted run.
  const expected = nodeRun('SHC', d.evolve!.evaluations, 0);
  expect(d.evolve!.bestFitness).toBe(expected.best);
  await expect(page.locator('#notices')).toContainText('Run stopped after');
  await page.click('#evolve-watch');
  await expect(page.locator('#watch')).toHaveAttribute('data-state', 'valid');
  expect(Number(await page.locator('#watch').getAttribute('data-fitness'))).toBe(d.evolve!.bestFitness);
  await expect(page.locator('#watch-sub')).toContainText(`of ${(200_000).toLocaleString('en-US')} evaluations`);
  await page.screenshot({ path: `${ARTIFACTS}/watch-stopped-run.png`, fullPage: true });
});

test('Watch shows the best controller so far while a run is going (onBest)', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page, '?debug=1');
  const hooks = runHooks(page);
  await hooks.holdAt(1000); // paused after 1,000 evaluations at least, long before the end
  await startRun(page, { algorithm: 'SPHC-1', budget: 400_000, seed: 2 });
  await hooks.held();
  await page.click('#evolve-pause');
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'paused');
  await hooks.release();
  const paused = await hooks.parked(); // standing still: everything it found is on the page
  await expect.poll(async () => (await debug(page)).evolve!.evaluations).toBe(paused);
  // Before the end, Watch already replays the run's best so far, and it scores the run's best fitness.
  const watch = page.locator('#watch');
  await expect(watch).toHaveAttribute('data-state', 'valid');
  const d = await debug(page);
  expect(d.evolve!.evaluations).toBeLessThan(400_000);
  expect(d.watch.origin).toBe(d.evolve!.id);
  await expect.poll(async () => Number(await watch.getAttribute('data-fitness'))).toBe(d.evolve!.bestFitness);
  expect(Number.isFinite(d.evolve!.bestFitness)).toBe(true);
  await expect(page.locator('#figure-title')).toContainText('best so far');
  // The same controller as an uninterrupted run's best after as many evaluations.
  expect(d.evolve!.bestGenome).toEqual(nodeRun('SPHC-1', d.evolve!.evaluations, 2).genome);
  await page.click('#evolve-watch');
  await expect(page.locator('#view-watch')).toBeVisible();
  await expect(page.locator('#watch-sub')).toContainText(`of ${(400_000).toLocaleString('en-US')} evaluations`);
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'paused');
  await page.screenshot({ path: `${ARTIFACTS}/watch-live-best.png`, fullPage: true });
  expect(errors).toEqual([]);
});
