// The head's signed distance on a regular grid (training/tress/head/grid.py, the package's
// head_grid.bin, docs/export.md): what the keep-out stage pushes strands out of (opened files are
// fitted to the analytic head, head.ts). Python's SmoothHeadGrid, operation for operation and in
// the same precisions: the distance is trilinear, the normal the trilinear interpolation of the
// nodes' gradients (central differences), which unlike the interpolant's own gradient does not
// jump across cell faces.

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
  /** The face's keep-out (keepOut.ts), for styles without a fringe. */
  face: FaceSpec;
}

/** The box in front of the face (metres, grown by `margin` on every side) and the turns of its walk. */
export interface FaceSpec {
  lo: [number, number, number];
  hi: [number, number, number];
  margin: number;
  /** A segment may turn toward the side by tan = turn_step x 1 .. turns, then straight sideways. */
  turn_step: number;
  turns: number;
}

export class HeadGrid {
  readonly spec: HeadGridSpec;
  /** nx * ny * nz float32 signed distances, [x][y][z] row-major, negative inside. */
  readonly values: Float32Array;
  private nodeGradients: Float32Array | null = null;
  private cells: CellTable | null = null;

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

  /**
   * nx * ny * nz * 3 float32 node gradients (numpy.gradient: central, one-sided on the faces),
   * computed on the first normal asked for (only strands that reach into the head ask).
   */
  gradient(): Float32Array {
    this.nodeGradients ??= nodeGradient(this.values, this.spec.shape, this.spec.step);
    return this.nodeGradients;
  }

  /**
   * Whether distance(x, y, z) is surely positive: one read of a table and no float32 rounding,
   * so the keep-out stage skips the exact reads for the points well away from the skin (most).
   * Exact, not a guess: the table holds, for each cell, the least node value of the cells around
   * it (distance() interpolates the eight corners of the cell it finds, a convex combination, and
   * adds a distance past the grid that is never negative), and the cell found here in float64 is
   * at most one off the one distance() finds in float32 along each axis. CLEAR_ABOVE covers the
   * rounding of distance()'s float32 corner differences.
   */
  clear(x: number, y: number, z: number): boolean {
    const c = this.cells ??= cellTable(this.values, this.spec);
    // Truncation is the floor of these non-negative values; int32 indices keep the read fast.
    const i = Math.min(Math.min(Math.max((x - c.x0) * c.scale, 0), c.lastX) | 0, c.lastX - 1);
    const j = Math.min(Math.min(Math.max((y - c.y0) * c.scale, 0), c.lastY) | 0, c.lastY - 1);
    const k = Math.min(Math.min(Math.max((z - c.z0) * c.scale, 0), c.lastZ) | 0, c.lastZ - 1);
    // A NaN coordinate (index 0 above) is not clear: the exact reads decide.
    if (Number.isNaN(x + y + z)) return false;
    const cell = (i * c.lastY + j) * c.lastZ + k;
    return (c.clear[cell >> 3] & (1 << (cell & 7))) !== 0;
  }

  /** Value of the node nearest to (x, y, z): one read, for culling far points. */
  nearest(x: number, y: number, z: number): number {
    const { shape, lo, step } = this.spec;
    const s = f(step);
    // Math.round rounds halves up, numpy's rint to even: a point exactly between two nodes may
    // read the other one, which only decides whether it is looked at more closely.
    const i = clamp(Math.round(f(f(f(x) - f(lo[0])) / s)), shape[0] - 1);
    const j = clamp(Math.round(f(f(f(y) - f(lo[1])) / s)), shape[1] - 1);
    const k = clamp(Math.round(f(f(f(z) - f(lo[2])) / s)), shape[2] - 1);
    return this.values[(i * shape[1] + j) * shape[2] + k];
  }

  /**
   * Signed distance at (x, y, z), trilinear; past the grid, the value at the nearest grid point
   * plus the distance to it. With `normal`, also writes the unit outward normal (the
   * interpolant's gradient) into normal[0..2].
   *
   * The operations and their precision are numpy's in head/grid.py: the grid coordinates and the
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
      const g = this.gradient();
      for (let a = 0; a < 3; a++) {
        const n000 = g[3 * base + a]; const n001 = g[3 * (base + 1) + a];
        const n010 = g[3 * (base + sy) + a]; const n011 = g[3 * (base + sy + 1) + a];
        const n100 = g[3 * (base + sx) + a]; const n101 = g[3 * (base + sx + 1) + a];
        const n110 = g[3 * (base + sx + sy) + a]; const n111 = g[3 * (base + sx + sy + 1) + a];
        const m00 = n000 + fz * f(n001 - n000);
        const m01 = n010 + fz * f(n011 - n010);
        const m10 = n100 + fz * f(n101 - n100);
        const m11 = n110 + fz * f(n111 - n110);
        const m0 = m00 + fy * (m01 - m00);
        const m1 = m10 + fy * (m11 - m10);
        normal[a] = m0 + fx * (m1 - m0);
      }
      const length = Math.max(Math.sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]), 1e-12);
      normal[0] /= length;
      normal[1] /= length;
      normal[2] /= length;
    }
    return y0 + fx * (y1 - y0) + beyond;
  }
}

const f = Math.fround;

/**
 * Metres a cell's floor (cellFloors) must clear for clear(): distance() rounds each corner
 * difference to float32, which moves its value from the convex combination of the corners by
 * at most 2^-24 of the grid's largest difference, far below this.
 */
const CLEAR_ABOVE = 1e-6;

/**
 * For each cell (i, j, k) of (nx - 1)(ny - 1)(nz - 1), the least value of the nodes
 * i - 1 .. i + 2, j - 1 .. j + 2, k - 1 .. k + 2 (within the grid): the corners of the cell and of
 * its 26 neighbours. A running minimum along each axis in turn.
 */
/** clear()'s table and the numbers it reads, made on its first call. */
interface CellTable {
  /** A bit a cell, set where its floor (cellFloors) is above CLEAR_ABOVE: small enough to stay in the cache. */
  clear: Uint8Array;
  x0: number;
  y0: number;
  z0: number;
  /** 1 / step: clear() has a cell of slack, so a product does where distance() divides. */
  scale: number;
  /** The last node index along each axis. */
  lastX: number;
  lastY: number;
  lastZ: number;
}

function cellTable(values: Float32Array, spec: HeadGridSpec): CellTable {
  const [x0, y0, z0] = spec.lo;
  const [nx, ny, nz] = spec.shape;
  const floors = cellFloors(values, spec.shape);
  const clear = new Uint8Array(Math.ceil(floors.length / 8));
  for (let cell = 0; cell < floors.length; cell++) if (floors[cell] > CLEAR_ABOVE) clear[cell >> 3] |= 1 << (cell & 7);
  return { clear, x0, y0, z0, scale: 1 / spec.step, lastX: nx - 1, lastY: ny - 1, lastZ: nz - 1 };
}

function cellFloors(values: Float32Array, shape: [number, number, number]): Float32Array {
  let from = values;
  let dims: [number, number, number] = [...shape];
  for (let axis = 0; axis < 3; axis++) {
    const n = dims[axis];
    const out: [number, number, number] = [...dims];
    out[axis] = n - 1;
    const next = new Float32Array(out[0] * out[1] * out[2]);
    // Lines along the axis: `inner` of them side by side (the axes after it), `outer` such groups.
    const inner = axis === 0 ? dims[1] * dims[2] : axis === 1 ? dims[2] : 1;
    const outer = axis === 0 ? 1 : axis === 1 ? dims[0] : dims[0] * dims[1];
    for (let o = 0; o < outer; o++) {
      for (let l = 0; l < inner; l++) {
        const src = o * n * inner + l;
        const dst = o * (n - 1) * inner + l;
        for (let at = 0; at < n - 1; at++) {
          let least = from[src + at * inner];
          least = Math.min(least, from[src + (at + 1) * inner]);
          if (at > 0) least = Math.min(least, from[src + (at - 1) * inner]);
          if (at + 2 < n) least = Math.min(least, from[src + (at + 2) * inner]);
          next[dst + at * inner] = least;
        }
      }
    }
    from = next;
    dims = out;
  }
  return from;
}

/** numpy.gradient(values, float32(step)) along x, y and z, interleaved per node, in float32. */
function nodeGradient(values: Float32Array, shape: [number, number, number], step: number): Float32Array {
  const [nx, ny, nz] = shape;
  const s = f(step);
  const out = new Float32Array(values.length * 3);
  const strides = [ny * nz, nz, 1];
  const sizes = [nx, ny, nz];
  for (let i = 0; i < nx; i++) {
    for (let j = 0; j < ny; j++) {
      for (let k = 0; k < nz; k++) {
        const node = (i * ny + j) * nz + k;
        const at = [i, j, k];
        for (let a = 0; a < 3; a++) {
          const d = strides[a];
          const last = sizes[a] - 1;
          out[3 * node + a] = at[a] === 0 ? f(f(values[node + d] - values[node]) / s)
            : at[a] === last ? f(f(values[node] - values[node - d]) / s)
              : f(f(values[node + d] - values[node - d]) / f(2 * s));
        }
      }
    }
  }
  return out;
}

function clamp(g: number, last: number): number {
  return Math.min(Math.max(g, 0), last);
}
