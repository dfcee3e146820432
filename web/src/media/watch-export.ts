/**
 * The Watch view's export buttons: the current frame as PNG, the whole replay as a WebM
 * video (played once at 1×, then the replay settings are put back), the replay as an
 * animated GIF (each frame's time drawn on the same canvas and read back), and the motion for
 * animators (BVH, glTF, Lottie, sprite sheet, strobe picture: web/src/export/).
 */
import { noticeAction, type Action, type AppState } from '../app/state';
import { h } from '../editor/dom';
import { mountExportForm } from '../export/panel';
import { downloadBlob, exportPng, exportWebm, RecordingError, safeFileName } from './export';
import { encodeGif } from './gif';

export interface WatchExportDeps {
  getState(): AppState;
  dispatch(action: Action): void;
}

export interface WatchExport {
  /** Call on every state change: ends a recording when the replay has played through. */
  render(state: AppState): void;
}

/** Adds the buttons to the Watch view's transport bar; null when the page has none. */
export function mountWatchExport(deps: WatchExportDeps): WatchExport | null {
  const { getState, dispatch } = deps;
  const notice = (level: 'info' | 'error', text: string): void => dispatch(noticeAction(level, text));
  const transport = document.querySelector('#watch .transport');
  const canvas = document.getElementById('watch-canvas') as HTMLCanvasElement | null;
  if (!transport || !canvas) return null;
  let recording: { resolve: () => void; started: boolean } | null = null;
  const title = (): string => getState().watch.source?.label ?? 'evomotion';
  const png = h('button', {
    class: 'btn small',
    type: 'button',
    text: 'PNG',
    title: 'Save the current frame as a PNG image',
    'data-action': 'export-png',
    onclick: () => void exportPng(canvas, title()).catch((e: unknown) => notice('error', `The frame could not be saved: ${String(e)}`)),
  });
  const webm = h('button', {
    class: 'btn small',
    type: 'button',
    text: 'WebM',
    title: 'Record the whole replay as a WebM video (plays it once at 1×)',
    'data-action': 'export-webm',
    onclick: () => void record(),
  });
  const gif = h('button', {
    class: 'btn small',
    type: 'button',
    text: 'GIF',
    title: 'Save the whole replay as an animated GIF (for places where video does not play)',
    'data-action': 'export-gif',
    onclick: () => void makeGif(),
  });
  transport.append(h('span', { class: 'em-media', role: 'group', 'aria-label': 'Export' }, png, webm, gif));
  const form = mountExportForm(
    () => {
      const w = getState().watch;
      return w.trace && w.source ? { trace: w.trace, figure: w.source.config.figure, title: title() } : null;
    },
    { idPrefix: 'watch-export' },
  );
  form.element.id = 'watch-motion-export';
  transport.after(
    h(
      'details',
      { class: 'export-box', id: 'watch-export-box' },
      h('summary', { text: 'Export the motion for animation tools: BVH, glTF, Lottie, sprite sheet, strobe picture' }),
      form.element,
    ),
  );
  let shown: unknown = null;

  async function record(): Promise<void> {
    const w = getState().watch;
    if (!w.trace || recording) return;
    const { loop, speed } = w;
    webm.disabled = true;
    webm.textContent = 'Recording…';
    try {
      await exportWebm(
        canvas!,
        () =>
          new Promise<void>((resolve) => {
            const rec = { resolve, started: false };
            recording = rec;
            dispatch({ type: 'watch-loop', loop: false });
            dispatch({ type: 'watch-speed', speed: 1 });
            dispatch({ type: 'watch-pause' });
            dispatch({ type: 'watch-seek', time: 0 });
            rec.started = true;
            dispatch({ type: 'watch-play' });
          }),
        w.source?.label ?? 'evomotion-replay',
      );
      notice('info', 'The replay was saved as a WebM video.');
    } catch (error) {
      notice('error', error instanceof RecordingError ? error.message : `The video could not be recorded: ${String(error)}`);
    } finally {
      recording = null;
      dispatch({ type: 'watch-loop', loop });
      dispatch({ type: 'watch-speed', speed });
      webm.disabled = false;
      webm.textContent = 'WebM';
    }
  }

  async function makeGif(): Promise<void> {
    const w = getState().watch;
    if (!w.trace || recording) return;
    const { time, playing } = w;
    const busy = { resolve: () => {}, started: false };
    recording = busy;
    gif.disabled = true;
    gif.textContent = 'Making GIF…';
    try {
      dispatch({ type: 'watch-pause' });
      const bytes = await encodeGif(canvas!, w.trace.duration, (t) => dispatch({ type: 'watch-seek', time: t }));
      downloadBlob(new Blob([bytes as Uint8Array<ArrayBuffer>], { type: 'image/gif' }), safeFileName(title(), 'gif'));
      notice('info', 'The replay was saved as an animated GIF.');
    } catch (error) {
      notice('error', `The GIF could not be made: ${String(error)}`);
    } finally {
      recording = null;
      dispatch({ type: 'watch-seek', time });
      if (playing) dispatch({ type: 'watch-play' });
      gif.disabled = false;
      gif.textContent = 'GIF';
    }
  }

  return {
    render(state) {
      // The replay played through once (it stops at the end with loop off): the video is done.
      if (recording?.started && !state.watch.playing) recording.resolve();
      if (!recording) for (const b of [png, webm, gif]) b.disabled = !state.watch.trace;
      if (state.watch.trace !== shown) {
        shown = state.watch.trace;
        form.update();
      }
    },
  };
}
