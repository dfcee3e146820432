/**
 * What `npm run export` takes: a share link (the app's, with a controller) or a study's
 * run (`results/DIR/PRESET/RUN`, or `results/DIR` for its best run), resolved to the
 * configuration and genome whose trace the core computes.
 */
import { existsSync, readFileSync, statSync } from 'node:fs';
import { join } from 'node:path';
import type { ConfigJson } from '../web/src/app/catalog';
import { decodeGenome } from '../web/src/config/base64url';
import { decodeShareUrl, hasSharePayload } from '../web/src/config/share';
import { parseRecords, type RunRecord, STUDY_FORMAT, type Study } from './study';
import { UsageError } from './usage';

export interface MotionSource {
  config: ConfigJson;
  genome: Float64Array;
  /** What the motion is, for titles and file metadata. */
  label: string;
  physicsVersion: number;
}

export function loadSource(link: string): MotionSource {
  if (hasSharePayload(link) || /^https?:\/\//.test(link) || link.startsWith('#')) {
    const url = link.startsWith('#') ? `https://evomotion.invalid/${link}` : link;
    const decoded = decodeShareUrl(url);
    if (!decoded.ok) throw new UsageError(`the link cannot be opened: ${decoded.error}`);
    const s = decoded.value;
    if (!s.genome) throw new UsageError('the link holds a configuration but no controller, so there is no motion to export');
    return {
      config: s.config as ConfigJson,
      genome: Float64Array.from(s.genome),
      label: s.title ?? `${s.config.figure.name} · shared controller`,
      physicsVersion: s.physicsVersion,
    };
  }
  return loadStudyRun(link);
}

/** `DIR/PRESET/RUN` or `DIR` (its best run) of an experiment's output. */
function loadStudyRun(path: string): MotionSource {
  const parts = path.replace(/\/+$/, '').split('/');
  let dir = path;
  let preset: string | null = null;
  let run: number | null = null;
  if (!isStudy(path) && parts.length >= 3 && isStudy(parts.slice(0, -2).join('/'))) {
    dir = parts.slice(0, -2).join('/');
    preset = parts.at(-2)!;
    run = Number(parts.at(-1));
    if (!Number.isInteger(run) || run < 0) throw new UsageError(`"${parts.at(-1)}" is not a run number (runs are 0, 1, 2, …)`);
  } else if (!isStudy(path)) {
    throw new UsageError(
      `"${path}" is neither a share link (https://…/#share=v1.…) nor a study's run (results/DIR/PRESET/RUN, or results/DIR for its best run)`,
    );
  }
  const study = JSON.parse(readFileSync(join(dir, 'study.json'), 'utf8')) as Study;
  if (study.format !== STUDY_FORMAT)
    throw new UsageError(`${dir}/study.json has format ${study.format}; exports need format ${STUDY_FORMAT}`);
  let records: RunRecord[];
  try {
    records = parseRecords(readFileSync(join(dir, 'runs.csv'), 'utf8'), readFileSync(join(dir, 'finals.csv'), 'utf8'), dir);
  } catch (error) {
    throw new UsageError((error as Error).message);
  }
  let r = records[0];
  if (preset !== null) {
    r = records.find((x) => x.preset === preset && x.run === run);
    if (!r) {
      const presets = [...new Set(records.map((x) => x.preset))];
      if (!presets.includes(preset)) throw new UsageError(`${dir} has no preset ${preset} (it has ${presets.join(', ')})`);
      throw new UsageError(`${dir} has no run ${run} of ${preset} (runs 0–${records.filter((x) => x.preset === preset).length - 1})`);
    }
  } else {
    for (const x of records) if (r && x.best > r.best) r = x;
  }
  if (!r) throw new UsageError(`${dir} holds no runs`);
  return {
    config: study.config,
    genome: Float64Array.from(decodeGenome(r.genome, 100_000)),
    label: `${study.title}: ${r.preset} run ${r.run}`,
    physicsVersion: study.physicsVersion,
  };
}

function isStudy(dir: string): boolean {
  return dir.length > 0 && existsSync(dir) && statSync(dir).isDirectory() && existsSync(join(dir, 'study.json'));
}
