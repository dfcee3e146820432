/**
 * Motion export in the app: a study's walk opened from a share link, exported from Watch
 * (and the Gallery) as the user would, and each file read back by a real consumer —
 * lottie-web rendering frames in this Chromium, three.js's BVHLoader, the Khronos
 * glTF-Validator, Phaser loading the sprite sheet as a texture atlas and drawing its frames,
 * the strobe PNG decoded by the browser against resvg's rendering of the strobe SVG — with
 * joint positions compared to the core's trace computed in Node.
 */
import { readFileSync } from 'node:fs';
import { expect, type Page, test } from '@playwright/test';
import { Resvg } from '@resvg/resvg-js';
import type * as PhaserTypes from 'phaser';
// @ts-expect-error gltf-validator ships no types
import * as validator from 'gltf-validator';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { loadSource } from '../../cli/export-source';
import { parseSharedState, SCHEMA_VERSION } from '../../web/src/config/schema';
import { encodeShareUrl } from '../../web/src/config/share';
import { lottieView } from '../../web/src/export/lottie';
import { sampleMotion } from '../../web/src/export/motion';
import { writeSprites } from '../../web/src/export/sprites';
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

test('Watch shows the strobe and exports it, BVH and glTF; bad choices are named', async ({ page }) => {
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
  const svgText = readFileSync(svg!, 'utf8');
  expect(svgText).toContain('a pose every 100 ms');
  const [png] = await exportFromWatch(page, 'strobe-png', '100', '0', '3');
  expect(readFileSync(png!).subarray(1, 4).toString()).toBe('PNG');
  // The PNG is the SVG's picture: decoded by the browser, it matches resvg's rendering of
  // the SVG file (another renderer: antialiasing and glyphs differ a little) and
  // Chromium's own, at the same size.
  const resvg = new Resvg(svgText, { font: { loadSystemFonts: true, defaultFontFamily: 'DejaVu Sans' }, fitTo: { mode: 'original' } })
    .render()
    .asPng();
  const diff = await page.evaluate(
    async ({ png, resvg, svg }) => {
      const pixels = async (src: string): Promise<ImageData> => {
        const img = new Image();
        img.src = src;
        await img.decode();
        const c = document.createElement('canvas');
        c.width = img.naturalWidth;
        c.height = img.naturalHeight;
        const ctx = c.getContext('2d')!;
        ctx.drawImage(img, 0, 0);
        return ctx.getImageData(0, 0, c.width, c.height);
      };
      const a = await pixels(`data:image/png;base64,${png}`);
      const compare = (b: ImageData) => {
        if (b.width !== a.width || b.height !== a.height) return { size: [b.width, b.height], mean: 255, off: 1 };
        let sum = 0;
        let off = 0;
        for (let i = 0; i < a.data.length; i += 4) {
          let worst = 0;
          for (let ch = 0; ch < 4; ch++) {
            const d = Math.abs(a.data[i + ch]! - b.data[i + ch]!);
            sum += d;
            worst = Math.max(worst, d);
          }
          if (worst > 64) off++;
        }
        return { size: [b.width, b.height], mean: sum / a.data.length, off: off / (a.width * a.height) };
      };
      return {
        size: [a.width, a.height],
        resvg: compare(await pixels(`data:image/png;base64,${resvg}`)),
        chromium: compare(await pixels(`data:image/svg+xml;base64,${btoa(unescape(encodeURIComponent(svg)))}`)),
      };
    },
    { png: readFileSync(png!).toString('base64'), resvg: Buffer.from(resvg).toString('base64'), svg: svgText },
  );
  const [w, h] = [Number(/width="(\d+)"/.exec(svgText)![1]), Number(/height="(\d+)"/.exec(svgText)![1])];
  console.log(
    `strobe PNG (${diff.size.join('×')} px) against the SVG rendered by resvg: mean difference ${diff.resvg.mean.toFixed(3)}/255, ` +
      `${(100 * diff.resvg.off).toFixed(3)} % of pixels off by more than 64; by Chromium: ${diff.chromium.mean.toFixed(3)}/255, ${(100 * diff.chromium.off).toFixed(3)} %`,
  );
  expect(diff.size).toEqual([w, h]);
  expect(diff.resvg.size).toEqual([w, h]);
  expect(diff.resvg.mean).toBeLessThan(1.5);
  expect(diff.resvg.off).toBeLessThan(0.01);
  expect(diff.chromium.mean).toBeLessThan(0.5);
  expect(diff.chromium.off).toBeLessThan(0.001);

  const [bvh] = await exportFromWatch(page, 'bvh', '50', '1', '2');
  const { clip } = new BVHLoader().parse(readFileSync(bvh!, 'utf8'));
  expect(clip.tracks.length).toBeGreaterThan(0);
  expect(clip.duration).toBeCloseTo(1, 6);

  const [glb] = await exportFromWatch(page, 'glb', '60', '0', '5');
  const report = await validator.validateBytes(new Uint8Array(readFileSync(glb!)));
  expect(report.issues.numErrors).toBe(0);
  expect(report.issues.numWarnings).toBe(0);

  await page.locator('#watch').screenshot({ path: `${ARTIFACTS}/export-watch.png` });
  expect(errors).toEqual([]);
});

test('Watch’s sprite sheet loads in Phaser as a texture atlas; the frames it draws put the joints where the trace does', async ({
  page,
  browser,
}) => {
  const errors = collectErrors(page);
  await openWalk(page);
  const [sheet, map] = await exportFromWatch(page, 'sprites', '10', '0', '2');
  // What the exporter meant: the same sampling and sheet in Node.
  const m = sampleMotion(trace, source.config.figure, { fps: 10, from: 0, to: 2 });
  const intended = JSON.parse(writeSprites(m, { image: sheet!.slice(`${ARTIFACTS}/export-`.length) }).json) as {
    frames: Record<string, { frame: { x: number; y: number; w: number; h: number }; pivot: { x: number; y: number } }>;
    meta: { image: string; size: { w: number; h: number } };
  };
  const base = intended.meta.image.replace(/\.png$/, '');
  const names = Object.keys(intended.frames);
  expect(names).toHaveLength(21);

  // Phaser in a page of its own, from node_modules, with the two files as a game serves them.
  const other = await (await browser.newContext()).newPage();
  const pageErrors = collectErrors(other);
  const files: Record<string, [string, Buffer]> = {
    '/': ['text/html', Buffer.from('<!doctype html><html><body style="margin:0"></body></html>')],
    '/phaser.min.js': ['text/javascript', readFileSync('node_modules/phaser/dist/phaser.min.js')],
    '/walk.png': ['image/png', readFileSync(sheet!)],
    '/walk.json': ['application/json', readFileSync(map!)],
  };
  await other.route('http://game.test/**', async (route) => {
    const file = files[new URL(route.request().url()).pathname];
    await (file ? route.fulfill({ contentType: file[0], body: file[1] }) : route.fulfill({ status: 404 }));
  });
  await other.goto('http://game.test/');
  await other.addScriptTag({ url: 'http://game.test/phaser.min.js' });
  const cell = Object.values(intended.frames)[0]!.frame;
  // Each frame drawn as a sprite at a place of the test's choosing, in a grid of slots.
  const columns = 7;
  const slot = { w: cell.w + 24, h: cell.h + 24 };
  const places = names.map((_, k) => ({
    x: (k % columns) * slot.w + Math.round(slot.w / 2),
    y: Math.floor(k / columns) * slot.h + cell.h + 4,
  }));
  const read = (await other.evaluate(
    ({ base, fps, count, places, width, height }) =>
      new Promise<unknown>((resolve, reject) => {
        const Phaser = (window as unknown as { Phaser: typeof PhaserTypes }).Phaser;
        const game = new Phaser.Game({
          type: Phaser.CANVAS,
          width,
          height,
          backgroundColor: '#000000',
          banner: false,
          audio: { noAudio: true },
          scale: { mode: Phaser.Scale.NONE },
          scene: {
            preload(this: PhaserTypes.Scene) {
              this.load.on('loaderror', (f: { key: string }) => reject(new Error(`Phaser could not load ${f.key}`)));
              this.load.atlas('walk', 'walk.png', 'walk.json');
            },
            create(this: PhaserTypes.Scene) {
              const texture = this.textures.get('walk');
              const names: string[] = texture.getFrameNames();
              const frames = names.map((n) => {
                const f = texture.get(n);
                return {
                  name: f.name,
                  x: f.cutX,
                  y: f.cutY,
                  w: f.cutWidth,
                  h: f.cutHeight,
                  customPivot: f.customPivot,
                  pivot: [f.pivotX, f.pivotY],
                };
              });
              const anim = this.anims.create({
                key: 'walk',
                frames: this.anims.generateFrameNames('walk', { prefix: `${base}_`, suffix: '.png', start: 0, end: count - 1, zeroPad: 4 }),
                frameRate: fps,
              });
              if (!anim) throw new Error('Phaser made no animation');
              const sprites = anim.frames.map((af, k) => this.add.sprite(places[k]!.x, places[k]!.y, 'walk', af.textureFrame));
              const origins = sprites.map((s) => ({
                frame: s.frame.name,
                origin: [s.originX, s.originY],
              }));
              game.events.once('postrender', () => {
                const ctx = game.canvas.getContext('2d') as CanvasRenderingContext2D;
                const px = ctx.getImageData(0, 0, width, height);
                let bin = '';
                for (let i = 0; i < px.data.length; i += 4) bin += String.fromCharCode(px.data[i]!);
                resolve({
                  source: [texture.source[0]!.width, texture.source[0]!.height],
                  frames,
                  meta: (texture.customData as { meta: unknown }).meta,
                  anim: { frames: anim.frames.map((f) => f.textureFrame), msPerFrame: anim.msPerFrame, duration: anim.duration },
                  origins,
                  red: btoa(bin),
                });
              });
            },
          },
        });
      }),
    { base, fps: 10, count: names.length, places, width: columns * slot.w, height: Math.ceil(names.length / columns) * slot.h },
  )) as {
    source: [number, number];
    frames: { name: string; x: number; y: number; w: number; h: number; customPivot: boolean; pivot: [number, number] }[];
    meta: { size: { w: number; h: number }; evomotion: { pixelsPerMetre: number; fps: number; frames: { name: string; time: number }[] } };
    anim: { frames: string[]; msPerFrame: number; duration: number };
    origins: { frame: string; origin: [number, number] }[];
    red: string;
  };

  // The frames Phaser gives are the ones the exporter meant.
  expect(read.source).toEqual([intended.meta.size.w, intended.meta.size.h]);
  expect(read.frames.map((f) => f.name).sort()).toEqual([...names].sort());
  for (const f of read.frames) {
    const want = intended.frames[f.name]!;
    expect({ x: f.x, y: f.y, w: f.w, h: f.h }, f.name).toEqual(want.frame);
    expect(f.customPivot, f.name).toBe(true);
    expect(f.pivot, f.name).toEqual([want.pivot.x, want.pivot.y]);
  }
  expect(read.anim.frames).toEqual(names);
  expect(read.anim.msPerFrame).toBeCloseTo(100, 9);
  expect(read.origins.map((o) => o.frame)).toEqual(names);
  read.origins.forEach((o) => {
    expect(o.origin).toEqual([intended.frames[o.frame]!.pivot.x, intended.frames[o.frame]!.pivot.y]);
  });
  const meta = read.meta.evomotion;
  expect(meta.pixelsPerMetre).toBe(100);
  expect(meta.fps).toBe(10);
  expect(meta.frames.map((f) => f.name)).toEqual(names);
  meta.frames.forEach((f, k) => {
    expect(f.time).toBeCloseTo(m.times[k]!, 12);
  });

  // The joints as Phaser drew them: each node is a light dot (white, or amber on the
  // ground) on darker rods; its centre is the centroid of red (rods have red ≤ 56), found
  // near where the trace puts it: the sprite's place (its pivot, on the ground under the
  // centre of mass) + (x − com x, −y) · pixels per metre. Nodes closer than 10 px to
  // another node of the same pose are skipped (their dots overlap).
  const red = Buffer.from(read.red, 'base64');
  const width = columns * slot.w;
  const s = meta.pixelsPerMetre;
  let worst = 0;
  let checked = 0;
  let skipped = 0;
  meta.frames.forEach(({ time }, k) => {
    const want = nodesAt(time);
    const f = Math.round(time / 0.01);
    const comX = trace.frames[f * trace.stride + 2]!;
    const pts = Array.from({ length: trace.nodeCount }, (_, n) => [
      places[k]!.x + (want[2 * n]! - comX) * s,
      places[k]!.y - want[2 * n + 1]! * s,
    ]);
    pts.forEach(([x, y], n) => {
      if (pts.some(([u, v], j) => j !== n && Math.hypot(u! - x!, v! - y!) < 10)) {
        skipped++;
        return;
      }
      let sw = 0;
      let sx = 0;
      let sy = 0;
      for (let py = Math.floor(y! - 5); py <= Math.ceil(y! + 5); py++) {
        for (let px = Math.floor(x! - 5); px <= Math.ceil(x! + 5); px++) {
          if (Math.hypot(px + 0.5 - x!, py + 0.5 - y!) > 5) continue;
          const w = Math.min(1, Math.max(0, (red[py * width + px]! - 100) / 148));
          sw += w;
          sx += w * (px + 0.5);
          sy += w * (py + 0.5);
        }
      }
      expect(sw, `frame ${k} node ${n}: no dot near (${x!.toFixed(1)}, ${y!.toFixed(1)})`).toBeGreaterThan(10);
      const err = Math.hypot(sx / sw - x!, sy / sw - y!);
      worst = Math.max(worst, err);
      checked++;
    });
  });
  console.log(
    `sprite sheet in Phaser ${await other.evaluate(() => (window as unknown as { Phaser: { VERSION: string } }).Phaser.VERSION)}: ${read.frames.length} frames, ` +
      `${checked} joints found, largest distance from the trace ${worst.toFixed(3)} px (${((worst / s) * 1000).toFixed(1)} mm at ${s} px/m); ${skipped} skipped (overlapping dots)`,
  );
  expect(checked).toBeGreaterThan((names.length * trace.nodeCount) / 2);
  expect(worst).toBeLessThan(1);
  await other.locator('canvas').screenshot({ path: `${ARTIFACTS}/export-sprites-phaser.png` });
  expect(pageErrors).toEqual([]);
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
