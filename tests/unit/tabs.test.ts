/** Two tabs never overwrite each other: each keeps its own copy, a new tab starts from the latest, old tabs are forgotten. */
import { describe, expect, it } from 'vitest';
import type { KeyValueStorage } from '../../web/src/config/startup';
import { MAX_TABS, TAB_ID_KEY, tabIdOf, tabList, tabStorage } from '../../web/src/config/tabs';

const memory = (): KeyValueStorage & { data: Map<string, string> } => {
  const data = new Map<string, string>();
  return {
    data,
    getItem: (k) => data.get(k) ?? null,
    setItem: (k, v) => void data.set(k, v),
    removeItem: (k) => void data.delete(k),
  };
};

describe('tab storage', () => {
  it('keeps each tab its own copy; a new tab starts from the latest', () => {
    const local = memory();
    let clock = 0;
    const a = tabStorage(local, memory(), 'ta', () => ++clock);
    const b = tabStorage(local, memory(), 'tb', () => ++clock);
    a.setItem('k', 'from a');
    b.setItem('k', 'from b');
    expect(a.getItem('k')).toBe('from a');
    expect(b.getItem('k')).toBe('from b');
    const fresh = tabStorage(local, memory(), 'tc', () => ++clock);
    expect(fresh.getItem('k')).toBe('from b');
    expect(Object.keys(tabList(local)).sort()).toEqual(['ta', 'tb']);
  });

  it('a tab keeps its id across reloads (sessionStorage), and a renamed tab takes its work along', () => {
    const session = memory();
    const first = tabIdOf(session);
    expect(first.fresh).toBe(true);
    expect(tabIdOf(session)).toEqual({ id: first.id, fresh: false });
    const local = memory();
    const t = tabStorage(local, session, first.id);
    t.setItem('k', 'mine');
    t.rename('tnew');
    expect(session.getItem(TAB_ID_KEY)).toBe('tnew');
    expect(local.getItem('k@tnew')).toBe('mine');
    session.setItem(TAB_ID_KEY, '<bad>');
    expect(tabIdOf(session).fresh).toBe(true);
  });

  it(`forgets the tabs that saved least recently beyond ${MAX_TABS}`, () => {
    const local = memory();
    let clock = 0;
    for (let i = 0; i <= MAX_TABS; i++) tabStorage(local, null, `t${i}`, () => ++clock).setItem('k', String(i));
    const last = tabStorage(local, null, `t${MAX_TABS}`, () => ++clock);
    expect(Object.keys(tabList(local))).toHaveLength(MAX_TABS);
    expect(last.forgotten()).toEqual([]);
    expect(local.getItem('k@t0')).toBeNull();
    expect(local.getItem(`k@t${MAX_TABS}`)).toBe(String(MAX_TABS));
  });
});
