import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { basisText, EtaEstimator, type EtaJob } from '../../web/src/app/eta';

/** A kind of job: seconds per simulated evaluation, and the share recalled at the end of a run. */
interface Kind {
  name: string;
  spe: number;
  recallEnd: number;
  /** The share of a run by which the recalled share reaches `recallEnd` (by default 2/3). */
  rampBy?: number;
}

/** Deterministic PRNG (mulberry32). */
function rng(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/**
 * A synthetic comparison: `runs` jobs of every kind on `slots` workers, run in `order`;
 * a recalled evaluation is ten times faster than a simulated one and the recalled share
 * ramps up over a run (a search converging). Reports every `reportMs` of simulated time.
 * Returns the snapshots and the time the comparison ended.
 */
function simulate(
  kinds: Kind[],
  runs: number,
  budget: number,
  slots: number,
  order: 'run-major' | 'preset-major',
  seed = 1,
  reportMs = 250,
) {
  const rand = rng(seed);
  const jobs: (EtaJob & { k: Kind; exact: number })[] = [];
  for (const k of kinds)
    for (let r = 0; r < runs; r++) jobs.push({ id: `${k.name}#${r}`, kind: k.name, evaluations: 0, budget, k, exact: 0 });
  const run = order === 'preset-major' ? jobs : [...jobs].sort((a, b) => Number(a.id.split('#')[1]) - Number(b.id.split('#')[1]));
  const snapshots: { at: number; jobs: EtaJob[]; done: number }[] = [];
  const total = jobs.length * budget;
  let next = 0;
  const active: typeof jobs = [];
  let t = 0;
  const step = 10; // ms
  let lastReport = -Infinity;
  while (next < run.length || active.length) {
    while (active.length < slots && next < run.length) active.push(run[next++]!);
    for (const j of active) {
      let ms = step;
      // A little noise per step, as a real machine has.
      const noise = 0.8 + 0.4 * rand();
      while (ms > 0 && j.exact < budget) {
        const f = j.exact / budget;
        const recall = j.k.recallEnd * Math.min(1, f / (j.k.rampBy ?? 2 / 3));
        const spe = (j.k.spe * (1 - recall) + (j.k.spe / 10) * recall) * noise * 1000;
        const can = ms / spe;
        const n = Math.min(can, budget - j.exact, 50);
        j.exact += n;
        ms -= n * spe;
      }
      j.evaluations = Math.floor(j.exact);
      if (j.exact >= budget) j.finished = true;
    }
    for (let i = active.length - 1; i >= 0; i--) if (active[i]!.finished) active.splice(i, 1);
    t += step;
    if (t - lastReport >= reportMs) {
      lastReport = t;
      const done = jobs.reduce((n, j) => n + j.evaluations, 0);
      snapshots.push({
        at: t,
        done,
        jobs: run.map(({ id, kind, evaluations, budget, finished }) => ({ id, kind, evaluations, budget, finished })),
      });
    }
  }
  return { snapshots, end: t, total };
}

/** The study's mix: recalling presets of different speeds, and one (RG&T) that recalls nothing. */
const STUDY: Kind[] = [
  { name: 'sphc', spe: 1 / 1800, recallEnd: 0.97 },
  { name: 'gga', spe: 1 / 1700, recallEnd: 0.9 },
  { name: 'tga', spe: 1 / 1900, recallEnd: 0.84 },
  { name: 'rgt', spe: 1 / 1800, recallEnd: 0 },
  { name: 'ssga', spe: 1 / 1600, recallEnd: 0.95 },
  { name: 'es', spe: 1 / 1800, recallEnd: 0.88 },
];

function worstError(kinds: Kind[], runs: number, budget: number, slots: number, order: 'run-major' | 'preset-major', seed = 1, from = 0.1) {
  const { snapshots, end, total } = simulate(kinds, runs, budget, slots, order, seed);
  const est = new EtaEstimator({ slots, priorSecondsPerEval: 1 / 1800 });
  let worst = 0;
  let prev: { at: number; s: number } | null = null;
  let worstJump = 1;
  for (const s of snapshots) {
    const eta = est.observe(s.at, s.jobs).seconds;
    const actual = (end - s.at) / 1000;
    if (s.done >= from * total && actual > 0.5) {
      worst = Math.max(worst, Math.abs(eta - actual) / actual);
      if (prev) {
        const counted = prev.s - (s.at - prev.at) / 1000;
        if (counted > 1) worstJump = Math.max(worstJump, eta / counted, counted / eta);
      }
      prev = { at: s.at, s: eta };
    }
  }
  return { worst, worstJump, end };
}

describe('EtaEstimator', () => {
  it('holds within ±30 % after the first 10 % of a comparison run in run-major order', () => {
    for (const seed of [1, 2, 3]) {
      const r = worstError(STUDY, 10, 4000, 4, 'run-major', seed);
      expect(r.worst).toBeLessThan(0.3);
      // No jump: consecutive estimates (the earlier counted down) stay within 25 % of each other.
      expect(r.worstJump).toBeLessThan(1.25);
    }
  });

  it('holds on one job (an Evolve run) once its recall has risen', () => {
    // One run cannot foretell its own speed-up: the estimate holds once the rate settles
    // (here the recalled share rises over the first 8 %; held from 15 % on).
    const r = worstError([{ name: 'sphc', spe: 1 / 1800, recallEnd: 0.9, rampBy: 0.08 }], 1, 60_000, 1, 'run-major', 1, 0.15);
    expect(r.worst).toBeLessThan(0.3);
    expect(r.worstJump).toBeLessThan(1.25);
  });

  it('starts from the prior guess, says so, and counts down between reports', () => {
    const est = new EtaEstimator({ slots: 2, priorSecondsPerEval: 0.001 });
    const jobs: EtaJob[] = [
      { id: 'a', kind: 'x', evaluations: 0, budget: 1000 },
      { id: 'b', kind: 'y', evaluations: 0, budget: 1000 },
    ];
    const e0 = est.observe(0, jobs);
    expect(e0.seconds).toBeCloseTo(1, 6);
    expect(e0.basis.guess).toBe(true);
    expect(basisText(e0.basis)).toMatch(/first guess/);
    expect(est.at(400).seconds).toBeCloseTo(0.6, 6);
  });

  it('prices an unmeasured kind at the measured kinds’ mean and names how many were measured', () => {
    const est = new EtaEstimator({ slots: 1, priorSecondsPerEval: 1, easeSeconds: 1e-9 });
    const jobs = (a: number, at: number) => {
      est.observe(at, [
        { id: 'a', kind: 'x', evaluations: a, budget: 100 },
        { id: 'b', kind: 'y', evaluations: 0, budget: 100 },
      ]);
    };
    jobs(0, 0);
    jobs(10, 1000);
    jobs(20, 2000); // 10 evaluations per second measured for x
    const e = est.at(2000);
    // a: 80 left at 0.1 s, b: 100 at x's rate.
    expect(e.seconds).toBeCloseTo(18, 6);
    expect(e.basis).toMatchObject({ measuredKinds: 1, kinds: 2, guess: false });
    expect(basisText(e.basis)).toBe('rates measured over 10 evaluations, by tenth of a run, for 1 of 2 presets (the others at their mean)');
  });

  it('is 0 once every job is finished', () => {
    const est = new EtaEstimator({ slots: 1, priorSecondsPerEval: 1 });
    expect(est.observe(0, [{ id: 'a', kind: 'x', evaluations: 5, budget: 10, finished: true }]).seconds).toBe(0);
  });
});

describe('EtaEstimator on a recorded comparison', () => {
  // Recorded in headless Chromium on the production build (scripts/measure-eta.ts): 20
  // presets × 2 runs × 10,000 evaluations on 2 workers of a 2-core machine, each job's
  // evaluations sampled every ~200 ms (negative: finished). RG&T and CMA-ES recall
  // nothing and take 3.5–7 s a run; the recalling presets 0.2–1 s.
  const rec = JSON.parse(readFileSync(new URL('../fixtures/compare-progress.json', import.meta.url), 'utf8')) as {
    end: number;
    ids: string[];
    kinds: string[];
    budget: number;
    samples: [number, number[]][];
  };
  const replay = () => {
    const est = new EtaEstimator({ slots: 2, priorSecondsPerEval: 1 / 1800 });
    const order = rec.ids.map((id, i) => ({ id, i, run: Number(id.split('#')[1]) })).sort((a, b) => a.run - b.run || a.i - b.i);
    const total = rec.ids.length * rec.budget;
    return rec.samples.map(([at, es]) => {
      const jobs = order.map(({ id, i }) => ({
        id,
        kind: rec.kinds[i]!,
        evaluations: Math.abs(es[i]!),
        budget: rec.budget,
        finished: es[i]! < 0,
      }));
      const done = jobs.reduce((n, j) => n + j.evaluations, 0) / total;
      const e = est.observe(at, jobs);
      return { at, done, eta: e.seconds, kinds: e.basis.measuredKinds, actual: (rec.end - at) / 1000 };
    });
  };

  it('stays within a factor of two of the time left after 10 %, and moves by leaps only when a preset is first measured', () => {
    const rows = replay().filter((r) => r.done >= 0.1 && r.actual > 1);
    const ratios = rows.map((r) => r.eta / r.actual);
    // Measured: 0.58–1.73 (the last CMA-ES run took half as long as the first, alone on the machine).
    expect(Math.min(...ratios)).toBeGreaterThan(0.5);
    expect(Math.max(...ratios)).toBeLessThan(2);
    // Within ±30 % for most of the way.
    expect(ratios.filter((q) => Math.abs(q - 1) <= 0.3).length / ratios.length).toBeGreaterThan(0.5);
    for (let i = 1; i < rows.length; i++) {
      const counted = rows[i - 1]!.eta - (rows[i]!.at - rows[i - 1]!.at) / 1000;
      // A preset first measured may move it (CMA-ES, the last of the first round, was priced at
      // the recalling presets' mean until then); otherwise by less than 40 % (measured: +32 % / −31 %).
      if (counted > 2 && rows[i]!.kinds === rows[i - 1]!.kinds) {
        expect(rows[i]!.eta / counted).toBeLessThan(1.4);
        expect(rows[i]!.eta / counted).toBeGreaterThan(0.65);
      }
    }
  });
});
