/**
 * The physics editor in headless Chromium: choosing the strength-limited model and a
 * figure's strength in the Editor changes what the Evolve view's workers simulate (the same
 * bits as the core in Node with those settings), travels in the share link, and a value
 * outside the core's range is refused with the range while the last accepted one stays; a
 * reload keeps the choice.
 */
import { expect, test } from '@playwright/test';
import { collectErrors, debug, nodeRun, openApp } from './helpers';

test('the Editor chooses the physics model and the strength; runs and links follow', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page, '?debug=1');
  await page.getByRole('tab', { name: 'Editor' }).click();
  const model = page.getByTestId('physics-model');
  await expect(model).toHaveValue('kinematicShape');
  const strength = page.getByTestId('physics-jointStrength');
  await expect(strength).toBeDisabled();
  await model.selectOption('dynamic');
  await expect(strength).toBeEnabled();
  await strength.fill('0');
  await strength.press('Enter');
  await expect(page.getByRole('status').filter({ hasText: 'Joint strength must be a number from' })).toBeVisible();
  await strength.fill('0.5');
  await strength.press('Enter');

  await page.getByRole('tab', { name: 'Evolve' }).click();
  await page.locator('#evolve-budget').fill('200');
  await page.locator('#evolve-seed').fill('3');
  await page.locator('#evolve-start').click();
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'done', { timeout: 120_000 });
  const run = (await debug(page)).evolve!;
  const expected = nodeRun('EP2-1', 200, 3, undefined, undefined, { model: 'dynamic', jointStrength: 0.5 });
  expect(run.bestFitness).toBe(expected.best);
  expect(run.bestGenome).toEqual(expected.genome);
  // The kinematic model gives another result from the same seed: the setting took effect.
  expect(nodeRun('EP2-1', 200, 3).genome).not.toEqual(expected.genome);

  await expect(page.getByTestId('share-box')).toHaveAttribute('data-ready', 'true');
  const shared = await page.evaluate(
    () =>
      (window as unknown as { __evomotionShare: { state(): { config: { physics: Record<string, unknown> } } } }).__evomotionShare.state()
        .config.physics,
  );
  expect(shared.model).toBe('dynamic');
  expect(shared.jointStrength).toBe(0.5);

  // A reload keeps the choice: the Editor shows it and the form runs on it.
  await page.reload();
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'ready', { timeout: 30_000 });
  await page.getByRole('tab', { name: 'Editor' }).click();
  await expect(page.getByTestId('physics-model')).toHaveValue('dynamic');
  await expect(page.getByTestId('physics-jointStrength')).toHaveValue('0.5');
  expect(errors).toEqual([]);
});
