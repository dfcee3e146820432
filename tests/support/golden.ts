/** Reads the golden values the Rust tests also check (tests/golden/*.json). */
import { existsSync, readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

export const GOLDEN_FITNESS_PATH = fileURLToPath(new URL('../golden/fitness.json', import.meta.url));

/** The fitness of `random_genome(1)` on the default configuration (Mr. Star-Man jump). */
export const STAR_JUMP_KEY = 'star_jump_random_seed1';

export function goldenFitness(key: string = STAR_JUMP_KEY): number {
  if (!existsSync(GOLDEN_FITNESS_PATH)) {
    throw new Error(`golden file ${GOLDEN_FITNESS_PATH} is missing`);
  }
  const golden = JSON.parse(readFileSync(GOLDEN_FITNESS_PATH, 'utf8')) as Record<string, unknown>;
  const value = golden[key];
  if (typeof value !== 'number') {
    throw new Error(`${GOLDEN_FITNESS_PATH} has no number under "${key}"`);
  }
  return value;
}
