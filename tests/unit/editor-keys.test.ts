import { describe, expect, it } from 'vitest';
import { commandFor, EDITOR_KEYS, type KeyPress } from '../../web/src/editor/keys';

const press = (key: string, opts: Partial<KeyPress> = {}): KeyPress => ({
  key,
  ctrlKey: false,
  metaKey: false,
  shiftKey: false,
  altKey: false,
  ...opts,
});

describe('editor keys', () => {
  it('undo and redo with Ctrl or ⌘, any letter case', () => {
    expect(commandFor(press('z', { ctrlKey: true }))).toEqual({ kind: 'undo' });
    expect(commandFor(press('Z', { metaKey: true }))).toEqual({ kind: 'undo' });
    expect(commandFor(press('Z', { ctrlKey: true, shiftKey: true }))).toEqual({ kind: 'redo' });
    expect(commandFor(press('y', { ctrlKey: true }))).toEqual({ kind: 'redo' });
    expect(commandFor(press('z'))).toBeNull();
  });

  it('delete, cancel, and the view keys only without Ctrl, ⌘ or Alt', () => {
    expect(commandFor(press('Delete'))).toEqual({ kind: 'delete' });
    expect(commandFor(press('Backspace'))).toEqual({ kind: 'delete' });
    expect(commandFor(press('Escape'))).toEqual({ kind: 'cancel' });
    expect(commandFor(press('+'))?.kind).toBe('view');
    expect(commandFor(press('0'))).toEqual({ kind: 'view', view: { kind: 'fit' } });
    expect(commandFor(press('+', { ctrlKey: true }))).toBeNull(); // the browser's zoom
    expect(commandFor(press('ArrowLeft', { altKey: true }))).toBeNull();
    expect(commandFor(press('q'))).toBeNull();
  });

  it('no key is bound twice', () => {
    const seen = new Set(EDITOR_KEYS.map((b) => `${b.key}|${b.mod}|${b.shift ?? '*'}`));
    expect(seen.size).toBe(EDITOR_KEYS.length);
  });
});
