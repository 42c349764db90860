// CT2Hair .bin strands (Shen et al. 2023), read only; training/tress/formats/ct2hair.py.
//
// Layout, little endian: int32 n; per strand int32 k, then k x 7 float32 (x, y, z, tangent
// x, y, z, label). Only positions are kept; CT2Hair scans are in millimetres.

import { assemble } from './assemble';
import { readCountedStrands } from './binary';
import type { Hairstyle } from './hairstyle';

/** The hairstyle in a .bin file's bytes; `file` only names it in errors. */
export function readCt2Hair(bytes: Uint8Array, file: string): Hairstyle {
  const strands = readCountedStrands(bytes, file, 7);
  return assemble(file, strands.points, strands.counts);
}
