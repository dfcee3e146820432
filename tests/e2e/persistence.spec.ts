/**
 * Nothing is lost: a reload brings back the Evolve form, an edited figure and a composed
 * fitness; an opened link leaves the address bar (a later reload keeps the user's edits);
 * a link pasted into an open tab opens; leaving during a run asks first.
 */
import { expect, test, type Page } from '@playwright/test';
import { lastStateSaved as saved, openApp, runHooks, startRun } from './helpers';

const share = (page: Page) =>
  page.evaluate(() => (window as unknown as { __evomotionShare: { link(): string | null } }).__evomotionShare.link());

test('a reload keeps the form, the edited figure and the fitness', async ({ page }) => {
  await openApp(page);
  await page.selectOption('#evolve-algorithm', 'SSGA-1');
  await page.locator('#evolve-seed').fill('77');
  await page.locator('#evolve-seed').blur();
  await page.getByRole('tab', { name: 'Editor' }).click();
  await page.getByLabel('Figure name').fill('My star');
  await page.getByLabel('Figure name').blur();
  await page.getByLabel('Term to add').selectOption('airtime');
  await page.getByRole('button', { name: 'Add term' }).click();
  await page.getByLabel('Weight of term 2').fill('0.5');
  await page.getByLabel('Weight of term 2').blur();
  await expect(page.getByTestId('fitness-words')).toHaveText('1 × highest clearance of the lowest node (m) + 0.5 × time in the air (s)');
  await saved(page);

  await page.reload();
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'ready', { timeout: 30_000 });
  await expect(page.locator('#evolve-algorithm')).toHaveValue('SSGA-1');
  await expect(page.locator('#evolve-seed')).toHaveValue('77');
  await expect(page.locator('#evolve-figure')).toHaveValue('custom-figure');
  await expect(page.locator('#evolve-figure option:checked')).toContainText('My star');
  await expect(page.locator('#evolve-problem')).toHaveValue('custom-fitness');
  await page.getByRole('tab', { name: 'Editor' }).click();
  await expect(page.getByLabel('Figure name')).toHaveValue('My star');
  await expect(page.getByTestId('fitness-words')).toHaveText('1 × highest clearance of the lowest node (m) + 0.5 × time in the air (s)');
});

test('an opened link leaves the address bar; a pasted link opens in the open tab', async ({ browser }) => {
  const context = await browser.newContext();
  const page = await context.newPage();
  await openApp(page);
  await page.locator('#evolve-seed').fill('31');
  await page.locator('#evolve-seed').blur();
  await saved(page);
  const link = (await share(page))!;
  expect(link).toContain('#share=');

  // Opened from a link: the fragment goes; the user edits; a reload keeps the edit.
  const fresh = await context.newPage();
  await fresh.goto(link);
  await expect(fresh.locator('#status')).toHaveAttribute('data-phase', 'ready', { timeout: 30_000 });
  await expect(fresh.locator('#evolve-seed')).toHaveValue('31');
  await expect.poll(() => fresh.url()).not.toContain('#share=');
  await fresh.locator('#evolve-seed').fill('32');
  await fresh.locator('#evolve-seed').blur();
  await saved(fresh);
  await fresh.reload();
  await expect(fresh.locator('#status')).toHaveAttribute('data-phase', 'ready', { timeout: 30_000 });
  await expect(fresh.locator('#evolve-seed')).toHaveValue('32');

  // A link pasted into the address bar of the open tab (only the fragment changes).
  const fragment = link.slice(link.indexOf('#'));
  await fresh.evaluate((f) => {
    location.hash = f;
  }, fragment);
  await expect(fresh.locator('#evolve-seed')).toHaveValue('31');
  await expect(fresh.locator('#notices')).toContainText('Opened the configuration from the link');
  await expect.poll(() => fresh.url()).not.toContain('#share=');
  // A damaged pasted link is refused and the state stays.
  await fresh.evaluate(
    (f) => {
      location.hash = f;
    },
    fragment.slice(0, fragment.length - 20),
  );
  await expect(fresh.locator('#notices')).toContainText('Your current state is kept');
  await expect(fresh.locator('#evolve-seed')).toHaveValue('31');
  await context.close();
});

test('re-sharing an opened controller keeps it', async ({ browser }) => {
  const context = await browser.newContext();
  const page = await context.newPage();
  await openApp(page, '?workers=1');
  await startRun(page, { budget: 200, seed: 4 });
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'done', { timeout: 60_000 });
  await expect(page.getByTestId('share-box')).toHaveAttribute('data-ready', 'true');
  const withController = (p: Page) =>
    p.evaluate(() =>
      (window as unknown as { __evomotionShare: { state(g: boolean): { genome?: number[] } } }).__evomotionShare.state(true),
    );
  const original = (await withController(page)).genome;
  expect(original?.length).toBeGreaterThan(0);
  const link = (await share(page))!;

  const fresh = await context.newPage();
  await fresh.goto(link);
  await expect(fresh.locator('#status')).toHaveAttribute('data-phase', 'ready', { timeout: 30_000 });
  await expect(fresh.locator('#notices')).toContainText('Opened the configuration and controller from the link');
  expect((await withController(fresh)).genome).toEqual(original);
  await expect.poll(async () => (await share(fresh)) === link).toBe(true);
  await context.close();
});

test('leaving during a run asks first', async ({ page }) => {
  await openApp(page, '?workers=1&debug=1');
  await runHooks(page).holdAt(1); // still running when the page closes, on any machine
  await startRun(page, { budget: 400_000 });
  await runHooks(page).held();
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'running');
  const dialog = page.waitForEvent('dialog');
  await page.close({ runBeforeUnload: true });
  const d = await dialog;
  expect(d.type()).toBe('beforeunload');
  await d.accept();
});
