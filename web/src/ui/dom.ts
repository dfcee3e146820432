/** Small DOM helpers for the views: look-ups that fail loudly, and writes that skip no-ops. */

import { parseWhole, wholeNumberError } from '../app/catalog';

export function byId<T extends HTMLElement = HTMLElement>(id: string, root: Document | HTMLElement = document): T {
  const el = root instanceof Document ? root.getElementById(id) : root.querySelector<T>(`#${CSS.escape(id)}`);
  if (!el) throw new Error(`index.html has no #${id}`);
  return el as T;
}

/** Sets textContent only when it differs (keeps layout and selection stable). */
export function setText(el: HTMLElement, text: string): void {
  if (el.textContent !== text) el.textContent = text;
}

export function setAttr(el: HTMLElement, name: string, value: string | null): void {
  if (value === null) {
    if (el.hasAttribute(name)) el.removeAttribute(name);
  } else if (el.getAttribute(name) !== value) el.setAttribute(name, value);
}

type Child = Node | string | null | undefined | false;

/** `h('div', { class: 'x', title: 'y' }, child, …)`. */
export function h<K extends keyof HTMLElementTagNameMap>(
  tag: K,
  attrs: Record<string, string | number | boolean | undefined> = {},
  ...children: Child[]
): HTMLElementTagNameMap[K] {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === false) continue;
    if (k === 'class') el.className = String(v);
    else if (k === 'text') el.textContent = String(v);
    else el.setAttribute(k, v === true ? '' : String(v));
  }
  for (const c of children) if (c !== null && c !== undefined && c !== false) el.append(c);
  return el;
}

/** Fills a <select> with options (value, label, optional group) if they changed; keeps the value. */
export function fillSelect(
  select: HTMLSelectElement,
  options: { value: string; label: string; group?: string; title?: string }[],
  value: string,
): void {
  const key = JSON.stringify(options);
  if (select.dataset.options !== key) {
    select.dataset.options = key;
    const groups = new Map<string, HTMLOptGroupElement>();
    const nodes: (HTMLOptionElement | HTMLOptGroupElement)[] = [];
    for (const o of options) {
      const opt = h('option', { value: o.value, title: o.title }, o.label);
      if (o.group) {
        let g = groups.get(o.group);
        if (!g) {
          g = h('optgroup', { label: o.group });
          groups.set(o.group, g);
          nodes.push(g);
        }
        g.append(opt);
      } else nodes.push(opt);
    }
    select.replaceChildren(...nodes);
  }
  if (select.value !== value) select.value = value;
}

/** Triggers a download of `data` as `name`. */
export function download(name: string, data: Blob): void {
  const url = URL.createObjectURL(data);
  const a = h('a', { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/** Rasterises SVG text to a PNG blob at `scale` × its size. */
export async function svgToPng(svg: string, scale = 2): Promise<Blob> {
  const img = new Image();
  const url = URL.createObjectURL(new Blob([svg], { type: 'image/svg+xml' }));
  try {
    await new Promise<void>((resolve, reject) => {
      img.onload = () => resolve();
      img.onerror = () => reject(new Error('the SVG could not be drawn'));
      img.src = url;
    });
    const canvas = document.createElement('canvas');
    canvas.width = Math.round(img.naturalWidth * scale);
    canvas.height = Math.round(img.naturalHeight * scale);
    const ctx = canvas.getContext('2d');
    if (!ctx) throw new Error('no 2D canvas');
    ctx.scale(scale, scale);
    ctx.drawImage(img, 0, 0);
    return await new Promise<Blob>((resolve, reject) =>
      canvas.toBlob((b) => (b ? resolve(b) : reject(new Error('PNG encoding failed'))), 'image/png'),
    );
  } finally {
    URL.revokeObjectURL(url);
  }
}

/**
 * Checks a whole-number form field against [lo, hi]: marks the input invalid or valid,
 * keeps its message in `errors` under `key`, and returns the value (null when invalid).
 */
export function checkWholeField(
  input: HTMLInputElement,
  errors: Map<string, string>,
  key: string,
  lo: number,
  hi: number,
  what: string,
): number | null {
  const v = parseWhole(input.value, lo, hi);
  if (v === null) {
    errors.set(key, wholeNumberError(what, lo, hi));
    input.setAttribute('aria-invalid', 'true');
  } else {
    errors.delete(key);
    input.removeAttribute('aria-invalid');
  }
  return v;
}
