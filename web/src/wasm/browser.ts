/**
 * Loading the WASM core in a browser (page or Web Worker).
 *
 * The .wasm file is imported with `?url`, so Vite emits it into dist/ next to the
 * scripts and the URL stays relative (the build works from any static path).
 */
import init, * as pkg from '@core/evomotion_core.js';
import defaultWasmUrl from '@core/evomotion_core_bg.wasm?url';
import { CoreLoadError, errorMessage, fileNameOf, type CoreModule } from './core';

export { defaultWasmUrl };

let loaded: Promise<CoreModule> | null = null;

/**
 * Fetches and instantiates the core once per realm; later calls return the same module.
 * Throws {@link CoreLoadError} saying whether fetching or instantiating failed.
 */
export function loadCoreBrowser(wasmUrl: string = defaultWasmUrl): Promise<CoreModule> {
  loaded ??= load(wasmUrl).catch((error: unknown) => {
    loaded = null; // allow a retry
    throw error;
  });
  return loaded;
}

async function load(wasmUrl: string): Promise<CoreModule> {
  const name = fileNameOf(wasmUrl);
  if (typeof WebAssembly !== 'object') {
    throw new CoreLoadError('wasm-compile', 'this browser does not support WebAssembly');
  }
  let response: Response;
  try {
    response = await fetch(wasmUrl);
  } catch (error) {
    throw new CoreLoadError('wasm-fetch', `could not download ${name}: ${errorMessage(error)}`);
  }
  if (!response.ok) {
    const status = `${response.status} ${response.statusText}`.trim();
    throw new CoreLoadError('wasm-fetch', `downloading ${name} failed: HTTP ${status}`);
  }
  try {
    // Stream-compile when the server sends the right MIME type; otherwise use the bytes
    // (some static hosts serve .wasm as application/octet-stream).
    const isWasmMime = (response.headers.get('Content-Type') ?? '').startsWith('application/wasm');
    const source = isWasmMime ? response : await response.arrayBuffer();
    await init({ module_or_path: source });
  } catch (error) {
    throw new CoreLoadError('wasm-compile', `${name} could not be started: ${errorMessage(error)}`);
  }
  return pkg;
}
