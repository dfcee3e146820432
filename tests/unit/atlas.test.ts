/** The Atlas view's pure parts: its reducer, the archive file format and the map renderer. */
import { describe, expect, it } from 'vitest';
import { fitnessRange, initialAtlas, topElites, updateAtlas, type AtlasState } from '../../web/src/app/atlas';
import type { JobResult } from '../../web/src/app/jobs';
import {
  archiveFileJson,
  binRange,
  binsOf,
  parseArchiveFile,
  type Archive,
  type ArchiveElite,
  type Grid,
} from '../../web/src/config/archive';
import { encodeGenome } from '../../web/src/config/base64url';
import { rampColor, renderAtlasSvg } from '../../web/src/report/atlas-svg';

const grid: Grid = {
  x: { descriptor: 'airtime', min: 0, max: 2, bins: 4 },
  y: { descriptor: 'distance', min: -1, max: 1, bins: 2 },
};
const elite = (cell: number, fitness: number, foundAt: number): ArchiveElite => ({
  cell,
  fitness,
  foundAt,
  descriptors: Float64Array.from([0.1 * cell, 0, 1, 2, 0]),
  genome: Float64Array.from([cell, fitness, 0.5]),
});
const config = { figure: { name: 'Stick', rods: [] }, physics: {}, fitness: { terms: [] } } as never;

function started(): AtlasState {
  return updateAtlas(initialAtlas, {
    type: 'atlas-started',
    id: 'atlas-1',
    spec: { config, algorithm: { preset: 'MAP-Elites' }, budget: 100, seed: 3, grid },
    title: 'a run',
    at: 1000,
  });
}

describe('atlas state', () => {
  it('merges live updates: a cell takes a later elite only; coverage and QD-score follow the core', () => {
    let s = started();
    expect(s.shown?.status).toBe('running');
    s = updateAtlas(s, {
      type: 'atlas-archive',
      id: 'atlas-1',
      update: { elites: [elite(1, 0.5, 10), elite(6, 0.9, 12)], coverage: 0.25, qdScore: 1.4, evaluations: 20 },
    });
    // A replay after a crash resends an older elite of cell 1: it changes nothing.
    s = updateAtlas(s, {
      type: 'atlas-archive',
      id: 'atlas-1',
      update: { elites: [elite(1, 0.7, 30), elite(6, 0.2, 5)], coverage: 0.25, qdScore: 1.6, evaluations: 40 },
    });
    const shown = s.shown!;
    expect(shown.elites.get(1)?.fitness).toBe(0.7);
    expect(shown.elites.get(6)?.fitness).toBe(0.9);
    expect(shown.history.map((p) => p.evaluations)).toEqual([0, 20, 40]);
    expect(shown.qdScore).toBe(1.6);
    expect(topElites(shown.elites, 1)[0]?.cell).toBe(6);
    expect(fitnessRange(shown.elites)).toEqual([0.7, 0.9]);
    // Another run's updates are ignored.
    expect(
      updateAtlas(s, {
        type: 'atlas-archive',
        id: 'atlas-9',
        update: { elites: [elite(2, 5, 1)], coverage: 1, qdScore: 9, evaluations: 1 },
      }),
    ).toBe(s);
    const result = {
      id: 'atlas-1',
      evaluations: 100,
      stopped: false,
      archive: { elites: [elite(3, 0.4, 90)], coverage: 0.375, qdScore: 2, evaluations: 100 },
    } as unknown as JobResult;
    s = updateAtlas(s, { type: 'atlas-finished', result, at: 2000 });
    expect(s.shown?.status).toBe('done');
    expect(s.shown?.elites.size).toBe(3);
    expect(updateAtlas(s, { type: 'atlas-select', cell: 3 }).selected).toBe(3);
  });

  it('an opened archive replaces what is shown and clears the selection', () => {
    const archive: Archive = {
      physicsVersion: 3,
      config,
      algorithm: { preset: 'MAP-Elites' },
      budget: 50,
      seed: 1,
      grid,
      coverage: 0.125,
      qdScore: 0.3,
      elites: [elite(0, 0.3, 7)],
    };
    const s = updateAtlas({ ...started(), selected: 4 }, { type: 'atlas-opened', archive, title: 'file.json', at: 5 });
    expect(s.shown?.status).toBe('opened');
    expect(s.shown?.elites.get(0)?.foundAt).toBe(7);
    expect(s.selected).toBeNull();
  });
});

describe('archive files', () => {
  const archive: Archive = {
    physicsVersion: 3,
    title: 'a map',
    config: {
      figure: { name: 'Stick', rods: [{ a: 0, b: 1, length: 1, mass: 1, angle: 0, min: 0, max: 0 }], reference: 0 },
      physics: {},
      fitness: { terms: [{ weight: 1, term: 'maxHeight' }] },
    } as never,
    algorithm: { preset: 'MAP-Elites' },
    budget: 1000,
    seed: 2,
    grid,
    coverage: 0.25,
    qdScore: 1.2,
    elites: [elite(5, 0.8, 400), elite(2, 0.4, 30)],
  };

  it('round-trip exactly, in cell order, with stable bytes', () => {
    const text = archiveFileJson(archive);
    const back = parseArchiveFile(text);
    expect(back.ok).toBe(true);
    if (!back.ok) return;
    expect(back.value.elites.map((e) => e.cell)).toEqual([2, 5]);
    expect(Array.from(back.value.elites[1]!.genome)).toEqual([5, 0.8, 0.5]);
    // Read back, it writes the same bytes again (the schema may order a term's keys its own way once).
    const again = archiveFileJson(back.value);
    const twice = parseArchiveFile(again);
    expect(twice.ok && archiveFileJson(twice.value)).toBe(again);
  });

  it.each([
    ['not JSON', () => '{', /not JSON/],
    ['another format', () => JSON.stringify({ format: 'x' }), /not an EvoMotion archive/],
    [
      'a cell outside the grid',
      (f: Record<string, unknown>) => JSON.stringify({ ...f, elites: [{ ...(f.elites as object[])[0], cell: 8 }] }),
      /outside the 8-cell grid/,
    ],
    [
      'two elites in one cell',
      (f: Record<string, unknown>) => JSON.stringify({ ...f, elites: [(f.elites as object[])[0], (f.elites as object[])[0]] }),
      /holds two elites/,
    ],
    [
      'a broken genome',
      (f: Record<string, unknown>) =>
        JSON.stringify({ ...f, elites: [{ ...(f.elites as object[])[0], genome: encodeGenome([1]).slice(0, 5) }] }),
      /elite 1:/,
    ],
    ['one axis twice', (f: Record<string, unknown>) => JSON.stringify({ ...f, grid: { x: grid.x, y: grid.x } }), /different descriptors/],
  ])('refuse %s, naming it', (_, make, message) => {
    const file = JSON.parse(archiveFileJson(archive)) as Record<string, unknown>;
    const r = parseArchiveFile(make(file));
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.error).toMatch(message);
  });

  it('cells and bins', () => {
    expect(binsOf(grid, 6)).toEqual([2, 1]);
    expect(binRange(grid.y, 1)).toEqual([0, 1]);
  });
});

describe('the map', () => {
  it('draws one square per elite, row 0 at the bottom, the selection outlined', () => {
    const svg = renderAtlasSvg(grid, [elite(0, 0, 1), elite(7, 1, 2)], { width: 400, height: 300, selected: 7 });
    expect(svg.match(/data-cell="/g)).toHaveLength(2);
    const y = (cell: number): number => Number(new RegExp(`data-cell="${cell}" x="[^"]+" y="([^"]+)"`).exec(svg)![1]);
    expect(y(0)).toBeGreaterThan(y(7));
    expect(svg).toContain('class="selected"');
    expect(svg).toContain('airtime (s)');
    expect(svg).toContain(rampColor(1));
    expect(rampColor(0)).toBe('#440154');
    expect(rampColor(1)).toBe('#fde725');
  });
});
