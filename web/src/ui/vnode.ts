/**
 * Elements described as plain data, so the code that decides what a view shows stays pure
 * and testable without a DOM; {@link toDom} makes the nodes when they are shown.
 */

export interface VElement {
  tag: string;
  attrs: Record<string, string>;
  children: VNode[];
}

export type VNode = VElement | string;

/** `el('td', { class: 'mono' }, '0.5')`; attributes that are undefined or false are left out. */
export function el(tag: string, attrs: Record<string, string | undefined | false> = {}, ...children: (VNode | null | false)[]): VElement {
  const kept: Record<string, string> = {};
  for (const [k, v] of Object.entries(attrs)) if (v !== undefined && v !== false) kept[k] = v;
  return { tag, attrs: kept, children: children.filter((c): c is VNode => c !== null && c !== false) };
}

/** The text a node shows (what textContent would read). */
export const textOf = (n: VNode): string => (typeof n === 'string' ? n : n.children.map(textOf).join(''));

export function toDom(n: VNode): Node {
  if (typeof n === 'string') return document.createTextNode(n);
  const e = document.createElement(n.tag);
  for (const [k, v] of Object.entries(n.attrs)) e.setAttribute(k, v);
  for (const c of n.children) e.append(toDom(c));
  return e;
}
