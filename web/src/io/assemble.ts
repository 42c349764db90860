// From parsed arrays to a checked Hairstyle, with errors that point into the file.

import { FormatError, type Unit } from './errors';
import { type Extras, type Hairstyle, HairstyleError, fromCounts, validate } from './hairstyle';

/** Index of the first strand of 2+ points whose points all coincide, or null.
 *
 * points: (P * 3); counts: (N) points per strand, summing to P. Single-point strands are not
 * reported: readers drop them as "empty roots". */
export function firstZeroLength(points: Float32Array, counts: ArrayLike<number>): number | null {
  let start = 0;
  for (let s = 0; s < counts.length; s++) {
    const end = start + counts[s];
    if (counts[s] >= 2) {
      let moves = false;
      for (let q = 3 * (start + 1); q < 3 * end && !moves; q++) moves = points[q] !== points[q - 3];
      if (!moves) return s;
    }
    start = end;
  }
  return null;
}

/** Hairstyle from points (P * 3) and counts (N); single-point strands are dropped and counted.
 *
 * locate(s): where strand s starts in the file (byte offset or line, per `unit`), for errors.
 * extras: per-strand rootUv / guide / width, indexed like counts. Throws FormatError for a
 * zero-length strand, a file without strands, or anything validate() rejects. */
export function assemble(file: string, points: Float32Array, counts: ArrayLike<number>,
  locate: (strand: number) => number, unit: Unit = 'byte', extras: Extras = {}): Hairstyle {
  const zero = firstZeroLength(points, counts);
  if (zero !== null) {
    throw new FormatError(file, locate(zero), `strand ${zero} has zero length (its ${counts[zero]} points coincide)`, unit);
  }
  try {
    const hairstyle = fromCounts(points, counts, extras, true);
    if (hairstyle.offsets.length === 1) {
      throw new FormatError(file, null, `no strands of 2 or more points (${counts.length} strands in the file, `
        + `${hairstyle.dropped} of them single-point)`, unit);
    }
    return validate(hairstyle);
  } catch (error) {
    if (error instanceof HairstyleError) throw new FormatError(file, null, error.message, unit);
    throw error;
  }
}
