import { defineConfig, devices } from '@playwright/test';
import { PREVIEW_PORT as PORT } from './vite.config';

/**
 * E2E suite: headless Debian chromium (never `npx playwright install`) against the
 * production build in dist/, served by `vite preview`. `npm test` builds dist/ first;
 * `npm run test:e2e` builds it too.
 */
const chromium = process.env.CHROMIUM_PATH ?? '/usr/bin/chromium';

export default defineConfig({
  testDir: 'tests/e2e',
  outputDir: 'test-artifacts/playwright',
  fullyParallel: false,
  workers: 1,
  forbidOnly: !!process.env.CI,
  // No retries: no test depends on the machine's speed (docs/testing.md), so a failure is
  // a bug to see, not a hiccup to retry; `npm run soak` checks that on a loaded machine.
  retries: 0,
  // Safety nets, never the thing tested (docs/testing.md): a test waits for states, and
  // these bound how long a hung one takes to report. On a loaded 2-core machine the
  // slowest tests take a few times as long as alone.
  timeout: 180_000,
  expect: { timeout: 30_000 },
  reporter: [['list']],
  use: {
    baseURL: `http://127.0.0.1:${PORT}/`,
    screenshot: 'only-on-failure',
    trace: 'off',
  },
  projects: [
    {
      name: 'chromium',
      use: {
        ...devices['Desktop Chrome'],
        viewport: { width: 1280, height: 800 },
        launchOptions: {
          executablePath: chromium,
          args: [
            '--headless',
            '--no-sandbox',
            '--disable-gpu',
            '--disable-background-networking',
            '--disable-component-update',
            '--disable-quic',
            '--no-first-run',
            '--disable-sync',
          ],
        },
      },
    },
  ],
  webServer: {
    command: `npx --no-install vite preview --port ${PORT} --strictPort --host 127.0.0.1`,
    url: `http://127.0.0.1:${PORT}/`,
    // Never a server that is already there: on a shared machine it may be another
    // checkout's, serving another build (PREVIEW_PORT moves this one).
    reuseExistingServer: false,
    timeout: 120_000,
    stdout: 'ignore',
    stderr: 'pipe',
  },
});
