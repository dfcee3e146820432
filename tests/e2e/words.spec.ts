/**
 * Words for people in the page: a refused link names the link format of this version, a
 * refused gallery file says what is wrong in plain words, an Atlas form with bad axes
 * cannot start and says why; no notice or message on the page reads "undefined" or a
 * schema path.
 */
import { expect, test, type Page } from '@playwright/test';
import { SCHEMA_VERSION } from '../../web/src/config/schema';
import { openApp } from './helpers';

/** Every notice, form error and status line on the page. */
const messages = (page: Page) =>
  page
    .locator('#notices, .form-error:not([hidden]), [role=status], [role=alert]')
    .evaluateAll((els) => els.map((e) => e.textContent ?? ''));

function expectPlainWords(texts: string[]): void {
  for (const t of texts) {
    expect(t).not.toMatch(/undefined|NaN|\[object /);
    expect(t).not.toMatch(/\b[a-z]\w*(\.\w+)*\[\d+\]/);
    expect(t).not.toMatch(/Invalid (key|type)|but received/);
    for (const m of t.matchAll(/#share=v(\d+)\./g)) expect(Number(m[1])).toBe(SCHEMA_VERSION);
  }
}

test('refusals in plain words: a link, a gallery file, the Atlas axes', async ({ page }) => {
  await openApp(page, './#share=nonsense');
  await expect(page.locator('#notices')).toContainText(`it should start with #share=v${SCHEMA_VERSION}.`);

  await page.getByRole('tab', { name: 'Gallery' }).click();
  await page.getByTestId('gallery-import-file').setInputFiles({
    name: 'gallery.json',
    mimeType: 'application/json',
    buffer: Buffer.from('{"entries": []}'),
  });
  await expect(page.getByTestId('gallery')).toContainText('the field “format” is missing');

  await page.getByRole('tab', { name: 'Atlas' }).click();
  await expect(page.locator('#atlas-start')).toBeEnabled();
  await page.locator('#atlas-x-min').fill('5');
  await page.locator('#atlas-x-max').fill('1');
  await expect(page.locator('#atlas-start')).toBeDisabled();
  await expect(page.locator('#atlas-form-error')).toContainText('needs two numbers, "from" below "to"');
  await page.locator('#atlas-x-max').fill('9');
  await expect(page.locator('#atlas-start')).toBeEnabled();
  expectPlainWords(await messages(page));
});
