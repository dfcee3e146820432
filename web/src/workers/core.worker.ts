/**
 * Web Worker entry: loads the WASM core on `init` and answers requests.
 * Started by the pool as a module worker:
 *   new Worker(new URL('./core.worker.ts', import.meta.url), { type: 'module' })
 */
import { loadCoreBrowser } from '../wasm/browser';
import { createCoreHandler } from './handler';
import { isWorkerMessage, type HelloMessage } from './protocol';

/** The part of DedicatedWorkerGlobalScope this file uses (keeps the DOM lib for the app). */
interface WorkerScope {
  postMessage(message: unknown, transfer?: Transferable[]): void;
  onmessage: ((event: MessageEvent<unknown>) => void) | null;
}

const scope = self as unknown as WorkerScope;
const handle = createCoreHandler((wasmUrl) => loadCoreBrowser(wasmUrl));

scope.onmessage = (event) => {
  const data = event.data;
  if (!isWorkerMessage(data) || data.type !== 'request') {
    console.warn('core worker: ignored a message that is not a request', data);
    return;
  }
  void handle(data).then(({ message, transfer }) => scope.postMessage(message, transfer));
};

const hello: HelloMessage = { type: 'hello' };
scope.postMessage(hello);
