/**
 * Audit of a study's best motions: `npm run audit -- results/DIR [--refine N] [--quiet]`.
 *
 * Re-simulates every run's best controller (the exact genome that finals.csv stores) on
 * the WASM core: at dt/N (default 4) and with each contact parameter scaled by ¼ and 4,
 * and records what the physics did (push-off ground force averaged over 20 ms in body
 * weights, the largest landing impulse, flights, take-off speed against the figure's
 * kinematic bound). Writes DIR/audit.csv and DIR/audit.json (with every best motion as a
 * share link fragment) and prints a per-preset table for REPORT.md. Bad input prints one line and exits with code 2.
 */
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { decodeGenome } from '../web/src/config/base64url';
import { parseSharedState, SCHEMA_VERSION } from '../web/src/config/schema';
import { encodeShareUrl, ShareEncodeError } from '../web/src/config/share';
import type { Audit, Variant } from '../web/src/generated/core-types';
import { parseAudit } from '../web/src/wasm/core-json';
import { loadCoreNode } from '../web/src/wasm/node';
import { parseRecords, sortRecords, stableJson, STUDY_FORMAT, type RunRecord, type Study } from './study';
import { AUDIT_HELP } from './help';
import { intOption, parseOptions, runCommand, UsageError } from './usage';

export interface AuditRow {
  preset: string;
  run: number;
  seed: number;
  /** The study's recorded best; `replayed` is the audit's own evaluation of the genome. */
  best: number;
  replayed: number;
  /** The run's best motion as a share link fragment (`#share=…`): append it to the app's
   * address to watch it, or null if it cannot be shared. */
  share: string | null;
  audit: Audit;
}

/** |f′ − f| / |f| of a variant (∞ for a variant that turned invalid). */
const changeOf = (v: Variant): number => v.change ?? Number.POSITIVE_INFINITY;

/** Audits every run of the study in `dir`. */
export function auditStudy(
  dir: string,
  refine: number,
  progress?: (done: number, total: number) => void,
): { study: Study; rows: AuditRow[] } {
  for (const f of ['study.json', 'runs.csv', 'finals.csv']) {
    if (!existsSync(join(dir, f))) throw new UsageError(`${dir} has no ${f} (is it an experiment output?)`);
  }
  const study = JSON.parse(readFileSync(join(dir, 'study.json'), 'utf8')) as Study;
  if (study.format !== STUDY_FORMAT) {
    throw new UsageError(
      `${dir}/study.json has format ${study.format}; audits need format ${STUDY_FORMAT} (studies that store every best genome)`,
    );
  }
  const core = loadCoreNode();
  if (study.physicsVersion !== core.physics_version()) {
    throw new UsageError(
      `${dir} was made with physics version ${study.physicsVersion}; this core runs version ${core.physics_version()}, so its motions would not replay`,
    );
  }
  let records: RunRecord[];
  try {
    records = sortRecords(
      study,
      parseRecords(readFileSync(join(dir, 'runs.csv'), 'utf8'), readFileSync(join(dir, 'finals.csv'), 'utf8'), dir),
    );
  } catch (error) {
    throw new UsageError((error as Error).message);
  }
  const scenario = new core.Core(JSON.stringify(study.config));
  const rows: AuditRow[] = [];
  records.forEach((r, i) => {
    const genome = decodeGenome(r.genome, 100_000);
    const audit = parseAudit(scenario.audit(genome, refine));
    const replayed = audit.stats.fitness ?? Number.NEGATIVE_INFINITY;
    rows.push({ preset: r.preset, run: r.run, seed: r.seed, best: r.best, replayed, share: shareFragment(study, r, genome), audit });
    progress?.(i + 1, records.length);
  });
  scenario.free();
  return { study, rows };
}

/** The share link fragment of a run's best motion (null when the state cannot be shared). */
function shareFragment(study: Study, r: RunRecord, genome: ArrayLike<number>): string | null {
  // The study's configuration is the core's; a link takes only what the schema does (a direction of ±1, short names…).
  const shared = parseSharedState({
    v: SCHEMA_VERSION,
    physicsVersion: study.physicsVersion,
    title: `${study.title}: ${r.preset} run ${r.run}`,
    config: study.config,
    algorithm: { preset: r.preset },
    budget: study.evals,
    seed: r.seed,
    genome: Array.from(genome),
    fitness: Number.isFinite(r.best) ? r.best : null,
  });
  if (!shared.ok) return null;
  try {
    return encodeShareUrl(shared.value, '');
  } catch (error) {
    if (error instanceof ShareEncodeError) return null;
    throw error;
  }
}

const fmt = (x: number, digits: number): string => (Number.isFinite(x) ? x.toFixed(digits) : x > 0 ? '∞' : '−∞');
const pct = (x: number): string => (Number.isFinite(x) ? `${(100 * x).toFixed(2)}%` : '∞');

function median(xs: number[]): number {
  const s = [...xs].sort((a, b) => a - b);
  return s.length === 0 ? NaN : s.length % 2 === 1 ? s[(s.length - 1) / 2]! : (s[s.length / 2 - 1]! + s[s.length / 2]!) / 2;
}

export function auditCsv(rows: AuditRow[]): string {
  const variants = rows[0]?.audit.variants.map((v) => v.name) ?? [];
  const header = [
    'preset',
    'run',
    'seed',
    'best',
    'replayed',
    ...variants.map((v) => `fitness ${v}`),
    'pushForceBW',
    'landingImpulseBWs',
    'flights',
    'takeoffSpeed',
    'takeoffBound',
    'takeoffRatio',
    'unsettledSteps',
    'windowForceBW',
    'stepForceBW',
    'strengthBound',
    'strengthRatio',
    'motorWorkJ',
    'contactWorkJ',
    'energyResidualJ',
    'energyCorrectionJ',
    'peakPowerWPerKg',
  ];
  const lines = [header.join(',')];
  for (const r of rows) {
    const s = r.audit.stats;
    lines.push(
      [
        r.preset,
        r.run,
        r.seed,
        r.best,
        r.replayed,
        ...r.audit.variants.map((v) => v.fitness ?? '-Infinity'),
        s.pushForce,
        s.landingImpulse,
        s.flights,
        s.takeoffSpeed,
        s.takeoffBound,
        s.takeoffRatio,
        s.unsettledSteps,
        s.windowForce,
        s.stepForce,
        s.strengthBound,
        s.strengthRatio,
        s.motorWork,
        s.contactWork,
        s.energyResidual,
        s.energyCorrection,
        s.peakPower,
      ].join(','),
    );
  }
  return `${lines.join('\n')}\n`;
}

/** The per-preset Markdown table (medians and extremes over the runs) and an overall line. */
export function auditTable(study: Study, rows: AuditRow[], refine: number): string {
  const fine = `dt/${refine}`;
  const out = [
    `| preset | runs | median change at ${fine} | worst | median contact spread | worst | peak push-off (BW, 20 ms) | peak landing (BW·s) | flights (median) | take-off / bound (worst) | 20 ms force, every step (BW) | one-step force (BW) | take-off / strength bound (worst) |`,
    '|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|',
  ];
  const spread = (r: AuditRow): number => Math.max(0, ...r.audit.variants.filter((v) => v.name.startsWith('contact')).map(changeOf));
  const fineChange = (r: AuditRow): number => changeOf(r.audit.variants.find((v) => v.name === fine)!);
  for (const preset of study.presets) {
    const rs = rows.filter((r) => r.preset === preset);
    if (rs.length === 0) continue;
    const f = rs.map(fineChange);
    const c = rs.map(spread);
    out.push(
      `| ${preset} | ${rs.length} | ${pct(median(f))} | ${pct(Math.max(...f))} | ${pct(median(c))} | ${pct(Math.max(...c))} | ` +
        `${fmt(Math.max(...rs.map((r) => r.audit.stats.pushForce)), 1)} | ${fmt(Math.max(...rs.map((r) => r.audit.stats.landingImpulse)), 3)} | ` +
        `${median(rs.map((r) => r.audit.stats.flights))} | ${fmt(Math.max(...rs.map((r) => r.audit.stats.takeoffRatio)), 2)} | ` +
        `${fmt(Math.max(...rs.map((r) => r.audit.stats.windowForce)), 1)} | ${fmt(Math.max(...rs.map((r) => r.audit.stats.stepForce)), 0)} | ` +
        `${fmt(Math.max(...rs.map((r) => r.audit.stats.strengthRatio)), 2)} |`,
    );
  }
  const f = rows.map(fineChange);
  const c = rows.map(spread);
  // A count, not a rounded share: one run in 630 is 100% rounded, and it may be the best one.
  const share = (xs: number[], limit: number): string => `${xs.filter((x) => x < limit).length} of ${xs.length}`;
  out.push('');
  out.push(
    `All ${rows.length} runs: at ${fine} the median change is ${pct(median(f))} (${share(f, 0.03)} under 3%); with the contact parameters ×¼ and ×4 ` +
      `the median spread is ${pct(median(c))} (${share(c, 0.05)} under 5%); peak push-off ${fmt(Math.max(...rows.map((r) => r.audit.stats.pushForce)), 1)} body weights; ` +
      `take-off speed at most ${fmt(Math.max(...rows.map((r) => r.audit.stats.takeoffRatio)), 2)} × the kinematic bound and ` +
      `${fmt(Math.max(...rows.map((r) => r.audit.stats.strengthRatio)), 2)} × the strength bound; counting every step, the 20 ms ground force ` +
      `reaches ${fmt(Math.max(...rows.map((r) => r.audit.stats.windowForce)), 1)} body weights and one step ${fmt(Math.max(...rows.map((r) => r.audit.stats.stepForce)), 0)}.`,
  );
  const dynamic = rows.filter((r) => r.audit.stats.motorWork !== 0);
  if (dynamic.length > 0) {
    out.push('');
    out.push(
      `Energy, in every step of the ${dynamic.length} strength-limited motions: the balance's largest residual is ` +
        `${Math.max(...dynamic.map((r) => r.audit.stats.energyResidual)).toExponential(1)} J and the ground's largest work ` +
        `${Math.max(...dynamic.map((r) => r.audit.stats.contactWork)).toExponential(1)} J; the motors delivered at most ` +
        `${fmt(Math.max(...dynamic.map((r) => r.audit.stats.peakPower)), 1)} W/kg.`,
    );
  }
  return `${out.join('\n')}\n`;
}

export async function main(argv: string[]): Promise<number> {
  return runCommand('audit', async () => {
    const { values, positionals } = parseOptions(
      argv,
      { refine: { type: 'string' }, quiet: { type: 'boolean' }, help: { type: 'boolean', short: 'h' } },
      true,
    );
    if (values.help) {
      console.log(AUDIT_HELP);
      return 0;
    }
    if (positionals.length !== 1) throw new UsageError('name one study directory, e.g. npm run audit -- results/star-man-jump');
    const refine = intOption('refine', values.refine, 4, 1, 1000);
    const dir = resolve(positionals[0]!);
    const quiet = Boolean(values.quiet);
    const { study, rows } = auditStudy(
      dir,
      refine,
      quiet ? undefined : (done, total) => process.stderr.write(`\raudit: ${done}/${total} runs`),
    );
    if (!quiet) process.stderr.write('\n');
    const mismatched = rows.filter((r) => !Object.is(r.best, r.replayed));
    if (mismatched.length > 0) {
      throw new UsageError(
        `${mismatched.length} stored genome${mismatched.length === 1 ? '' : 's'} no longer replay their recorded fitness (first: ${mismatched[0]!.preset} run ${mismatched[0]!.run})`,
      );
    }
    writeFileSync(join(dir, 'audit.csv'), auditCsv(rows));
    writeFileSync(join(dir, 'audit.json'), stableJson({ refine, physicsVersion: study.physicsVersion, runs: rows }));
    process.stdout.write(auditTable(study, rows, refine));
    if (!quiet) console.error(`audit: wrote ${dir}/audit.csv and audit.json`);
    return 0;
  });
}

const isEntry = process.argv[1] && resolve(process.argv[1]).endsWith(join('cli', 'audit.ts'));
if (isEntry) {
  void main(process.argv.slice(2)).then((code) => process.exit(code));
}
