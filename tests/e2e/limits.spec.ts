/**
 * Nothing accepted that then cannot run. The heaviest configurations the core accepts, of
 * every kind — the most steps (the finest step over the longest motion), the most control
 * ticks (a tick every step), the most rods — open from a link in the browser, replay in
 * Watch and evaluate in an Evolve run, with the same fitness as the WASM core in Node. One
 * tick more than the core allows is refused when the link opens, with the reason and the
 * limit, and never reaches Watch or Evolve as a WebAssembly trap.
 */
import { expect, test, type Page } from '@playwright/test';
import { encodeShareUrl, type SharedState } from '../../web/src/config/share';
import { CATALOGUE } from '../../web/src/generated/catalogue';
import { collectErrors, debug, nodeCore, openApp, startRun } from './helpers';

const range = (name: string) => CATALOGUE.physics.ranges.find((r) => r.name === name)!;
const { maxSteps, maxTicks } = CATALOGUE.physics;
const { maxRods } = CATALOGUE.limits;

type Physics = { dt: number; duration: number; controlInterval: number };
type Rod = { a: number; b: number; angle: number; length: number; mass: number; min: number; max: number };

/** The app's current shared state (the default figure and problem). */
const currentState = (page: Page) =>
  page.evaluate(() =>
    (window as unknown as { __evomotionShare: { state(g: boolean): unknown } }).__evomotionShare.state(false),
  ) as Promise<SharedState>;

/** Mr. Star-Man with rods added at node 0 up to the most a figure may have. */
function withMostRods(figure: SharedState['config']['figure']): SharedState['config']['figure'] {
  const rods = [...(figure.rods as Rod[])];
  const base = rods[1]!;
  for (let k = rods.length, j = 0; k < maxRods; k++, j++) {
    rods.push({ ...base, a: 0, b: k + 1, angle: 0.4 + 0.15 * j, length: 0.3, min: -3.1, max: 3.1 });
  }
  return { ...figure, rods } as SharedState['config']['figure'];
}

/** A link to `config` with a random controller, and that controller's fitness in Node. */
function linkTo(state: SharedState, config: SharedState['config'], base: string): { link: string; fitness: number; config: unknown } {
  const core = nodeCore();
  const c = new core.Core(JSON.stringify(config));
  try {
    const genome = Array.from(c.random_genome(5));
    const fitness = c.evaluate(Float64Array.from(genome))[0]!;
    return { link: encodeShareUrl({ ...state, config, genome } as SharedState, base), fitness, config };
  } finally {
    c.free();
  }
}

/** The best fitness of a 1-evaluation SHC run of `config` with seed 0, in Node. */
function oneEvaluation(config: unknown): number {
  const run = new (nodeCore().SearchRun)(JSON.stringify({ config, algorithm: { preset: 'SHC' }, budget: 1, seed: 0 }));
  try {
    run.step(1);
    return run.best_fitness();
  } finally {
    run.free();
  }
}

const dtMin = range('dt').min;
const CASES: { name: string; physics: (p: Physics) => Physics; rods: boolean }[] = [
  {
    // 10 million steps: the finest step over as long a motion as the step cap allows; and
    // with it the most control ticks (a tick every maxSteps / maxTicks steps) and the most rods.
    name: 'the most steps, the longest motion, the most ticks and rods',
    physics: (p) => {
      const dt = Math.max(dtMin, range('duration').max / maxSteps);
      const duration = Math.min(range('duration').max, maxSteps * dt);
      return { ...p, dt, duration, controlInterval: duration / maxTicks };
    },
    rods: true,
  },
  {
    // The fastest control: a tick every step of the finest dt, for as long as the tick cap allows.
    name: 'control every step of the finest dt, the most ticks and rods',
    physics: (p) => ({ ...p, dt: dtMin, controlInterval: dtMin, duration: maxTicks * dtMin }),
    rods: true,
  },
];

for (const c of CASES) {
  test(`the heaviest accepted configuration replays and evaluates in the browser: ${c.name}`, async ({ page, context }) => {
    // Safety nets only: alone it takes about half a minute, on a loaded 2-core machine two.
    test.setTimeout(900_000);
    await openApp(page);
    const state = await currentState(page);
    const physics = c.physics(state.config.physics as Physics);
    const config = { ...state.config, physics, figure: c.rods ? withMostRods(state.config.figure) : state.config.figure };
    const { link, fitness, config: accepted } = linkTo(state, config as SharedState['config'], page.url());

    const fresh = await context.newPage();
    const errors = collectErrors(fresh);
    await fresh.goto(link);
    await expect(fresh.locator('#status')).toHaveAttribute('data-phase', 'ready', { timeout: 30_000 });
    // Watch replays it (on the trace worker: it is far beyond the page's own bound).
    const watch = fresh.locator('#watch');
    await expect(watch).toHaveAttribute('data-state', /^(valid|invalid)$/, { timeout: 600_000 });
    expect(Number(await watch.getAttribute('data-fitness'))).toBe(fitness);

    // Evolve evaluates it in the workers: one SHC evaluation, the same as in Node.
    await fresh.click('#tab-evolve');
    await startRun(fresh, { algorithm: 'SHC', budget: 1, seed: 0 });
    await expect(fresh.locator('#evolve-progress')).toHaveAttribute('data-status', 'done', { timeout: 600_000 });
    const d = await debug(fresh);
    expect(d.evolve!.evaluations).toBe(1);
    expect(d.evolve!.bestFitness).toBe(oneEvaluation(accepted));
    expect(errors).toEqual([]);
    await fresh.close();
  });
}

test('one control tick over the limit is refused when the link opens, with the reason and the limit', async ({ page, context }) => {
  await openApp(page);
  const state = await currentState(page);
  // The "10M steps, control every step": dt 1.2e-5 s over 120 s, a tick every step.
  const physics = { ...(state.config.physics as Physics), dt: 1.2e-5, duration: 120, controlInterval: 1.2e-5 };
  const link = encodeShareUrl({ ...state, config: { ...state.config, physics } } as SharedState, page.url());
  const fresh = await context.newPage();
  await fresh.goto(link);
  await expect(fresh.locator('#status')).toHaveAttribute('data-phase', 'ready', { timeout: 30_000 });
  const notices = fresh.locator('#notices');
  await expect(notices).toContainText('10,000,000 control ticks', { timeout: 30_000 });
  await expect(notices).toContainText(`at most ${maxTicks.toLocaleString('en-US')}`);
  await expect(notices).toContainText('Lengthen the control interval');
  await expect(fresh.locator('body')).not.toContainText(/unreachable/i);
});
