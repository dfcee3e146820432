/**
 * Whole runs: one `SearchRun` on one worker, stepped ~`stepMs` of evaluations per message,
 * with the next step always waiting in the worker.
 */
import type { RunStatus } from '../protocol';
import { isCrash, nextKey, now, progressOf, type Control, type Sink } from './control';
import type { JobResult, RunJob } from './jobs';
import type { Workers } from './workers';

export async function runWhole(w: Workers, job: RunJob, ctl: Control, sink: Sink): Promise<JobResult> {
  const empty = { bestFitness: -Infinity, bestGenome: new Float64Array(0), invalid: 0, evaluations: 0 };
  if (ctl.stopped) return sink.result(empty, true, job.checkpointEvery);
  const slot = await w.acquire();
  sink.begin();
  try {
    if (ctl.stopped) return sink.result(empty, true, job.checkpointEvery);
    const specJson = JSON.stringify(job.spec);
    return await w.withRetries([slot], async () => {
      const key = `run:${job.id}:${nextKey()}`;
      const { genomeLen } = await w.call(slot, 'runOpen', { key, specJson });
      let evaluations = 0;
      let chunk = 8;
      let status: RunStatus | null = null;
      // A second step waits in the worker behind the one it runs, so that the worker never
      // waits for the page between steps. Each step's curve starts where the last status
      // heard ends, so a queued step resends its predecessor's values (the sink keeps them
      // once).
      const queue: { from: number; status: Promise<RunStatus> }[] = [];
      let heard = now();
      try {
        while (true) {
          if (queue.length === 0) {
            if (ctl.stopped || status?.done) break;
            await ctl.gate();
            if (ctl.stopped) break;
            heard = now();
          }
          // At a pace (Control.pace) one small step at a time, each through the gate.
          const depth = ctl.pace ? 1 : 2;
          const size = ctl.pace ? Math.min(chunk, ctl.pace.evaluations) : chunk;
          while (queue.length < depth && !ctl.stopped && !ctl.paused && !status?.done) {
            const from = evaluations;
            queue.push({ from, status: w.call(slot, 'runStep', { key, maxEvaluations: size, curveFrom: from }) });
          }
          const step = queue.shift();
          if (!step) continue;
          status = await step.status;
          const done = status.evaluations - evaluations;
          sink.accept(step.from, status.curve);
          evaluations = status.evaluations;
          if (status.bestGenome) sink.improve(status.bestFitness, status.bestGenome, status.bestAt ?? evaluations);
          if (status.archive) sink.archive(status.archive, genomeLen);
          // The worker is busy between two statuses: their spacing is a step's time.
          const t = now();
          const ms = t - heard;
          heard = t;
          // Aim at ~stepMs per step; grow at most 2× a step (smooth early progress).
          if (done > 0) chunk = Math.max(1, Math.min(2 * chunk, 1_000_000, Math.round((done * w.stepMs) / Math.max(ms, 1))));
          sink.flush(progressOf(status));
        }
      } catch (error) {
        for (const q of queue) q.status.catch(() => {}); // the same failure
        if (!isCrash(error)) void w.call(slot, 'runClose', { key }).catch(() => {});
        throw error;
      }
      const final = await w.call(slot, 'runClose', { key });
      sink.flush({ evaluations, bestFitness: final.bestFitness, invalid: final.invalid }, true);
      return sink.result(final, !status?.done, job.checkpointEvery);
    });
  } finally {
    w.release(slot);
  }
}
