/**
 * Versions a shared state can differ in, and what the app says about each:
 *
 * - the **schema version** (`v`, also the `v<version>.` prefix of the link payload, e.g. `v2.`): the shape of
 *   the JSON. Older versions are migrated here step by step; a newer one is refused with
 *   a message saying so.
 * - the **physics version** (the core's PHYSICS_VERSION): the simulation results. A link
 *   from another physics version still opens (the configuration is the same), with a
 *   notice that fitness values and evolved controllers may not reproduce.
 *
 * Runtime-agnostic.
 */
import { SCHEMA_VERSION } from './schema';

export type Migrated = { ok: true; value: unknown } | { ok: false; error: string };

/**
 * Migrations from version k to k + 1, indexed by k. When the schema changes, bump
 * SCHEMA_VERSION and add the step from the previous one here (it gets the old JSON,
 * untrusted, and returns the new shape, still untrusted: the schema checks the result).
 */
const MIGRATIONS: Record<number, (old: Record<string, unknown>) => Record<string, unknown>> = {
  // Format 2 (physics version 3): the penalty ground's constants and the absolute guards
  // are gone (rigid contact has no stiffness; guards now scale with the figure). Their
  // values describe a ground that no longer exists, so they are dropped; every other
  // physics field keeps its meaning.
  1: (old) => {
    const config = old.config;
    if (typeof config !== 'object' || config === null || Array.isArray(config)) return old;
    const physics = (config as Record<string, unknown>).physics;
    if (typeof physics !== 'object' || physics === null || Array.isArray(physics)) return old;
    const kept = Object.fromEntries(Object.entries(physics).filter(([k]) => !PENALTY_GROUND_FIELDS.includes(k)));
    return { ...old, config: { ...config, physics: kept } };
  },
};

const PENALTY_GROUND_FIELDS = ['contact', 'groundStiffness', 'groundDamping', 'frictionVelocity', 'maxDepth', 'maxSpeed'];

/** Brings decoded JSON of schema version `version` to the current version. */
export function migrate(version: number, json: unknown): Migrated {
  if (!Number.isSafeInteger(version) || version < 1) {
    return { ok: false, error: `the link names format version ${String(version)}, which does not exist` };
  }
  if (version > SCHEMA_VERSION) {
    return {
      ok: false,
      error: `the link was made by a newer EvoMotion (format v${version}); this one reads format v${SCHEMA_VERSION} and older. Open it with the newer version`,
    };
  }
  if (typeof json !== 'object' || json === null || Array.isArray(json)) {
    return { ok: false, error: 'the link holds no configuration object' };
  }
  let value = json as Record<string, unknown>;
  if (value.v !== version) {
    return {
      ok: false,
      error:
        value.v === undefined
          ? `the link's prefix says format v${version} but its content names no format version`
          : `the link's prefix says format v${version} but its content says ${typeof value.v === 'number' ? `format v${value.v}` : describeValue(value.v)}`,
    };
  }
  for (let k = version; k < SCHEMA_VERSION; k++) {
    const step = MIGRATIONS[k];
    if (!step) return { ok: false, error: `format v${k} links can no longer be read` };
    value = { ...step(value), v: k + 1 };
  }
  return { ok: true, value };
}

/**
 * The notice for a link made with another physics version, or null when it matches.
 * `current` is the running core's `physics_version()`.
 */
export function physicsVersionNotice(shared: number, current: number): string | null {
  if (shared === current) return null;
  const direction = shared < current ? 'an older' : 'a newer';
  return (
    `This link was made with ${direction} physics (version ${shared}; this app runs version ${current}). ` +
    'The configuration is restored as it was, but the simulation differs, so fitness values ' +
    'and evolved controllers will not reproduce exactly.'
  );
}

function describeValue(x: unknown): string {
  if (typeof x === 'number' || typeof x === 'boolean' || x === null || x === undefined) return String(x);
  if (typeof x === 'string') return JSON.stringify(x.length > 20 ? `${x.slice(0, 20)}…` : x);
  return Array.isArray(x) ? 'a list' : 'an object';
}
