/**
 * A sprite sheet for 2D game developers: every frame of the motion drawn in a cell of one
 * PNG (transparent background), with a JSON frame map in the TexturePacker "JSON (Hash)"
 * layout that Phaser (`load.atlas`), PixiJS and most engines read.
 *
 * The animation is in place: each cell is centred on the centre of mass's x, the ground at
 * the same height in every cell; the frame's `pivot` is that point on the ground, and
 * `meta.evomotion.frames` gives each frame's time and centre of mass (m), so a game can
 * move the sprite by the motion's own root motion. Cells are laid out row by row.
 */
import type { Motion } from './motion';
import { type Picture, poseSvg } from './svg-figure';

/** The largest sheet side (px) that browsers and GPUs take. */
export const MAX_SHEET_SIDE = 8192;
/** At most this many frames on one sheet. */
export const MAX_SPRITES = 1024;

export interface SpriteOptions {
  /** Pixels per metre (default 100). */
  scale?: number;
  /** The PNG's file name, for `meta.image`. */
  image: string;
}

export interface SpriteSheet extends Picture {
  /** The frame map (TexturePacker JSON hash). */
  json: string;
  cell: { width: number; height: number };
  columns: number;
}

const MARGIN = 0.15;

/** Cell and sheet sizes, or a sentence saying why the sheet would be too big. */
export function spriteLayout(
  m: Motion,
  scale = 100,
): { cellW: number; cellH: number; columns: number; rows: number; ground: number; halfW: number } | string {
  let halfW = 0;
  let maxY = 0;
  m.nodes.forEach((n, k) => {
    const cx = m.com[k]![0]!;
    for (let i = 0; i + 1 < n.length; i += 2) {
      halfW = Math.max(halfW, Math.abs(n[i]! - cx));
      maxY = Math.max(maxY, n[i + 1]!);
    }
  });
  const cellW = Math.ceil(2 * (halfW + MARGIN) * scale);
  const cellH = Math.ceil((maxY + 2 * MARGIN) * scale);
  const count = m.times.length;
  if (count > MAX_SPRITES)
    return `${count} frames is too many for one sprite sheet (at most ${MAX_SPRITES}): choose a lower frame rate or a shorter range.`;
  const columns = Math.max(1, Math.min(count, Math.floor(MAX_SHEET_SIDE / cellW), Math.round(Math.sqrt((count * cellH) / cellW)) || 1));
  const rows = Math.ceil(count / columns);
  if (columns * cellW > MAX_SHEET_SIDE || rows * cellH > MAX_SHEET_SIDE) {
    return `${count} frames of ${cellW}×${cellH} px do not fit a sheet of ${MAX_SHEET_SIDE}×${MAX_SHEET_SIDE} px: choose a lower frame rate, a shorter range or a smaller scale.`;
  }
  return { cellW, cellH, columns, rows, ground: cellH - MARGIN * scale, halfW };
}

/** Frame names: the figure's name, then the frame number from 0, four digits. */
export const spriteName = (base: string, k: number): string => `${base}_${String(k).padStart(4, '0')}.png`;

export function writeSprites(m: Motion, o: SpriteOptions): SpriteSheet {
  const s = o.scale ?? 100;
  const layout = spriteLayout(m, s);
  if (typeof layout === 'string') throw new RangeError(layout);
  const { cellW, cellH, columns, rows, ground } = layout;
  const width = columns * cellW;
  const height = rows * cellH;
  const base = o.image.replace(/\.png$/i, '');
  const rodWidth = Math.max(2, Math.min(10, 0.05 * s));
  const parts = [`<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}" viewBox="0 0 ${width} ${height}">`];
  const frames: Record<string, unknown> = {};
  const extra: { name: string; time: number; com: [number, number] }[] = [];
  m.nodes.forEach((nodes, k) => {
    const cx = m.com[k]![0]!;
    const ox = (k % columns) * cellW;
    const oy = Math.floor(k / columns) * cellH;
    const map = (x: number, y: number): [number, number] => [ox + cellW / 2 + (x - cx) * s, oy + ground - y * s];
    parts.push(
      poseSvg(
        m.rig,
        nodes,
        map,
        { rod: '#38bdf8', outline: '#0c4a6e', node: '#f8fafc', contact: '#fbbf24', rodWidth, nodeRadius: rodWidth * 0.7 },
        m.contacts[k],
      ),
    );
    const name = spriteName(base, k);
    frames[name] = {
      frame: { x: ox, y: oy, w: cellW, h: cellH },
      rotated: false,
      trimmed: false,
      spriteSourceSize: { x: 0, y: 0, w: cellW, h: cellH },
      sourceSize: { w: cellW, h: cellH },
      pivot: { x: 0.5, y: ground / cellH },
    };
    extra.push({ name, time: m.times[k]!, com: [m.com[k]![0]!, m.com[k]![1]!] });
  });
  parts.push('</svg>');
  const json = {
    frames,
    meta: {
      app: 'EvoMotion',
      version: '1',
      image: o.image,
      format: 'RGBA8888',
      size: { w: width, h: height },
      scale: '1',
      evomotion: {
        figure: m.name,
        fps: m.fps,
        pixelsPerMetre: s,
        note: 'Each cell is centred on the centre of mass (x); pivot = that point on the ground. Frame times in s, positions in m (y up).',
        frames: extra,
      },
    },
  };
  return { svg: parts.join('\n'), width, height, json: JSON.stringify(json, null, 1), cell: { width: cellW, height: cellH }, columns };
}
