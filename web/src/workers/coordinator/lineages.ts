/**
 * Lineage runs: every worker holds a replica of the `SearchRun`. Over the run's
 * lineage-independent rounds (SPHC's hill climbers between reseeds, RG&T's samples) each
 * worker evaluates its contiguous share of every round's rows (`runClimb`), then every
 * replica replays those rounds with all the shares, at the start of its next climb (or
 * with `runSync` before a pause or the end), and is in step again. One round trip per
 * ~`EXCHANGE_STEPS` × `stepMs` of work instead of one per generation; the core checks
 * that the rows replayed are those climbed. Replica 0 reports the status.
 */
import type { ClimbSync, ResultOf, RunStatus, SyncedStatus } from '../protocol';
import { nextKey, now, progressOf, type Control, type Sink } from './control';
import type { JobResult, RunJob } from './jobs';
import type { Slot, Workers } from './workers';

/**
 * Steps of work per exchange: every worker waits for the slowest at each exchange, so
 * exchanges are longer than a whole run's steps (SPHC-1's reseeds, every 100 rounds,
 * cut them anyway).
 */
const EXCHANGE_STEPS = 3;

/** A climb every replica has still to replay: its rounds and every shard's fitness. */
interface Climbed {
  rounds: number;
  parts: Float64Array;
  lengths: Uint32Array;
}

export async function runLineages(w: Workers, job: RunJob, ctl: Control, sink: Sink): Promise<JobResult> {
  const first = await w.acquire();
  const slots = [first, ...w.grabFree()];
  sink.begin();
  const id = nextKey();
  const specJson = JSON.stringify(job.spec);
  // Every fitness value so far, in evaluation order: rebuilds the replicas after a crash.
  const log = new Float64Array(Math.max(0, job.spec.budget));
  let logged = 0;
  let status: RunStatus | null = null;
  let maxRounds = 1;

  try {
    const final = await w.withRetries(slots, async (attempt) => {
      // Each attempt opens fresh replicas at the log's end (a replica may have synced a
      // segment that another, lost, did not).
      const key = `run:${job.id}:${id}:${attempt}`;
      const open = (s: Slot): Promise<unknown> =>
        s.opened.has(key)
          ? Promise.resolve()
          : w
              .call(s, 'runOpen', logged > 0 ? { key, specJson, replay: log.slice(0, logged) } : { key, specJson })
              .then(() => s.opened.add(key));
      // The last climb's shares: every replica replays them with its next climb, so an
      // exchange is one round trip.
      let climbed: Climbed | null = null;
      const syncOf = (c: Climbed, i: number): ClimbSync => ({
        rounds: c.rounds,
        parts: c.parts.slice(),
        lengths: c.lengths.slice(),
        // Only replica 0 sends the curve; the others' curves are the same.
        curveFrom: i === 0 ? logged : job.spec.budget,
      });
      const apply = (next: SyncedStatus | undefined, force = false): void => {
        if (!next) throw new Error('lineages: replica 0 sent no status for the replayed climb');
        log.set(next.fitness, logged);
        sink.accept(logged, next.curve);
        logged = next.evaluations;
        if (next.bestGenome) sink.improve(next.bestFitness, next.bestGenome, next.bestAt ?? logged);
        status = next;
        sink.flush(progressOf(next), force);
      };
      try {
        while (true) {
          const last = climbed;
          if (last && (ctl.paused || ctl.stopped)) {
            // Stand in step with the last climb before waiting or closing.
            const synced = await Promise.all(slots.map((s, i) => w.call(s, 'runSync', { key, ...syncOf(last, i) })));
            climbed = null;
            apply(synced[0], true); // a paused run shows where it stands
          }
          await ctl.gate();
          if (ctl.stopped || status?.done) break;
          await Promise.all(slots.map(open));
          const t0 = now();
          const k = slots.length;
          const replay = climbed;
          const climbs: ResultOf<'runClimb'>[] = await Promise.all(
            slots.map((s, shard) =>
              w.call(s, 'runClimb', { key, shard, shards: k, maxRounds, ...(replay && { sync: syncOf(replay, shard) }) }),
            ),
          );
          if (replay) {
            climbed = null;
            apply(climbs[0]!.synced);
            if (status?.done) break;
          }
          const rounds = climbs[0]!.rounds;
          if (climbs.some((c) => c.rounds !== rounds))
            throw new Error(`lineages: the replicas climbed ${climbs.map((c) => c.rounds).join(', ')} rounds`);
          const lengths = Uint32Array.from(climbs, (c) => c.fitness.length);
          const parts = new Float64Array(lengths.reduce((a, b) => a + b, 0));
          let at = 0;
          for (const c of climbs) {
            parts.set(c.fitness, at);
            at += c.fitness.length;
          }
          climbed = { rounds, parts, lengths };
          // Aim at ~EXCHANGE_STEPS × stepMs per exchange; grow at most 2× at a time.
          const ms = now() - t0;
          const aim = EXCHANGE_STEPS * w.stepMs;
          maxRounds = Math.max(1, Math.min(2 * maxRounds, 1_000_000, Math.round((rounds * aim) / Math.max(ms, 1))));
        }
        const closing = slots.slice(1).map((s) => w.call(s, 'runClose', { key }).catch(() => {}));
        const result = await w.call(slots[0]!, 'runClose', { key });
        await Promise.all(closing);
        return result;
      } catch (error) {
        // The surviving replicas of this attempt are not used again.
        for (const s of slots) if (s.opened.has(key)) void w.call(s, 'runClose', { key }).catch(() => {});
        throw error;
      } finally {
        for (const s of slots) s.opened.delete(key);
      }
    });
    sink.flush({ evaluations: logged, bestFitness: final.bestFitness, invalid: final.invalid }, true);
    return sink.result(final, !(status as RunStatus | null)?.done, job.checkpointEvery);
  } finally {
    for (const s of slots) w.release(s);
  }
}
