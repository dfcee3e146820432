/** A valid shared state (Mr. Star-Man jump, as the core's presets spell it) for config tests. */
import type { SharedState } from '../../web/src/config/schema';

export const STAR_MAN = {
  name: 'Mr. Star-Man',
  noTouch: [1],
  reference: 0,
  rods: [
    { a: 0, b: 1, angle: 1.5707963267948966, length: 0.6, mass: 1, max: 0, min: 0 },
    { a: 0, b: 2, angle: 1.0471975511965976, length: 0.6, mass: 1, max: 3.0543261909900767, min: 0.08726646259971647 },
    { a: 0, b: 3, angle: -1.0471975511965976, length: 0.6, mass: 1, max: -0.08726646259971647, min: -3.0543261909900767 },
    { a: 0, b: 4, angle: 2.6179938779914944, length: 0.6, mass: 1, max: 3.0543261909900767, min: 1.6580627893946132 },
    { a: 0, b: 5, angle: -2.6179938779914944, length: 0.6, mass: 1, max: -1.6580627893946132, min: -3.0543261909900767 },
  ],
};

export const PHYSICS = {
  model: 'kinematicShape',
  alphaMax: 120,
  contactCompliance: 1e-9,
  contactSweeps: 64,
  contactTolerance: 1e-6,
  controlInterval: 0.01,
  depthGuard: 0.05,
  dt: 0.0025,
  duration: 5,
  friction: 1,
  gravity: 9.81,
  omegaMax: 10,
  speedGuard: 4,
} as const;

export function sampleState(overrides: Partial<SharedState> = {}): SharedState {
  return {
    v: 2,
    physicsVersion: 1,
    config: {
      figure: structuredClone(STAR_MAN),
      physics: { ...PHYSICS },
      fitness: {
        terms: [
          { term: 'maxHeight', weight: 1 },
          { term: 'rotation', weight: -0.25, direction: -1, uprightOnly: true, uprightTolerance: 0.5 },
        ],
      },
    },
    algorithm: { preset: 'SPHC-1' },
    budget: 400,
    seed: 7,
    ...overrides,
  } as SharedState;
}

/** A genome with awkward doubles (subnormal, −0, long mantissas) to check exact bits. */
export function awkwardGenome(n = 290): number[] {
  const out: number[] = [];
  for (let i = 0; i < n; i++)
    out.push(i === 0 ? -0 : i === 1 ? 5e-324 : Math.sin(i * 12.9898) * 43758.5453 - Math.floor(Math.sin(i * 12.9898) * 43758.5453) + i / 3);
  return out;
}
