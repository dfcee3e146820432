/** The gallery store on fake-indexeddb: save, list, survive a reopen, delete, export, import (and refuse bad files). */
import 'fake-indexeddb/auto';
import { describe, expect, it } from 'vitest';
import { openGallery, parseEntry, MAX_ENTRIES, type GalleryDraft } from '../../web/src/gallery/store';
import { awkwardGenome, sampleState } from '../support/shared-state';

const PNG = 'data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNkYPhfDwAChwGA60e6kgAAAABJRU5ErkJggg==';
let dbCount = 0;
const fresh = () => openGallery({ name: `test-${++dbCount}` });

const figureDraft = (name = 'My figure'): GalleryDraft => ({ kind: 'figure', name, state: sampleState(), fitness: null, thumbnail: PNG });
const controllerDraft = (): GalleryDraft => ({
  kind: 'controller',
  name: 'Star · jump · SPHC-1 seed 7',
  state: sampleState({ genome: awkwardGenome(), fitness: 0.75 }),
  fitness: 0.75,
  thumbnail: null,
});

describe('gallery store', () => {
  it('saves, lists newest first, survives reopening, deletes', async () => {
    let t = 1000;
    const name = `test-${++dbCount}`;
    const g = await openGallery({ name, now: () => (t += 10) });
    const a = await g.save(figureDraft('first'));
    const b = await g.save(controllerDraft());
    expect((await g.list()).map((e) => e.id)).toEqual([b.id, a.id]);
    g.close();
    const again = await openGallery({ name });
    const list = await again.list();
    expect(list).toHaveLength(2);
    const ctl = list.find((e) => e.kind === 'controller')!;
    expect(ctl.state.genome!.every((x, i) => Object.is(x, awkwardGenome()[i]))).toBe(true);
    expect(ctl.fitness).toBe(0.75);
    await again.remove(a.id);
    expect((await again.list()).map((e) => e.id)).toEqual([b.id]);
    expect(await again.get(a.id)).toBeNull();
    again.close();
  });

  it('refuses to save something the schema refuses', async () => {
    const g = await fresh();
    await expect(g.save(figureDraft('<script>alert(1)</script>'))).rejects.toThrow(/markup/);
    await expect(g.save({ ...figureDraft(), thumbnail: 'javascript:alert(1)' })).rejects.toThrow(/PNG data URL/);
    const bad = sampleState();
    bad.config.figure.rods[0]!.mass = 0;
    await expect(g.save({ ...figureDraft(), state: bad })).rejects.toThrow(/mass/);
    expect(await g.list()).toEqual([]);
    g.close();
  });

  it('exports a file that imports into another gallery, once', async () => {
    const g = await fresh();
    await g.save(figureDraft());
    await g.save(controllerDraft());
    const text = await g.exportJson();
    const file = JSON.parse(text) as { format: string; version: number; entries: unknown[] };
    expect(file.format).toBe('evomotion-gallery');
    expect(file.entries).toHaveLength(2);
    const h = await fresh();
    expect(await h.importJson(text)).toEqual({ added: 2, skipped: 0, rejected: [] });
    expect(await h.importJson(text)).toEqual({ added: 0, skipped: 2, rejected: [] });
    expect((await h.list()).map((e) => e.name).sort()).toEqual((await g.list()).map((e) => e.name).sort());
    g.close();
    h.close();
  });

  it('imports the good entries of a hostile file and says why the rest were refused', async () => {
    const g = await fresh();
    const good = JSON.parse(
      await (async () => {
        const src = await fresh();
        await src.save(figureDraft('fine'));
        const t = await src.exportJson();
        src.close();
        return t;
      })(),
    ) as { entries: Record<string, unknown>[] };
    const entry = good.entries[0]!;
    const hostile = {
      format: 'evomotion-gallery',
      version: 1,
      entries: [
        entry,
        { ...entry, id: 'x1', name: '<img src=x onerror=alert(1)>' },
        { ...entry, id: 'x2', thumbnail: 'data:text/html;base64,PHNjcmlwdD4=' },
        { ...entry, id: 'x3', state: { ...(entry.state as object), budget: Number.MAX_VALUE } },
        { ...entry, id: '../../etc' },
        { ...entry, id: 'x4', extra: true },
        'not an entry',
      ],
    };
    const report = await g.importJson(JSON.stringify(hostile));
    expect(report.added).toBe(1);
    expect(report.rejected).toHaveLength(6);
    expect(report.rejected[0]).toMatch(/^Entry 2: the entry name contains markup/);
    expect(report.rejected.join(' ')).toMatch(/PNG data URL/);
    expect(report.rejected.join(' ')).toMatch(/budget/);
    expect((await g.importJson('{nope')).rejected[0]).toMatch(/not JSON/);
    expect((await g.importJson(JSON.stringify({ format: 'other', version: 1, entries: [] }))).rejected[0]).toMatch(
      /not an EvoMotion gallery file/,
    );
    expect(
      (await g.importJson(JSON.stringify({ format: 'evomotion-gallery', version: 1, entries: new Array(MAX_ENTRIES + 1).fill(0) })))
        .rejected[0],
    ).toMatch(/at most 500/);
    expect((await g.list()).map((e) => e.name)).toEqual(['fine']);
    g.close();
  });

  it('parseEntry names what is wrong', () => {
    const r = parseEntry({ id: 'a', kind: 'figure', name: 'x', savedAt: 1, state: sampleState(), fitness: Number.NaN, thumbnail: null });
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.error).toMatch(/fitness/);
  });
});
