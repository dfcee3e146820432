/**
 * Live validation of a drawing: the editor's own structure check where the core cannot
 * be asked, the core's `validate_figure` otherwise (its messages, its rod and node
 * numbers), then the schema's caps (name, numbers). No DOM.
 */
import { LIMITS, parseFigure, type Figure } from '../config/schema';
import type { FigureCheck } from '../generated/core-types';
import { parseFigureCheck } from '../wasm/core-json';
import { errorMessage } from '../wasm/core';
import { coreCanCheck, structuralIssues, topologyOf, type EditorDoc, type FigureIssue } from './model';

export type { FigureCheck };

/** The core's `validate_figure(json)` (returns JSON text) or anything returning a check. */
export type ValidateFigure = (figureJson: string) => string | FigureCheck;

/** Reads what a validator returned; anything unexpected becomes one clear error. */
export function readCheck(raw: unknown): FigureCheck {
  let value: unknown = raw;
  if (typeof raw === 'string') {
    try {
      value = parseFigureCheck(raw);
    } catch {
      return { ok: false, errors: [{ kind: 'check', rod: null, node: null, message: 'The figure check answered something unreadable.' }] };
    }
  }
  const v = value as { ok?: unknown; errors?: unknown } | null;
  if (!v || typeof v.ok !== 'boolean' || !Array.isArray(v.errors)) {
    return { ok: false, errors: [{ kind: 'check', rod: null, node: null, message: 'The figure check answered something unreadable.' }] };
  }
  const index = (x: unknown): number | null => (typeof x === 'number' && Number.isInteger(x) && x >= 0 ? x : null);
  const errors = v.errors.slice(0, 50).map((e: unknown): FigureIssue => {
    const o = (e ?? {}) as Record<string, unknown>;
    return {
      kind: typeof o.kind === 'string' ? o.kind : 'error',
      rod: index(o.rod),
      node: index(o.node),
      message: typeof o.message === 'string' ? o.message : 'The figure is not valid.',
    };
  });
  return { ok: v.ok && errors.length === 0, errors };
}

/** Checks a drawing and the figure made from it. */
export function checkFigure(doc: EditorDoc, figure: Figure, validate?: ValidateFigure): FigureCheck {
  let result: FigureCheck;
  const structure = structuralIssues(doc);
  if (!coreCanCheck(doc) || (structure.length && doc.rods.length <= LIMITS.maxRods)) {
    // Loops and loose parts first (the core reports joint angles before them, and cannot
    // number a drawing with loose parts at all); same wording as the core's.
    result = { ok: false, errors: structure };
  } else if (validate) {
    try {
      result = readCheck(validate(JSON.stringify(figure)));
    } catch (error) {
      result = {
        ok: false,
        errors: [
          {
            kind: 'check',
            rod: null,
            node: null,
            message: `The figure could not be checked: ${errorMessage(error)}`,
          },
        ],
      };
    }
  } else {
    const issues = [...structure];
    if (doc.rods.length > LIMITS.maxRods) {
      issues.unshift({
        kind: 'tooManyRods',
        rod: null,
        node: null,
        message: `The figure has ${doc.rods.length} rods; at most ${LIMITS.maxRods} are allowed.`,
      });
    } else if (!issues.length && !topologyOf(doc.rods, doc.reference, doc.nodes.length)) {
      issues.push({ kind: 'structure', rod: null, node: null, message: 'The rods do not form one tree.' });
    }
    result = { ok: issues.length === 0, errors: issues };
  }
  if (result.ok) {
    const schema = parseFigure(figure);
    if (!schema.ok) result = { ok: false, errors: [{ kind: 'schema', rod: null, node: null, message: capitalise(schema.error) }] };
  }
  return result;
}

/** Rods and nodes an error list points at (too many rods: the rods past the limit). */
export function offenders(check: FigureCheck, rodCount: number): { rods: Set<number>; nodes: Set<number> } {
  const rods = new Set<number>();
  const nodes = new Set<number>();
  for (const e of check.errors) {
    if (e.rod !== null) rods.add(e.rod);
    if (e.node !== null) nodes.add(e.node);
    if (e.kind === 'tooManyRods') for (let i = LIMITS.maxRods; i < rodCount; i++) rods.add(i);
  }
  return { rods, nodes };
}

function capitalise(s: string): string {
  const t = s.charAt(0).toUpperCase() + s.slice(1);
  return /[.!?]$/.test(t) ? t : `${t}.`;
}
