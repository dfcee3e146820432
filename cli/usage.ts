/**
 * What the command-line tools share about failing: a problem with the user's input is one
 * line and exit code 2; anything else is a failure with its stack and exit code 1.
 */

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
