import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vitest/config';

const here = (p: string): string => fileURLToPath(new URL(p, import.meta.url));

export default defineConfig({
  root: here('.'),
  resolve: {
    alias: { '@core': here('./wasm-core/pkg') },
  },
  test: {
    include: ['tests/unit/**/*.test.ts', 'tests/wasm/**/*.test.ts'],
    environment: 'node',
    reporters: ['default'],
  },
});
