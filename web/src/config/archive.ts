/**
 * A behaviour archive as a file: what `npm run experiment` writes for every run that maps
 * behaviours (`archives/<preset>-<run>.json`) and what the Atlas view saves and opens. Every
 * elite's genome is stored exactly (base64url of its doubles), so each replays its fitness
 * bit for bit. Read back through a schema, like a shared link.
 */
import * as v from 'valibot';
import { CATALOGUE } from '../generated/catalogue';
import type { Descriptor, Grid, GridAxis } from '../generated/core-types';
import { decodeGenome, encodeGenome } from './base64url';
import type { Expect, Same } from './same-type';
import {
  AlgorithmSchema,
  ConfigSchema,
  finiteIn,
  intIn,
  LIMITS,
  parseWith,
  type AlgorithmChoice,
  type Config,
  type Parsed,
} from './schema';

export const ARCHIVE_FORMAT = 'evomotion-archive';
export const ARCHIVE_VERSION = 1;

/** The descriptors' ids, in the order of a described evaluation (the core's). */
export const DESCRIPTOR_IDS = CATALOGUE.descriptors.map((d) => d.id) as [Descriptor, ...Descriptor[]];

const AxisSchema = v.strictObject({
  descriptor: v.picklist(DESCRIPTOR_IDS, (i) => `unknown descriptor ${JSON.stringify(i.input)}; known: ${DESCRIPTOR_IDS.join(', ')}`),
  min: finiteIn(-1e9, 1e9, 'an axis minimum'),
  max: finiteIn(-1e9, 1e9, 'an axis maximum'),
  bins: intIn(1, CATALOGUE.grid.maxBins, 'the number of bins'),
});

/** A behaviour grid (the core's `Grid`; the core checks min < max and two different descriptors). */
export const GridSchema = v.pipe(
  v.strictObject({ x: AxisSchema, y: AxisSchema }),
  v.check((g) => g.x.min < g.x.max && g.y.min < g.y.max, 'each axis needs min < max'),
  v.check((g) => g.x.descriptor !== g.y.descriptor, 'the two axes need different descriptors'),
);
export type { Grid, GridAxis };
// Checked by tsc: the schema accepts exactly the core's grid.
export type GridSchemaIsTheCoreGrid = Expect<Same<v.InferOutput<typeof GridSchema>, Grid>>;

const EliteSchema = v.strictObject({
  cell: intIn(0, CATALOGUE.grid.maxBins ** 2 - 1, 'a cell'),
  fitness: finiteIn(-1e12, 1e12, 'an elite fitness'),
  foundAt: intIn(1, LIMITS.maxBudget, 'the evaluation that found an elite'),
  descriptors: v.pipe(
    v.array(v.union([v.number(), v.null()])),
    v.length(DESCRIPTOR_IDS.length, `an elite has ${DESCRIPTOR_IDS.length} descriptors`),
  ),
  genome: v.pipe(v.string(), v.regex(/^[A-Za-z0-9_-]+$/, 'a genome is base64url text')),
});

export const ArchiveFileSchema = v.strictObject({
  format: v.literal(ARCHIVE_FORMAT, 'not an EvoMotion archive file'),
  version: v.literal(ARCHIVE_VERSION, (i) => `archive version ${JSON.stringify(i.input)} is not ${ARCHIVE_VERSION}`),
  physicsVersion: intIn(0, LIMITS.maxPhysicsVersion, 'the physics version'),
  title: v.optional(v.string()),
  config: ConfigSchema,
  algorithm: AlgorithmSchema,
  budget: intIn(1, LIMITS.maxBudget, 'the budget (evaluations)'),
  seed: intIn(0, LIMITS.maxSeed, 'the seed'),
  grid: GridSchema,
  coverage: finiteIn(0, 1, 'the coverage'),
  qdScore: finiteIn(0, 1e15, 'the QD-score'),
  elites: v.pipe(v.array(EliteSchema), v.maxLength(CATALOGUE.grid.maxBins ** 2, 'too many elites')),
});

/** An elite as the app holds it. */
export interface ArchiveElite {
  cell: number;
  fitness: number;
  foundAt: number;
  descriptors: Float64Array;
  genome: Float64Array;
}

/** An archive as the app holds it, with the run it came from. */
export interface Archive {
  physicsVersion: number;
  title?: string;
  config: Config;
  algorithm: AlgorithmChoice;
  budget: number;
  seed: number;
  grid: Grid;
  coverage: number;
  qdScore: number;
  /** In cell order. */
  elites: ArchiveElite[];
}

/** The file text of an archive (stable: equal archives give equal bytes). */
export function archiveFileJson(a: Archive): string {
  const file = {
    format: ARCHIVE_FORMAT,
    version: ARCHIVE_VERSION,
    physicsVersion: a.physicsVersion,
    ...(a.title ? { title: a.title } : {}),
    config: a.config,
    algorithm: a.algorithm,
    budget: a.budget,
    seed: a.seed,
    grid: a.grid,
    coverage: a.coverage,
    qdScore: a.qdScore,
    // NaN (an invalid motion's) is written as null; an elite's are always numbers.
    elites: [...a.elites]
      .sort((p, q) => p.cell - q.cell)
      .map((e) => ({
        cell: e.cell,
        fitness: e.fitness,
        foundAt: e.foundAt,
        descriptors: Array.from(e.descriptors, (x) => (Number.isNaN(x) ? null : x)),
        genome: encodeGenome(e.genome),
      })),
  };
  return `${JSON.stringify(file, null, 1)}\n`;
}

/** Reads an archive file; every problem is named (the field, or the elite). */
export function parseArchiveFile(text: string): Parsed<Archive> {
  let json: unknown;
  try {
    json = JSON.parse(text);
  } catch (error) {
    return { ok: false, error: `the archive is not JSON (${(error as Error).message})` };
  }
  const parsed = parseWith(ArchiveFileSchema, json);
  if (!parsed.ok) return parsed;
  const f = parsed.value;
  const cells = f.grid.x.bins * f.grid.y.bins;
  const seen = new Set<number>();
  const elites: ArchiveElite[] = [];
  for (const [i, e] of f.elites.entries()) {
    if (e.cell >= cells) return { ok: false, error: `elite ${i + 1} is in cell ${e.cell}, outside the ${cells}-cell grid` };
    if (seen.has(e.cell)) return { ok: false, error: `cell ${e.cell} holds two elites` };
    seen.add(e.cell);
    let genome: number[];
    try {
      genome = decodeGenome(e.genome, LIMITS.maxGenes);
    } catch (error) {
      return { ok: false, error: `elite ${i + 1}: ${(error as Error).message}` };
    }
    elites.push({
      cell: e.cell,
      fitness: e.fitness,
      foundAt: e.foundAt,
      descriptors: Float64Array.from(e.descriptors, (x) => x ?? Number.NaN),
      genome: Float64Array.from(genome),
    });
  }
  elites.sort((p, q) => p.cell - q.cell);
  const { format: _f, version: _v, elites: _e, ...rest } = f;
  return { ok: true, value: { ...rest, elites } };
}

/** The bins of a cell: `[bin along x, bin along y]`. */
export const binsOf = (grid: Grid, cell: number): [number, number] => [cell % grid.x.bins, Math.floor(cell / grid.x.bins)];

/** The range `[lo, hi)` of bin `b` of an axis. */
export function binRange(axis: GridAxis, b: number): [number, number] {
  const w = (axis.max - axis.min) / axis.bins;
  return [axis.min + b * w, axis.min + (b + 1) * w];
}
