/**
 * Exporting a motion for animators, from the core's trace: the formats, their checks and
 * one entry point shared by Watch, the Gallery and the CLI (`npm run export`). Runtime-
 * agnostic: PNG files come from a rasteriser the caller gives (a canvas in the browser,
 * resvg in Node).
 */
import type { Trace } from '../render/trace';
import { writeBvh } from './bvh';
import { writeGlb } from './gltf';
import { writeLottie } from './lottie';
import { checkSampling, type FigureSpec, FPS_RANGE, type Limits, MAX_FRAMES, sampleMotion, type SampleOptions } from './motion';
import { MAX_SPRITES, spriteLayout, writeSprites } from './sprites';
import { EVERY_RANGE, MAX_POSES, writeStrobe } from './strobe';

export type ExportFormat = 'bvh' | 'glb' | 'lottie' | 'sprites' | 'strobe-svg' | 'strobe-png';

export interface FormatInfo {
  label: string;
  /** What the files are for, in a few words. */
  hint: string;
  /** Frames per second, or a pose every so many milliseconds (the strobe). */
  rate: 'fps' | 'every';
  defaultRate: number;
}

export const EXPORT_FORMATS: Record<ExportFormat, FormatInfo> = {
  bvh: { label: 'BVH (.bvh)', hint: 'Blender, MotionBuilder, retargeting tools', rate: 'fps', defaultRate: 30 },
  glb: { label: 'glTF binary (.glb)', hint: 'glTF viewers, Blender, game engines', rate: 'fps', defaultRate: 30 },
  lottie: { label: 'Lottie (.json)', hint: 'web pages (lottie-web), motion design', rate: 'fps', defaultRate: 30 },
  sprites: {
    label: 'Sprite sheet (.png + .json)',
    hint: 'Phaser, PixiJS, 2D engines (TexturePacker JSON hash)',
    rate: 'fps',
    defaultRate: 15,
  },
  'strobe-svg': { label: 'Strobe picture (.svg)', hint: 'poses every k ms on one image', rate: 'every', defaultRate: 100 },
  'strobe-png': { label: 'Strobe picture (.png)', hint: 'poses every k ms on one image', rate: 'every', defaultRate: 100 },
};

export const isExportFormat = (f: string): f is ExportFormat => Object.hasOwn(EXPORT_FORMATS, f);

export interface ExportRequest {
  format: ExportFormat;
  /** Frames per second, or for the strobe the interval between poses (ms). */
  rate: number;
  /** The time range (s). */
  from: number;
  to: number;
}

export interface ExportedFile {
  name: string;
  mime: string;
  data: Uint8Array | string;
}

/** SVG → PNG bytes. */
export type Rasterizer = (svg: string, width: number, height: number) => Promise<Uint8Array>;

const limitsOf = (format: ExportFormat): Limits =>
  EXPORT_FORMATS[format].rate === 'every'
    ? { fps: [1000 / EVERY_RANGE[1], 1000 / EVERY_RANGE[0]], maxFrames: MAX_POSES }
    : { fps: FPS_RANGE, maxFrames: format === 'sprites' ? MAX_SPRITES : MAX_FRAMES };

const samplingOf = (r: ExportRequest): SampleOptions => ({
  fps: EXPORT_FORMATS[r.format].rate === 'every' ? 1000 / r.rate : r.rate,
  from: r.from,
  to: r.to,
});

/** What is wrong with the request for this trace (one sentence), or null. */
export function checkExport(trace: Trace, figure: FigureSpec, r: ExportRequest): string | null {
  if (EXPORT_FORMATS[r.format].rate === 'every' && !(Number.isFinite(r.rate) && r.rate >= EVERY_RANGE[0] && r.rate <= EVERY_RANGE[1])) {
    return `The interval between poses must be ${EVERY_RANGE[0]}–${EVERY_RANGE[1]} ms (it is ${String(r.rate)}).`;
  }
  const problem = checkSampling(trace, samplingOf(r), limitsOf(r.format));
  if (problem) {
    return EXPORT_FORMATS[r.format].rate === 'every'
      ? problem
          .replace(/frames? is too many for one export/, 'poses is too many for one picture')
          .replace('a lower frame rate', 'a longer interval')
      : problem;
  }
  if (r.format === 'sprites') {
    const layout = spriteLayout(sampleMotion(trace, figure, samplingOf(r), limitsOf(r.format)));
    if (typeof layout === 'string') return layout;
  }
  return null;
}

/** The files of one export; throws a RangeError with {@link checkExport}'s sentence on a bad request. */
export async function exportMotion(
  trace: Trace,
  figure: FigureSpec,
  r: ExportRequest,
  baseName: string,
  rasterize: Rasterizer,
): Promise<ExportedFile[]> {
  const problem = checkExport(trace, figure, r);
  if (problem) throw new RangeError(problem);
  const m = sampleMotion(trace, figure, samplingOf(r), limitsOf(r.format));
  switch (r.format) {
    case 'bvh':
      return [{ name: `${baseName}.bvh`, mime: 'application/octet-stream', data: writeBvh(m) }];
    case 'glb':
      return [{ name: `${baseName}.glb`, mime: 'model/gltf-binary', data: writeGlb(m) }];
    case 'lottie':
      return [{ name: `${baseName}.json`, mime: 'application/json', data: writeLottie(m).json }];
    case 'sprites': {
      const sheet = writeSprites(m, { image: `${baseName}.png` });
      return [
        { name: `${baseName}.png`, mime: 'image/png', data: await rasterize(sheet.svg, sheet.width, sheet.height) },
        { name: `${baseName}.json`, mime: 'application/json', data: sheet.json },
      ];
    }
    case 'strobe-svg':
    case 'strobe-png': {
      const pic = writeStrobe(m, { everyMs: r.rate, path: comPath(trace, r.from, r.to) });
      return r.format === 'strobe-svg'
        ? [{ name: `${baseName}-strobe.svg`, mime: 'image/svg+xml', data: pic.svg }]
        : [{ name: `${baseName}-strobe.png`, mime: 'image/png', data: await rasterize(pic.svg, pic.width, pic.height) }];
    }
  }
}

/** The centre of mass at every trace frame in [from, to] (x, y interleaved). */
export function comPath(trace: Trace, from: number, to: number): number[] {
  const out: number[] = [];
  for (let f = 0; f < trace.frameCount; f++) {
    const t = trace.frames[f * trace.stride]!;
    if (t >= from - 1e-9 && t <= to + 1e-9) out.push(trace.frames[f * trace.stride + 2]!, trace.frames[f * trace.stride + 3]!);
  }
  return out;
}

export { sampleMotion, writeStrobe };
