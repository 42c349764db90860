// The scalp UV map as a table (training/tress/head/uvtable.py, docs/export.md "manifest.json"): puts a
// root's uv on the head. The arithmetic follows Python's lookup operation for operation, in
// float64, so both round to the same float32 root and the models see the same inputs.

/** A regular size x size grid of scalp points, read bilinearly. */
export class UVTable {
  readonly size: number;
  /** size * size * 3 float32: row v, column u, xyz; grid point (i, j) is at uv (i, j) / (size - 1). */
  readonly points: Float32Array;

  /**
   * @param bytes uv_table.bin: little-endian float32, [v][u][xyz] row-major.
   * @param size grid points per side (manifest uv_map.size).
   */
  constructor(bytes: Uint8Array, size: number) {
    if (!Number.isInteger(size) || size < 2) {
      throw new Error(`A UV table needs an integer size of at least 2, got ${size}`);
    }
    const expected = size * size * 3 * 4;
    if (bytes.byteLength !== expected) {
      throw new Error(`Expected ${expected} bytes for a ${size} x ${size} UV table, found ${bytes.byteLength}`);
    }
    // A DataView reads little-endian whatever the platform and whatever the bytes' alignment
    // inside their buffer (a fetched or sliced Uint8Array need not start on a multiple of 4).
    const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    this.points = new Float32Array(size * size * 3);
    for (let k = 0; k < this.points.length; k++) this.points[k] = view.getFloat32(4 * k, true);
    this.size = size;
  }

  /**
   * Scalp points at uv, bilinear in float64 with uv clamped to [0, 1], rounded to float32.
   *
   * @param uv N * 2: (u, v) per root.
   * @returns N * 3 float32: xyz per root (metres).
   */
  lookup(uv: Float32Array): Float32Array {
    if (uv.length % 2 !== 0) throw new Error(`Expected uv of N * 2 values, got ${uv.length}`);
    const n = uv.length / 2;
    const last = this.size - 1;
    const p = this.points;
    const out = new Float32Array(3 * n);
    for (let k = 0; k < n; k++) {
      const u = clamp01(uv[2 * k]) * last;
      const v = clamp01(uv[2 * k + 1]) * last;
      if (Number.isNaN(u) || Number.isNaN(v)) throw new Error(`uv ${k} is not a number`);
      // uv = 1 belongs to the last cell (t = 1), not to a cell past the grid.
      const iu = Math.min(Math.floor(u), last - 1);
      const iv = Math.min(Math.floor(v), last - 1);
      const tu = u - iu;
      const tv = v - iv;
      const c00 = (iv * this.size + iu) * 3;
      const c01 = c00 + 3;
      const c10 = c00 + this.size * 3;
      const c11 = c10 + 3;
      for (let a = 0; a < 3; a++) {
        const bottom = p[c00 + a] * (1 - tu) + p[c01 + a] * tu;
        const top = p[c10 + a] * (1 - tu) + p[c11 + a] * tu;
        out[3 * k + a] = bottom * (1 - tv) + top * tv;
      }
    }
    return out;
  }
}

/** numpy.clip(x, 0, 1); NaN stays NaN. */
function clamp01(x: number): number {
  return x < 0 ? 0 : x > 1 ? 1 : x;
}
