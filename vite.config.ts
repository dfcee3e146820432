import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';

const here = (p: string): string => fileURLToPath(new URL(p, import.meta.url));

/** Port of `vite preview`, used by the Playwright suite and the screenshot script
 * (`PREVIEW_PORT` in the environment moves it, so two checkouts can test side by side). */
export const PREVIEW_PORT = Number(process.env.PREVIEW_PORT ?? 4178);

export default defineConfig({
  root: here('./web'),
  publicDir: here('./public'),
  // Relative base: dist/ works from any static host and any sub-path.
  base: './',
  resolve: {
    alias: {
      // The wasm-pack output (built by `npm run build:wasm`).
      '@core': here('./wasm-core/pkg'),
    },
  },
  worker: {
    format: 'es',
  },
  server: {
    port: 5173,
    fs: {
      allow: [here('./web'), here('./public'), here('./wasm-core/pkg')],
    },
  },
  preview: {
    port: PREVIEW_PORT,
    strictPort: true,
  },
  build: {
    outDir: here('./dist'),
    emptyOutDir: true,
    target: 'es2022',
    // Never inline the core as a data: URL; it is fetched (and streamed) as a file.
    assetsInlineLimit: (file: string) => (file.endsWith('.wasm') ? false : undefined),
  },
});
