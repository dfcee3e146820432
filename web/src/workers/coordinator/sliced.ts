/**
 * Sliced runs: one worker holds the `SearchRun`; each batch (a generation) is cut into
 * contiguous row slices, one per worker, and the outcomes (fitness, and the descriptors of
 * a run that maps behaviours) collected by row index are reported back.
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
  // Every outcome reported so far, in order (`stride` values per evaluation): replays a lost holder.
  let log = new Float64Array(0);
  let logged = 0;
  let dim = 0;
  let stride = 1;
  let genes: Float64Array | null = null; // the pending batch
  let outcomes: Float64Array | null = null; // its outcomes, once evaluated
  let status: RunStatus | null = null;

  const ensure = async (s: Slot): Promise<void> => {
    if (s === holder && !s.opened.has(runKey)) {
      const replay = logged > 0 ? log.slice(0, logged * stride) : undefined;
      const opened = await w.call(s, 'runOpen', replay ? { key: runKey, specJson, replay } : { key: runKey, specJson });
      dim = opened.genomeLen;
      stride = opened.outcomeStride;
      if (log.length === 0) log = new Float64Array(Math.max(0, budget) * stride);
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
          outcomes = null;
          if (next.archive) sink.archive(next.archive, dim);
        }
        if (!outcomes) outcomes = await evaluateSliced(w, slots, coreKey, genes, dim, stride);
        const next = await w.call(holder, 'runBatch', { key: runKey, outcomes: outcomes.slice(), curveFrom: logged });
        log.set(outcomes, logged * stride);
        sink.accept(logged, next.curve);
        logged = next.evaluations;
        if (next.bestGenome) sink.improve(next.bestFitness, next.bestGenome, next.bestAt ?? logged);
        if (next.archive) sink.archive(next.archive, dim);
        status = next;
        genes = next.genes.length > 0 ? next.genes : null;
        outcomes = null;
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

/** Outcomes of the batch's rows (`stride` values each): contiguous slices, one per worker, joined by row. */
async function evaluateSliced(
  w: Workers,
  slots: Slot[],
  coreKey: string,
  genes: Float64Array,
  dim: number,
  stride: number,
): Promise<Float64Array> {
  const rows = dim > 0 ? genes.length / dim : 0;
  const k = Math.max(1, Math.min(slots.length, rows));
  const describe = stride > 1;
  const parts = await Promise.all(
    Array.from({ length: k }, (_, i) => {
      const a = Math.floor((i * rows) / k);
      const b = Math.floor(((i + 1) * rows) / k);
      return w
        .call(slots[i]!, 'evaluateRows', { key: coreKey, genes: genes.slice(a * dim, b * dim), describe })
        .then((r) => ({ a, values: r.outcomes }));
    }),
  );
  const out = new Float64Array(rows * stride);
  for (const { a, values } of parts) out.set(values, a * stride);
  return out;
}
