/** Numbers and times as the page shows them. Pure. */

const grouped = new Intl.NumberFormat('en-US', { maximumFractionDigits: 0 });

/** 40000 → "40,000". */
export const count = (n: number): string => (Number.isFinite(n) ? grouped.format(Math.round(n)) : '—');

/** A fitness value: 4 decimals, "invalid" for −∞ (the core's mark for an invalid simulation). */
export function fitness(v: number | null | undefined, digits = 4): string {
  if (v === null || v === undefined || Number.isNaN(v)) return '—';
  if (v === -Infinity) return 'invalid';
  if (!Number.isFinite(v)) return String(v);
  return v.toFixed(digits);
}

/** A fitness in a sentence: up to 4 decimals, or why there is none ("invalid (…)"). */
export function fitnessInWords(x: number): string {
  return Number.isFinite(x) ? String(Math.round(x * 1e4) / 1e4) : 'invalid (the physics refused the motion)';
}

/** Evaluations per second, rounded sensibly. */
export function rate(perSecond: number): string {
  if (!Number.isFinite(perSecond) || perSecond <= 0) return '—';
  return perSecond >= 100 ? `${count(perSecond)}/s` : `${perSecond.toFixed(1)}/s`;
}

/** Seconds as "1 h 02 min", "3 min 05 s", "12 s", "0.4 s". */
export function duration(seconds: number): string {
  if (!Number.isFinite(seconds) || seconds < 0) return '—';
  if (seconds < 10) return `${seconds.toFixed(1)} s`;
  const s = Math.round(seconds);
  if (s < 60) return `${s} s`;
  const m = Math.floor(s / 60);
  if (m < 60) return `${m} min ${String(s % 60).padStart(2, '0')} s`;
  return `${Math.floor(m / 60)} h ${String(m % 60).padStart(2, '0')} min`;
}

/** Seconds left at `perSecond`, or NaN when unknown. */
export function etaSeconds(done: number, total: number, perSecond: number): number {
  if (done >= total) return 0;
  if (!Number.isFinite(perSecond) || perSecond <= 0) return NaN;
  return (total - done) / perSecond;
}

/** Fraction done in [0, 1]. */
export const fraction = (done: number, total: number): number => (total > 0 ? Math.min(1, Math.max(0, done / total)) : 0);

/** "42 %" (floored, so 100 % means done). */
export const percent = (done: number, total: number): string => `${Math.floor(fraction(done, total) * 100)} %`;

/** A p-value: "< 0.001", "0.032", "0.41". */
export function pValue(p: number): string {
  if (!Number.isFinite(p)) return '—';
  if (p < 0.001) return '< 0.001';
  return p < 0.1 ? p.toFixed(3) : p.toFixed(2);
}

/** Radians as degrees, "−37°". */
export const degrees = (rad: number): string => `${Math.round((rad * 180) / Math.PI)}°`.replace('-', '−');
