/**
 * Time-left estimates that learn the observed rate (the Compare and Evolve views).
 *
 * The rate of a search is far from constant: a run recalls the motions of children that
 * move as their parents did (docs/physics.md §10), and a recalled evaluation is about ten
 * times faster than a simulated one. How much is recalled depends on the algorithm (RG&T
 * none, most presets 84–98 %) and grows as a run converges. So the estimator keeps, per
 * job kind (a preset) and per tenth of a job's budget, the seconds one evaluation took,
 * as an exponentially weighted mean over the evaluations done (not over time, so a burst
 * of progress reports does not weigh more than a slow stretch). The time left is then the
 * remaining evaluations of every job priced by its kind's profile, laid out on the
 * workers in the order the jobs are run (a small list-scheduling replay), so the last
 * jobs' tail is counted. What is not yet measured borrows from what is: a later tenth of
 * a kind from its latest rate; an unmeasured kind from the mean of the measured
 * kinds at that tenth; nothing measured from a prior guess. The shown estimate is eased
 * toward each new one (it counts down with the clock between reports), so one odd report
 * cannot make it jump.
 *
 * Pure and clock-free: every observation carries its time (ms), so tests replay recorded
 * or synthetic progress deterministically.
 */

/** Tenths of a job's budget the rate profile distinguishes. */
export const BINS = 10;

/** One job as the estimator sees it. */
export interface EtaJob {
  id: string;
  /** What prices its evaluations alike (the preset). */
  kind: string;
  evaluations: number;
  budget: number;
  /** Finished (its result came back), whatever its evaluations. */
  finished?: boolean;
}

export interface EtaOptions {
  /** Jobs that run at once (workers); at least 1. */
  slots: number;
  /** Seconds per evaluation on one worker before anything was measured. */
  priorSecondsPerEval: number;
  /**
   * The weighted mean's memory in evaluations, as a share of a job's budget: a new
   * measurement over `n` evaluations weighs `1 − exp(−n / (memory · budget))`. Usually 0.02.
   */
  memory?: number;
  /** Time constant (s) with which the shown estimate follows a new one. Usually 0.5 s. */
  easeSeconds?: number;
}

/** What an estimate rests on, for the page to say. */
export interface EtaBasis {
  /** Kinds with a measured rate, of all kinds. */
  measuredKinds: number;
  kinds: number;
  /** Evaluations measured in all (the estimator saw them happen). */
  measuredEvaluations: number;
  /** Only the prior guess (nothing measured yet). */
  guess: boolean;
}

export interface Eta {
  /** Seconds left; NaN when unknown. */
  seconds: number;
  basis: EtaBasis;
}

interface Bin {
  /** Weighted mean seconds per evaluation; NaN before any measurement. */
  spe: number;
  n: number;
}

interface Seen {
  evaluations: number;
  /** Seconds of slot time not yet set against evaluations (reports that brought none). */
  pending: number;
  done: boolean;
}

export class EtaEstimator {
  private readonly slots: number;
  private readonly prior: number;
  private readonly memory: number;
  private readonly ease: number;
  private readonly profiles = new Map<string, Bin[]>();
  /** Per kind, the weighted mean over its latest evaluations whatever the tenth. */
  private readonly recent = new Map<string, number>();
  private readonly seen = new Map<string, Seen>();
  /** Per job, the time its measured evaluations took and what its kind priced them at. */
  private readonly own = new Map<string, { time: number; priced: number }>();
  private order: string[] = [];
  private shown = NaN;
  private prevAt: number | null = null;
  private shownAt = 0;
  private measured = 0;
  private lastJobs: readonly EtaJob[] = [];

  constructor(opts: EtaOptions) {
    this.slots = Math.max(1, Math.floor(opts.slots));
    this.prior = opts.priorSecondsPerEval;
    this.memory = opts.memory ?? 0.02;
    this.ease = opts.easeSeconds ?? 0.5;
  }

  /**
   * The jobs' progress at `atMs`. The first call fixes the order they run in (the order
   * given). Between two observations the workers spent `slots × Δt` (fewer slots once
   * fewer jobs are left): a job under way at both ends had its slot the whole time; the
   * rest of the time went to the jobs that started or ended in between (a short job may
   * do both), shared in proportion to their evaluations as priced so far. Each job's
   * time over its evaluations is one measurement of its kind, at the tenths it covers.
   * Progress reports come in bursts and jobs last a few reports, so this slot account
   * is what keeps short and slow jobs both measured without bias.
   */
  observe(atMs: number, jobs: readonly EtaJob[]): Eta {
    if (this.order.length === 0) this.order = jobs.map((j) => j.id);
    this.lastJobs = jobs;
    const dt = this.prevAt === null ? 0 : (atMs - this.prevAt) / 1000;
    if (this.prevAt !== null && dt > 0) {
      const full: EtaJob[] = [];
      const partial: { j: EtaJob; from: number; to: number; pending: number }[] = [];
      let open = 0;
      for (const j of jobs) {
        const prev = this.seen.get(j.id) ?? { evaluations: 0, pending: 0, done: false };
        if (!prev.done) open++;
        if (prev.done) continue;
        const evals = Math.min(j.evaluations, j.budget);
        const ended = !!j.finished || evals >= j.budget;
        if (prev.evaluations > 0 && !ended) {
          full.push(j);
          const pending = prev.pending + dt;
          if (evals > prev.evaluations) {
            this.learn(j, prev.evaluations, evals, pending);
            this.seen.set(j.id, { evaluations: evals, pending: 0, done: false });
          } else this.seen.set(j.id, { ...prev, pending });
        } else if (evals > prev.evaluations || ended) {
          partial.push({ j, from: prev.evaluations, to: evals, pending: prev.pending });
          this.seen.set(j.id, { evaluations: evals, pending: 0, done: ended });
        }
      }
      const rest = Math.min(this.slots, open) * dt - full.length * dt;
      const priced = partial.map((p) => this.price(p.j, p.from, p.to));
      const sum = priced.reduce((x, y) => x + y, 0);
      if (rest > 0 && sum > 0) {
        partial.forEach((p, i) => {
          const t = Math.min(dt, (rest * priced[i]!) / sum) + p.pending;
          // A job just started of a kind not measured yet is left to its next report: its
          // share here was priced at other kinds' rates.
          const ended = !!p.j.finished || p.to >= p.j.budget;
          if (p.to > p.from && t > 0 && (ended || this.profiles.has(p.j.kind))) this.learn(p.j, p.from, p.to, t);
        });
      }
    } else {
      for (const j of jobs) {
        const evals = Math.min(j.evaluations, j.budget);
        // A job first seen under way: its evaluations so far took an unknown time.
        this.seen.set(j.id, { evaluations: evals, pending: 0, done: !!j.finished || evals >= j.budget });
      }
    }
    if (this.prevAt === null || dt > 0) this.prevAt = atMs;
    const raw = this.rawSeconds(jobs);
    if (!Number.isFinite(this.shown) || !Number.isFinite(raw)) {
      this.shown = raw;
    } else {
      const dt = Math.max(0, (atMs - this.shownAt) / 1000);
      const counted = Math.max(0, this.shown - dt);
      const w = 1 - Math.exp(-dt / this.ease);
      this.shown = counted + w * (raw - counted);
      // Never more than a tenth off the fresh estimate: easing must not lag behind it.
      this.shown = Math.min(raw * 1.1, Math.max(raw * 0.9, this.shown));
    }
    if (raw === 0) this.shown = 0;
    this.shownAt = atMs;
    return { seconds: this.shown, basis: this.basis() };
  }

  /** The last estimate counted down to `atMs` (between reports), without a new observation. */
  at(atMs: number): Eta {
    const dt = Math.max(0, (atMs - this.shownAt) / 1000);
    return { seconds: Number.isFinite(this.shown) ? Math.max(0, this.shown - dt) : NaN, basis: this.basis() };
  }

  /** Spreads a measurement of `dt` s over evaluations `from`…`to` across the tenths it covers. */
  private learn(j: EtaJob, from: number, to: number, dt: number): void {
    let bins = this.profiles.get(j.kind);
    if (!bins) {
      bins = Array.from({ length: BINS }, () => ({ spe: NaN, n: 0 }));
      this.profiles.set(j.kind, bins);
    }
    const spe = dt / (to - from);
    // The job's own pace against its kind's price, for the rest of this job.
    const own = this.own.get(j.id) ?? { time: 0, priced: 0 };
    own.time += dt;
    own.priced += this.price(j, from, to);
    this.own.set(j.id, own);
    const r = this.recent.get(j.kind);
    const wr = 1 - Math.exp(-(to - from) / Math.max(1, this.memory * j.budget));
    this.recent.set(j.kind, r === undefined ? spe : r + wr * (spe - r));
    const width = j.budget / BINS;
    let a = from;
    while (a < to) {
      const b = Math.min(BINS - 1, Math.floor(a / width));
      const end = Math.min(to, (b + 1) * width);
      const n = Math.max(end - a, 1e-9);
      const bin = bins[b]!;
      const w = 1 - Math.exp(-n / Math.max(1, this.memory * j.budget));
      bin.spe = Number.isNaN(bin.spe) ? spe : bin.spe + w * (spe - bin.spe);
      bin.n += n;
      a = end;
      if (b === BINS - 1) break;
    }
    this.measured += to - from;
  }

  /** Seconds per evaluation of `kind` in tenth `b`. */
  private spe(kind: string, b: number): number {
    const own = this.profiles.get(kind);
    if (own) {
      if (!Number.isNaN(own[b]!.spe)) return own[b]!.spe;
      // A tenth not reached yet: the rate of late.
      return this.recent.get(kind)!;
    }
    // Unmeasured kind: the mean of the measured kinds at this tenth (each as it prices it).
    let sum = 0;
    let count = 0;
    for (const [k] of this.profiles) {
      if (k === kind) continue;
      sum += this.spe(k, b);
      count++;
    }
    return count > 0 ? sum / count : this.prior;
  }

  /** Seconds one worker needs for evaluations `from`…`to` of `j`, as priced now. */
  private price(j: EtaJob, from: number, to: number): number {
    const width = j.budget / BINS;
    let a = from;
    let s = 0;
    while (a < to) {
      const b = Math.min(BINS - 1, Math.floor(a / width));
      const end = b === BINS - 1 ? to : Math.min(to, (b + 1) * width);
      s += (end - a) * this.spe(j.kind, b);
      a = end;
    }
    return s;
  }

  /**
   * Seconds one worker needs for the rest of `j`: its kind's price, moved toward the
   * job's own pace so far as the job gets on (runs of one kind differ, and a job alone on
   * the machine runs faster than one sharing it).
   */
  private jobSeconds(j: EtaJob): number {
    if (j.finished) return 0;
    const own = this.own.get(j.id);
    const f = Math.min(1, j.evaluations / j.budget);
    const k = own && own.priced > 0 ? 1 + f * (own.time / own.priced - 1) : 1;
    return k * this.kindSeconds(j);
  }

  /** Seconds one worker needs for the rest of `j` at its kind's rates. */
  private kindSeconds(j: EtaJob): number {
    const width = j.budget / BINS;
    let a = Math.min(j.evaluations, j.budget);
    let s = 0;
    while (a < j.budget) {
      const b = Math.min(BINS - 1, Math.floor(a / width));
      const end = Math.min(j.budget, (b + 1) * width);
      s += (end - a) * this.spe(j.kind, b);
      a = end;
      if (b === BINS - 1 && end >= j.budget) break;
    }
    return s;
  }

  /** The jobs' remaining times laid out on the slots in run order: the last slot's end. */
  private rawSeconds(jobs: readonly EtaJob[]): number {
    const byId = new Map(jobs.map((j) => [j.id, j]));
    const ordered = [
      ...this.order.map((id) => byId.get(id)).filter((j): j is EtaJob => !!j),
      ...jobs.filter((j) => !this.order.includes(j.id)),
    ];
    const left = ordered.filter((j) => !j.finished && j.evaluations < j.budget);
    if (left.length === 0) return 0;
    // Jobs under way hold their slots first; the queued ones follow in order.
    const running = left.filter((j) => j.evaluations > 0);
    const queued = left.filter((j) => j.evaluations === 0);
    const free = Array.from({ length: this.slots }, () => 0);
    const place = (s: number): void => {
      let k = 0;
      for (let i = 1; i < free.length; i++) if (free[i]! < free[k]!) k = i;
      free[k] = free[k]! + s;
    };
    for (const j of running) place(this.jobSeconds(j));
    for (const j of queued) place(this.jobSeconds(j));
    return Math.max(...free);
  }

  private basis(): EtaBasis {
    const kinds = new Set(this.lastJobs.map((j) => j.kind));
    let measuredKinds = 0;
    for (const k of kinds) if (this.profiles.has(k)) measuredKinds++;
    return { measuredKinds, kinds: kinds.size, measuredEvaluations: this.measured, guess: this.profiles.size === 0 };
  }
}

/** The basis in words: "from the rates measured for 3 of 20 presets (…)". */
export function basisText(b: EtaBasis, kindWord: [string, string] = ['preset', 'presets']): string {
  if (b.guess) return 'a first guess: nothing measured yet';
  const all = b.measuredKinds === b.kinds;
  const kinds =
    b.kinds === 1
      ? 'this run'
      : all
        ? `all ${b.kinds} ${kindWord[1]}`
        : `${b.measuredKinds} of ${b.kinds} ${b.kinds === 1 ? kindWord[0] : kindWord[1]} (the others at their mean)`;
  return `rates measured over ${Math.round(b.measuredEvaluations).toLocaleString('en-US')} evaluations, by tenth of a run, for ${kinds}`;
}
