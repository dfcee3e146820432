/**
 * The rod editor's drawing and undo history as they are kept across reloads (plain JSON),
 * and reading them back. What is read back comes from storage that another version of the
 * app, or a damaged disk, may have written: every drawing is checked here, and every
 * figure is made again from its drawing (a saved figure only lends its exact numbers to
 * the rods the drawing did not change), so nothing read back is trusted as it is.
 */
import * as v from 'valibot';
import type { Figure } from '../config/schema';
import { HISTORY_LIMIT } from './history';
import { docToFigure, EDITOR_MAX_RODS, type EditorDoc } from './model';
import type { SavedHistory, SavedStep } from './rod/state';

const finite = v.pipe(v.number(), v.finite());
const index = v.pipe(v.number(), v.integer(), v.minValue(0), v.maxValue(EDITOR_MAX_RODS + 1));

const DocSchema = v.object({
  name: v.pipe(v.string(), v.maxLength(200)),
  nodes: v.pipe(v.array(v.object({ x: finite, y: finite })), v.maxLength(EDITOR_MAX_RODS * 2 + 2)),
  rods: v.pipe(
    v.array(v.object({ a: index, b: index, mass: finite, min: finite, max: finite })),
    v.minLength(1),
    v.maxLength(EDITOR_MAX_RODS),
  ),
  reference: index,
  noTouch: v.pipe(v.array(index), v.maxLength(EDITOR_MAX_RODS + 1)),
});

const PriorSchema = v.object({
  rods: v.array(v.object({ a: finite, b: finite, length: finite, angle: finite })),
});

/** One saved step, or null when its drawing is not one the editor could have made. */
function stepOf(raw: unknown): SavedStep | null {
  const o = (raw ?? {}) as { doc?: unknown; figure?: unknown };
  const doc = v.safeParse(DocSchema, o.doc);
  if (!doc.success) return null;
  const d = doc.output as EditorDoc;
  if (d.reference >= d.rods.length || d.rods.some((r) => r.a >= d.nodes.length || r.b >= d.nodes.length)) return null;
  const prior = v.safeParse(PriorSchema, o.figure).success ? (o.figure as Figure) : undefined;
  try {
    return { doc: d, figure: docToFigure(d, prior) };
  } catch {
    return null;
  }
}

/**
 * A saved history read back: its present and as much of its past and future as is
 * readable (a step that is not is dropped, with the steps beyond it); null when even
 * the present is unreadable.
 */
export function parseSavedHistory(raw: unknown): SavedHistory | null {
  if (!raw || typeof raw !== 'object') return null;
  const o = raw as { past?: unknown; present?: unknown; future?: unknown };
  const present = stepOf(o.present);
  if (!present) return null;
  // Both lists hold the step nearest the present last: walk outwards from it, and stop at
  // the first unreadable step.
  const list = (x: unknown): SavedStep[] => {
    if (!Array.isArray(x)) return [];
    const items = x.slice(-HISTORY_LIMIT);
    const out: SavedStep[] = [];
    for (let i = items.length - 1; i >= 0; i--) {
      const step = stepOf(items[i]);
      if (!step) break;
      out.push(step);
    }
    return out.reverse();
  };
  return { past: list(o.past), present, future: list(o.future) };
}
