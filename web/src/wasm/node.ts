/**
 * Loading the WASM core in Node (vitest's tests/wasm, and later the CLI), from the same
 * wasm-pack `--target web` build the browser uses: `initSync` with the file's bytes.
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import * as pkg from '@core/evomotion_core.js';
import { CoreLoadError, errorMessage, type CoreModule } from './core';

/** wasm-core/pkg/evomotion_core_bg.wasm, relative to this source file. */
export const DEFAULT_WASM_PATH = fileURLToPath(new URL('../../../wasm-core/pkg/evomotion_core_bg.wasm', import.meta.url));

let loaded: CoreModule | null = null;

/** Instantiates the core once per process (synchronously); later calls reuse it. */
export function loadCoreNode(wasmPath: string = DEFAULT_WASM_PATH): CoreModule {
  if (loaded) return loaded;
  let bytes: Buffer;
  try {
    bytes = readFileSync(wasmPath);
  } catch (error) {
    throw new CoreLoadError('wasm-fetch', `could not read ${wasmPath} (run 'npm run build:wasm' first): ${errorMessage(error)}`);
  }
  try {
    pkg.initSync({ module: bytes });
  } catch (error) {
    throw new CoreLoadError('wasm-compile', `${wasmPath} could not be started: ${errorMessage(error)}`);
  }
  loaded = pkg;
  return pkg;
}
