/**
 * The exports read back by the tools their users rely on: three.js's BVHLoader and
 * GLTFLoader (evaluated with three's AnimationMixer) and the Khronos glTF-Validator. The
 * joint positions they give at sampled times must match the core's trace (real WASM build
 * in Node): 1e-6 m for formats that keep doubles, 1e-4 m through 32-bit floats.
 */
import * as pkg from '@core/evomotion_core.js';
import { type AnimationClip, AnimationMixer, LoopOnce, type Object3D, Vector3 } from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadSource, type MotionSource } from '../../cli/export-source';
import { writeBvh } from '../../web/src/export/bvh';
import { writeGlb } from '../../web/src/export/gltf';
import { checkSampling, childrenOf, type Motion, sampleMotion, tipHasJoint } from '../../web/src/export/motion';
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
