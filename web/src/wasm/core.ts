/**
 * The WASM core as the rest of the front end sees it, whichever runtime loaded it.
 *
 * Types come straight from wasm-pack's generated `evomotion_core.d.ts`, so a change in
 * the Rust API shows up here as a compile error.
 */
import type * as Pkg from '@core/evomotion_core.js';

/** The exports of the initialised core module that the app uses. */
export type CoreModule = Pick<typeof Pkg, 'Core' | 'physics_version' | 'presets_json' | 'default_config_json'>;

/**
 * The search bindings a worker needs for runs (`SearchRun`, `DemeRun`); optional on
 * {@link CoreModule} so small stand-in cores in unit tests need not provide them.
 */
export type SearchModule = Pick<typeof Pkg, 'SearchRun' | 'DemeRun' | 'algorithm_presets_json'>;

/** One core object (a figure + physics + fitness configuration). */
export type CoreInstance = InstanceType<CoreModule['Core']>;

/** Why loading failed: the file could not be fetched, or it could not be instantiated. */
export type CoreLoadStage = 'wasm-fetch' | 'wasm-compile';

export class CoreLoadError extends Error {
  readonly stage: CoreLoadStage;

  constructor(stage: CoreLoadStage, message: string) {
    super(message);
    this.name = 'CoreLoadError';
    this.stage = stage;
  }
}

export function errorMessage(error: unknown): string {
  if (error instanceof Error) return error.message || error.name;
  if (typeof error === 'string') return error;
  try {
    return JSON.stringify(error) ?? String(error);
  } catch {
    return String(error);
  }
}

/** File name part of a URL or path, for messages. */
export function fileNameOf(url: string): string {
  const clean = url.split(/[?#]/)[0] ?? url;
  return clean.slice(clean.lastIndexOf('/') + 1) || clean;
}
