/**
 * The rod editor in the page: builds the toolbar, canvas and side panel, turns DOM events
 * into actions for the reducer (state.ts), and shows the state it gets back (draw.ts for
 * the canvas, form.ts for the side panel). The host hears about every edit through `onChange`.
 */
import '../editor.css';
import { type Figure, LIMITS } from '../../config/schema';
import { fitCanvas } from '../../render/figure';
import type { FigureCheck, ValidateFigure } from '../check';
import { h } from '../dom';
import { canRedo, canUndo } from '../history';
import { commandFor } from '../keys';
import type { Point } from '../model';
import { wheelEventFactor } from '../view';
import { drawInteractive, drawStatic, marksOf, type StaticScene, staticLayerStale, staticScene } from './draw';
import { markRefusals, renderCheck, renderSelection } from './form';
import {
  cursorFor,
  type EditorAction,
  type EditorEnv,
  type EditorState,
  initialState,
  reduce,
  type SavedHistory,
  savedHistory,
  type Selection,
  screenOf,
  shownDoc,
  type Tool,
} from './state';

/** The controller's genome layout for a figure (from the core's `layout_json`). */
export interface LayoutInfo {
  genomeLen: number;
  joints: number;
  senses: number;
  rules: number;
  /** Anything that identifies the layout (e.g. the core's layout JSON); by default the counts. */
  signature?: string;
}

export interface RodEditorOptions {
  figure: Figure;
  /** After every edit (and undo/redo), with the check's verdict. Use the figure only when `check.ok`. */
  onChange(figure: Figure, check: FigureCheck): void;
  /** The core's `validate_figure`; without it the editor checks the tree structure itself. */
  validate?: ValidateFigure;
  /** The controller layout for a valid figure; the editor says when it changes. */
  layout?(figure: Figure): LayoutInfo | null;
  /** After every change of the drawing or its undo history (edits, undo, redo, another figure). */
  onHistory?(): void;
}

export interface RodEditor {
  readonly element: HTMLElement;
  getFigure(): Figure;
  check(): FigureCheck;
  /** Shows another figure (undo history starts afresh); does not call onChange. */
  setFigure(figure: Figure): void;
  setTool(tool: Tool): void;
  /** The drawing and its undo history as they are saved across reloads. */
  savedHistory(): SavedHistory;
  /** Shows a saved drawing with its undo history (checked afresh); does not call onChange. */
  restoreHistory(history: SavedHistory): void;
  undo(): void;
  redo(): void;
  /** Redraws (call when the editor becomes visible or its container was resized). */
  refresh(): void;
  /** Canvas position (CSS pixels from the canvas' top left) of a node, for tests and tours. */
  nodeScreen(index: number): Point | null;
  /** Canvas position of a world point (metres). */
  worldToCanvas(p: Point): Point;
  destroy(): void;
}

const VIEW_HELP = ' Wheel or pinch to zoom, drag the background to pan (+, −, arrows, 0 to fit).';

const TOOL_HELP: Record<Tool, string> = {
  move: 'Drag a node to move it; click a rod or node to edit it.',
  add: 'Drag from a node to an empty spot to add a rod there, or onto another node to join the two.',
  delete: 'Click a rod or a node to delete it (a node takes its rods with it).',
};

const TOOL_NAMES: Record<Tool, string> = { move: 'Move', add: 'Add rod', delete: 'Delete' };

const layoutSignature = (l: LayoutInfo): string => l.signature ?? `${l.genomeLen}/${l.joints}/${l.senses}/${l.rules}`;

export function mountRodEditor(container: HTMLElement, opts: RodEditorOptions): RodEditor {
  const env: EditorEnv = { validate: opts.validate };
  let state: EditorState = initialState(opts.figure, env);
  let lastLayout: LayoutInfo | null = null;
  let destroyed = false;

  // ----- DOM -----
  const toolButtons = (['move', 'add', 'delete'] as const).map((tool) =>
    h('button', {
      class: 'em-btn em-tool',
      type: 'button',
      'data-tool': tool,
      text: TOOL_NAMES[tool],
      title: TOOL_HELP[tool],
      onclick: () => dispatch({ type: 'setTool', tool }),
    }),
  );
  const button = (text: string, action: string, onclick: () => void, title?: string): HTMLButtonElement =>
    h('button', { class: 'em-btn', type: 'button', text, title, 'data-action': action, onclick });
  const undoBtn = button('Undo', 'undo', () => dispatch({ type: 'undo' }), 'Undo (Ctrl+Z)');
  const redoBtn = button('Redo', 'redo', () => dispatch({ type: 'redo' }), 'Redo (Ctrl+Shift+Z)');
  const newBtn = button('New figure', 'new', () => dispatch({ type: 'newFigure' }), 'Start again from a single rod');
  const fitBtn = button('Fit view', 'fit', () => dispatch({ type: 'fit' }));
  const nameInput = h('input', {
    class: 'em-input em-name',
    type: 'text',
    maxlength: String(LIMITS.maxNameLength),
    'aria-label': 'Figure name',
    placeholder: 'Figure name',
  });
  nameInput.addEventListener('change', () => dispatch({ type: 'rename', name: nameInput.value }));

  const canvas = h('canvas', {
    class: 'em-canvas',
    tabindex: '0',
    'aria-label': 'Rod editor: the figure in its initial pose',
    'data-testid': 'rod-canvas',
  });
  const canvasWrap = h('div', { class: 'em-canvas-wrap' }, canvas);
  const help = h('p', { class: 'em-help em-muted' });
  const props = h('section', { class: 'em-props', 'aria-label': 'Selection' });
  const problems = h('ul', { class: 'em-problems', 'aria-label': 'Problems with the figure', 'data-testid': 'figure-problems' });
  const verdict = h('p', { class: 'em-verdict', role: 'status', 'data-testid': 'figure-verdict' });
  const layoutLine = h('p', { class: 'em-layout em-muted', 'data-testid': 'layout-note' });
  const layoutChange = h('p', { class: 'em-layout-change', role: 'status', 'data-testid': 'layout-change', hidden: true });

  const root = h(
    'div',
    { class: 'em-editor', 'data-testid': 'rod-editor' },
    h(
      'div',
      { class: 'em-toolbar', role: 'toolbar', 'aria-label': 'Rod editor tools' },
      h('div', { class: 'em-group' }, ...toolButtons),
      h('div', { class: 'em-group' }, undoBtn, redoBtn),
      h('div', { class: 'em-group' }, newBtn, fitBtn),
      nameInput,
    ),
    h(
      'div',
      { class: 'em-body' },
      h('div', { class: 'em-stage' }, canvasWrap, help),
      h(
        'aside',
        { class: 'em-side' },
        props,
        h('section', { class: 'em-check' }, h('h3', { text: 'Check' }), verdict, problems),
        h('section', { class: 'em-controller' }, h('h3', { text: 'Controller' }), layoutLine, layoutChange),
      ),
    ),
  );
  container.append(root);
  const ctx = canvas.getContext('2d');
  // The static layer's cache, and the scene it holds.
  const layer = document.createElement('canvas');
  const layerCtx = layer.getContext('2d');
  let cached: StaticScene | null = null;

  // ----- state -----
  /** The canvas' size as laid out now (and its backing store matched to it). */
  const measured = (): EditorAction => {
    const pixelRatio = globalThis.devicePixelRatio || 1;
    return { type: 'resize', ...fitCanvas(canvas, pixelRatio), pixelRatio };
  };

  function dispatch(...actions: EditorAction[]): void {
    if (destroyed) return;
    const prev = state;
    for (const action of [measured(), ...actions]) state = reduce(state, action, env);
    if (state === prev) return;
    if (state.history.present !== prev.history.present && !actions.some((a) => a.type === 'load' || a.type === 'restore')) {
      showLayout(true);
      opts.onChange(structuredClone(state.history.present.figure), state.history.present.check);
    }
    render(prev);
    if (state.history !== prev.history) opts.onHistory?.();
  }

  function showLayout(announce: boolean): void {
    const { figure, check } = state.history.present;
    if (!opts.layout) {
      layoutLine.textContent = `${figure.rods.length - 1} joint angles; the controller's genome follows the figure.`;
      return;
    }
    if (!check.ok) {
      layoutLine.textContent = 'Fix the figure to see its controller layout.';
      return;
    }
    let info: LayoutInfo | null = null;
    try {
      info = opts.layout(figure);
    } catch {
      info = null;
    }
    if (!info) {
      layoutLine.textContent = 'The controller layout is not available.';
      return;
    }
    layoutLine.textContent = `${info.rules} rules × ${info.genomeLen / info.rules} genes = ${info.genomeLen} genes (${info.joints} joint angles, ${info.senses} senses).`;
    if (announce && lastLayout && layoutSignature(info) !== layoutSignature(lastLayout)) {
      layoutChange.textContent =
        info.genomeLen !== lastLayout.genomeLen
          ? `The figure changed, so the controller's genome layout was rebuilt: ${lastLayout.genomeLen} → ${info.genomeLen} genes. Controllers evolved for the old figure no longer fit.`
          : `The figure changed, so the controller's genome layout was rebuilt (still ${info.genomeLen} genes, new joint limits). Controllers evolved for the old figure may behave differently.`;
      layoutChange.hidden = false;
    }
    lastLayout = info;
  }

  // ----- showing the state -----
  /** Shows `state`; `prev` (what is shown now) spares rebuilding the parts that did not change. */
  function render(prev: EditorState | null): void {
    const { doc, check } = state.history.present;
    for (const b of toolButtons) b.setAttribute('aria-pressed', String(b.dataset.tool === state.tool));
    undoBtn.disabled = !canUndo(state.history);
    redoBtn.disabled = !canRedo(state.history);
    if (document.activeElement !== nameInput) nameInput.value = doc.name;
    help.textContent = TOOL_HELP[state.tool] + VIEW_HELP;
    root.dataset.activeTool = state.tool;
    root.dataset.valid = String(check.ok);
    const errorsCleared = Object.keys(state.fieldErrors).length === 0;
    if (
      !prev ||
      prev.history.present !== state.history.present ||
      prev.selection !== state.selection ||
      (prev.fieldErrors !== state.fieldErrors && errorsCleared)
    ) {
      renderSelection(props, state, dispatch);
    } else if (prev.fieldErrors !== state.fieldErrors) {
      // A refused value: mark its field and leave the rest of the form (and the focus) alone.
      markRefusals(props, state, false);
    }
    if (!prev || prev.history.present.check !== check || prev.notice !== state.notice) renderCheck(verdict, problems, state, pick);
    paint();
    const shown = shownDoc(state);
    canvas.dataset.rods = String(shown.rods.length);
    canvas.dataset.nodes = String(shown.nodes.length);
    canvas.dataset.valid = String(check.ok);
    canvas.style.cursor = cursorFor(state);
  }

  function paint(): void {
    if (!ctx || !layerCtx) return;
    const scene = staticScene(state);
    const dpr = scene.view.pixelRatio;
    if (staticLayerStale(cached, scene)) {
      if (layer.width !== canvas.width || layer.height !== canvas.height) {
        layer.width = canvas.width;
        layer.height = canvas.height;
      }
      layerCtx.setTransform(dpr, 0, 0, dpr, 0, 0);
      drawStatic(layerCtx, scene);
      cached = scene;
    }
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(layer, 0, 0);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    drawInteractive(ctx, scene, marksOf(state));
  }

  /** A listed problem was clicked: select what it is about, and keep the keyboard (undo, delete) in the editor. */
  function pick(target: Selection): void {
    dispatch({ type: 'select', target });
    canvas.focus({ preventScroll: true });
  }

  // ----- pointer and keys -----
  const pointerAt = (ev: MouseEvent): Point => {
    const rect = canvas.getBoundingClientRect();
    return { x: ev.clientX - rect.left, y: ev.clientY - rect.top };
  };
  canvas.addEventListener('pointerdown', (ev) => {
    // A second finger makes a pinch, which neither focuses nor starts a pan.
    const pinch = !(ev.pointerId in state.pointers) && Object.keys(state.pointers).length === 1;
    if (!pinch && ev.button === 1) ev.preventDefault();
    if (!pinch && ev.button === 0) canvas.focus();
    const before = state.drag;
    dispatch({ type: 'pointerDown', id: ev.pointerId, at: pointerAt(ev), button: ev.button });
    if (state.drag && state.drag !== before) canvas.setPointerCapture?.(ev.pointerId);
  });
  canvas.addEventListener('pointermove', (ev) => dispatch({ type: 'pointerMove', id: ev.pointerId, at: pointerAt(ev) }));
  canvas.addEventListener('pointerup', (ev) => {
    const dragging = state.drag !== null;
    dispatch({ type: 'pointerUp', id: ev.pointerId });
    if (dragging) canvas.releasePointerCapture?.(ev.pointerId);
  });
  canvas.addEventListener('pointercancel', (ev) => {
    dispatch({ type: 'pointerCancel', id: ev.pointerId });
    canvas.releasePointerCapture?.(ev.pointerId);
  });
  canvas.addEventListener(
    'wheel',
    (ev) => {
      ev.preventDefault();
      dispatch({ type: 'zoom', at: pointerAt(ev), factor: wheelEventFactor(ev) });
    },
    { passive: false },
  );
  canvas.addEventListener('pointerleave', () => dispatch({ type: 'pointerLeave' }));

  root.addEventListener('keydown', (ev) => {
    const target = ev.target as HTMLElement | null;
    if (target && (target.tagName === 'INPUT' || target.tagName === 'SELECT' || target.tagName === 'TEXTAREA')) return;
    const command = commandFor(ev);
    if (!command) return;
    // The view keys only on the canvas: elsewhere the arrows and + − keep their usual meaning.
    if (command.kind === 'view' && target !== canvas) return;
    if (command.kind === 'delete' && !state.selection) return;
    if (command.kind !== 'cancel') ev.preventDefault();
    dispatch({ type: 'command', command });
  });

  // A new size fits the view again (measured with every dispatch).
  const resize = typeof ResizeObserver === 'function' ? new ResizeObserver(() => dispatch()) : null;
  resize?.observe(canvasWrap);

  const api: RodEditor = {
    element: root,
    getFigure: () => structuredClone(state.history.present.figure),
    check: () => state.history.present.check,
    setFigure(next) {
      dispatch({ type: 'load', figure: next });
      layoutChange.hidden = true;
      lastLayout = null;
      showLayout(false);
    },
    setTool: (tool) => dispatch({ type: 'setTool', tool }),
    savedHistory: () => savedHistory(state),
    restoreHistory(history) {
      dispatch({ type: 'restore', history });
      layoutChange.hidden = true;
      lastLayout = null;
      showLayout(false);
    },
    undo: () => dispatch({ type: 'undo' }),
    redo: () => dispatch({ type: 'redo' }),
    refresh: () => dispatch({ type: 'fit' }),
    nodeScreen(i) {
      const p = shownDoc(state).nodes[i];
      return p ? screenOf(state.view.camera, p) : null;
    },
    worldToCanvas: (p) => screenOf(state.view.camera, p),
    destroy() {
      destroyed = true;
      resize?.disconnect();
      root.remove();
    },
  };

  // First look: the given figure's exact numbers, its check and its layout, fitted to the canvas.
  state = reduce(reduce(state, measured(), env), { type: 'fit' }, env);
  showLayout(false);
  render(null);
  return api;
}
