/**
 * The Evolve view's Share card under the progress card: the link to the current state
 * (figure, fitness, physics, algorithm, seed, budget and the best controller) with a copy
 * button, and a line saying what the link holds.
 */
import { fitnessInWords } from '../app/format';
import { sharedStateOf } from '../app/sharing';
import type { AppState } from '../app/state';
import { h } from '../editor/dom';
import { describeFitness } from '../editor/terms';
import { mountShareBox, type ShareBox } from './share-box';

/** Mounts the card after `#evolve-progress`; null when the page has no such card. */
export function mountShareCard(getState: () => AppState): ShareBox | null {
  const progress = document.getElementById('evolve-progress');
  if (!progress?.parentElement) return null;
  const card = h(
    'section',
    { class: 'card em-share-card', id: 'share-card', 'aria-labelledby': 'share-title' },
    h(
      'div',
      { class: 'card-head' },
      h('h2', { id: 'share-title', text: 'Share' }),
      h('span', { class: 'muted small', text: 'figure, fitness, physics, algorithm, seed, budget and the best controller, in one link' }),
    ),
  );
  progress.insertAdjacentElement('afterend', card);
  return mountShareBox(card, {
    getState: () => sharedStateOf(getState(), true),
    describe: (s) => {
      const parts = [
        `${s.config.figure.name}`,
        describeFitness(s.config.fitness),
        `${'preset' in s.algorithm ? s.algorithm.preset : s.algorithm.algorithm}, seed ${s.seed}, budget ${s.budget.toLocaleString('en')}`,
      ];
      if (s.genome) parts.push(`best controller (fitness ${fitnessInWords(s.fitness ?? Number.NaN)})`);
      return parts.join(' · ');
    },
  });
}
