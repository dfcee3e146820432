/**
 * A colour per algorithm preset: one hue per family (GA reds, EP greens, hill climbers
 * blues and violets…), a lighter or darker shade per member, so twenty-one curves stay
 * tellable apart and related presets look related.
 */

const FAMILY_HUE: Record<string, [number, number]> = {
  // [hue, saturation %]
  RGT: [220, 8],
  GGA: [0, 78],
  SSGA: [24, 90],
  DGA: [45, 92],
  EP1: [140, 62],
  EP2: [172, 70],
  SHC: [205, 85],
  SPHC: [265, 85],
  PGA: [320, 70],
  'CMA-ES': [188, 95],
  'sep-CMA-ES': [300, 85],
};

/** "SPHC-3" → ["SPHC", 3]; "SHC" → ["SHC", 1]. */
export function splitPreset(name: string): [string, number] {
  const m = /^(.*?)-(\d+)$/.exec(name);
  if (m && m[1] !== 'CMA') return [m[1]!, Number(m[2])];
  return [name, 1];
}

const SHADES = [62, 72, 52, 80, 44];

/**
 * A CSS colour for a preset (stable: the same name always gets the same colour). The page
 * draws on a dark background; `on: 'light'` gives the same hue and saturation, darkened so
 * that it reads on white (the report figure), so a preset looks alike in both.
 */
export function presetColor(name: string, opts: { on?: 'dark' | 'light' } = {}): string {
  const [family, member] = splitPreset(name);
  const hs = FAMILY_HUE[family];
  const shade = (l: number): number => (opts.on === 'light' ? Math.round(l * 0.62) : l);
  if (!hs) {
    let h = 0;
    for (let i = 0; i < name.length; i++) h = (h * 31 + name.charCodeAt(i)) % 360;
    return `hsl(${h} 70% ${shade(62)}%)`;
  }
  const light = SHADES[(member - 1) % SHADES.length]!;
  return `hsl(${hs[0]} ${hs[1]}% ${shade(light)}%)`;
}

/** The same colour with an alpha, for bands and fills. */
export const withAlpha = (hsl: string, alpha: number): string => hsl.replace(/\)$/, ` / ${alpha})`);
