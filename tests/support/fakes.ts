/** In-memory stand-ins for workers and for the WASM core, for unit tests of the pool. */
import type { WorkerEndpoint } from '../../web/src/workers/endpoint';
import { createCoreHandler, type CoreLoader } from '../../web/src/workers/handler';
import type { RequestMessage } from '../../web/src/workers/protocol';
import type { CoreModule } from '../../web/src/wasm/core';

/** A structured clone, like postMessage does (typed arrays survive, functions do not). */
const clone = <T>(v: T): T => structuredClone(v);

export interface FakeEndpointOptions {
  /** Milliseconds before each reply (may depend on the request). */
  delay?: (request: RequestMessage) => number;
  /** Fail as a worker whose script cannot load, right after listen(). */
  failToLoad?: string;
  /** Never answer. */
  silent?: boolean;
  /** Still deliver a reply already on its way after terminate(), as a Node worker thread may. */
  lateReplies?: boolean;
}

export interface FakeEndpoint extends WorkerEndpoint {
  received: RequestMessage[];
  /** Replies delivered (or, terminated, dropped at their delivery time) so far. */
  settled: number;
  terminated: boolean;
  /** Simulates the worker crashing. */
  crash(message: string): void;
}

/** An endpoint backed by the real handler running `loadCore` in this thread. */
export function fakeEndpoint(loadCore: CoreLoader, options: FakeEndpointOptions = {}): FakeEndpoint {
  const handle = createCoreHandler(loadCore);
  let onMessage: (data: unknown) => void = () => {};
  let onError: (message: string) => void = () => {};
  const ep: FakeEndpoint = {
    received: [],
    settled: 0,
    terminated: false,
    listen(m, e) {
      onMessage = m;
      onError = e;
      queueMicrotask(() => {
        if (options.failToLoad) onError(options.failToLoad);
        else onMessage({ type: 'hello' });
      });
    },
    post(message) {
      if (ep.terminated) return;
      const request = clone(message);
      ep.received.push(request);
      if (options.silent || options.failToLoad) return;
      const wait = options.delay?.(request) ?? 0;
      void handle(request).then(({ message: reply }) => {
        setTimeout(() => {
          if (!ep.terminated || options.lateReplies) onMessage(clone(reply));
          ep.settled++;
        }, wait);
      });
    },
    terminate() {
      ep.terminated = true;
    },
    crash(message) {
      ep.terminated = true; // a crashed worker answers nothing more
      onError(message);
    },
  };
  return ep;
}

/**
 * A tiny pretend core: a 3-node figure; `evaluate` returns the genome's sum as fitness
 * and the worker's tag as the one term, so tests can tell which worker answered.
 */
export function fakeCoreModule(tag = 0, opts: { rejectConfig?: boolean } = {}): CoreModule {
  class Core {
    constructor(configJson: string) {
      const cfg = JSON.parse(configJson) as { figure?: unknown };
      if (opts.rejectConfig || !cfg.figure) throw new Error('invalid config: figure is missing');
    }
    genome_len(): number {
      return 4;
    }
    node_count(): number {
      return 3;
    }
    initial_nodes(): Float64Array {
      return new Float64Array([0, 0, 0, 1, 1, 1]);
    }
    rod_nodes(): Uint32Array {
      return new Uint32Array([0, 1, 1, 2]);
    }
    random_genome(seed: number): Float64Array {
      return new Float64Array([seed, seed + 1, seed + 2, seed + 3]);
    }
    evaluate(genome: Float64Array): Float64Array {
      const sum = genome.reduce((a, b) => a + b, 0);
      return new Float64Array([sum, 1, 0, tag]);
    }
    free(): void {}
  }
  return {
    Core: Core as unknown as CoreModule['Core'],
    physics_version: () => 7,
    default_config_json: () => JSON.stringify({ figure: { id: 'tri' }, physics: {}, fitness: {} }),
    presets_json: () => JSON.stringify({ figures: [{ id: 'tri', name: 'Triangle', figure: { id: 'tri' } }], problems: [] }),
  };
}
