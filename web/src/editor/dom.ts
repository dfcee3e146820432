/**
 * A tiny element builder. Text always goes in as text nodes (never innerHTML), so a
 * name from a link or a file can never become markup.
 */
type Child = Node | string | number | null | undefined | false;

export interface Attrs {
  class?: string;
  text?: string;
  title?: string;
  [name: string]: string | number | boolean | undefined | ((ev: Event) => void);
}

export function h<K extends keyof HTMLElementTagNameMap>(tag: K, attrs: Attrs = {}, ...children: Child[]): HTMLElementTagNameMap[K] {
  const el = document.createElement(tag);
  for (const [key, value] of Object.entries(attrs)) {
    if (value === undefined || value === false) continue;
    if (key === 'class') el.className = String(value);
    else if (key === 'text') el.textContent = String(value);
    else if (key.startsWith('on') && typeof value === 'function') el.addEventListener(key.slice(2), value as EventListener);
    else if (key in el && typeof value !== 'string') (el as unknown as Record<string, unknown>)[key] = value;
    else el.setAttribute(key, value === true ? '' : String(value));
  }
  for (const c of children) {
    if (c === null || c === undefined || c === false) continue;
    el.append(typeof c === 'number' ? String(c) : c);
  }
  return el;
}

/** Text → number, or null when it is empty or not a finite number. */
export function parseNumber(text: string): number | null {
  const t = text.trim();
  if (t === '') return null;
  const n = Number(t);
  return Number.isFinite(n) ? n : null;
}

/** Number input value → number, or null when it is empty or not a finite number. */
export const readNumber = (input: HTMLInputElement): number | null => parseNumber(input.value);

export const DEG = 180 / Math.PI;

/** Angle for an input field, in degrees, without float noise. */
export const toDegrees = (rad: number): string => String(Math.round(rad * DEG * 1000) / 1000);

/** A short number for display (at most `digits` decimals, no trailing zeros). */
export function short(x: number, digits = 3): string {
  if (!Number.isFinite(x)) return String(x);
  return String(Math.round(x * 10 ** digits) / 10 ** digits);
}
