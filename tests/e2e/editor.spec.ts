/**
 * The editor in headless Chromium: build a figure by mouse in the Editor tab, evolve it
 * briefly, copy the link, open it in a fresh page and get the same fitness; undo/redo
 * and live validation; bad links.
 */
import { mkdirSync } from 'node:fs';
import { expect, test, type Page } from '@playwright/test';
import { SCHEMA_VERSION } from '../../web/src/config/schema';
import { drag, lastStateSaved, nodeAt } from './helpers';

const ARTIFACTS = 'test-artifacts';
mkdirSync(ARTIFACTS, { recursive: true });

async function ready(page: Page, url = './'): Promise<void> {
  await page.goto(url);
  await expect(page.locator('#status')).toHaveAttribute('data-phase', 'ready', { timeout: 30_000 });
}

/** Draws a 4-rod "tripod": a vertical reference rod, then three rods from its top, by mouse. */
async function drawTripod(page: Page): Promise<void> {
  await page.getByRole('tab', { name: 'Editor' }).click();
  const canvas = page.getByTestId('rod-canvas');
  await expect(canvas).toBeVisible();
  await page.locator('[data-action=new]').click();
  await expect(canvas).toHaveAttribute('data-rods', '1');
  await page.locator('[data-tool=add]').click();
  const top = await nodeAt(page, 1);
  await drag(page, top, { x: top.x - 90, y: top.y + 40 });
  await expect(canvas).toHaveAttribute('data-rods', '2');
  const top2 = await nodeAt(page, 1);
  await drag(page, top2, { x: top2.x + 90, y: top2.y + 40 });
  const top3 = await nodeAt(page, 1);
  await drag(page, top3, { x: top3.x + 10, y: top3.y - 70 });
  await expect(canvas).toHaveAttribute('data-rods', '4');
  await expect(canvas).toHaveAttribute('data-valid', 'true');
}

test('build a figure by mouse, evolve it, share the link, and the fresh page gets the same fitness', async ({ browser }) => {
  const context = await browser.newContext({ permissions: ['clipboard-read', 'clipboard-write'] });
  const page = await context.newPage();
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await ready(page);
  await drawTripod(page);

  // Name it, mark the head (node 4) as must-not-touch, make a leg heavier.
  await page.getByLabel('Figure name').fill('Tripod');
  await page.getByLabel('Figure name').press('Enter');
  const head = await nodeAt(page, 4);
  await page.locator('[data-tool=move]').click();
  await page.mouse.click(head.x, head.y);
  await page.locator('[data-field=no-touch]').check();
  await expect(page.getByTestId('figure-verdict')).toContainText('A valid tree: 4 rods, 5 nodes');
  await expect(page.getByTestId('layout-note')).toContainText('10 rules × 24 genes = 240 genes (3 joint angles, 10 senses)');
  await expect(page.getByTestId('layout-change')).toContainText("the controller's genome layout was rebuilt");
  await page.screenshot({ path: `${ARTIFACTS}/editor-tripod.png`, fullPage: true });

  // A fitness of our own: height plus half the airtime.
  await page.getByLabel('Term to add').selectOption('airtime');
  await page.getByRole('button', { name: 'Add term' }).click();
  await page.getByLabel('Weight of term 2').fill('0.5');
  await expect(page.getByTestId('fitness-words')).toHaveText('1 × highest clearance of the lowest node (m) + 0.5 × time in the air (s)');

  // The Evolve form now uses the drawn figure and the composed fitness; evolve briefly.
  await page.getByRole('tab', { name: 'Evolve' }).click();
  await expect(page.locator('#evolve-figure')).toHaveValue('custom-figure');
  await expect(page.locator('#evolve-problem')).toHaveValue('custom-fitness');
  await page.locator('#evolve-budget').fill('300');
  await page.locator('#evolve-seed').fill('5');
  await page.locator('#evolve-start').click();
  await expect(page.locator('#evolve-progress')).toHaveAttribute('data-status', 'done', { timeout: 60_000 });
  await expect(page.getByTestId('share-box')).toHaveAttribute('data-ready', 'true');
  await page.getByRole('button', { name: 'Copy link' }).click();
  await expect(page.getByTestId('share-note')).toHaveText('Link copied to the clipboard.');
  const link = await page.evaluate(() => navigator.clipboard.readText());
  expect(link).toBe(await page.getByTestId('share-url').inputValue());
  expect(link).toMatch(new RegExp(`#share=v${SCHEMA_VERSION}\\.[A-Za-z0-9_-]+$`));
  const shared = await page.evaluate(() =>
    (window as unknown as { __evomotionShare: { state(): { genome: number[]; fitness: number } } }).__evomotionShare.state(),
  );
  expect(shared.genome).toHaveLength(240);
  const bestText = await page.locator('#evolve-best').textContent();
  await page.screenshot({ path: `${ARTIFACTS}/share-evolved.png`, fullPage: true });

  // A fresh page (new context: no storage) opens the link: same figure, same fitness.
  const fresh = await (await browser.newContext()).newPage();
  fresh.on('pageerror', (e) => errors.push(e.message));
  await ready(fresh, link);
  await expect(fresh.locator('body')).toHaveAttribute('data-link-status', 'opened');
  await expect(fresh.locator('body')).toHaveAttribute('data-shared-fitness', String(shared.fitness), { timeout: 60_000 });
  await expect(fresh.locator('.notice').filter({ hasText: 'exactly as when it was shared' })).toBeVisible();
  await expect(fresh.getByRole('tab', { name: 'Watch' })).toHaveAttribute('aria-selected', 'true');
  await expect(fresh.locator('#watch-fitness')).toContainText(shared.fitness.toFixed(4));
  await fresh.screenshot({ path: `${ARTIFACTS}/share-opened.png`, fullPage: true });

  // Everything restored: the form, and re-running the search gives the same best fitness, bit for bit.
  await fresh.getByRole('tab', { name: 'Evolve' }).click();
  await expect(fresh.locator('#evolve-figure')).toHaveValue('custom-figure');
  await expect(fresh.locator('#evolve-figure option:checked')).toHaveText('Tripod (edited) (4 rods)');
  await expect(fresh.locator('#evolve-seed')).toHaveValue('5');
  await expect(fresh.locator('#evolve-budget')).toHaveValue('300');
  await fresh.locator('#evolve-start').click();
  await expect(fresh.locator('#evolve-progress')).toHaveAttribute('data-status', 'done', { timeout: 60_000 });
  await expect(fresh.locator('#evolve-best')).toHaveText(bestText!);
  const again = await fresh.evaluate(() =>
    (window as unknown as { __evomotionShare: { state(): { genome: number[]; fitness: number } } }).__evomotionShare.state(),
  );
  expect(again.fitness).toBe(shared.fitness);
  expect(again.genome).toEqual(shared.genome);
  await fresh.getByRole('tab', { name: 'Editor' }).click();
  await expect(fresh.getByTestId('rod-canvas')).toHaveAttribute('data-rods', '4');
  await expect(fresh.getByLabel('Figure name')).toHaveValue('Tripod');
  expect(errors).toEqual([]);
});

test('live validation points at the offending rod; undo and redo', async ({ page }) => {
  await ready(page);
  await drawTripod(page);
  const canvas = page.getByTestId('rod-canvas');
  // Join the tips of the two side rods: a loop, reported on the new rod.
  await drag(page, await nodeAt(page, 2), await nodeAt(page, 3));
  await expect(canvas).toHaveAttribute('data-rods', '5');
  await expect(canvas).toHaveAttribute('data-valid', 'false');
  const problem = page.getByTestId('figure-problems').locator('.em-problem').first();
  await expect(problem).toHaveText('Rod 4 closes a loop: nodes 2 and 3 are already connected. Figures must be trees.');
  await expect(problem).toHaveAttribute('data-rod', '4');
  await problem.click();
  await expect(page.locator('.em-props h3')).toContainText('Rod 4');
  await page.screenshot({ path: `${ARTIFACTS}/editor-cycle.png`, fullPage: true });
  // The Evolve form keeps the last valid figure.
  expect(await page.locator('#evolve-figure option:checked').textContent()).toContain('(4 rods)');

  await page.getByRole('button', { name: 'Undo', exact: true }).click();
  await expect(canvas).toHaveAttribute('data-rods', '4');
  await expect(canvas).toHaveAttribute('data-valid', 'true');
  await page.getByRole('button', { name: 'Redo', exact: true }).click();
  await expect(canvas).toHaveAttribute('data-valid', 'false');
  await canvas.focus();
  await page.keyboard.press('Control+z');
  await expect(canvas).toHaveAttribute('data-valid', 'true');

  // Delete the middle of a chain: the loose rod is named.
  await page.locator('[data-tool=add]').click();
  const tip = await nodeAt(page, 2);
  await drag(page, tip, { x: tip.x - 60, y: tip.y + 10 });
  await expect(canvas).toHaveAttribute('data-rods', '5');
  await page.locator('[data-tool=delete]').click();
  const a = await nodeAt(page, 1);
  const b = await nodeAt(page, 2);
  await page.mouse.click((a.x + b.x) / 2, (a.y + b.y) / 2);
  await expect(canvas).toHaveAttribute('data-rods', '4');
  await expect(page.getByTestId('figure-problems')).toContainText('is not connected to the reference rod 0');

  // Clicking a listed problem selects its rod and keeps the keyboard in the editor: undo works.
  await page.getByTestId('figure-problems').getByRole('button').first().click();
  await page.keyboard.press('Control+z');
  await expect(canvas).toHaveAttribute('data-rods', '5');

  // Set a rod's length and mass by number; an impossible value is refused with a message.
  await page.locator('[data-tool=move]').click();
  const r0a = await nodeAt(page, 0);
  const r0b = await nodeAt(page, 1);
  await page.mouse.click((r0a.x + r0b.x) / 2, (r0a.y + r0b.y) / 2);
  await expect(page.locator('.em-props h3')).toContainText('Rod 0');
  await page.locator('[data-field=length]').fill('0.9');
  await page.locator('[data-field=length]').press('Enter');
  await page.locator('[data-field=mass]').fill('-2');
  await page.locator('[data-field=mass]').press('Enter');
  await expect(page.getByTestId('figure-verdict')).toContainText('A mass is 0.01–1000 kg');
  // The refused value is shown as refused, next to what the rod keeps.
  await expect(page.locator('[data-field=mass]')).toHaveAttribute('aria-invalid', 'true');
  await expect(page.locator('.em-field-error').filter({ hasText: 'Refused' })).toContainText('It stays');
  await page.locator('[data-field=mass]').fill('2.5');
  await page.locator('[data-field=mass]').press('Enter');
  const fig = await page.evaluate(() =>
    (
      window as unknown as { __evomotionShare: { editor: { getFigure(): { rods: { length: number; mass: number }[] } } } }
    ).__evomotionShare.editor.getFigure(),
  );
  expect(fig.rods[0]).toMatchObject({ length: 0.9, mass: 2.5 });
});

test('bad links give a clear message, keep the last state, and never run their content', async ({ browser }) => {
  const context = await browser.newContext();
  const page = await context.newPage();
  await ready(page);
  // A last state: seed 77 in the form (saved to localStorage).
  await page.locator('#evolve-seed').fill('77');
  await page.locator('#evolve-seed').blur();
  await lastStateSaved(page);
  const link = await page.getByTestId('share-url').inputValue();

  const hostileName = '<img src=x onerror="window.__pwned=1">';
  const cases: { url: string; message: RegExp }[] = [
    { url: link.slice(0, link.length - 25), message: /damaged|incomplete/ },
    { url: `./#share=v${SCHEMA_VERSION}.${'A'.repeat(40_000)}`, message: /too long/ },
    { url: './#share=v7.abc', message: /newer EvoMotion/ },
    { url: `./#share=v${SCHEMA_VERSION}.<script>alert(1)</script>`, message: /damaged/ },
  ];
  // A well-formed link whose figure name is markup, built in the page with the app's own encoder rules.
  const hostile = await page.evaluate(
    async ({ name, version }) => {
      const state = (
        window as unknown as { __evomotionShare: { state(g: boolean): { config: { figure: { name: string } } } } }
      ).__evomotionShare.state(false);
      state.config.figure.name = name;
      const json = new TextEncoder().encode(JSON.stringify(state));
      const cs = new CompressionStream('deflate-raw');
      const out = new Uint8Array(await new Response(new Blob([json]).stream().pipeThrough(cs)).arrayBuffer());
      let bin = '';
      out.forEach((b) => {
        bin += String.fromCharCode(b);
      });
      return `./#share=v${version}.${btoa(bin).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '')}`;
    },
    { name: hostileName, version: SCHEMA_VERSION },
  );
  cases.push({ url: hostile, message: /figure name contains markup/ });

  for (const c of cases) {
    const p = await context.newPage(); // same storage: the last state is there
    const errors: string[] = [];
    p.on('pageerror', (e) => errors.push(e.message));
    p.on('dialog', (d) => {
      errors.push(`dialog: ${d.message()}`);
      void d.dismiss();
    });
    await ready(p, c.url);
    await expect(p.locator('body')).toHaveAttribute('data-link-status', 'refused');
    const notice = p.locator('.notice.error').first();
    await expect(notice).toContainText(c.message);
    await expect(notice).toContainText('You are seeing your last state instead.');
    await expect(p.locator('#evolve-seed')).toHaveValue('77');
    expect(await p.evaluate(() => (window as unknown as { __pwned?: number }).__pwned)).toBeUndefined();
    expect(await p.locator('img[src="x"]').count()).toBe(0);
    expect(errors).toEqual([]);
    if (c === cases[cases.length - 1]) await p.screenshot({ path: `${ARTIFACTS}/bad-link.png`, fullPage: true });
    await p.close();
  }
});

test('zoom and pan with the wheel, a background drag, a two-finger pinch and keys; 0 fits again', async ({ page }) => {
  await ready(page);
  await page.getByRole('tab', { name: 'Editor' }).click();
  const canvas = page.getByTestId('rod-canvas');
  await expect(canvas).toBeVisible();
  const span = async () => {
    const [a, b] = [await nodeAt(page, 0), await nodeAt(page, 1)];
    return Math.hypot(b.x - a.x, b.y - a.y);
  };
  const fitted = await span();
  const anchor = await nodeAt(page, 0);

  // The wheel zooms about the pointer: the node under it stays put.
  await page.mouse.move(anchor.x, anchor.y);
  await page.mouse.wheel(0, -200);
  await expect.poll(span).toBeGreaterThan(fitted * 1.4);
  const still = await nodeAt(page, 0);
  expect(Math.hypot(still.x - anchor.x, still.y - anchor.y)).toBeLessThan(1);

  // Dragging the background pans; nothing is selected or moved.
  const box = (await canvas.boundingBox())!;
  const empty = { x: box.x + 12, y: box.y + 12 };
  const before = await nodeAt(page, 0);
  await drag(page, empty, { x: empty.x + 60, y: empty.y + 30 });
  const after = await nodeAt(page, 0);
  expect(after.x - before.x).toBeCloseTo(60, 0);
  expect(after.y - before.y).toBeCloseTo(30, 0);
  await expect(canvas).toHaveAttribute('data-rods', '5');

  // Keys on the focused canvas: − zooms out, arrows pan, 0 fits the figure again.
  await canvas.focus();
  const zoomed = await span();
  await page.keyboard.press('-');
  await expect.poll(span).toBeLessThan(zoomed * 0.9);
  const left = await nodeAt(page, 0);
  await page.keyboard.press('ArrowLeft');
  expect((await nodeAt(page, 0)).x).toBeGreaterThan(left.x + 20);
  await page.keyboard.press('0');
  await expect.poll(span).toBeCloseTo(fitted, 3);

  // Two fingers spreading apart zoom in (touch through the DevTools protocol).
  const cdp = await page.context().newCDPSession(page);
  const mid = { x: box.x + box.width / 2, y: box.y + box.height / 2 };
  const touch = (type: 'touchStart' | 'touchMove' | 'touchEnd', d: number) =>
    cdp.send('Input.dispatchTouchEvent', {
      type,
      touchPoints:
        type === 'touchEnd'
          ? []
          : [
              { x: mid.x - d, y: mid.y, id: 1 },
              { x: mid.x + d, y: mid.y, id: 2 },
            ],
    });
  await touch('touchStart', 40);
  for (const d of [50, 60, 70, 80]) await touch('touchMove', d);
  await touch('touchEnd', 80);
  await expect.poll(span).toBeGreaterThan(fitted * 1.5);
});
