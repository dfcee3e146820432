/**
 * Holm's step-down adjustment of p-values for multiple comparisons (Holm 1979, "A simple
 * sequentially rejective multiple test procedure"; R's `p.adjust(p, "holm")`): it controls
 * the family-wise error rate, like Bonferroni, but rejects at least as much.
 */

/**
 * Holm-adjusted p-values, in the order given: with p sorted ascending p₍₁₎ ≤ … ≤ p₍ₘ₎,
 * p̃₍ᵢ₎ = min(1, max over j ≤ i of (m − j + 1)·p₍ⱼ₎). NaN values are left out of the family
 * and stay NaN.
 */
export function holm(p: ArrayLike<number>): Float64Array {
  const out = new Float64Array(p.length).fill(Number.NaN);
  const order = Array.from({ length: p.length }, (_, i) => i)
    .filter((i) => !Number.isNaN(p[i]!))
    .sort((a, b) => p[a]! - p[b]! || a - b);
  const m = order.length;
  let running = 0;
  order.forEach((i, k) => {
    running = Math.max(running, Math.min(1, (m - k) * p[i]!));
    out[i] = running;
  });
  return out;
}

/**
 * Holm adjustment of a symmetric matrix of pairwise p-values (the diagonal null or NaN):
 * the family is the k(k − 1)/2 distinct pairs, each adjusted once and written to both cells.
 */
export function holmMatrix(p: readonly (readonly (number | null)[])[]): (number | null)[][] {
  const k = p.length;
  const pairs: [number, number][] = [];
  for (let i = 0; i < k; i++) for (let j = i + 1; j < k; j++) pairs.push([i, j]);
  const adjusted = holm(pairs.map(([i, j]) => p[i]![j] ?? Number.NaN));
  const out: (number | null)[][] = p.map((row) => row.map(() => null));
  pairs.forEach(([i, j], n) => {
    const v = Number.isNaN(adjusted[n]!) ? null : adjusted[n]!;
    out[i]![j] = v;
    out[j]![i] = v;
  });
  return out;
}
