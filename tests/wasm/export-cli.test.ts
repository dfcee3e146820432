/**
 * `npm run export` as a process: each format written from a study's run or a share link,
 * and bad input (a bad link, an impossible range or frame rate, an unknown format) named
 * in one line with exit code 2.
 */
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { loadSource } from '../../cli/export-source';
import { parseSharedState, SCHEMA_VERSION } from '../../web/src/config/schema';
import { encodeShareUrl } from '../../web/src/config/share';

const dir = mkdtempSync(join(tmpdir(), 'evomotion-export-'));
const run = (...args: string[]) => {
  const r = spawnSync('node_modules/.bin/tsx', ['cli/export.ts', ...args], { encoding: 'utf8' });
  return { code: r.status, out: r.stdout, err: r.stderr };
};

describe('npm run export', { timeout: 180_000 }, () => {
  it('writes every format from a study run', () => {
    for (const [format, file] of [
      ['bvh', 'a.bvh'],
      ['gltf', 'a.glb'],
      ['lottie', 'a.json'],
      ['sprites', 's.png'],
      ['strobe', 'st.svg'],
      ['strobe', 'st.png'],
    ] as const) {
      const r = run('results/star-man-jump/SPHC-1/0', '--format', format, '--out', join(dir, file), '--to', '2');
      expect(r.err).toBe('');
      expect(r.code).toBe(0);
    }
    expect(readFileSync(join(dir, 'a.bvh'), 'utf8')).toMatch(/^HIERARCHY\nROOT rod_0\n/);
    expect(readFileSync(join(dir, 'a.glb')).subarray(0, 4).toString()).toBe('glTF');
    expect(JSON.parse(readFileSync(join(dir, 's.json'), 'utf8')).meta.image).toBe('s.png');
    expect(readFileSync(join(dir, 'st.png')).subarray(1, 4).toString()).toBe('PNG');
  });

  it('takes a share link', () => {
    const s = loadSource('results/star-man-walk');
    const shared = parseSharedState({
      v: SCHEMA_VERSION,
      physicsVersion: s.physicsVersion,
      config: s.config,
      algorithm: { preset: 'SPHC-1' },
      budget: 1000,
      seed: 0,
      genome: Array.from(s.genome),
    });
    if (!shared.ok) throw new Error(shared.error);
    const r = run(
      encodeShareUrl(shared.value, 'https://example.org/evomotion/'),
      '--format',
      'bvh',
      '--fps',
      '24',
      '--out',
      join(dir, 'link.bvh'),
    );
    expect(r.code).toBe(0);
    expect(readFileSync(join(dir, 'link.bvh'), 'utf8')).toContain('Frames: 121\nFrame Time: 0.041666667\n');
  });

  it('names bad input in one line, exit code 2', () => {
    const out = join(dir, 'bad.bvh');
    for (const [args, message] of [
      [['https://example.org/#share=v1.garbage', '--format', 'bvh', '--out', out], /the link cannot be opened/],
      [['results/nowhere', '--format', 'bvh', '--out', out], /neither a share link .* nor a study's run/],
      [['results/star-man-jump/SPHC-1/99', '--format', 'bvh', '--out', out], /has no run 99 of SPHC-1/],
      [['results/star-man-jump', '--format', 'fbx', '--out', out], /unknown format "fbx"/],
      [['results/star-man-jump', '--format', 'bvh', '--fps', '0', '--out', out], /frame rate must be a number from 1 to 240/],
      [['results/star-man-jump', '--format', 'bvh', '--from', '3', '--to', '1', '--out', out], /ends \(1 s\) before it starts \(3 s\)/],
      [['results/star-man-jump', '--format', 'bvh', '--to', '60', '--out', out], /must end by 5\.00 s/],
      [
        ['results/star-man-jump', '--format', 'strobe', '--every', '1', '--out', join(dir, 'x.svg')],
        /interval between poses must be 10–5000 ms/,
      ],
      [['results/star-man-jump', '--format', 'strobe', '--out', join(dir, 'x.gif')], /writes \.svg or \.png/],
      [['results/star-man-jump', '--format', 'bvh', '--out', join(dir, 'a.bvh')], /exists \(add --force to write over it\)/],
    ] as const) {
      const r = run(...args);
      expect(r.code, r.err).toBe(2);
      expect(r.err.trim().split('\n')).toHaveLength(1);
      expect(r.err).toMatch(message);
    }
  });
});
