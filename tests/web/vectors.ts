// Reading tests/vectors/*.json, the cross-language vectors Python writes (`tress vectors`).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

export const ROOT = fileURLToPath(new URL('../../', import.meta.url));

export interface Encoded {
  dtype: 'float32' | 'float64' | 'uint32';
  shape: number[];
  base64: string;
}

type TypedArray = Float32Array | Float64Array | Uint32Array;

/** An encoded array as a typed array (little-endian bytes, as Python wrote them). */
export function decode(entry: Encoded): TypedArray {
  const bytes = Buffer.from(entry.base64, 'base64');
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  switch (entry.dtype) {
    case 'float32': return new Float32Array(buffer);
    case 'float64': return new Float64Array(buffer);
    case 'uint32': return new Uint32Array(buffer);
  }
}

export function readVectors<T>(name: string): T {
  return JSON.parse(readFileSync(`${ROOT}tests/vectors/${name}`, 'utf8')) as T;
}

/** Largest |a - b| over two equally long arrays. */
export function maxAbsDiff(a: ArrayLike<number>, b: ArrayLike<number>): number {
  if (a.length !== b.length) throw new Error(`length ${a.length} != ${b.length}`);
  let worst = 0;
  for (let i = 0; i < a.length; i++) worst = Math.max(worst, Math.abs(a[i] - b[i]));
  return worst;
}
