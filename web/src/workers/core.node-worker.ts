/**
 * Node worker_threads entry (started by node-endpoint.ts through core.node-worker.mjs):
 * the same handler as the Web Worker entry, on the WASM core loaded with `initSync`.
 */
import { parentPort } from 'node:worker_threads';
import { loadCoreNode } from '../wasm/node';
import { createCoreHandler } from './handler';
import { isWorkerMessage, type HelloMessage } from './protocol';

const port = parentPort;
if (!port) throw new Error('core.node-worker.ts must run in a worker thread');

const handle = createCoreHandler(() => loadCoreNode());

port.on('message', (data: unknown) => {
  if (!isWorkerMessage(data) || data.type !== 'request') {
    console.warn('core worker: ignored a message that is not a request', data);
    return;
  }
  void handle(data).then(({ message, transfer }) => port.postMessage(message, transfer));
});

const hello: HelloMessage = { type: 'hello' };
port.postMessage(hello);
