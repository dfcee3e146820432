/**
 * Runner benchmark: evaluations per second of the experiment runner (coordinator +
 * worker_threads + WASM) with 1 and 2 workers, and the parallel efficiency
 * (rate with n workers / (n × rate with 1)), for the three kinds of parallelism:
 * a comparison of whole runs, one sliced generational run, one dga run with demes on
 * workers. Also the rate of one SearchRun stepped in this thread (no workers).
 *
 *   npm run bench:runner [-- --evals 4000 --workers 1,2]
 *
 * Every measured run is also checked to give the same curve on every worker count.
 */
import { parseArgs } from 'node:util';
import { availableParallelism, cpus } from 'node:os';
import { Coordinator, type JobResult, type Parallelism, type RunJob } from '../web/src/workers/coordinator';
import { startCoreNodeWorker } from '../web/src/workers/node-endpoint';
import { loadCoreNode } from '../web/src/wasm/node';
import type { CoreModule, SearchModule } from '../web/src/wasm/core';
import { parseCoreConfig } from '../web/src/wasm/core-json';

const { values } = parseArgs({
  options: { evals: { type: 'string' }, workers: { type: 'string' } },
  strict: true,
});
const evals = Number(values.evals ?? 4000);
const counts = (values.workers ?? '1,2').split(',').map(Number);

const core = loadCoreNode() as CoreModule & SearchModule;
const config = parseCoreConfig(core.default_config_json());
const spec = (preset: string, seed: number, budget = evals) => ({ config, algorithm: { preset }, budget, seed });

interface Case {
  name: string;
  total: number;
  run: (c: Coordinator) => Promise<JobResult[]>;
}

const comparison: RunJob[] = ['SSGA-1', 'EP2-1', 'SPHC-1', 'SHC'].map((p, i) => ({ id: p, spec: spec(p, i) }));
const one = (preset: string, mode: Parallelism): Case => ({
  name: `${preset} ${mode}`,
  total: evals,
  run: async (c) => [await c.runSearch({ id: preset, spec: spec(preset, 0) }, mode).result],
});
const cases: Case[] = [
  { name: 'comparison (4 whole runs)', total: comparison.length * evals, run: (c) => c.runJobs(comparison) },
  one('GGA-1', 'sliced'),
  one('EP1-2', 'sliced'),
  one('DGA-1', 'demes'),
];

// Baseline: one SearchRun in this thread.
const t0 = performance.now();
const r = new core.SearchRun(JSON.stringify(spec('SSGA-1', 0)));
r.step(0xffffffff);
r.free();
const baseline = evals / ((performance.now() - t0) / 1000);

console.log(`# Experiment runner benchmark`);
console.log(
  `${cpus()[0]?.model ?? 'CPU'}, ${availableParallelism()} hardware threads, Node ${process.version}; Mr. Star-Man jump (5 s motions), ${evals} evaluations per run`,
);
console.log(`one SearchRun in the main thread (SSGA-1, no workers): ${Math.round(baseline)} evaluations/s\n`);
console.log(
  `| workload | ${counts.map((n) => `${n} worker${n === 1 ? '' : 's'} (eval/s)`).join(' | ')} | ${counts
    .slice(1)
    .map((n) => `efficiency ×${n}`)
    .join(' | ')} |`,
);
console.log(
  `|---|${counts.map(() => '---:').join('|')}|${counts
    .slice(1)
    .map(() => '---:')
    .join('|')}|`,
);
const coordinators = new Map<number, Coordinator>();
for (const n of counts) {
  const c = new Coordinator(() => startCoreNodeWorker(), n);
  await c.start();
  coordinators.set(n, c);
}
let allSame = true;
for (const k of cases) {
  const rates: number[] = [];
  let first: JobResult[] | null = null;
  for (const n of counts) {
    const c = coordinators.get(n)!;
    const t = performance.now();
    const res = await k.run(c);
    rates.push(k.total / ((performance.now() - t) / 1000));
    if (!first) first = res;
    else if (res.some((x, i) => x.curve.some((v, j) => !Object.is(v, first![i]!.curve[j])))) allSame = false;
  }
  const eff = counts.slice(1).map((n, i) => `${Math.round((100 * rates[i + 1]!) / (n * rates[0]!))}%`);
  console.log(`| ${k.name} | ${rates.map((x) => Math.round(x).toLocaleString('en-US')).join(' | ')} | ${eff.join(' | ')} |`);
}
for (const c of coordinators.values()) c.close();
console.log(`\nsame curves on every worker count: ${allSame ? 'yes' : 'NO'}`);
process.exit(allSame ? 0 : 1);
