/**
 * The schema and the core's types agree at runtime as well as in tsc (the type checks in
 * web/src/config/schema.ts): what the core writes passes the schema unchanged, and where
 * the core writes every field, the schema's objects have exactly those fields.
 */
import * as pkg from '@core/evomotion_core.js';
import * as v from 'valibot';
import { beforeAll, describe, expect, it } from 'vitest';
import { GridSchema } from '../../web/src/config/archive';
import { canonicalJson } from '../../web/src/config/canonical';
import {
  AlgorithmSchema,
  AlgorithmSpecSchema,
  ConfigSchema,
  FigureSchema,
  FitnessSchema,
  PhysicsSchema,
  RodSchema,
  TermSchema,
} from '../../web/src/config/schema';
import { parseAlgorithmPresets, parseCoreConfig, parseGrid, parsePresets } from '../../web/src/wasm/core-json';
import { loadCoreNode } from '../../web/src/wasm/node';

beforeAll(() => {
  loadCoreNode();
});

/** What `schema` makes of `value`; fails with the schema's message if `value` does not pass. */
function parsed(schema: v.GenericSchema, value: unknown): unknown {
  const result = v.safeParse(schema, value);
  if (!result.success) throw new Error(`${canonicalJson(value).slice(0, 80)}…: ${result.issues[0].message}`);
  return result.output;
}

const expectUnchanged = (schema: v.GenericSchema, value: unknown, what: string): void => {
  expect(canonicalJson(parsed(schema, value)), what).toBe(canonicalJson(value));
};

const fields = (entries: Record<string, unknown>): string[] => Object.keys(entries).sort();
const keysOf = (value: object): string[] => Object.keys(value).sort();

const gridRun = (grid: unknown) =>
  new pkg.SearchRun(
    JSON.stringify({ config: parseCoreConfig(pkg.default_config_json()), algorithm: { preset: 'SPHC-1' }, budget: 10, seed: 1, grid }),
  );

describe("the schema takes the core's JSON as it is", () => {
  it('the default configuration passes unchanged, and the core makes the same configuration of what the schema gives', () => {
    const text = pkg.default_config_json();
    const config = parseCoreConfig(text);
    const out = parsed(ConfigSchema, config);
    expect(out).toEqual(config);
    const core = new pkg.Core(JSON.stringify(out));
    try {
      expect(core.layout_json()).toBe(new pkg.Core(text).layout_json());
      expect(core.describe_fitness()).toBe(new pkg.Core(text).describe_fitness());
    } finally {
      core.free();
    }
  });

  it('every preset figure and fitness, and the default physics, pass unchanged', () => {
    const presets = parsePresets(pkg.presets_json());
    for (const f of presets.figures) expectUnchanged(FigureSchema, f.figure, f.id);
    for (const p of presets.problems) expectUnchanged(FitnessSchema, p.fitness, p.id);
    expectUnchanged(PhysicsSchema, presets.physics, 'physics');
    expectUnchanged(ConfigSchema, presets.defaultConfig, 'defaultConfig');
  });

  it("every algorithm preset's parameters pass unchanged, as a spec and as a run's algorithm", () => {
    for (const a of parseAlgorithmPresets(pkg.algorithm_presets_json())) {
      expectUnchanged(AlgorithmSpecSchema, a.spec, a.name);
      expectUnchanged(AlgorithmSchema, a.spec, a.name);
      expectUnchanged(AlgorithmSchema, { preset: a.name }, a.name);
    }
  });

  it("a run's behaviour grid passes unchanged", () => {
    const grid = { x: { descriptor: 'rotation', min: -2, max: 2, bins: 8 }, y: { descriptor: 'peakHeight', min: 0, max: 3, bins: 5 } };
    const run = gridRun(grid);
    try {
      const written = parseGrid(run.grid_json());
      expect(written).toEqual(grid);
      expectUnchanged(GridSchema, written, 'grid');
    } finally {
      run.free();
    }
  });
});

describe("where the core writes every field, the schema's objects have exactly those fields", () => {
  it('configuration, figure, rod and physics settings', () => {
    const config = parseCoreConfig(pkg.default_config_json());
    expect(fields(ConfigSchema.entries)).toEqual(keysOf(config));
    expect(fields(FigureSchema.entries)).toEqual(keysOf(config.figure));
    for (const rod of config.figure.rods) expect(fields(RodSchema.entries)).toEqual(keysOf(rod));
    expect(fields(PhysicsSchema.entries)).toEqual(keysOf(config.physics ?? {}));
  });

  it('every fitness term kind, with its default parameters', () => {
    const terms = (JSON.parse(pkg.catalogue_json()) as { terms: { term: string }[] }).terms;
    expect(TermSchema.options.map((o) => o.entries.term.literal)).toEqual(terms.map((t) => t.term));
    for (const term of terms) {
      const option = TermSchema.options.find((o) => o.entries.term.literal === term.term)!;
      expect(fields(option.entries), term.term).toEqual(keysOf({ ...term, weight: 1 }));
    }
  });

  it("a grid's axes", () => {
    const run = gridRun(undefined);
    try {
      expect(parseGrid(run.grid_json())).toBeNull();
    } finally {
      run.free();
    }
    const grid = JSON.parse(pkg.catalogue_json()).grid.default as { x: object; y: object };
    expect(fields(GridSchema.pipe[0].entries)).toEqual(keysOf(grid));
    expect(fields(GridSchema.pipe[0].entries.x.entries)).toEqual(keysOf(grid.x));
  });

  it('algorithm parameters: every field a preset writes is one of the schema', () => {
    const schemaFields = fields(AlgorithmSpecSchema.pipe[0].entries);
    for (const a of parseAlgorithmPresets(pkg.algorithm_presets_json())) {
      for (const key of keysOf(a.spec)) expect(schemaFields, `${a.name}.${key}`).toContain(key);
    }
  });
});
