/**
 * Motion export in the app: a study's walk opened from a share link, exported from Watch
 * (and the Gallery) as the user would, and each file read back by a real consumer —
 * lottie-web rendering frames in this Chromium, three.js's BVHLoader, the Khronos
 * glTF-Validator, the sprite sheet's PNG decoded by the browser at the size its frame map
 * names — with joint positions compared to the core's trace computed in Node.
 */
import { readFileSync } from 'node:fs';
import { expect, type Page, test } from '@playwright/test';
// @ts-expect-error gltf-validator ships no types
import * as validator from 'gltf-validator';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { loadSource } from '../../cli/export-source';
import { parseSharedState, SCHEMA_VERSION } from '../../web/src/config/schema';
import { encodeShareUrl } from '../../web/src/config/share';
import { lottieView } from '../../web/src/export/lottie';
import { sampleMotion } from '../../web/src/export/motion';
import { parseTrace, type Trace } from '../../web/src/render/trace';
import { ARTIFACTS, collectErrors, nodeCore, openApp } from './helpers';

const source = loadSource('results/star-man-walk');
const shared = parseSharedState({
  v: SCHEMA_VERSION,
  physicsVersion: source.physicsVersion,
  title: 'walk',
  config: source.config,
  algorithm: { preset: 'SPHC-1' },
  budget: 1000,
  seed: 0,
  genome: Array.from(source.genome),
  fitness: null,
});
if (!shared.ok) throw new Error(shared.error);
const fragment = encodeShareUrl(shared.value, '').slice(encodeShareUrl(shared.value, '').indexOf('#'));

let trace: Trace;
test.beforeAll(() => {
  const c = nodeCore();
  const core = new c.Core(JSON.stringify(source.config));
  trace = parseTrace(core.trace(source.genome));
  core.free();
});

const nodesAt = (t: number): Float64Array => {
  const f = Math.round(t / 0.01);
  expect(Math.abs(trace.frames[f * trace.stride]! - t)).toBeLessThan(1e-9);
  return trace.frames.slice(f * trace.stride + 4, f * trace.stride + 4 + 2 * trace.nodeCount);
};

async function openWalk(page: Page): Promise<void> {
  await openApp(page, `?workers=1${fragment}`);
  await expect(page.locator('#watch')).toHaveAttribute('data-state', 'valid');
  await page.locator('#watch-play').click(); // pause
  await expect(page.locator('#watch')).toHaveAttribute('data-playing', 'false');
}

async function exportFromWatch(page: Page, format: string, rate: string, from: string, to: string): Promise<string[]> {
  const box = page.locator('#watch-export-box');
  if (!(await box.evaluate((d) => (d as HTMLDetailsElement).open))) await box.locator('summary').click();
  const form = page.locator('#watch-motion-export');
  await form.locator('[data-field="format"]').selectOption(format);
  await form.locator('[data-field="rate"]').fill(rate);
  await form.locator('[data-field="from"]').fill(from);
  await form.locator('[data-field="to"]').fill(to);
  const files = format === 'sprites' ? 2 : 1;
  const downloads = Promise.all(
    Array.from({ length: files }, (_, i) =>
      page.waitForEvent('download', { predicate: (d) => (files === 1 ? true : d.suggestedFilename().endsWith(i ? '.json' : '.png')) }),
    ),
  );
  await form.locator('[data-action="export-motion"]').click();
  const paths: string[] = [];
  for (const d of await downloads) {
    const path = `${ARTIFACTS}/export-${d.suggestedFilename()}`;
    await d.saveAs(path);
    paths.push(path);
  }
  await expect(form.getByTestId('export-status')).toContainText('Saved');
  return paths;
}

test('Watch exports Lottie that lottie-web plays with the trace’s joint positions', async ({ page, browser }) => {
  const errors = collectErrors(page);
  await openWalk(page);
  const [path] = await exportFromWatch(page, 'lottie', '25', '0.4', '3');
  const doc = JSON.parse(readFileSync(path!, 'utf8')) as { fr: number; op: number; w: number; h: number; layers: { nm: string }[] };
  expect(doc.fr).toBe(25);
  expect(doc.op).toBe(66);

  // The same sampling in Node gives the view (px per metre and origin) the file was drawn in.
  const m = sampleMotion(trace, source.config.figure, { fps: 25, from: 0.4, to: 3 });
  const view = lottieView(m);
  const other = await (await browser.newContext()).newPage();
  // lottie-web scales the picture to its container; the layers' transforms stay in the composition's pixels.
  const shown = Math.min(1, 1200 / doc.w);
  await other.setContent(`<div id="c" style="width:${doc.w * shown}px;height:${doc.h * shown}px;background:#0f1522"></div>`);
  await other.addScriptTag({ path: 'node_modules/lottie-web/build/player/lottie.min.js' });
  const frames = [0, 1, 17, 33, 50, 65];
  const names = m.rig.names;
  const matrices = (await other.evaluate(
    ({ data, frames, names }) => {
      const lottie = (window as unknown as { lottie: { loadAnimation(o: unknown): { goToAndStop(f: number, isFrame: boolean): void } } })
        .lottie;
      const anim = lottie.loadAnimation({
        container: document.getElementById('c'),
        renderer: 'svg',
        loop: false,
        autoplay: false,
        animationData: data,
      });
      return frames.map((f) => {
        anim.goToAndStop(f, true);
        return names.map((n) => {
          const m = /matrix\(([^)]+)\)/.exec(document.getElementById(n)?.getAttribute('transform') ?? '');
          return m ? m[1]!.split(',').map(Number) : null;
        });
      });
    },
    { data: doc, frames, names },
  )) as (number[] | null)[][];
  let worst = 0;
  frames.forEach((f, i) => {
    const want = nodesAt(0.4 + f / 25);
    matrices[i]!.forEach((mat, r) => {
      expect(mat, `layer ${names[r]} at frame ${f}`).not.toBeNull();
      const [a, b, , , e, fy] = mat!;
      const L = m.rig.length[r]! * view.scale;
      for (const [node, px, py] of [
        [m.rig.base[r]!, e!, fy!],
        [m.rig.tip[r]!, a! * L + e!, b! * L + fy!],
      ] as const) {
        const x = px / view.scale + view.x0;
        const y = view.y1 - py / view.scale;
        worst = Math.max(worst, Math.hypot(x - want[2 * node]!, y - want[2 * node + 1]!));
      }
    });
  });
  console.log(`Lottie in lottie-web: ${frames.length} frames, largest joint error ${worst.toExponential(2)} m`);
  expect(worst).toBeLessThan(1e-6);
  await other.evaluate(() => {
    (window as unknown as { lottie: { goToAndStop(f: number, isFrame: boolean): void } }).lottie.goToAndStop(40, true);
  });
  await other.locator('#c').screenshot({ path: `${ARTIFACTS}/export-lottie-frame.png` });
  expect(errors).toEqual([]);
});

test('Watch shows the strobe and exports it, BVH, glTF and a sprite sheet; bad choices are named', async ({ page }) => {
  const errors = collectErrors(page);
  await openWalk(page);
  await page.locator('#watch-follow').uncheck();
  await page.locator('#watch-scrub').fill('3');
  await page.locator('#watch-strobe').check();
  await expect(page.locator('#watch-canvas')).toHaveAttribute('data-strobe-poses', '31');
  await page.locator('#watch-strobe-every').fill('250');
  await expect(page.locator('#watch-canvas')).toHaveAttribute('data-strobe-poses', '13');
  await page.locator('#watch .watch-canvas-wrap').screenshot({ path: `${ARTIFACTS}/export-watch-strobe.png` });

  const form = page.locator('#watch-motion-export');
  await page.locator('#watch-export-box summary').click();
  const status = form.getByTestId('export-status');
  for (const [rate, from, to, message] of [
    ['0', '0', '2', /frame rate must be a number from 1 to 240/],
    ['30', '3', '1', /ends \(1 s\) before it starts \(3 s\)/],
    ['30', '0', '99', /must end by 5\.00 s/],
    ['', '0', '2', /frame rate must be a number/],
  ] as const) {
    await form.locator('[data-field="rate"]').fill(rate);
    await form.locator('[data-field="from"]').fill(from);
    await form.locator('[data-field="to"]').fill(to);
    await form.locator('[data-action="export-motion"]').click();
    await expect(status).toHaveText(message);
    await expect(status).toHaveAttribute('data-state', 'bad');
  }

  const [svg] = await exportFromWatch(page, 'strobe-svg', '100', '0', '3');
  expect(readFileSync(svg!, 'utf8')).toContain('a pose every 100 ms');
  const [png] = await exportFromWatch(page, 'strobe-png', '200', '0', '5');
  expect(readFileSync(png!).subarray(1, 4).toString()).toBe('PNG');

  const [bvh] = await exportFromWatch(page, 'bvh', '50', '1', '2');
  const { clip } = new BVHLoader().parse(readFileSync(bvh!, 'utf8'));
  expect(clip.tracks.length).toBeGreaterThan(0);
  expect(clip.duration).toBeCloseTo(1, 6);

  const [glb] = await exportFromWatch(page, 'glb', '60', '0', '5');
  const report = await validator.validateBytes(new Uint8Array(readFileSync(glb!)));
  expect(report.issues.numErrors).toBe(0);
  expect(report.issues.numWarnings).toBe(0);

  const [sheet, map] = await exportFromWatch(page, 'sprites', '10', '0', '2');
  const atlas = JSON.parse(readFileSync(map!, 'utf8')) as {
    frames: Record<string, { frame: { x: number; y: number; w: number; h: number } }>;
    meta: { image: string; size: { w: number; h: number } };
  };
  expect(Object.keys(atlas.frames)).toHaveLength(21);
  expect(sheet!.endsWith(atlas.meta.image)).toBe(true);
  const size = await page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    return { w: img.naturalWidth, h: img.naturalHeight };
  }, readFileSync(sheet!).toString('base64'));
  expect(size).toEqual(atlas.meta.size);
  // As a game draws a frame: the frame map's rectangle of the sheet, placed by its pivot on
  // the ground under the centre of mass. Every node of the trace must land on a drawn dot.
  type Frame = { frame: { x: number; y: number; w: number; h: number }; pivot: { x: number; y: number } };
  const meta = (
    atlas.meta as unknown as { evomotion: { pixelsPerMetre: number; frames: { name: string; time: number; com: [number, number] }[] } }
  ).evomotion;
  const probes = meta.frames.flatMap(({ name, time, com }) => {
    const f = (atlas.frames as unknown as Record<string, Frame>)[name]!;
    const want = nodesAt(time);
    return Array.from({ length: trace.nodeCount }, (_, n) => ({
      x: f.frame.x + f.pivot.x * f.frame.w + (want[2 * n]! - com[0]) * meta.pixelsPerMetre,
      y: f.frame.y + f.pivot.y * f.frame.h - want[2 * n + 1]! * meta.pixelsPerMetre,
    })).concat([{ x: f.frame.x + 1, y: f.frame.y + 1 }]);
  });
  const alphas = await page.evaluate(
    async ({ b64, probes }) => {
      const img = new Image();
      img.src = `data:image/png;base64,${b64}`;
      await img.decode();
      const c = document.createElement('canvas');
      c.width = img.naturalWidth;
      c.height = img.naturalHeight;
      const ctx = c.getContext('2d')!;
      ctx.drawImage(img, 0, 0);
      return probes.map((p) => ctx.getImageData(Math.round(p.x), Math.round(p.y), 1, 1).data[3]!);
    },
    { b64: readFileSync(sheet!).toString('base64'), probes },
  );
  const per = trace.nodeCount + 1;
  alphas.forEach((a, i) => {
    if (i % per === trace.nodeCount) expect(a, `cell corner of frame ${Math.floor(i / per)}`).toBe(0);
    else expect(a, `node ${i % per} of frame ${Math.floor(i / per)}`).toBeGreaterThan(200);
  });
  await page.locator('#watch').screenshot({ path: `${ARTIFACTS}/export-watch.png` });
  expect(errors).toEqual([]);
});

test('the Gallery exports a saved controller', async ({ page }) => {
  await openWalk(page);
  await page.locator('#tab-gallery').click();
  const file = {
    format: 'evomotion-gallery',
    version: 1,
    exportedAt: 0,
    entries: [{ id: 'walk-1', kind: 'controller', name: 'Star-Man walk', savedAt: 0, state: shared.value, fitness: null, thumbnail: null }],
  };
  await page
    .getByTestId('gallery-import-file')
    .setInputFiles({ name: 'walk.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(file)) });
  await expect(page.getByTestId('gallery-status')).toContainText('Imported 1 entry');
  const card = page.locator('.em-gal-card[data-kind="controller"]').first();
  await card.locator('[data-action="export-motion-open"]').click();
  const form = card.getByTestId('gallery-export');
  await form.locator('[data-field="format"]').selectOption('bvh');
  await form.locator('[data-field="rate"]').fill('24');
  const [download] = await Promise.all([page.waitForEvent('download'), form.locator('[data-action="export-motion"]').click()]);
  expect(download.suggestedFilename()).toMatch(/\.bvh$/);
  const path = `${ARTIFACTS}/export-gallery.bvh`;
  await download.saveAs(path);
  const text = readFileSync(path, 'utf8');
  expect(text).toContain('Frame Time: 0.041666667');
  expect(text).toMatch(/Frames: 121\n/);
});
