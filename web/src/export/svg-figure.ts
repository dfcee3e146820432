/** A pose as SVG markup (rods as round-capped lines, nodes as dots), for the strobe picture and sprite sheets. */
import type { Rig } from './motion';

export interface PoseLook {
  rod: string;
  outline: string;
  node: string;
  /** Node colour where it presses on the ground. */
  contact?: string;
  rodWidth: number;
  nodeRadius: number;
  opacity?: number;
}

/** An SVG picture and its size (px). */
export interface Picture {
  svg: string;
  width: number;
  height: number;
}

export const fmt = (x: number): string => (Math.round(x * 100) / 100).toString();

/** `map` takes metres to pixels. */
export function poseSvg(
  rig: Rig,
  nodes: ArrayLike<number>,
  map: (x: number, y: number) => [number, number],
  look: PoseLook,
  contacts?: readonly boolean[],
): string {
  const pts = Array.from({ length: rig.nodeCount }, (_, i) => map(nodes[2 * i]!, nodes[2 * i + 1]!));
  const segs = rig.order.map((r) => {
    const [ax, ay] = pts[rig.base[r]!]!;
    const [bx, by] = pts[rig.tip[r]!]!;
    return `M${fmt(ax)} ${fmt(ay)}L${fmt(bx)} ${fmt(by)}`;
  });
  const d = segs.join('');
  const dots = pts
    .map(
      ([x, y], i) =>
        `<circle cx="${fmt(x)}" cy="${fmt(y)}" r="${fmt(look.nodeRadius)}" fill="${contacts?.[i] && look.contact ? look.contact : look.node}"/>`,
    )
    .join('');
  const op = look.opacity === undefined || look.opacity >= 1 ? '' : ` opacity="${fmt(look.opacity)}"`;
  return (
    `<g${op}><path d="${d}" fill="none" stroke="${look.outline}" stroke-width="${fmt(look.rodWidth + 3)}" stroke-linecap="round"/>` +
    `<path d="${d}" fill="none" stroke="${look.rod}" stroke-width="${fmt(look.rodWidth)}" stroke-linecap="round"/>` +
    `<g stroke="${look.outline}" stroke-width="1.5">${dots}</g></g>`
  );
}

/** Text safe inside SVG markup. */
export const escapeXml = (s: string): string =>
  s.replace(/[<>&"']/g, (c) => ({ '<': '&lt;', '>': '&gt;', '&': '&amp;', '"': '&quot;', "'": '&apos;' })[c]!);
