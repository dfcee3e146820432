/**
 * The editing and sharing state: edits become the catalogue's custom entries and the
 * Evolve form's choice, the editors follow the form, an opened shared state sets the
 * catalogue and the form (with warnings for what the form cannot take), and the app's
 * state as a link carries it.
 */
import { describe, expect, it } from 'vitest';
import { runSpecFor } from '../../web/src/app/catalog';
import { CUSTOM_FIGURE, CUSTOM_PROBLEM } from '../../web/src/app/editor';
import { replayNotice, sharedPartsChanged, sharedStateOf } from '../../web/src/app/sharing';
import { initialState, update, type AppState } from '../../web/src/app/state';
import { canonicalJson } from '../../web/src/config/canonical';
import type { Figure, Fitness } from '../../web/src/config/schema';
import type { FigureCheck } from '../../web/src/editor/check';
import { CLEARANCE, catalog, JUMP, LAMP, ready, run } from '../support/app-state';
import { PHYSICS, sampleState, STAR_MAN } from '../support/shared-state';

const OK: FigureCheck = { ok: true, errors: [] };
const LOOP: FigureCheck = {
  ok: false,
  errors: [
    { kind: 'cycle', rod: 3, node: null, message: 'Rod 3 closes a loop: nodes 2 and 3 are already connected. Figures must be trees.' },
  ],
};
const tripod = (name = 'Tripod'): Figure => ({ ...structuredClone(STAR_MAN), name, rods: STAR_MAN.rods.slice(0, 3) });
const airtime: Fitness = {
  terms: [
    { term: 'clearance', weight: 1 },
    { term: 'airtime', weight: 0.5 },
  ],
};

const entry = (s: AppState, id: string) => s.catalog!.figures.find((f) => f.id === id);
const problem = (s: AppState, id: string) => s.catalog!.problems.find((p) => p.id === id);

describe('editor state', () => {
  it('shows the Evolve form’s figure and fitness once the catalogue is known', () => {
    const s = ready();
    expect(initialState.editor).toEqual({ figure: null, fitness: null });
    expect(s.editor.figure).toEqual({ json: entry(s, 'star-man')!.figure, check: null, custom: false, byEditor: false });
    expect(s.editor.figure!.json).toBe(entry(s, 'star-man')!.figure);
    expect(s.editor.fitness).toEqual({ json: CLEARANCE, custom: false, byEditor: false });
  });

  it('makes a valid drawing the custom figure the form selects, replacing it on the next edit', () => {
    let s = run(ready(), { type: 'editor-figure', figure: tripod(), check: OK });
    const custom = entry(s, CUSTOM_FIGURE)!;
    expect(custom).toMatchObject({ name: 'Tripod (edited)', rods: 3 });
    expect(custom.figure).toEqual(tripod());
    expect(s.evolve.form.figure).toBe(CUSTOM_FIGURE);
    expect(s.editor.figure).toEqual({ json: custom.figure, check: OK, custom: true, byEditor: true });
    expect(s.editor.figure!.json).toBe(custom.figure);

    s = run(s, { type: 'editor-figure', figure: { ...tripod(), name: '' }, check: OK });
    expect(s.catalog!.figures.map((f) => f.id)).toEqual(['star-man', 'lamp', CUSTOM_FIGURE]);
    expect(entry(s, CUSTOM_FIGURE)!.name).toBe('Edited figure');
  });

  it('keeps the last valid figure in the form while the drawing is invalid, and records the check', () => {
    const before = run(ready(), { type: 'editor-figure', figure: tripod(), check: OK });
    const s = run(before, { type: 'editor-figure', figure: tripod('Loop'), check: LOOP });
    expect(s.catalog).toBe(before.catalog);
    expect(s.evolve.form).toBe(before.evolve.form);
    expect(s.editor.figure!.json).toBe(before.editor.figure!.json);
    expect(s.editor.figure!.check).toEqual(LOOP);
    expect(s.editor.figure!.byEditor).toBe(true);
  });

  it('selects a problem preset for a fitness that is one (in any key order), else a custom problem', () => {
    const start = ready();
    let s = run(start, { type: 'editor-fitness', fitness: { terms: [{ weight: 1, term: 'maxHeight' }] } });
    expect(s.evolve.form.problem).toBe('jump');
    expect(s.catalog).toBe(start.catalog);
    expect(s.editor.fitness).toEqual({ json: JUMP, custom: false, byEditor: true });

    s = run(s, { type: 'editor-fitness', fitness: airtime });
    expect(s.evolve.form.problem).toBe(CUSTOM_PROBLEM);
    expect(problem(s, CUSTOM_PROBLEM)).toMatchObject({
      name: 'Custom fitness',
      description: '1 × highest clearance of the lowest node (m) + 0.5 × time in the air (s)',
      fitness: airtime,
    });
    expect(s.editor.fitness).toEqual({ json: airtime, custom: true, byEditor: true });
  });

  it('follows the Evolve form to another figure or problem, and back to the custom one', () => {
    const edited = run(
      ready(),
      { type: 'editor-figure', figure: tripod(), check: LOOP },
      { type: 'editor-figure', figure: tripod(), check: OK },
    );
    let s = run(edited, { type: 'evolve-form', patch: { figure: 'lamp', problem: 'jump' } });
    expect(s.editor.figure).toEqual({ json: LAMP, check: null, custom: false, byEditor: false });
    expect(s.editor.fitness).toEqual({ json: JUMP, custom: false, byEditor: false });
    s = run(s, { type: 'evolve-form', patch: { figure: CUSTOM_FIGURE } });
    expect(s.editor.figure).toEqual({ json: tripod(), check: null, custom: true, byEditor: false });
    // Other changes leave the editors alone.
    const seeded = run(edited, { type: 'evolve-form', patch: { seed: 9 } }, { type: 'tab', tab: 'watch' });
    expect(seeded.editor).toBe(edited.editor);
  });

  it('does nothing before the catalogue is known', () => {
    expect(update(initialState, { type: 'editor-figure', figure: tripod(), check: OK })).toEqual(initialState);
    expect(update(initialState, { type: 'editor-fitness', fitness: airtime })).toEqual(initialState);
  });
});

describe('opening a shared state', () => {
  it('selects the presets it is, takes its physics, seed, budget and algorithm, and shows its figure afresh', () => {
    const start = run(ready(), { type: 'editor-figure', figure: tripod(), check: LOOP });
    const shared = sampleState({ algorithm: { preset: 'sphc-1' }, seed: 7, budget: 400 });
    shared.config.fitness = JUMP;
    shared.config.physics = { ...PHYSICS, dt: 0.001 };
    const s = update(start, { type: 'share-open', shared, at: 5 });
    expect(s.evolve.form).toMatchObject({ figure: 'star-man', problem: 'jump', algorithm: 'SPHC-1', seed: 7, budget: 400 });
    expect(s.catalog!.physics).toEqual({ ...PHYSICS, dt: 0.001 });
    expect(s.catalog!.figures.map((f) => f.id)).toEqual(['star-man', 'lamp']);
    expect(s.catalog!.problems.map((p) => p.id)).toEqual(['jump', 'clearance']);
    expect(s.notices).toEqual([]);
    // The same preset as before, but the invalid drawing gives way to it.
    expect(s.editor.figure).toEqual({ json: STAR_MAN, check: null, custom: false, byEditor: false });
    expect(s.editor.figure).not.toBe(start.editor.figure);
  });

  it('adds what is not a preset as custom entries and warns of what the form cannot take', () => {
    const shared = sampleState({
      algorithm: { preset: 'XYZ-9' },
      budget: 2_000_000,
      config: { ...sampleState().config, figure: tripod('Shared') },
    });
    const s = update(ready(), { type: 'share-open', shared, at: 5 });
    expect(s.evolve.form).toMatchObject({ figure: CUSTOM_FIGURE, problem: CUSTOM_PROBLEM, algorithm: 'EP2-1', budget: 2_000_000 });
    expect(entry(s, CUSTOM_FIGURE)).toMatchObject({ name: 'Shared (edited)', figure: tripod('Shared') });
    expect(problem(s, CUSTOM_PROBLEM)!.fitness).toEqual(shared.config.fitness);
    expect(s.editor.figure).toMatchObject({ custom: true, byEditor: false });
    expect(s.editor.fitness).toMatchObject({ custom: true, byEditor: false });
    expect(s.notices.map((n) => [n.level, n.text, n.at])).toEqual([
      ['warn', 'The algorithm preset “XYZ-9” is not known here; the Evolve form keeps EP2-1.', 5],
      [
        'warn',
        "The link's budget of 2,000,000 evaluations is more than a browser run allows (1,000,000); lower it in the Evolve form, or run the link with the CLI.",
        5,
      ],
    ]);
  });

  it('names an algorithm given by its parameters after the preset it equals, else keeps the form’s', () => {
    const same = update(ready(), {
      type: 'share-open',
      shared: sampleState({ algorithm: { population: 10, algorithm: 'sphc', mutationRate: 1, reseedInterval: 100 } as never }),
      at: 1,
    });
    expect(same.evolve.form.algorithm).toBe('SPHC-1');
    expect(same.notices).toEqual([]);
    const other = update(ready(), {
      type: 'share-open',
      shared: sampleState({ algorithm: { algorithm: 'sphc', population: 12 } as never }),
      at: 1,
    });
    expect(other.evolve.form.algorithm).toBe('EP2-1');
    expect(other.notices[0]!.text).toContain('(sphc with its own parameters) is not one of the presets');
  });

  it('changes nothing before the catalogue is known', () => {
    expect(update(initialState, { type: 'share-open', shared: sampleState(), at: 1 })).toBe(initialState);
  });

  it('records how the page’s link fared and what an opened controller scores here', () => {
    let s = run(ready(), { type: 'share-link', link: 'refused' });
    expect(s.share).toEqual({ link: 'refused', replay: null });
    s = run(s, { type: 'share-replayed', fitness: 0.5, recorded: 0.5, madeWith: 3, at: 9 });
    expect(s.share.replay).toEqual({ fitness: 0.5, recorded: 0.5 });
    expect(s.notices.at(-1)).toMatchObject({
      level: 'info',
      text: 'The shared controller scores 0.5 here — exactly as when it was shared.',
      at: 9,
    });
    s = run(s, { type: 'share-replayed', fitness: 0.25, recorded: 0.5, madeWith: 2, at: 10 });
    expect(s.notices.at(-1)).toMatchObject({
      level: 'warn',
      text: 'The shared controller scores 0.25 here, but scored 0.5 when it was shared (with physics version 2; this app runs 3).',
    });
  });

  it('words a replay without a recorded fitness, and one the physics refused', () => {
    expect(replayNotice(1.23456, null, 3, 3)).toEqual({ level: 'info', text: 'The shared controller scores 1.2346 here.' });
    expect(replayNotice(Number.NEGATIVE_INFINITY, null, 3, 3).text).toBe(
      'The shared controller is invalid here (the physics refused the motion).',
    );
    expect(replayNotice(0.25, 0.5, 3, 3).text).toBe('The shared controller scores 0.25 here, but scored 0.5 when it was shared.');
  });
});

describe('the shared state of the app', () => {
  it('is the Evolve form’s choice, and opens back to the same choice in a fresh app', () => {
    expect(sharedStateOf(run(initialState, { type: 'catalog', catalog }), false)).toBeNull(); // no core yet
    const edited = run(
      ready(),
      { type: 'editor-figure', figure: tripod(), check: OK },
      { type: 'editor-fitness', fitness: airtime },
      { type: 'evolve-form', patch: { seed: 31, budget: 500, algorithm: 'SPHC-1' } },
    );
    const shared = sharedStateOf(edited, true)!;
    expect(shared).toMatchObject({ v: 2, physicsVersion: 3, algorithm: { preset: 'SPHC-1' }, seed: 31, budget: 500 });
    expect(shared.config.figure).toEqual(tripod());
    expect(shared.config.fitness).toEqual(airtime);
    expect(shared.genome).toBeUndefined();

    const opened = update(ready(), { type: 'share-open', shared, at: 1 });
    expect(opened.evolve.form).toEqual(edited.evolve.form);
    expect(canonicalJson(sharedStateOf(opened, true))).toBe(canonicalJson(shared));
  });

  it('carries the best controller of the run the form still describes, or the one Watch replays', () => {
    const s0 = ready();
    const spec = runSpecFor(s0.catalog!, s0.evolve.form);
    const genome = new Float64Array([0.5, -0, 2]);
    const s = run(
      s0,
      { type: 'evolve-started', id: 'run-1', spec, at: 0 },
      { type: 'evolve-best', id: 'run-1', best: { genome, fitness: 0.75, evaluations: 10 } },
    );
    expect(sharedStateOf(s, true)).toMatchObject({ genome: [0.5, -0, 2], fitness: 0.75, seed: 0 });
    expect(sharedStateOf(s, false)!.genome).toBeUndefined();
    // Another seed in the form: the run no longer matches, the link carries the form.
    const moved = update(s, { type: 'evolve-form', patch: { seed: 4 } });
    expect(sharedStateOf(moved, true)).toMatchObject({ seed: 4 });
    expect(sharedStateOf(moved, true)!.genome).toBeUndefined();
    // Watch replays a controller for the form's configuration: re-sharing keeps it.
    const watched = update(moved, {
      type: 'watch-load',
      source: { origin: 'link', label: 'x', genome, config: spec.config, fitness: 0.75, noTouch: [1] },
      trace: null,
      error: null,
      fitnessText: '',
    });
    expect(sharedStateOf(watched, true)).toMatchObject({ genome: [0.5, -0, 2], fitness: 0.75, seed: 4 });
  });

  it('changes with the form, the catalogue, the run’s best or Watch’s controller — not with progress ticks', () => {
    const s0 = ready();
    const s1 = run(s0, { type: 'evolve-started', id: 'run-1', spec: runSpecFor(s0.catalog!, s0.evolve.form), at: 0 });
    expect(sharedPartsChanged(s0, s1)).toBe(true);
    const tick = update(s1, {
      type: 'evolve-progress',
      progress: { id: 'run-1', evaluations: 40, budget: 10_000, bestFitness: 0.5, invalid: 1, evalsPerSecond: 400 },
    });
    expect(sharedPartsChanged(s1, tick)).toBe(false);
    expect(sharedPartsChanged(tick, update(tick, { type: 'editor-fitness', fitness: airtime }))).toBe(true);
  });
});
