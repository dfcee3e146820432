/**
 * Exporting what the canvas shows: the current frame as PNG, and a replay as a WebM
 * video (MediaRecorder on `canvas.captureStream()`, its duration written in by
 * fix-webm-duration).
 */

import fixWebmDuration from 'fix-webm-duration';

/** Saves a Blob as a file through a temporary link. */
export function downloadBlob(blob: Blob, filename: string): void {
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = filename;
  a.rel = 'noopener';
  a.style.display = 'none';
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/** A file name from a title: letters, digits and dashes only. */
export function safeFileName(title: string, ext: string, fallback = 'evomotion'): string {
  const base = title
    .normalize('NFKD')
    .replace(/[^\w\s-]/g, '')
    .trim()
    .replace(/[\s_]+/g, '-')
    .replace(/-+/g, '-')
    .slice(0, 60)
    .toLowerCase();
  return `${base || fallback}.${ext}`;
}

/** The canvas' current frame as a PNG Blob. */
export function canvasPng(canvas: HTMLCanvasElement): Promise<Blob> {
  return new Promise((resolve, reject) => {
    try {
      canvas.toBlob((blob) => (blob ? resolve(blob) : reject(new Error('the canvas could not be encoded as PNG'))), 'image/png');
    } catch (error) {
      reject(error instanceof Error ? error : new Error(String(error)));
    }
  });
}

export async function exportPng(canvas: HTMLCanvasElement, title = 'evomotion-frame'): Promise<Blob> {
  const blob = await canvasPng(canvas);
  downloadBlob(blob, safeFileName(title, 'png'));
  return blob;
}

/** The first WebM type this browser can record, or null if it records none. */
export function webmMimeType(): string | null {
  const MR = (globalThis as { MediaRecorder?: typeof MediaRecorder }).MediaRecorder;
  if (!MR) return null;
  for (const type of ['video/webm;codecs=vp9', 'video/webm;codecs=vp8', 'video/webm']) {
    try {
      if (MR.isTypeSupported(type)) return type;
    } catch {
      /* try the next */
    }
  }
  return null;
}

export interface RecordOptions {
  /** Frames per second of the stream. */
  fps?: number;
  /** Video bit rate, bits per second. */
  bitsPerSecond?: number;
  /** Stops recording when this signal aborts (the part so far is kept). */
  signal?: AbortSignal;
}

export class RecordingError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'RecordingError';
  }
}

/**
 * Records `canvas` while `play` runs (it should draw the replay into the canvas and
 * resolve when the replay ends), and returns the WebM video.
 */
export async function recordWebm(canvas: HTMLCanvasElement, play: () => Promise<void>, options: RecordOptions = {}): Promise<Blob> {
  const type = webmMimeType();
  if (!type) throw new RecordingError('This browser cannot record WebM video (no MediaRecorder with WebM support).');
  if (typeof canvas.captureStream !== 'function') throw new RecordingError('This browser cannot capture a canvas as video.');
  const stream = canvas.captureStream(options.fps ?? 30);
  const recorder = new MediaRecorder(stream, { mimeType: type, videoBitsPerSecond: options.bitsPerSecond ?? 4_000_000 });
  const chunks: Blob[] = [];
  recorder.addEventListener('dataavailable', (e) => {
    if (e.data.size > 0) chunks.push(e.data);
  });
  const stopped = new Promise<void>((resolve) => recorder.addEventListener('stop', () => resolve(), { once: true }));
  const failed = new Promise<never>((_, reject) =>
    recorder.addEventListener(
      'error',
      (e) => reject(new RecordingError(`recording failed: ${String((e as ErrorEvent).message ?? 'unknown error')}`)),
      { once: true },
    ),
  );
  recorder.start(250);
  const started = performance.now();
  try {
    const aborted = new Promise<void>((resolve) => options.signal?.addEventListener('abort', () => resolve(), { once: true }));
    await Promise.race([play(), aborted, failed]);
  } finally {
    if (recorder.state !== 'inactive') recorder.stop();
    stream.getTracks().forEach((t) => {
      t.stop();
    });
  }
  await Promise.race([stopped, failed]);
  const durationMs = performance.now() - started;
  const blob = new Blob(chunks, { type: type.split(';')[0] });
  if (blob.size === 0) throw new RecordingError('The recording is empty (nothing was drawn while recording).');
  // MediaRecorder streams its WebM without a duration, so players cannot seek or show the
  // length until they have read it all; write the duration into the file's header.
  return fixWebmDuration(blob, durationMs, { logger: false });
}

export async function exportWebm(
  canvas: HTMLCanvasElement,
  play: () => Promise<void>,
  title = 'evomotion-replay',
  options: RecordOptions = {},
): Promise<Blob> {
  const blob = await recordWebm(canvas, play, options);
  downloadBlob(blob, safeFileName(title, 'webm'));
  return blob;
}
