/**
 * dga on workers: demes spread over the workers (deme d on worker d mod k), one epoch per
 * message, the migrants routed by the coordinator at every epoch boundary and the
 * evaluations put in the global order of `DgaParams::evaluation_index`.
 */
import { isCrash, nextKey, type Control, type Sink } from './control';
import type { JobResult, RunJob } from './jobs';
import type { Workers } from './workers';

export async function runDemes(w: Workers, job: RunJob, ctl: Control, sink: Sink): Promise<JobResult> {
  const first = await w.acquire();
  let slots = [first, ...w.grabFree()];
  sink.begin();
  const specJson = JSON.stringify(job.spec);
  const budget = job.spec.budget;
  try {
    // The deme count, from an empty group.
    const probeKey = `demes:${job.id}:${nextKey()}:probe`;
    const probe = await w.withRetries([first], async () => {
      const info = await w.call(first, 'demeOpen', { key: probeKey, specJson, demes: [] });
      await w.call(first, 'demeClose', { key: probeKey });
      return info;
    });
    const k = Math.min(slots.length, probe.demes);
    for (const s of slots.slice(k)) w.release(s);
    slots = slots.slice(0, k);
    const stride = 3 + probe.genomeLen;

    let best: GroupBest = { fitness: -Infinity, index: -1, genome: new Float64Array(0) };
    let known = 0;
    let invalid = 0;
    let done = false;
    const result = await w.withRetries(slots, async () => {
      // Each attempt starts the run afresh (the sink skips values it already passed on).
      const key = `demes:${job.id}:${nextKey()}`;
      const fitness = new Float64Array(budget);
      const have = new Uint8Array(budget);
      const curve = new Float64Array(budget);
      let prefix = 0;
      let running = -Infinity;
      let live: GroupBest = { fitness: -Infinity, index: -1, genome: new Float64Array(0) };
      invalid = 0;
      done = false;
      try {
        await Promise.all(
          slots.map((s, j) => w.call(s, 'demeOpen', { key, specJson, demes: range(probe.demes).filter((d) => d % k === j) })),
        );
        let inbound: Float64Array = new Float64Array(0);
        while (!done) {
          await ctl.gate();
          if (ctl.stopped) break;
          const epoch = await Promise.all(slots.map((s) => w.call(s, 'demeEpoch', { key, inbound: inbound.slice() })));
          for (const r of epoch) {
            for (let i = 0; i + 1 < r.evals.length; i += 2) {
              const at = r.evals[i]!;
              fitness[at] = r.evals[i + 1]!;
              have[at] = 1;
            }
          }
          const start = prefix;
          while (prefix < budget && have[prefix]) {
            const f = fitness[prefix]!;
            if (f === -Infinity) invalid++;
            else if (f > running) running = f; // like the core's driver: strictly better only
            curve[prefix] = running;
            prefix++;
          }
          sink.accept(start, curve.subarray(start, prefix));
          for (const r of epoch) if (r.best) live = betterBest(live, r.best);
          if (live.index >= 0 && live.index < prefix) sink.improve(live.fitness, live.genome, live.index + 1);
          inbound = joinMigrants(
            epoch.map((r) => r.migrants),
            stride,
          );
          done = epoch.every((r) => r.done);
          known = prefix;
          sink.flush({ evaluations: prefix, bestFitness: running, invalid });
        }
      } catch (error) {
        if (!isCrash(error)) for (const s of slots) void w.call(s, 'demeClose', { key }).catch(() => {});
        throw error;
      }
      const bests = await Promise.all(slots.map((s) => w.call(s, 'demeClose', { key })));
      best = { fitness: -Infinity, index: -1, genome: new Float64Array(0) };
      for (const { best: b } of bests) best = betterBest(best, b);
      if (best.index >= 0) sink.improve(best.fitness, best.genome, best.index + 1);
      return best;
    });
    sink.flush({ evaluations: known, bestFitness: result.fitness, invalid }, true);
    return sink.result({ bestFitness: result.fitness, bestGenome: result.genome, invalid, evaluations: known }, !done, job.checkpointEvery);
  } finally {
    for (const s of slots) w.release(s);
  }
}

/** A deme run's best: its global evaluation index (−1: none yet) and genes. */
interface GroupBest {
  fitness: number;
  index: number;
  genome: Float64Array;
}

/** The better of `best` and a group's `[fitness, globalIndex (−1: none), genes…]`: higher fitness, then lower index. */
function betterBest(best: GroupBest, b: Float64Array): GroupBest {
  const f = b[0]!;
  const index = b[1]!;
  if (index < 0) return best;
  if (best.index < 0 || f > best.fitness || (f === best.fitness && index < best.index)) return { fitness: f, index, genome: b.slice(2) };
  return best;
}

function range(n: number): number[] {
  return Array.from({ length: n }, (_, i) => i);
}

/**
 * Every worker's migrant rows (`[from, to, fitness, genes…]`, each worker's in its deme
 * order) joined in deme index order, each deme's rows in emission order: the input the
 * core's `route_migrants` expects.
 */
export function joinMigrants(parts: Float64Array[], stride: number): Float64Array {
  const rows: { from: number; part: Float64Array; at: number }[] = [];
  for (const part of parts) {
    for (let at = 0; at + stride <= part.length; at += stride) rows.push({ from: part[at]!, part, at });
  }
  rows.sort((a, b) => a.from - b.from); // stable: emission order kept within a deme
  const out = new Float64Array(rows.length * stride);
  rows.forEach((r, i) => {
    out.set(r.part.subarray(r.at, r.at + stride), i * stride);
  });
  return out;
}
