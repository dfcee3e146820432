// Saves docs/screenshot.png (the README picture) from the production build in dist/.
// Usage: npm run build && npm run screenshot
// Or a shared motion at a moment of its replay (to look at a study's best motion, whose
// share fragment audit.json lists):
//   npm run screenshot -- out.png '#share=v2.…' 1.25
import { existsSync, mkdirSync } from 'node:fs';
import { chromium } from '@playwright/test';
import { preview } from 'vite';

const out = process.argv[2] ?? 'docs/screenshot.png';
const fragment = process.argv[3] ?? '';
const time = process.argv[4] === undefined ? null : Number(process.argv[4]);
if (!existsSync('dist/index.html')) {
  console.error('dist/ is missing: run `npm run build` first.');
  process.exit(1);
}

const server = await preview({ preview: { port: 4179, strictPort: true, host: '127.0.0.1' } });
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM_PATH ?? '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update'],
});
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 }, deviceScaleFactor: 1 });
  await page.goto(`http://127.0.0.1:4179/${fragment}`);
  await page.waitForSelector('#status[data-phase="ready"]', { state: 'attached', timeout: 30_000 });
  if (time !== null) {
    // The link's controller replays in Watch: pause it and move the clock to `time`.
    await page.waitForSelector('#watch-scrub:not([disabled])', { timeout: 30_000 });
    await page.evaluate((t) => {
      const pause = document.querySelector('#watch-play');
      if (pause?.getAttribute('aria-label') === 'Pause') pause.click();
      const scrub = document.querySelector('#watch-scrub');
      scrub.value = String(t);
      scrub.dispatchEvent(new Event('input', { bubbles: true }));
    }, time);
  }
  await page.waitForTimeout(300);
  mkdirSync(out.replace(/\/[^/]*$/, ''), { recursive: true });
  await page.screenshot({ path: out });
  console.log(`saved ${out}`);
} finally {
  await browser.close();
  await new Promise((resolve) => server.httpServer.close(resolve));
}
