/**
 * What a core worker does with each request, independent of the runtime: the Web Worker
 * entry (core.worker.ts) and, later, a Node worker_threads entry both wrap this.
 *
 * Requests are handled strictly one after another, in arrival order.
 */
import { CoreLoadError, errorMessage, type CoreInstance, type CoreModule } from '../wasm/core';
import {
  makeResult,
  transferablesOf,
  type CoreInfo,
  type FailureInfo,
  type FromWorker,
  type ParamsOf,
  type RequestMessage,
  type ResultOf,
} from './protocol';

/**
 * The figure's own `name` if it has one, else the name of the preset whose figure the
 * configuration uses (compared as canonical JSON); null when neither is found or either
 * text is not what we expect.
 */
export function presetFigureName(presetsJson: string, configJson: string): string | null {
  try {
    const presets = JSON.parse(presetsJson) as { figures?: { name?: unknown; figure?: unknown }[] };
    const config = JSON.parse(configJson) as { figure?: { name?: unknown } };
    if (typeof config.figure?.name === 'string' && config.figure.name) return config.figure.name;
    const wanted = canonicalJson(config.figure);
    const match = presets.figures?.find((f) => canonicalJson(f.figure) === wanted);
    return typeof match?.name === 'string' ? match.name : null;
  } catch {
    return null;
  }
}

/** JSON with object keys sorted, so key order does not matter in comparisons. */
export function canonicalJson(value: unknown): string {
  return JSON.stringify(value, (_key, v: unknown) =>
    v && typeof v === 'object' && !Array.isArray(v)
      ? Object.fromEntries(Object.entries(v as Record<string, unknown>).sort(([a], [b]) => (a < b ? -1 : a > b ? 1 : 0)))
      : v,
  ) ?? 'undefined';
}

export type CoreLoader = (wasmUrl?: string) => CoreModule | Promise<CoreModule>;

export interface Reply {
  message: FromWorker;
  transfer: ArrayBuffer[];
}

class StageError extends Error {
  constructor(readonly failure: FailureInfo) {
    super(failure.message);
  }
}

export function createCoreHandler(loadCore: CoreLoader): (request: RequestMessage) => Promise<Reply> {
  let mod: CoreModule | null = null;
  let core: CoreInstance | null = null;
  let queue: Promise<unknown> = Promise.resolve();

  const requireCore = (): CoreInstance => {
    if (!core) {
      throw new StageError({ stage: 'request', message: 'the core is not initialised (send init first)' });
    }
    return core;
  };

  const methods: { [M in RequestMessage['method']]: (p: ParamsOf<M>) => Promise<ResultOf<M>> | ResultOf<M> } = {
    async init({ configJson, wasmUrl }): Promise<CoreInfo> {
      try {
        mod ??= await loadCore(wasmUrl);
      } catch (error) {
        const stage = error instanceof CoreLoadError ? error.stage : 'wasm-compile';
        throw new StageError({ stage, message: errorMessage(error) });
      }
      const config = configJson ?? mod.default_config_json();
      let next: CoreInstance;
      try {
        next = new mod.Core(config);
      } catch (error) {
        throw new StageError({ stage: 'config', message: errorMessage(error) });
      }
      core?.free();
      core = next;
      return {
        physicsVersion: mod.physics_version(),
        genomeLen: core.genome_len(),
        nodeCount: core.node_count(),
        figureName: presetFigureName(mod.presets_json(), config),
      };
    },
    figure() {
      const c = requireCore();
      return { nodes: c.initial_nodes(), rods: c.rod_nodes() };
    },
    randomGenome({ seed }) {
      return { genome: requireCore().random_genome(seed) };
    },
    evaluate({ genome }) {
      return { values: requireCore().evaluate(genome) };
    },
    evaluateRandom({ seed }) {
      const c = requireCore();
      return { values: c.evaluate(c.random_genome(seed)) };
    },
  };

  const handleNow = async (request: RequestMessage): Promise<Reply> => {
    const { id, method } = request;
    try {
      const run = methods[method] as (p: unknown) => unknown;
      const result = (await run(request.params)) as ResultOf<typeof method>;
      return { message: makeResult(id, method, result), transfer: transferablesOf(result) };
    } catch (error) {
      const failure: FailureInfo =
        error instanceof StageError ? error.failure : { stage: 'request', message: errorMessage(error) };
      return { message: { type: 'failure', id, method, failure }, transfer: [] };
    }
  };

  return (request) => {
    const reply = queue.then(() => handleNow(request));
    queue = reply;
    return reply;
  };
}
