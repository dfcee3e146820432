/**
 * What a core worker does with each request, independent of the runtime: the Web Worker
 * entry (core.worker.ts) and, later, a Node worker_threads entry both wrap this.
 *
 * Requests are handled strictly one after another, in arrival order.
 */
import { CoreLoadError, errorMessage, type CoreInstance, type CoreModule, type SearchModule } from '../wasm/core';
import {
  makeResult,
  transferablesOf,
  type ClimbSync,
  type CoreInfo,
  type FailureInfo,
  type FromWorker,
  type ParamsOf,
  type RequestMessage,
  type ResultOf,
  type RunStatus,
  type SyncedStatus,
} from './protocol';
import { canonicalJson } from '../config/canonical';
import type { Presets } from '../generated/core-types';
import { parsePresets } from '../wasm/core-json';

export { canonicalJson };

type SearchRunInstance = InstanceType<SearchModule['SearchRun']>;
type DemeRunInstance = InstanceType<SearchModule['DemeRun']>;
type TracerInstance = ReturnType<CoreInstance['tracer']>;

/**
 * The figure's own `name` if it has one, else the name of the preset whose figure the
 * configuration uses (compared as canonical JSON); null when neither is found or either
 * text is not what we expect.
 */
export function presetFigureName(presetsJson: string, configJson: string): string | null {
  try {
    const presets = parsePresets(presetsJson) as Partial<Presets>;
    const config = JSON.parse(configJson) as { figure?: { name?: unknown } };
    if (typeof config.figure?.name === 'string' && config.figure.name) return config.figure.name;
    const wanted = canonicalJson(config.figure);
    const match = presets.figures?.find((f) => canonicalJson(f.figure) === wanted);
    return typeof match?.name === 'string' ? match.name : null;
  } catch {
    return null;
  }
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

/** Evaluations of the warm-up search ({@link warmUp}). */
export const WARM_UP_EVALUATIONS = 300;

/**
 * A short search on the default problem, run once when a worker loads the module: V8 first
 * runs WebAssembly in its baseline tier and compiles a hot function with its optimising
 * tier in the background only once it has run a while. Without this, the user's first run
 * pays for that compilation and competes with it for the cores (on 2 cores, a first run of
 * 40,000 evaluations on 2 workers took 0.9–1.6 s where later ones take 0.7 s; warmed up,
 * 0.85–1.1 s: BENCHMARKS.md, "Warm cores"). It steps a SPHC-1 run and climbs it in
 * lineages, the paths of the Evolve view's runs; its result is thrown away.
 */
export function warmUp(m: CoreModule & Partial<SearchModule>): void {
  if (!m.SearchRun) return;
  const config = JSON.parse(m.default_config_json()) as unknown;
  const spec = JSON.stringify({ config, algorithm: { preset: 'SPHC-1' }, budget: WARM_UP_EVALUATIONS, seed: 0 });
  const run = new m.SearchRun(spec);
  try {
    run.step(WARM_UP_EVALUATIONS / 2);
    while (!run.done()) {
      const fitness = run.climb(0, 1, 10);
      run.replay_climbed(run.climbed_rounds(), fitness, Uint32Array.of(fitness.length));
    }
  } finally {
    run.free();
  }
}

export function createCoreHandler(loadCore: CoreLoader): (request: RequestMessage) => Promise<Reply> {
  let mod: CoreModule | null = null;
  let core: CoreInstance | null = null;
  let queue: Promise<unknown> = Promise.resolve();

  // Keyed state of the coordinator's runs (see protocol.ts: runOpen … demeClose).
  const runs = new Map<string, SearchRunInstance>();
  const cores = new Map<string, CoreInstance>();
  const demeRuns = new Map<string, DemeRunInstance>();
  const tracers = new Map<string, TracerInstance>();
  /** Runs whose batch from `runBatch` is handed out and not yet reported. */
  const pending = new Set<string>();
  /** Best fitness of each run (`[fitness, index]` of each deme group) last reported. */
  const reported = new Map<string, number>();
  /** Evaluations of each mapped run whose elites were last reported. */
  const archived = new Map<string, number>();
  const reportedDemes = new Map<string, [number, number]>();

  const requireSearch = (): CoreModule & SearchModule => {
    const m = mod as (CoreModule & Partial<SearchModule>) | null;
    if (!m) throw new StageError({ stage: 'request', message: 'the core is not loaded (send init first)' });
    if (!m.SearchRun || !m.DemeRun) {
      throw new StageError({ stage: 'request', message: 'this core has no search bindings (SearchRun, DemeRun)' });
    }
    return m as CoreModule & SearchModule;
  };
  const keyed = <T>(map: Map<string, T>, key: string, what: string): T => {
    const v = map.get(key);
    if (!v) throw new StageError({ stage: 'request', message: `no ${what} '${key}' on this worker` });
    return v;
  };
  const statusOf = (key: string, run: SearchRunInstance, curveFrom: number): RunStatus => {
    const status: RunStatus = {
      evaluations: run.evaluations(),
      budget: run.budget(),
      invalid: run.invalid(),
      bestFitness: run.best_fitness(),
      done: run.done(),
      curve: run.curve_from(curveFrom),
    };
    // The genome only when the best improved since the last status (no chatter).
    if (status.bestFitness > (reported.get(key) ?? -Infinity)) {
      reported.set(key, status.bestFitness);
      status.bestGenome = run.best_genome();
      status.bestAt = run.best_at();
    }
    if (run.outcome_stride() > 1) {
      const since = archived.get(key) ?? 0;
      archived.set(key, status.evaluations);
      status.archive = { elites: run.archive_since(since), coverage: run.coverage(), qdScore: run.qd_score() };
    }
    return status;
  };
  const syncClimb = (key: string, run: SearchRunInstance, { rounds, parts, lengths, curveFrom }: ClimbSync): SyncedStatus => {
    const fitness = run.replay_climbed(rounds, parts, lengths);
    return { ...statusOf(key, run, curveFrom), fitness };
  };
  const replace = <T extends { free(): void }>(map: Map<string, T>, key: string, value: T): void => {
    map.get(key)?.free();
    map.set(key, value);
  };

  const requireCore = (): CoreInstance => {
    if (!core) {
      throw new StageError({ stage: 'request', message: 'the core is not initialised (send init first)' });
    }
    return core;
  };

  const methods: { [M in RequestMessage['method']]: (p: ParamsOf<M>) => Promise<ResultOf<M>> | ResultOf<M> } = {
    async init({ configJson, wasmUrl, warmUp: warm }): Promise<CoreInfo> {
      try {
        if (!mod) {
          mod = await loadCore(wasmUrl);
          if (warm === true) {
            try {
              warmUp(mod);
            } catch {
              // Only time is at stake: a core that fails here fails the request that needs it.
            }
          }
        }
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
    runOpen({ key, specJson, replay }) {
      const m = requireSearch();
      const run = new m.SearchRun(specJson);
      try {
        if (replay && replay.length > 0) run.replay(replay);
      } catch (error) {
        run.free();
        throw error;
      }
      replace(runs, key, run);
      pending.delete(key);
      reported.delete(key);
      archived.delete(key);
      return { genomeLen: run.genome_len(), budget: run.budget(), evaluations: run.evaluations(), outcomeStride: run.outcome_stride() };
    },
    runStep({ key, maxEvaluations, curveFrom }) {
      const run = keyed(runs, key, 'run');
      run.step(Math.max(1, Math.min(maxEvaluations, 0xffffffff)));
      return statusOf(key, run, curveFrom);
    },
    runBatch({ key, outcomes, curveFrom }) {
      const run = keyed(runs, key, 'run');
      if (outcomes) {
        // After a replay the batch these values belong to has not been handed out here
        // yet: ask for it (the same rows, the run being deterministic) before reporting.
        if (!pending.has(key)) run.next_batch();
        run.report(outcomes);
        pending.delete(key);
      }
      let genes: Float64Array = new Float64Array(0);
      if (!run.done()) {
        genes = run.next_batch();
        pending.add(key);
      }
      return { ...statusOf(key, run, curveFrom), genes };
    },
    runClimb({ key, shard, shards, maxRounds, sync }) {
      const run = keyed(runs, key, 'run');
      const synced = sync ? syncClimb(key, run, sync) : undefined;
      if (run.done()) return { rounds: 0, fitness: new Float64Array(0), ...(synced && { synced }) };
      const fitness = run.climb(shard, shards, Math.max(1, Math.min(maxRounds, 0xffffffff)));
      return { rounds: run.climbed_rounds(), fitness, ...(synced && { synced }) };
    },
    runSync({ key, ...sync }) {
      return syncClimb(key, keyed(runs, key, 'run'), sync);
    },
    runClose({ key }) {
      const run = keyed(runs, key, 'run');
      const out = {
        evaluations: run.evaluations(),
        invalid: run.invalid(),
        bestFitness: run.best_fitness(),
        bestGenome: run.best_genome(),
      };
      run.free();
      runs.delete(key);
      pending.delete(key);
      reported.delete(key);
      archived.delete(key);
      return out;
    },
    coreOpen({ key, configJson }) {
      if (!mod) throw new StageError({ stage: 'request', message: 'the core is not loaded (send init first)' });
      const c = new mod.Core(configJson);
      replace(cores, key, c);
      return { genomeLen: c.genome_len() };
    },
    evaluateRows({ key, genes, describe }) {
      return { outcomes: keyed(cores, key, 'core').evaluate_outcomes(genes, describe === true) };
    },
    coreClose({ key }) {
      cores.get(key)?.free();
      cores.delete(key);
      return {};
    },
    demeOpen({ key, specJson, demes }) {
      const m = requireSearch();
      const group = new m.DemeRun(specJson, Uint32Array.from(demes));
      replace(demeRuns, key, group);
      reportedDemes.delete(key);
      return { demes: group.demes(), genomeLen: group.genome_len() };
    },
    demeEpoch({ key, inbound }) {
      const group = keyed(demeRuns, key, 'deme group');
      if (inbound.length > 0) group.receive(inbound);
      const evals = group.epoch();
      const out: ResultOf<'demeEpoch'> = { evals, migrants: group.take_migrants(), done: group.done() };
      // The group's best only when it changed since its last epoch.
      const best = group.best();
      const [f, index] = reportedDemes.get(key) ?? [-Infinity, -1];
      if (best[1]! >= 0 && (best[0] !== f || best[1] !== index)) {
        reportedDemes.set(key, [best[0]!, best[1]!]);
        out.best = best;
      }
      return out;
    },
    traceOpen({ key, configJson, genome }) {
      if (!mod) throw new StageError({ stage: 'request', message: 'the core is not loaded (send init first)' });
      const c = new mod.Core(configJson);
      try {
        replace(tracers, key, c.tracer(genome));
        return { steps: c.steps() };
      } finally {
        c.free();
      }
    },
    traceStep({ key, maxSteps }) {
      const tracer = keyed(tracers, key, 'trace');
      const done = tracer.advance(Math.max(1, Math.min(maxSteps, 0xffffffff)));
      return { progress: tracer.progress(), done };
    },
    traceClose({ key, keep }) {
      const tracer = keyed(tracers, key, 'trace');
      const trace = keep ? tracer.result() : new Float64Array(0);
      tracer.free();
      tracers.delete(key);
      return { trace };
    },
    demeClose({ key }) {
      const group = keyed(demeRuns, key, 'deme group');
      const best = group.best();
      group.free();
      demeRuns.delete(key);
      reportedDemes.delete(key);
      return { best };
    },
  };

  const handleNow = async (request: RequestMessage): Promise<Reply> => {
    const { id, method } = request;
    try {
      const run = methods[method] as (p: unknown) => unknown;
      const result = (await run(request.params)) as ResultOf<typeof method>;
      return { message: makeResult(id, method, result), transfer: transferablesOf(result) };
    } catch (error) {
      const failure: FailureInfo = error instanceof StageError ? error.failure : { stage: 'request', message: errorMessage(error) };
      return { message: { type: 'failure', id, method, failure }, transfer: [] };
    }
  };

  return (request) => {
    const reply = queue.then(() => handleNow(request));
    queue = reply;
    return reply;
  };
}
