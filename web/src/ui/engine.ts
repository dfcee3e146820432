/**
 * The coordinator's workers as the page shows them. The coordinator asks for a new
 * endpoint whenever it starts or replaces a worker; {@link trackWorkers} hands it real
 * Web Workers wrapped so that each slot's state (starting, ready, failed) reaches the
 * engine panel, and — for the e2e tests, behind `?debug=1` — so a worker can be made to
 * crash on purpose.
 */
import type { WorkerEndpoint } from '../workers/endpoint';
import type { WorkerStatus } from '../workers/pool';
import type { CoreInfo } from '../workers/protocol';

export interface WorkerTracker {
  /** For `new Coordinator(makeEndpoint, size, { onWorkerReplaced })`. */
  makeEndpoint(): WorkerEndpoint;
  /** Call from the coordinator's `onWorkerReplaced`: the next endpoint belongs to `index`. */
  replacing(index: number): void;
  /** Kills worker `index` as a crash would (the script dies; the coordinator sees an error). */
  crash(index: number): boolean;
  statuses(): WorkerStatus[];
}

export function trackWorkers(
  size: number,
  start: (index: number) => WorkerEndpoint,
  onChange: (statuses: WorkerStatus[]) => void,
): WorkerTracker {
  const statuses: WorkerStatus[] = Array.from({ length: size }, (_, index) => ({ index, state: 'starting' }));
  const live: ({ crash(message: string): void } | null)[] = Array.from({ length: size }, () => null);
  const queue: number[] = [];
  let created = 0;
  const set = (index: number, s: WorkerStatus): void => {
    statuses[index] = s;
    onChange(statuses.map((x) => ({ ...x })));
  };

  return {
    makeEndpoint() {
      const index = queue.shift() ?? Math.min(created, size - 1);
      created++;
      const inner = start(index);
      let onError: ((message: string) => void) | null = null;
      let dead = false;
      set(index, { index, state: 'starting' });
      const endpoint: WorkerEndpoint = {
        post: (message, transfer) => {
          if (!dead) inner.post(message, transfer);
        },
        listen(onMessage, err) {
          onError = err;
          inner.listen(
            (data) => {
              if (dead) return;
              const m = data as { type?: string; method?: string; result?: CoreInfo; failure?: { stage: string; message: string } };
              if (m.method === 'init' && m.type === 'result' && m.result) set(index, { index, state: 'ready', info: m.result });
              if (m.method === 'init' && m.type === 'failure' && m.failure) {
                set(index, { index, state: 'failed', failure: m.failure as WorkerStatus['failure'] });
              }
              onMessage(data);
            },
            (message) => {
              if (dead) return;
              set(index, { index, state: 'failed', failure: { stage: 'worker', message } });
              err(message);
            },
          );
        },
        terminate: () => {
          dead = true;
          inner.terminate();
        },
      };
      live[index] = {
        crash(message) {
          if (dead) return;
          dead = true;
          inner.terminate();
          set(index, { index, state: 'failed', failure: { stage: 'worker', message } });
          onError?.(message);
        },
      };
      return endpoint;
    },
    replacing(index) {
      queue.push(index);
    },
    crash(index) {
      const w = live[index];
      if (!w) return false;
      w.crash('crashed on purpose, for a test');
      return true;
    },
    statuses: () => statuses.map((x) => ({ ...x })),
  };
}
