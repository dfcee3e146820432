/**
 * `window.__evomotionTest`, only with `?debug=1`: what the e2e tests need to cause faults
 * and bad input on purpose. Not an API for the app.
 */
import { configFor } from '../app/catalog';
import type { Action, AppState } from '../app/state';
import type { PhysicsSettings } from '../config/schema';
import type { WorkerTracker } from './engine';
import type { Session } from './session';

export interface TestHooks {
  /** Kills worker `index` as a crash would; false if there is none. */
  crashWorker(index: number): boolean;
  /** Replays `genome` on the Evolve form's figure and problem, physics settings patched by `physics`. */
  watch(genome: number[], label?: string, physics?: PhysicsSettings): void;
}

declare global {
  interface Window {
    __evomotionTest?: TestHooks;
  }
}

export function installTestHooks(deps: {
  tracker: WorkerTracker;
  session: Session;
  getState: () => AppState;
  dispatch: (a: Action) => void;
}): void {
  window.__evomotionTest = {
    crashWorker: (index) => deps.tracker.crash(index),
    watch(genome, label = 'test genome', physics = {}) {
      const state = deps.getState();
      if (!state.catalog) throw new Error('the app is not ready yet');
      const base = configFor(state.catalog, state.evolve.form.figure, state.evolve.form.problem);
      const config = { ...base, physics: { ...base.physics, ...physics } };
      deps.session.watch({ origin: 'test', label, genome: Float64Array.from(genome), config, fitness: NaN, noTouch: [] });
      deps.dispatch({ type: 'tab', tab: 'watch' });
    },
  };
}
