/**
 * Words for people: every refusal a person can meet — a bad link (schema or core), a bad
 * gallery file, a bad archive file — reads as a sentence with no "undefined", no schema
 * path ("figure.rods[0].mass"), no validator jargon ("Invalid key", "is required"), no
 * stale link version and no doubled full stop. The link version in the words is the
 * schema's own.
 */
import 'fake-indexeddb/auto';
import * as pkg from '@core/evomotion_core.js';
import { deflateSync, strToU8 } from 'fflate';
import { describe, expect, it } from 'vitest';
import { replayNotice } from '../../web/src/app/sharing';
import { parseArchiveFile } from '../../web/src/config/archive';
import { encodeBase64Url } from '../../web/src/config/base64url';
import { SCHEMA_VERSION } from '../../web/src/config/schema';
import { encodeShareUrl } from '../../web/src/config/share';
import { checkLink } from '../../web/src/config/startup';
import { coreWords } from '../../web/src/config/words';
import { openGallery } from '../../web/src/gallery/store';
import { loadCoreNode } from '../../web/src/wasm/node';
import { sampleState } from '../support/shared-state';

// Loaded before the cases are built (they carry the core's physics version).
loadCoreNode();

const BASE = 'https://example.org/app/';

/** What no message a person reads may hold. */
function expectPlainWords(message: string): void {
  expect(message).not.toMatch(/undefined/);
  expect(message).not.toMatch(/\b[a-z]\w*(\.\w+)*\[\d+\]/); // a schema path: rods[0], figure.rods[3]
  expect(message).not.toMatch(/\b(config|figure|fitness|physics|state)\.[a-z]/); // figure.name, config.physics
  expect(message).not.toMatch(/Invalid (key|type|value|length)|Expected .* but received/);
  expect(message).not.toMatch(/\bis required\b/);
  expect(message).not.toMatch(/\.\.(\s|$)|\)\.\./);
  for (const m of message.matchAll(/#share=v(\d+)\./g)) expect(Number(m[1])).toBe(SCHEMA_VERSION);
  expect(message.length).toBeGreaterThan(10);
}

/** A link carrying `json` as version `version` (bypassing the encoder's own checks). */
const rawLink = (json: unknown, version: number = SCHEMA_VERSION): string =>
  `${BASE}#share=v${version}.${encodeBase64Url(deflateSync(strToU8(JSON.stringify(json))))}`;

const good = sampleState({ physicsVersion: pkg.physics_version() });
const { v: _v, ...noVersion } = good;

const BAD_LINKS: [string, string][] = [
  ['no payload', `${BASE}#share=`],
  ['no version prefix', `${BASE}#share=abc`],
  ['cut off', encodeShareUrl(good, BASE).slice(0, -30)],
  ['no v field', rawLink(noVersion)],
  ['v field disagrees', rawLink({ ...good, v: 1 })],
  ['newer version', rawLink(good, SCHEMA_VERSION + 1)],
  ['missing config', rawLink({ ...good, config: undefined })],
  ['unknown field', rawLink({ ...good, extra: 1 })],
  [
    'a rod mass below the limit',
    rawLink({
      ...good,
      config: {
        ...good.config,
        figure: { ...good.config.figure, rods: good.config.figure.rods.map((r, i) => (i === 2 ? { ...r, mass: -1 } : r)) },
      },
    }),
  ],
  [
    'a rod without a mass',
    rawLink({
      ...good,
      config: {
        ...good.config,
        figure: { ...good.config.figure, rods: good.config.figure.rods.map((r, i) => (i === 1 ? { ...r, mass: undefined } : r)) },
      },
    }),
  ],
  ['a name of the wrong type', rawLink({ ...good, config: { ...good.config, figure: { ...good.config.figure, name: 42 } } })],
  ['an algorithm without its rates', rawLink({ ...good, algorithm: { algorithm: 'gga', population: 40 } })],
  [
    'an algorithm with a rate out of range',
    rawLink({ ...good, algorithm: { algorithm: 'gga', population: 40, mutationRate: 2, crossoverRate: 0.5 } }),
  ],
  ['a genome of the wrong length', encodeShareUrl({ ...good, genome: [0.5, 0.25], fitness: 1 }, BASE)],
  ['a budget that is text', rawLink({ ...good, budget: 'lots' })],
];

describe('refusals read as sentences for people', () => {
  it.each(BAD_LINKS)('a bad link: %s', (_what, link) => {
    const checked = checkLink(link, pkg);
    expect('problem' in checked).toBe(true);
    if ('problem' in checked) expectPlainWords(checked.problem);
  });

  it('the link format the words ask for is the schema version', () => {
    const checked = checkLink(`${BASE}#share=abc`, pkg);
    expect('problem' in checked && checked.problem).toContain(`#share=v${SCHEMA_VERSION}.`);
  });

  it('the core refusals name algorithms and parameters as people do', () => {
    expect(coreWords('gga: mutationRate is required')).toBe('the Generational GA settings lack the mutation rate');
    expect(coreWords('dga: demes is required')).toBe('the Distributed GA settings lack the demes');
    expect(coreWords('gga: mutationRate must be a probability in [0, 1] (got 2)')).toBe(
      'Generational GA: the mutation rate must be a probability in [0, 1] (got 2)',
    );
    expect(coreWords('rod 3: the mass must be positive')).toBe('rod 3: the mass must be positive');
  });

  it('a bad gallery file', async () => {
    const g = await openGallery({ name: 'messages-test' });
    const files = [
      '{"entries": []}',
      '{"format": "evomotion-gallery"}',
      '{"format": "evomotion-gallery", "version": 1, "entries": [{"id": "x"}]}',
      '{"format": "evomotion-gallery", "version": 9, "entries": []}',
      'not json',
      '[1, 2, 3]',
    ];
    for (const text of files) {
      const report = await g.importJson(text);
      expect(report.rejected.length).toBeGreaterThan(0);
      for (const m of report.rejected) expectPlainWords(m);
    }
    g.close();
  });

  it('a bad archive file', () => {
    for (const text of ['{}', '{"format": "evomotion-archive"}', '{"format": "evomotion-archive", "version": 1, "grid": {}}', '[]']) {
      const parsed = parseArchiveFile(text);
      expect(parsed.ok).toBe(false);
      if (!parsed.ok) expectPlainWords(parsed.error);
    }
  });

  it('a controller opened from the gallery is said to be saved, not shared', () => {
    expect(replayNotice(0.5, 0.5, 3, 3, 'gallery').text).toBe('The saved controller scores 0.5 here — exactly as when it was saved.');
    expect(replayNotice(0.5, 0.5, 3, 3).text).toBe('The shared controller scores 0.5 here — exactly as when it was shared.');
  });
});
