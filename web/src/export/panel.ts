/**
 * The export form that Watch and the Gallery show: format, frame rate (or the strobe's
 * interval), time range and an Export button; a bad choice is named in the form's status
 * line, and the files are downloaded.
 */
import { h } from '../editor/dom';
import { downloadBlob, safeFileName } from '../media/export';
import type { Trace } from '../render/trace';
import { checkExport, EXPORT_FORMATS, type ExportFormat, type ExportRequest, exportMotion, type Rasterizer } from './index';
import type { FigureSpec } from './motion';

export interface ExportSubject {
  trace: Trace;
  figure: FigureSpec;
  /** For file names. */
  title: string;
}

export interface ExportForm {
  readonly element: HTMLElement;
  /** Call when the subject changes: resets the range to the whole motion and enables the form. */
  update(): void;
  /** The form's request now (its numbers as typed). */
  request(): ExportRequest;
}

let formCount = 0;

/** `subject()` is what to export now, or null (the form is disabled). */
export function mountExportForm(subject: () => ExportSubject | null, opts: { idPrefix: string; compact?: boolean }): ExportForm {
  const id = `${opts.idPrefix}-${++formCount}`;
  const format = h(
    'select',
    { id: `${id}-format`, 'data-field': 'format' },
    ...Object.entries(EXPORT_FORMATS).map(([value, f]) => h('option', { value, text: f.label, title: f.hint })),
  );
  const rate = h('input', { id: `${id}-rate`, type: 'number', min: '1', step: 'any', inputmode: 'decimal', 'data-field': 'rate' });
  const rateLabel = h('label', { for: `${id}-rate`, text: 'fps' });
  const from = h('input', { id: `${id}-from`, type: 'number', min: '0', step: '0.01', inputmode: 'decimal', 'data-field': 'from' });
  const to = h('input', { id: `${id}-to`, type: 'number', min: '0', step: '0.01', inputmode: 'decimal', 'data-field': 'to' });
  const button = h('button', { class: 'btn small primary', type: 'button', text: 'Export', 'data-action': 'export-motion' });
  const status = h('p', { class: 'export-status muted small', role: 'status', 'aria-live': 'polite', 'data-testid': 'export-status' });
  const hint = h('span', { class: 'muted small export-hint' });
  const element = h(
    'div',
    { class: `export-form${opts.compact ? ' compact' : ''}`, role: 'group', 'aria-label': 'Export the motion' },
    h('div', { class: 'export-field' }, h('label', { for: format.id, text: 'Format' }), format),
    h('div', { class: 'export-field' }, rateLabel, rate),
    h('div', { class: 'export-field' }, h('label', { for: from.id, text: 'from (s)' }), from),
    h('div', { class: 'export-field' }, h('label', { for: to.id, text: 'to (s)' }), to),
    button,
    hint,
    status,
  );

  const say = (text: string, bad = false): void => {
    status.textContent = text;
    status.dataset.state = bad ? 'bad' : 'ok';
  };
  const current = (): ExportFormat => format.value as ExportFormat;
  const showFormat = (): void => {
    const f = EXPORT_FORMATS[current()];
    rateLabel.textContent = f.rate === 'fps' ? 'fps' : 'every (ms)';
    rate.value = String(f.defaultRate);
    hint.textContent = f.hint;
  };
  format.addEventListener('change', () => {
    showFormat();
    say('');
  });
  const request = (): ExportRequest => ({
    format: current(),
    rate: rate.value.trim() === '' ? Number.NaN : Number(rate.value),
    from: from.value.trim() === '' ? Number.NaN : Number(from.value),
    to: to.value.trim() === '' ? Number.NaN : Number(to.value),
  });

  let busy = false;
  button.addEventListener('click', () => void run());
  async function run(): Promise<void> {
    const s = subject();
    if (!s || busy) return;
    const r = request();
    const problem = checkExport(s.trace, s.figure, r);
    if (problem) {
      say(problem, true);
      return;
    }
    busy = true;
    button.disabled = true;
    say('Exporting…');
    try {
      const base = safeFileName(s.title, 'x').replace(/\.x$/, '');
      const files = await exportMotion(s.trace, s.figure, r, base, rasterizeInBrowser);
      for (const f of files) downloadBlob(new Blob([f.data as BlobPart], { type: f.mime }), f.name);
      say(`Saved ${files.map((f) => f.name).join(' and ')}.`);
    } catch (error) {
      say(
        error instanceof RangeError ? error.message : `The export failed: ${error instanceof Error ? error.message : String(error)}`,
        true,
      );
    } finally {
      busy = false;
      button.disabled = !subject();
    }
  }

  showFormat();
  const api: ExportForm = {
    element,
    update() {
      const s = subject();
      for (const el of [format, rate, from, to, button]) el.disabled = !s || (el === button && busy);
      from.value = '0';
      to.value = s ? s.trace.duration.toFixed(2) : '';
      if (s) {
        from.max = to.max = String(s.trace.duration);
      }
      say('');
    },
    request,
  };
  api.update();
  return api;
}

/** SVG → PNG through an image and a canvas. */
export const rasterizeInBrowser: Rasterizer = async (svg, width, height) => {
  const url = URL.createObjectURL(new Blob([svg], { type: 'image/svg+xml' }));
  try {
    const img = new Image(width, height);
    await new Promise<void>((resolve, reject) => {
      img.onload = () => resolve();
      img.onerror = () => reject(new Error('the picture could not be drawn'));
      img.src = url;
    });
    const canvas = document.createElement('canvas');
    canvas.width = width;
    canvas.height = height;
    const ctx = canvas.getContext('2d');
    if (!ctx) throw new Error('this browser gives no 2D canvas');
    ctx.drawImage(img, 0, 0, width, height);
    const blob = await new Promise<Blob>((resolve, reject) =>
      canvas.toBlob((b) => (b ? resolve(b) : reject(new Error('the canvas could not be encoded as PNG'))), 'image/png'),
    );
    return new Uint8Array(await blob.arrayBuffer());
  } finally {
    URL.revokeObjectURL(url);
  }
};
