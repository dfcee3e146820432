/**
 * Compare (the study's Figure 10) in headless Chromium: presets × runs spread over the
 * workers with per-job progress, the mean best-so-far chart with confidence bands,
 * legend toggles and log/linear x, the box plot, the summary and significance tables,
 * and the CSV, PNG and SVG exports.
 */
import { readFileSync } from 'node:fs';
import { expect, test, type Page } from '@playwright/test';
import { ARTIFACTS, collectErrors, debug, nodeRun, openApp, runHooks } from './helpers';

async function setUp(page: Page, presets: string[], runs: number, budget: number): Promise<void> {
  await page.click('#tab-compare');
  await page.click('[data-select="none"]');
  for (const p of presets) await page.check(`#compare-presets input[data-preset="${p}"]`);
  await page.fill('#compare-runs', String(runs));
  await page.fill('#compare-budget', String(budget));
}

test('the default selection is the 19 study presets and CMA-ES, 10 runs of 40,000', async ({ page }) => {
  await openApp(page);
  await page.click('#tab-compare');
  await expect(page.locator('#compare-presets input:checked')).toHaveCount(20);
  await expect(page.locator('#compare-presets input[data-preset="PGA"]')).not.toBeChecked();
  await expect(page.locator('#compare-presets input[data-preset="CMA-ES"]')).toBeChecked();
  await expect(page.locator('#compare-runs')).toHaveValue('10');
  await expect(page.locator('#compare-budget')).toHaveValue('40000');
  await expect(page.locator('#compare-estimate')).toContainText('20 presets × 10 runs = 200 runs, 8,000,000 evaluations');
  await page.click('[data-select="all"]');
  await expect(page.locator('#compare-presets input:checked')).toHaveCount(23);
});

test('a comparison runs its jobs on the workers and shows chart, box plot, tables and exports', async ({ page }) => {
  const errors = collectErrors(page);
  await openApp(page);
  const presets = ['RGT', 'SHC', 'SPHC-1', 'EP2-1'];
  const runs = 3;
  const budget = 400;
  await setUp(page, presets, runs, budget);
  await expect(page.locator('#compare-estimate')).toContainText('4 presets × 3 runs = 12 runs, 4,800 evaluations');
  await page.click('#compare-start');
  const progress = page.locator('#compare-progress');
  await expect(progress).toHaveAttribute('data-status', 'running');
  await expect(page.locator('#compare-jobs .job')).toHaveCount(presets.length * runs);
  await expect(page.locator('#compare-jobs .job-row')).toHaveCount(presets.length);
  await expect(page.locator('#compare-start')).toBeDisabled();
  await expect(progress).toHaveAttribute('data-status', 'done', { timeout: 90_000 });
  await expect(progress).toHaveAttribute('data-finished', String(presets.length * runs));
  await expect(page.locator('#compare-jobs .job[data-state="done"]')).toHaveCount(presets.length * runs);

  // The numbers are the core's: each preset's mean final fitness equals Node's runs (seeds 0–2).
  const d = await debug(page);
  for (const p of presets) {
    const mean = [0, 1, 2].map((s) => nodeRun(p, budget, s, 'star-man', 'jump').best).reduce((a, b) => a + b, 0) / runs;
    expect(d.compare.means[p]).toBeCloseTo(mean, 12);
  }

  // Chart (uPlot canvas), legend toggles, log/linear x.
  await expect(page.locator('#compare-chart canvas').first()).toBeVisible();
  await expect(page.locator('#compare-legend .legend-item')).toHaveCount(presets.length);
  const rgt = page.locator('#compare-legend .legend-item[data-preset="RGT"]');
  await rgt.click();
  await expect(rgt).toHaveAttribute('aria-pressed', 'false');
  await rgt.click();
  await expect(rgt).toHaveAttribute('aria-pressed', 'true');
  await page.click('#compare-scale [data-logx="1"]');
  await expect(page.locator('#compare-scale [data-logx="1"]')).toHaveClass(/on/);
  await expect(page.locator('#compare-chart')).toHaveAttribute('data-scale', 'log');
  await expect(page.locator('#compare-chart')).toHaveAttribute('data-series', String(presets.length));
  // Box plot, summary (best first), significance matrix.
  await expect(page.locator('#compare-box svg rect')).toHaveCount(presets.length);
  await expect(page.locator('#compare-summary tbody tr')).toHaveCount(presets.length);
  const means = await page.locator('#compare-summary tbody tr').evaluateAll((rows) => rows.map((r) => Number(r.getAttribute('data-mean'))));
  expect([...means].sort((a, b) => b - a)).toEqual(means);
  await expect(page.locator('#compare-sig tbody tr')).toHaveCount(presets.length);
  await expect(page.locator('#compare-sig tbody td:not(.self)')).toHaveCount(presets.length * (presets.length - 1));
  await expect(page.locator('#compare-sig tbody td:not(.self) .raw-p')).toHaveCount(presets.length * (presets.length - 1));
  // Fixed targets: the default percentiles, then the user's own; a bad list keeps the table.
  await expect(page.locator('#compare-targets-table tbody tr')).toHaveCount(presets.length);
  await expect(page.locator('#compare-ecdf')).toHaveAttribute('data-series', String(presets.length));
  await page.fill('#compare-targets', '0.6, 0.7');
  await page.locator('#compare-targets').dispatchEvent('change');
  await expect(page.locator('#compare-targets-table thead th[colspan="3"]')).toHaveText(['≥ 0.6', '≥ 0.7']);
  await page.fill('#compare-targets', '0.6, lots');
  await page.locator('#compare-targets').dispatchEvent('change');
  await expect(page.locator('#compare-targets-hint')).toHaveClass(/error/);
  await expect(page.locator('#compare-targets-table thead th[colspan="3"]')).toHaveText(['≥ 0.6', '≥ 0.7']);
  await page.screenshot({ path: `${ARTIFACTS}/compare.png`, fullPage: true });

  // Exports.
  const save = async (button: string): Promise<string> => {
    const [download] = await Promise.all([page.waitForEvent('download'), page.click(button)]);
    const path = `${ARTIFACTS}/${download.suggestedFilename()}`;
    await download.saveAs(path);
    return path;
  };
  const csv = readFileSync(await save('#compare-csv'), 'utf8');
  expect(csv.split('\r\n')[0]).toBe('kind,preset,evaluations,seed,value,ci_low,ci_high,n,sd,median,invalid');
  expect(csv.split('\r\n').filter((l) => l.startsWith('run,')).length).toBe(presets.length * runs);
  const svgPath = await save('#compare-svg');
  expect(svgPath.endsWith('.svg')).toBe(true);
  const svg = readFileSync(svgPath, 'utf8');
  expect(svg).toMatch(/^<\?xml/);
  for (const p of presets) expect(svg).toContain(`>${p}<`);
  const png = readFileSync(await save('#compare-png'));
  expect(png.subarray(1, 4).toString()).toBe('PNG');
  expect(png.length).toBeGreaterThan(10_000);
  const report = readFileSync(await save('#compare-report'), 'utf8');
  expect(report).toContain('<svg');
  expect(errors).toEqual([]);
});

test('a comparison stopped part-way keeps the finished runs', async ({ page }) => {
  await openApp(page, '?debug=1');
  const hooks = runHooks(page);
  await setUp(page, ['SHC', 'RGT'], 4, 20_000);
  await hooks.holdAt(100); // the first job to reach 100 evaluations waits there: the stop comes mid-run
  await page.click('#compare-start');
  await hooks.held();
  await page.click('#compare-stop');
  await hooks.release();
  await expect(page.locator('#compare-progress')).toHaveAttribute('data-status', 'stopped', { timeout: 60_000 });
  const d = await debug(page);
  expect(d.compare.finished).toBe(8); // every job resolves, stopped ones with what they found
  await expect(page.locator('#compare-summary tbody tr')).toHaveCount(2);
});
