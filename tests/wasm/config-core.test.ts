/**
 * Configuration and sharing against the real WASM core: the schema and the core agree, the editor's drawing
 * is the core's initial pose, the fitness wording is the core's, links reproduce runs
 * bit for bit, and the core has the last word on what the schema lets through.
 */
import fc from 'fast-check';
import * as v from 'valibot';
import { beforeAll, describe, expect, it, vi } from 'vitest';
import type { Presets } from '../../web/src/generated/core-types';
import { parseAlgorithmPresets, parsePresets } from '../../web/src/wasm/core-json';
import { loadCoreNode } from '../../web/src/wasm/node';
import * as pkg from '@core/evomotion_core.js';
import { checkWithCore, configJson, newSharedState, runSpecJson } from '../../web/src/config/run';
import {
  parseFigure,
  parseFitness,
  AlgorithmSpecSchema,
  parseSharedState,
  PhysicsSchema,
  TermSchema,
  type Figure,
  type SharedState,
} from '../../web/src/config/schema';
import { CATALOGUE } from '../../web/src/generated/catalogue';
import { decodeShareUrl, encodeShareUrl } from '../../web/src/config/share';
import { resolveStartup, saveLastState } from '../../web/src/config/startup';
import { checkFigure } from '../../web/src/editor/check';
import { DEFAULT_PROBLEMS } from '../../web/src/editor/fitness-editor';
import {
  addRod,
  docToFigure,
  figureToDoc,
  moveNode,
  newDoc,
  placeStanding,
  setReference,
  type EditorDoc,
} from '../../web/src/editor/model';
import { describeFitness } from '../../web/src/editor/terms';

// Property tests on the real core: give them room on a busy 2-core machine.
vi.setConfig({ testTimeout: 60_000 });

let presets: Presets;
let version: number;

beforeAll(() => {
  loadCoreNode();
  presets = parsePresets(pkg.presets_json());
  version = pkg.physics_version();
});

const memoryStorage = () => {
  const m = new Map<string, string>();
  return { getItem: (k: string) => m.get(k) ?? null, setItem: (k: string, v: string) => void m.set(k, v) };
};

describe('schema and core agree', () => {
  it('the generated catalogue is what this WASM build exports', () => {
    expect(CATALOGUE).toEqual(JSON.parse(pkg.catalogue_json()));
  });

  it("every term kind of the core, with its default parameters, passes the schema's variant for it", () => {
    for (const term of CATALOGUE.terms) expect(v.safeParse(TermSchema, { ...term, weight: 1 }).success, term.term).toBe(true);
    expect(TermSchema.options.map((o) => o.entries.term.literal)).toEqual(CATALOGUE.terms.map((t) => t.term));
  });

  it("physics ranges: the schema refuses just outside each of the core's ranges, and so does the core", () => {
    for (const r of CATALOGUE.physics.ranges) {
      const outside = r.max * 2 + 1;
      expect(v.safeParse(PhysicsSchema, { [r.name]: outside }).success, r.name).toBe(false);
      expect(v.safeParse(PhysicsSchema, { [r.name]: r.max }).success, r.name).toBe(true);
      const config = { ...(presets.defaultConfig as object), physics: { [r.name]: outside } };
      expect(() => new pkg.Core(JSON.stringify(config)), r.name).toThrow();
    }
  });

  it('every preset figure, problem and algorithm passes the schema, and the default state the core', () => {
    for (const f of presets.figures) expect(parseFigure(f.figure).ok, f.id).toBe(true);
    for (const p of presets.problems) expect(parseFitness(p.fitness).ok, p.id).toBe(true);
    const algos = parseAlgorithmPresets(pkg.algorithm_presets_json());
    for (const a of algos) {
      const s = newSharedState(presets.defaultConfig, version, { algorithm: { preset: a.name } });
      expect(checkWithCore(s, pkg).ok, a.name).toBe(true);
      const explicit = parseSharedState({ ...s, algorithm: a.spec });
      expect(explicit.ok, `${a.name} as explicit parameters`).toBe(true);
    }
  });

  it('every ablation of the core, at every value, on every preset that takes it, passes the schema and the core; a misplaced one is refused by the core', () => {
    const algos = parseAlgorithmPresets(pkg.algorithm_presets_json());
    const schemaFields = Object.keys(AlgorithmSpecSchema.pipe[0].entries);
    for (const a of CATALOGUE.ablations) {
      expect(schemaFields, a.name).toContain(a.name);
      for (const preset of algos) {
        for (const text of a.values) {
          const value = text === 'true' || text === 'false' ? text === 'true' : Number.isNaN(Number(text)) ? text : Number(text);
          const s = newSharedState(presets.defaultConfig, version, { algorithm: { ...preset.spec, [a.name]: value } as never });
          const parsed = parseSharedState(s);
          expect(parsed.ok, `${preset.name} ${a.name}=${text}`).toBe(true);
          const takes = (a.algorithms as readonly string[]).includes(String(preset.spec.algorithm));
          const checked = checkWithCore(s, pkg);
          expect(checked.ok, `${preset.name} ${a.name}=${text}: ${checked.ok ? '' : checked.error}`).toBe(takes);
        }
      }
    }
  });

  it("the fitness editor's five problems are the core's", () => {
    expect(DEFAULT_PROBLEMS.map((p) => p.id)).toEqual(presets.problems.map((p) => p.id));
    for (const p of presets.problems) {
      const mine = DEFAULT_PROBLEMS.find((d) => d.id === p.id)!;
      expect(mine.fitness).toEqual(p.fitness);
    }
  });

  it('the fitness in words is worded as the core words it', () => {
    const figure = presets.figures[0]!.figure;
    const samples = [
      ...presets.problems.map((p) => p.fitness),
      {
        terms: [
          { term: 'distance', weight: 2.5, direction: -1 },
          { term: 'effort', weight: -0.01 },
          { term: 'airtime', weight: 0.25 },
        ],
      },
      {
        terms: [
          { term: 'rotation', weight: 1, direction: -1, uprightOnly: false },
          { term: 'meanSpeed', weight: 3 },
        ],
      },
    ];
    for (const fitness of samples) {
      const parsed = parseFitness(fitness);
      expect(parsed.ok).toBe(true);
      if (!parsed.ok) continue;
      const core = new pkg.Core(JSON.stringify({ figure, fitness }));
      expect(describeFitness(parsed.value)).toBe(core.describe_fitness());
      core.free();
    }
  });

  it('the core refuses what only it can know, with its message', () => {
    const s = newSharedState(presets.defaultConfig, version);
    const cyclic = structuredClone(s);
    cyclic.config.figure.rods[2] = { ...cyclic.config.figure.rods[2]!, a: 1, b: 2 };
    cyclic.config.figure.rods[1] = { ...cyclic.config.figure.rods[1]!, a: 0, b: 2 };
    cyclic.config.figure.rods[3] = { ...cyclic.config.figure.rods[3]!, a: 0, b: 1 };
    expect(parseSharedState(cyclic).ok).toBe(true); // the schema cannot see a loop
    const r = checkWithCore(cyclic, pkg);
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.error).toMatch(/loop|connected/);
    const badPreset = { ...s, algorithm: { preset: 'SPHC-9' } };
    const r2 = checkWithCore(badPreset, pkg);
    expect(!r2.ok && r2.error).toMatch(/unknown algorithm preset 'SPHC-9'/);
    const wrongGenome = { ...s, genome: [0.5, 0.5] };
    const r3 = checkWithCore(wrongGenome, pkg);
    expect(!r3.ok && r3.error).toMatch(/2 genes.*needs 290/);
  });

  it('no state the schema accepts makes the core throw anything but a clear refusal', () => {
    const base = newSharedState(presets.defaultConfig, version);
    const rod = fc.record({
      a: fc.integer({ min: 0, max: 6 }),
      b: fc.integer({ min: 0, max: 6 }),
      length: fc.double({ min: 0.01, max: 3, noNaN: true }),
      mass: fc.double({ min: 0.01, max: 5, noNaN: true }),
      angle: fc.double({ min: -7, max: 7, noNaN: true }),
      min: fc.double({ min: -4, max: 0, noNaN: true }),
      max: fc.double({ min: 0, max: 4, noNaN: true }),
    });
    fc.assert(
      fc.property(fc.array(rod, { minLength: 1, maxLength: 6 }), fc.nat({ max: 5 }), (rods, reference) => {
        const s = {
          ...base,
          config: { ...base.config, figure: { name: 'fuzz', rods, reference: Math.min(reference, rods.length - 1), noTouch: [] } },
        };
        const parsed = parseSharedState(s);
        if (!parsed.ok) return;
        const r = checkWithCore(parsed.value, pkg);
        expect(typeof r.ok).toBe('boolean');
        if (!r.ok) expect(r.error.length).toBeGreaterThan(5);
      }),
      { numRuns: 300, seed: 11 },
    );
  });
});

describe('the drawn pose is the initial pose', () => {
  const coreNodes = (figure: Figure): number[] => {
    const c = new pkg.Core(JSON.stringify({ figure, fitness: { terms: [{ term: 'maxHeight', weight: 1 }] } }));
    const nodes = Array.from(c.initial_nodes());
    c.free();
    return nodes;
  };

  it('for every preset, as the editor draws it', () => {
    for (const p of presets.figures) {
      const parsed = parseFigure(p.figure);
      if (!parsed.ok) throw new Error(parsed.error);
      const doc = figureToDoc(parsed.value);
      const nodes = coreNodes(parsed.value);
      doc.nodes.forEach((q, i) => {
        expect(Math.abs(q.x - nodes[2 * i]!)).toBeLessThan(1e-9);
        expect(Math.abs(q.y - nodes[2 * i + 1]!)).toBeLessThan(1e-9);
      });
      expect(docToFigure(doc, parsed.value)).toEqual({ ...parsed.value, noTouch: parsed.value.noTouch ?? [] });
    }
  });

  it('for random drawings: the core places the drawn nodes where they were drawn', () => {
    fc.assert(
      fc.property(
        fc.array(fc.tuple(fc.nat(), fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true })), {
          minLength: 1,
          maxLength: 12,
        }),
        fc.nat(),
        (steps, refSeed) => {
          let doc: EditorDoc = newDoc('random');
          for (const [from, dx, dy] of steps) {
            const k = from % doc.nodes.length;
            const p = doc.nodes[k]!;
            if (Math.hypot(dx, dy) < 0.1) continue;
            doc = addRod(doc, k, { x: p.x + dx, y: p.y + dy });
          }
          doc = placeStanding(setReference(doc, refSeed % doc.rods.length));
          const figure = docToFigure(doc);
          const check = checkFigure(doc, figure, (j) => pkg.validate_figure(j));
          expect(check.ok, JSON.stringify(check.errors)).toBe(true);
          const nodes = coreNodes(figure);
          doc.nodes.forEach((q, i) => {
            expect(Math.abs(q.x - nodes[2 * i]!)).toBeLessThan(1e-6);
            expect(Math.abs(q.y - nodes[2 * i + 1]!)).toBeLessThan(1e-6);
          });
        },
      ),
      { numRuns: 150, seed: 5 },
    );
  });

  it("the editor's messages are the core's where both can judge", () => {
    const star = parseFigure(presets.figures[0]!.figure);
    if (!star.ok) throw new Error(star.error);
    let doc = figureToDoc(star.value);
    doc = addRod(doc, 2, 3); // arm tip to arm tip: a loop
    const figure = docToFigure(doc);
    const mine = checkFigure(doc, figure);
    const core = JSON.parse(
      pkg.validate_figure(JSON.stringify({ ...figure, rods: figure.rods.map((r) => ({ ...r, min: -Math.PI, max: Math.PI })) })),
    ) as { errors: { kind: string; rod: number; message: string }[] };
    expect(mine.errors[0]).toMatchObject({ kind: 'cycle', rod: 5 });
    expect(core.errors[0]!.message).toBe(mine.errors[0]!.message);
    // Dragging the arm beyond its joint limit: the core names the rod.
    let d2 = figureToDoc((parseFigure(presets.figures[0]!.figure) as { value: Figure }).value);
    d2 = moveNode(d2, 2, { x: d2.nodes[0]!.x + 0.5, y: d2.nodes[0]!.y - 0.3 });
    const c2 = checkFigure(d2, docToFigure(d2), (j) => pkg.validate_figure(j));
    expect(c2.ok).toBe(false);
    expect(c2.errors[0]).toMatchObject({ kind: 'angle', rod: 1 });
  });
});

describe('links reproduce runs bit for bit', () => {
  function run(state: SharedState): { curve: Float64Array; best: number; genome: Float64Array } {
    const r = new pkg.SearchRun(runSpecJson(state));
    r.step(1_000_000);
    const out = { curve: Float64Array.from(r.curve_from(0)), best: r.best_fitness(), genome: Float64Array.from(r.best_genome()) };
    r.free();
    return out;
  }

  it('the run restored from a link has the same curve, best genome and fitness', () => {
    const s = newSharedState(presets.defaultConfig, version, { algorithm: { preset: 'SSGA-1' }, budget: 250, seed: 3 });
    const first = run(s);
    const linked = encodeShareUrl({ ...s, genome: Array.from(first.genome), fitness: first.best }, 'https://example.org/');
    const back = decodeShareUrl(linked);
    expect(back.ok).toBe(true);
    if (!back.ok) return;
    expect(checkWithCore(back.value, pkg).ok).toBe(true);
    const again = run(back.value);
    expect(Array.from(again.curve)).toEqual(Array.from(first.curve));
    expect(Object.is(again.best, first.best)).toBe(true);
    // The shared genome itself scores exactly the recorded fitness.
    const core = new pkg.Core(configJson(back.value));
    expect(core.evaluate(Float64Array.from(back.value.genome!))[0]).toBe(back.value.fitness);
    core.free();
  });

  it('a bad link falls back to the last state, with a message; the physics version is noticed', () => {
    const storage = memoryStorage();
    const last = newSharedState(presets.defaultConfig, version, { seed: 42 });
    expect(saveLastState(storage, last)).toBe(true);
    const bad = resolveStartup('https://example.org/#share=v1.garbage!!', storage, pkg);
    expect(bad.source).toBe('last');
    expect(bad.state?.seed).toBe(42);
    expect(bad.notices[0]!.level).toBe('error');
    expect(bad.notices[0]!.text).toMatch(/damaged.*last state instead/);
    const old = resolveStartup(encodeShareUrl({ ...last, physicsVersion: version + 1 }, 'https://example.org/'), storage, pkg);
    expect(old.source).toBe('link');
    expect(old.notices.map((n) => n.level)).toEqual(['warning', 'info']);
    const cyc = structuredClone(last);
    cyc.config.figure.rods[4] = { ...cyc.config.figure.rods[4]!, a: 1, b: 2 };
    const refused = resolveStartup(encodeShareUrl(cyc, 'https://example.org/'), memoryStorage(), pkg);
    expect(refused.source).toBe('default');
    expect(refused.notices[0]!.text).toMatch(/^The link is invalid: figure: .*default configuration instead\.$/);
    expect(resolveStartup('https://example.org/', storage, pkg)).toEqual({ state: last, source: 'last', notices: [] });
  });
});
