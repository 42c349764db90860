// Cem Yuksel's HAIR format (.hair, cyHairFile), read and write; training/tress/formats/cyhair.py.
//
// Layout, little endian: a 128-byte header
//     char[4] "HAIR"; u32 hair_count; u32 point_count; u32 arrays (bit flags);
//     u32 default_segments; f32 default_thickness; f32 default_transparency;
//     f32[3] default_color; char[88] info
// then the arrays whose bits are set, in this order:
//     1  u16 segments[hair_count]        (points per strand - 1)
//     2  f32 points[point_count][3]
//     4  f32 thickness[point_count]
//     8  f32 transparency[point_count]
//     16 f32 color[point_count][3]
// Without the segments array every strand has default_segments segments. Tress keeps one width
// per strand: on read, width is each strand's root thickness (or default_thickness for all when
// the file has no thickness array); transparency and colour are size-checked and skipped.

import { assemble } from './assemble';
import { ByteReader } from './binary';
import { FormatError } from './errors';
import { DEFAULT_WIDTH, type Hairstyle, pointCount, strandCount } from './hairstyle';
import { pyBytesRepr, pyFloatRepr } from './pytext';

const SEGMENTS = 1;
const POINTS = 2;
const THICKNESS = 4;
const TRANSPARENCY = 8;
const COLORS = 16;
const HEADER = 128;
const INFO = 'Tress';
const MAX_POINTS = 65536; // u16 segment counts

/** The hairstyle in a .hair file's bytes; `file` only names it in errors. */
export function readCyHair(bytes: Uint8Array, file: string): Hairstyle {
  const reader = new ByteReader(bytes, file);
  reader.require(HEADER, 'the header');
  const view = reader.view;
  const magic = bytes.subarray(0, 4);
  if (String.fromCharCode(...magic) !== 'HAIR') reader.fail(`magic ${pyBytesRepr(magic)} is not b'HAIR'`, 0);
  const n = view.getUint32(4, true);
  const p = view.getUint32(8, true);
  const arrays = view.getUint32(12, true);
  const defaultSegments = view.getUint32(16, true);
  const defaultThickness = view.getFloat32(20, true);
  if (!(arrays & POINTS)) reader.fail(`array flags 0x${arrays.toString(16)} have no points array (bit 2)`, 12);
  if (arrays >>> 5) reader.fail(`array flags 0x${arrays.toString(16)} set unknown bits`, 12);
  // All array sizes follow from the two header counts: check them before reading anything.
  const sizes: [number, number][] = [[SEGMENTS, 2 * n], [POINTS, 12 * p], [THICKNESS, 4 * p],
    [TRANSPARENCY, 4 * p], [COLORS, 12 * p]];
  const need = sizes.reduce((sum, [bit, size]) => sum + (arrays & bit ? size : 0), 0);
  reader.pos = HEADER;
  if (need !== reader.remaining) {
    reader.fail(`declared ${n} strands and ${p} points need ${need} bytes of arrays but the file has `
      + `${reader.remaining} after the header`, 4);
  }
  let counts: Uint32Array;
  if (arrays & SEGMENTS) {
    counts = new Uint32Array(n);
    let total = 0;
    for (let i = 0; i < n; i++) total += counts[i] = view.getUint16(HEADER + 2 * i, true) + 1;
    reader.pos += 2 * n;
    if (total !== p) reader.fail(`the segments array's ${n} strands hold ${total} points but the header declares ${p}`);
  } else {
    // Checked before allocating: n is bounded by the file size only through p. BigInt: n times
    // (default_segments + 1) can pass 2^53, and the reason quotes it.
    const held = BigInt(n) * BigInt(defaultSegments + 1);
    if (held !== BigInt(p)) {
      reader.fail(`${n} strands of ${defaultSegments} default segments hold ${held} points but the header declares ${p}`, 16);
    }
    counts = new Uint32Array(n).fill(defaultSegments + 1);
  }
  const points = reader.finiteFloats(3 * p, 'the points array',
    (i, v) => `non-finite coordinate ${v} (point ${Math.floor(i / 3)}, axis ${'xyz'[i % 3]})`);
  const offsets = new Float64Array(n + 1);
  for (let i = 0; i < n; i++) offsets[i + 1] = offsets[i] + counts[i];
  const width = new Float32Array(n);
  if (arrays & THICKNESS) {
    const thickness = reader.finiteFloats(p, 'the thickness array', (i, v) => `non-finite thickness ${v} at point ${i}`);
    for (let i = 0; i < n; i++) width[i] = thickness[offsets[i]]; // counts are segments + 1 >= 1
  } else {
    if (!Number.isFinite(defaultThickness)) reader.fail(`non-finite default thickness ${pyFloatRepr(defaultThickness)}`, 20);
    width.fill(defaultThickness);
  }
  // Transparency and colour are not kept; their sizes were checked with the header.
  return assemble(file, points, counts, 'byte', { width });
}

/** The .hair bytes of a valid hairstyle: segments, points, and thickness (width repeated over
 * each strand's points) when the strands' widths differ. One width for all (a file read without a
 * thickness array gives that) goes in the header's default thickness instead, and no width
 * DEFAULT_WIDTH, a real hair's: reading and saving a file again keeps its size and its widths.
 *
 * `file` names the destination in the FormatError for a strand of more than 65536 points. */
export function writeCyHair(h: Hairstyle, file: string): Uint8Array {
  const n = strandCount(h);
  const p = pointCount(h);
  for (let s = 0; s < n; s++) {
    const count = h.offsets[s + 1] - h.offsets[s];
    if (count > MAX_POINTS) {
      throw new FormatError(file, null, `strand ${s} has ${count} points; .hair stores at most ${MAX_POINTS} `
        + 'per strand (u16 segment counts)');
    }
  }
  const width = h.width?.length ? h.width : undefined;
  const uniform = width === undefined || width.every((w) => w === width[0]);
  const out = new Uint8Array(HEADER + 2 * n + 12 * p + (uniform ? 0 : 4 * p));
  const view = new DataView(out.buffer);
  out.set([...'HAIR'].map((c) => c.charCodeAt(0)), 0);
  view.setUint32(4, n, true);
  view.setUint32(8, p, true);
  view.setUint32(12, SEGMENTS | POINTS | (uniform ? 0 : THICKNESS), true);
  // The thickness, then cyHairFile's defaults: 0 segments, transparency 0, white.
  view.setUint32(16, 0, true);
  [width !== undefined && uniform ? width[0] : DEFAULT_WIDTH, 0, 1, 1, 1].forEach((v, i) => view.setFloat32(20 + 4 * i, v, true));
  out.set([...INFO].map((c) => c.charCodeAt(0)), 40);
  let at = HEADER;
  for (let s = 0; s < n; s++, at += 2) view.setUint16(at, h.offsets[s + 1] - h.offsets[s] - 1, true);
  for (let i = 0; i < 3 * p; i++, at += 4) view.setFloat32(at, h.points[i], true);
  if (!uniform) {
    for (let s = 0; s < n; s++) {
      for (let q = h.offsets[s]; q < h.offsets[s + 1]; q++, at += 4) view.setFloat32(at, width[s], true);
    }
  }
  return out;
}
