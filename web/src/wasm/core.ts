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

/**
 * An error's message for people. A WebAssembly trap (a `WebAssembly.RuntimeError`, whose
 * message is a bare word such as "unreachable") becomes a sentence that says what
 * happened and what to change ({@link trapMessage}).
 */
export function errorMessage(error: unknown): string {
  if (isTrap(error)) return trapMessage((error as Error).message);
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

/** True for a WebAssembly trap (the core stopped on an instruction, not with a message of its own). */
export function isTrap(error: unknown): boolean {
  const RuntimeError = (globalThis as { WebAssembly?: { RuntimeError?: new () => Error } }).WebAssembly?.RuntimeError;
  return (RuntimeError !== undefined && error instanceof RuntimeError) || (error instanceof Error && error.name === 'RuntimeError');
}

/**
 * A WebAssembly trap in words. The core's own refusals come as sentences; a trap means it
 * stopped mid-computation: "unreachable" is what Rust's abort on a failed allocation (or a
 * panic) compiles to, so it is most likely a configuration that needs more memory than
 * the browser gives a worker.
 */
export function trapMessage(trap: string): string {
  const word = trap.trim() || 'a trap';
  if (/unreachable|out of memory|memory access out of bounds|allocation/i.test(word)) {
    return (
      `The physics core stopped: it most likely ran out of memory (WebAssembly "${word}"). ` +
      'Make the motion lighter: a shorter duration, a longer control interval or fewer rods; then try again.'
    );
  }
  return (
    `The physics core stopped on an internal error (WebAssembly "${word}"). ` +
    'Reload the page and try a preset figure and problem; if it happens again, please report it with the configuration.'
  );
}
