/**
 * `npm run export -- LINK --format F --out FILE [--fps N | --every MS] [--from S] [--to S]`
 *
 * Writes a motion for animators — BVH, glTF binary, Lottie, a sprite sheet, the strobe
 * picture — from the core's trace of a share link's controller or a study's run
 * (`results/DIR/PRESET/RUN`, or `results/DIR` for its best run). Bad input prints one line
 * and exits with code 2.
 */
import { existsSync, writeFileSync } from 'node:fs';
import { basename, extname } from 'node:path';
import * as pkg from '@core/evomotion_core.js';
import { EXPORT_FORMATS, type ExportedFile, type ExportFormat, exportMotion, isExportFormat, type Rasterizer } from '../web/src/export';
import { parseTrace, type Trace } from '../web/src/render/trace';
import { loadCoreNode } from '../web/src/wasm/node';
import { loadSource } from './export-source';
import { parseOptions, runCommand, UsageError } from './usage';

const HELP = `usage: npm run export -- LINK --format F --out FILE [options]

LINK       a share link from the app (https://…/#share=v1.…, with a controller), or a
           study's run: results/DIR/PRESET/RUN (e.g. results/star-man-walk/SPHC-1/0), or
           results/DIR for the study's best run
--format   ${Object.keys(EXPORT_FORMATS).join(', ')}, or strobe (SVG or PNG by the --out extension), gltf (= glb)
${Object.entries(EXPORT_FORMATS)
  .map(([id, f]) => `             ${id.padEnd(11)} ${f.label}: ${f.hint}`)
  .join('\n')}
--out      the file to write (a sprite sheet also writes FILE's .json beside its .png);
           an existing file is kept unless --force
--fps N    frames per second (1–240; default 30, sprite sheets 15)
--every MS the strobe's interval between poses, ms (10–5000; default 100)
--from S   start of the time range, s (default 0)
--to S     end of the time range, s (default: the end of the motion)
--force    write over an existing file

Units are metres and seconds, y up, the motion in the xy plane; see docs/export.md.`;

const number = (name: string, text: string | undefined): number | undefined => {
  if (text === undefined) return undefined;
  const v = Number(text.replace(/_/g, ''));
  if (text.trim() === '' || !Number.isFinite(v)) throw new UsageError(`--${name} "${text}" is not a number`);
  return v;
};

async function main(args: string[]): Promise<number> {
  const { values, positionals } = parseOptions(
    args,
    {
      format: { type: 'string' },
      out: { type: 'string' },
      fps: { type: 'string' },
      every: { type: 'string' },
      from: { type: 'string' },
      to: { type: 'string' },
      force: { type: 'boolean' },
      help: { type: 'boolean', short: 'h' },
    },
    true,
  );
  if (values.help) {
    console.log(HELP);
    return 0;
  }
  if (positionals.length !== 1)
    throw new UsageError(positionals.length ? `one LINK only (got ${positionals.length})` : 'give a LINK (see --help)');
  if (!values.format) throw new UsageError('give --format (see --help)');
  if (!values.out) throw new UsageError('give --out FILE');
  const out = values.out;
  let format: string = values.format === 'gltf' ? 'glb' : values.format;
  if (format === 'strobe') {
    const ext = extname(out).toLowerCase();
    if (ext !== '.svg' && ext !== '.png') throw new UsageError(`--format strobe writes .svg or .png; --out ${out} is neither`);
    format = `strobe-${ext.slice(1)}`;
  }
  if (!isExportFormat(format))
    throw new UsageError(`unknown format "${values.format}" (one of ${Object.keys(EXPORT_FORMATS).join(', ')}, strobe, gltf)`);
  const f: ExportFormat = format;
  const info = EXPORT_FORMATS[f];
  if (info.rate === 'fps' && values.every !== undefined) throw new UsageError(`--every is for the strobe picture; ${f} takes --fps`);
  if (info.rate === 'every' && values.fps !== undefined)
    throw new UsageError('the strobe picture takes --every MS (the interval between poses), not --fps');
  if (f === 'sprites' && extname(out).toLowerCase() !== '.png')
    throw new UsageError('--out for a sprite sheet is its .png (its .json goes beside it)');
  const outputs = f === 'sprites' ? [out, out.replace(/\.png$/i, '.json')] : [out];
  if (!values.force) for (const o of outputs) if (existsSync(o)) throw new UsageError(`${o} exists (add --force to write over it)`);

  const source = loadSource(positionals[0]!);
  const core = loadCoreNode();
  if (source.physicsVersion !== core.physics_version()) {
    console.error(
      `export: note: the motion was made with physics version ${source.physicsVersion}; this core runs version ${core.physics_version()}, so it may move differently`,
    );
  }
  let trace: Trace;
  try {
    const c = new pkg.Core(JSON.stringify(source.config));
    trace = parseTrace(c.trace(source.genome));
    c.free();
  } catch (error) {
    throw new UsageError(`the core refused the motion: ${error instanceof Error ? error.message : String(error)}`);
  }
  const rate = (info.rate === 'fps' ? number('fps', values.fps) : number('every', values.every)) ?? info.defaultRate;
  const from = number('from', values.from) ?? 0;
  const to = number('to', values.to) ?? trace.duration;
  const rasterize: Rasterizer = async (svg) => {
    const { Resvg } = await import('@resvg/resvg-js');
    return new Uint8Array(
      new Resvg(svg, { font: { loadSystemFonts: true, defaultFontFamily: 'DejaVu Sans' }, fitTo: { mode: 'original' } }).render().asPng(),
    );
  };
  let files: ExportedFile[];
  try {
    files = await exportMotion(trace, source.config.figure, { format: f, rate, from, to }, basename(out, extname(out)), rasterize);
  } catch (error) {
    if (error instanceof RangeError) throw new UsageError(error.message);
    throw error;
  }
  files.forEach((file, i) => {
    writeFileSync(outputs[i]!, file.data);
    console.log(`export: wrote ${outputs[i]} (${file.data.length.toLocaleString('en')} bytes)`);
  });
  console.log(
    `export: ${source.label}, t = ${from}–${Math.min(to, trace.duration).toFixed(2)} s, ${info.rate === 'fps' ? `${rate} fps` : `a pose every ${rate} ms`}${trace.valid ? '' : ' (the simulation turned invalid; it ends early)'}`,
  );
  return 0;
}

process.exitCode = await runCommand('export', () => main(process.argv.slice(2)), ' (see --help)');
