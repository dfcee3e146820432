/**
 * The Watch view: a controller replayed at real-time speed on the canvas (play/pause,
 * 0.25×–4×, a time scrubber, a camera that follows the figure), with the ground, the
 * centre of mass and its trail, the active rule highlighted, the senses as live gauges
 * and the controller as a table of its rules.
 */
import { BOX_RANGE, inBox, rulesOf, sensesUsed, shortSenseName, type RuleView } from '../app/controller';
import * as fmt from '../app/format';
import type { AppState } from '../app/state';
import { snapSpeed } from '../app/watch';
import { fitCamera, followCamera, followStep, replayScale, type Camera } from '../render/camera';
import { drawBackdrop, drawCom, drawFigure, drawGroundMarks, drawTrail, fitCanvas } from '../render/figure';
import type { GenomeLayout } from '../render/lens';
import { drawStrobe } from '../render/strobe-canvas';
import { comTrail, contactsOf, poseAt, traceExtent, type Pose, type Trace } from '../render/trace';
import { byId, h, setAttr, setText } from './dom';
import type { Part } from './shell';
import type { ViewDeps } from './view';

/** Position of a box coordinate (BOX_RANGE) as a percentage of a gauge's width. */
const pct = (v: number): number => ((v - BOX_RANGE[0]) / (BOX_RANGE[1] - BOX_RANGE[0])) * 100;

export function createWatchView(deps: ViewDeps): Part {
  const { dispatch, session } = deps;
  const root = byId('watch');
  const canvas = byId<HTMLCanvasElement>('watch-canvas');
  const ctx = canvas.getContext('2d');
  const play = byId<HTMLButtonElement>('watch-play');
  const scrub = byId<HTMLInputElement>('watch-scrub');
  const speed = byId('watch-speed');
  const loop = byId<HTMLInputElement>('watch-loop');
  const follow = byId<HTMLInputElement>('watch-follow');
  const strobe = byId<HTMLInputElement>('watch-strobe');
  const strobeEvery = byId<HTMLInputElement>('watch-strobe-every');
  const gauges = byId('watch-gauges');
  const table = byId<HTMLTableElement>('watch-rules');
  const ruleChip = byId('watch-rule-chip');

  play.addEventListener('click', () => dispatch({ type: 'watch-toggle' }));
  scrub.addEventListener('input', () => dispatch({ type: 'watch-seek', time: Number(scrub.value) }));
  speed.addEventListener('click', (e) => {
    const b = (e.target as HTMLElement).closest<HTMLElement>('[data-speed]');
    if (b) dispatch({ type: 'watch-speed', speed: Number(b.dataset.speed) });
  });
  loop.addEventListener('change', () => dispatch({ type: 'watch-loop', loop: loop.checked }));
  follow.addEventListener('change', () => draw(deps.getState()));
  strobe.addEventListener('change', () => draw(deps.getState()));
  strobeEvery.addEventListener('input', () => draw(deps.getState()));
  byId('watch-random').addEventListener('click', () => session.watchRandom());
  byId('watch-pending-cancel').addEventListener('click', () => session.cancelTrace());
  // Space toggles play while the Watch view is shown (not while typing in a field).
  document.addEventListener('keydown', (e) => {
    if (e.key !== ' ' || deps.getState().tab !== 'watch') return;
    const t = e.target as HTMLElement;
    if (t.closest('input, select, textarea, button')) return;
    e.preventDefault();
    dispatch({ type: 'watch-toggle' });
  });

  // --- the replay clock: requestAnimationFrame → watch-tick while playing and shown ---
  let raf = 0;
  let lastT = 0;
  const tick = (t: number): void => {
    raf = 0;
    const s = deps.getState();
    if (!s.watch.playing || s.tab !== 'watch') {
      lastT = 0;
      return;
    }
    const dt = lastT ? (t - lastT) / 1000 : 0;
    lastT = t;
    // Rendering this action calls ensureClock, which asks for the next frame.
    dispatch({ type: 'watch-tick', dt });
  };
  const ensureClock = (s: AppState): void => {
    if (!s.watch.playing || s.tab !== 'watch') {
      lastT = 0;
      return;
    }
    if (!raf) raf = requestAnimationFrame(tick);
  };

  // --- drawing ---
  let center = NaN;
  let lastDrawTime = NaN;
  let extentOf: { trace: Trace; extent: ReturnType<typeof traceExtent> } | null = null;
  let rods: Uint32Array | null = null;

  const draw = (s: AppState): void => {
    if (!ctx || s.tab !== 'watch') return;
    const dpr = window.devicePixelRatio || 1;
    const { width, height } = fitCanvas(canvas, dpr);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const w = s.watch;
    const trace = w.trace;
    const pose = trace ? poseAt(trace, w.time) : null;
    if (!trace || !pose || !rods) {
      const cam = fitCamera({ minX: -1, minY: 0, maxX: 1, maxY: 1.5 }, width, height);
      drawBackdrop(ctx, cam, width, height);
      return;
    }
    if (extentOf?.trace !== trace) extentOf = { trace, extent: traceExtent(trace) };
    const extent = extentOf.extent ?? { minX: -1, minY: 0, maxX: 1, maxY: 1.5 };
    let cam: Camera;
    if (follow.checked) {
      // While playing the camera trails the figure smoothly; paused (scrubbing) it jumps there.
      const dt = Number.isFinite(lastDrawTime) ? Math.abs(w.time - lastDrawTime) / Math.max(w.speed, 0.25) : 1;
      center = w.playing ? followStep(center, pose.com[0], dt) : pose.com[0];
      cam = followCamera(center, replayScale(extent, width, height, { minSpan: 1.6 }), width, height);
    } else {
      cam = fitCamera(extent, width, height, { margin: 0.08 });
    }
    canvas.dataset.cameraX = ((width / 2 - cam.originX) / cam.scale).toFixed(4);
    canvas.dataset.comX = pose.com[0].toFixed(4);
    canvas.dataset.comY = pose.com[1].toFixed(4);
    lastDrawTime = w.time;
    drawBackdrop(ctx, cam, width, height);
    drawGroundMarks(ctx, cam, width);
    const every = Number(strobeEvery.value);
    const strobeOn = strobe.checked && w.source && every >= 10 && every <= 5000;
    strobeEvery.setAttribute('aria-invalid', String(strobe.checked && !strobeOn));
    canvas.dataset.strobePoses = String(strobeOn ? drawStrobe(ctx, cam, trace, w.source!.config.figure, rods, w.time, every) : 0);
    if (!strobeOn) drawTrail(ctx, cam, comTrail(trace, pose.frame));
    drawFigure(ctx, cam, { nodes: pose.nodes, rods }, undefined, {
      contacts: contactsOf(trace, pose.senses),
      noTouch: w.source?.noTouch ?? [],
    });
    drawCom(ctx, cam, pose.com);
    if (!trace.valid && w.time >= trace.duration) {
      ctx.fillStyle = 'rgba(248, 113, 113, 0.9)';
      ctx.font = '600 13px ui-sans-serif, system-ui, sans-serif';
      ctx.textAlign = 'center';
      ctx.fillText('simulation stopped here: invalid', width / 2, 28);
    }
  };

  // --- rules table and gauges (rebuilt per controller, updated per frame) ---
  let rules: RuleView[] = [];
  let layout: GenomeLayout | null = null;
  let rows: HTMLTableRowElement[] = [];
  let gaugeRows: { box: HTMLElement; value: HTMLElement; text: HTMLElement; row: HTMLElement }[] = [];
  let shownRule = -1;

  const buildTable = (): void => {
    if (!layout) {
      table.replaceChildren();
      rows = [];
      return;
    }
    const names = layout.senseNames.map(shortSenseName);
    const head = h(
      'tr',
      {},
      h('th', { scope: 'col', class: 'rule-no' }, 'Rule'),
      ...names.map((n, k) => h('th', { scope: 'col', class: 'sense', title: layout!.senseNames[k] }, n)),
      ...layout.jointRods.map((r) =>
        h('th', { scope: 'col', class: 'target', title: `target angle of rod ${r} relative to its parent` }, `θ⁰${r}`),
      ),
      h('th', { scope: 'col', class: 'tau', title: 'time constant: how fast the joints approach the targets' }, 'τ (s)'),
      h('th', { scope: 'col', class: 'uses', title: 'senses the rule looks at (the others are “don’t care”)' }, 'uses'),
    );
    rows = rules.map((r) =>
      h(
        'tr',
        { 'data-rule': r.index },
        h('th', { scope: 'row', class: 'rule-no' }, String(r.index + 1)),
        ...r.boxes.map(([lo, hi], k) =>
          r.dontCare[k]
            ? h('td', { class: 'sense dc', title: `${layout!.senseNames[k]}: don’t care` }, h('span', { class: 'mini' }))
            : h(
                'td',
                { class: 'sense', title: `${layout!.senseNames[k]}: ${lo.toFixed(2)} – ${hi.toFixed(2)}` },
                h('span', { class: 'mini' }, boxEl(lo, hi)),
              ),
        ),
        ...r.targets.map((t) => h('td', { class: 'target mono' }, fmt.degrees(t))),
        h('td', { class: 'tau mono' }, r.tau.toFixed(2)),
        h('td', { class: 'uses mono' }, `${sensesUsed(r)}/${r.boxes.length}`),
      ),
    );
    table.replaceChildren(h('thead', {}, head), h('tbody', {}, ...rows));
    shownRule = -1;
  };

  const boxEl = (lo: number, hi: number): HTMLElement => {
    const el = h('i', { class: 'box' });
    el.style.left = `${pct(lo)}%`;
    el.style.width = `${Math.max(pct(hi) - pct(lo), 1.5)}%`;
    return el;
  };

  const buildGauges = (): void => {
    if (!layout) {
      gauges.replaceChildren(h('p', { class: 'muted small' }, 'The sense values appear with a replay.'));
      gaugeRows = [];
      return;
    }
    gaugeRows = layout.senseNames.map((name) => {
      const box = h('i', { class: 'g-box' });
      const value = h('i', { class: 'g-val' });
      const text = h('span', { class: 'g-num mono' }, '—');
      const track = h('span', { class: 'g-track' }, h('i', { class: 'g-unit' }), box, value);
      const row = h('div', { class: 'gauge', title: name }, h('span', { class: 'g-name' }, shortSenseName(name)), track, text);
      return { box, value, text, row };
    });
    gauges.replaceChildren(...gaugeRows.map((g) => g.row));
  };

  const updateLive = (pose: Pose | null): void => {
    const rule = pose ? pose.rule : -1;
    if (rule !== shownRule) {
      rows[shownRule]?.classList.remove('active');
      rows[rule]?.classList.add('active');
      shownRule = rule;
    }
    ruleChip.hidden = !pose;
    if (pose) setText(ruleChip, `active rule ${rule + 1}`);
    const r = rules[rule];
    gaugeRows.forEach((g, k) => {
      const s = pose?.senses[k];
      if (s === undefined || !r) {
        g.box.style.display = 'none';
        g.value.style.display = 'none';
        setText(g.text, '—');
        return;
      }
      const [lo, hi] = r.boxes[k]!;
      g.box.style.display = '';
      g.box.style.left = `${pct(lo)}%`;
      g.box.style.width = `${Math.max(pct(hi) - pct(lo), 1)}%`;
      g.box.classList.toggle('dc', r.dontCare[k]!);
      g.value.style.display = '';
      g.value.style.left = `${pct(s)}%`;
      g.row.classList.toggle('out', !inBox(r, k, s));
      setText(g.text, s.toFixed(2));
    });
  };

  new ResizeObserver(() => draw(deps.getState())).observe(canvas);

  return {
    render(state, prev) {
      ensureClock(state);
      const w = state.watch;
      const pw = prev?.watch;
      const shown = state.tab === 'watch';
      if (w.source !== pw?.source || w.trace !== pw?.trace) {
        const lens = deps.lens();
        layout = null;
        rules = [];
        rods = null;
        if (w.source && lens) {
          try {
            const facts = lens.facts(w.source.config);
            layout = facts.layout;
            rods = facts.rods;
            rules = rulesOf(layout, w.source.genome);
          } catch {
            layout = null;
          }
        }
        buildTable();
        buildGauges();
        if (w.source?.origin !== pw?.source?.origin) center = NaN;
        root.dataset.state = !w.source ? 'empty' : w.trace ? (w.trace.valid ? 'valid' : 'invalid') : 'error';
        root.dataset.origin = w.source?.origin ?? '';
        root.dataset.fitness = w.trace ? String(w.trace.fitness) : '';
        setText(byId('watch-title'), w.source ? w.source.label.split(' · ')[0]! : 'Nothing to watch yet');
        setText(
          byId('watch-sub'),
          w.source ? w.source.label.split(' · ').slice(1).join(' · ') || 'replay' : 'Start a run in Evolve, or replay a random controller.',
        );
        const validity = byId('watch-validity');
        validity.hidden = !w.source;
        validity.className = `pill ${w.trace?.valid ? 'ok' : 'bad'}`;
        setText(validity, !w.source ? '' : w.trace?.valid ? 'valid' : `invalid${w.error ? `: ${w.error}` : ''}`);
        setText(
          byId('watch-fitness'),
          w.trace ? `fitness ${fmt.fitness(w.trace.fitness)}${w.fitnessText ? ` = ${w.fitnessText}` : ''}` : (w.error ?? ''),
        );
        byId('watch-empty').hidden = !!w.source;
        play.disabled = !w.trace;
        scrub.disabled = !w.trace;
        scrub.max = String(w.trace?.duration ?? 5);
      }
      if (w.pending !== pw?.pending) {
        const box = byId('watch-pending');
        box.hidden = !w.pending;
        if (w.pending) {
          const percent = Math.floor(w.pending.progress * 100);
          setText(byId('watch-pending-text'), `Computing the replay of ${w.pending.label}: ${percent} %`);
          setAttr(byId('watch-pending-bar'), 'aria-valuenow', String(percent));
          byId('watch-pending-fill').style.width = `${percent}%`;
        }
      }
      if (w.playing !== pw?.playing) {
        play.classList.toggle('playing', w.playing);
        setAttr(play, 'aria-label', w.playing ? 'Pause' : 'Play');
        root.dataset.playing = String(w.playing);
      }
      if (w.speed !== pw?.speed) {
        for (const b of speed.querySelectorAll<HTMLElement>('[data-speed]')) {
          b.classList.toggle('on', snapSpeed(Number(b.dataset.speed)) === w.speed);
        }
        root.dataset.speed = String(w.speed);
      }
      if (w.loop !== pw?.loop) loop.checked = w.loop;
      if (w.time !== pw?.time || w.trace !== pw?.trace || (shown && prev?.tab !== 'watch')) {
        if (document.activeElement !== scrub || w.playing) scrub.value = String(w.time);
        const d = w.trace?.duration ?? 0;
        setText(byId('watch-time'), `${w.time.toFixed(2)} / ${d.toFixed(2)} s`);
        root.dataset.time = w.time.toFixed(3);
        const pose = w.trace ? poseAt(w.trace, w.time) : null;
        setText(byId('watch-clock'), pose ? `t = ${pose.time.toFixed(2)} s · ${w.speed}×` : '');
        if (shown) {
          updateLive(pose);
          draw(state);
        }
      }
    },
  };
}
