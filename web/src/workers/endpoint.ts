/**
 * A worker-like thing the pool can drive: post a request, hear back messages and errors,
 * terminate. Browser Web Workers are adapted here; a Node worker_threads adapter
 * implements the same interface, so the pool and coordinator are written once.
 */
import type { RequestMessage } from './protocol';

export interface WorkerEndpoint {
  post(message: RequestMessage, transfer: Transferable[]): void;
  /** Registers the handlers; called once, before the first post. */
  listen(onMessage: (data: unknown) => void, onError: (message: string) => void): void;
  terminate(): void;
}

export function webWorkerEndpoint(worker: Worker): WorkerEndpoint {
  return {
    post: (message, transfer) => worker.postMessage(message, transfer),
    listen(onMessage, onError) {
      worker.onmessage = (event: MessageEvent<unknown>) => onMessage(event.data);
      worker.onmessageerror = () => onError('a message from the worker could not be read');
      worker.onerror = (event: ErrorEvent) => {
        event.preventDefault();
        // A module worker whose script fails to load reports an error with no message.
        onError(
          event.message
            ? `${event.message}${event.filename ? ` (${event.filename}:${event.lineno})` : ''}`
            : 'the worker script could not be loaded',
        );
      };
    },
    terminate: () => worker.terminate(),
  };
}

/** Starts one core worker as a module Web Worker (bundled by Vite). */
export function startCoreWebWorker(index: number): WorkerEndpoint {
  const worker = new Worker(new URL('./core.worker.ts', import.meta.url), {
    type: 'module',
    name: `evomotion-core-${index}`,
  });
  return webWorkerEndpoint(worker);
}
