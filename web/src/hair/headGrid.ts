// The head's signed distance on a regular grid (training/tress/synth/headgrid.py, the package's
// head_grid.bin, docs/export.md): what the keep-out stage pushes strands out of. The arithmetic
// is Python's HeadGrid, operation for operation and in the same precisions.

/** The manifest's head_grid entry. */
export interface HeadGridSpec {
  file: string;
  /** Nodes along x, y, z. */
  shape: [number, number, number];
  /** Position of node (0, 0, 0), metres. */
  lo: [number, number, number];
  /** Metres between nodes. */
  step: number;
  /** Keep-out: metres above the skin a point found inside is put, its ramp, and passes. */
  margin: number;
  ramp: number;
  rounds: number;
}

export class HeadGrid {
  readonly spec: HeadGridSpec;
  /** nx * ny * nz float32 signed distances, [x][y][z] row-major, negative inside. */
  readonly values: Float32Array;

  constructor(bytes: Uint8Array, spec: HeadGridSpec) {
    const [nx, ny, nz] = spec.shape;
    if (![nx, ny, nz].every((n) => Number.isInteger(n) && n >= 2) || !(spec.step > 0)) {
      throw new Error(`A head grid needs at least 2 nodes per axis and a positive step, got shape [${spec.shape}], step ${spec.step}`);
    }
    const expected = nx * ny * nz * 4;
    if (bytes.byteLength !== expected) {
      throw new Error(`Expected ${expected} bytes for a ${nx} x ${ny} x ${nz} head grid, found ${bytes.byteLength}`);
    }
    const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    this.values = new Float32Array(nx * ny * nz);
    for (let k = 0; k < this.values.length; k++) this.values[k] = view.getFloat32(4 * k, true);
    this.spec = spec;
  }

  /** Value of the node nearest to (x, y, z): one read, for culling far points. */
  nearest(x: number, y: number, z: number): number {
    const { shape, lo, step } = this.spec;
    const s = f(step);
    // Math.round rounds halves up, numpy's rint to even: a point exactly between two nodes may
    // read the other one, which only decides whether it is looked at more closely.
    const i = clampIndex(Math.round(f(f(f(x) - f(lo[0])) / s)), shape[0] - 1);
    const j = clampIndex(Math.round(f(f(f(y) - f(lo[1])) / s)), shape[1] - 1);
    const k = clampIndex(Math.round(f(f(f(z) - f(lo[2])) / s)), shape[2] - 1);
    return this.values[(i * shape[1] + j) * shape[2] + k];
  }

  /**
   * Signed distance at (x, y, z), trilinear; past the grid, the value at the nearest grid point
   * plus the distance to it. With `normal`, also writes the unit outward normal (the
   * interpolant's gradient) into normal[0..2].
   *
   * The operations and their precision are numpy's in headgrid.py: the grid coordinates and the
   * distance past the grid in float32 (Math.fround of a float64 +, -, *, / or sqrt is the
   * float32 result), the corner differences in float32, the rest in float64. Cell, distance and
   * normal are then Python's bit for bit, which matters because the normal jumps across cell
   * faces: a point read in another cell would be pushed another way.
   */
  distance(x: number, y: number, z: number, normal?: Float64Array): number {
    const { shape, lo, step } = this.spec;
    const [nx, ny, nz] = shape;
    const s = f(step);
    const gx = f(f(f(x) - f(lo[0])) / s);
    const gy = f(f(f(y) - f(lo[1])) / s);
    const gz = f(f(f(z) - f(lo[2])) / s);
    const cx = clamp(gx, nx - 1);
    const cy = clamp(gy, ny - 1);
    const cz = clamp(gz, nz - 1);
    const ox = f(gx - cx);
    const oy = f(gy - cy);
    const oz = f(gz - cz);
    const beyond = f(s * f(Math.sqrt(f(f(f(ox * ox) + f(oy * oy)) + f(oz * oz)))));
    const i = Math.min(Math.floor(cx), nx - 2);
    const j = Math.min(Math.floor(cy), ny - 2);
    const k = Math.min(Math.floor(cz), nz - 2);
    // float32 minus an integer index: numpy promotes to float64 (exact), and so is all below.
    const fx = cx - i;
    const fy = cy - j;
    const fz = cz - k;
    const v = this.values;
    const sy = nz;
    const sx = ny * nz;
    const base = (i * ny + j) * nz + k;
    const c000 = v[base]; const c001 = v[base + 1];
    const c010 = v[base + sy]; const c011 = v[base + sy + 1];
    const c100 = v[base + sx]; const c101 = v[base + sx + 1];
    const c110 = v[base + sx + sy]; const c111 = v[base + sx + sy + 1];
    // Along z (corner differences in float32), then y, then x; the gradient differentiates the
    // same form.
    const dz00 = f(c001 - c000);
    const dz01 = f(c011 - c010);
    const dz10 = f(c101 - c100);
    const dz11 = f(c111 - c110);
    const z00 = c000 + fz * dz00;
    const z01 = c010 + fz * dz01;
    const z10 = c100 + fz * dz10;
    const z11 = c110 + fz * dz11;
    const y0 = z00 + fy * (z01 - z00);
    const y1 = z10 + fy * (z11 - z10);
    if (normal !== undefined) {
      const gz0 = dz00 + fy * f(dz01 - dz00);
      const gz1 = dz10 + fy * f(dz11 - dz10);
      const ax = (y1 - y0) / s;
      const ay = ((z01 - z00) + fx * ((z11 - z10) - (z01 - z00))) / s;
      const az = (gz0 + fx * (gz1 - gz0)) / s;
      const length = Math.max(Math.sqrt(ax * ax + ay * ay + az * az), 1e-12);
      normal[0] = ax / length;
      normal[1] = ay / length;
      normal[2] = az / length;
    }
    return y0 + fx * (y1 - y0) + beyond;
  }
}

const f = Math.fround;

function clamp(g: number, last: number): number {
  return Math.min(Math.max(g, 0), last);
}

function clampIndex(i: number, last: number): number {
  return Math.min(Math.max(i, 0), last);
}
