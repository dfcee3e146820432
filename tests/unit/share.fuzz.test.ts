/**
 * Fuzz: well over 10,000 mutated links through the decoder (fast-check). The decoder
 * must never throw, must always answer {ok, value} or {ok: false, error: sentence}, and
 * whatever it accepts must satisfy the schema's caps.
 */
import fc from 'fast-check';
import { deflateSync, strToU8 } from 'fflate';
import { describe, expect, it } from 'vitest';
import { encodeBase64Url } from '../../web/src/config/base64url';
import { LIMITS, parseSharedState } from '../../web/src/config/schema';
import { decodeShareUrl, encodeShareUrl, type DecodeResult } from '../../web/src/config/share';
import { awkwardGenome, sampleState } from '../support/shared-state';

const BASE = 'https://example.org/app/';
const VALID = [
  encodeShareUrl(sampleState(), BASE),
  encodeShareUrl(sampleState({ genome: awkwardGenome(), fitness: 0.75, title: 'Run 3' }), BASE),
  encodeShareUrl(
    sampleState({ algorithm: { algorithm: 'dga', population: 40, demes: 5, mutationRate: 0.1, crossoverRate: 0.6, migrationRate: 0.05 } }),
    BASE,
  ),
];

let calls = 0;
/** Decodes and checks the answer's shape and, if accepted, the caps. */
function checkDecode(url: string): DecodeResult {
  calls++;
  let r: DecodeResult;
  try {
    r = decodeShareUrl(url);
  } catch (error) {
    throw new Error(`decodeShareUrl threw on ${JSON.stringify(url.slice(0, 200))}: ${String(error)}`);
  }
  expect(typeof r.ok).toBe('boolean');
  if (!r.ok) {
    expect(typeof r.error).toBe('string');
    expect(r.error.length).toBeGreaterThan(10);
    expect(r.error.length).toBeLessThan(600);
    return r;
  }
  const s = r.value;
  expect(parseSharedState(s).ok).toBe(true);
  const fig = s.config.figure;
  expect(fig.rods.length).toBeGreaterThanOrEqual(1);
  expect(fig.rods.length).toBeLessThanOrEqual(LIMITS.maxRods);
  expect(fig.name.length).toBeLessThanOrEqual(LIMITS.maxNameLength);
  expect(/[<>]/.test(fig.name)).toBe(false);
  for (const rod of fig.rods) {
    expect(rod.mass).toBeGreaterThan(0);
    expect(Number.isFinite(rod.length) && Number.isFinite(rod.angle)).toBe(true);
  }
  for (const g of s.genome ?? []) expect(Number.isFinite(g)).toBe(true);
  return r;
}

/** Character-level mutations of a link. */
const charMutation = (url: string) =>
  fc.oneof(
    fc.nat({ max: url.length }).map((n) => url.slice(0, n)), // truncated
    fc
      .tuple(fc.nat({ max: url.length - 1 }), fc.string({ minLength: 1, maxLength: 3 }))
      .map(([i, s]) => url.slice(0, i) + s + url.slice(i + 1)), // replaced
    fc.tuple(fc.nat({ max: url.length }), fc.string({ maxLength: 8 })).map(([i, s]) => url.slice(0, i) + s + url.slice(i)), // inserted
    fc.tuple(fc.nat({ max: url.length - 1 }), fc.nat({ max: 50 })).map(([i, n]) => url.slice(0, i) + url.slice(i + n)), // deleted
    fc.tuple(fc.nat({ max: url.length - 1 }), fc.integer({ min: 0, max: 63 })).map(([i, bit]) => {
      // flip one base64 character to another
      const alphabet = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_';
      return url.slice(0, i) + alphabet[bit] + url.slice(i + 1);
    }),
    fc.nat({ max: 5 }).map((k) => url + url.slice(url.indexOf('v1.') + 3).repeat(k)), // extended
  );

/** Hostile values to put anywhere in the JSON. */
const hostile = fc.oneof(
  fc.constantFrom<unknown>(
    null,
    true,
    0,
    -0,
    -1,
    1e308,
    -1e308,
    2 ** 53 + 2,
    1e-320,
    'NaN',
    'Infinity',
    '',
    '<script>alert(1)</script>',
    '<img src=x onerror=alert(1)>',
    'javascript:alert(1)',
    '\u202e',
    'x'.repeat(1000),
    [],
    {},
    [[[[[]]]]],
    { __proto__: { polluted: true } },
    { term: 'maxHeight', weight: 1 },
  ),
  fc.double(),
  fc.integer(),
  fc.string({ maxLength: 40 }),
  fc.array(fc.double(), { maxLength: 40 }),
  fc.jsonValue({ maxDepth: 3 }),
);

type Json = unknown;
/** Replace the value at a random path of `root` (objects and arrays) with `value`. */
function mutateAt(root: Json, pathSeed: number[], value: unknown, op: 'set' | 'delete' | 'dup'): Json {
  const copy = structuredClone(root) as Json;
  let node: Json = copy;
  for (let depth = 0; depth < pathSeed.length; depth++) {
    if (node === null || typeof node !== 'object') break;
    const keys = Object.keys(node as object);
    if (keys.length === 0) break;
    const key = keys[pathSeed[depth]! % keys.length]!;
    const child = (node as Record<string, Json>)[key];
    const last = depth === pathSeed.length - 1 || child === null || typeof child !== 'object';
    if (last) {
      const holder = node as Record<string, unknown>;
      if (op === 'delete') delete holder[key];
      else if (op === 'dup' && Array.isArray(node)) (node as unknown[]).push(...Array.from({ length: 40 }, () => structuredClone(child)));
      else holder[key] = value;
      break;
    }
    node = child;
  }
  return copy;
}

const linkOfJson = (json: Json): string => `${BASE}#share=v1.${encodeBase64Url(deflateSync(strToU8(JSON.stringify(json))))}`;

describe('share link fuzz', () => {
  it('survives 9,000 character-level mutations of valid links', () => {
    for (const url of VALID) {
      fc.assert(
        fc.property(charMutation(url), (mutated) => void checkDecode(mutated)),
        { numRuns: 3000, seed: 42 },
      );
    }
  }, 120_000);

  it('survives 6,000 structural mutations of the JSON inside a valid link', () => {
    const base = JSON.parse(JSON.stringify({ ...sampleState(), genome: undefined })) as Json;
    const withRods = structuredClone(base) as { config: { figure: { rods: unknown[] } } };
    fc.assert(
      fc.property(
        fc.array(fc.nat(), { minLength: 1, maxLength: 6 }),
        hostile,
        fc.constantFrom<'set' | 'delete' | 'dup'>('set', 'set', 'set', 'delete', 'dup'),
        fc.boolean(),
        (path, value, op, rods) => {
          const mutated = mutateAt(rods ? withRods : base, path, value, op);
          checkDecode(linkOfJson(mutated));
        },
      ),
      { numRuns: 6000, seed: 7 },
    );
    expect(({} as Record<string, unknown>).polluted).toBeUndefined();
  }, 120_000);

  it('survives arbitrary text and arbitrary payloads', () => {
    fc.assert(
      fc.property(fc.string({ maxLength: 300 }), (s) => void checkDecode(s)),
      { numRuns: 1000, seed: 1 },
    );
    fc.assert(
      fc.property(fc.string({ maxLength: 300 }), (s) => void checkDecode(`${BASE}#share=v1.${s}`)),
      { numRuns: 1000, seed: 2 },
    );
    fc.assert(
      fc.property(fc.uint8Array({ maxLength: 400 }), (bytes) => void checkDecode(`${BASE}#share=v1.${encodeBase64Url(bytes)}`)),
      { numRuns: 1000, seed: 3 },
    );
    fc.assert(
      fc.property(fc.jsonValue({ maxDepth: 4 }), (j) => void checkDecode(linkOfJson(j))),
      { numRuns: 1000, seed: 4 },
    );
  }, 120_000);

  it('sent more than 10,000 links through the decoder', () => {
    expect(calls).toBeGreaterThanOrEqual(10_000);
  });
});
