/**
 * Sliced runs: one worker holds the `SearchRun`; each batch (a generation) is cut into
 * contiguous row slices, one per worker, and the fitness collected by row index is
 * reported back.
 */
import type { RunStatus } from '../protocol';
import { nextKey, progressOf, type Control, type Sink } from './control';
import type { JobResult, RunJob } from './jobs';
import type { Slot, Workers } from './workers';

export async function runSliced(w: Workers, job: RunJob, ctl: Control, sink: Sink): Promise<JobResult> {
  const first = await w.acquire();
  const slots = [first, ...w.grabFree()];
  sink.begin();
  const holder = first;
  const id = nextKey();
  const runKey = `run:${job.id}:${id}`;
  const coreKey = `core:${job.id}:${id}`;
  const specJson = JSON.stringify(job.spec);
  const configJson = JSON.stringify(job.spec.config);
  const budget = job.spec.budget;
  // Every fitness value reported so far, in order: replays a lost holder.
  const log = new Float64Array(Math.max(0, budget));
  let logged = 0;
  let dim = 0;
  let genes: Float64Array | null = null; // the pending batch
  let fitness: Float64Array | null = null; // its fitness, once evaluated
  let status: RunStatus | null = null;

  const ensure = async (s: Slot): Promise<void> => {
    if (s === holder && !s.opened.has(runKey)) {
      const replay = logged > 0 ? log.slice(0, logged) : undefined;
      const opened = await w.call(s, 'runOpen', replay ? { key: runKey, specJson, replay } : { key: runKey, specJson });
      dim = opened.genomeLen;
      s.opened.add(runKey);
    }
    if (!s.opened.has(coreKey)) {
      await w.call(s, 'coreOpen', { key: coreKey, configJson });
      s.opened.add(coreKey);
    }
  };

  try {
    const final = await w.withRetries(slots, async () => {
      while (true) {
        await ctl.gate();
        if (ctl.stopped || status?.done) break;
        await Promise.all(slots.map(ensure));
        if (!genes) {
          const next = await w.call(holder, 'runBatch', { key: runKey, curveFrom: logged });
          status = next;
          if (next.done || next.genes.length === 0) break;
          genes = next.genes;
          fitness = null;
        }
        if (!fitness) fitness = await evaluateSliced(w, slots, coreKey, genes, dim);
        const next = await w.call(holder, 'runBatch', { key: runKey, fitness: fitness.slice(), curveFrom: logged });
        log.set(fitness, logged);
        sink.accept(logged, next.curve);
        logged = next.evaluations;
        if (next.bestGenome) sink.improve(next.bestFitness, next.bestGenome, next.bestAt ?? logged);
        status = next;
        genes = next.genes.length > 0 ? next.genes : null;
        fitness = null;
        sink.flush(progressOf(next));
      }
      return w.call(holder, 'runClose', { key: runKey });
    });
    for (const s of slots) void w.call(s, 'coreClose', { key: coreKey }).catch(() => {});
    sink.flush({ evaluations: logged, bestFitness: final.bestFitness, invalid: final.invalid }, true);
    return sink.result(final, !(status as RunStatus | null)?.done, job.checkpointEvery);
  } finally {
    for (const s of slots) w.release(s);
  }
}

/** Fitness of the batch's rows: contiguous slices, one per worker, joined by row. */
async function evaluateSliced(w: Workers, slots: Slot[], coreKey: string, genes: Float64Array, dim: number): Promise<Float64Array> {
  const rows = dim > 0 ? genes.length / dim : 0;
  const k = Math.max(1, Math.min(slots.length, rows));
  const parts = await Promise.all(
    Array.from({ length: k }, (_, i) => {
      const a = Math.floor((i * rows) / k);
      const b = Math.floor(((i + 1) * rows) / k);
      return w.call(slots[i]!, 'evaluateRows', { key: coreKey, genes: genes.slice(a * dim, b * dim) }).then((r) => ({
        a,
        f: r.fitness,
      }));
    }),
  );
  const out = new Float64Array(rows);
  for (const { a, f } of parts) out.set(f, a);
  return out;
}
