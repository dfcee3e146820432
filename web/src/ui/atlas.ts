/**
 * The Atlas view: a behaviour grid filled by MAP-Elites (or any search mapped on it) — the
 * map as a heat map of fitness, live during a run; hover for a cell's values, click to
 * choose it, then watch its motion, share it as a link or save it to the gallery; the
 * fittest cells replayed side by side; coverage and QD-score against evaluations; the
 * archive saved to and opened from a file.
 */
import uPlot from 'uplot';
import { atlasActive, topElites, type AtlasForm, type AtlasShown } from '../app/atlas';
import { MAX_UI_BUDGET, type Catalog } from '../app/catalog';
import * as fmt from '../app/format';
import type { AppState } from '../app/state';
import { canonicalJson } from '../config/canonical';
import { archiveFileJson, binRange, binsOf, parseArchiveFile, type ArchiveElite, type Grid, type GridAxis } from '../config/archive';
import { parseSharedState, SCHEMA_VERSION, type SharedState } from '../config/schema';
import { encodeShareUrl } from '../config/share';
import { openGallery } from '../gallery/store';
import { figureThumbnail } from '../gallery/thumbnail';
import { CATALOGUE } from '../generated/catalogue';
import { AXIS_STYLE } from '../plot/live';
import { fitCamera, type Bounds } from '../render/camera';
import { drawBackdrop, drawFigure, fitCanvas } from '../render/figure';
import { contactsOf, poseAt, traceExtent, type Trace } from '../render/trace';
import { atlasLayout, axisLabel, renderAtlasSvg } from '../report/atlas-svg';
import { byId, checkWholeField, download, fillSelect, h, setAttr, setText } from './dom';
import type { Part } from './shell';
import type { ViewDeps } from './view';

/** Size of the map's SVG (it scales to the card). */
const MAP_W = 720;
const MAP_H = 520;
/** Cells replayed side by side. */
const STRIP = 6;
/** While a run fills the map, it is redrawn at most this often (ms). */
const LIVE_REDRAW_MS = 200;

/** "0.50–0.62 s" for bin `b` of an axis. */
function binText(axis: GridAxis, b: number): string {
  const [lo, hi] = binRange(axis, b);
  const unit = CATALOGUE.descriptors.find((d) => d.id === axis.descriptor)?.unit ?? '';
  const n = (v: number): string => String(Number(v.toPrecision(3))).replace('-', '−');
  const open = b === 0 ? '≤ ' : '';
  const close = b === axis.bins - 1 ? ' and more' : '';
  return `${open}${n(lo)} – ${n(hi)}${close}${unit ? ` ${unit}` : ''}`;
}

/** The five descriptors of an elite as label/value pairs. */
function descriptorRows(e: ArchiveElite): [string, string][] {
  return CATALOGUE.descriptors.map((d, i) => {
    const v = e.descriptors[i]!;
    const value = d.id === 'contacts' ? fmt.count(v) : Number.isFinite(v) ? v.toFixed(3) : '—';
    return [axisLabel({ descriptor: d.id }), value];
  });
}

export function createAtlasView(deps: ViewDeps): Part {
  const { dispatch, session } = deps;
  const form = byId<HTMLFormElement>('atlas-form');
  const figure = byId<HTMLSelectElement>('atlas-figure');
  const problem = byId<HTMLSelectElement>('atlas-problem');
  const algorithm = byId<HTMLSelectElement>('atlas-algorithm');
  const algorithmHint = byId('atlas-algorithm-hint');
  const axes = (['x', 'y'] as const).map((k) => ({
    key: k,
    descriptor: byId<HTMLSelectElement>(`atlas-${k}-descriptor`),
    min: byId<HTMLInputElement>(`atlas-${k}-min`),
    max: byId<HTMLInputElement>(`atlas-${k}-max`),
    bins: byId<HTMLInputElement>(`atlas-${k}-bins`),
  }));
  const seed = byId<HTMLInputElement>('atlas-seed');
  const budget = byId<HTMLInputElement>('atlas-budget');
  const formError = byId('atlas-form-error');
  const start = byId<HTMLButtonElement>('atlas-start');
  const stop = byId<HTMLButtonElement>('atlas-stop');
  const openInput = byId<HTMLInputElement>('atlas-open');
  const saveArchive = byId<HTMLButtonElement>('atlas-save-archive');
  const svgButton = byId<HTMLButtonElement>('atlas-svg');
  const map = byId('atlas-map');
  const tip = byId('atlas-tip');
  const cellFacts = byId('atlas-cell-facts');
  const cellEmpty = byId('atlas-cell-empty');
  const watchBtn = byId<HTMLButtonElement>('atlas-watch');
  const shareBtn = byId<HTMLButtonElement>('atlas-share');
  const galleryBtn = byId<HTMLButtonElement>('atlas-gallery');
  const linkOut = byId<HTMLInputElement>('atlas-link');
  const strip = byId('atlas-strip');
  const chartBox = byId('atlas-chart');
  const errors = new Map<string, string>();
  const notice = (level: 'info' | 'warn' | 'error', text: string): void => dispatch({ type: 'notice', level, text, at: Date.now() });

  for (const a of axes) {
    fillSelect(
      a.descriptor,
      CATALOGUE.descriptors.map((d) => ({ value: d.id, label: axisLabel({ descriptor: d.id }) })),
      a.key === 'x' ? 'airtime' : 'distance',
    );
  }

  // --- the form ---
  const readGrid = (): Grid | null => {
    const out: Partial<Record<'x' | 'y', GridAxis>> = {};
    for (const a of axes) {
      const min = Number(a.min.value.replace('−', '-'));
      const max = Number(a.max.value.replace('−', '-'));
      const bins = checkWholeField(a.bins, errors, `${a.key}-bins`, 1, CATALOGUE.grid.maxBins, 'The number of bins');
      const key = `${a.key}-range`;
      if (!(Number.isFinite(min) && Number.isFinite(max) && min < max) || a.min.value.trim() === '' || a.max.value.trim() === '') {
        errors.set(key, `The ${a.key === 'x' ? 'horizontal' : 'vertical'} axis needs two numbers, "from" below "to".`);
        a.min.setAttribute('aria-invalid', 'true');
        a.max.setAttribute('aria-invalid', 'true');
      } else {
        errors.delete(key);
        a.min.removeAttribute('aria-invalid');
        a.max.removeAttribute('aria-invalid');
      }
      if (bins === null || errors.has(key)) continue;
      out[a.key] = { descriptor: a.descriptor.value as GridAxis['descriptor'], min, max, bins };
    }
    if (axes[0]!.descriptor.value === axes[1]!.descriptor.value) errors.set('axes', 'Choose two different things for the two axes.');
    else errors.delete('axes');
    return out.x && out.y && !errors.has('axes') ? { x: out.x, y: out.y } : null;
  };
  const showErrors = (): void => {
    const text = [...errors.values()].join(' ');
    setText(formError, text);
    formError.hidden = text === '';
  };
  const patch = (p: Partial<AtlasForm>): void => dispatch({ type: 'atlas-form', patch: p });
  const onFormInput = (): void => {
    const grid = readGrid();
    const s = checkWholeField(seed, errors, 'seed', 0, Number.MAX_SAFE_INTEGER, 'The seed');
    const b = checkWholeField(budget, errors, 'budget', 1, MAX_UI_BUDGET, 'The budget');
    showErrors();
    const p: Partial<AtlasForm> = { figure: figure.value, problem: problem.value, algorithm: algorithm.value };
    if (grid) p.grid = grid;
    if (s !== null) p.seed = s;
    if (b !== null) p.budget = b;
    patch(p);
  };
  for (const a of axes) {
    // A new descriptor starts from its usual range.
    a.descriptor.addEventListener('change', () => {
      const d = CATALOGUE.descriptors.find((x) => x.id === a.descriptor.value);
      if (d) {
        a.min.value = String(d.min);
        a.max.value = String(d.max);
      }
      onFormInput();
    });
    for (const input of [a.min, a.max, a.bins]) input.addEventListener('input', onFormInput);
  }
  for (const el of [figure, problem, algorithm]) el.addEventListener('change', onFormInput);
  for (const el of [seed, budget]) el.addEventListener('input', onFormInput);
  form.addEventListener('submit', (e) => {
    e.preventDefault();
    onFormInput();
    if (errors.size === 0) session.startAtlas();
  });
  stop.addEventListener('click', () => session.stopAtlas());

  const fillForm = (catalog: Catalog, f: AtlasForm): void => {
    fillSelect(
      figure,
      catalog.figures.map((x) => ({ value: x.id, label: x.name })),
      f.figure,
    );
    fillSelect(
      problem,
      catalog.problems.map((x) => ({ value: x.id, label: x.name, title: x.description })),
      f.problem,
    );
    // MAP-Elites fills the grid; any other search can be mapped on it as it goes.
    const qd = catalog.algorithms.filter((a) => a.algorithm === 'mapelites');
    const others = catalog.algorithms.filter((a) => a.algorithm !== 'mapelites');
    fillSelect(
      algorithm,
      [
        ...qd.map((a) => ({ value: a.name, label: a.name, group: 'Quality diversity', title: a.summary })),
        ...others.map((a) => ({
          value: a.name,
          label: `${a.name} (mapped)`,
          group: 'One best motion, mapped as it searches',
          title: a.summary,
        })),
      ],
      f.algorithm,
    );
    const chosen = catalog.algorithms.find((a) => a.name === f.algorithm);
    setText(
      algorithmHint,
      chosen?.algorithm === 'mapelites'
        ? 'Keeps the best controller of every cell and breeds from all of them.'
        : 'Searches for one best motion; the map shows the best of every cell it passed through.',
    );
    for (const a of axes) {
      const g = f.grid[a.key];
      a.descriptor.value = g.descriptor;
      if (document.activeElement !== a.min) a.min.value = String(g.min);
      if (document.activeElement !== a.max) a.max.value = String(g.max);
      if (document.activeElement !== a.bins) a.bins.value = String(g.bins);
    }
    if (document.activeElement !== seed) seed.value = String(f.seed);
    if (document.activeElement !== budget) budget.value = String(f.budget);
  };

  // --- archive files ---
  openInput.addEventListener('change', () => {
    const file = openInput.files?.[0];
    openInput.value = '';
    if (!file) return;
    void file.text().then(
      (text) => {
        const parsed = parseArchiveFile(text);
        if (!parsed.ok) {
          notice('error', `${file.name} cannot be opened: ${parsed.error}. The atlas keeps what it showed.`);
          return;
        }
        const a = parsed.value;
        const here = deps.getState().core?.physicsVersion;
        if (here !== undefined && a.physicsVersion !== here) {
          notice(
            'warn',
            `${file.name} was made with physics version ${a.physicsVersion}; this app runs ${here}, so its motions may score differently here.`,
          );
        }
        dispatch({ type: 'atlas-opened', archive: a, title: a.title ?? file.name, at: Date.now() });
        notice('info', `Opened ${file.name}: ${fmt.count(a.elites.length)} elites.`);
      },
      (e: unknown) => notice('error', `${file.name} cannot be read: ${e instanceof Error ? e.message : String(e)}.`),
    );
  });
  const archiveOf = (s: AtlasShown): string =>
    archiveFileJson({
      physicsVersion: deps.getState().core?.physicsVersion ?? CATALOGUE.physicsVersion,
      title: s.title,
      config: s.config,
      algorithm: s.algorithm,
      budget: s.budget,
      seed: s.seed,
      grid: s.grid,
      coverage: s.coverage,
      qdScore: s.qdScore,
      elites: [...s.elites.values()],
    });
  const fileStem = (s: AtlasShown): string =>
    s.title
      .replace(/[^A-Za-z0-9]+/g, '-')
      .replace(/^-|-$/g, '')
      .toLowerCase() || 'atlas';
  saveArchive.addEventListener('click', () => {
    const s = deps.getState().atlas.shown;
    if (s) download(`${fileStem(s)}.archive.json`, new Blob([archiveOf(s)], { type: 'application/json' }));
  });
  svgButton.addEventListener('click', () => {
    const s = deps.getState().atlas.shown;
    if (!s) return;
    const svg = renderAtlasSvg(s.grid, s.elites.values(), {
      title: s.title,
      subtitle: `${fmt.count(s.elites.size)} of ${fmt.count(s.grid.x.bins * s.grid.y.bins)} cells · QD-score ${s.qdScore.toFixed(2)} · ${fmt.count(s.evaluations)} evaluations`,
    });
    download(`${fileStem(s)}.map.svg`, new Blob([svg], { type: 'image/svg+xml' }));
  });

  // --- the map: hover and click ---
  const cellAt = (target: EventTarget | null): number | null => {
    const el = target instanceof Element ? target.closest('rect[data-cell]') : null;
    return el ? Number(el.getAttribute('data-cell')) : null;
  };
  map.addEventListener('mousemove', (e) => {
    const s = deps.getState().atlas.shown;
    const cell = cellAt(e.target);
    const elite = cell !== null ? s?.elites.get(cell) : undefined;
    if (!s || !elite) {
      tip.hidden = true;
      return;
    }
    const [bx, by] = binsOf(s.grid, elite.cell);
    tip.replaceChildren(
      h('div', { class: 'tip-head' }, `cell ${elite.cell}`),
      h('div', {}, `${axisLabel(s.grid.x)} bin: ${binText(s.grid.x, bx)}`),
      h('div', {}, `${axisLabel(s.grid.y)} bin: ${binText(s.grid.y, by)}`),
      h('div', {}, 'fitness ', h('b', {}, fmt.fitness(elite.fitness))),
      ...descriptorRows(elite).map(([k, v]) => h('div', { class: 'tip-more' }, `${k}: ${v}`)),
      h('div', { class: 'tip-more' }, `found after ${fmt.count(elite.foundAt)} evaluations`),
    );
    const box = map.getBoundingClientRect();
    const card = map.parentElement!.getBoundingClientRect();
    tip.style.left = `${Math.min(e.clientX - card.left + 14, box.width - 200)}px`;
    tip.style.top = `${e.clientY - card.top + 14}px`;
    tip.hidden = false;
  });
  map.addEventListener('mouseleave', () => {
    tip.hidden = true;
  });
  map.addEventListener('click', (e) => {
    const cell = cellAt(e.target);
    if (cell !== null) dispatch({ type: 'atlas-select', cell });
  });
  // A double click plays the cell's motion in Watch at once.
  map.addEventListener('dblclick', (e) => {
    const cell = cellAt(e.target);
    if (cell !== null) session.watchElite(cell);
  });
  // By keys: the map is a Tab stop; the arrows move to the next filled cell that way (up is
  // higher), Home to the fittest cell, Enter plays the chosen one in Watch.
  map.tabIndex = 0;
  map.addEventListener('keydown', (e) => {
    const { shown: s, selected } = deps.getState().atlas;
    if (!s || s.elites.size === 0) return;
    const step: Record<string, [number, number]> = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] };
    if (e.key === 'Enter' || e.key === ' ') {
      e.preventDefault();
      if (selected !== null && s.elites.has(selected)) session.watchElite(selected);
      return;
    }
    const fittest = (): number => [...s.elites.values()].sort((a, b) => b.fitness - a.fitness || a.cell - b.cell)[0]!.cell;
    if (e.key === 'Home') {
      e.preventDefault();
      dispatch({ type: 'atlas-select', cell: fittest() });
      return;
    }
    const d = step[e.key];
    if (!d) return;
    e.preventDefault();
    if (selected === null || !s.elites.has(selected)) {
      dispatch({ type: 'atlas-select', cell: fittest() });
      return;
    }
    let [bx, by] = binsOf(s.grid, selected);
    for (;;) {
      bx += d[0];
      by += d[1];
      if (bx < 0 || by < 0 || bx >= s.grid.x.bins || by >= s.grid.y.bins) return;
      const cell = by * s.grid.x.bins + bx;
      if (s.elites.has(cell)) {
        dispatch({ type: 'atlas-select', cell });
        return;
      }
    }
  });
  // "Open archive…" is a button (reachable by Tab, pressed by Enter or Space) for the hidden file input.
  byId<HTMLButtonElement>('atlas-open-button').addEventListener('click', () => openInput.click());

  // --- the chosen cell ---
  const chosen = (): { s: AtlasShown; e: ArchiveElite } | null => {
    const { shown, selected } = deps.getState().atlas;
    const e = shown && selected !== null ? shown.elites.get(selected) : undefined;
    return shown && e ? { s: shown, e } : null;
  };
  const sharedStateOf = (s: AtlasShown, e: ArchiveElite): SharedState | null => {
    const parsed = parseSharedState({
      v: SCHEMA_VERSION,
      physicsVersion: deps.getState().core?.physicsVersion ?? CATALOGUE.physicsVersion,
      config: s.config,
      algorithm: s.algorithm,
      budget: s.budget,
      seed: s.seed,
      genome: Array.from(e.genome),
      fitness: e.fitness,
    });
    if (!parsed.ok) notice('error', `This cell's controller cannot be shared: ${parsed.error}.`);
    return parsed.ok ? parsed.value : null;
  };
  watchBtn.addEventListener('click', () => {
    const c = chosen();
    if (c) session.watchElite(c.e.cell);
  });
  shareBtn.addEventListener('click', () => {
    const c = chosen();
    const state = c && sharedStateOf(c.s, c.e);
    if (!c || !state) return;
    const url = encodeShareUrl(state, location.href.split('#')[0]!);
    linkOut.value = url;
    linkOut.hidden = false;
    linkOut.select();
    void navigator.clipboard?.writeText(url).then(
      () => notice('info', `Link to cell ${c.e.cell}'s motion copied.`),
      () => notice('info', `Link to cell ${c.e.cell}'s motion: copy it from the box below the buttons.`),
    );
  });
  galleryBtn.addEventListener('click', () => {
    const c = chosen();
    const state = c && sharedStateOf(c.s, c.e);
    if (!c || !state) return;
    const catalog = deps.getState().catalog;
    const fig = state.config.figure;
    const problemName =
      catalog?.problems.find((p) => canonicalJson(p.fitness) === canonicalJson(c.s.config.fitness))?.name ?? 'custom fitness';
    const name = `${fig.name} · ${problemName} · atlas cell ${c.e.cell}`.slice(0, 80).replace(/[<>]/g, '');
    void openGallery()
      .then((g) => g.save({ kind: 'controller', name, state, fitness: c.e.fitness, thumbnail: figureThumbnail(fig) }))
      .then(
        (saved) =>
          notice(
            'info',
            saved.existed
              ? `This motion is already in the gallery as “${saved.name}”; it was not saved twice.`
              : `Saved “${name}” to the gallery.`,
          ),
        (e: unknown) => notice('error', `Could not save to the gallery: ${e instanceof Error ? e.message : String(e)}.`),
      );
  });

  const renderCell = (s: AtlasShown | null, selected: number | null): void => {
    const e = s && selected !== null ? s.elites.get(selected) : undefined;
    cellEmpty.hidden = Boolean(e);
    cellFacts.hidden = !e;
    for (const b of [watchBtn, shareBtn, galleryBtn]) b.disabled = !e;
    if (!s || !e) {
      linkOut.hidden = true;
      return;
    }
    const [bx, by] = binsOf(s.grid, e.cell);
    const rows: [string, string][] = [
      ['Cell', String(e.cell)],
      [`${axisLabel(s.grid.x)} bin`, binText(s.grid.x, bx)],
      [`${axisLabel(s.grid.y)} bin`, binText(s.grid.y, by)],
      ['Fitness', fmt.fitness(e.fitness)],
      ...descriptorRows(e),
      ['Found after', `${fmt.count(e.foundAt)} evaluations`],
    ];
    cellFacts.replaceChildren(...rows.map(([k, v]) => h('div', {}, h('dt', {}, k), h('dd', {}, v))));
    cellFacts.dataset.cell = String(e.cell);
    cellFacts.dataset.fitness = String(e.fitness);
  };

  // --- the map itself, redrawn when the archive or the selection changes ---
  let drawnMap: { elites: AtlasShown['elites']; selected: number | null; grid: Grid } | null = null;
  let mapTimer: ReturnType<typeof setTimeout> | null = null;
  let lastMap = 0;
  const drawMap = (): void => {
    mapTimer = null;
    lastMap = performance.now();
    const { shown, selected } = deps.getState().atlas;
    if (!shown) return;
    drawnMap = { elites: shown.elites, selected, grid: shown.grid };
    map.innerHTML = renderAtlasSvg(shown.grid, shown.elites.values(), { width: MAP_W, height: MAP_H, selected });
    const layout = atlasLayout(shown.grid, MAP_W, MAP_H, false);
    map.dataset.cells = String(shown.elites.size);
    map.dataset.layout = JSON.stringify({ ...layout, width: MAP_W, height: MAP_H, binsX: shown.grid.x.bins, binsY: shown.grid.y.bins });
  };
  const scheduleMap = (live: boolean): void => {
    if (mapTimer) return;
    const wait = live ? Math.max(0, LIVE_REDRAW_MS - (performance.now() - lastMap)) : 0;
    if (wait === 0) drawMap();
    else mapTimer = setTimeout(drawMap, wait);
  };

  // --- coverage and QD-score against evaluations (uPlot, two scales) ---
  let chart: uPlot | null = null;
  let chartHistory: AtlasShown['history'] | null = null;
  const drawChart = (s: AtlasShown): void => {
    if (s.history === chartHistory) return;
    chartHistory = s.history;
    const data: uPlot.AlignedData = [
      s.history.map((p) => p.evaluations),
      s.history.map((p) => p.coverage * 100),
      s.history.map((p) => p.qdScore),
    ];
    if (!chart) {
      chartBox.replaceChildren();
      chart = new uPlot(
        {
          width: Math.max(280, chartBox.clientWidth),
          height: 220,
          padding: [12, 8, 0, 4],
          legend: { show: true },
          cursor: { drag: { x: false, y: false } },
          scales: { x: { time: false }, cov: { range: [0, 100] }, qd: {} },
          axes: [
            { ...AXIS_STYLE, label: 'evaluations', labelSize: 18 },
            { ...AXIS_STYLE, scale: 'cov', size: 48, values: (_u, t) => t.map((v) => (v == null ? '' : `${v}%`)) },
            { ...AXIS_STYLE, scale: 'qd', side: 1, size: 56, grid: { show: false } },
          ],
          series: [
            { label: 'evaluations', value: (_u, v) => (v == null ? '—' : fmt.count(v)) },
            {
              label: 'coverage',
              scale: 'cov',
              stroke: '#38bdf8',
              width: 2,
              points: { show: false },
              value: (_u, v) => (v == null ? '—' : `${v.toFixed(1)}%`),
            },
            {
              label: 'QD-score',
              scale: 'qd',
              stroke: '#fbbf24',
              width: 2,
              points: { show: false },
              value: (_u, v) => (v == null ? '—' : v.toFixed(2)),
            },
          ],
        },
        data,
        chartBox,
      );
      new ResizeObserver(() => chart?.setSize({ width: Math.max(280, chartBox.clientWidth), height: 220 })).observe(chartBox);
    } else chart.setData(data);
  };

  // --- the fittest cells, replayed side by side ---
  interface Tile {
    elite: ArchiveElite;
    trace: Trace;
    canvas: HTMLCanvasElement;
    bounds: Bounds;
  }
  let tiles: Tile[] = [];
  let tileKey = '';
  let lastTiles = 0;
  let tileTimer: ReturnType<typeof setTimeout> | null = null;
  let raf = 0;
  let clock0 = 0;
  const buildTiles = (): void => {
    tileTimer = null;
    lastTiles = performance.now();
    const s = deps.getState().atlas.shown;
    const lens = deps.lens();
    if (!s || !lens) return;
    const top = topElites(s.elites, STRIP);
    const key = top.map((e) => `${e.cell}:${e.foundAt}`).join(',');
    if (key === tileKey) return;
    tileKey = key;
    const facts = lens.factsOrNull(s.config);
    if (!facts) return;
    const next: Tile[] = [];
    for (const elite of top) {
      let trace: Trace;
      try {
        trace = lens.trace(s.config, elite.genome);
      } catch {
        continue;
      }
      const ext = traceExtent(trace) ?? { minX: -1, minY: 0, maxX: 1, maxY: 1.5 };
      const canvas = h('canvas', { 'aria-hidden': 'true' });
      next.push({ elite, trace, canvas, bounds: { minX: ext.minX, maxX: ext.maxX, minY: Math.min(0, ext.minY), maxY: ext.maxY } });
    }
    tiles = next;
    strip.replaceChildren(
      ...tiles.map((t) => {
        const fig = h(
          'figure',
          { 'data-cell': t.elite.cell, title: `Watch cell ${t.elite.cell}` },
          t.canvas,
          h('figcaption', {}, `cell ${t.elite.cell} · fitness ${fmt.fitness(t.elite.fitness, 3)}`),
        );
        fig.addEventListener('click', () => dispatch({ type: 'atlas-select', cell: t.elite.cell }));
        fig.addEventListener('dblclick', () => session.watchElite(t.elite.cell));
        return fig;
      }),
    );
    if (tiles.length === 0) strip.replaceChildren(h('div', { class: 'chart-empty' }, '—'));
    rods = facts.rods;
    noTouch = Array.isArray(s.config.figure.noTouch) ? (s.config.figure.noTouch as number[]) : [];
    ensureLoop();
  };
  let rods: Uint32Array | null = null;
  let noTouch: number[] = [];
  const scheduleTiles = (live: boolean): void => {
    if (tileTimer) return;
    // Replays cost the page a simulation each: while a run goes on, at most once a second.
    const wait = live ? Math.max(0, 1000 - (performance.now() - lastTiles)) : 0;
    tileTimer = setTimeout(buildTiles, wait);
  };
  const drawTiles = (t: number): void => {
    if (!rods) return;
    for (const tile of tiles) {
      const ctx = tile.canvas.getContext('2d');
      if (!ctx) continue;
      const dpr = window.devicePixelRatio || 1;
      const { width, height } = fitCanvas(tile.canvas, dpr);
      ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      const cam = fitCamera(tile.bounds, width, height);
      drawBackdrop(ctx, cam, width, height);
      const pose = poseAt(tile.trace, t % (tile.trace.duration + 0.5));
      if (pose) drawFigure(ctx, cam, { nodes: pose.nodes, rods }, undefined, { contacts: contactsOf(tile.trace, pose.senses), noTouch });
    }
  };
  const loop = (now: number): void => {
    raf = 0;
    if (deps.getState().tab !== 'atlas' || tiles.length === 0) return;
    if (!clock0) clock0 = now;
    drawTiles((now - clock0) / 1000);
    raf = requestAnimationFrame(loop);
  };
  const ensureLoop = (): void => {
    if (!raf && tiles.length > 0 && deps.getState().tab === 'atlas') raf = requestAnimationFrame(loop);
  };

  return {
    render(state: AppState, prev: AppState | null) {
      const a = state.atlas;
      if (state.catalog && (state.catalog !== prev?.catalog || a.form !== prev?.atlas.form)) fillForm(state.catalog, a.form);
      const s = a.shown;
      const active = atlasActive(s);
      // A form with a refused field cannot start (the refusal is shown beside it).
      start.disabled = !state.catalog || active || errors.size > 0;
      stop.disabled = !active || s?.status === 'stopping';
      saveArchive.disabled = !s || s.elites.size === 0;
      svgButton.disabled = !s || s.elites.size === 0;
      const progress = byId('atlas-progress');
      progress.dataset.status = s?.status ?? 'idle';
      setText(byId('atlas-status'), s ? (s.status === 'opened' ? 'from a file' : s.status) : 'not started');
      setText(byId('atlas-title'), s ? s.title : 'No archive yet');
      if (s !== prev?.atlas.shown) {
        const cells = s ? s.grid.x.bins * s.grid.y.bins : 0;
        const done = s ? fmt.fraction(s.evaluations, s.budget) : 0;
        byId('atlas-bar-fill').style.width = `${(done * 100).toFixed(1)}%`;
        setAttr(byId('atlas-bar'), 'aria-valuenow', String(Math.round(done * 100)));
        setText(byId('atlas-cells'), s ? `${fmt.count(s.elites.size)} / ${fmt.count(cells)}` : '—');
        setText(byId('atlas-coverage'), s ? `${(s.coverage * 100).toFixed(1)} %` : '—');
        setText(byId('atlas-qd'), s ? s.qdScore.toFixed(2) : '—');
        const best = s ? topElites(s.elites, 1)[0] : undefined;
        setText(byId('atlas-best'), best ? fmt.fitness(best.fitness) : '—');
        const evals = byId('atlas-evals');
        setText(evals, s ? fmt.count(s.evaluations) : '—');
        evals.title = s
          ? `${fmt.count(s.evaluations)} of ${fmt.count(s.budget)}${s.evalsPerSecond > 0 ? ` · ${fmt.rate(s.evalsPerSecond)}` : ''}`
          : '';
        progress.dataset.cells = String(s?.elites.size ?? 0);
        if (s && s.history.length > 0) drawChart(s);
      }
      if (s && (!drawnMap || drawnMap.elites !== s.elites || drawnMap.selected !== a.selected || drawnMap.grid !== s.grid)) {
        // A new selection shows at once; a filling map at most every LIVE_REDRAW_MS.
        scheduleMap(active && drawnMap?.selected === a.selected);
      }
      if (s && s.elites !== prev?.atlas.shown?.elites) scheduleTiles(active);
      if (a.selected !== prev?.atlas.selected || s !== prev?.atlas.shown) renderCell(s, a.selected);
      if (state.tab === 'atlas' && prev?.tab !== 'atlas') ensureLoop();
    },
  };
}
