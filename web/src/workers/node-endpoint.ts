/**
 * Node `worker_threads` adapter: the same {@link WorkerEndpoint} the browser's Web Workers
 * get, so the pool and the coordinator run unchanged in the CLI and in vitest.
 *
 * The thread runs `core.node-worker.mjs`, which registers `tsx` (TypeScript in Node) and
 * starts `core.node-worker.ts`: the same request handler as the Web Worker, with the
 * WASM core loaded from `wasm-core/pkg` by `initSync`.
 */
import { Worker, type ResourceLimits } from 'node:worker_threads';
import type { WorkerEndpoint } from './endpoint';

/** The worker script (plain ESM: it registers tsx, then imports the TypeScript entry). */
export const NODE_WORKER_URL = new URL('./core.node-worker.mjs', import.meta.url);

/** Adapts a running `worker_threads` Worker. An unexpected exit counts as a crash. */
export function nodeWorkerEndpoint(worker: Worker): WorkerEndpoint {
  let terminated = false;
  let crashed = false;
  return {
    post: (message, transfer) => worker.postMessage(message, transfer as ArrayBuffer[]),
    listen(onMessage, onError) {
      const fail = (message: string): void => {
        if (terminated || crashed) return;
        crashed = true;
        onError(message);
      };
      worker.on('message', (data: unknown) => onMessage(data));
      worker.on('messageerror', () => fail('a message from the worker could not be read'));
      worker.on('error', (error: Error) => fail(`the worker crashed: ${error.message}`));
      worker.on('exit', (code) => fail(`the worker exited unexpectedly (code ${code})`));
    },
    terminate() {
      terminated = true;
      void worker.terminate();
    },
  };
}

export interface NodeWorkerOptions {
  /** Per-thread heap limits, passed to `new Worker`. */
  resourceLimits?: ResourceLimits;
}

/** Starts one core worker thread (keeps the process alive until terminated). */
export function startCoreNodeWorker(options: NodeWorkerOptions = {}): WorkerEndpoint {
  const worker = new Worker(NODE_WORKER_URL, options.resourceLimits ? { resourceLimits: options.resourceLimits } : {});
  return nodeWorkerEndpoint(worker);
}
