// PLY strands (.ply), read and write; training/tress/formats/ply.py.
//
// Read, in ascii, binary_little_endian and binary_big_endian, one of three layouts:
// 1. hapPLY strands (cyHair / hairutil): element vertex (x y z, any other properties ignored),
//    element strand with an integer `nsegs` (points - 1 per strand, strands' vertices back to
//    back), usually followed by the edges, which are then not needed.
// 2. vertex + edge (Blender's loose edges, Tress's writer): element edge with integer `vertex1`
//    `vertex2`; strands are edge chains in file order (see edges.ts).
// 3. vertex only, a fixed number of points per strand (HAAR): pass pointsPerStrand, or leave it
//    out to use 100 when the vertex count is a multiple of 100.
// Every element's declared size is checked against the bytes (binary) or lines (ascii) left
// before its rows are read. List properties are skipped in ascii and in binary elements after
// the ones needed; elsewhere (or in vertex/strand/edge) they are refused, since their rows have
// no fixed size. Ascii bodies are read one row per line, as every PLY writer lays them out.
// Errors give a byte offset in binary files and a 1-based line number in the header and in
// ascii bodies.
// Write: vertex (float x y z) + edge (int vertex1 vertex2), binary little endian, or ascii
// (%.9g: exact for float32) -- the layout Blender imports as loose edges.

import { assemble } from './assemble';
import { chainEdges } from './edges';
import { FormatError, type Unit } from './errors';
import { type Hairstyle, pointCount, strandCount } from './hairstyle';
import { formatPoint } from './printf';
import { pyBytesRepr, pyFloat, pyFloatRepr, pyListRepr, pySplit, pyStrRepr, pyStrip } from './pytext';
import { TextBytes, WriteProgress } from './text';

type Dtype = 'i1' | 'u1' | 'i2' | 'u2' | 'i4' | 'u4' | 'f4' | 'f8';

// Maps, not object literals: a token such as "constructor" must not find a prototype member.
const TYPES = new Map<string, Dtype>([
  ['char', 'i1'], ['int8', 'i1'], ['uchar', 'u1'], ['uint8', 'u1'],
  ['short', 'i2'], ['int16', 'i2'], ['ushort', 'u2'], ['uint16', 'u2'],
  ['int', 'i4'], ['int32', 'i4'], ['uint', 'u4'], ['uint32', 'u4'],
  ['float', 'f4'], ['float32', 'f4'], ['double', 'f8'], ['float64', 'f8'],
]);
const SIZES: Record<Dtype, number> = { i1: 1, u1: 1, i2: 2, u2: 2, i4: 4, u4: 4, f4: 4, f8: 8 };
type Getter = (view: DataView, at: number, little: boolean) => number;
const GETTERS: Record<Dtype, Getter> = {
  i1: (v, at) => v.getInt8(at), u1: (v, at) => v.getUint8(at),
  i2: (v, at, le) => v.getInt16(at, le), u2: (v, at, le) => v.getUint16(at, le),
  i4: (v, at, le) => v.getInt32(at, le), u4: (v, at, le) => v.getUint32(at, le),
  f4: (v, at, le) => v.getFloat32(at, le), f8: (v, at, le) => v.getFloat64(at, le),
};
type Encoding = 'ascii' | 'little' | 'big';
const ENCODINGS = new Map<string, Encoding>([
  ['ascii', 'ascii'], ['binary_little_endian', 'little'], ['binary_big_endian', 'big'],
]);
const NEEDED = ['vertex', 'strand', 'edge'];
const DEFAULT_POINTS_PER_STRAND = 100; // HAAR's resampled strands

interface Property { name: string; dtype: Dtype; isList: boolean }

interface Element {
  name: string;
  count: bigint; // as declared: it may be absurd until checked against the file
  properties: Property[];
  line: number; // header line that declares it
}

/** One element's rows: columns by property name, and where row i's property lies. */
interface Table {
  columns: Map<string, Float64Array>;
  base: number; // byte offset (binary) or line (ascii) of row 0
  rowSize: number; // bytes per row (binary) or 1 line (ascii)
  fieldOffsets: Map<string, number>; // byte offset of each property in a row (0 in ascii)
  dtypes: Map<string, Dtype>;
}

function location(table: Table, row: number, name: string): number {
  return table.base + row * table.rowSize + (table.fieldOffsets.get(name) as number);
}

/** The hairstyle in a .ply file's bytes; `file` only names it in errors.
 *
 * pointsPerStrand: strand length for vertex-only files (layout 3). */
export function readPly(bytes: Uint8Array, file: string, pointsPerStrand?: number): Hairstyle {
  const header = parseHeader(bytes, file);
  const unit: Unit = header.encoding === 'ascii' ? 'line' : 'byte';
  const tables = header.encoding === 'ascii'
    ? readAscii(bytes, file, header.elements, header.bodyAt, header.bodyLine)
    : readBinary(bytes, file, header.elements, header.bodyAt, header.encoding === 'little');
  const vertex = tables.get('vertex');
  if (!vertex) throw new FormatError(file, header.bodyLine - 1, 'no vertex element before end_header', 'line');
  const axes = [...'xyz'].map((axis) => {
    const column = vertex.columns.get(axis);
    if (!column) throw new FormatError(file, vertex.base, `the vertex element has no ${axis} property`, unit);
    return column;
  });
  const n = axes[0].length;
  const xyz = new Float32Array(3 * n);
  for (let row = 0; row < n; row++) {
    for (let c = 0; c < 3; c++) {
      xyz[3 * row + c] = axes[c][row];
      if (!Number.isFinite(xyz[3 * row + c])) {
        throw new FormatError(file, location(vertex, row, 'xyz'[c]), `coordinate ${pyFloatRepr(axes[c][row])} `
          + `(vertex ${row}, axis ${'xyz'[c]}) is not a finite float32`, unit);
      }
    }
  }
  const strand = tables.get('strand');
  if (strand) return strandsFromNsegs(file, xyz, vertex, strand, unit);
  const edge = tables.get('edge');
  if (edge) return strandsFromEdges(file, xyz, edge, unit);
  return strandsFixed(file, xyz, vertex, pointsPerStrand, unit);
}

function strandsFromNsegs(file: string, xyz: Float32Array, vertex: Table, strand: Table, unit: Unit): Hairstyle {
  const nsegs = strand.columns.get('nsegs');
  if (!nsegs) throw new FormatError(file, strand.base, 'the strand element has no nsegs property', unit);
  const bad = nsegs.findIndex((v) => !(Number.isFinite(v) && v >= 0)); // negative, NaN or inf
  if (bad >= 0) {
    throw new FormatError(file, location(strand, bad, 'nsegs'), `strand ${bad}: nsegs `
      + `${printed(strand, 'nsegs', nsegs[bad])} is not a count`, unit);
  }
  // Python casts nsegs to int64, which truncates a float-typed column.
  const counts = Float64Array.from(nsegs, (v) => Math.trunc(v) + 1);
  const total = counts.reduce((sum, c) => sum + c, 0);
  if (total !== xyz.length / 3) {
    throw new FormatError(file, strand.base, `${counts.length} strands of nsegs + 1 points hold ${total} points `
      + `but there are ${xyz.length / 3} vertices`, unit);
  }
  return assemble(file, xyz, counts, unit);
}

function strandsFromEdges(file: string, xyz: Float32Array, edge: Table, unit: Unit): Hairstyle {
  const nVertices = xyz.length / 3;
  const ends = ['vertex1', 'vertex2'].map((name) => {
    const column = edge.columns.get(name);
    if (!column) throw new FormatError(file, edge.base, `the edge element has no ${name} property`, unit);
    // NaN too (a float-typed column).
    const bad = column.findIndex((v) => !(v >= 0 && v < nVertices));
    if (bad >= 0) {
      throw new FormatError(file, location(edge, bad, name), `edge ${bad}: ${name} ${printed(edge, name, column[bad])} `
        + `but there are ${nVertices} vertices`, unit);
    }
    return column.map(Math.trunc); // Python casts to int64, which truncates float-typed indices
  });
  const chains = chainEdges(ends[0], ends[1]);
  const points = new Float32Array(3 * chains.index.length);
  chains.index.forEach((v, j) => points.set(xyz.subarray(3 * v, 3 * v + 3), 3 * j));
  return assemble(file, points, chains.counts, unit);
}

function strandsFixed(file: string, xyz: Float32Array, vertex: Table, pointsPerStrand: number | undefined,
  unit: Unit): Hairstyle {
  const nVertices = xyz.length / 3;
  if (pointsPerStrand === undefined && nVertices % DEFAULT_POINTS_PER_STRAND) {
    // Python's wording, which names its option: pointsPerStrand here.
    throw new FormatError(file, vertex.base, `vertex-only PLY with ${nVertices} vertices, not a multiple of `
      + `${DEFAULT_POINTS_PER_STRAND}: pass points_per_strand`, unit);
  }
  const k = pointsPerStrand ?? DEFAULT_POINTS_PER_STRAND;
  if (!Number.isInteger(k) || k < 2 || nVertices % k) {
    throw new FormatError(file, vertex.base, `vertex-only PLY with ${nVertices} vertices cannot hold strands of `
      + `${k} points`, unit);
  }
  const counts = new Float64Array(nVertices / k).fill(k);
  return assemble(file, xyz, counts, unit);
}

/** A column value as Python prints it in a reason: a numpy integer, or a float as float64. */
function printed(table: Table, name: string, v: number): string {
  return (table.dtypes.get(name) as Dtype)[0] === 'f' ? pyFloatRepr(v) : String(v);
}

// ---------------------------------------------------------------------------------- header
interface Header {
  encoding: Encoding;
  elements: Element[];
  bodyAt: number; // byte offset of the body
  bodyLine: number; // the body's first line number
}

function parseHeader(bytes: Uint8Array, file: string): Header {
  if (bytes.length < 3 || bytes[0] !== 0x70 || bytes[1] !== 0x6c || bytes[2] !== 0x79) {
    throw new FormatError(file, 0, `magic ${pyBytesRepr(bytes.subarray(0, 3))} is not b'ply'`);
  }
  const end = indexOf(bytes, 'end_header');
  if (end < 0) throw new FormatError(file, 0, 'no end_header line');
  const newline = bytes.indexOf(0x0a, end);
  const bodyAt = newline < 0 ? bytes.length : newline + 1;
  const nonAscii = bytes.subarray(0, bodyAt).findIndex((b) => b >= 0x80);
  if (nonAscii >= 0) throw new FormatError(file, nonAscii, 'non-ascii byte in the header');
  const lines = new TextDecoder().decode(bytes.subarray(0, bodyAt)).split('\n');
  if (pyStrip(lines[0]) !== 'ply') {
    throw new FormatError(file, 1, `first line ${pyStrRepr(pyStrip(lines[0]))} is not 'ply'`, 'line');
  }
  let encoding: Encoding | undefined;
  const elements: Element[] = [];
  for (let i = 1; i < lines.length; i++) {
    const line = lines[i];
    const lineNo = i + 1;
    const tokens = pySplit(line);
    if (tokens.length === 0 || tokens[0] === 'comment' || tokens[0] === 'obj_info') continue;
    if (tokens[0] === 'format') {
      const chosen = ENCODINGS.get(tokens[1]);
      if (tokens.length !== 3 || !chosen || tokens[2] !== '1.0') throw headerError(file, lineNo, line, 'unsupported format line');
      encoding = chosen;
    } else if (tokens[0] === 'element') {
      if (tokens.length !== 3 || !/^[0-9]+$/.test(tokens[2])) {
        throw headerError(file, lineNo, line, "bad element line; expected 'element <name> <count>'");
      }
      if (elements.some((e) => e.name === tokens[1])) throw headerError(file, lineNo, line, 'duplicate element');
      elements.push({ name: tokens[1], count: BigInt(tokens[2]), properties: [], line: lineNo });
    } else if (tokens[0] === 'property') {
      const element = elements.at(-1);
      if (!element) throw headerError(file, lineNo, line, 'property before any element');
      let property: Property;
      if (tokens[1] === 'list') {
        const [, , countType, itemType, name] = tokens;
        if (tokens.length !== 5 || !TYPES.has(countType) || !TYPES.has(itemType)) {
          throw headerError(file, lineNo, line, "bad list property; expected 'property list <type> <type> <name>'");
        }
        property = { name, dtype: TYPES.get(itemType) as Dtype, isList: true };
      } else {
        const dtype = TYPES.get(tokens[1]);
        if (tokens.length !== 3 || !dtype) {
          throw headerError(file, lineNo, line, "bad property; expected 'property <type> <name>'");
        }
        property = { name: tokens[2], dtype, isList: false };
      }
      if (element.properties.some((p) => p.name === property.name)) throw headerError(file, lineNo, line, 'duplicate property');
      element.properties.push(property);
    } else if (tokens[0] === 'end_header') {
      if (!encoding) throw headerError(file, lineNo, line, 'no format line before end_header');
      return { encoding, elements, bodyAt, bodyLine: lineNo + 1 };
    } else {
      throw headerError(file, lineNo, line, 'unknown header line');
    }
  }
  // "end_header" was found inside another line (a comment, say).
  throw new FormatError(file, lines.length, 'end_header is not on a line of its own', 'line');
}

function headerError(file: string, lineNo: number, line: string, reason: string): FormatError {
  return new FormatError(file, lineNo, `${reason}: ${pyStrRepr(pyStrip(line))}`, 'line');
}

function indexOf(bytes: Uint8Array, text: string): number {
  const first = text.charCodeAt(0);
  for (let at = bytes.indexOf(first); at >= 0; at = bytes.indexOf(first, at + 1)) {
    let i = 1;
    while (i < text.length && bytes[at + i] === text.charCodeAt(i)) i++;
    if (i === text.length) return at;
  }
  return -1;
}

function dtypesOf(element: Element): Map<string, Dtype> {
  return new Map(element.properties.map((p) => [p.name, p.dtype]));
}

function neededAfter(elements: Element[], i: number): boolean {
  return elements.slice(i).some((e) => NEEDED.includes(e.name));
}

// ---------------------------------------------------------------------------------- bodies
function readBinary(bytes: Uint8Array, file: string, elements: Element[], at: number,
  little: boolean): Map<string, Table> {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const tables = new Map<string, Table>();
  for (let i = 0; i < elements.length && neededAfter(elements, i); i++) {
    // What follows the last needed element (faces, lists...) need not be sized.
    const element = elements[i];
    const lists = element.properties.filter((p) => p.isList).map((p) => p.name);
    if (lists.length) {
      throw new FormatError(file, at, `binary element ${element.name} has list properties ${pyListRepr(lists)}: `
        + 'its rows have no fixed size, and it is or precedes strand data');
    }
    const fieldOffsets = new Map<string, number>();
    let rowSize = 0;
    for (const p of element.properties) {
      fieldOffsets.set(p.name, rowSize);
      rowSize += SIZES[p.dtype];
    }
    const size = element.count * BigInt(rowSize);
    if (size > BigInt(bytes.length - at)) {
      throw new FormatError(file, at, `element ${element.name}: declared ${element.count} rows of ${rowSize} bytes `
        + `need ${size} bytes but the file has ${bytes.length - at} left`);
    }
    const count = Number(element.count);
    if (NEEDED.includes(element.name)) {
      const columns = new Map<string, Float64Array>();
      for (const p of element.properties) {
        const get = GETTERS[p.dtype];
        const offset = at + (fieldOffsets.get(p.name) as number);
        const column = new Float64Array(count);
        for (let row = 0; row < count; row++) column[row] = get(view, offset + row * rowSize, little);
        columns.set(p.name, column);
      }
      tables.set(element.name, { columns, base: at, rowSize, fieldOffsets, dtypes: dtypesOf(element) });
    }
    at += Number(size);
  }
  return tables;
}

function readAscii(bytes: Uint8Array, file: string, elements: Element[], at: number,
  line: number): Map<string, Table> {
  const nonAscii = bytes.subarray(at).findIndex((b) => b >= 0x80);
  if (nonAscii >= 0) throw new FormatError(file, at + nonAscii, 'non-ascii byte in an ascii body');
  const lines = new TextDecoder().decode(bytes.subarray(at)).split('\n');
  const tables = new Map<string, Table>();
  let row0 = 0;
  for (let i = 0; i < elements.length && neededAfter(elements, i); i++) {
    const element = elements[i];
    if (element.count > BigInt(lines.length - row0)) {
      throw new FormatError(file, line + row0, `element ${element.name}: declared ${element.count} rows but only `
        + `${lines.length - row0} lines remain`, 'line');
    }
    const count = Number(element.count);
    if (NEEDED.includes(element.name)) {
      if (element.properties.some((p) => p.isList)) {
        throw new FormatError(file, element.line, `list properties in element ${element.name} are not supported`, 'line');
      }
      const width = element.properties.length;
      const values = parseRows(lines.slice(row0, row0 + count), width, file, line + row0);
      const columns = new Map<string, Float64Array>();
      element.properties.forEach((p, j) => {
        const column = Float64Array.from({ length: count }, (_, row) => values[row * width + j]);
        if (p.dtype[0] !== 'f') {
          // Integers beyond 2^53 (and NaN, inf) cannot be exact indices or counts.
          const bad = column.findIndex((v) => !(Math.abs(v) < 2 ** 53 && Number.isInteger(v)));
          if (bad >= 0) {
            throw new FormatError(file, line + row0 + bad, `element ${element.name}: ${p.name} is not an integer`, 'line');
          }
        }
        columns.set(p.name, column);
      });
      const sameLine = new Map(element.properties.map((p) => [p.name, 0]));
      tables.set(element.name, { columns, base: line + row0, rowSize: 1, fieldOffsets: sameLine, dtypes: dtypesOf(element) });
    }
    row0 += count;
  }
  return tables;
}

/** (lines.length * width) float64, row-major, from whitespace-separated rows, one per line. */
function parseRows(lines: string[], width: number, file: string, firstLine: number): Float64Array {
  const values = new Float64Array(lines.length * width);
  lines.forEach((line, i) => {
    const row = pySplit(line);
    if (row.length !== width) {
      throw new FormatError(file, firstLine + i, `${row.length} values where ${width} are expected`, 'line');
    }
    row.forEach((token, j) => {
      const value = pyFloat(token);
      if (value === null) throw new FormatError(file, firstLine + i, `not a number in ${pyStrRepr(pyStrip(line))}`, 'line');
      values[i * width + j] = value;
    });
  });
  return values;
}

// ---------------------------------------------------------------------------------- write
/** The .ply bytes of a valid hairstyle: vertex + edge, strand i's edges joining its consecutive
 * points root to tip; binary little endian, or ascii text with `ascii`. */
export function writePly(h: Hairstyle, ascii = false, progress?: (fraction: number) => void): Uint8Array {
  const n = strandCount(h);
  const p = pointCount(h);
  const nEdges = p - n;
  const header = 'ply\n'
    + `format ${ascii ? 'ascii' : 'binary_little_endian'} 1.0\n`
    + 'comment Written by Tress\n'
    + `element vertex ${p}\n`
    + 'property float x\nproperty float y\nproperty float z\n'
    + `element edge ${nEdges}\n`
    + 'property int vertex1\nproperty int vertex2\n'
    + 'end_header\n';
  if (ascii) {
    const out = new TextBytes().add(header);
    const written = new WriteProgress(p, progress);
    for (let i = 0; i < p; i++, written.add(1)) out.add(`${formatPoint(h.points, i, ' ')}\n`);
    for (let s = 0; s < n; s++) for (let q = h.offsets[s]; q + 1 < h.offsets[s + 1]; q++) out.add(`${q} ${q + 1}\n`);
    return out.bytes();
  }
  const head = new TextEncoder().encode(header);
  const out = new Uint8Array(head.length + 12 * p + 8 * nEdges);
  out.set(head);
  const view = new DataView(out.buffer);
  let at = head.length;
  for (let i = 0; i < 3 * p; i++, at += 4) view.setFloat32(at, h.points[i], true);
  for (let s = 0; s < n; s++) {
    for (let q = h.offsets[s]; q + 1 < h.offsets[s + 1]; q++, at += 8) {
      view.setInt32(at, q, true);
      view.setInt32(at + 4, q + 1, true);
    }
  }
  return out;
}
