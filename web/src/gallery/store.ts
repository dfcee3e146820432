/**
 * The gallery: saved figures and evolved controllers, each with its fitness, the whole
 * configuration (a {@link SharedState}) and a thumbnail, in IndexedDB (through `idb`),
 * so they survive a reload; export to and import from a JSON file.
 *
 * Everything read back — from the database or from a file — passes the same schema as a
 * shared link before the app uses it. No DOM beyond IndexedDB itself (tests use
 * fake-indexeddb).
 */
import { openDB, type DBSchema, type IDBPDatabase } from 'idb';
import * as v from 'valibot';
import { canonicalJson } from '../config/canonical';
import { nameSchema, parseWith, SharedStateSchema, type SharedState } from '../config/schema';

export type EntryKind = 'figure' | 'controller';

export interface GalleryEntry {
  id: string;
  kind: EntryKind;
  name: string;
  /** ms since the epoch. */
  savedAt: number;
  /** The configuration; a controller's includes its genome. */
  state: SharedState;
  /** The controller's fitness (null for a figure, or an invalid evaluation). */
  fitness: number | null;
  /** A small PNG as a data: URL, or null. */
  thumbnail: string | null;
}

/** What a caller provides to save something (id and time are the store's). */
export type GalleryDraft = Omit<GalleryEntry, 'id' | 'savedAt'>;

export const GALLERY_DB = 'evomotion';
export const GALLERY_STORE = 'gallery';
export const FILE_FORMAT = 'evomotion-gallery';
export const FILE_VERSION = 1;
/** Entries in one file or in the gallery. */
export const MAX_ENTRIES = 500;
/** Characters of a thumbnail data: URL (a 160×120 PNG is ~10–30 kB). */
export const MAX_THUMBNAIL = 400_000;
/** Bytes of an import file. */
export const MAX_FILE_BYTES = 20_000_000;

const ThumbnailSchema = v.nullable(
  v.pipe(
    v.string(),
    v.maxLength(MAX_THUMBNAIL, 'the thumbnail is too large'),
    v.regex(/^data:image\/png;base64,[A-Za-z0-9+/]+=*$/, 'the thumbnail must be a PNG data URL'),
  ),
);

export const EntrySchema = v.strictObject({
  id: v.pipe(v.string(), v.regex(/^[A-Za-z0-9_-]{1,64}$/, 'an entry id must be a short plain token')),
  kind: v.picklist(['figure', 'controller'], 'an entry is a figure or a controller'),
  name: nameSchema('the entry name'),
  savedAt: v.pipe(v.number(), v.finite(), v.minValue(0), v.maxValue(8.64e15)),
  state: SharedStateSchema,
  fitness: v.nullable(v.pipe(v.number(), v.finite('the fitness must be a finite number'))),
  thumbnail: ThumbnailSchema,
});

const FileSchema = v.strictObject({
  format: v.literal(FILE_FORMAT, 'this is not an EvoMotion gallery file'),
  version: v.literal(FILE_VERSION, `this gallery file is of another version (this app reads version ${FILE_VERSION})`),
  exportedAt: v.optional(v.number()),
  entries: v.pipe(
    v.array(v.unknown(), 'the file has no list of entries'),
    v.maxLength(MAX_ENTRIES, `a gallery file holds at most ${MAX_ENTRIES} entries`),
  ),
});

interface GallerySchemaDb extends DBSchema {
  gallery: { key: string; value: GalleryEntry; indexes: { savedAt: number } };
}

export interface ImportReport {
  added: number;
  /** Entries already in the gallery (same id), left as they were. */
  skipped: number;
  /** Entries refused, each with why. */
  rejected: string[];
}

export interface Gallery {
  list(): Promise<GalleryEntry[]>;
  get(id: string): Promise<GalleryEntry | null>;
  /** Saves `draft`; the same figure or controller saved before comes back instead, marked `existed`. */
  save(draft: GalleryDraft): Promise<GalleryEntry & { existed?: boolean }>;
  remove(id: string): Promise<void>;
  /** The whole gallery as the text of a JSON file. */
  exportJson(): Promise<string>;
  /** Adds the valid entries of a gallery file; never throws on bad content. */
  importJson(text: string): Promise<ImportReport>;
  close(): void;
}

export class GalleryError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'GalleryError';
  }
}

/** Checks an entry (from the database or a file). */
export const parseEntry = (input: unknown): { ok: true; value: GalleryEntry } | { ok: false; error: string } =>
  parseWith(EntrySchema, input) as { ok: true; value: GalleryEntry } | { ok: false; error: string };

/** Tells the page's other tabs (config/tabs.ts' channel) that the gallery changed, so their lists follow. */
function galleryChanged(): void {
  const BC = (globalThis as { BroadcastChannel?: typeof BroadcastChannel }).BroadcastChannel;
  if (!BC) return;
  const channel = new BC('evomotion');
  channel.postMessage({ kind: 'gallery', from: 'gallery' });
  channel.close();
}

let counter = 0;
export function newId(now: number = Date.now()): string {
  counter = (counter + 1) % 1e6;
  const rand = Math.floor(Math.random() * 36 ** 6).toString(36);
  return `e${now.toString(36)}${counter.toString(36)}${rand}`;
}

/**
 * Opens (creating if needed) the gallery database in the global `indexedDB`. Fails with
 * a clear {@link GalleryError} where IndexedDB is unavailable (some private windows).
 */
export async function openGallery(options: { name?: string; now?: () => number } = {}): Promise<Gallery> {
  const now = options.now ?? (() => Date.now());
  if (!(globalThis as { indexedDB?: IDBFactory }).indexedDB) {
    throw new GalleryError('This browser offers no IndexedDB storage, so the gallery cannot be kept.');
  }
  let db: IDBPDatabase<GallerySchemaDb>;
  try {
    db = await openDB<GallerySchemaDb>(options.name ?? GALLERY_DB, 1, {
      upgrade(d) {
        const store = d.createObjectStore(GALLERY_STORE, { keyPath: 'id' });
        store.createIndex('savedAt', 'savedAt');
      },
    });
  } catch (error) {
    throw new GalleryError(`The gallery storage could not be opened (${error instanceof Error ? error.message : String(error)}).`);
  }

  const valid = (raw: unknown): GalleryEntry | null => {
    const parsed = parseEntry(raw);
    return parsed.ok ? parsed.value : null;
  };

  const list = async (): Promise<GalleryEntry[]> => {
    const all = await db.getAllFromIndex(GALLERY_STORE, 'savedAt');
    // Newest first; anything that no longer passes the schema is not shown.
    return all
      .map(valid)
      .filter((e): e is GalleryEntry => e !== null)
      .reverse();
  };

  return {
    list,
    async get(id) {
      return valid(await db.get(GALLERY_STORE, id));
    },
    async save(draft) {
      const key = canonicalJson(draft.state);
      const same = (await list()).find((e) => e.kind === draft.kind && canonicalJson(e.state) === key);
      if (same) return { ...same, existed: true };
      if ((await db.count(GALLERY_STORE)) >= MAX_ENTRIES) {
        throw new GalleryError(`The gallery is full (${MAX_ENTRIES} entries); delete some first.`);
      }
      const entry = { ...draft, id: newId(now()), savedAt: now() };
      const parsed = parseEntry(entry);
      if (!parsed.ok) throw new GalleryError(`This cannot be saved: ${parsed.error}.`);
      await db.put(GALLERY_STORE, parsed.value);
      galleryChanged();
      return parsed.value;
    },
    async remove(id) {
      await db.delete(GALLERY_STORE, id);
      galleryChanged();
    },
    async exportJson() {
      const entries = await list();
      return JSON.stringify({ format: FILE_FORMAT, version: FILE_VERSION, exportedAt: now(), entries }, null, 1);
    },
    async importJson(text) {
      const report: ImportReport = { added: 0, skipped: 0, rejected: [] };
      if (typeof text !== 'string' || text.length > MAX_FILE_BYTES) {
        report.rejected.push(`The file is too large (the limit is ${MAX_FILE_BYTES / 1e6} MB).`);
        return report;
      }
      let json: unknown;
      try {
        json = JSON.parse(text);
      } catch {
        report.rejected.push('The file is not JSON; export a gallery from EvoMotion to get one.');
        return report;
      }
      const file = parseWith(FileSchema, json);
      if (!file.ok) {
        report.rejected.push(`The file cannot be imported: ${file.error}.`);
        return report;
      }
      let room = MAX_ENTRIES - (await db.count(GALLERY_STORE));
      for (const [i, raw] of file.value.entries.entries()) {
        const parsed = parseEntry(raw);
        if (!parsed.ok) {
          report.rejected.push(`Entry ${i + 1}: ${parsed.error}.`);
          continue;
        }
        if (await db.get(GALLERY_STORE, parsed.value.id)) {
          report.skipped++;
          continue;
        }
        if (room <= 0) {
          report.rejected.push(`Entry ${i + 1}: the gallery is full (${MAX_ENTRIES} entries).`);
          continue;
        }
        await db.put(GALLERY_STORE, parsed.value);
        room--;
        report.added++;
      }
      if (report.added > 0) galleryChanged();
      return report;
    },
    close() {
      db.close();
    },
  };
}
