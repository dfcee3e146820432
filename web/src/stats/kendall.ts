/**
 * Kendall's τ-b (Kendall 1945, "The treatment of ties in ranking problems"; scipy's
 * `kendalltau`, variant 'b'): the agreement of two orderings of the same items, from −1
 * (reversed) through 0 to 1 (the same), with ties in either handled.
 */

/** τ-b of the paired values `x` and `y` (NaN if fewer than two pairs or either is all ties). */
export function kendallTauB(x: ArrayLike<number>, y: ArrayLike<number>): number {
  const n = Math.min(x.length, y.length);
  let concordant = 0;
  let discordant = 0;
  let tiesX = 0;
  let tiesY = 0;
  for (let i = 0; i < n; i++) {
    for (let j = i + 1; j < n; j++) {
      const dx = Math.sign(x[i]! - x[j]!);
      const dy = Math.sign(y[i]! - y[j]!);
      if (dx === 0 && dy === 0) continue;
      if (dx === 0) tiesX++;
      else if (dy === 0) tiesY++;
      else if (dx === dy) concordant++;
      else discordant++;
    }
  }
  const denominator = Math.sqrt((concordant + discordant + tiesX) * (concordant + discordant + tiesY));
  return denominator === 0 ? Number.NaN : (concordant - discordant) / denominator;
}
