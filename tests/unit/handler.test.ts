import { describe, expect, it } from 'vitest';
import { canonicalJson, createCoreHandler, presetFigureName } from '../../web/src/workers/handler';
import { makeRequest } from '../../web/src/workers/protocol';
import { fakeCoreModule } from '../support/fakes';

describe('createCoreHandler', () => {
  it('refuses work before init, then serves requests in order', async () => {
    const handle = createCoreHandler(() => fakeCoreModule());
    const early = await handle(makeRequest(1, 'figure', {}));
    expect(early.message).toMatchObject({ type: 'failure', id: 1, failure: { stage: 'request' } });

    const replies = await Promise.all([
      handle(makeRequest(2, 'init', {})),
      handle(makeRequest(3, 'randomGenome', { seed: 5 })),
      handle(makeRequest(4, 'evaluate', { genome: new Float64Array([1, 1]) })),
    ]);
    expect(replies.map((r) => r.message.type)).toEqual(['result', 'result', 'result']);
    const genome = replies[1]!;
    expect(genome.message).toMatchObject({ id: 3, method: 'randomGenome' });
    // The result's buffers are listed for transfer.
    expect(genome.transfer).toHaveLength(1);
  });

  it('loads the core once across several inits', async () => {
    let loads = 0;
    const handle = createCoreHandler(() => {
      loads++;
      return fakeCoreModule();
    });
    await handle(makeRequest(1, 'init', {}));
    await handle(makeRequest(2, 'init', { configJson: '{"figure":{"id":"tri"}}' }));
    expect(loads).toBe(1);
  });

  it('reports a loader failure that is not a CoreLoadError as a compile failure', async () => {
    const handle = createCoreHandler(() => Promise.reject(new Error('CompileError: bad magic number')));
    const reply = await handle(makeRequest(1, 'init', {}));
    expect(reply.message).toMatchObject({ type: 'failure', failure: { stage: 'wasm-compile', message: 'CompileError: bad magic number' } });
  });
});

describe('presetFigureName', () => {
  const presets = JSON.stringify({
    figures: [
      { id: 'lamp', name: 'Lamp', figure: { rods: [1, 2], ref: 0 } },
      { id: 'star', name: 'Mr. Star-Man', figure: { rods: [1, 2, 3], ref: 0 } },
    ],
  });
  it('finds the preset whatever the key order', () => {
    expect(presetFigureName(presets, JSON.stringify({ figure: { ref: 0, rods: [1, 2, 3] } }))).toBe('Mr. Star-Man');
  });
  it('prefers the name the figure itself carries', () => {
    expect(presetFigureName(presets, JSON.stringify({ figure: { name: 'Custom', rods: [1, 2, 3], ref: 0 } }))).toBe('Custom');
  });
  it('gives null for a custom figure or unreadable text', () => {
    expect(presetFigureName(presets, JSON.stringify({ figure: { rods: [9], ref: 0 } }))).toBeNull();
    expect(presetFigureName('not json', '{}')).toBeNull();
  });
  it('canonicalJson ignores key order but not array order', () => {
    expect(canonicalJson({ b: 1, a: { d: 2, c: 3 } })).toBe(canonicalJson({ a: { c: 3, d: 2 }, b: 1 }));
    expect(canonicalJson([1, 2])).not.toBe(canonicalJson([2, 1]));
  });
});
