import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vitest/config';

const here = (p: string): string => fileURLToPath(new URL(p, import.meta.url));

/**
 * Two projects, sized for a 2-core machine:
 * - `unit` (tests/unit): pure TypeScript, files in parallel; seconds (`npm run test:unit`).
 * - `wasm` (tests/wasm): the real WASM build in Node, many of its tests on worker threads
 *   of their own (up to 4 at once); one file at a time, so that those threads never
 *   compete with another file's for the cores (`npm run test:wasm`).
 * `vitest run` runs both; `npm test` runs them as two steps, unit first.
 */
export default defineConfig({
  root: here('.'),
  resolve: {
    alias: { '@core': here('./wasm-core/pkg') },
  },
  test: {
    environment: 'node',
    // Safety nets, never the thing tested (docs/testing.md): vitest's 5 s default is
    // within reach of a slow test on a loaded 2-core machine.
    testTimeout: 120_000,
    hookTimeout: 120_000,
    reporters: ['default'],
    projects: [
      { extends: true, test: { name: 'unit', include: ['tests/unit/**/*.test.ts'] } },
      { extends: true, test: { name: 'wasm', include: ['tests/wasm/**/*.test.ts'], fileParallelism: false } },
    ],
  },
});
