/**
 * Page parameters that are not part of a shared configuration (those are
 * web/src/config/): the worker count and the test hooks. Pure.
 *
 * - `?workers=N` (1–8): the pool size, instead of min(hardwareConcurrency, 8). Results do
 *   not depend on it; the determinism e2e test runs the same search with different N.
 * - `?debug=1`: exposes `window.__evomotionTest` (crash a worker, replay any genome, hold a
 *   run at an exact point, count the page's own simulating calls of the core).
 * - `?tab=watch|compare|…`: the view to open with.
 */
import { MAX_POOL_SIZE } from '../workers/pool';
import { isTab, type Tab } from './state';

export interface PageParams {
  workers: number | null;
  debug: boolean;
  tab: Tab | null;
}

export function parsePageParams(search: string): PageParams {
  const q = new URLSearchParams(search);
  const w = q.get('workers');
  const n = w !== null && /^\d+$/.test(w.trim()) ? Number(w) : NaN;
  const tab = q.get('tab');
  return {
    workers: Number.isInteger(n) && n >= 1 ? Math.min(n, MAX_POOL_SIZE) : null,
    debug: q.get('debug') === '1' || q.get('debug') === 'true',
    tab: isTab(tab) ? tab : null,
  };
}
