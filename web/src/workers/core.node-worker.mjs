// Node worker_threads entry: make TypeScript importable (tsx), then start the worker.
// Plain ESM so that it runs under any parent (the tsx CLI, vitest, plain node).
import { fileURLToPath } from 'node:url';
import { register } from 'tsx/esm/api';

register({ tsconfig: fileURLToPath(new URL('../../../tsconfig.json', import.meta.url)) });
await import('./core.node-worker.ts');
