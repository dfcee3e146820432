/**
 * The page never blocks: a link with the heaviest legal physics (the smallest step over the
 * longest motion the core allows: 10 million steps) and a controller opens without any main-thread task over
 * 200 ms once the app is ready; the replay is computed on a worker with progress, and Cancel keeps what Watch
 * showed before.
 */
import { expect, test, type Page } from '@playwright/test';
import { encodeShareUrl, type SharedState } from '../../web/src/config/share';
import { CATALOGUE } from '../../web/src/generated/catalogue';
import { nodeCore, openApp } from './helpers';

const range = (name: string) => CATALOGUE.physics.ranges.find((r) => r.name === name)!;

/** A link to the app's current state with the heaviest physics and a random controller. */
async function heavyLink(page: Page): Promise<string> {
  const state = (await page.evaluate(() =>
    (window as unknown as { __evomotionShare: { state(g: boolean): unknown } }).__evomotionShare.state(false),
  )) as SharedState;
  // The smallest step over as long a motion as the core's step cap allows.
  const dt = range('dt').min;
  const physics = { ...state.config.physics, dt, duration: Math.min(range('duration').max, CATALOGUE.physics.maxSteps * dt) };
  const config = { ...state.config, physics };
  const core = nodeCore();
  const c = new core.Core(JSON.stringify(config));
  try {
    const genome = Array.from(c.random_genome(5));
    return encodeShareUrl({ ...state, config, genome } as SharedState, page.url());
  } finally {
    c.free();
  }
}

/**
 * Starts recording main-thread tasks longer than 50 ms (the long-task observer) that begin
 * once the app is ready: what opening the link costs. The app's own start (loading its
 * script, the first render) is the same for every link and is left out.
 */
const watchLongTasks = (page: Page) =>
  page.addInitScript(() => {
    const w = window as unknown as { __longTasks: number[]; __readyAt: number };
    w.__longTasks = [];
    w.__readyAt = Number.POSITIVE_INFINITY;
    const ready = (): boolean => document.querySelector('#status')?.getAttribute('data-phase') === 'ready';
    new MutationObserver(() => {
      if (ready() && !Number.isFinite(w.__readyAt)) w.__readyAt = performance.now();
    }).observe(document, { subtree: true, attributes: true, attributeFilter: ['data-phase'] });
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) if (e.startTime >= w.__readyAt) w.__longTasks.push(e.duration);
    }).observe({ type: 'longtask', buffered: true });
  });
const longTasks = (page: Page) => page.evaluate(() => (window as unknown as { __longTasks: number[] }).__longTasks);

test('the heaviest legal link opens without blocking the page, with progress and cancel', async ({ page, context }) => {
  test.setTimeout(120_000);
  await openApp(page);
  const link = await heavyLink(page);

  const fresh = await context.newPage();
  await watchLongTasks(fresh);
  await fresh.goto(link);
  await expect(fresh.locator('#status')).toHaveAttribute('data-phase', 'ready', { timeout: 30_000 });
  const pending = fresh.locator('#watch-pending');
  await expect(pending).toBeVisible({ timeout: 10_000 });
  await expect(fresh.locator('#watch-pending-text')).toContainText('Computing the replay');
  // Progress moves; Cancel (at once, before a fast machine has finished) keeps Watch as it was.
  await expect
    .poll(async () => Number(await fresh.locator('#watch-pending-bar').getAttribute('aria-valuenow')), { timeout: 60_000 })
    .toBeGreaterThan(0);
  await fresh.locator('#watch-pending-cancel').click();
  await expect(pending).toBeHidden();
  await expect(fresh.locator('#watch')).toHaveAttribute('data-state', 'empty');
  // The page answered throughout: a click on another tab still does.
  await fresh.getByRole('tab', { name: 'Editor' }).click();
  await expect(fresh.locator('#view-editor')).toBeVisible();
  // The observer is real here (an unsupported one would see nothing and pass anything).
  expect(await fresh.evaluate(() => PerformanceObserver.supportedEntryTypes.includes('longtask'))).toBe(true);
  expect(await fresh.evaluate(() => Number.isFinite((window as unknown as { __readyAt: number }).__readyAt))).toBe(true);
  const tasks = await longTasks(fresh);
  expect(Math.max(0, ...tasks), `long tasks: ${tasks.map((t) => Math.round(t)).join(', ')} ms`).toBeLessThanOrEqual(200);
});
