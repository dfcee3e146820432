/** What the app keeps across reloads: curves packed exactly, results and work read back checked, runs under way brought back stopped. */
import { describe, expect, it } from 'vitest';
import { runSpecFor } from '../../web/src/app/catalog';
import { packCurve, parseWork, restoredFrom, resultsOf, unpackCurve, KEEP_VERSION } from '../../web/src/app/keep';
import { parseSavedHistory } from '../../web/src/editor/saved';
import { figureToDoc } from '../../web/src/editor/model';
import { catalog, ready, run } from '../support/app-state';
import { STAR_MAN } from '../support/shared-state';

describe('curves', () => {
  it('pack to their steps and unpack bit for bit', () => {
    const values = Float64Array.from([-Infinity, -Infinity, 0.25, 0.25, 0.5, 0.5, 0.5, 0.1 + 0.2, 0.1 + 0.2, 2]);
    const packed = packCurve(values);
    expect(packed.x).toHaveLength(5);
    expect(Array.from(unpackCurve(packed)!)).toEqual(Array.from(values));
    expect(unpackCurve(packCurve([]))).toEqual(new Float64Array(0));
    expect(unpackCurve({ n: 3, x: [2, 1], y: [1, 2] })).toBeNull();
    expect(unpackCurve({ n: 2, x: [1], y: [1], extra: 1 })).toEqual(Float64Array.from([1, 1]));
    expect(unpackCurve(null)).toBeNull();
  });
});

describe('results', () => {
  const started = () => {
    const s = ready();
    const spec = runSpecFor(catalog, s.evolve.form);
    return run(
      s,
      { type: 'evolve-started', id: 'run-1', spec, at: 1000 },
      { type: 'evolve-curve', id: 'run-1', start: 0, values: [-Infinity, 0.5, 0.5, 0.75] },
      { type: 'evolve-best', id: 'run-1', best: { genome: Float64Array.from([0.1, 0.2]), fitness: 0.75, evaluations: 4 } },
      {
        type: 'evolve-progress',
        progress: { id: 'run-1', evaluations: 4, budget: spec.budget, bestFitness: 0.75, invalid: 1, evalsPerSecond: 10 },
      },
    );
  };

  it('a run under way comes back stopped, with its best so far and curve, and says so', () => {
    const s = started();
    const record = structuredClone(resultsOf(s, 3, 5000));
    const r = restoredFrom(record, 3)!;
    expect(r.run!.status).toBe('stopped');
    expect(r.run!.best!.genome).toEqual(Float64Array.from([0.1, 0.2]));
    expect(r.run!.curve.length).toBe(4);
    expect(r.notices[0]).toMatch(/stopped after 4 of 10,000 evaluations; its best so far \(fitness 0\.7500\) is kept/);
    const back = run(ready(), { type: 'keep-results', restored: r, at: 6000 });
    expect(back.evolve.run!.id).toBe('run-1');
    expect(back.evolve.started).toBe(1);
    // A run started before the record was read is not replaced.
    const busy = run(ready(), { type: 'evolve-started', id: 'run-1', spec: s.evolve.run!.spec, at: 1 });
    expect(run(busy, { type: 'keep-results', restored: r, at: 6000 }).evolve.run!.status).toBe('running');
  });

  it('results of another version or other physics are not brought back', () => {
    const record = resultsOf(started(), 3, 5000);
    expect(restoredFrom(record, 4)).toBeNull();
    expect(restoredFrom({ ...record, v: KEEP_VERSION + 1 }, 3)).toBeNull();
    expect(restoredFrom('junk', 3)).toBeNull();
  });
});

describe('work', () => {
  it('comes back with each field checked against the catalogue', () => {
    const s = run(ready(), { type: 'compare-form', patch: { presets: ['SPHC-1'], runs: 3 } }, { type: 'tab', tab: 'compare' });
    const work = {
      v: KEEP_VERSION,
      savedAt: 1,
      tab: s.tab,
      compare: { form: { ...s.compare.form, presets: ['SPHC-1', 'GONE'], budget: -5 }, hidden: ['x'], logX: true, targets: [1, 2] },
      atlas: { form: { ...s.atlas.form, budget: 1e12, grid: { x: 1 } } },
      editor: null,
    };
    const w = parseWork(JSON.parse(JSON.stringify(work)), catalog)!;
    expect(w.compare.form.presets).toEqual(['SPHC-1']);
    expect(w.compare.form.runs).toBe(3);
    expect(w.compare.form.budget).toBe(40_000);
    expect(w.atlas.form.budget).toBe(20_000);
    expect(w.atlas.form.grid).toEqual(ready().atlas.form.grid);
    const back = run(ready(), { type: 'keep-work', work: w });
    expect(back.tab).toBe('compare');
    expect(back.compare.logX).toBe(true);
    expect(back.compare.targets).toEqual([1, 2]);
    expect(parseWork({ v: 99 }, catalog)).toBeNull();
  });

  it('an undo history comes back without the steps that cannot be read', () => {
    const doc = figureToDoc(structuredClone(STAR_MAN));
    const step = { doc, figure: STAR_MAN };
    const moved = { doc: { ...doc, nodes: doc.nodes.map((p, i) => (i === 1 ? { x: p.x + 0.1, y: p.y } : p)) }, figure: STAR_MAN };
    const h = parseSavedHistory({ past: [step, { doc: { nodes: 'x' } }, moved], present: moved, future: [step] })!;
    expect(h.past).toHaveLength(1);
    expect(h.future).toHaveLength(1);
    // A drawing read back keeps its figure's exact numbers.
    expect(parseSavedHistory({ past: [], present: step, future: [] })!.present.figure.rods).toEqual(STAR_MAN.rods);
    expect(parseSavedHistory({ present: { doc: { ...doc, reference: 99 } } })).toBeNull();
    expect(parseSavedHistory(null)).toBeNull();
  });
});
