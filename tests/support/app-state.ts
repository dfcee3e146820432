/** An app state with the core and a small catalogue known, for tests of the editing and sharing state. */
import { parseCatalog, type Catalog } from '../../web/src/app/catalog';
import { initialState, update, type Action, type AppState } from '../../web/src/app/state';
import type { Fitness } from '../../web/src/config/schema';
import { PHYSICS, STAR_MAN } from './shared-state';

export const LAMP = {
  ...structuredClone(STAR_MAN),
  name: 'Lamp',
  rods: STAR_MAN.rods.map((r, i) => (i === 0 ? { ...r, length: 0.8 } : r)),
};
export const JUMP = { terms: [{ term: 'maxHeight', weight: 1 }] } satisfies Fitness;
export const CLEARANCE = { terms: [{ term: 'clearance', weight: 1 }] } satisfies Fitness;

export const catalog: Catalog = parseCatalog(
  JSON.stringify({
    figures: [
      { id: 'star-man', name: 'Mr. Star-Man', figure: STAR_MAN },
      { id: 'lamp', name: 'Lamp', figure: LAMP },
    ],
    problems: [
      { id: 'jump', name: 'Jump', description: '1 × height', fitness: JUMP },
      { id: 'clearance', name: 'Clearance', description: '1 × clearance', fitness: CLEARANCE },
    ],
    physics: PHYSICS,
  }),
  JSON.stringify([
    { name: 'SPHC-1', spec: { algorithm: 'sphc', population: 10, reseedInterval: 100, mutationRate: 1 } },
    { name: 'EP2-1', spec: { algorithm: 'ep2', population: 100 } },
  ]),
);

export const run = (state: AppState, ...actions: Action[]): AppState => actions.reduce(update, state);

/** The app once the core and the catalogue are known (the Evolve form on Mr. Star-Man, Clearance, EP2-1). */
export const ready = (): AppState =>
  run(
    initialState,
    { type: 'core-ready', core: { physicsVersion: 3, genomeLen: 290, nodeCount: 6, figureName: 'Mr. Star-Man' } },
    { type: 'catalog', catalog },
  );
