// Per-test passes and failures over the runs of a soak (scripts/soak.sh): reads each
// run's reports (JUnit XML from vitest and Playwright, cargo's `test NAME ... ok` lines)
// and prints every test that failed at least once, with its counts, then the totals; every
// test's counts go to STAMP/per-test.tsv.
//   node scripts/soak-report.mjs test-artifacts/soak/STAMP
import { existsSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';

const dir = process.argv[2];
if (!dir || !existsSync(dir)) {
  console.error('usage: node scripts/soak-report.mjs test-artifacts/soak/STAMP');
  process.exit(2);
}
const runs = readdirSync(dir)
  .filter((d) => /^run-\d+$/.test(d))
  .sort((a, b) => Number(a.slice(4)) - Number(b.slice(4)));

const unescapeXml = (s) =>
  s
    .replace(/&lt;/g, '<')
    .replace(/&gt;/g, '>')
    .replace(/&quot;/g, '"')
    .replace(/&apos;/g, "'")
    .replace(/&amp;/g, '&');

/** Outcomes of one JUnit file: [name, 'pass' | 'fail' | 'skip'][]. */
function junit(file, runner) {
  if (!existsSync(file)) return null;
  const xml = readFileSync(file, 'utf8');
  const out = [];
  const re = /<testcase\b([^>]*?)(\/>|>([\s\S]*?)<\/testcase>)/g;
  for (let m = re.exec(xml); m; m = re.exec(xml)) {
    const attr = (k) => unescapeXml(new RegExp(`\\b${k}="([^"]*)"`).exec(m[1])?.[1] ?? '');
    const body = m[3] ?? '';
    const outcome = /<(failure|error)\b/.test(body) ? 'fail' : /<skipped\b/.test(body) ? 'skip' : 'pass';
    out.push([`${runner} ${attr('classname')} › ${attr('name')}`, outcome]);
  }
  return out;
}

/** Outcomes from cargo's output. */
function cargo(file) {
  if (!existsSync(file)) return null;
  const out = [];
  let target = '';
  for (const line of readFileSync(file, 'utf8').split('\n')) {
    const run = /^\s*Running (?:unittests )?(\S+)/.exec(line);
    if (run) target = run[1].replace(/ \(.*$/, '');
    const doc = /^\s*Doc-tests (\S+)/.exec(line);
    if (doc) target = `doc ${doc[1]}`;
    const t = /^test (.+?) \.\.\. (ok|FAILED|ignored)/.exec(line);
    if (t) out.push([`cargo ${target} › ${t[1]}`, t[2] === 'ok' ? 'pass' : t[2] === 'FAILED' ? 'fail' : 'skip']);
  }
  return out;
}

const tally = new Map(); // name -> { pass, fail, skip }
const missing = [];
for (const run of runs) {
  const reports = [
    ['cargo', cargo(join(dir, run, 'cargo.txt'))],
    ['vitest unit', junit(join(dir, run, 'vitest-unit.xml'), 'vitest')],
    ['vitest wasm', junit(join(dir, run, 'vitest-wasm.xml'), 'vitest')],
    ['playwright', junit(join(dir, run, 'playwright.xml'), 'playwright')],
  ];
  for (const [label, outcomes] of reports) {
    if (!outcomes) {
      missing.push(`${run}: no ${label} report (the run stopped before it, or the runner crashed)`);
      continue;
    }
    for (const [name, outcome] of outcomes) {
      const t = tally.get(name) ?? { pass: 0, fail: 0, skip: 0 };
      t[outcome]++;
      tally.set(name, t);
    }
  }
}

writeFileSync(
  join(dir, 'per-test.tsv'),
  `passes\tfailures\tskipped\ttest\n${[...tally]
    .sort((a, b) => a[0].localeCompare(b[0]))
    .map(([name, t]) => `${t.pass}\t${t.fail}\t${t.skip}\t${name}`)
    .join('\n')}\n`,
);
const failed = [...tally].filter(([, t]) => t.fail > 0).sort((a, b) => b[1].fail - a[1].fail || a[0].localeCompare(b[0]));
const sum = (k) => [...tally.values()].reduce((s, t) => s + t[k], 0);
console.log(`  tests: ${tally.size} over ${runs.length} run(s): ${sum('pass')} passes, ${sum('fail')} failures, ${sum('skip')} skipped`);
if (failed.length === 0) console.log('  no test failed in any run');
for (const [name, t] of failed) console.log(`  FAILED ${t.fail} of ${t.pass + t.fail}: ${name}`);
for (const m of missing) console.log(`  missing: ${m}`);
console.log(`  every test's counts: ${join(dir, 'per-test.tsv')}`);
