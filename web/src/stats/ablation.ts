/**
 * An ablation against its base study (docs/MODEL.md §5.8, §6): the presets that take the
 * option were run again with it changed, on seeds the base study also ran. Each preset is
 * compared with its own base runs of those seeds, and all presets are ranked with the
 * ablated ones substituted, which shows whether the option decides an ordering.
 */
import { varghaDelaneyA } from './effect';
import { holm } from './holm';
import { mannWhitneyU, mean, median } from './index';
import { kendallTauB } from './kendall';
import { snapTies } from './ties';

/** A run's final best, as a study stores it. */
export interface RunFinal {
  preset: string;
  seed: number;
  best: number;
}

/** One ablated preset against its base runs. */
export interface AblatedPreset {
  preset: string;
  base: { mean: number; median: number };
  ablated: { mean: number; median: number };
  /** Two-sided Mann–Whitney U, raw and Holm-adjusted over the ablated presets. */
  p: number;
  holm: number;
  /** A12 of the ablated runs over the base runs. */
  a12: number;
}

/** A preset whose rank (by mean, 1 = best) differs with the ablation. */
export interface RankChange {
  preset: string;
  from: number;
  to: number;
}

export interface AblationComparison {
  /** The seeds compared: those of the ablation study, all present in the base study. */
  seeds: number[];
  presets: AblatedPreset[];
  /** Every base preset ranked by mean over those seeds, before and with the ablation. */
  baseRanking: string[];
  ablatedRanking: string[];
  moved: RankChange[];
  /** Kendall's τ-b between the two orderings' means (1: nothing moved). */
  tau: number;
  /**
   * Pairs of presets whose verdict differs (Mann–Whitney, Holm over all pairs, adjusted
   * p < 0.05, and which side is ahead by median) between the base and the substituted runs.
   */
  verdicts: VerdictChange[];
  /** Pairs significant after Holm, in the base runs and with the ablation. */
  significant: { base: number; ablated: number; pairs: number };
}

/** One pair's verdict before and with the ablation: the preset ahead, or null for no difference. */
export interface VerdictChange {
  pair: [string, string];
  base: string | null;
  ablated: string | null;
}

/** Per pair of `names` (i < j): the preset significantly ahead after Holm, or null. */
function verdictsOf(names: string[], finals: (name: string) => number[]): (string | null)[] {
  const pairs: [number, number][] = [];
  names.forEach((_, i) => {
    for (let j = i + 1; j < names.length; j++) pairs.push([i, j]);
  });
  const adjusted = holm(pairs.map(([i, j]) => mannWhitneyU(finals(names[i]!), finals(names[j]!)).p));
  return pairs.map(([i, j], k) => {
    if (!(adjusted[k]! < 0.05)) return null;
    return median(finals(names[i]!)) >= median(finals(names[j]!)) ? names[i]! : names[j]!;
  });
}

/**
 * Compare `ablated` runs with the `base` runs of the same presets and seeds. Throws with a
 * message naming what is missing when a preset or seed of the ablation is not in the base.
 */
export function compareAblation(base: readonly RunFinal[], ablated: readonly RunFinal[]): AblationComparison {
  const seeds = [...new Set(ablated.map((r) => r.seed))].sort((a, b) => a - b);
  const names = [...new Set(base.map((r) => r.preset))];
  const finals = (runs: readonly RunFinal[], preset: string): number[] =>
    seeds.flatMap((seed) => runs.filter((r) => r.preset === preset && r.seed === seed).map((r) => r.best));
  const ablatedNames = [...new Set(ablated.map((r) => r.preset))];
  for (const name of ablatedNames) {
    const have = finals(base, name).length;
    if (have < finals(ablated, name).length)
      throw new Error(`the base study has ${have} of the ${finals(ablated, name).length} runs of ${name} on seeds ${seeds.join(', ')}`);
  }
  const tests = ablatedNames.map((name) => mannWhitneyU(finals(ablated, name), finals(base, name)).p);
  const adjusted = holm(tests);
  const presets = ablatedNames.map((name, i) => {
    const [b, a] = [finals(base, name), finals(ablated, name)];
    return {
      preset: name,
      base: { mean: mean(b), median: median(b) },
      ablated: { mean: mean(a), median: median(a) },
      p: tests[i]!,
      holm: adjusted[i]!,
      a12: varghaDelaneyA(a, b),
    };
  });
  // Means equal up to rounding tie (presets whose runs all end on one plateau).
  const rawBase = names.map((n) => mean(finals(base, n)));
  const baseMeans = Array.from(snapTies([rawBase])[0]!);
  const ablatedMeans = Array.from(snapTies([names.map((n, i) => (ablatedNames.includes(n) ? mean(finals(ablated, n)) : rawBase[i]!))])[0]!);
  const ranking = (means: number[]): string[] =>
    names
      .map((n, i) => ({ n, m: means[i]! }))
      .sort((x, y) => y.m - x.m || names.indexOf(x.n) - names.indexOf(y.n))
      .map((x) => x.n);
  const [baseRanking, ablatedRanking] = [ranking(baseMeans), ranking(ablatedMeans)];
  const moved = names
    .map((preset) => ({ preset, from: baseRanking.indexOf(preset) + 1, to: ablatedRanking.indexOf(preset) + 1 }))
    .filter((c) => c.from !== c.to)
    .sort((x, y) => x.to - y.to);
  const substituted = (n: string): number[] => (ablatedNames.includes(n) ? finals(ablated, n) : finals(base, n));
  const before = verdictsOf(names, (n) => finals(base, n));
  const after = verdictsOf(names, substituted);
  const pairNames: [string, string][] = [];
  names.forEach((x, i) => {
    for (const y of names.slice(i + 1)) pairNames.push([x, y]);
  });
  const verdicts = pairNames.map((pair, k) => ({ pair, base: before[k]!, ablated: after[k]! })).filter((v) => v.base !== v.ablated);
  const count = (v: (string | null)[]): number => v.filter((x) => x !== null).length;
  return {
    seeds,
    presets,
    baseRanking,
    ablatedRanking,
    moved,
    tau: kendallTauB(baseMeans, ablatedMeans),
    verdicts,
    significant: { base: count(before), ablated: count(after), pairs: pairNames.length },
  };
}
