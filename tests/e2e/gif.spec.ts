/**
 * The Watch view's GIF export: a real run in real workers, the replay saved as an
 * animated GIF, decoded with omggif: one frame per 1/20 s of the replay (and the last at
 * its end), at the canvas's size scaled to at most 480 px wide, each frame 5/100 s.
 */
import { mkdirSync, readFileSync } from 'node:fs';
import { expect, test } from '@playwright/test';
import { GifReader } from 'omggif';
import { GIF_FPS, gifFrameCount, gifSize } from '../../web/src/media/gif-frames';
import { ARTIFACTS, openApp } from './helpers';

mkdirSync(ARTIFACTS, { recursive: true });

test('the replay exports as an animated GIF that decodes with the expected frames and size', async ({ page }) => {
  await openApp(page);
  await page.getByRole('tab', { name: 'Evolve' }).click();
  await page.locator('#evolve-budget').fill('100');
  await page.locator('#evolve-start').click();
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'done', { timeout: 60_000 });
  await page.getByRole('tab', { name: 'Watch' }).click();
  const button = page.locator('[data-action=export-gif]');
  await expect(button).toBeEnabled();
  const duration = Number(await page.locator('#watch-scrub').getAttribute('max'));
  const canvas = await page.locator('#watch-canvas').evaluate((c: HTMLCanvasElement) => ({ w: c.width, h: c.height }));
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 60_000 }), button.click()]);
  expect(download.suggestedFilename()).toMatch(/\.gif$/);
  const path = `${ARTIFACTS}/replay.gif`;
  await download.saveAs(path);
  const bytes = readFileSync(path);
  expect(bytes.subarray(0, 6).toString('latin1')).toBe('GIF89a');
  const gif = new GifReader(new Uint8Array(bytes));
  const size = gifSize(canvas.w, canvas.h);
  expect({ width: gif.width, height: gif.height }).toEqual(size);
  expect(gif.numFrames()).toBe(gifFrameCount(duration));
  expect(gif.frameInfo(1).delay).toBe(100 / GIF_FPS);
  // Frames differ (the figure moves) and decode whole.
  const first = new Uint8Array(gif.width * gif.height * 4);
  const last = new Uint8Array(gif.width * gif.height * 4);
  gif.decodeAndBlitFrameRGBA(0, first);
  gif.decodeAndBlitFrameRGBA(gif.numFrames() - 1, last);
  expect(Buffer.from(first).equals(Buffer.from(last))).toBe(false);
  await expect(button).toHaveText('GIF');
  await expect(page.locator('#watch-scrub')).toBeEnabled();
});
