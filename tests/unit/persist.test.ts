/** The last state: saved to storage at every change (so a reload right after an edit keeps it), only when it changed, never throwing. */
import { describe, expect, it } from 'vitest';
import { sharedStateOf } from '../../web/src/app/sharing';
import { update } from '../../web/src/app/state';
import { saveLastStateOnChange } from '../../web/src/config/persist';
import { LAST_STATE_KEY, loadLastState, type KeyValueStorage } from '../../web/src/config/startup';
import { ready } from '../support/app-state';

describe('the last state', () => {
  it('is saved at once on every change, and only when it changed', () => {
    const data = new Map<string, string>();
    const writes: string[] = [];
    const storage: KeyValueStorage = {
      getItem: (k) => data.get(k) ?? null,
      setItem: (k, v) => {
        writes.push(k);
        data.set(k, v);
      },
    };
    let state = ready();
    const saver = saveLastStateOnChange(() => state, storage);
    saver.changed();
    expect(writes).toEqual([LAST_STATE_KEY]);
    state = update(state, { type: 'evolve-form', patch: { seed: 77 } });
    saver.changed();
    expect(writes).toEqual([LAST_STATE_KEY, LAST_STATE_KEY]);
    expect(loadLastState(storage)).toEqual(sharedStateOf(state, false));
    expect(loadLastState(storage)!.seed).toBe(77);
    saver.changed();
    expect(writes).toHaveLength(2);
  });

  it('is not saved, and nothing throws, when storage refuses it', () => {
    const storage: KeyValueStorage = {
      getItem: () => null,
      setItem: () => {
        throw new Error('quota exceeded');
      },
    };
    const saver = saveLastStateOnChange(ready, storage);
    expect(() => saver.changed()).not.toThrow();
    expect(loadLastState(storage)).toBeNull();
  });
});
