/** Failures explained in plain words: what failed, and what to try. */
import type { FailureInfo, FailureStage } from '../workers/protocol';

export interface UserMessage {
  title: string;
  /** The technical detail (the error text), shown smaller. */
  detail: string;
  /** Things to try, most likely first. */
  hints: string[];
}

const SELF_HOST = 'If you host EvoMotion yourself, rebuild with `npm run build` and upload the whole dist/ folder, including dist/assets/.';

const TEXT: Record<FailureStage, { title: string; hints: string[] }> = {
  worker: {
    title: 'The background workers could not be started.',
    hints: [
      'Reload the page.',
      'Use a current browser that supports module Web Workers (Chrome or Edge 80+, Firefox 114+, Safari 15+).',
      SELF_HOST,
    ],
  },
  'wasm-fetch': {
    title: 'The physics core (a WebAssembly file) could not be downloaded.',
    hints: ['Check your network connection and reload the page.', 'Make sure no browser extension or proxy blocks .wasm files.', SELF_HOST],
  },
  'wasm-compile': {
    title: 'The physics core (WebAssembly) was downloaded but could not be started.',
    hints: [
      'Use a browser with WebAssembly enabled (any current Chrome, Edge, Firefox or Safari).',
      'Reload the page, bypassing the cache (Ctrl+Shift+R), in case an old copy of the file was used.',
      SELF_HOST,
    ],
  },
  config: {
    title: 'The physics core rejected the figure configuration.',
    hints: ['Go back to a preset figure and problem.', 'If the configuration came from a shared link, ask for a new link.'],
  },
  timeout: {
    title: 'The background workers did not answer in time.',
    hints: ['Close other heavy tabs or programs and reload the page.'],
  },
  request: {
    title: 'A computation in the physics core failed.',
    hints: ['Reload the page. If it happens again, please report it with the detail below.'],
  },
};

export function describeFailure(failure: FailureInfo): UserMessage {
  const text = TEXT[failure.stage] ?? TEXT.request;
  return { title: text.title, detail: failure.message, hints: [...text.hints] };
}

/** Checks what the app needs before any worker is started; null when all is there. */
export function missingBrowserFeature(g: { Worker?: unknown; WebAssembly?: unknown }): FailureInfo | null {
  if (typeof g.Worker !== 'function') {
    return { stage: 'worker', message: 'this browser has no Web Workers' };
  }
  if (typeof g.WebAssembly !== 'object' || g.WebAssembly === null) {
    return { stage: 'wasm-compile', message: 'this browser does not support WebAssembly' };
  }
  return null;
}
