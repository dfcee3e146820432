/**
 * The page never blocks: a link with the heaviest legal physics (the smallest step over the
 * longest motion the core allows: 10 million steps) and a controller opens, and its replay
 * is computed on a worker with progress; Cancel keeps what Watch showed before. The test
 * checks what "never blocks" stands for, by instrumentation (`?debug=1`): the page itself
 * never runs the long trace. How long the page's tasks take while the link opens is
 * measured by `npm run bench:browser` (against its 200 ms target), not asserted here.
 */
import { expect, test, type Page } from '@playwright/test';
import { encodeShareUrl, type SharedState } from '../../web/src/config/share';
import { CATALOGUE } from '../../web/src/generated/catalogue';
import type { TestHooks } from '../../web/src/ui/test-hooks';
import { PAGE_TRACE_STEPS } from '../../web/src/ui/traces';
import { nodeCore, openApp, pageSearchCalls, runHooks } from './helpers';

type WithHooks = { __evomotionTest: TestHooks };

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

test('the heaviest legal link is replayed on a worker, never on the page, with progress and cancel', async ({ page, context }) => {
  await openApp(page, '?debug=1');
  const link = await heavyLink(page);
  expect(link).toContain('debug=1'); // the fresh page has the test hooks too

  const fresh = await context.newPage();
  // The replay starts as the page boots: its trace is held after its first piece, so that
  // Cancel comes before the end on any machine.
  await fresh.addInitScript(() => {
    (window as unknown as { __evomotionTestInit: unknown }).__evomotionTestInit = { holdTrace: true };
  });
  await fresh.goto(link);
  await expect(fresh.locator('#status')).toHaveAttribute('data-phase', 'ready', { timeout: 30_000 });
  const pending = fresh.locator('#watch-pending');
  await expect(pending).toBeVisible({ timeout: 30_000 });
  await expect(fresh.locator('#watch-pending-text')).toContainText('Computing the replay');
  await fresh.waitForFunction(() => (window as unknown as WithHooks).__evomotionTest.traceHeld(), undefined, { timeout: 60_000 });
  // Progress moved (one piece of the trace was done, in the trace worker).
  expect(Number(await fresh.locator('#watch-pending-bar').getAttribute('aria-valuenow'))).toBeGreaterThan(0);
  await fresh.locator('#watch-pending-cancel').click();
  await fresh.evaluate(() => (window as unknown as WithHooks).__evomotionTest.releaseTrace());
  await expect(pending).toBeHidden();
  await expect(fresh.locator('#watch')).toHaveAttribute('data-state', 'empty');
  // The page answered throughout: a click on another tab still does.
  await fresh.getByRole('tab', { name: 'Editor' }).click();
  await expect(fresh.locator('#view-editor')).toBeVisible();
  // What "never blocks" stands for: the long trace never ran on the page. The page traced
  // nothing longer than its own bound, advanced no piecewise tracer and ran no search.
  expect(await runHooks(fresh).pageTraceSteps()).toBeLessThanOrEqual(PAGE_TRACE_STEPS);
  expect(await pageSearchCalls(fresh)).toEqual({});
});
