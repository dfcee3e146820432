/**
 * base64url (RFC 4648 §5, no padding) for bytes, strict on decode, and the genome's
 * exact binary form (IEEE-754 little-endian doubles). Runtime-agnostic.
 */

const ALPHABET = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_';
const LOOKUP = (() => {
  const t = new Int16Array(128).fill(-1);
  for (let i = 0; i < ALPHABET.length; i++) t[ALPHABET.charCodeAt(i)] = i;
  return t;
})();

export function encodeBase64Url(bytes: Uint8Array): string {
  let out = '';
  let i = 0;
  for (; i + 2 < bytes.length; i += 3) {
    const n = (bytes[i]! << 16) | (bytes[i + 1]! << 8) | bytes[i + 2]!;
    out += ALPHABET[(n >> 18) & 63]! + ALPHABET[(n >> 12) & 63]! + ALPHABET[(n >> 6) & 63]! + ALPHABET[n & 63]!;
  }
  const rest = bytes.length - i;
  if (rest === 1) {
    const n = bytes[i]! << 16;
    out += ALPHABET[(n >> 18) & 63]! + ALPHABET[(n >> 12) & 63]!;
  } else if (rest === 2) {
    const n = (bytes[i]! << 16) | (bytes[i + 1]! << 8);
    out += ALPHABET[(n >> 18) & 63]! + ALPHABET[(n >> 12) & 63]! + ALPHABET[(n >> 6) & 63]!;
  }
  return out;
}

export class Base64Error extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'Base64Error';
  }
}

/** Decodes base64url without padding; throws {@link Base64Error} on any other character or length. */
export function decodeBase64Url(text: string): Uint8Array {
  // A foreign character is the more useful message, so look for one before the length.
  for (let i = 0; i < text.length; i++) {
    const c = text.charCodeAt(i);
    if (c >= 128 || LOOKUP[c]! < 0) throw new Base64Error(`character ${i + 1} (${JSON.stringify(text[i])}) is not base64url`);
  }
  if (text.length % 4 === 1) throw new Base64Error(`its length ${text.length} is impossible for base64url`);
  const out = new Uint8Array(Math.floor((text.length * 3) / 4));
  let o = 0;
  let acc = 0;
  let bits = 0;
  for (let i = 0; i < text.length; i++) {
    const c = text.charCodeAt(i);
    const d = LOOKUP[c]!;
    acc = (acc << 6) | d;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out[o++] = (acc >> bits) & 0xff;
      acc &= (1 << bits) - 1;
    }
  }
  return out.subarray(0, o);
}

/** Genes as little-endian doubles, base64url: the exact bits, whatever the values. */
export function encodeGenome(genome: ArrayLike<number>): string {
  const bytes = new Uint8Array(genome.length * 8);
  const view = new DataView(bytes.buffer);
  for (let i = 0; i < genome.length; i++) view.setFloat64(i * 8, genome[i]!, true);
  return encodeBase64Url(bytes);
}

/** Inverse of {@link encodeGenome}; throws {@link Base64Error} on a length that is not whole doubles. */
export function decodeGenome(text: string, maxGenes: number): number[] {
  // 8 bytes per gene → 32 base64 characters per 3 genes; check before decoding.
  if (text.length > Math.ceil((maxGenes * 8 * 4) / 3) + 4) throw new Base64Error(`it holds more than ${maxGenes} genes`);
  const bytes = decodeBase64Url(text);
  if (bytes.length % 8 !== 0) throw new Base64Error(`its ${bytes.length} bytes are not a whole number of genes`);
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const out = new Array<number>(bytes.length / 8);
  for (let i = 0; i < out.length; i++) out[i] = view.getFloat64(i * 8, true);
  return out;
}
