/** A small PNG of a figure in its initial pose, for gallery cards. */
import type { Figure } from '../config/schema';
import { fitCamera } from '../render/camera';
import { drawBackdrop, drawFigure } from '../render/figure';
import { figureToDoc } from '../editor/model';

export const THUMB_WIDTH = 160;
export const THUMB_HEIGHT = 120;

/** The figure drawn standing on the ground, as a `data:image/png;base64,…` URL (null without a canvas). */
export function figureThumbnail(figure: Figure, width = THUMB_WIDTH, height = THUMB_HEIGHT): string | null {
  try {
    const doc = figureToDoc(figure);
    const canvas = document.createElement('canvas');
    canvas.width = width;
    canvas.height = height;
    const ctx = canvas.getContext('2d');
    if (!ctx) return null;
    const xs = doc.nodes.map((p) => p.x);
    const ys = doc.nodes.map((p) => p.y);
    const cam = fitCamera(
      { minX: Math.min(...xs), maxX: Math.max(...xs), minY: Math.min(0, ...ys), maxY: Math.max(...ys) },
      width,
      height,
      { minSpan: 0.9, margin: 0.1, below: 0.12 },
    );
    drawBackdrop(ctx, cam, width, height);
    drawFigure(
      ctx,
      cam,
      { nodes: Float64Array.from(doc.nodes.flatMap((p) => [p.x, p.y])), rods: Uint32Array.from(doc.rods.flatMap((r) => [r.a, r.b])) },
      undefined,
      { noTouch: doc.noTouch },
    );
    const url = canvas.toDataURL('image/png');
    return url.startsWith('data:image/png;base64,') ? url : null;
  } catch {
    return null;
  }
}
