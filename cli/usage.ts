/**
 * What the command-line tools share about failing: a problem with the user's input is one
 * line and exit code 2; anything else is a failure with its stack and exit code 1.
 */
import { type ParseArgsConfig, parseArgs } from 'node:util';

type ParseArgsOptionsConfig = NonNullable<ParseArgsConfig['options']>;

/** A problem with the user's input: one line, exit code 2. */
export class UsageError extends Error {}

/**
 * Runs a command's body and turns what it throws into the exit code, printing one line;
 * `parseHint` follows a message about malformed options (e.g. " (see --help)").
 */
export async function runCommand(name: string, body: () => Promise<number>, parseHint = ''): Promise<number> {
  try {
    return await body();
  } catch (error) {
    if (error instanceof UsageError) {
      console.error(`${name}: ${error.message}`);
      return 2;
    }
    const code = (error as { code?: string }).code;
    if (typeof code === 'string' && code.startsWith('ERR_PARSE_ARGS')) {
      console.error(`${name}: ${(error as Error).message.split('\n')[0]}${parseHint}`);
      return 2;
    }
    console.error(`${name}: failed: ${error instanceof Error ? (error.stack ?? error.message) : String(error)}`);
    return 1;
  }
}

/**
 * `parseArgs` (strict) with two checks people need: an option given twice is refused
 * (instead of the last one silently winning), and a value that starts with a dash
 * (`--evals -5`) is taken as the option's value, so that the option's own check can say
 * what is wrong with it.
 */
export function parseOptions<const T extends ParseArgsOptionsConfig>(
  args: string[],
  options: T,
  allowPositionals = false,
): ReturnType<typeof parseArgs<{ args: string[]; options: T; strict: true; allowPositionals: true; tokens: true }>> {
  const joined: string[] = [];
  for (let i = 0; i < args.length; i++) {
    const a = args[i]!;
    const name = a.startsWith('--') && !a.includes('=') ? a.slice(2) : null;
    const next = args[i + 1];
    if (name && options[name]?.type === 'string' && next !== undefined && /^-[\d.]/.test(next)) {
      joined.push(`${a}=${next}`);
      i++;
    } else {
      joined.push(a);
    }
  }
  const parsed = parseArgs({ args: joined, options, strict: true, allowPositionals: true as const, tokens: true });
  if (!allowPositionals && parsed.positionals.length > 0) {
    throw new UsageError(`unexpected argument "${parsed.positionals[0]}"`);
  }
  const seen = new Map<string, string[]>();
  for (const t of parsed.tokens) {
    if (t.kind !== 'option') continue;
    seen.set(t.name, [...(seen.get(t.name) ?? []), t.value ?? '']);
  }
  for (const [name, given] of seen) {
    if (given.length > 1) {
      const shown = options[name]?.type === 'string' ? ` (${given.map((v) => `"${v}"`).join(', ')})` : '';
      throw new UsageError(`--${name} was given ${given.length} times${shown}; give it once`);
    }
  }
  return parsed;
}

/**
 * A whole-number option between `min` and `max`: plain digits, `1e4` or `40_000` are
 * accepted; anything else, negative values included, is refused with the range.
 */
export function intOption(name: string, text: string | undefined, fallback: number, min: number, max: number): number {
  if (text === undefined) return fallback;
  const t = text.trim().replace(/_/g, '');
  const v = /^[+-]?(\d+(\.\d*)?|\.\d+)(e[+-]?\d+)?$/i.test(t) ? Number(t) : Number.NaN;
  const range = `from ${min.toLocaleString('en-US')} to ${max.toLocaleString('en-US')}`;
  if (!Number.isInteger(v)) throw new UsageError(`--${name} must be a whole number ${range}, got "${text}"`);
  if (v < min || v > max) throw new UsageError(`--${name} must be a whole number ${range}, got ${text}`);
  return v;
}
