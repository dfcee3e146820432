/**
 * The rod-structure editor on a canvas: add a rod from a node, drag nodes, delete rods
 * and nodes, set length, mass and joint limits, mark nodes that must not touch the
 * ground, pick the reference rod; undo and redo; live validation that points at the
 * offending rod or node. The drawn pose is the figure's initial pose.
 *
 *     const ed = mountRodEditor(el, {
 *       figure,                                   // the core's figure JSON (parsed)
 *       onChange: (figure, check) => …,           // after every edit
 *       validate: (json) => core.validate_figure(json),
 *       layout: (figure) => ({ genomeLen, joints, senses, rules }),   // optional
 *     });
 */
import './editor.css';
import { LIMITS, type Figure } from '../config/schema';
import { fitCamera, toScreen, toWorld, type Camera } from '../render/camera';
import { drawBackdrop, fitCanvas } from '../render/figure';
import { checkFigure, offenders, type FigureCheck, type ValidateFigure } from './check';
import { DEG, h, readNumber, short, toDegrees } from './dom';
import { History } from './history';
import { commandFor } from './keys';
import { applyView, pinch, wheelFactor, zoomAt } from './view';
import { hitTest, type Hit } from './hit';
import {
  addRod,
  centreOfMass,
  deleteNode,
  deleteRod,
  docToFigure,
  figureToDoc,
  jointAngles,
  MIN_ROD_LENGTH,
  moveNode,
  newDoc,
  placeStanding,
  rename,
  setLength,
  setReference,
  setRod,
  toggleNoTouch,
  type EditorDoc,
  type Point,
} from './model';

/** The core's accepted rod lengths (m) and masses (kg). */
const LENGTH = LIMITS.rodLength;
const MASS = LIMITS.rodMass;

export type { FigureCheck } from './check';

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
}

export type Tool = 'move' | 'add' | 'delete';

export interface RodEditor {
  readonly element: HTMLElement;
  getFigure(): Figure;
  check(): FigureCheck;
  /** Shows another figure (undo history starts afresh); does not call onChange. */
  setFigure(figure: Figure): void;
  setTool(tool: Tool): void;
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

const COLORS = {
  rod: '#38bdf8',
  rodOutline: '#0c4a6e',
  reference: '#a78bfa',
  bad: '#f87171',
  selected: '#f8fafc',
  node: '#f8fafc',
  nodeOutline: '#0f1522',
  noTouch: '#f472b6',
  preview: '#fbbf24',
  label: 'rgba(203, 213, 225, 0.8)',
  com: '#f97316',
};

const VIEW_HELP = ' Wheel or pinch to zoom, drag the background to pan (+, −, arrows, 0 to fit).';

const TOOL_HELP: Record<Tool, string> = {
  move: 'Drag a node to move it; click a rod or node to edit it.',
  add: 'Drag from a node to an empty spot to add a rod there, or onto another node to join the two.',
  delete: 'Click a rod or a node to delete it (a node takes its rods with it).',
};

type Selection = { kind: 'rod' | 'node'; index: number } | null;

type Drag =
  | { kind: 'move'; node: number; start: Point; moved: boolean; before: Snapshot }
  | { kind: 'add'; from: number; to: Point; over: number | null }
  | { kind: 'pan'; last: Point }
  | null;

/** One undo step: the drawing and the figure made from it (kept, so undo restores exact numbers). */
interface Snapshot {
  doc: EditorDoc;
  figure: Figure;
}

const sameDoc = (a: Snapshot, b: Snapshot): boolean => JSON.stringify(a.doc) === JSON.stringify(b.doc);

export function mountRodEditor(container: HTMLElement, opts: RodEditorOptions): RodEditor {
  const history = new History<Snapshot>({ figure: structuredClone(opts.figure), doc: figureToDoc(opts.figure) });
  /** The current drawing. */
  const cur = (): EditorDoc => history.value.doc;
  let figure: Figure = history.value.figure;
  let check: FigureCheck = { ok: true, errors: [] };
  let lastLayout: LayoutInfo | null = null;
  let layoutNote = '';
  let tool: Tool = 'move';
  let selection: Selection = null;
  let hover: Hit = null;
  let drag: Drag = null;
  let cam: Camera = { scale: 100, originX: 0, originY: 0 };
  let size = { width: 1, height: 1 };
  let destroyed = false;

  // ----- DOM -----
  const toolButtons = (['move', 'add', 'delete'] as const).map((t) =>
    h('button', {
      class: 'em-btn em-tool',
      type: 'button',
      'data-tool': t,
      text: t === 'move' ? 'Move' : t === 'add' ? 'Add rod' : 'Delete',
      title: TOOL_HELP[t],
      onclick: () => api.setTool(t),
    }),
  );
  const undoBtn = h('button', {
    class: 'em-btn',
    type: 'button',
    text: 'Undo',
    title: 'Undo (Ctrl+Z)',
    'data-action': 'undo',
    onclick: () => api.undo(),
  });
  const redoBtn = h('button', {
    class: 'em-btn',
    type: 'button',
    text: 'Redo',
    title: 'Redo (Ctrl+Shift+Z)',
    'data-action': 'redo',
    onclick: () => api.redo(),
  });
  const newBtn = h('button', {
    class: 'em-btn',
    type: 'button',
    text: 'New figure',
    title: 'Start again from a single rod',
    'data-action': 'new',
    onclick: () => {
      commit(placeStanding(newDoc('My figure')));
      selection = { kind: 'node', index: 1 };
      api.setTool('add');
      fit();
      render();
    },
  });
  const fitBtn = h('button', {
    class: 'em-btn',
    type: 'button',
    text: 'Fit view',
    'data-action': 'fit',
    onclick: () => {
      fit();
      draw();
    },
  });
  const nameInput = h('input', {
    class: 'em-input em-name',
    type: 'text',
    maxlength: String(LIMITS.maxNameLength),
    'aria-label': 'Figure name',
    placeholder: 'Figure name',
  });
  nameInput.addEventListener('change', () => commit(rename(cur(), nameInput.value.trim())));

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

  // ----- geometry -----
  const screenOf = (p: Point): Point => {
    const [x, y] = toScreen(cam, p.x, p.y);
    return { x, y };
  };
  const screenNodes = (doc: EditorDoc): Point[] => doc.nodes.map(screenOf);
  const pointerPos = (ev: MouseEvent): Point => {
    const rect = canvas.getBoundingClientRect();
    return { x: ev.clientX - rect.left, y: ev.clientY - rect.top };
  };
  const worldAt = (p: Point): Point => {
    const [x, y] = toWorld(cam, p.x, p.y);
    return { x, y };
  };

  function fit(): void {
    size = fitCanvas(canvas, globalThis.devicePixelRatio || 1);
    const doc = cur();
    const xs = doc.nodes.map((p) => p.x);
    const ys = doc.nodes.map((p) => p.y);
    const bounds = xs.length
      ? { minX: Math.min(...xs) - 0.6, maxX: Math.max(...xs) + 0.6, minY: Math.min(0, ...ys), maxY: Math.max(...ys) + 0.6 }
      : { minX: -1, maxX: 1, minY: 0, maxY: 1.5 };
    cam = fitCamera(bounds, size.width, size.height, { minSpan: 2.1, margin: 0.08, below: 0.25 });
  }

  // ----- state changes -----
  function commit(next: EditorDoc, recordFrom?: Snapshot): void {
    if (recordFrom) {
      // The drag already showed `next`; record it as one step from where it started.
      history.replace(recordFrom);
    }
    const before = history.value;
    history.push({ doc: next, figure: docToFigure(next, before.figure) }, sameDoc);
    if (history.value !== before) changed();
    render();
  }

  /** Re-derive check and layout after the document changed; tell the host. */
  function changed(): void {
    const doc = cur();
    figure = history.value.figure;
    check = checkFigure(doc, figure, opts.validate);
    if (selection && (selection.kind === 'rod' ? selection.index >= doc.rods.length : selection.index >= doc.nodes.length))
      selection = null;
    updateLayout(true);
    opts.onChange(structuredClone(figure), check);
  }

  function updateLayout(announce: boolean): void {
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
    const sig = (l: LayoutInfo): string => l.signature ?? `${l.genomeLen}/${l.joints}/${l.senses}/${l.rules}`;
    if (announce && lastLayout && sig(info) !== sig(lastLayout)) {
      layoutNote =
        info.genomeLen !== lastLayout.genomeLen
          ? `The figure changed, so the controller's genome layout was rebuilt: ${lastLayout.genomeLen} → ${info.genomeLen} genes. Controllers evolved for the old figure no longer fit.`
          : `The figure changed, so the controller's genome layout was rebuilt (still ${info.genomeLen} genes, new joint limits). Controllers evolved for the old figure may behave differently.`;
      layoutChange.textContent = layoutNote;
      layoutChange.hidden = false;
    }
    lastLayout = info;
  }

  // ----- drawing -----
  function draw(): void {
    if (!ctx || destroyed) return;
    const dpr = globalThis.devicePixelRatio || 1;
    size = fitCanvas(canvas, dpr);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    drawBackdrop(ctx, cam, size.width, size.height);
    const doc = cur();
    const pts = screenNodes(doc);
    const bad = offenders(check, doc.rods.length);
    const rodWidth = Math.max(4, Math.min(12, cam.scale * 0.045));
    const nodeR = Math.max(5, Math.min(10, cam.scale * 0.032));
    ctx.lineCap = 'round';

    // Rods: outline, then colour; selection and errors on top.
    doc.rods.forEach((r, i) => {
      const a = pts[r.a]!;
      const b = pts[r.b]!;
      const isSel = selection?.kind === 'rod' && selection.index === i;
      const isHover = hover?.kind === 'rod' && hover.index === i;
      if (isSel || isHover) {
        ctx.strokeStyle = isSel ? COLORS.selected : 'rgba(248, 250, 252, 0.35)';
        ctx.lineWidth = rodWidth + 8;
        line(a, b);
      }
      ctx.strokeStyle = COLORS.rodOutline;
      ctx.lineWidth = rodWidth + 3;
      line(a, b);
      ctx.strokeStyle = bad.rods.has(i) ? COLORS.bad : i === doc.reference ? COLORS.reference : COLORS.rod;
      ctx.lineWidth = rodWidth;
      line(a, b);
    });

    // Preview of a rod being added.
    if (drag?.kind === 'add') {
      const from = pts[drag.from]!;
      const to = drag.over !== null ? pts[drag.over]! : screenOf(drag.to);
      ctx.save();
      ctx.setLineDash([8, 6]);
      ctx.strokeStyle = COLORS.preview;
      ctx.lineWidth = rodWidth;
      line(from, to);
      ctx.restore();
      ctx.fillStyle = COLORS.preview;
      ctx.beginPath();
      ctx.arc(to.x, to.y, nodeR, 0, Math.PI * 2);
      ctx.fill();
    }

    // Nodes.
    doc.nodes.forEach((_, i) => {
      const p = pts[i]!;
      const isSel = selection?.kind === 'node' && selection.index === i;
      const isHover = hover?.kind === 'node' && hover.index === i;
      const noTouch = doc.noTouch.includes(i);
      if (isSel || isHover || bad.nodes.has(i)) {
        ctx.strokeStyle = bad.nodes.has(i) ? COLORS.bad : isSel ? COLORS.selected : 'rgba(248, 250, 252, 0.45)';
        ctx.lineWidth = 3;
        ctx.beginPath();
        ctx.arc(p.x, p.y, nodeR + 5, 0, Math.PI * 2);
        ctx.stroke();
      }
      ctx.fillStyle = noTouch ? COLORS.noTouch : COLORS.node;
      ctx.strokeStyle = COLORS.nodeOutline;
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.arc(p.x, p.y, nodeR, 0, Math.PI * 2);
      ctx.fill();
      ctx.stroke();
    });

    // Labels: rod numbers at midpoints, node numbers beside nodes.
    ctx.font = '11px ui-sans-serif, system-ui, sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    doc.rods.forEach((r, i) => {
      const a = pts[r.a]!;
      const b = pts[r.b]!;
      const mx = (a.x + b.x) / 2;
      const my = (a.y + b.y) / 2;
      const dx = b.y - a.y;
      const dy = a.x - b.x;
      const len = Math.hypot(dx, dy) || 1;
      const off = rodWidth / 2 + 13;
      label(
        `${i === doc.reference ? 'ref ' : ''}${i}`,
        mx + (dx / len) * off,
        my + (dy / len) * off,
        bad.rods.has(i) ? COLORS.bad : i === doc.reference ? COLORS.reference : COLORS.label,
      );
    });
    doc.nodes.forEach((p, i) => {
      const s = pts[i]!;
      const tag = doc.noTouch.includes(i) ? `n${i} ⊘` : `n${i}`;
      label(
        tag,
        s.x + nodeR + 10,
        s.y - nodeR - 4,
        bad.nodes.has(i) ? COLORS.bad : doc.noTouch.includes(i) ? COLORS.noTouch : 'rgba(148, 163, 184, 0.75)',
      );
      void p;
    });

    // Centre of mass (the figure is placed with it at x = 0).
    if (doc.rods.length) {
      const c = screenOf(centreOfMass(doc));
      ctx.strokeStyle = COLORS.com;
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.arc(c.x, c.y, 5, 0, Math.PI * 2);
      ctx.moveTo(c.x - 8, c.y);
      ctx.lineTo(c.x + 8, c.y);
      ctx.moveTo(c.x, c.y - 8);
      ctx.lineTo(c.x, c.y + 8);
      ctx.stroke();
    }
    canvas.dataset.rods = String(doc.rods.length);
    canvas.dataset.nodes = String(doc.nodes.length);
    canvas.dataset.valid = String(check.ok);
  }

  function line(a: Point, b: Point): void {
    if (!ctx) return;
    ctx.beginPath();
    ctx.moveTo(a.x, a.y);
    ctx.lineTo(b.x, b.y);
    ctx.stroke();
  }

  function label(text: string, x: number, y: number, color: string): void {
    if (!ctx) return;
    const w = ctx.measureText(text).width + 6;
    ctx.fillStyle = 'rgba(15, 21, 34, 0.7)';
    ctx.fillRect(x - w / 2, y - 7, w, 14);
    ctx.fillStyle = color;
    ctx.fillText(text, x, y);
  }

  // ----- side panel -----
  function field(
    labelText: string,
    value: string,
    onCommit: (v: number) => string | undefined,
    attrs: Record<string, string> = {},
    disabled = false,
  ): HTMLElement {
    // A refused value stays visible, marked as refused, next to what the figure keeps.
    const input = h('input', { class: 'em-input', type: 'number', value, disabled, 'aria-label': labelText, ...attrs });
    const err = h('span', { class: 'em-field-error', role: 'alert' });
    input.addEventListener('change', () => {
      const n = readNumber(input);
      if (n === null) {
        err.textContent = 'Enter a number.';
        input.setAttribute('aria-invalid', 'true');
        return;
      }
      const refused = onCommit(n);
      err.textContent = refused ? `Refused: ${refused} It stays ${value}.` : '';
      if (refused) input.setAttribute('aria-invalid', 'true');
      else input.removeAttribute('aria-invalid');
    });
    input.addEventListener('keydown', (ev) => ev.stopPropagation());
    return h('label', { class: 'em-field' }, h('span', { text: labelText }), input, err);
  }

  function renderProps(): void {
    const doc = cur();
    if (!selection) {
      props.replaceChildren(
        h('h3', { text: 'Figure' }),
        h('p', {
          class: 'em-muted',
          text: `${doc.rods.length} rods, ${doc.nodes.length} nodes; reference rod ${doc.reference}. Select a rod or a node to edit it.`,
        }),
        h('p', {
          class: 'em-muted em-small',
          text: 'At t = 0 the figure stands with its lowest node on the ground and its centre of mass (orange cross) at x = 0, as drawn.',
        }),
      );
      return;
    }
    if (selection.kind === 'rod') {
      const i = selection.index;
      const r = doc.rods[i]!;
      const fr = figure.rods[i];
      const isRef = i === doc.reference;
      const angle = jointAngles(doc)[i];
      const refBtn = h('button', {
        class: 'em-btn',
        type: 'button',
        text: isRef ? 'This is the reference rod' : 'Make reference rod',
        disabled: isRef,
        'data-action': 'make-reference',
        onclick: () => commit(setReference(cur(), i)),
      });
      props.replaceChildren(
        h('h3', {}, `Rod ${i}`, h('span', { class: 'em-muted', text: ` · nodes ${r.a}–${r.b}` })),
        field(
          'Length (m)',
          short(fr?.length ?? 0, 4),
          (v) => {
            if (!(v >= LENGTH.min && v <= LENGTH.max)) return showFieldError(`A rod is ${LENGTH.min}–${LENGTH.max} m long.`);
            commit(placeStanding(setLength(cur(), i, v)));
            return undefined;
          },
          { min: String(LENGTH.min), max: String(LENGTH.max), step: '0.05', 'data-field': 'length' },
        ),
        field(
          'Mass (kg)',
          short(r.mass, 4),
          (v) => {
            if (!(v >= MASS.min && v <= MASS.max)) return showFieldError(`A mass is ${MASS.min}–${MASS.max} kg.`);
            commit(setRod(cur(), i, { mass: v }));
            return undefined;
          },
          { min: String(MASS.min), max: String(MASS.max), step: '0.1', 'data-field': 'mass' },
        ),
        h('p', {
          class: 'em-muted em-small',
          text: isRef
            ? `Reference rod: its angle is absolute, ${toDegrees(fr?.angle ?? 0)}° from the +x axis; it has no joint.`
            : `Joint angle as drawn: ${angle === null || angle === undefined ? '—' : `${toDegrees(angle)}°`} relative to its parent rod.`,
        }),
        field(
          'Joint min (°)',
          toDegrees(r.min),
          (v) => {
            commit(setRod(cur(), i, { min: v / DEG }));
            return undefined;
          },
          { step: '5', 'data-field': 'min' },
          isRef,
        ),
        field(
          'Joint max (°)',
          toDegrees(r.max),
          (v) => {
            commit(setRod(cur(), i, { max: v / DEG }));
            return undefined;
          },
          { step: '5', 'data-field': 'max' },
          isRef,
        ),
        h(
          'div',
          { class: 'em-row' },
          refBtn,
          h('button', {
            class: 'em-btn em-danger',
            type: 'button',
            text: 'Delete rod',
            disabled: doc.rods.length <= 1,
            'data-action': 'delete-rod',
            onclick: () => removeSelection(),
          }),
        ),
      );
      return;
    }
    const k = selection.index;
    const p = doc.nodes[k]!;
    const noTouch = h('input', { type: 'checkbox', checked: doc.noTouch.includes(k), 'data-field': 'no-touch' });
    noTouch.addEventListener('change', () => commit(toggleNoTouch(cur(), k)));
    const rodsHere = doc.rods.map((r, i) => (r.a === k || r.b === k ? i : -1)).filter((i) => i >= 0);
    props.replaceChildren(
      h('h3', {}, `Node ${k}`, h('span', { class: 'em-muted', text: ` · rod${rodsHere.length === 1 ? '' : 's'} ${rodsHere.join(', ')}` })),
      h('label', { class: 'em-check-row' }, noTouch, ' Must not touch the ground'),
      h('p', {
        class: 'em-muted em-small',
        text: `At (${short(p.x, 3)}, ${short(p.y, 3)}) m. Must-not-touch nodes (a head) count for the fitness's no-touch penalty.`,
      }),
      h(
        'div',
        { class: 'em-row' },
        h('button', {
          class: 'em-btn',
          type: 'button',
          text: 'Add rod from here',
          'data-action': 'add-from-node',
          onclick: () => api.setTool('add'),
        }),
        h('button', {
          class: 'em-btn em-danger',
          type: 'button',
          text: 'Delete node',
          disabled: rodsHere.length >= doc.rods.length,
          'data-action': 'delete-node',
          onclick: () => removeSelection(),
        }),
      ),
    );
  }

  /** Shows why a value was refused in the verdict line; returns the message for the field. */
  function showFieldError(message: string): string {
    verdict.textContent = message;
    verdict.dataset.state = 'bad';
    return message;
  }

  function renderCheck(): void {
    const doc = cur();
    verdict.dataset.state = check.ok ? 'ok' : 'bad';
    verdict.textContent = check.ok
      ? `✓ A valid tree: ${doc.rods.length} rods, ${doc.nodes.length} nodes, ${doc.rods.length - 1} joints.`
      : `${check.errors.length} problem${check.errors.length === 1 ? '' : 's'} — the figure cannot be simulated until ${check.errors.length === 1 ? 'it is' : 'they are'} fixed.`;
    problems.replaceChildren(
      ...check.errors.map((e) => {
        const target: Selection = e.rod !== null ? { kind: 'rod', index: e.rod } : e.node !== null ? { kind: 'node', index: e.node } : null;
        const item = h('button', {
          class: 'em-problem',
          type: 'button',
          text: e.message,
          'data-kind': e.kind,
          'data-rod': e.rod === null ? undefined : String(e.rod),
          'data-node': e.node === null ? undefined : String(e.node),
          disabled: !target,
          onclick: () => {
            selection = target;
            render();
            // The list is rebuilt by render, taking the clicked button away: keep the
            // keyboard (undo, delete) in the editor rather than on the page body.
            canvas.focus({ preventScroll: true });
          },
        });
        return h('li', {}, item);
      }),
    );
  }

  function render(): void {
    const doc = cur();
    toolButtons.forEach((b) => {
      b.setAttribute('aria-pressed', String(b.dataset.tool === tool));
    });
    undoBtn.disabled = !history.canUndo;
    redoBtn.disabled = !history.canRedo;
    if (document.activeElement !== nameInput) nameInput.value = doc.name;
    help.textContent = TOOL_HELP[tool] + VIEW_HELP;
    root.dataset.activeTool = tool;
    root.dataset.valid = String(check.ok);
    renderProps();
    renderCheck();
    draw();
  }

  function removeSelection(): void {
    if (!selection) return;
    const doc = cur();
    const next = selection.kind === 'rod' ? deleteRod(doc, selection.index) : deleteNode(doc, selection.index);
    if (next === doc) {
      showFieldError('The last rod cannot be deleted; a figure needs at least one.');
      return;
    }
    selection = null;
    commit(placeStanding(next));
  }

  // ----- pointer and keys -----
  // Pointers on the canvas (for a two-finger pinch) and the pinch in progress.
  const pointers = new Map<number, Point>();
  const startPan = (ev: PointerEvent, p: Point): void => {
    drag = { kind: 'pan', last: p };
    canvas.setPointerCapture?.(ev.pointerId);
    canvas.style.cursor = 'grabbing';
  };
  canvas.addEventListener('pointerdown', (ev) => {
    const p = pointerPos(ev);
    pointers.set(ev.pointerId, p);
    if (pointers.size === 2) {
      // A second finger: the gesture is a pinch; a node drag in progress is undone.
      if (drag?.kind === 'move') history.replace(drag.before);
      drag = null;
      render();
      return;
    }
    if (ev.button === 1) {
      ev.preventDefault();
      startPan(ev, p);
      return;
    }
    if (ev.button !== 0) return;
    canvas.focus();
    const doc = cur();
    const hit = hitTest(p, screenNodes(doc), doc.rods);
    if (tool === 'delete') {
      if (hit) {
        selection = hit;
        removeSelection();
      }
      return;
    }
    if (tool === 'add') {
      const from = hit?.kind === 'node' ? hit.index : selection?.kind === 'node' && !hit ? selection.index : -1;
      if (from < 0) {
        if (hit) selection = hit;
        render();
        return;
      }
      drag = { kind: 'add', from, to: worldAt(p), over: null };
      selection = { kind: 'node', index: from };
      canvas.setPointerCapture?.(ev.pointerId);
      render();
      return;
    }
    selection = hit;
    if (hit?.kind === 'node') {
      drag = { kind: 'move', node: hit.index, start: p, moved: false, before: history.value };
      canvas.setPointerCapture?.(ev.pointerId);
    } else if (!hit) {
      startPan(ev, p);
    }
    render();
  });

  canvas.addEventListener('pointermove', (ev) => {
    const p = pointerPos(ev);
    const before = pointers.get(ev.pointerId);
    if (before) pointers.set(ev.pointerId, p);
    if (pointers.size === 2 && before) {
      const [other] = [...pointers].filter(([id]) => id !== ev.pointerId);
      if (other) {
        cam = pinch(cam, before, other[1], p, other[1]);
        draw();
      }
      return;
    }
    if (drag?.kind === 'pan') {
      cam = { ...cam, originX: cam.originX + p.x - drag.last.x, originY: cam.originY + p.y - drag.last.y };
      drag.last = p;
      draw();
      return;
    }
    const doc = cur();
    if (drag?.kind === 'move') {
      if (!drag.moved && Math.hypot(p.x - drag.start.x, p.y - drag.start.y) < 3) return;
      drag.moved = true;
      history.replace({ doc: moveNode(doc, drag.node, worldAt(p)), figure });
      draw();
      return;
    }
    if (drag?.kind === 'add') {
      const hit = hitTest(p, screenNodes(doc), doc.rods, 14, 0, drag.from);
      drag.to = worldAt(p);
      drag.over = hit?.kind === 'node' ? hit.index : null;
      draw();
      return;
    }
    const next = hitTest(p, screenNodes(doc), doc.rods);
    if (JSON.stringify(next) !== JSON.stringify(hover)) {
      hover = next;
      canvas.style.cursor = next ? (tool === 'delete' ? 'not-allowed' : 'pointer') : tool === 'add' ? 'crosshair' : 'default';
      draw();
    }
  });

  const endDrag = (ev: PointerEvent): void => {
    pointers.delete(ev.pointerId);
    const d = drag;
    drag = null;
    if (!d) return;
    canvas.releasePointerCapture?.(ev.pointerId);
    if (d.kind === 'pan') {
      canvas.style.cursor = 'default';
      return;
    }
    if (d.kind === 'move') {
      if (d.moved) commit(placeStanding(cur()), d.before);
      else render();
      return;
    }
    const doc = cur();
    const fromPt = doc.nodes[d.from]!;
    if (d.over !== null) {
      const next = addRod(doc, d.from, d.over);
      if (next !== doc) selection = { kind: 'rod', index: next.rods.length - 1 };
      commit(placeStanding(next));
      return;
    }
    if (Math.hypot(d.to.x - fromPt.x, d.to.y - fromPt.y) < MIN_ROD_LENGTH) {
      render();
      return;
    }
    const next = addRod(doc, d.from, d.to);
    selection = { kind: 'node', index: next.nodes.length - 1 };
    commit(placeStanding(next));
  };
  canvas.addEventListener('pointerup', endDrag);
  canvas.addEventListener('pointercancel', (ev) => {
    pointers.delete(ev.pointerId);
    if (drag?.kind === 'move') history.replace(drag.before);
    drag = null;
    canvas.releasePointerCapture?.(ev.pointerId);
    render();
  });
  canvas.addEventListener(
    'wheel',
    (ev) => {
      ev.preventDefault();
      // A trackpad pinch arrives as a wheel with Ctrl held, in smaller steps.
      const delta = ev.deltaMode === 1 ? ev.deltaY * 40 : ev.deltaY;
      cam = zoomAt(cam, pointerPos(ev), wheelFactor(ev.ctrlKey ? delta * 4 : delta));
      draw();
    },
    { passive: false },
  );
  canvas.addEventListener('pointerleave', () => {
    if (hover) {
      hover = null;
      draw();
    }
  });

  root.addEventListener('keydown', (ev) => {
    const target = ev.target as HTMLElement | null;
    if (target && (target.tagName === 'INPUT' || target.tagName === 'SELECT' || target.tagName === 'TEXTAREA')) return;
    const command = commandFor(ev);
    if (!command) return;
    switch (command.kind) {
      case 'undo':
        ev.preventDefault();
        api.undo();
        break;
      case 'redo':
        ev.preventDefault();
        api.redo();
        break;
      case 'delete':
        if (!selection) return;
        ev.preventDefault();
        removeSelection();
        break;
      case 'view': {
        // Only on the canvas: elsewhere the arrows and + − keep their usual meaning.
        if (target !== canvas) return;
        ev.preventDefault();
        const next = applyView(cam, command.view, { x: size.width / 2, y: size.height / 2 });
        if (next) cam = next;
        else fit();
        draw();
        break;
      }
      case 'cancel':
        if (drag?.kind === 'move') history.replace(drag.before);
        drag = null;
        selection = null;
        render();
        break;
    }
  });

  const resize =
    typeof ResizeObserver === 'function'
      ? new ResizeObserver(() => {
          const before = size;
          size = fitCanvas(canvas, globalThis.devicePixelRatio || 1);
          if (before.width !== size.width || before.height !== size.height) fit();
          draw();
        })
      : null;
  resize?.observe(canvasWrap);

  const api: RodEditor = {
    element: root,
    getFigure: () => structuredClone(figure),
    check: () => check,
    setFigure(next) {
      figure = structuredClone(next);
      history.reset({ figure, doc: figureToDoc(figure) });
      selection = null;
      layoutChange.hidden = true;
      check = checkFigure(cur(), figure, opts.validate);
      lastLayout = null;
      updateLayout(false);
      fit();
      render();
    },
    setTool(t) {
      tool = t;
      drag = null;
      canvas.style.cursor = t === 'add' ? 'crosshair' : 'default';
      render();
    },
    undo() {
      if (drag) return;
      const before = history.value;
      history.undo();
      if (history.value !== before) changed();
      render();
    },
    redo() {
      if (drag) return;
      const before = history.value;
      history.redo();
      if (history.value !== before) changed();
      render();
    },
    refresh() {
      fit();
      render();
    },
    nodeScreen(i) {
      const p = cur().nodes[i];
      return p ? screenOf(p) : null;
    },
    worldToCanvas: screenOf,
    destroy() {
      destroyed = true;
      resize?.disconnect();
      root.remove();
    },
  };

  // First look: keep the given figure's exact numbers; check it and show its layout.
  check = checkFigure(cur(), figure, opts.validate);
  updateLayout(false);
  fit();
  render();
  return api;
}
