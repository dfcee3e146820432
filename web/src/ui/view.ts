/** Renders an {@link AppState} into the page shell of index.html. No logic beyond display. */
import { describeFailure } from '../app/errors';
import { readyCount, type AppState } from '../app/state';
import { boundsOf, fitCamera } from '../render/camera';
import { drawBackdrop, drawFigure, fitCanvas } from '../render/figure';

function byId<T extends HTMLElement = HTMLElement>(id: string): T {
  const el = document.getElementById(id);
  if (!el) throw new Error(`index.html has no #${id}`);
  return el as T;
}

/** Shortest text that reads back as the same number (what the golden files hold). */
export const exactNumber = (v: number): string => String(v);

export interface View {
  render(state: AppState): void;
}

export function createView(win: Window = window): View {
  const status = byId('status');
  const canvas = byId<HTMLCanvasElement>('scene');
  const note = byId('canvas-note');
  const ctx = canvas.getContext('2d');
  let last: AppState | null = null;

  const drawScene = (state: AppState): void => {
    if (!ctx) return;
    const dpr = win.devicePixelRatio || 1;
    const { width, height } = fitCanvas(canvas, dpr);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const bounds = state.figure ? boundsOf(state.figure.nodes) : null;
    const cam = fitCamera(bounds ?? { minX: -1, minY: 0, maxX: 1, maxY: 1.5 }, width, height);
    drawBackdrop(ctx, cam, width, height);
    if (state.figure && bounds) drawFigure(ctx, cam, state.figure);
  };

  new ResizeObserver(() => {
    if (last) drawScene(last);
  }).observe(canvas);

  const text = (id: string, value: string): void => {
    byId(id).textContent = value;
  };

  return {
    render(state) {
      last = state;
      const ready = readyCount(state);
      status.dataset.phase = state.phase;
      status.dataset.workersStarted = String(state.poolSize);
      status.dataset.workersReady = String(ready);
      text('phase-pill', state.phase);
      text('workers-ready', state.poolSize ? `${ready} / ${state.poolSize}` : '—');

      const dots = byId('worker-dots');
      dots.replaceChildren(
        ...Array.from({ length: state.poolSize }, (_, i) => {
          const dot = document.createElement('span');
          const s = state.workers[i]?.state ?? 'starting';
          dot.className = `dot ${s}`;
          dot.title = `worker ${i + 1}: ${s}`;
          return dot;
        }),
      );

      if (state.core) {
        text('physics-version', String(state.core.physicsVersion));
        text('physics-badge', `physics v${state.core.physicsVersion}`);
        text('genome-len', `${state.core.genomeLen} genes`);
        status.dataset.physicsVersion = String(state.core.physicsVersion);
      }
      if (state.figure) {
        const rods = state.figure.rods.length / 2;
        const nodes = state.figure.nodes.length / 2;
        text('figure-facts', `${rods} rods, ${nodes} nodes`);
        text('figure-title', state.core?.figureName ?? 'Default figure');
      }
      const fitness = byId('fitness');
      if (state.evaluation) {
        const e = state.evaluation;
        fitness.textContent = Number.isFinite(e.fitness) ? e.fitness.toFixed(4) : String(e.fitness);
        fitness.dataset.value = exactNumber(e.fitness);
        fitness.title = exactNumber(e.fitness);
        status.dataset.fitness = exactNumber(e.fitness);
        text(
          'fitness-note',
          e.valid
            ? `valid simulation · ${e.terms.length} fitness term${e.terms.length === 1 ? '' : 's'}`
            : `invalid simulation (reason code ${e.reasonCode})`,
        );
      }

      const error = byId('error');
      if (state.failure) {
        const msg = describeFailure(state.failure);
        text('error-title', msg.title);
        text('error-detail', msg.detail);
        byId('error-hints').replaceChildren(
          ...msg.hints.map((h) => {
            // `text in backticks` is shown as code.
            const li = document.createElement('li');
            h.split('`').forEach((part, i) => {
              if (i % 2 === 0) li.append(part);
              else li.append(Object.assign(document.createElement('code'), { textContent: part }));
            });
            return li;
          }),
        );
        error.dataset.stage = state.failure.stage;
        error.hidden = false;
        note.textContent = 'Nothing to show: the physics core is not running.';
        note.hidden = false;
      } else {
        error.hidden = true;
        note.hidden = state.figure !== null;
      }
      drawScene(state);
    },
  };
}
