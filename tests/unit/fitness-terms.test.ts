/** The fitness catalogue's words, new terms and preset matching (no DOM). */
import { describe, expect, it } from 'vitest';
import { parseFitness } from '../../web/src/config/schema';
import { DEFAULT_PROBLEMS, matchProblem } from '../../web/src/editor/fitness-editor';
import { describeFitness, explainFitness, newTerm, TERM_CATALOGUE, withKind } from '../../web/src/editor/terms';
import { checkFigure, offenders, readCheck } from '../../web/src/editor/check';
import { addRod, docToFigure, newDoc } from '../../web/src/editor/model';

describe('fitness terms', () => {
  it('every catalogue term makes a valid fitness on its own', () => {
    for (const t of TERM_CATALOGUE) expect(parseFitness({ terms: [newTerm(t.kind)] }).ok, t.kind).toBe(true);
    expect(TERM_CATALOGUE.map((t) => t.kind)).toEqual([
      'maxHeight',
      'distance',
      'clearance',
      'airtime',
      'leap',
      'rotation',
      'meanSpeed',
      'effort',
      'noTouch',
    ]);
  });

  it('changing a kind keeps the weight and resets the parameters', () => {
    const t = withKind({ term: 'maxHeight', weight: 3 }, 'rotation');
    expect(t).toEqual({ term: 'rotation', weight: 3, direction: 1, uprightOnly: false, uprightTolerance: Math.PI / 4 });
  });

  it('says the fitness in words', () => {
    const walk = DEFAULT_PROBLEMS[1]!.fitness;
    expect(describeFitness(walk)).toBe(
      '1 × distance travelled to the right (m) − 0.5 × seconds a must-not-touch node spends on the ground',
    );
    expect(explainFitness(walk)).toBe(
      'Higher is better: reward distance travelled to the right (m), penalise seconds a must-not-touch node spends on the ground (× 0.5).',
    );
  });

  it('recognises the presets whatever the defaults look like', () => {
    expect(
      matchProblem(
        {
          terms: [
            { term: 'distance', weight: 1 },
            { term: 'noTouch', weight: -0.5 },
          ],
        },
        DEFAULT_PROBLEMS,
      )?.id,
    ).toBe('walk');
    expect(matchProblem({ terms: [{ term: 'maxHeight', weight: 2 }] }, DEFAULT_PROBLEMS)).toBeNull();
  });
});

describe('figure checks without the core', () => {
  it('reads odd validator answers as one clear error', () => {
    expect(readCheck('not json').ok).toBe(false);
    expect(readCheck({ ok: true }).ok).toBe(false);
    expect(readCheck('{"ok":false,"errors":[{"kind":"cycle","rod":2,"node":null,"message":"Rod 2 closes a loop"}]}').errors[0]).toEqual({
      kind: 'cycle',
      rod: 2,
      node: null,
      message: 'Rod 2 closes a loop',
    });
  });

  it('flags too many rods and points at the ones past the limit', () => {
    let d = newDoc();
    for (let i = 0; i < 17; i++) d = addRod(d, d.nodes.length - 1, { x: i * 0.1 + 0.2, y: 1 + (i % 2) * 0.2 });
    expect(d.rods).toHaveLength(18);
    const check = checkFigure(d, docToFigure(d));
    expect(check.errors[0]).toMatchObject({ kind: 'tooManyRods' });
    expect([...offenders(check, d.rods.length).rods]).toEqual([16, 17]);
  });

  it('refuses a markup name through the schema', () => {
    const d = { ...newDoc(), name: '<b>bold</b>' };
    const check = checkFigure(d, docToFigure(d));
    expect(check.ok).toBe(false);
    expect(check.errors[0]!.message).toMatch(/markup/);
  });
});
