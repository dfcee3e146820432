/**
 * The exports read back by the tools their users rely on: three.js's BVHLoader and
 * GLTFLoader (evaluated with three's AnimationMixer), the Khronos glTF-Validator, and
 * resvg rendering the strobe picture (the poses and the centre of mass's path drawn where
 * the trace puts them). The
 * joint positions they give at sampled times must match the core's trace (real WASM build
 * in Node): 1e-6 m for formats that keep doubles, 1e-4 m through 32-bit floats.
 */
import * as pkg from '@core/evomotion_core.js';
import { Resvg } from '@resvg/resvg-js';
import { type AnimationClip, AnimationMixer, LoopOnce, type Object3D, Vector3 } from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadSource, type MotionSource } from '../../cli/export-source';
import { writeBvh } from '../../web/src/export/bvh';
import { writeGlb } from '../../web/src/export/gltf';
import { comPath } from '../../web/src/export/index';
import { checkSampling, childrenOf, type Motion, sampleMotion, tipHasJoint } from '../../web/src/export/motion';
import { writeStrobe } from '../../web/src/export/strobe';
import { parseTrace, type Trace } from '../../web/src/render/trace';
import { loadCoreNode } from '../../web/src/wasm/node';

// @ts-expect-error gltf-validator ships no types
import * as validator from 'gltf-validator';

interface Case {
  name: string;
  source: MotionSource;
  trace: Trace;
}
const cases: Case[] = [];

beforeAll(() => {
  loadCoreNode();
  // A somersault (rods turn through 2π), a walk (the figure travels) and a jump.
  for (const link of ['results/star-man-somersault', 'results/star-man-walk', 'results/star-man-jump/SPHC-1/0']) {
    const source = loadSource(link);
    const core = new pkg.Core(JSON.stringify(source.config));
    cases.push({ name: link, source, trace: parseTrace(core.trace(source.genome)) });
    core.free();
  }
});

/** The trace's node positions at time `t`, which must fall on one of its frames. */
function traceNodesAt(trace: Trace, t: number): Float64Array {
  const f = Math.round(t / 0.01);
  const time = trace.frames[f * trace.stride]!;
  if (Math.abs(time - t) > 1e-9) throw new Error(`t = ${t} is not a trace frame (${time})`);
  return trace.frames.slice(f * trace.stride + 4, f * trace.stride + 4 + 2 * trace.nodeCount);
}

/** Which three.js object stands for which figure node: joints at rod bases, end sites at tips. */
function nodeObjects(m: Motion, objects: Map<string, Object3D>, endOf: (rod: number) => Object3D | undefined): Map<number, Object3D> {
  const out = new Map<number, Object3D>();
  const children = childrenOf(m.rig);
  for (let r = 0; r < m.rig.rodCount; r++) {
    const joint = objects.get(m.rig.names[r]!);
    if (!joint) throw new Error(`no object named ${m.rig.names[r]}`);
    out.set(m.rig.base[r]!, joint);
    if (!tipHasJoint(m.rig, children, r)) {
      const end = endOf(r);
      if (!end) throw new Error(`no end of ${m.rig.names[r]}`);
      out.set(m.rig.tip[r]!, end);
    }
  }
  expect(out.size).toBe(m.rig.nodeCount);
  return out;
}

/** Largest distance between the consumer's node positions and the trace's, over sampled frames. */
function maxError(m: Motion, trace: Trace, root: Object3D, mixer: AnimationMixer, nodes: Map<number, Object3D>, frames: number[]): number {
  let worst = 0;
  const p = new Vector3();
  for (const k of frames) {
    mixer.setTime(m.times[k]! - m.from);
    root.updateMatrixWorld(true);
    const want = traceNodesAt(trace, m.times[k]!);
    for (const [n, obj] of nodes) {
      obj.getWorldPosition(p);
      worst = Math.max(worst, Math.hypot(p.x - want[2 * n]!, p.y - want[2 * n + 1]!, p.z));
    }
  }
  return worst;
}

/** A mixer playing `clip` once, held at its end (a looping clip would wrap to its start there). */
function play(root: Object3D, clip: AnimationClip): AnimationMixer {
  const mixer = new AnimationMixer(root);
  const action = mixer.clipAction(clip);
  action.setLoop(LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  return mixer;
}

const sampled = (m: Motion): number[] => {
  const n = m.times.length;
  return [...new Set([0, 1, Math.floor(n / 3), Math.floor(n / 2), Math.floor((2 * n) / 3), n - 2, n - 1])].filter((k) => k >= 0 && k < n);
};

describe('sampling', () => {
  it('refuses impossible frame rates and ranges with a sentence', () => {
    const t = cases[0]!.trace;
    expect(checkSampling(t, { fps: 0, from: 0, to: 1 })).toMatch(/frame rate/);
    expect(checkSampling(t, { fps: Number.NaN, from: 0, to: 1 })).toMatch(/frame rate/);
    expect(checkSampling(t, { fps: 30, from: 2, to: 1 })).toMatch(/before it starts/);
    expect(checkSampling(t, { fps: 30, from: -1, to: 1 })).toMatch(/start between/);
    expect(checkSampling(t, { fps: 30, from: 0, to: t.duration + 1 })).toMatch(/end by/);
    expect(checkSampling(t, { fps: 30, from: 0, to: t.duration })).toBeNull();
  });

  it('keeps every rod its length between trace frames and hits the trace on its frames', () => {
    for (const c of cases) {
      const m = sampleMotion(c.trace, c.source.config.figure, { fps: 30, from: 0, to: c.trace.duration });
      for (const nodes of m.nodes) {
        for (let r = 0; r < m.rig.rodCount; r++) {
          const [b, t] = [m.rig.base[r]!, m.rig.tip[r]!];
          expect(
            Math.abs(Math.hypot(nodes[2 * t]! - nodes[2 * b]!, nodes[2 * t + 1]! - nodes[2 * b + 1]!) - m.rig.length[r]!),
          ).toBeLessThan(1e-9);
        }
      }
      const on = sampleMotion(c.trace, c.source.config.figure, { fps: 50, from: 0.5, to: 1.5 });
      on.times.forEach((t, k) => {
        const want = traceNodesAt(c.trace, t);
        on.nodes[k]!.forEach((v, i) => {
          expect(Math.abs(v - want[i]!)).toBeLessThan(1e-12);
        });
      });
    }
  });
});

describe('BVH read by three.js BVHLoader', () => {
  it('gives the trace’s joint positions at sampled times', () => {
    for (const c of cases) {
      const m = sampleMotion(c.trace, c.source.config.figure, { fps: 50, from: 0.2, to: c.trace.duration });
      const text = writeBvh(m);
      const { skeleton, clip } = new BVHLoader().parse(text);
      expect(clip.duration).toBeCloseTo(m.times.at(-1)! - m.from, 6);
      const root = skeleton.bones[0]!;
      const byName = new Map(skeleton.bones.filter((b) => b.name !== 'ENDSITE').map((b) => [b.name, b as Object3D]));
      const nodes = nodeObjects(m, byName, (r) => byName.get(m.rig.names[r]!)?.children.find((o) => o.name === 'ENDSITE'));
      const mixer = play(root, clip);
      const err = maxError(m, c.trace, root, mixer, nodes, sampled(m));
      console.log(`BVH ${c.name}: ${m.times.length} frames, largest joint error ${err.toExponential(2)} m (three.js keeps Float32 tracks)`);
      expect(err).toBeLessThan(1e-4);
    }
  });
});

describe('glTF read by the Khronos glTF-Validator and three.js GLTFLoader', () => {
  it('validates with no errors and no warnings', async () => {
    for (const c of cases) {
      const m = sampleMotion(c.trace, c.source.config.figure, { fps: 30, from: 0, to: c.trace.duration });
      const report = await validator.validateBytes(writeGlb(m));
      const issues = report.issues;
      if (issues.numErrors + issues.numWarnings > 0) console.log(JSON.stringify(issues.messages, null, 1));
      expect(issues.numErrors).toBe(0);
      expect(issues.numWarnings).toBe(0);
      expect(report.info.animationCount).toBe(1);
    }
  });

  it('gives the trace’s joint positions at sampled times', async () => {
    for (const c of cases) {
      const m = sampleMotion(c.trace, c.source.config.figure, { fps: 25, from: 0.4, to: c.trace.duration });
      const glb = writeGlb(m);
      const gltf = await new GLTFLoader().parseAsync(glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength) as ArrayBuffer, '');
      const byName = new Map<string, Object3D>();
      gltf.scene.traverse((o) => {
        byName.set(o.name, o);
      });
      const nodes = nodeObjects(m, byName, (r) => byName.get(`${m.rig.names[r]}_end`));
      const mixer = play(gltf.scene, gltf.animations[0]!);
      const err = maxError(m, c.trace, gltf.scene, mixer, nodes, sampled(m));
      console.log(`glTF ${c.name}: ${m.times.length} frames, largest joint error ${err.toExponential(2)} m (32-bit floats)`);
      expect(err).toBeLessThan(1e-4);
    }
  });
});

describe('the strobe picture rendered by resvg', () => {
  it('draws every sampled pose’s joints and the centre of mass’s path where the trace puts them', () => {
    for (const c of cases) {
      const everyMs = 200;
      const m = sampleMotion(c.trace, c.source.config.figure, { fps: 1000 / everyMs, from: 0, to: c.trace.duration });
      const path = comPath(c.trace, 0, c.trace.duration);
      const pic = writeStrobe(m, { everyMs, path });
      const img = new Resvg(pic.svg, {
        font: { loadSystemFonts: true, defaultFontFamily: 'DejaVu Sans' },
        fitTo: { mode: 'original' },
      }).render();
      expect([img.width, img.height]).toEqual([pic.width, pic.height]);
      const px = img.pixels;
      const { scale, x0, y1 } = pic.view;
      const at = (x: number, y: number): [number, number] => [(x - x0) * scale, (y1 - y) * scale];
      const rgb = (p: [number, number]): [number, number, number] => {
        const i = 4 * (Math.floor(p[1]) * img.width + Math.floor(p[0]));
        return [px[i]!, px[i + 1]!, px[i + 2]!];
      };
      // The picture's two backgrounds: white sky, #eef2f7 below the ground line.
      const [, gy] = at(0, 0);
      const background = (p: [number, number]): [number, number, number] => (p[1] < gy ? [255, 255, 255] : [0xee, 0xf2, 0xf7]);
      const differs = (p: [number, number]): number => Math.max(...rgb(p).map((v, i) => Math.abs(v - background(p)[i]!)));
      // The check sees background where nothing is drawn: the sky's top corners.
      expect(differs([1.5, 1.5])).toBe(0);
      expect(differs([pic.width - 1.5, 1.5])).toBe(0);
      // Every node of every pose (the first, faintest, at 12 % opacity) is drawn, unless a
      // later pose covers it: later poses are drawn over earlier ones, their rods outlined
      // in white (at most 8 + 3 px wide, so 6.5 px either side of a rod with a margin).
      const poses = m.nodes.map((nodes) => Array.from({ length: m.rig.nodeCount }, (_, n) => at(nodes[2 * n]!, nodes[2 * n + 1]!)));
      const toSegment = (p: [number, number], a: [number, number], b: [number, number]): number => {
        const [dx, dy] = [b[0] - a[0], b[1] - a[1]];
        const u = Math.max(0, Math.min(1, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy || 1)));
        return Math.hypot(p[0] - a[0] - u * dx, p[1] - a[1] - u * dy);
      };
      const covered = (k: number, p: [number, number]): boolean =>
        poses.slice(k + 1).some((q) => m.rig.order.some((r) => toSegment(p, q[m.rig.base[r]!]!, q[m.rig.tip[r]!]!) < 6.5));
      let faintest = 255;
      let drawn = 0;
      poses.forEach((pts, k) => {
        pts.forEach((p, n) => {
          if (covered(k, p)) return;
          const d = differs(p);
          expect(d, `pose ${k} node ${n}`).toBeGreaterThan(10);
          faintest = Math.min(faintest, d);
          drawn++;
        });
      });
      expect(drawn).toBeGreaterThanOrEqual(m.rig.nodeCount);
      for (const [n, p] of poses.at(-1)!.entries()) expect(differs(p), `last pose node ${n}`).toBeGreaterThan(100);
      // The centre of mass's path is orange (#f97316) at every trace frame, except within
      // the white rim of the dots marking it at the poses (r = 3 px, drawn over it).
      const orange = (p: [number, number]): boolean => {
        const [r, g, b] = rgb(p);
        return r > 200 && r - b > 140 && g > 70 && g < 170;
      };
      const dots = m.com.map((q) => at(q[0]!, q[1]!));
      let onPath = 0;
      for (let i = 0; i + 1 < path.length; i += 2) {
        const p = at(path[i]!, path[i + 1]!);
        const rim = dots.some((d) => {
          const r = Math.hypot(d[0] - p[0], d[1] - p[1]);
          return r > 1.5 && r < 4.5;
        });
        if (rim) continue;
        expect(orange(p), `path point ${i / 2} at ${p.map((v) => v.toFixed(1)).join(', ')} px: ${rgb(p).join(',')}`).toBe(true);
        onPath++;
      }
      for (const [k, d] of dots.entries()) expect(orange(d), `centre of mass at pose ${k}`).toBe(true);
      console.log(
        `strobe ${c.name}: ${pic.width}×${pic.height} px, ${drawn} of ${m.times.length * m.rig.nodeCount} pose nodes uncovered by later poses, all drawn (faintest ${faintest}/255 off the background), centre of mass orange at ${onPath} of ${path.length / 2} trace frames and all ${dots.length} pose dots`,
      );
      // (A figure at rest keeps its centre of mass under one dot: the jump's checks 28.)
      expect(onPath).toBeGreaterThan(20);
    }
  });
});
