/**
 * Best-so-far curves: value k is the best fitness after k+1 evaluations (−∞ while no
 * valid controller was found).
 *
 * A live curve grows in chunks (`onCurve(start, values)`). {@link LiveCurve} is an
 * append-only buffer shared between snapshots: appending returns a new snapshot with a
 * larger `length` and never changes a value below an older snapshot's `length`, so every
 * snapshot stays valid — the state stays immutable as far as any reader can tell, without
 * copying 40,000 numbers per progress message.
 */

export interface LiveCurve {
  readonly buffer: Float64Array;
  readonly length: number;
}

export const emptyCurve = (capacity: number): LiveCurve => ({
  buffer: new Float64Array(Math.max(0, capacity)),
  length: 0,
});

/**
 * Writes `values` at `start`. Gaps (start > length) are filled with the last known value
 * (best-so-far never decreases, so this is a safe placeholder until the values arrive);
 * overlaps rewrite values with the same numbers (runs are deterministic).
 */
export function appendCurve(curve: LiveCurve, start: number, values: ArrayLike<number>): LiveCurve {
  if (values.length === 0) return curve;
  const end = start + values.length;
  let buffer = curve.buffer;
  if (end > buffer.length) {
    const grown = new Float64Array(Math.max(end, Math.ceil(buffer.length * 1.5)));
    grown.set(buffer.subarray(0, curve.length));
    buffer = grown;
  }
  const fill = curve.length > 0 ? buffer[curve.length - 1]! : -Infinity;
  for (let i = curve.length; i < start; i++) buffer[i] = fill;
  for (let i = 0; i < values.length; i++) buffer[start + i] = values[i]!;
  return { buffer, length: Math.max(curve.length, end) };
}

export const curveValues = (curve: LiveCurve): Float64Array => curve.buffer.subarray(0, curve.length);

/**
 * The points where a best-so-far curve changes, for a stepped chart: x = evaluations
 * (1-based), y = best so far from x on. Leading −∞ values are dropped; the last
 * evaluation is always included so the line reaches the current count.
 */
export function stepPoints(values: ArrayLike<number>): { x: number[]; y: number[] } {
  const x: number[] = [];
  const y: number[] = [];
  let last = NaN;
  for (let i = 0; i < values.length; i++) {
    const v = values[i]!;
    if (!Number.isFinite(v)) continue;
    if (v !== last) {
      x.push(i + 1);
      y.push(v);
      last = v;
    }
  }
  if (x.length && x[x.length - 1] !== values.length) {
    x.push(values.length);
    y.push(last);
  }
  return { x, y };
}

/**
 * Evaluation counts (1-based) at which to sample curves of `budget` points for a chart
 * that may be drawn with a linear or a logarithmic x axis: an even grid plus a geometric
 * one, merged, always including 1 and `budget`.
 */
export function sampleGrid(budget: number, points = 400): number[] {
  const n = Math.max(1, Math.floor(budget));
  const set = new Set<number>([1, n]);
  const k = Math.max(2, Math.floor(points / 2));
  for (let i = 0; i <= k; i++) {
    set.add(Math.max(1, Math.round((n * i) / k)));
    set.add(Math.max(1, Math.min(n, Math.round(Math.exp((Math.log(n) * i) / k)))));
  }
  return [...set].sort((a, b) => a - b);
}
