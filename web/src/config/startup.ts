/**
 * Which state the app opens with: the link's, else the user's last state (kept in
 * localStorage as a share payload, so it passes the same checks as a link), else the
 * default. A bad link never leaves the page blank: it becomes a notice, and the app
 * opens with the last state.
 *
 * Runtime-agnostic: storage is anything with getItem/setItem (localStorage in the page).
 */
import { decodeShareUrl, encodeSharePayload, hasSharePayload } from './share';
import { checkWithCore, type CoreForCheck } from './run';
import type { SharedState } from './schema';
import { physicsVersionNotice } from './versioning';

/** localStorage key of the last state. */
export const LAST_STATE_KEY = 'evomotion.lastState.v1';

export interface KeyValueStorage {
  getItem(key: string): string | null;
  setItem(key: string, value: string): void;
  removeItem?(key: string): void;
}

export type NoticeLevel = 'error' | 'warning' | 'info';
export interface Notice {
  level: NoticeLevel;
  text: string;
}

export interface Startup {
  /** The state to open with, or null for "use the default". */
  state: SharedState | null;
  source: 'link' | 'last' | 'default';
  notices: Notice[];
}

/** Saves `state` as the last state; never throws (storage may be full or disabled). */
export function saveLastState(storage: KeyValueStorage | null | undefined, state: SharedState): boolean {
  if (!storage) return false;
  try {
    storage.setItem(LAST_STATE_KEY, encodeSharePayload(state));
    return true;
  } catch {
    return false;
  }
}

/** The last state, or null if there is none or it no longer passes the checks. */
export function loadLastState(storage: KeyValueStorage | null | undefined): SharedState | null {
  if (!storage) return null;
  let raw: string | null;
  try {
    raw = storage.getItem(LAST_STATE_KEY);
  } catch {
    return null;
  }
  if (!raw) return null;
  const decoded = decodeShareUrl(raw);
  return decoded.ok ? decoded.value : null;
}

/**
 * Decodes and checks the link in `url`: its state with notices (a physics-version
 * difference, then that it was opened), or the problem with it. With `core`, the core's
 * validation runs too (a link the schema accepts but the core refuses, e.g. a figure with
 * a cycle, is a bad link as well).
 */
export function checkLink(url: string, core?: CoreForCheck): { state: SharedState; notices: Notice[] } | { problem: string } {
  const decoded = decodeShareUrl(url);
  if (!decoded.ok) return { problem: decoded.error };
  const notices: Notice[] = [];
  if (core) {
    const checked = checkWithCore(decoded.value, core);
    if (!checked.ok) return { problem: `The link is invalid: ${sentence(checked.error)}` };
    const physics = physicsVersionNotice(decoded.value.physicsVersion, core.physics_version());
    if (physics) notices.push({ level: 'warning', text: physics });
  }
  notices.push({ level: 'info', text: 'Opened the configuration from the link.' });
  return { state: decoded.value, notices };
}

/**
 * Decides the startup state from the page URL. With `core`, the core's validation runs
 * too (a link the schema accepts but the core refuses, e.g. a figure with a cycle, is a
 * bad link as well) and a physics-version difference gives a notice.
 */
export function resolveStartup(url: string, storage: KeyValueStorage | null | undefined, core?: CoreForCheck): Startup {
  const notices: Notice[] = [];
  const fallback = (problem?: string): Startup => {
    const last = loadLastState(storage);
    const usable = last && (!core || checkWithCore(last, core).ok) ? last : null;
    if (problem) {
      const instead = usable ? 'You are seeing your last state instead.' : 'You are seeing the default configuration instead.';
      notices.push({ level: 'error', text: `${problem} ${instead}` });
    }
    return { state: usable, source: usable ? 'last' : 'default', notices };
  };
  if (!hasSharePayload(url)) return fallback();
  const link = checkLink(url, core);
  if ('problem' in link) return fallback(link.problem);
  return { state: link.state, source: 'link', notices: [...notices, ...link.notices] };
}

/** Ends a core message with a full stop. */
function sentence(text: string): string {
  const t = text.trim();
  return /[.!?]$/.test(t) ? t : `${t}.`;
}
