/**
 * "How it got here": the film strip of a run's improvements. Every time the best so far
 * improved, the strip gains a frame — the strobe picture of that controller's motion (its
 * poses every quarter second, older ones fainter), its fitness and when it was found —
 * live while the run goes on and kept with the run (app/keep.ts). Choosing a frame
 * replays that controller in Watch.
 */
import type { BestSoFar, EvolveRun } from '../app/evolve';
import * as fmt from '../app/format';
import type { Action, AppState } from '../app/state';
import { comPath } from '../export';
import { sampleMotion } from '../export/motion';
import { writeStrobe } from '../export/strobe';
import type { Lens } from '../render/lens';
import { byId, h, setText } from './dom';
import type { Session } from './session';
import type { Part } from './shell';
import { PAGE_TRACE_STEPS } from './traces';

/** The strobe's interval between poses (ms). */
const EVERY_MS = 250;

export interface FilmDeps {
  dispatch: (a: Action) => void;
  session: Session;
  lens: () => Lens | null;
}

export function createFilmStrip(deps: FilmDeps): Part {
  const card = byId('evolve-film');
  const list = byId<HTMLOListElement>('evolve-film-list');
  const note = byId('evolve-film-note');
  // One picture per controller (the genome object is the key: improvements never change).
  const pictures = new WeakMap<Float64Array, string | null>();

  const pictureOf = (run: EvolveRun, best: BestSoFar): string | null => {
    const known = pictures.get(best.genome);
    if (known !== undefined) return known;
    let url: string | null = null;
    const lens = deps.lens();
    try {
      const facts = lens?.factsOrNull(run.spec.config);
      // A motion too long to trace on the page gets no picture (Watch traces it off the page).
      if (lens && facts && facts.steps <= PAGE_TRACE_STEPS) {
        const trace = lens.trace(run.spec.config, best.genome);
        const motion = sampleMotion(trace, run.spec.config.figure, { fps: 1000 / EVERY_MS, from: 0, to: trace.duration });
        const pic = writeStrobe(motion, { everyMs: EVERY_MS, path: comPath(trace, 0, trace.duration) });
        url = `data:image/svg+xml;charset=utf-8,${encodeURIComponent(pic.svg)}`;
      }
    } catch {
      url = null;
    }
    pictures.set(best.genome, url);
    return url;
  };

  const watch = (run: EvolveRun, k: number): void => {
    const best = run.improvements[k];
    if (!best) return;
    const { choice } = run;
    void deps.session.watch(
      {
        origin: `film-${run.id}-${k}`,
        label: `${choice.algorithm}, seed ${choice.seed} · improvement ${k + 1} of ${run.improvements.length}, found after ${fmt.count(best.evaluations)} evaluations`,
        genome: best.genome,
        config: run.spec.config,
        fitness: best.fitness,
        noTouch: run.spec.config.figure.noTouch ?? [],
        evaluations: best.evaluations,
      },
      true,
    );
    deps.dispatch({ type: 'tab', tab: 'watch' });
  };

  let shown: { id: string; count: number } | null = null;
  return {
    render(state: AppState) {
      const run = state.evolve.run;
      const items = run?.improvements ?? [];
      card.hidden = !run || items.length === 0;
      if (!run || (shown && shown.id === run.id && shown.count === items.length && list.childElementCount === items.length)) return;
      // New frames are added at the end; a new run starts a new strip.
      if (!shown || shown.id !== run.id || list.childElementCount > items.length) list.replaceChildren();
      for (let k = list.childElementCount; k < items.length; k++) {
        const best = items[k]!;
        const url = pictureOf(run, best);
        const caption = `${k + 1}. fitness ${fmt.fitness(best.fitness)} · after ${fmt.count(best.evaluations)} evaluations`;
        const button = h(
          'button',
          {
            type: 'button',
            class: 'film-frame',
            'data-index': k,
            'data-fitness': String(best.fitness),
            'aria-label': `Watch improvement ${caption}`,
          },
          url ? h('img', { src: url, alt: '', width: 160, height: 90 }) : h('span', { class: 'film-blank', text: 'no picture' }),
          h('span', { class: 'film-caption', text: caption }),
        );
        button.addEventListener('click', () => watch(run, k));
        list.append(h('li', {}, button));
      }
      shown = { id: run.id, count: items.length };
      list.dataset.count = String(items.length);
      const gain = items.length > 1 ? items[items.length - 1]!.fitness - items[0]!.fitness : 0;
      setText(
        note,
        items.length === 0
          ? ''
          : items.length === 1
            ? 'The first valid controller it found; each improvement adds a frame.'
            : `${items.length} improvements, from fitness ${fmt.fitness(items[0]!.fitness)} to ${fmt.fitness(items[items.length - 1]!.fitness)} (+${fmt.fitness(gain)}). Choose one to watch it.`,
      );
    },
  };
}
