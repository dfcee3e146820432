/**
 * FNV-1a 64-bit over the little-endian bytes of f64 values: the same fingerprint as
 * `evomotion_core::scenario::fnv1a_f64`, so goldens compare across Rust and WASM.
 */
export function fnv1aF64(values: Float64Array | number[]): string {
  const data = values instanceof Float64Array ? values : Float64Array.from(values);
  const view = new DataView(data.buffer, data.byteOffset, data.byteLength);
  const prime = 0x100000001b3n;
  const mask = (1n << 64n) - 1n;
  let h = 0xcbf29ce484222325n;
  for (let i = 0; i < data.byteLength; i++) {
    h ^= BigInt(view.getUint8(i));
    h = (h * prime) & mask;
  }
  return h.toString(16).padStart(16, '0');
}

/** The 16 hex digits of an f64's bit pattern, as the Rust goldens write them. */
export function f64Bits(x: number): string {
  const view = new DataView(new ArrayBuffer(8));
  view.setFloat64(0, x);
  return view.getBigUint64(0).toString(16).padStart(16, '0');
}
