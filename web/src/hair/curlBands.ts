// A hairstyle's strands in the two parts curliness treats differently: the root-centred low-pass
// points, which it leaves alone, and the offsets the curls add at curliness 1, which it scales
// (compose is linear in both). Both are kept, so a strand at any curliness is root + low +
// curliness x curl: three multiply-adds a point where compose makes a hundred, which is what lets
// the curliness slider answer at once. Generation composes through the same bands, so a recipe
// at some curliness and the slider moved to it give the same strands, bit for bit.
import { bands, N_POINTS } from './compose';
import type { KeepOut } from './keepOut';

/** Strands composed and kept out of the head at a time: a block stays in the cache between the two. */
const BLOCK = 256;

/** How long the two halves of composing took (ms), summed over the calls that asked for it. */
export interface ComposeTimes {
  compose: number;
  keep_out: number;
}

export class CurlBands {
  /** Strands. */
  readonly count: number;

  /**
   * @param root N * 3 roots (world, m); the strands' points start there.
   * @param low N * N_POINTS * 3 root-centred low-pass points (made empty if not given; set fills it).
   * @param curl N * N_POINTS * 3 curl offsets at curliness 1 (likewise).
   */
  constructor(
    readonly root: Float32Array,
    readonly low = new Float32Array((root.length / 3) * N_POINTS * 3),
    readonly curl = new Float32Array((root.length / 3) * N_POINTS * 3),
  ) {
    this.count = root.length / 3;
    if (low.length !== this.count * N_POINTS * 3 || curl.length !== low.length) {
      throw new Error(`Expected bands of ${this.count} x ${N_POINTS} x 3 values, got ${low.length} and ${curl.length}`);
    }
  }

  /**
   * Fills strands start.. from their low-pass curves (LOW_POINTS x 3 each) and curl coefficients
   * (HIGH_COEFFS x 3 each), `strands` of them; a null keeps that band there.
   */
  set(start: number, strands: number, low: Float32Array | null, high: Float32Array | null): void {
    bands(low, high, 0, strands, this.low.subarray(start * N_POINTS * 3), this.curl.subarray(start * N_POINTS * 3));
  }

  /** Puts strands start.. of a curl band made elsewhere (curl_curves' band_curl, N_POINTS x 3 each). */
  putCurl(start: number, curl: Float32Array): void {
    this.curl.set(curl, start * N_POINTS * 3);
  }

  /** The same strands with new curls to come (set with a null low band): roots and low band shared. */
  recurled(): CurlBands {
    return new CurlBands(this.root, this.low);
  }

  /**
   * Strands from..to at `curliness`, composed and kept out of the head, into the same strands of
   * `out` (N * N_POINTS * 3), in blocks that stay in the cache from one half to the other.
   */
  compose(curliness: number, keepOut: KeepOut, out: Float32Array, from = 0, to = this.count, times?: ComposeTimes): void {
    if (!Number.isFinite(curliness)) throw new Error(`curliness must be finite, got ${curliness}`);
    const { root, low, curl } = this;
    const size = N_POINTS * 3;
    for (let block = from; block < to; block += BLOCK) {
      const end = Math.min(block + BLOCK, to);
      const began = performance.now();
      for (let s = block; s < end; s++) {
        const rx = root[3 * s];
        const ry = root[3 * s + 1];
        const rz = root[3 * s + 2];
        // Each sum in float64, rounded once on the way into out.
        for (let o = s * size, last = o + size; o < last; o += 3) {
          out[o] = rx + (low[o] + curliness * curl[o]);
          out[o + 1] = ry + (low[o + 1] + curliness * curl[o + 1]);
          out[o + 2] = rz + (low[o + 2] + curliness * curl[o + 2]);
        }
      }
      const composed = performance.now();
      for (let s = block; s < end; s++) keepOut.strand(out, s * size, N_POINTS);
      if (times !== undefined) {
        times.compose += composed - began;
        times.keep_out += performance.now() - composed;
      }
    }
  }
}
