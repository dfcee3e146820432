/**
 * Measures the Compare view's time-left estimate against the time a comparison really
 * took, in headless Chromium on the production build (dist/, served by `vite preview`
 * on PREVIEW_PORT): samples the shown estimate and every job's progress while it runs,
 * then reports the worst error after the first 10 % of the evaluations and writes the
 * recorded progress (for tests/unit/eta.test.ts) to the path given.
 *
 *   PREVIEW_PORT=4791 npx vite preview --port 4791 &
 *   npx tsx scripts/measure-eta.ts <runs> <budget> [recording.json]
 */
import { writeFileSync } from 'node:fs';
import { chromium } from '@playwright/test';

const [runs = '2', budget = '10000', out] = process.argv.slice(2);
const port = process.env.PREVIEW_PORT ?? '4791';
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--headless'] });
const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
await page.goto(`http://127.0.0.1:${port}/`);
await page.locator('#status[data-phase=ready]').waitFor({ timeout: 30_000 });
await page.getByRole('tab', { name: 'Compare' }).click();
await page.locator('#compare-runs').fill(runs);
await page.locator('#compare-budget').fill(budget);
await page.locator('#compare-start').click();
interface Sample {
  at: number;
  eta: string;
  basis: string;
  jobs: { id: string; e: number; b: number; s: string }[];
}
const samples: Sample[] = [];
for (;;) {
  const s = await page.evaluate(() => ({
    at: performance.now(),
    status: document.getElementById('compare-progress')!.dataset.status,
    eta: document.getElementById('compare-eta')!.textContent ?? '',
    basis: document.getElementById('compare-eta-basis')!.textContent ?? '',
    jobs: [...document.querySelectorAll<HTMLElement>('#compare-jobs .job')].map((c) => {
      const m = /: ([\d,]+) \/ ([\d,]+) evaluations/.exec(c.title);
      return {
        id: c.dataset.job!,
        e: Number(m?.[1]?.replace(/,/g, '') ?? 0),
        b: Number(m?.[2]?.replace(/,/g, '') ?? 0),
        s: c.dataset.state ?? '',
      };
    }),
  }));
  if (s.status !== 'running') {
    samples.push({ at: s.at, eta: s.eta, basis: s.basis, jobs: s.jobs });
    break;
  }
  samples.push(s);
  await page.waitForTimeout(200);
}
const end = samples.at(-1)!.at;
const total = samples[0]!.jobs.reduce((n, j) => n + j.b, 0);
const seconds = (t: string): number => {
  const m = /about (?:(\d+) h )?(?:(\d+) min )?([\d.]+) ?(s|min)? left/.exec(t);
  if (!m) return NaN;
  return Number(m[1] ?? 0) * 3600 + Number(m[2] ?? 0) * 60 + (m[4] === 'min' ? Number(m[3]) * 60 : Number(m[3]));
};
let worst = 0;
const rows: string[] = [];
for (const s of samples) {
  const done = s.jobs.reduce((n, j) => n + j.e, 0);
  const actual = (end - s.at) / 1000;
  const eta = seconds(s.eta);
  if (done >= 0.1 * total && actual > 1 && Number.isFinite(eta)) worst = Math.max(worst, Math.abs(eta - actual) / actual);
  rows.push(`${((100 * done) / total).toFixed(1).padStart(5)} %  shown ${s.eta.padEnd(40)} actual ${actual.toFixed(1)} s`);
}
console.log(rows.filter((_, i) => i % Math.max(1, Math.floor(rows.length / 25)) === 0).join('\n'));
console.log(`comparison took ${((end - samples[0]!.at) / 1000).toFixed(1)} s; worst error after 10 %: ${(100 * worst).toFixed(1)} %`);
console.log(samples[Math.floor(samples.length / 2)]!.basis);
if (out) {
  const t0 = samples[0]!.at;
  writeFileSync(
    out,
    JSON.stringify({
      end: Math.round(end - t0),
      kinds: samples[0]!.jobs.map((j) => j.id.replace(/#\d+$/, '')),
      ids: samples[0]!.jobs.map((j) => j.id),
      budget: Number(budget),
      samples: samples.map((s) => [Math.round(s.at - t0), s.jobs.map((j) => (j.s === 'done' || j.s === 'stopped' ? -j.e : j.e))]),
    }),
  );
}
await browser.close();
