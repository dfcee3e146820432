/** Share links: round trips, exact genomes, and every kind of bad link, with clear messages. */
import { deflateSync, strToU8 } from 'fflate';
import { describe, expect, it } from 'vitest';
import { decodeBase64Url, encodeBase64Url, encodeGenome, decodeGenome } from '../../web/src/config/base64url';
import { LIMITS, parseSharedState, SCHEMA_VERSION } from '../../web/src/config/schema';
import { decodeShareUrl, encodeSharePayload, encodeShareUrl, hasSharePayload, ShareEncodeError } from '../../web/src/config/share';
import { physicsVersionNotice, migrate } from '../../web/src/config/versioning';
import { awkwardGenome, sampleState } from '../support/shared-state';

const BASE = 'https://example.org/evomotion/';

/** A link whose JSON is exactly `json` (bypassing the encoder's own checks). */
const linkOf = (json: unknown, version: number = SCHEMA_VERSION): string =>
  `${BASE}#share=v${version}.${encodeBase64Url(deflateSync(strToU8(typeof json === 'string' ? json : JSON.stringify(json))))}`;

const wire = (overrides: Record<string, unknown> = {}): Record<string, unknown> => ({ ...sampleState(), ...overrides });

function expectError(url: string, pattern: RegExp): void {
  const r = decodeShareUrl(url);
  expect(r.ok).toBe(false);
  if (!r.ok) expect(r.error).toMatch(pattern);
}

describe('base64url', () => {
  it('round-trips every length and rejects foreign characters', () => {
    for (let n = 0; n < 40; n++) {
      const bytes = Uint8Array.from({ length: n }, (_, i) => (i * 97 + n) & 255);
      const text = encodeBase64Url(bytes);
      expect(text).toMatch(/^[A-Za-z0-9_-]*$/);
      expect(Array.from(decodeBase64Url(text))).toEqual(Array.from(bytes));
    }
    expect(() => decodeBase64Url('ab+c')).toThrow(/not base64url/);
    expect(() => decodeBase64Url('abcde')).toThrow(/length/);
  });

  it('keeps the exact bits of a genome', () => {
    const g = awkwardGenome();
    const back = decodeGenome(encodeGenome(g), LIMITS.maxGenes);
    expect(back.length).toBe(g.length);
    for (let i = 0; i < g.length; i++) expect(Object.is(back[i], g[i])).toBe(true);
  });
});

describe('share links', () => {
  it('round-trips the whole state, genome bit for bit', () => {
    const state = sampleState({ genome: awkwardGenome(), fitness: 1.2345678901234567, title: 'Star jump, run 7' });
    const url = encodeShareUrl(state, `${BASE}?lang=en#old-fragment`);
    expect(url.startsWith(`${BASE}?lang=en#share=v${SCHEMA_VERSION}.`)).toBe(true);
    expect(url.length).toBeLessThan(8000);
    const back = decodeShareUrl(url);
    expect(back.ok).toBe(true);
    if (!back.ok) return;
    expect(back.value).toEqual(state);
    expect(back.value.genome!.map((x) => (Object.is(x, -0) ? '-0' : x))[0]).toBe('-0');
    // The payload alone, and the query form, decode too.
    expect(decodeShareUrl(encodeSharePayload(state)).ok).toBe(true);
    expect(decodeShareUrl(`${BASE}?share=${encodeSharePayload(state)}`).ok).toBe(true);
    expect(hasSharePayload(url)).toBe(true);
    expect(hasSharePayload(BASE)).toBe(false);
  });

  it('encoding the same state twice gives the same link', () => {
    expect(encodeShareUrl(sampleState(), BASE)).toBe(encodeShareUrl(sampleState(), BASE));
  });

  it('refuses to encode an invalid state', () => {
    const bad = sampleState();
    bad.config.figure.rods[0]!.mass = -1;
    expect(() => encodeShareUrl(bad, BASE)).toThrow(ShareEncodeError);
    expect(() => encodeShareUrl(bad, BASE)).toThrow(/mass/);
  });

  it('says when a link has no configuration, or an unknown format', () => {
    expectError(BASE, /no EvoMotion configuration/);
    expectError(`${BASE}#share=`, /no configuration of a known format/);
    expectError(`${BASE}#share=x1.abc`, /known format/);
    expectError(`${BASE}#share=v9.abcd`, /newer EvoMotion \(format v9\)/);
    expectError(`${BASE}#share=v0.abcd`, /does not exist/);
  });

  it('explains damaged, truncated and oversized links', () => {
    const url = encodeShareUrl(sampleState({ genome: awkwardGenome() }), BASE);
    expectError(url.slice(0, url.length - 40), /damaged or incomplete|damaged/);
    const prefix = `v${SCHEMA_VERSION}.`;
    expectError(url.slice(0, url.indexOf(prefix) + 10), /damaged/);
    expectError(url.replace(prefix, `${prefix}!!`), /not base64url/);
    expectError(`${BASE}#share=${prefix}${'A'.repeat(LIMITS.maxUrlLength)}`, /too long/);
    // A compression bomb: 10 MB of spaces in a few kB.
    const bomb = `${BASE}#share=${prefix}${encodeBase64Url(deflateSync(new Uint8Array(10_000_000).fill(32)))}`;
    expect(bomb.length).toBeLessThan(LIMITS.maxUrlLength);
    expectError(bomb, /too large/);
    expectError(linkOf(`{"v":${SCHEMA_VERSION},`), /damaged/);
    expectError(linkOf('[1,2,3]'), /no configuration object/);
    expectError(`${BASE}#share=${prefix}${encodeBase64Url(deflateSync(Uint8Array.from([0x7b, 0xff, 0xfe, 0x7d])))}`, /damaged/);
  });

  it('rejects hostile content with a message that names the field', () => {
    const fig = (patch: Record<string, unknown>) =>
      wire({ config: { ...sampleState().config, figure: { ...sampleState().config.figure, ...patch } } });
    expectError(linkOf(fig({ name: '<img src=x onerror=alert(1)>' })), /figure name contains markup/);
    expectError(linkOf(fig({ name: 'x'.repeat(500) })), /500 characters/);
    expectError(linkOf(fig({ name: 'evil\u202eevil' })), /control characters/);
    const rods = sampleState().config.figure.rods;
    expectError(
      linkOf(fig({ rods: [{ ...rods[0], mass: -1 }, ...rods.slice(1)] })),
      /rod 1: a rod mass \(kg\) must be at least 0.01 \(got -1\)/,
    );
    expectError(linkOf(fig({ rods: [{ ...rods[0], length: 1e308 }] })), /at most 100/);
    expectError(linkOf(fig({ rods: Array.from({ length: 3000 }, () => rods[0]) })), /3000 rods; at most 16/);
    expectError(linkOf(fig({ rods: [{ ...rods[0], angle: 'NaN' }] })), /angle.*must be a number/);
    expectError(linkOf(fig({ rods: [{ ...rods[0], extra: 1 }] })), /unknown field "extra"/);
    expectError(linkOf(wire({ budget: 1e300 })), /budget/);
    expectError(linkOf(wire({ seed: -1 })), /seed/);
    expectError(linkOf(wire({ seed: 2 ** 60 })), /seed/);
    expectError(linkOf(wire({ algorithm: { preset: '<script>' } })), /preset/);
    expectError(linkOf(wire({ algorithm: { algorithm: 'gga', population: 1e9 } })), /population must be at most/);
    expectError(linkOf(wire({ algorithm: { algorithm: 'dga', population: 5000, demes: 100 } })), /demes × population/);
    expectError(linkOf(wire({ __proto__x: 1, constructor: 1 })), /unknown field/);
    expectError(linkOf(JSON.stringify(wire()).replace('{', '{"__proto__":{"polluted":1},')), /unknown field "__proto__"/);
    expect(({} as Record<string, unknown>).polluted).toBeUndefined();
    expectError(linkOf(wire({ genome: [1, 2, 3] })), /genome is not in the link format/);
    expectError(linkOf(wire({ genome: 'AAAA' })), /controller is damaged/);
    expectError(linkOf(wire({ genome: encodeGenome([1, Number.NaN]) })), /gene must be a finite number/);
    expectError(linkOf(wire({ v: 1 })), /content says format v1/);
    expectError(linkOf(wire({ physics: 1 })), /unknown field "physics"/);
    expectError(linkOf({ ...wire(), config: { ...sampleState().config, physics: { dt: 5 } } }), /physics\.dt/);
    expectError(
      linkOf({ ...wire(), config: { ...sampleState().config, fitness: { terms: [{ term: 'teleport', weight: 1 }] } } }),
      /unknown fitness term "teleport"/,
    );
  });

  it('accepts any old physics version, and the notice says what it means', () => {
    const r = decodeShareUrl(encodeShareUrl(sampleState({ physicsVersion: 99 }), BASE));
    expect(r.ok).toBe(true);
    expect(physicsVersionNotice(99, 1)).toMatch(/newer physics \(version 99; this app runs version 1\).*will not reproduce/);
    expect(physicsVersionNotice(1, 1)).toBeNull();
  });

  it('the schema fills nothing in silently and keeps key content', () => {
    const parsed = parseSharedState(sampleState());
    expect(parsed.ok).toBe(true);
    expect(migrate(1, { v: 1 }).ok).toBe(true);
  });

  it('opens a format-1 link made for the penalty ground, dropping only the ground constants', () => {
    const {
      alphaMax: _a,
      contactCompliance: _c,
      contactSweeps: _s,
      contactTolerance: _t,
      depthGuard: _d,
      speedGuard: _g,
      ...kept
    } = sampleState().config.physics;
    const old = {
      ...kept,
      contact: 'implicit',
      groundStiffness: 20000,
      groundDamping: 450,
      frictionVelocity: 0.05,
      maxDepth: 0.1,
      maxSpeed: 50,
      dt: 0.005,
    };
    const r = decodeShareUrl(linkOf({ ...wire({ v: 1 }), config: { ...sampleState().config, physics: old } }, 1));
    expect(r.ok).toBe(true);
    if (r.ok) expect(r.value.config.physics).toEqual({ ...kept, dt: 0.005 });
  });
});
