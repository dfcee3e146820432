/**
 * Entry point: wiring only. Starts the worker pool, asks the core for the default figure
 * and a test evaluation, and feeds the results to the view.
 */
import './styles.css';
import { missingBrowserFeature } from './app/errors';
import { initialState, parseEvaluation, update, type Action, type AppState } from './app/state';
import { exposeDebug } from './debug';
import { createView } from './ui/view';
import { startCoreWebWorker } from './workers/endpoint';
import { defaultPoolSize, PoolStartError, WorkerPool } from './workers/pool';
import { WorkerFailure, type FailureInfo } from './workers/protocol';

/** The genome every build shows: `random_genome(TEST_SEED)` on the default configuration. */
const TEST_SEED = 1;

const view = createView();
let state: AppState = initialState;
const dispatch = (action: Action): void => {
  state = update(state, action);
  view.render(state);
  exposeDebug(state);
};

function failureOf(error: unknown): FailureInfo {
  if (error instanceof PoolStartError) return error.failure;
  if (error instanceof WorkerFailure) return { stage: error.stage, message: error.message };
  return { stage: 'request', message: error instanceof Error ? error.message : String(error) };
}

async function boot(): Promise<void> {
  exposeDebug(state);
  const missing = missingBrowserFeature(globalThis as { Worker?: unknown; WebAssembly?: unknown });
  if (missing) {
    dispatch({ type: 'failed', failure: missing });
    return;
  }
  const size = defaultPoolSize(navigator.hardwareConcurrency);
  dispatch({ type: 'pool-starting', size });
  const pool = await WorkerPool.start({
    size,
    createEndpoint: startCoreWebWorker,
    onStatus: (workers) => dispatch({ type: 'workers', workers }),
  });
  const core = pool.statuses[0]?.info;
  if (!core) throw new Error('worker 1 reported no core information');
  dispatch({ type: 'core-ready', core });
  const [figure, evaluation] = await Promise.all([
    pool.call('figure', {}, { worker: 0 }),
    pool.call('evaluateRandom', { seed: TEST_SEED }),
  ]);
  dispatch({ type: 'figure', figure });
  dispatch({ type: 'evaluation', evaluation: parseEvaluation(TEST_SEED, evaluation.values) });
  dispatch({ type: 'ready' });
}

boot().catch((error: unknown) => {
  console.error('EvoMotion failed to start:', error);
  dispatch({ type: 'failed', failure: failureOf(error) });
});
