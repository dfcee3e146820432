/**
 * Shareable links: the whole configuration in the URL.
 *
 *     https://host/path/#share=v<SCHEMA_VERSION>.<base64url(deflate-raw(UTF-8 JSON))>
 *
 * The JSON is a {@link SharedState} (see ./schema.ts) with the genome, if any, as
 * base64url little-endian doubles (exact bits). The payload lives in the fragment, so it
 * never reaches a server and no server caps its length; we cap it ourselves
 * ({@link LIMITS}).
 *
 * {@link decodeShareUrl} never throws and never evaluates anything: a malformed,
 * truncated, oversized or hostile link gives `{ok: false, error}` with a sentence for the
 * user. Runtime-agnostic (no DOM): the Node CLI imports it.
 */
import { deflateSync, inflateSync, strFromU8, strToU8 } from 'fflate';
import { Base64Error, decodeBase64Url, decodeGenome, encodeBase64Url, encodeGenome } from './base64url';
import { LIMITS, SCHEMA_VERSION, parseSharedState, type SharedState } from './schema';
import { migrate } from './versioning';

export type { SharedState } from './schema';

export type DecodeResult = { ok: true; value: SharedState } | { ok: false; error: string };

/** Name of the fragment (or query) parameter that carries the payload. */
export const SHARE_PARAM = 'share';

export class ShareEncodeError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'ShareEncodeError';
  }
}

/** The payload alone, `v<SCHEMA_VERSION>.<base64url>` (what the link carries after `#share=`). */
export function encodeSharePayload(state: SharedState): string {
  const checked = parseSharedState(state);
  if (!checked.ok) throw new ShareEncodeError(`this configuration cannot be shared: ${checked.error}`);
  const { genome, ...rest } = checked.value;
  const wire: Record<string, unknown> = { ...rest };
  if (genome) wire.genome = encodeGenome(genome);
  const bytes = deflateSync(strToU8(JSON.stringify(wire)), { level: 9 });
  return `v${SCHEMA_VERSION}.${encodeBase64Url(bytes)}`;
}

/**
 * A link to `baseUrl` (any existing fragment is replaced) that restores `state`.
 * Throws {@link ShareEncodeError} if the state is not valid or the link would be longer
 * than {@link LIMITS.maxUrlLength}.
 */
export function encodeShareUrl(state: SharedState, baseUrl: string): string {
  const hash = baseUrl.indexOf('#');
  const base = hash >= 0 ? baseUrl.slice(0, hash) : baseUrl;
  const url = `${base}#${SHARE_PARAM}=${encodeSharePayload(state)}`;
  if (url.length > LIMITS.maxUrlLength) {
    throw new ShareEncodeError(`the link would be ${url.length} characters long; links are capped at ${LIMITS.maxUrlLength}`);
  }
  return url;
}

/** True when `url` carries a share payload at all (so a plain visit is not an error). */
export function hasSharePayload(url: string): boolean {
  return typeof url === 'string' && findPayload(url.slice(0, LIMITS.maxUrlLength + 1)) !== null;
}

const fail = (error: string): DecodeResult => ({ ok: false, error });

/**
 * Decodes a link (a full URL, its fragment, or the bare `v2.…` payload). Never throws.
 */
export function decodeShareUrl(url: string): DecodeResult {
  try {
    return decode(url);
  } catch (error) {
    // Nothing below should throw; if something does, it is still only a bad link.
    return fail(`The link could not be read (${error instanceof Error ? error.message : String(error)}).`);
  }
}

const tooLarge = (): string => `The link's configuration is too large (more than ${LIMITS.maxJsonBytes} bytes once unpacked).`;
const DAMAGED = 'The link is damaged or incomplete — it may have been cut off when it was copied.';

function decode(url: string): DecodeResult {
  if (typeof url !== 'string') return fail('The link is not text.');
  if (url.length > LIMITS.maxUrlLength) {
    return fail(`The link is too long (${url.length} characters; the limit is ${LIMITS.maxUrlLength}).`);
  }
  const payload = findPayload(url);
  if (payload === null) return fail('The link holds no EvoMotion configuration (it has no #share=… part).');
  const m = /^v(\d{1,6})\.(.*)$/s.exec(payload);
  if (!m) return fail(`The link holds no configuration of a known format (it should start with #share=v${SCHEMA_VERSION}.).`);
  const version = Number(m[1]);
  const body = m[2]!;
  if (version > SCHEMA_VERSION || version < 1) {
    const migrated = migrate(version, null);
    if (!migrated.ok) return fail(`The link cannot be opened: ${migrated.error}.`);
  }
  if (body.length === 0) return fail(DAMAGED);
  let compressed: Uint8Array;
  try {
    compressed = decodeBase64Url(body);
  } catch (error) {
    return fail(`The link is damaged: ${error instanceof Base64Error ? error.message : 'it is not base64url'}.`);
  }
  if (compressed.length === 0) return fail(DAMAGED);
  let jsonBytes: Uint8Array;
  try {
    // A fixed output buffer one byte over the cap: inflating never allocates more, and a
    // full buffer means the content is too large (a compression bomb stops here).
    const out = new Uint8Array(LIMITS.maxJsonBytes + 1);
    jsonBytes = inflateSync(compressed, { out });
  } catch (error) {
    // A stored block that overflows the buffer surfaces as a RangeError.
    if (error instanceof RangeError) return fail(tooLarge());
    return fail(DAMAGED);
  }
  if (jsonBytes.length > LIMITS.maxJsonBytes) {
    return fail(tooLarge());
  }
  let text: string;
  try {
    text = strictUtf8(jsonBytes);
  } catch {
    return fail(DAMAGED);
  }
  let json: unknown;
  try {
    json = JSON.parse(text);
  } catch {
    return fail(DAMAGED);
  }
  const migrated = migrate(version, json);
  if (!migrated.ok) return fail(`The link cannot be opened: ${migrated.error}.`);
  const wire = migrated.value as Record<string, unknown>;
  let value: Record<string, unknown> = wire;
  if ('genome' in wire) {
    if (typeof wire.genome !== 'string') return fail('The link is invalid: its genome is not in the link format.');
    try {
      value = { ...wire, genome: decodeGenome(wire.genome, LIMITS.maxGenes) };
    } catch (error) {
      return fail(`The link's controller is damaged: ${error instanceof Error ? error.message : 'unreadable'}.`);
    }
  }
  const parsed = parseSharedState(value);
  if (!parsed.ok) return fail(`The link is invalid: ${parsed.error}.`);
  return parsed;
}

/** The `share` parameter from the fragment (preferred) or the query, or a bare payload. */
function findPayload(url: string): string | null {
  const trimmed = url.trim();
  if (/^v\d/.test(trimmed)) return trimmed;
  const fromParams = (part: string): string | null => {
    for (const pair of part.split('&')) {
      const eq = pair.indexOf('=');
      if (eq >= 0 && pair.slice(0, eq) === SHARE_PARAM) return safeDecodeComponent(pair.slice(eq + 1));
    }
    return null;
  };
  const hash = trimmed.indexOf('#');
  if (hash >= 0) {
    const found = fromParams(trimmed.slice(hash + 1));
    if (found !== null) return found;
  }
  const query = trimmed.indexOf('?');
  if (query >= 0) return fromParams(trimmed.slice(query + 1, hash > query ? hash : undefined));
  return null;
}

function safeDecodeComponent(s: string): string {
  // base64url and the "v2." prefix need no escaping; a percent sign would be a mangled link.
  if (!s.includes('%')) return s;
  try {
    return decodeURIComponent(s);
  } catch {
    return s;
  }
}

/** UTF-8 → string, refusing invalid sequences (fflate's decoder is lenient). */
function strictUtf8(bytes: Uint8Array): string {
  if (typeof TextDecoder === 'function') return new TextDecoder('utf-8', { fatal: true }).decode(bytes);
  return strFromU8(bytes);
}
