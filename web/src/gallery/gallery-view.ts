/**
 * The gallery tab: saved figures and controllers as cards (thumbnail, name, fitness,
 * configuration), with open, delete, export to a JSON file and import from one.
 *
 *     mountGallery(el, { onOpen: (entry) => …, source: { figure: () => draft, controller: () => draft } });
 *
 * Names and every other text from storage or a file are set as text, never as markup.
 */
import '../editor/editor.css';
import './gallery.css';
import { h } from '../editor/dom';
import { describeFitness } from '../editor/terms';
import { type ExportSubject, mountExportForm } from '../export/panel';
import { downloadBlob } from '../media/export';
import { GalleryError, openGallery, type Gallery, type GalleryDraft, type GalleryEntry } from './store';

export interface GallerySource {
  /** What "Save figure" saves now, or null when there is nothing valid to save. */
  figure(): GalleryDraft | null;
  /** What "Save controller" saves now (with genome and fitness), or null when no controller was evolved. */
  controller(): GalleryDraft | null;
  /** Cheap check of what could be saved now (for the buttons); both by default. */
  available?(): { figure: boolean; controller: boolean };
}

export interface GalleryOptions {
  onOpen(entry: GalleryEntry): void;
  /** A saved controller's motion for the export form, or a sentence saying why there is none. */
  exportOf?(entry: GalleryEntry): ExportSubject | string;
  source?: GallerySource;
  /** The store (opened on first use by default). */
  store?: Promise<Gallery>;
}

export interface GalleryView {
  readonly element: HTMLElement;
  refresh(): Promise<void>;
  save(kind: 'figure' | 'controller'): Promise<GalleryEntry | null>;
  /** Enables or disables the save buttons (e.g. when the state changes). */
  update(): void;
  destroy(): void;
}

const dateFormat = (ms: number): string => {
  try {
    return new Date(ms).toLocaleString(undefined, { dateStyle: 'medium', timeStyle: 'short' });
  } catch {
    return new Date(ms).toISOString();
  }
};

export function mountGallery(container: HTMLElement, opts: GalleryOptions): GalleryView {
  let storePromise: Promise<Gallery> | null = opts.store ?? null;
  const store = (): Promise<Gallery> => (storePromise ??= openGallery());
  let entries: GalleryEntry[] = [];
  let pendingDelete: string | null = null;
  /** The entry whose export form is open. */
  let exporting: string | null = null;

  const status = h('p', { class: 'em-gal-status em-muted', role: 'status', 'data-testid': 'gallery-status' });
  const saveFigure = h('button', {
    class: 'em-btn em-primary',
    type: 'button',
    text: 'Save figure',
    'data-action': 'save-figure',
    onclick: () => void api.save('figure'),
  });
  const saveController = h('button', {
    class: 'em-btn em-primary',
    type: 'button',
    text: 'Save best controller',
    'data-action': 'save-controller',
    onclick: () => void api.save('controller'),
  });
  const exportBtn = h('button', {
    class: 'em-btn',
    type: 'button',
    text: 'Export all…',
    'data-action': 'export',
    onclick: () => void exportAll(),
  });
  const fileInput = h('input', {
    type: 'file',
    accept: 'application/json,.json',
    class: 'em-hidden-file',
    'aria-label': 'Gallery file to import',
    'data-testid': 'gallery-import-file',
  });
  const importBtn = h('button', {
    class: 'em-btn',
    type: 'button',
    text: 'Import…',
    'data-action': 'import',
    onclick: () => fileInput.click(),
  });
  const grid = h('ul', { class: 'em-gal-grid', 'aria-label': 'Saved figures and controllers', 'data-testid': 'gallery-list' });
  const empty = h('p', {
    class: 'em-gal-empty em-muted',
    text: 'Nothing saved yet. Save the current figure, or the best controller of a run; saved things stay here after a reload.',
  });

  const root = h(
    'div',
    { class: 'em-gallery', 'data-testid': 'gallery' },
    h(
      'div',
      { class: 'em-gal-bar' },
      h('div', { class: 'em-group' }, saveFigure, saveController),
      h('div', { class: 'em-group' }, exportBtn, importBtn, fileInput),
    ),
    status,
    empty,
    grid,
  );
  container.append(root);

  const say = (text: string, bad = false): void => {
    status.textContent = text;
    status.dataset.state = bad ? 'bad' : 'ok';
  };

  fileInput.addEventListener('change', () => {
    const file = fileInput.files?.[0];
    fileInput.value = '';
    if (file) void importFile(file);
  });

  async function importFile(file: File): Promise<void> {
    try {
      const text = await file.text();
      const report = await (await store()).importJson(text);
      await api.refresh();
      const parts = [`Imported ${report.added} entr${report.added === 1 ? 'y' : 'ies'}`];
      if (report.skipped) parts.push(`${report.skipped} already here`);
      if (report.rejected.length) parts.push(`${report.rejected.length} refused — ${report.rejected.slice(0, 3).join(' ')}`);
      say(`${parts.join('; ')}.`, report.rejected.length > 0 && report.added === 0);
    } catch (error) {
      say(messageOf(error), true);
    }
  }

  async function exportAll(): Promise<void> {
    try {
      const text = await (await store()).exportJson();
      downloadBlob(new Blob([text], { type: 'application/json' }), `evomotion-gallery-${new Date().toISOString().slice(0, 10)}.json`);
      say(`Exported ${entries.length} entr${entries.length === 1 ? 'y' : 'ies'}.`);
    } catch (error) {
      say(messageOf(error), true);
    }
  }

  function card(e: GalleryEntry): HTMLLIElement {
    const fig = e.state.config.figure;
    const img = e.thumbnail
      ? h('img', { class: 'em-gal-thumb', src: e.thumbnail, alt: `${e.name}: thumbnail`, width: '160', height: '120' })
      : h('div', { class: 'em-gal-thumb em-gal-nothumb', text: 'no picture' });
    const confirming = pendingDelete === e.id;
    const del = h('button', {
      class: `em-btn em-danger${confirming ? ' em-confirm' : ''}`,
      type: 'button',
      text: confirming ? 'Really delete?' : 'Delete',
      'data-action': 'delete',
      onclick: () => void remove(e.id),
    });
    const algo = 'preset' in e.state.algorithm ? e.state.algorithm.preset : e.state.algorithm.algorithm;
    return h(
      'li',
      { class: 'em-gal-card', 'data-id': e.id, 'data-kind': e.kind },
      img,
      h(
        'div',
        { class: 'em-gal-info' },
        h('div', { class: 'em-gal-name', text: e.name, title: e.name }),
        h(
          'div',
          { class: 'em-gal-meta' },
          h('span', { class: `em-gal-kind em-gal-kind-${e.kind}`, text: e.kind === 'controller' ? 'controller' : 'figure' }),
          e.fitness !== null
            ? h('span', { class: 'em-gal-fitness', 'data-fitness': String(e.fitness), text: `fitness ${e.fitness.toFixed(4)}` })
            : null,
        ),
        h('div', { class: 'em-gal-detail em-muted', text: `${fig.name} · ${fig.rods.length} rods · ${algo}, seed ${e.state.seed}` }),
        h('div', {
          class: 'em-gal-detail em-muted',
          text: describeFitness(e.state.config.fitness),
          title: describeFitness(e.state.config.fitness),
        }),
        h('div', { class: 'em-gal-detail em-muted', text: `saved ${dateFormat(e.savedAt)}` }),
        h(
          'div',
          { class: 'em-row' },
          h('button', {
            class: 'em-btn',
            type: 'button',
            text: 'Open',
            'data-action': 'open',
            onclick: () => opts.onOpen(structuredClone(e)),
          }),
          e.kind === 'controller' && e.state.genome && opts.exportOf
            ? h('button', {
                class: 'em-btn',
                type: 'button',
                text: exporting === e.id ? 'Close export' : 'Export…',
                'data-action': 'export-motion-open',
                'aria-expanded': String(exporting === e.id),
                onclick: () => {
                  exporting = exporting === e.id ? null : e.id;
                  render();
                },
              })
            : null,
          del,
        ),
        exporting === e.id ? exportPanel(e) : null,
      ),
    );
  }

  /** The export form of one saved controller (its motion computed when the form opens). */
  function exportPanel(e: GalleryEntry): HTMLElement {
    const subject = opts.exportOf!(e);
    if (typeof subject === 'string') return h('p', { class: 'em-gal-export em-muted', role: 'status', text: subject });
    const form = mountExportForm(() => subject, { idPrefix: 'gallery-export', compact: true });
    return h('div', { class: 'em-gal-export', 'data-testid': 'gallery-export' }, form.element);
  }

  async function remove(id: string): Promise<void> {
    if (pendingDelete !== id) {
      pendingDelete = id;
      render();
      return;
    }
    pendingDelete = null;
    try {
      await (await store()).remove(id);
      await api.refresh();
      say('Deleted.');
    } catch (error) {
      say(messageOf(error), true);
    }
  }

  function render(): void {
    grid.replaceChildren(...entries.map(card));
    empty.hidden = entries.length > 0;
    exportBtn.disabled = entries.length === 0;
    root.dataset.count = String(entries.length);
  }

  const api: GalleryView = {
    element: root,
    async refresh() {
      try {
        entries = await (await store()).list();
        render();
      } catch (error) {
        entries = [];
        render();
        say(messageOf(error), true);
      }
    },
    async save(kind) {
      const draft = kind === 'figure' ? opts.source?.figure() : opts.source?.controller();
      if (!draft) {
        say(
          kind === 'figure' ? 'There is no valid figure to save.' : 'There is no evolved controller to save yet: run a search first.',
          true,
        );
        return null;
      }
      try {
        const saved = await (await store()).save(draft);
        await api.refresh();
        say(saved.existed ? `This is already in the gallery as “${saved.name}”; it was not saved twice.` : `Saved “${saved.name}”.`);
        return saved;
      } catch (error) {
        say(messageOf(error), true);
        return null;
      }
    },
    update() {
      const can = opts.source ? (opts.source.available?.() ?? { figure: true, controller: true }) : { figure: false, controller: false };
      saveFigure.disabled = !can.figure;
      saveController.disabled = !can.controller;
    },
    destroy() {
      root.remove();
    },
  };
  api.update();
  void api.refresh();
  return api;
}

function messageOf(error: unknown): string {
  if (error instanceof GalleryError) return error.message;
  return `The gallery failed: ${error instanceof Error ? error.message : String(error)}`;
}
