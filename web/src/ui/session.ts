/**
 * What the views' buttons set in motion: searches in the worker pool (through the
 * coordinator) and replays (through the page's lens core). Every outcome comes back to
 * the state as an action; nothing here renders.
 */
import { configFor, MAX_UI_BUDGET, runSpecFor, type ConfigJson } from '../app/catalog';
import type { RunSpecJson } from '../app/catalog';
import { atlasActive, type AtlasForm } from '../app/atlas';
import { compareJobs, runOrder } from '../app/compare';
import { count } from '../app/format';
import type { BestSoFar } from '../app/evolve';
import type { JobResult, RunHandle, SearchService } from '../app/jobs';
import type { Action, AppState } from '../app/state';
import type { WatchSource } from '../app/watch';
import type { Lens } from '../render/lens';
import type { Trace } from '../render/trace';
import { parallelismOf } from '../workers/coordinator';
import { TraceCancelled, type TraceJob, type Traces } from './traces';
import { errorMessage } from '../wasm/core';

/**
 * Evaluations in one step of "Show the search": the run's generation when its spec names
 * a population (per deme, times the demes), at least 10 (a climber's generation of 1
 * would crawl); 20 for a preset, whose population the core knows.
 */
export function generationOf(spec: RunSpecJson): number {
  const a = spec.algorithm as { population?: number; demes?: number };
  return a.population ? Math.max(10, a.population * (a.demes ?? 1)) : 20;
}

export interface Session {
  startEvolve(): void;
  pauseEvolve(): void;
  /** "Show the search" at `ms` between batches (0: full speed), for this run and the next. */
  paceEvolve(ms: number): void;
  resumeEvolve(): void;
  stopEvolve(): void;
  /** Replays the current run's best controller in Watch (and switches to it). */
  watchBest(): void;
  /** Replays random_genome(seed) of the Evolve form's configuration. */
  watchRandom(seed?: number): void;
  /** Replays any genome on any configuration (tests, the gallery); resolves with its trace. */
  watch(source: WatchSource, autoplay?: boolean): Promise<Trace | null>;
  /** Cancels a replay being computed off the page; Watch keeps what it showed before. */
  cancelTrace(): void;
  startCompare(): void;
  stopCompare(): void;
  /** Starts filling the Atlas form's behaviour grid (MAP-Elites, or another search mapped on it). */
  startAtlas(): void;
  stopAtlas(): void;
  /** Replays the elite of `cell` of the archive on show in Watch (and switches to it). */
  watchElite(cell: number): void;
}

export function createSession(deps: {
  getState: () => AppState;
  dispatch: (a: Action) => void;
  search: () => SearchService | null;
  lens: () => Lens | null;
  traces: () => Traces;
  now?: () => number;
}): Session {
  const { getState, dispatch } = deps;
  const now = deps.now ?? (() => Date.now());
  let handle: RunHandle | null = null;
  /** Evaluations in one step of the run under way at a pace. */
  let generation = 10;
  let compareAbort: AbortController | null = null;
  let atlasHandle: RunHandle | null = null;

  const notice = (level: 'info' | 'warn' | 'error', text: string): void => dispatch({ type: 'notice', level, text, at: now() });

  const noTouchOf = (config: ConfigJson): number[] => config.figure.noTouch ?? [];

  // A trace too long for the page runs in the trace worker: one at a time. A newer best
  // of the run being traced waits for it (so some best is always shown); anything else
  // cancels it.
  let tracing: { job: TraceJob; origin: string } | null = null;
  let queued: { source: WatchSource; autoplay?: boolean; resolve: (t: Trace | null) => void } | null = null;

  const loaded = (source: WatchSource, autoplay: boolean | undefined, trace: Trace | null, failure: unknown): Trace | null => {
    const lens = deps.lens();
    let error = failure === null ? null : errorMessage(failure);
    if (trace && !trace.valid && lens) error = lens.invalidReason(trace.reasonCode);
    const fitnessText = lens?.factsOrNull(source.config)?.fitnessText ?? '';
    // A controller no search scored (NaN) scores what its trace says.
    const scored = Number.isNaN(source.fitness) && trace ? { ...source, fitness: trace.fitness } : source;
    dispatch({ type: 'watch-load', source: scored, trace, error, fitnessText, autoplay });
    return trace;
  };

  const traceInWorker = (source: WatchSource, autoplay: boolean | undefined): Promise<Trace | null> => {
    const traces = deps.traces();
    const job = traces.inWorker(source.config, source.genome, (progress) =>
      dispatch({ type: 'watch-pending', label: source.label, progress }),
    );
    tracing = { job, origin: source.origin };
    dispatch({ type: 'watch-pending', label: source.label, progress: 0 });
    const settle = (trace: Trace | null, failure: unknown): Trace | null => {
      if (tracing?.job === job) tracing = null;
      const result = failure instanceof TraceCancelled ? null : loaded(source, autoplay, trace, failure);
      if (failure instanceof TraceCancelled && !tracing) dispatch({ type: 'watch-pending-end' });
      const waiting = queued;
      queued = null;
      if (waiting && !tracing) void traceInWorker(waiting.source, waiting.autoplay).then(waiting.resolve);
      return result;
    };
    return job.result.then(
      (trace) => settle(trace, null),
      (error: unknown) => settle(null, error),
    );
  };

  /** Loads `source` into Watch; resolves with its trace (null if it failed or was cancelled). */
  const load = (source: WatchSource, autoplay?: boolean): Promise<Trace | null> => {
    const lens = deps.lens();
    if (!lens) return Promise.resolve(null);
    if (deps.traces().heavy(source.config)) {
      if (tracing && tracing.origin === source.origin) {
        queued?.resolve(null);
        return new Promise((resolve) => {
          queued = { source, autoplay, resolve };
        });
      }
      cancelTrace();
      return traceInWorker(source, autoplay);
    }
    cancelTrace();
    try {
      return Promise.resolve(loaded(source, autoplay, lens.trace(source.config, source.genome), null));
    } catch (e) {
      return Promise.resolve(loaded(source, autoplay, null, e));
    }
  };

  function cancelTrace(): void {
    queued?.resolve(null);
    queued = null;
    tracing?.job.cancel();
  }

  const sourceOfBest = (best: BestSoFar, final: boolean): WatchSource | null => {
    const run = getState().evolve.run;
    if (!run) return null;
    const { choice } = run;
    const when =
      final && best.evaluations >= run.budget
        ? `after all ${count(run.budget)} evaluations`
        : `best after ${count(best.evaluations)} of ${count(run.budget)} evaluations`;
    return {
      origin: run.id,
      label: `${choice.algorithm}, seed ${choice.seed} · ${when}`,
      genome: best.genome,
      config: run.spec.config,
      fitness: best.fitness,
      noTouch: noTouchOf(run.spec.config),
      evaluations: best.evaluations,
    };
  };

  const finishEvolve = (id: string, r: JobResult): void => {
    dispatch({ type: 'evolve-finished', result: r, at: now() });
    const run = getState().evolve.run;
    if (run?.id === id && run.best) {
      const src = sourceOfBest(run.best, true);
      const w = getState().watch;
      // Follow the run in Watch unless the user is replaying something else.
      if (src && (!w.source || w.source.origin === id || w.source.origin.startsWith('run-'))) void load(src, true);
    }
    if (r.stopped) notice('info', `Run stopped after ${count(r.evaluations)} evaluations; its best controller is kept.`);
  };

  return {
    startEvolve() {
      const state = getState();
      const search = deps.search();
      if (!search || !state.catalog) return;
      const f = state.evolve.form;
      if (!(f.budget >= 1 && f.budget <= MAX_UI_BUDGET) || !Number.isSafeInteger(f.seed) || f.seed < 0) return;
      handle?.stop();
      const id = `run-${state.evolve.started + 1}`;
      let spec: ReturnType<typeof runSpecFor>;
      try {
        spec = runSpecFor(state.catalog, f);
      } catch (e) {
        notice('error', errorMessage(e));
        return;
      }
      dispatch({ type: 'evolve-started', id, spec, at: now() });
      // 'auto', or a mode that only some algorithms have (islands, lineages) for another: the coordinator's choice.
      const mode =
        f.parallelism === 'auto' ||
        ((f.parallelism === 'demes' || f.parallelism === 'lineages') && parallelismOf(f.algorithm) !== f.parallelism)
          ? undefined
          : f.parallelism;
      const h = search.runSearch({ id, spec }, mode);
      handle = h;
      generation = generationOf(spec);
      if (state.evolve.pace > 0) h.setPace({ evaluations: generation, ms: state.evolve.pace });
      h.onProgress((progress) => dispatch({ type: 'evolve-progress', progress }));
      h.onCurve((start, values) => dispatch({ type: 'evolve-curve', id, start, values }));
      h.onBest((best) => {
        dispatch({ type: 'evolve-best', id, best });
        const src = sourceOfBest(best, false);
        const w = getState().watch;
        if (src && (!w.source || w.source.origin === id)) void load(src, w.source ? undefined : true);
      });
      h.result.then(
        (r) => {
          if (handle === h) handle = null;
          finishEvolve(id, r);
        },
        (e: unknown) => {
          if (handle === h) handle = null;
          dispatch({ type: 'evolve-failed', id, message: errorMessage(e), at: now() });
        },
      );
    },
    paceEvolve(ms) {
      dispatch({ type: 'evolve-pace', ms });
      handle?.setPace(ms > 0 ? { evaluations: generation, ms } : null);
    },
    pauseEvolve() {
      const run = getState().evolve.run;
      if (!handle || run?.status !== 'running') return;
      handle.pause();
      dispatch({ type: 'evolve-paused', id: run.id, at: now() });
    },
    resumeEvolve() {
      const run = getState().evolve.run;
      if (!handle || run?.status !== 'paused') return;
      handle.resume();
      dispatch({ type: 'evolve-resumed', id: run.id, at: now() });
    },
    stopEvolve() {
      const run = getState().evolve.run;
      if (!handle || !run) return;
      handle.stop();
      dispatch({ type: 'evolve-stopping', id: run.id });
    },
    watchBest() {
      const run = getState().evolve.run;
      if (run?.best) {
        const src = sourceOfBest(run.best, run.status === 'done');
        if (src) void load(src, true);
      }
      dispatch({ type: 'tab', tab: 'watch' });
    },
    watchRandom(seed) {
      const state = getState();
      const lens = deps.lens();
      if (!lens || !state.catalog) return;
      const f = state.evolve.form;
      const s = seed ?? Math.floor(Math.random() * 1_000_000);
      const config = configFor(state.catalog, f.figure, f.problem);
      const genome = lens.randomGenome(config, s);
      const figure = state.catalog.figures.find((x) => x.id === f.figure)?.name ?? f.figure;
      // The search did not score this one: its fitness is the trace's own.
      void load(
        {
          origin: `random-${s}`,
          label: `${figure} · random controller, seed ${s}`,
          genome,
          config,
          fitness: Number.NaN,
          noTouch: noTouchOf(config),
        },
        true,
      );
    },
    watch(source, autoplay = true) {
      return load(source, autoplay);
    },
    cancelTrace,
    startCompare() {
      const state = getState();
      const search = deps.search();
      if (!search || !state.catalog || state.compare.status === 'running' || state.compare.status === 'stopping') return;
      let planned: ReturnType<typeof compareJobs>;
      try {
        planned = compareJobs(state.catalog, state.compare.form);
      } catch (e) {
        notice('error', errorMessage(e));
        return;
      }
      if (planned.length === 0) return;
      compareAbort = new AbortController();
      const abort = compareAbort;
      dispatch({ type: 'compare-started', jobs: planned.map((p) => p.info), at: now() });
      search
        .runJobs(
          runOrder(planned.map((p) => ({ ...p.job, run: p.info.run }))).map(({ id, spec }) => ({ id, spec })),
          (progress) => dispatch({ type: 'compare-progress', progress }),
          abort.signal,
          // Per-job results as they end (the coordinator's onResult extension), so the
          // charts can fill in while the comparison runs.
          (result: JobResult) => dispatch({ type: 'compare-result', result }),
        )
        .then(
          (results) => {
            if (compareAbort === abort) compareAbort = null;
            dispatch({ type: 'compare-results', results, at: now() });
          },
          (e: unknown) => {
            if (compareAbort === abort) compareAbort = null;
            dispatch({ type: 'compare-failed', message: errorMessage(e), at: now() });
          },
        );
    },
    stopCompare() {
      if (!compareAbort) return;
      compareAbort.abort();
      dispatch({ type: 'compare-stopping' });
    },
    startAtlas() {
      const state = getState();
      const search = deps.search();
      if (!search || !state.catalog || atlasActive(state.atlas.shown)) return;
      const f = state.atlas.form;
      if (!(f.budget >= 1 && f.budget <= MAX_UI_BUDGET) || !Number.isSafeInteger(f.seed) || f.seed < 0) return;
      let spec: ReturnType<typeof runSpecFor> & { grid: AtlasForm['grid'] };
      try {
        spec = { ...runSpecFor(state.catalog, f), grid: f.grid };
      } catch (e) {
        notice('error', errorMessage(e));
        return;
      }
      const id = `atlas-${state.atlas.started + 1}`;
      const figure = state.catalog.figures.find((x) => x.id === f.figure)?.name ?? f.figure;
      const problem = state.catalog.problems.find((x) => x.id === f.problem)?.name ?? f.problem;
      dispatch({ type: 'atlas-started', id, spec, title: `${figure} · ${problem} · ${f.algorithm}, seed ${f.seed}`, at: now() });
      const h = search.runSearch({ id, spec });
      atlasHandle = h;
      h.onProgress((progress) => dispatch({ type: 'atlas-progress', progress }));
      h.onArchive((update) => dispatch({ type: 'atlas-archive', id, update }));
      h.result.then(
        (r) => {
          if (atlasHandle === h) atlasHandle = null;
          dispatch({ type: 'atlas-finished', result: r, at: now() });
          if (r.stopped) notice('info', `Atlas run stopped after ${count(r.evaluations)} evaluations; its archive is kept.`);
        },
        (e: unknown) => {
          if (atlasHandle === h) atlasHandle = null;
          dispatch({ type: 'atlas-failed', id, message: errorMessage(e), at: now() });
        },
      );
    },
    stopAtlas() {
      const shown = getState().atlas.shown;
      if (!atlasHandle || !shown) return;
      atlasHandle.stop();
      dispatch({ type: 'atlas-stopping', id: shown.id });
    },
    watchElite(cell) {
      const shown = getState().atlas.shown;
      const elite = shown?.elites.get(cell);
      if (!shown || !elite) return;
      void load(
        {
          origin: `${shown.id}#${cell}`,
          label: `${shown.title} · cell ${cell} (found after ${count(elite.foundAt)} evaluations)`,
          genome: elite.genome,
          config: shown.config,
          fitness: elite.fitness,
          noTouch: noTouchOf(shown.config),
          evaluations: elite.foundAt,
        },
        true,
      );
      dispatch({ type: 'tab', tab: 'watch' });
    },
  };
}
