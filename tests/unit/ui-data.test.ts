/** Pure data helpers of the views: curves, formatting, catalogue, controller tables, traces, cameras. */
import { describe, expect, it } from 'vitest';
import { configFor, parseCatalog, parseWhole, runSpecFor, summarizeAlgorithm } from '../../web/src/app/catalog';
import { inBox, rulesOf, sensesUsed, shortSenseName } from '../../web/src/app/controller';
import { appendCurve, curveValues, emptyCurve, sampleGrid, stepPoints } from '../../web/src/app/curve';
import * as fmt from '../../web/src/app/format';
import { presetColor, splitPreset, withAlpha } from '../../web/src/plot/colors';
import { followCamera, followStep, replayScale, toScreen } from '../../web/src/render/camera';
import type { GenomeLayout } from '../../web/src/render/lens';
import { comTrail, contactsOf, frameIndexAt, parseTrace, poseAt, traceExtent, TRACE_HEADER } from '../../web/src/render/trace';

describe('live curves', () => {
  it('append without changing what older snapshots see, and fill gaps with the last value', () => {
    const a = appendCurve(emptyCurve(2), 0, [1, 2]);
    const b = appendCurve(a, 2, [3, 4, 5]); // grows past the capacity
    expect(Array.from(curveValues(a))).toEqual([1, 2]);
    expect(Array.from(curveValues(b))).toEqual([1, 2, 3, 4, 5]);
    const c = appendCurve(b, 7, [9]);
    expect(Array.from(curveValues(c))).toEqual([1, 2, 3, 4, 5, 5, 5, 9]);
    expect(appendCurve(c, 3, [])).toBe(c);
  });

  it('reduce a best-so-far curve to its change points', () => {
    expect(stepPoints([-Infinity, -Infinity, 0.5, 0.5, 0.7, 0.7])).toEqual({ x: [3, 5, 6], y: [0.5, 0.7, 0.7] });
    expect(stepPoints([0.1, 0.2])).toEqual({ x: [1, 2], y: [0.1, 0.2] });
    expect(stepPoints([-Infinity])).toEqual({ x: [], y: [] });
  });

  it('sample a grid usable for linear and log axes', () => {
    const g = sampleGrid(40_000, 200);
    expect(g[0]).toBe(1);
    expect(g.at(-1)).toBe(40_000);
    expect(g.filter((x) => x <= 100).length).toBeGreaterThan(20); // dense at the start (log)
    expect(g.filter((x) => x >= 20_000).length).toBeGreaterThan(40); // and across (linear)
    expect([...g].sort((a, b) => a - b)).toEqual(g);
    expect(new Set(g).size).toBe(g.length);
    expect(sampleGrid(1)).toEqual([1]);
  });
});

describe('formatting', () => {
  it('writes counts, fitness, rates, durations and p-values for people', () => {
    expect(fmt.count(40000)).toBe('40,000');
    expect(fmt.fitness(-Infinity)).toBe('invalid');
    expect(fmt.fitness(0.123456)).toBe('0.1235');
    expect(fmt.fitness(null)).toBe('—');
    expect(fmt.rate(2584.2)).toBe('2,584/s');
    expect(fmt.rate(12.34)).toBe('12.3/s');
    expect(fmt.rate(0)).toBe('—');
    expect(fmt.duration(3.21)).toBe('3.2 s');
    expect(fmt.duration(125)).toBe('2 min 05 s');
    expect(fmt.duration(3 * 3600 + 65)).toBe('3 h 01 min');
    expect(fmt.etaSeconds(100, 400, 50)).toBe(6);
    expect(fmt.etaSeconds(400, 400, 0)).toBe(0);
    expect(Number.isNaN(fmt.etaSeconds(1, 400, 0))).toBe(true);
    expect(fmt.percent(999, 1000)).toBe('99 %');
    expect(fmt.pValue(0.0004)).toBe('< 0.001');
    expect(fmt.pValue(0.0312)).toBe('0.031');
    expect(fmt.pValue(0.41)).toBe('0.41');
    expect(fmt.degrees(-Math.PI / 2)).toBe('−90°');
  });
});

describe('catalogue', () => {
  const presets = JSON.stringify({
    figures: [{ id: 'lamp', name: 'Lamp', figure: { rods: [{}, {}, {}] } }],
    problems: [{ id: 'walk', name: 'Walk', description: 'distance', fitness: { terms: [{ term: 'distance' }] } }],
    physics: { dt: 0.005 },
  });
  const algos = JSON.stringify([
    { name: 'DGA-1', spec: { algorithm: 'dga', demes: 5, population: 40, migrationRate: 0.05, crossoverRate: 0.6, mutationRate: 0.1 } },
  ]);

  it('reads figures, problems and algorithm presets, and builds run specs from a choice', () => {
    const c = parseCatalog(presets, algos);
    expect(c.figures[0]).toMatchObject({ id: 'lamp', name: 'Lamp', rods: 3 });
    expect(c.algorithms[0]!.family).toBe('Distributed GA');
    expect(c.algorithms[0]!.summary).toBe('DGA-1 — Distributed GA, 5 demes × 40, crossover 0.6, mutation 0.1, migration 0.05');
    expect(configFor(c, 'lamp', 'walk')).toEqual({
      figure: { rods: [{}, {}, {}] },
      physics: { dt: 0.005 },
      fitness: { terms: [{ term: 'distance' }] },
    });
    expect(runSpecFor(c, { figure: 'lamp', problem: 'walk', algorithm: 'DGA-1', seed: 4, budget: 99 })).toMatchObject({
      algorithm: { preset: 'DGA-1' },
      seed: 4,
      budget: 99,
    });
    expect(() => configFor(c, 'nope', 'walk')).toThrow(/unknown figure/);
    expect(() => parseCatalog('{}', '[]')).toThrow(/no figures/);
    expect(summarizeAlgorithm('SPHC-1', { algorithm: 'sphc', population: 10, reseedInterval: 100 })).toBe(
      'SPHC-1 — Population hill climbing, population 10, reseed every 100',
    );
  });

  it('parses whole numbers from form fields', () => {
    expect(parseWhole(' 40,000 ', 1, 1e6)).toBe(40000);
    expect(parseWhole('1_000', 1, 1e6)).toBe(1000);
    expect(parseWhole('0', 1, 10)).toBeNull();
    expect(parseWhole('2.5', 0, 10)).toBeNull();
    expect(parseWhole('-3', 0, 10)).toBeNull();
    expect(parseWhole('', 0, 10)).toBeNull();
  });
});

describe('controller table', () => {
  const layout: GenomeLayout = {
    rules: 2,
    senses: 2,
    joints: 1,
    rods: 2,
    jointRods: [1],
    jointLimits: [[-1, 1]],
    ruleLen: 6,
    senseNames: ['angle of rod 1', 'force on node 0'],
  };
  it('reads boxes (clipped, sorted), targets (clipped to the limits) and τ as the core does', () => {
    const genome = [0.8, -0.1, 0.2, 1.1, 5, 0.05, /* rule 2 */ -3, 0.5, 3, 0.6, -0.5, 2];
    const [r1, r2] = rulesOf(layout, genome);
    expect(r1!.boxes).toEqual([
      [0.2, 0.8],
      [-0.1, 1.1],
    ]);
    expect(r1!.dontCare).toEqual([false, true]);
    expect(r1!.targets).toEqual([1]);
    expect(r1!.tau).toBe(0.1);
    expect(r2!.boxes).toEqual([
      [-0.1, 1.1],
      [0.5, 0.6],
    ]);
    expect(r2!.tau).toBe(1);
    expect(sensesUsed(r1!)).toBe(1);
    expect(inBox(r1!, 0, 0.5)).toBe(true);
    expect(inBox(r1!, 0, 0.9)).toBe(false);
    expect(() => rulesOf(layout, [1, 2])).toThrow(/genome has 2 genes/);
    expect(
      ['angle of rod 3', 'force on node 5', 'height of centre of mass', 'vertical speed of centre of mass'].map(shortSenseName),
    ).toEqual(['θ3', 'F5', 'y', 'ẏ']);
  });
});

/** A flat trace of a 1-rod figure (2 nodes; senses: 2 contact forces, height, speed) with 3 frames. */
function flatTrace(valid = true): Float64Array {
  const nodes = 2;
  const senses = 4; // (n − 1) angles + (n + 1) forces + 2, with n = 1 rod
  const stride = 4 + 2 * nodes + senses;
  const header = [nodes, senses, 3, stride, valid ? 1 : 0, valid ? 0 : 2, valid ? 0.75 : -Infinity, 1, 0.75];
  const frame = (t: number, rule: number, x: number): number[] => [t, rule, x, 0.5, x, 0, x, 1, 0.3, 0, 0.5, 0.5];
  return Float64Array.from([...header, ...frame(0, 0, 0), ...frame(0.01, 2, 1), ...frame(0.02, 2, 3)]);
}

describe('replay traces', () => {
  it('parse the core layout and check its sizes', () => {
    const t = parseTrace(flatTrace());
    expect(t).toMatchObject({ nodeCount: 2, senseLen: 4, frameCount: 3, stride: 12, valid: true, fitness: 0.75, terms: [0.75] });
    expect(t.duration).toBe(0.02);
    expect(TRACE_HEADER).toBe(8);
    expect(() => parseTrace(flatTrace().subarray(0, 20))).toThrow(/expected/);
    expect(() => parseTrace(new Float64Array(3))).toThrow(/header/);
    expect(parseTrace(flatTrace(false)).valid).toBe(false);
  });

  it('interpolate positions between frames and take the rule of the frame before', () => {
    const t = parseTrace(flatTrace());
    expect(frameIndexAt(t, -1)).toBe(0);
    expect(frameIndexAt(t, 0.015)).toBe(1);
    expect(frameIndexAt(t, 9)).toBe(2);
    const p = poseAt(t, 0.015)!;
    expect(p.rule).toBe(2);
    expect(p.com[0]).toBeCloseTo(2, 9);
    expect(p.nodes[0]).toBeCloseTo(2, 9);
    expect(p.time).toBe(0.015);
    expect(poseAt(t, 7)!.time).toBe(0.02);
    expect(Array.from(p.senses)).toEqual([0.3, 0, 0.5, 0.5]);
    expect(contactsOf(t, p.senses)).toEqual([true, false]);
  });

  it('give the centre-of-mass trail and the extent of the whole motion', () => {
    const t = parseTrace(flatTrace());
    expect(comTrail(t, 1)).toEqual([0, 0.5, 1, 0.5]);
    expect(comTrail(t, 2, 2)).toEqual([0, 0.5, 3, 0.5]);
    expect(traceExtent(t)).toEqual({ minX: 0, maxX: 3, minY: 0, maxY: 1 });
  });
});

describe('follow camera', () => {
  it('keeps one zoom for the replay, the ground near the bottom, and follows x smoothly', () => {
    const scale = replayScale({ minX: -1, maxX: 1, minY: 0, maxY: 3 }, 800, 400);
    expect(scale).toBeGreaterThan(0);
    const cam = followCamera(5, scale, 800, 400);
    expect(toScreen(cam, 5, 0)[0]).toBeCloseTo(400, 9);
    const [, gy] = toScreen(cam, 0, 0);
    expect(gy).toBeGreaterThan(300);
    expect(gy).toBeLessThan(400);
    const [, top] = toScreen(cam, 0, 3);
    expect(top).toBeGreaterThanOrEqual(0);
    // Half-life: after one half-life, half-way; jumps beyond snapAt snap.
    expect(followStep(0, 1, 0.35, 0.35)).toBeCloseTo(0.5, 9);
    expect(followStep(0, 10, 0.01)).toBe(10);
    expect(followStep(NaN, 2, 0.01)).toBe(2);
    expect(followStep(1, 2, 0)).toBe(1);
  });
});

describe('preset colours', () => {
  it('are stable, shared within a family and distinct across members', () => {
    expect(splitPreset('SPHC-3')).toEqual(['SPHC', 3]);
    expect(splitPreset('CMA-ES')).toEqual(['CMA-ES', 1]);
    expect(presetColor('SPHC-1')).toBe(presetColor('SPHC-1'));
    expect(presetColor('SPHC-1')).not.toBe(presetColor('SPHC-2'));
    expect(presetColor('SPHC-1').split(' ')[0]).toBe(presetColor('SPHC-2').split(' ')[0]);
    expect(presetColor('unknown')).toMatch(/^hsl\(/);
    expect(withAlpha('hsl(1 2% 3%)', 0.5)).toBe('hsl(1 2% 3% / 0.5)');
  });
});
