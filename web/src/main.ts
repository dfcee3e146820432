/**
 * Entry point: wiring only. Starts the coordinator's worker pool and the page's lens core,
 * runs the self-test, and connects the state, the view and the session.
 */
import './styles.css';
import * as corePkg from '@core/evomotion_core.js';
import { missingBrowserFeature } from './app/errors';
import { parsePageParams } from './app/params';
import { initialState, parseEvaluation, update, type Action, type AppState } from './app/state';
import { exposeDebug, recordInputLatency } from './debug';
import { createLens, type Lens } from './render/lens';
import { type EditorAndSharing, wireEditorAndSharing } from './editor/integration'; // editor, gallery, share links, media
import { trackWorkers } from './ui/engine';
import { createSession } from './ui/session';
import { coordinatorTestHooks, installTestHooks, instrumentCore, traceTestHook } from './ui/test-hooks';
import { createView, watchInputLatency } from './ui/view';
import { loadCoreBrowser } from './wasm/browser';
import { Coordinator } from './workers/coordinator';
import { startCoreWebWorker } from './workers/endpoint';
import { createTraces } from './ui/traces';
import { defaultPoolSize, PoolStartError, WorkerPool } from './workers/pool';
import { WorkerFailure, type FailureInfo } from './workers/protocol';
import { CoreLoadError } from './wasm/core';

/** The genome every build shows: `random_genome(TEST_SEED)` on the default configuration. */
const TEST_SEED = 1;

const params = parsePageParams(location.search);
// With ?debug=1 the e2e tests count the page's own simulating calls of the core.
if (params.debug) instrumentCore(corePkg);
let state: AppState = params.tab ? { ...initialState, tab: params.tab } : initialState;
let coordinator: Coordinator | null = null;
let lens: Lens | null = null;

// Replays too long for the page are traced on a worker of their own, started when first needed.
const traces = createTraces({
  lens: () => lens,
  startWorker: () => WorkerPool.start({ size: 1, createEndpoint: startCoreWebWorker }),
  ...(params.debug && { afterPiece: traceTestHook }),
});
const session = createSession({
  getState: () => state,
  dispatch: (a) => dispatch(a),
  search: () => coordinator,
  lens: () => lens,
  traces: () => traces,
});
const view = createView({
  dispatch: (a) => dispatch(a),
  getState: () => state,
  session,
  lens: () => lens,
});
let editorAndSharing: EditorAndSharing | null = null;
/**
 * Actions that arrive many times a second while runs go on (every job's progress, curve
 * and result): the page shows them at most every {@link PROGRESS_RENDER_MS}, together,
 * so that on a 2-core machine the page leaves the cores to the workers (BENCHMARKS.md).
 * Any other action renders at once, and with it whatever is waiting.
 */
const PROGRESS_ACTIONS: ReadonlySet<Action['type']> = new Set([
  'evolve-progress',
  'evolve-curve',
  'compare-progress',
  'compare-result',
  'atlas-progress',
  'atlas-archive',
]);
/** Usually 200 ms: five redraws a second keep the progress live. */
const PROGRESS_RENDER_MS = 200;
let renderTimer: ReturnType<typeof setTimeout> | null = null;

function dispatch(action: Action): void {
  state = update(state, action);
  if (PROGRESS_ACTIONS.has(action.type)) {
    renderTimer ??= setTimeout(render, PROGRESS_RENDER_MS);
    return;
  }
  render();
}

function render(): void {
  if (renderTimer !== null) clearTimeout(renderTimer);
  renderTimer = null;
  view.render(state);
  editorAndSharing?.render(state);
  exposeDebug(state);
}
watchInputLatency(document, recordInputLatency);

function failureOf(error: unknown): FailureInfo {
  if (error instanceof PoolStartError) return error.failure;
  if (error instanceof WorkerFailure) return { stage: error.stage, message: error.message };
  if (error instanceof CoreLoadError) return { stage: error.stage, message: error.message };
  return { stage: 'request', message: error instanceof Error ? error.message : String(error) };
}

async function boot(): Promise<void> {
  exposeDebug(state);
  view.render(state);
  const missing = missingBrowserFeature(globalThis as { Worker?: unknown; WebAssembly?: unknown });
  if (missing) {
    dispatch({ type: 'failed', failure: missing });
    return;
  }
  const size = params.workers ?? defaultPoolSize(navigator.hardwareConcurrency);
  dispatch({ type: 'pool-starting', size });
  const tracker = trackWorkers(size, startCoreWebWorker, (workers) => dispatch({ type: 'workers', workers }));
  const c = new Coordinator(() => tracker.makeEndpoint(), size, {
    warmUp: true,
    ...(params.debug && { hooks: coordinatorTestHooks }),
    onWorkerReplaced: (index, reason) => {
      tracker.replacing(index);
      dispatch({ type: 'worker-replaced', index, message: reason, at: Date.now() });
    },
  });
  // Set now so a failed start can close it; runs wait for the catalogue (set when ready).
  coordinator = c;
  // The self-test (a worker evaluates random_genome(1): the value the golden files hold)
  // runs on a worker of its own, stopped right after.
  const selfTest = WorkerPool.start({ size: 1, createEndpoint: startCoreWebWorker }).then(async (pool) => {
    try {
      const [info, figure, evaluation] = await Promise.all([
        Promise.resolve(pool.statuses[0]?.info),
        pool.call('figure', {}),
        pool.call('evaluateRandom', { seed: TEST_SEED }),
      ]);
      return { info, figure, evaluation };
    } finally {
      pool.terminate();
    }
  });
  // loadCoreBrowser initialises the page's copy of the core module (corePkg) for the lens.
  const [, , test] = await Promise.all([c.start(), loadCoreBrowser(), selfTest]);
  lens = createLens(corePkg);
  if (!test.info) throw new Error('the self-test worker reported no core information');
  dispatch({ type: 'core-ready', core: test.info });
  dispatch({ type: 'catalog', catalog: lens.catalog });
  dispatch({ type: 'figure', figure: test.figure });
  dispatch({ type: 'evaluation', evaluation: parseEvaluation(TEST_SEED, test.evaluation.values) });
  dispatch({ type: 'ready' });
  // Editor and Gallery tabs, share link, PNG/WebM export; opens a shared link if the URL has one.
  editorAndSharing = wireEditorAndSharing({ getState: () => state, dispatch, session, lens: () => lens, core: corePkg });

  if (params.debug) installTestHooks({ tracker, session, getState: () => state, dispatch });
}

boot().catch((error: unknown) => {
  console.error('EvoMotion failed to start:', error);
  coordinator?.close();
  dispatch({ type: 'failed', failure: failureOf(error) });
});
