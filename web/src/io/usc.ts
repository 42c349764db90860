// USC-HairSalon .data strands (Hu et al. 2015), read and write; training/tress/formats/usc.py.
//
// Layout, little endian: int32 n_strands; per strand int32 n_points, then n_points x 3 float32.
// The dataset stores one strand per scalp cell and bald cells as single-point "empty roots";
// those are dropped on read and counted in Hairstyle.dropped.

import { assemble } from './assemble';
import { readCountedStrands } from './binary';
import { type Hairstyle, pointCount, strandCount } from './hairstyle';

/** The hairstyle in a .data file's bytes; `file` only names it in errors. */
export function readUsc(bytes: Uint8Array, file: string): Hairstyle {
  const strands = readCountedStrands(bytes, file, 3);
  return assemble(file, strands.points, strands.counts);
}

/** The .data bytes of a valid hairstyle. */
export function writeUsc(h: Hairstyle): Uint8Array {
  const n = strandCount(h);
  const out = new Uint8Array(4 * (1 + n + 3 * pointCount(h)));
  const view = new DataView(out.buffer);
  view.setInt32(0, n, true);
  let at = 4;
  for (let s = 0; s < n; s++) {
    view.setInt32(at, h.offsets[s + 1] - h.offsets[s], true);
    at += 4;
    for (let i = 3 * h.offsets[s]; i < 3 * h.offsets[s + 1]; i++, at += 4) view.setFloat32(at, h.points[i], true);
  }
  return out;
}
