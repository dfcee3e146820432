/**
 * The coordinator's job, progress and result types as the UI uses them
 * (web/src/workers/coordinator/), and the part of the coordinator the UI calls — so
 * the views and the session depend on an interface that unit tests can fake.
 */
import type { Coordinator } from '../workers/coordinator';

export type { ArchiveReport, JobProgress, JobResult, Parallelism, RunHandle, RunJob } from '../workers/coordinator';

/** What the UI needs from the coordinator. */
export type SearchService = Pick<Coordinator, 'runSearch' | 'runJobs'>;
