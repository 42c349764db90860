// From parsed arrays to a checked Hairstyle, with errors that point into the file.

import { FormatError, type Unit } from './errors';
import { type Extras, type Hairstyle, HairstyleError, fromCounts, validate } from './hairstyle';

/** Hairstyle from points (P * 3) and counts (N); strands without length (single-point, or all
 * points coinciding) are dropped and counted.
 *
 * extras: per-strand rootUv / guide / width, indexed like counts. Throws FormatError for a file
 * without strands of nonzero length, or anything validate() rejects. */
export function assemble(file: string, points: Float32Array, counts: ArrayLike<number>,
  unit: Unit = 'byte', extras: Extras = {}): Hairstyle {
  try {
    const hairstyle = fromCounts(points, counts, extras, true);
    if (hairstyle.offsets.length === 1) {
      throw new FormatError(file, null, `no strands of nonzero length (${counts.length} strands in the file, `
        + `${hairstyle.dropped} of them single-point or zero-length)`, unit);
    }
    return validate(hairstyle);
  } catch (error) {
    if (error instanceof HairstyleError) throw new FormatError(file, null, error.message, unit);
    throw error;
  }
}
