/**
 * The Evolve view: choose a figure, problem, algorithm, seed and budget; start, pause,
 * resume, stop; watch the progress, the live best-so-far chart and the best controller
 * so far, replayed in a loop.
 */
import { configFor, MAX_UI_BUDGET, parseWhole, type Catalog } from '../app/catalog';
import { curveValues } from '../app/curve';
import { activeRate, elapsedSeconds, isActive, PACES, STUDY_FORM, type EvolveForm, type RunStatus } from '../app/evolve';
import { basisText, EtaEstimator } from '../app/eta';
import * as fmt from '../app/format';
import type { Parallelism } from '../app/jobs';
import { createLiveChart, type LiveChart } from '../plot/live';
import { boundsOf, fitCamera, replayScale, followCamera, type Camera } from '../render/camera';
import { drawBackdrop, drawCom, drawFigure, drawGroundMarks, drawTrail, fitCanvas } from '../render/figure';
import { comTrail, contactsOf, poseAt, traceExtent, type Trace } from '../render/trace';
import { byId, checkWholeField, fillSelect, setAttr, setText } from './dom';
import type { Part } from './shell';
import type { ViewDeps } from './view';

/** localStorage key: the user hid the introduction. */
const INTRO_HIDDEN = 'evomotion.introHidden.v1';

const readFlag = (key: string): boolean => {
  try {
    return localStorage.getItem(key) === '1';
  } catch {
    return false; // storage blocked: show it
  }
};
const writeFlag = (key: string): void => {
  try {
    localStorage.setItem(key, '1');
  } catch {
    /* storage blocked: hidden until reload */
  }
};

/** Frames per second of the best-so-far preview while a run is going on. */
const PREVIEW_RUNNING_FPS = 20;
export function createEvolveView(deps: ViewDeps): Part {
  // The run's time-left estimate (app/eta.ts), on the run's active clock (pauses left out).
  let eta: { id: string; evaluations: number; est: EtaEstimator; last: ReturnType<EtaEstimator['observe']> } | null = null;
  const runEta = (run: NonNullable<ReturnType<ViewDeps['getState']>['evolve']['run']>): ReturnType<EtaEstimator['observe']> => {
    if (!eta || eta.id !== run.id) {
      const est = new EtaEstimator({ slots: 1, priorSecondsPerEval: 1 / 1800 });
      eta = { id: run.id, evaluations: -1, est, last: est.at(0) };
    }
    if (eta.evaluations !== run.evaluations) {
      eta.evaluations = run.evaluations;
      eta.last = eta.est.observe(elapsedSeconds(run, Date.now()) * 1000, [
        { id: run.id, kind: 'run', evaluations: run.evaluations, budget: run.budget },
      ]);
    }
    return eta.last;
  };

  const { dispatch, session } = deps;
  const form = byId<HTMLFormElement>('evolve-form');
  const figure = byId<HTMLSelectElement>('evolve-figure');
  const problem = byId<HTMLSelectElement>('evolve-problem');
  const algorithm = byId<HTMLSelectElement>('evolve-algorithm');
  const seed = byId<HTMLInputElement>('evolve-seed');
  const budget = byId<HTMLInputElement>('evolve-budget');
  const parallelism = byId<HTMLSelectElement>('evolve-parallelism');
  const start = byId<HTMLButtonElement>('evolve-start');
  const pause = byId<HTMLButtonElement>('evolve-pause');
  const stop = byId<HTMLButtonElement>('evolve-stop');
  const watchBtn = byId<HTMLButtonElement>('evolve-watch');
  const formError = byId('evolve-form-error');
  const progress = byId('evolve-progress');
  const canvas = byId<HTMLCanvasElement>('scene');
  const note = byId('canvas-note');
  const ctx = canvas.getContext('2d');

  let chart: LiveChart | null = null;
  const errors = new Map<string, string>();

  const patch = (p: Partial<EvolveForm>): void => dispatch({ type: 'evolve-form', patch: p });
  figure.addEventListener('change', () => patch({ figure: figure.value }));
  problem.addEventListener('change', () => patch({ problem: problem.value }));
  algorithm.addEventListener('change', () => patch({ algorithm: algorithm.value }));
  parallelism.addEventListener('change', () => patch({ parallelism: parallelism.value as Parallelism | 'auto' }));
  const numeric = (input: HTMLInputElement, key: 'seed' | 'budget', lo: number, hi: number, what: string): void => {
    const v = checkWholeField(input, errors, key, lo, hi, what);
    if (v !== null) patch({ [key]: v });
    showErrors();
  };
  seed.addEventListener('input', () => numeric(seed, 'seed', 0, 2 ** 32 - 1, 'The seed'));
  budget.addEventListener('input', () => numeric(budget, 'budget', 1, MAX_UI_BUDGET, 'The budget'));
  byId('evolve-budget-chips').addEventListener('click', (e) => {
    const b = (e.target as HTMLElement).closest<HTMLElement>('[data-budget]');
    if (!b || budget.disabled) return;
    budget.value = b.dataset.budget!;
    numeric(budget, 'budget', 1, MAX_UI_BUDGET, 'The budget');
  });
  const showErrors = (): void => {
    const text = [...errors.values()].join(' ');
    formError.hidden = !text;
    setText(formError, text);
    start.disabled = !!text || start.dataset.busy === 'true';
  };

  // The introduction: hidden for good once the user hides it.
  const intro = byId('intro');
  intro.hidden = readFlag(INTRO_HIDDEN);
  byId('intro-hide').addEventListener('click', () => {
    intro.hidden = true;
    writeFlag(INTRO_HIDDEN);
    byId<HTMLButtonElement>('evolve-start').focus();
  });
  byId('intro-study').addEventListener('click', () => {
    patch(STUDY_FORM);
    budget.value = String(STUDY_FORM.budget);
    problem.focus();
  });

  form.addEventListener('submit', (e) => {
    e.preventDefault();
    if (errors.size === 0) session.startEvolve();
  });
  pause.addEventListener('click', () => {
    const run = deps.getState().evolve.run;
    if (run?.status === 'paused') session.resumeEvolve();
    else session.pauseEvolve();
  });
  stop.addEventListener('click', () => session.stopEvolve());
  const pace = byId<HTMLSelectElement>('evolve-pace');
  pace.replaceChildren(...PACES.map((p) => new Option(p.label, String(p.ms))));
  pace.addEventListener('change', () => session.paceEvolve(Number(pace.value)));
  watchBtn.addEventListener('click', () => session.watchBest());

  // --- the preview: the best so far, replayed in a loop (or the pose at t = 0) ---
  let previewTrace: Trace | null = null;
  let previewT = 0;
  let previewCenter = NaN;
  let lastFrame = 0;
  let raf = 0;
  let rods: Uint32Array | null = null;
  let noTouch: number[] = [];
  let staticNodes: Float64Array | null = null;

  const drawPreview = (): void => {
    if (!ctx) return;
    const dpr = window.devicePixelRatio || 1;
    const { width, height } = fitCanvas(canvas, dpr);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    let cam: Camera;
    if (previewTrace && rods) {
      const pose = poseAt(previewTrace, previewT);
      const extent = traceExtent(previewTrace) ?? { minX: -1, minY: 0, maxX: 1, maxY: 1.5 };
      const scale = replayScale(extent, width, height, { minSpan: 1.6 });
      if (!pose) return;
      previewCenter = pose.com[0];
      cam = followCamera(previewCenter, scale, width, height);
      drawBackdrop(ctx, cam, width, height);
      drawGroundMarks(ctx, cam, width);
      drawTrail(ctx, cam, comTrail(previewTrace, pose.frame, 200));
      const contacts = contactsOf(previewTrace, pose.senses);
      drawFigure(ctx, cam, { nodes: pose.nodes, rods }, undefined, { contacts, noTouch });
      drawCom(ctx, cam, pose.com);
      return;
    }
    const bounds = staticNodes ? boundsOf(staticNodes) : null;
    cam = fitCamera(bounds ?? { minX: -1, minY: 0, maxX: 1, maxY: 1.5 }, width, height);
    drawBackdrop(ctx, cam, width, height);
    if (staticNodes && rods && bounds) drawFigure(ctx, cam, { nodes: staticNodes, rods }, undefined, { noTouch });
  };

  const loop = (t: number): void => {
    raf = 0;
    const state = deps.getState();
    if (!previewTrace || state.tab !== 'evolve') return;
    // While a run goes on, the workers need the cores: the preview paints at most
    // PREVIEW_RUNNING_FPS frames per second (a full repaint of the canvas each).
    const running = state.evolve.run?.status === 'running';
    if (running && lastFrame && t - lastFrame < 1000 / PREVIEW_RUNNING_FPS - 2) {
      raf = requestAnimationFrame(loop);
      return;
    }
    const dt = lastFrame ? Math.min((t - lastFrame) / 1000, 0.1) : 0;
    lastFrame = t;
    previewT += dt;
    if (previewT > previewTrace.duration + 0.8) previewT = 0; // a short pause at the end
    drawPreview();
    raf = requestAnimationFrame(loop);
  };
  const ensureLoop = (): void => {
    if (!raf && previewTrace) {
      lastFrame = 0;
      raf = requestAnimationFrame(loop);
    }
  };
  new ResizeObserver(() => drawPreview()).observe(canvas);

  const fillForm = (catalog: Catalog, f: EvolveForm): void => {
    fillSelect(
      figure,
      catalog.figures.map((x) => ({ value: x.id, label: `${x.name} (${x.rods} rods)` })),
      f.figure,
    );
    fillSelect(
      problem,
      catalog.problems.map((x) => ({
        value: x.id,
        label: x.id === STUDY_FORM.problem ? `${x.name} (the study's)` : x.name,
        title: x.description,
      })),
      f.problem,
    );
    fillSelect(
      algorithm,
      catalog.algorithms.map((a) => ({ value: a.name, label: a.name, group: a.family, title: a.summary })),
      f.algorithm,
    );
    if (parallelism.value !== f.parallelism) parallelism.value = f.parallelism;
    setText(byId('evolve-problem-hint'), catalog.problems.find((p) => p.id === f.problem)?.description ?? '');
    setText(byId('evolve-algorithm-hint'), catalog.algorithms.find((a) => a.name === f.algorithm)?.summary ?? '');
    if (document.activeElement !== seed && parseWhole(seed.value, 0, 2 ** 32 - 1) !== f.seed) seed.value = String(f.seed);
    if (document.activeElement !== budget && parseWhole(budget.value, 1, MAX_UI_BUDGET) !== f.budget) budget.value = String(f.budget);
  };

  return {
    render(state, prev) {
      const ev = state.evolve;
      const run = ev.run;
      if (state.catalog && (state.catalog !== prev?.catalog || ev.form !== prev?.evolve.form)) fillForm(state.catalog, ev.form);

      const active = isActive(run);
      const ready = state.phase === 'ready' && !!state.catalog;
      if (ev.pace !== prev?.evolve.pace) {
        pace.value = String(ev.pace);
        progress.dataset.pace = String(ev.pace);
      }
      start.dataset.busy = String(active || !ready);
      for (const el of [figure, problem, algorithm, seed, budget, parallelism]) el.disabled = active || !ready;
      start.disabled = active || !ready || errors.size > 0;
      setText(start, run && !active ? 'Start again' : 'Start');
      pause.disabled = !run || (run.status !== 'running' && run.status !== 'paused');
      setText(pause, run?.status === 'paused' ? 'Resume' : 'Pause');
      stop.disabled = !run || (run.status !== 'running' && run.status !== 'paused');
      watchBtn.disabled = !run?.best;

      // Progress.
      if (run !== prev?.evolve.run) {
        progress.dataset.status = run?.status ?? 'idle';
        progress.dataset.evaluations = String(run?.evaluations ?? 0);
        progress.dataset.best = run ? String(run.bestFitness) : '';
        progress.dataset.invalid = String(run?.invalid ?? 0);
        const frac = run ? fmt.fraction(run.evaluations, run.budget) : 0;
        byId('evolve-bar-fill').style.width = `${(frac * 100).toFixed(2)}%`;
        setAttr(byId('evolve-bar'), 'aria-valuenow', String(Math.floor(frac * 100)));
        setText(byId('evolve-status'), run ? STATUS_TEXT[run.status] : 'no run yet');
        byId('evolve-status').dataset.status = run?.status ?? 'idle';
        setText(
          byId('evolve-count'),
          run ? `${fmt.count(run.evaluations)} / ${fmt.count(run.budget)} evaluations` : `0 / ${fmt.count(ev.form.budget)} evaluations`,
        );
        setText(byId('evolve-percent'), run ? fmt.percent(run.evaluations, run.budget) : '0 %');
        const best = byId('evolve-best');
        setText(best, run ? (run.evaluations === 0 ? '—' : fmt.fitness(run.bestFitness)) : '—');
        best.title = run ? String(run.bestFitness) : '';
        best.classList.toggle('invalid', !!run && run.evaluations > 0 && run.bestFitness === -Infinity);
        // Average evaluations/s over the time the run was running (pauses left out).
        const rate = run ? activeRate(run, Date.now()) || run.evalsPerSecond : 0;
        setText(byId('evolve-rate'), run && run.evaluations > 0 ? fmt.rate(rate) : '—');
        const eta = !run
          ? '—'
          : run.status === 'paused'
            ? 'paused'
            : run.status === 'running' && run.evaluations === 0
              ? 'starting…'
              : run.status === 'running'
                ? `about ${fmt.duration(runEta(run).seconds)}`
                : run.status === 'stopping'
                  ? 'stopping…'
                  : run.status === 'done'
                    ? 'done'
                    : '—';
        setText(byId('evolve-eta'), eta);
        setText(
          byId('evolve-eta-basis'),
          run?.status === 'running' && run.evaluations > 0
            ? `Time left from ${basisText(runEta(run).basis)} (pauses left out); recalled evaluations are about ten times faster, so the rate is learnt as it goes.`
            : '',
        );
        setText(byId('evolve-elapsed'), run ? fmt.duration(elapsedSeconds(run, Date.now())) : '—');
        setText(
          byId('evolve-invalid'),
          run
            ? run.invalid
              ? `${fmt.count(run.invalid)} (${((100 * run.invalid) / Math.max(run.evaluations, 1)).toFixed(1)} %)`
              : '0'
            : '—',
        );
        const words = run ? deps.lens()?.factsOrNull(run.spec.config)?.fitnessText : null;
        setText(
          byId('evolve-fitness-words'),
          run?.error
            ? `The run failed: ${run.error}`
            : words
              ? `Fitness: ${words}. Higher is better; “invalid” marks a controller whose simulation broke the physics guards.`
              : '',
        );

        // The live chart (created on first use, so an idle page has no uPlot).
        if (run) {
          if (!chart) {
            byId('evolve-chart-empty').hidden = true;
            chart = createLiveChart(byId('evolve-chart'));
          }
          if (run.curve !== prev?.evolve.run?.curve || run.budget !== prev?.evolve.run?.budget)
            chart.update(curveValues(run.curve), run.budget);
        }
      }

      // Preview: the run's best so far (the trace Watch holds for it), else the figure at t = 0.
      const w = state.watch;
      const lens = deps.lens();
      const trace = run && w.source?.origin === run.id ? w.trace : null;
      const before = prev?.evolve.run;
      const config = run ? run.spec.config : state.catalog ? formConfig(state.catalog, ev.form) : null;
      if (
        config &&
        lens &&
        // Not on every progress report: only what the preview shows.
        (run?.id !== before?.id ||
          run?.spec !== before?.spec ||
          active !== isActive(before ?? null) ||
          w.source !== prev?.watch.source ||
          ev.form !== prev?.evolve.form ||
          trace !== previewTrace ||
          state.catalog !== prev?.catalog)
      ) {
        const facts = lens.factsOrNull(config);
        rods = facts?.rods ?? null;
        noTouch = facts?.noTouch ?? [];
        staticNodes = facts?.nodes ?? null;
        const figName = state.catalog?.figures.find((f) => f.id === (run?.choice.figure ?? ev.form.figure))?.name ?? 'Figure';
        setText(byId('figure-title'), trace ? `${figName}: best so far` : figName);
        setText(
          byId('figure-sub'),
          trace && w.source
            ? `Fitness ${fmt.fitness(w.source.fitness)} · ${w.source.label}. Replayed in a loop; open Watch for the controls.`
            : run && active
              ? 'The best controller is replayed here when the run ends or is stopped.'
              : 'Pose at t = 0, computed by the WASM core.',
        );
        if (trace !== previewTrace) {
          previewTrace = trace;
          previewT = 0;
        }
        drawPreview();
      } else if (!config && state.figure && !staticNodes) {
        rods = state.figure.rods;
        staticNodes = state.figure.nodes;
        drawPreview();
      }
      if (state.failure) setText(byId('figure-sub'), '');
      note.hidden = !state.failure && (staticNodes !== null || state.figure !== null);
      setText(note, state.failure ? 'Nothing to show: the physics core is not running.' : 'Starting the physics core…');
      if (state.tab === 'evolve') ensureLoop();
    },
  };
}

/** The form's configuration, or null if the catalogue lacks its figure or problem. */
function formConfig(catalog: Catalog, form: EvolveForm): ReturnType<typeof configFor> | null {
  try {
    return configFor(catalog, form.figure, form.problem);
  } catch {
    return null;
  }
}

const STATUS_TEXT: Record<RunStatus, string> = {
  running: 'running',
  paused: 'paused',
  stopping: 'stopping…',
  done: 'done',
  stopped: 'stopped',
  failed: 'failed',
};
