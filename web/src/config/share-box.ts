/**
 * The "Copy link" box: the current state's link in a read-only field and a button that
 * copies it. The field is visible, so a link can also be selected by hand.
 */
import '../editor/editor.css';
import '../gallery/gallery.css';
import { h } from '../editor/dom';
import { encodeShareUrl, ShareEncodeError } from './share';
import type { SharedState } from './schema';

export interface ShareBoxOptions {
  /** The state to share now, or null when there is nothing to share yet. */
  getState(): SharedState | null;
  /** Base of the link (default: this page without its fragment). */
  baseUrl?(): string;
  /** What the link holds, for the note under the field. */
  describe?(state: SharedState): string;
}

export interface ShareBox {
  readonly element: HTMLElement;
  /** Recomputes the link (call when the state changed). */
  update(): void;
  copy(): Promise<boolean>;
  link(): string | null;
}

export function mountShareBox(container: HTMLElement, opts: ShareBoxOptions): ShareBox {
  let url: string | null = null;
  let lastKey = '';
  const field = h('input', {
    class: 'em-input em-share-url',
    type: 'text',
    readonly: true,
    'aria-label': 'Link to this configuration',
    'data-testid': 'share-url',
  });
  const button = h('button', {
    class: 'em-btn em-primary',
    type: 'button',
    text: 'Copy link',
    'data-action': 'copy-link',
    onclick: () => void api.copy(),
  });
  const note = h('p', { class: 'em-share-note em-muted', role: 'status', 'data-testid': 'share-note' });
  const root = h('div', { class: 'em-share', 'data-testid': 'share-box' }, h('div', { class: 'em-share-row' }, field, button), note);
  container.append(root);
  field.addEventListener('focus', () => field.select());

  const base = (): string => (opts.baseUrl ? opts.baseUrl() : location.href.split('#')[0]!);

  const api: ShareBox = {
    element: root,
    update() {
      const state = opts.getState();
      const key = state ? JSON.stringify(state) : '';
      if (key === lastKey) return;
      lastKey = key;
      if (!state) {
        url = null;
        field.value = '';
        button.disabled = true;
        note.dataset.state = '';
        note.textContent = 'Nothing to share yet.';
        return;
      }
      try {
        url = encodeShareUrl(state, base());
        field.value = url;
        button.disabled = false;
        note.dataset.state = '';
        note.textContent = `${opts.describe ? opts.describe(state) : 'The whole configuration'} — ${url.length.toLocaleString('en')} characters. Opening it restores everything and reproduces the run.`;
      } catch (error) {
        url = null;
        field.value = '';
        button.disabled = true;
        note.dataset.state = 'bad';
        note.textContent = error instanceof ShareEncodeError ? error.message : `The link could not be made: ${String(error)}`;
      }
      root.dataset.ready = String(url !== null);
    },
    async copy() {
      api.update();
      if (!url) return false;
      let ok = false;
      try {
        await navigator.clipboard.writeText(url);
        ok = true;
      } catch {
        // No clipboard permission: select the field and try the old way.
        field.focus();
        field.select();
        try {
          ok = document.execCommand('copy');
        } catch {
          ok = false;
        }
      }
      note.dataset.state = ok ? 'ok' : 'bad';
      note.textContent = ok
        ? 'Link copied to the clipboard.'
        : 'Copying was not allowed here: the link is selected in the field, copy it from there.';
      return ok;
    },
    link: () => url,
  };
  api.update();
  return api;
}
