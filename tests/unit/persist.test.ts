/** The last state: saved to storage once changes settle, only when it changed, never throwing. */
import { afterEach, describe, expect, it, vi } from 'vitest';
import { sharedStateOf } from '../../web/src/app/sharing';
import { update } from '../../web/src/app/state';
import { saveLastStateOnChange } from '../../web/src/config/persist';
import { LAST_STATE_KEY, loadLastState, type KeyValueStorage } from '../../web/src/config/startup';
import { ready } from '../support/app-state';

describe('the last state', () => {
  afterEach(() => {
    vi.useRealTimers();
  });

  it('is saved once changes settle, and only when it changed', () => {
    vi.useFakeTimers();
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
    state = update(state, { type: 'evolve-form', patch: { seed: 77 } });
    saver.changed();
    vi.advanceTimersByTime(399);
    expect(writes).toEqual([]);
    vi.advanceTimersByTime(1);
    expect(writes).toEqual([LAST_STATE_KEY]);
    expect(loadLastState(storage)).toEqual(sharedStateOf(state, false));
    expect(loadLastState(storage)!.seed).toBe(77);
    saver.changed();
    vi.advanceTimersByTime(400);
    expect(writes).toHaveLength(1);
  });

  it('is not saved, and nothing throws, when storage refuses it', () => {
    vi.useFakeTimers();
    const storage: KeyValueStorage = {
      getItem: () => null,
      setItem: () => {
        throw new Error('quota exceeded');
      },
    };
    const saver = saveLastStateOnChange(ready, storage);
    saver.changed();
    expect(() => vi.advanceTimersByTime(400)).not.toThrow();
    expect(loadLastState(storage)).toBeNull();
  });
});
