/**
 * The rod editor's keys as data: which key does what, in one table that the editor's key
 * handler, its help text and the tests read. Ctrl and ⌘ count the same (`mod`).
 */
import { VIEW_KEYS, type ViewCommand } from './view';

/** What a key asks of the editor. */
export type EditorCommand =
  { kind: 'undo' } | { kind: 'redo' } | { kind: 'delete' } | { kind: 'cancel' } | { kind: 'view'; view: ViewCommand };

/** A key as the handler sees it. */
export interface KeyPress {
  key: string;
  ctrlKey: boolean;
  metaKey: boolean;
  shiftKey: boolean;
  altKey: boolean;
}

interface Binding {
  /** `KeyboardEvent.key`, compared case-insensitively for letters. */
  key: string;
  mod: boolean;
  shift?: boolean;
  command: EditorCommand;
}

export const EDITOR_KEYS: readonly Binding[] = [
  { key: 'z', mod: true, shift: false, command: { kind: 'undo' } },
  { key: 'z', mod: true, shift: true, command: { kind: 'redo' } },
  { key: 'y', mod: true, command: { kind: 'redo' } },
  { key: 'Delete', mod: false, command: { kind: 'delete' } },
  { key: 'Backspace', mod: false, command: { kind: 'delete' } },
  { key: 'Escape', mod: false, command: { kind: 'cancel' } },
  // The view keys only without Ctrl or ⌘, which belong to the browser's own zoom.
  ...Object.entries(VIEW_KEYS).map(([key, view]) => ({ key, mod: false, command: { kind: 'view' as const, view } })),
];

/** The command of a key press, or null when the editor does not use it. */
export function commandFor(press: KeyPress): EditorCommand | null {
  const mod = press.ctrlKey || press.metaKey;
  if (press.altKey) return null;
  const key = press.key.length === 1 ? press.key.toLowerCase() : press.key;
  const binding = EDITOR_KEYS.find((b) => b.key === key && b.mod === mod && (b.shift === undefined || b.shift === press.shiftKey));
  return binding?.command ?? null;
}
