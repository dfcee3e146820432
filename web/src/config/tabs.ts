/**
 * Two tabs never overwrite each other: each tab keeps its work under its own name (a tab
 * id in sessionStorage, which survives a reload of that tab and nothing else), and a new
 * tab starts from whatever any tab saved last. The tabs tell each other what they saved
 * over a BroadcastChannel, so the gallery list follows the other tab's saves, and the
 * user is told once that another tab is open and keeps its own work.
 *
 * Runtime-agnostic: the storages and the channel are passed in (or absent).
 */
import type { KeyValueStorage } from './startup';

/** sessionStorage key of this tab's id. */
export const TAB_ID_KEY = 'evomotion.tab';
/** localStorage key listing the tabs that saved work, with when (oldest are forgotten). */
export const TAB_LIST_KEY = 'evomotion.tabs.v1';
/** Tabs whose work is kept; the least recently saved beyond this are forgotten. */
export const MAX_TABS = 8;
export const CHANNEL_NAME = 'evomotion';

export const newTabId = (): string => `t${Date.now().toString(36)}${Math.floor(Math.random() * 36 ** 6).toString(36)}`;

/** This tab's id: the one it had before a reload, else a new one (kept for the next reload). */
export function tabIdOf(session: KeyValueStorage | null): { id: string; fresh: boolean } {
  try {
    const known = session?.getItem(TAB_ID_KEY);
    if (known && /^t[a-z0-9]{1,24}$/.test(known)) return { id: known, fresh: false };
  } catch {
    // sessionStorage disabled: every load is a new tab.
  }
  const id = newTabId();
  try {
    session?.setItem(TAB_ID_KEY, id);
  } catch {
    // as above
  }
  return { id, fresh: true };
}

/** The tabs that saved work, id → time of their last save. */
export function tabList(local: KeyValueStorage | null): Record<string, number> {
  try {
    const raw = JSON.parse(local?.getItem(TAB_LIST_KEY) ?? '{}') as unknown;
    if (!raw || typeof raw !== 'object' || Array.isArray(raw)) return {};
    const out: Record<string, number> = {};
    for (const [k, v] of Object.entries(raw)) if (typeof v === 'number' && Number.isFinite(v)) out[k] = v;
    return out;
  } catch {
    return {};
  }
}

/**
 * Storage for one tab: it reads its own copy of a key, else the latest any tab wrote (a
 * new tab, or a key this tab never wrote); it writes its own copy and the latest. So a
 * tab's reload finds its own work even while another tab goes on saving.
 */
export interface TabStorage extends KeyValueStorage {
  readonly tabId: string;
  /** Takes a new id (a duplicated tab shares its original's sessionStorage); the work so far goes with it. */
  rename(id: string): void;
  /** The tab ids to forget (more than {@link MAX_TABS}); each key's copies of them are removed. */
  forgotten(): string[];
}

export function tabStorage(local: KeyValueStorage | null, session: KeyValueStorage | null, id: string, now = () => Date.now()): TabStorage {
  let tabId = id;
  const own = (key: string) => `${key}@${tabId}`;
  const written = new Set<string>();
  let dropped: string[] = [];
  const touch = (): void => {
    const list = tabList(local);
    list[tabId] = now();
    const ids = Object.keys(list).sort((a, b) => list[b]! - list[a]!);
    dropped = ids.slice(MAX_TABS);
    for (const old of dropped) {
      delete list[old];
      for (const key of written) local?.removeItem?.(`${key}@${old}`);
    }
    local?.setItem(TAB_LIST_KEY, JSON.stringify(list));
  };
  return {
    get tabId() {
      return tabId;
    },
    getItem(key) {
      if (!local) return null;
      return local.getItem(own(key)) ?? local.getItem(key);
    },
    setItem(key, value) {
      if (!local) throw new Error('no storage');
      local.setItem(own(key), value);
      local.setItem(key, value);
      written.add(key);
      touch();
    },
    removeItem(key) {
      local?.removeItem?.(own(key));
    },
    rename(next) {
      const before = tabId;
      tabId = next;
      try {
        session?.setItem(TAB_ID_KEY, next);
        for (const key of written) {
          const v = local?.getItem(`${key}@${before}`);
          if (v !== null && v !== undefined) local?.setItem(own(key), v);
        }
      } catch {
        // storage full or disabled: the next save writes the new copy
      }
    },
    forgotten: () => dropped,
  };
}

/** What the tabs tell each other. */
export type TabMessage =
  | { kind: 'hello'; from: string }
  /** Answer to a hello from a tab with this tab's own id (a duplicated tab). */
  | { kind: 'taken'; from: string; id: string }
  | { kind: 'saved'; from: string; what: 'work' | 'results' }
  | { kind: 'gallery'; from: string };

export interface TabChannel {
  post(message: TabMessage): void;
  close(): void;
}

/** The page's channel to its other tabs (null without BroadcastChannel). */
export function openTabChannel(onMessage: (m: TabMessage) => void): TabChannel | null {
  const BC = (globalThis as { BroadcastChannel?: typeof BroadcastChannel }).BroadcastChannel;
  if (!BC) return null;
  const channel = new BC(CHANNEL_NAME);
  channel.onmessage = (ev: MessageEvent) => {
    const m = ev.data as TabMessage | null;
    if (m && typeof m === 'object' && typeof m.kind === 'string' && typeof m.from === 'string') onMessage(m);
  };
  return {
    post: (m) => channel.postMessage(m),
    close: () => channel.close(),
  };
}
