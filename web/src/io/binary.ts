// Bounded little-endian reading shared by the .data, .hair, .bin and .tfx readers. Every read
// checks the bytes that remain before it parses or allocates, so a header that declares 2^31
// strands in a 20-byte file fails at once instead of allocating gigabytes.

import { FormatError } from './errors';
import { pyFloatRepr } from './pytext';

/** A cursor over a file's bytes that names the file and byte offset in every error. */
export class ByteReader {
  readonly bytes: Uint8Array;
  readonly view: DataView;
  readonly file: string;
  pos = 0;

  constructor(bytes: Uint8Array, file: string) {
    this.bytes = bytes;
    this.view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    this.file = file;
  }

  get remaining(): number {
    return this.bytes.length - this.pos;
  }

  fail(reason: string, offset: number = this.pos): never {
    throw new FormatError(this.file, offset, reason);
  }

  /** Fail unless nBytes remain after the cursor; `what` names the thing to be read. */
  require(nBytes: number, what: string): void {
    if (nBytes > this.remaining) {
      this.fail(`need ${nBytes} bytes for ${what} but the file has ${this.remaining} left`);
    }
  }

  /** (count) little-endian float32 at the cursor, then advance; fails on the first non-finite
   * one, `describe(i, value)` wording the reason. */
  finiteFloats(count: number, what: string, describe: (i: number, value: string) => string): Float32Array {
    this.require(4 * count, what);
    const out = new Float32Array(count);
    for (let i = 0; i < count; i++) {
      const at = this.pos + 4 * i;
      out[i] = this.view.getFloat32(at, true);
      if (!Number.isFinite(out[i])) this.fail(describe(i, pyFloatRepr(out[i])), at);
    }
    this.pos += 4 * count;
    return out;
  }
}

/** Strands of a file laid out as int32 n; per strand int32 k then k x F float32. */
export interface CountedStrands {
  points: Float32Array; // (P * 3) the first three floats of every point
  counts: Uint32Array; // (N) points per strand
  starts: Float64Array; // (N) byte offset of each strand's count
}

/** Parse the USC-HairSalon (.data, F = 3) / CT2Hair (.bin, F = 7) layout.
 *
 * The first pass reads only the counts and stops at the first one that does not fit in the
 * bytes left; points are allocated and read once all counts are known to fit. */
export function readCountedStrands(bytes: Uint8Array, file: string, floatsPerPoint: number): CountedStrands {
  const reader = new ByteReader(bytes, file);
  reader.require(4, 'the strand count');
  const n = reader.view.getInt32(0, true);
  reader.pos = 4;
  if (n < 0) reader.fail(`negative strand count ${n}`, 0);
  if (4 * n > reader.remaining) {
    reader.fail(`declared ${n} strands need at least ${4 * n} bytes but the file has ${reader.remaining} left`, 0);
  }
  const counts = new Uint32Array(n);
  const starts = new Float64Array(n);
  const size = bytes.length;
  const stride = 4 * floatsPerPoint;
  let pos = 4;
  let total = 0;
  for (let i = 0; i < n; i++) {
    if (pos + 4 > size) reader.fail(`strand ${i}: the point count needs 4 bytes but the file has ${size - pos} left`, pos);
    const k = reader.view.getInt32(pos, true);
    if (k < 0) reader.fail(`strand ${i}: negative point count ${k}`, pos);
    if (k * stride > size - pos - 4) {
      reader.fail(`strand ${i}: declared ${k} points need ${k * stride} bytes but the file has ${size - pos - 4} left`, pos);
    }
    counts[i] = k;
    starts[i] = pos;
    pos += 4 + k * stride;
    total += k;
  }
  if (pos !== size) reader.fail(`${size - pos} unexpected bytes after the last strand`, pos);
  const points = new Float32Array(3 * total);
  let j = 0; // point index over the whole file
  for (let i = 0; i < n; i++) {
    for (let q = 0; q < counts[i]; q++, j++) {
      for (let c = 0; c < 3; c++) {
        const at = starts[i] + 4 + stride * q + 4 * c;
        const value = reader.view.getFloat32(at, true);
        if (!Number.isFinite(value)) {
          reader.fail(`non-finite coordinate ${pyFloatRepr(value)} (point ${j}, axis ${'xyz'[c]})`, at);
        }
        points[3 * j + c] = value;
      }
    }
  }
  return { points, counts, starts };
}
