// Wavefront OBJ polylines (.obj), read and write; training/tress/formats/obj.py.
//
// Read: `v x y z` vertices (extra values such as w or colour ignored) and `l` line elements,
// either one chain per strand (`l 1 2 3 4`) or pairs (`l 1 2`, `l 2 3`, ...): an element whose
// first vertex is the previous element's last vertex continues that strand. Indices are 1-based;
// negative ones count back from the last vertex defined so far, as the OBJ spec says; `v/vt`
// forms keep the vertex. Other statements (faces, normals, groups, materials) are ignored, so a
// file with a head mesh beside the hair reads as its hair. Errors give 1-based line numbers.
// Write: all points as `v` lines with %.9g (exact for float32), then one `l` chain per strand.

import { assemble } from './assemble';
import { chainEdges } from './edges';
import { FormatError } from './errors';
import { type Hairstyle, pointCount, strandCount } from './hairstyle';
import { formatPoint } from './printf';
import { pyFloat, pyFloatRepr, pyInt, pySplit, pyStrRepr, pyStrip } from './pytext';
import { TextBytes, WriteProgress } from './text';

/** The hairstyle in an .obj file's bytes; `file` only names it in errors. */
export function readObj(bytes: Uint8Array, file: string): Hairstyle {
  // As Python's bytes.decode("utf-8", errors="replace"): broken bytes only matter where a number
  // should be, and a BOM is kept (it makes the first statement unknown, as in Python).
  const lines = new TextDecoder('utf-8', { ignoreBOM: true }).decode(bytes).split('\n');
  const vertices: number[] = []; // (V * 3) as parsed, float64
  const vertexLines: number[] = [];
  const elements: number[][] = []; // 0-based indices of each `l`
  const elementLines: number[] = [];
  lines.forEach((line, i) => {
    const lineNo = i + 1;
    const tokens = pySplit(line);
    if (tokens[0] === 'v') {
      const xyz = tokens.slice(1, 4).map(pyFloat);
      if (xyz.length < 3 || xyz.includes(null)) {
        throw new FormatError(file, lineNo, `bad vertex ${pyStrRepr(pyStrip(line))}: expected 'v x y z'`, 'line');
      }
      vertices.push(...(xyz as number[]));
      vertexLines.push(lineNo);
    } else if (tokens[0] === 'l') {
      elements.push(resolve(tokens.slice(1), vertexLines.length, file, lineNo));
      elementLines.push(lineNo);
    }
  });
  const nVertices = vertexLines.length;
  const points = new Float32Array(vertices.length);
  for (let i = 0; i < vertices.length; i++) {
    points[i] = vertices[i];
    if (!Number.isFinite(points[i])) {
      throw new FormatError(file, vertexLines[Math.floor(i / 3)], `coordinate ${pyFloatRepr(vertices[i])} `
        + `(axis ${'xyz'[i % 3]}) is not a finite float32`, 'line');
    }
  }
  if (elements.length === 0) {
    throw new FormatError(file, lines.length, 'no `l` line elements by the end of the file: not an OBJ polyline file', 'line');
  }
  // Forward references are allowed, so positive indices are checked once all `v` are known.
  elements.forEach((element, i) => {
    const top = element.reduce((m, v) => Math.max(m, v)); // no spread: elements can be long
    if (top >= nVertices) {
      throw new FormatError(file, elementLines[i], `vertex index ${top + 1} but the file has ${nVertices} vertices`, 'line');
    }
  });
  const a: number[] = [];
  const b: number[] = [];
  elements.forEach((element) => {
    for (let j = 1; j < element.length; j++) {
      a.push(element[j - 1]);
      b.push(element[j]);
    }
  });
  const chains = chainEdges(a, b);
  const strandPoints = new Float32Array(3 * chains.index.length);
  chains.index.forEach((v, j) => strandPoints.set(points.subarray(3 * v, 3 * v + 3), 3 * j));
  return assemble(file, strandPoints, chains.counts, 'line');
}

/** 0-based vertex indices of an `l` element's tokens ("i", "-i" or "i/vt"). */
function resolve(tokens: string[], nVertices: number, file: string, lineNo: number): number[] {
  if (tokens.length < 2) throw new FormatError(file, lineNo, 'an `l` element needs at least two vertices', 'line');
  return tokens.map((token) => {
    const i = pyInt(token.split('/')[0]);
    if (i === null) throw new FormatError(file, lineNo, `bad vertex index ${pyStrRepr(token)}`, 'line');
    if (i === 0 || i < -nVertices) {
      throw new FormatError(file, lineNo, `vertex index ${i} with ${nVertices} vertices defined so far`, 'line');
    }
    return i > 0 ? i - 1 : nVertices + i;
  });
}

/** The .obj bytes of a valid hairstyle: a comment, `v` lines, one `l` chain per strand;
 * `progress` hears the share of the points written so far (WriteProgress). */
export function writeObj(h: Hairstyle, progress?: (fraction: number) => void): Uint8Array {
  const n = strandCount(h);
  const p = pointCount(h);
  const out = new TextBytes().add(`# Tress hairstyle: ${n} strands, ${p} points\n`);
  const written = new WriteProgress(p, progress);
  for (let i = 0; i < p; i++, written.add(1)) out.add(`v ${formatPoint(h.points, i, ' ')}\n`);
  for (let s = 0; s < n; s++) {
    const indices: number[] = [];
    for (let q = h.offsets[s]; q < h.offsets[s + 1]; q++) indices.push(q + 1);
    out.add(`l ${indices.join(' ')}\n`);
  }
  return out.bytes();
}
