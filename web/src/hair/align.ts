// Fitting an opened hairstyle onto the canonical scalp: training/tress/align.py in the page.
// Hairstyles from other frames and units (CT2Hair scans in millimetres with +X up, TressFX
// grooms) are moved by a uniform scale, a rotation of the guessed axes and a translation fitted
// so the roots lie on the head, then each strand is moved rigidly so its root is on the skin.
// The residuals are align.py's: roots on the surface, hair outside the head, roots no lower than
// the scalp's lowest root. Python fits them with scipy's least_squares; here a damped
// Gauss-Newton on the same four parameters (log scale, translation) does, on the package's head
// grid (headGrid.ts) instead of the analytic head.
import type { HeadGrid } from './headGrid';
import type { Hairstyle } from '../io/hairstyle';

/** Roots this far from the skin (median, metres) mean the hairstyle is in another frame. */
export const FIT_THRESHOLD = 0.005;
const ROOT_Y_MIN = 1.689; // align.py: lowest root height in the canonical frame
const CAP_WEIGHT = 0.3;
const INSIDE_WEIGHT = 1.0;
// align.py _scalp_box(): where roots can lie on the canonical head, metres.
const SCALP_MIN = [-0.094, 1.690, -0.120];
const SCALP_MAX = [0.092, 1.887, 0.104];
const HANG_FRACTION = 0.1; // align.py guess_axes
const HANG_SHARE = 0.7;
const NAPE_QUANTILE = 0.15;
const MAX_SAMPLE = 4000; // roots and hair points each the fit looks at (seeded stride sample)
const ITERATIONS = 30;

type Axis = '+x' | '-x' | '+y' | '-y' | '+z' | '-z';
type Vec3 = [number, number, number];

export interface Alignment {
  hairstyle: Hairstyle;
  up: Axis;
  front: Axis;
  scale: number;
  /** Distance of the fitted roots from the skin before they were snapped onto it, mm. */
  rootMedianMm: number;
  rootP95Mm: number;
}

/** Median distance of the roots from the skin, metres (through the grid, so signed). */
export function rootDistance(h: Hairstyle, grid: HeadGrid): number {
  const roots = rootsOf(h);
  const d = new Float64Array(roots.length / 3);
  for (let i = 0; i < d.length; i++) d[i] = Math.abs(grid.distance(roots[3 * i], roots[3 * i + 1], roots[3 * i + 2]));
  return quantile(d, 0.5);
}

/** Guesses the axes (align.py guess_axes), fits, and snaps the roots onto the skin. */
export function alignToScalp(h: Hairstyle, grid: HeadGrid): Alignment {
  const n = h.offsets.length - 1;
  if (n === 0) throw new Error('Expected a hairstyle with at least one strand');
  const { up, front } = guessAxes(h);
  const basis = axesBasis(up, front);
  const roots = transformAll(rootsOf(h), basis, [0, 0, 0], 1);
  const sampleRoots = stride(roots, MAX_SAMPLE);
  const samplePoints = transformAll(stride(nonRootPoints(h), MAX_SAMPLE), basis, [0, 0, 0], 1);

  // Initial guess (align.py): horizontal extents give the scale, the roots' box centre and top
  // meet the scalp's.
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  const centre: Vec3 = [0, 0, 0];
  for (let i = 0; i < roots.length; i++) {
    const a = i % 3;
    lo[a] = Math.min(lo[a], roots[i]);
    hi[a] = Math.max(hi[a], roots[i]);
    centre[a] += roots[i] / n;
  }
  const extent = (a: number): number => Math.max(hi[a] - lo[a], 1e-12);
  const scale0 = Math.sqrt(((SCALP_MAX[0] - SCALP_MIN[0]) / extent(0)) * ((SCALP_MAX[2] - SCALP_MIN[2]) / extent(2)));
  const target = [(SCALP_MIN[0] + SCALP_MAX[0]) / 2, SCALP_MAX[1], (SCALP_MIN[2] + SCALP_MAX[2]) / 2];
  const source = [(lo[0] + hi[0]) / 2, hi[1], (lo[2] + hi[2]) / 2];
  let x = [Math.log(scale0), ...[0, 1, 2].map((a) => target[a] - scale0 * (source[a] - centre[a]))];

  const insideWeight = INSIDE_WEIGHT * Math.sqrt(sampleRoots.length / Math.max(samplePoints.length, 3));
  const residuals = (p: number[]): Float64Array => {
    const s = Math.exp(p[0]);
    const m = sampleRoots.length / 3;
    const k = samplePoints.length / 3;
    const r = new Float64Array(2 * m + k);
    for (let i = 0; i < m; i++) {
      const [px, py, pz] = moved(sampleRoots, i, centre, s, p);
      r[i] = grid.distance(px, py, pz);
      r[m + i] = CAP_WEIGHT * Math.min(py - ROOT_Y_MIN, 0);
    }
    for (let i = 0; i < k; i++) {
      const [px, py, pz] = moved(samplePoints, i, centre, s, p);
      r[2 * m + i] = insideWeight * Math.min(grid.distance(px, py, pz), 0);
    }
    return r;
  };
  x = gaussNewton(residuals, x, [1e-4, 1e-5, 1e-5, 1e-5]);

  // Move every point, then each strand so its root is on the skin.
  const s = Math.exp(x[0]);
  const canonical = transformAll(h.points, basis, [0, 0, 0], 1);
  const points = new Float32Array(h.points.length);
  const distances = new Float64Array(n);
  const normal = new Float64Array(3);
  for (let strand = 0; strand < n; strand++) {
    const first = h.offsets[strand];
    const root = moved(canonical, first, centre, s, x);
    distances[strand] = Math.abs(grid.distance(...root)) * 1e3;
    const onSkin = snap(root, grid, normal);
    for (let i = first; i < h.offsets[strand + 1]; i++) {
      const p = moved(canonical, i, centre, s, x);
      for (let a = 0; a < 3; a++) points[3 * i + a] = p[a] + onSkin[a] - root[a];
    }
  }
  const width = h.width === undefined ? undefined : h.width.map((w) => w * s);
  return {
    hairstyle: { points, offsets: h.offsets, guide: h.guide, width, dropped: h.dropped },
    up, front, scale: s,
    rootMedianMm: quantile(distances, 0.5),
    rootP95Mm: quantile(distances, 0.95),
  };
}

/** align.py guess_axes: up against the mean root-to-tip direction when the hair hangs, front away from the nape. */
export function guessAxes(h: Hairstyle): { up: Axis; front: Axis } {
  const n = h.offsets.length - 1;
  const roots = rootsOf(h);
  const mean: Vec3 = [0, 0, 0];
  const drop = new Float64Array(3 * n);
  const lengths = new Float64Array(n);
  for (let s = 0; s < n; s++) {
    const first = h.offsets[s];
    const last = h.offsets[s + 1] - 1;
    for (let a = 0; a < 3; a++) {
      drop[3 * s + a] = h.points[3 * last + a] - h.points[3 * first + a];
      mean[a] -= drop[3 * s + a] / n;
    }
    for (let i = first + 1; i <= last; i++) {
      lengths[s] += Math.hypot(h.points[3 * i] - h.points[3 * i - 3], h.points[3 * i + 1] - h.points[3 * i - 2],
        h.points[3 * i + 2] - h.points[3 * i - 1]);
    }
  }
  let up = snapAxis(mean);
  let u = AXES[up];
  let hanging = 0;
  for (let s = 0; s < n; s++) {
    const along = drop[3 * s] * u[0] + drop[3 * s + 1] * u[1] + drop[3 * s + 2] * u[2];
    if (along <= -HANG_FRACTION * lengths[s]) hanging++;
  }
  if (hanging / n < HANG_SHARE) {
    up = '+y';
    u = AXES[up];
  }
  const height = new Float64Array(n);
  for (let s = 0; s < n; s++) height[s] = roots[3 * s] * u[0] + roots[3 * s + 1] * u[1] + roots[3 * s + 2] * u[2];
  const cut = quantile(height, NAPE_QUANTILE);
  const nape: Vec3 = [0, 0, 0];
  const all: Vec3 = [0, 0, 0];
  let low = 0;
  for (let s = 0; s < n; s++) {
    for (let a = 0; a < 3; a++) all[a] += roots[3 * s + a] / n;
    if (height[s] <= cut) {
      low++;
      for (let a = 0; a < 3; a++) nape[a] += roots[3 * s + a];
    }
  }
  for (let a = 0; a < 3; a++) nape[a] = nape[a] / low - all[a];
  const along = nape[0] * u[0] + nape[1] * u[1] + nape[2] * u[2];
  for (let a = 0; a < 3; a++) nape[a] -= along * u[a];
  const front = Math.hypot(...nape) > 0 ? snapAxis([-nape[0], -nape[1], -nape[2]])
    : (up === '+y' || up === '-y' ? '+z' : '+y');
  return { up, front };
}

const AXES: Record<Axis, Vec3> = { '+x': [1, 0, 0], '-x': [-1, 0, 0], '+y': [0, 1, 0], '-y': [0, -1, 0], '+z': [0, 0, 1], '-z': [0, 0, -1] };

function snapAxis(v: Vec3): Axis {
  const a = [0, 1, 2].reduce((best, i) => (Math.abs(v[i]) > Math.abs(v[best]) ? i : best), 0);
  return `${v[a] > 0 ? '+' : '-'}${'xyz'[a]}` as Axis;
}

/** Rows: the canonical x, y, z axes in input coordinates (align.py _basis): canonical = B p. */
function axesBasis(up: Axis, front: Axis): number[] {
  const y = AXES[up];
  const z = AXES[front];
  if (y[0] * z[0] + y[1] * z[1] + y[2] * z[2] !== 0) throw new Error(`Up ${up} and front ${front} must be perpendicular axes`);
  const x = [y[1] * z[2] - y[2] * z[1], y[2] * z[0] - y[0] * z[2], y[0] * z[1] - y[1] * z[0]];
  return [...x, ...y, ...z];
}

/** Rows of `points` (M * 3) through p -> s * B p + t. */
function transformAll(points: Float32Array | Float64Array, basis: number[], t: number[], s: number): Float64Array {
  const out = new Float64Array(points.length);
  for (let i = 0; i < points.length; i += 3) {
    for (let r = 0; r < 3; r++) {
      out[i + r] = s * (basis[3 * r] * points[i] + basis[3 * r + 1] * points[i + 1] + basis[3 * r + 2] * points[i + 2]) + t[r];
    }
  }
  return out;
}

/** Point i of `points` under the fit: exp(x0) (p - centre) + x[1..3]. */
function moved(points: Float64Array, i: number, centre: Vec3, s: number, x: number[]): Vec3 {
  return [s * (points[3 * i] - centre[0]) + x[1], s * (points[3 * i + 1] - centre[1]) + x[2], s * (points[3 * i + 2] - centre[2]) + x[3]];
}

/** The point on the skin nearest `p`: two steps along the grid's normal. */
function snap(p: Vec3, grid: HeadGrid, normal: Float64Array): Vec3 {
  const q: Vec3 = [...p];
  for (let k = 0; k < 2; k++) {
    const d = grid.distance(q[0], q[1], q[2], normal);
    for (let a = 0; a < 3; a++) q[a] -= d * normal[a];
  }
  return q;
}

/**
 * Damped Gauss-Newton (Levenberg-Marquardt) on a few parameters with forward-difference
 * Jacobians; `steps` are the difference steps per parameter.
 */
function gaussNewton(residuals: (x: number[]) => Float64Array, x0: number[], steps: number[]): number[] {
  let x = [...x0];
  let r = residuals(x);
  let cost = sumSquares(r);
  let damping = 1e-3;
  const k = x.length;
  for (let iteration = 0; iteration < ITERATIONS; iteration++) {
    const jacobian = steps.map((h, j) => {
      const shifted = [...x];
      shifted[j] += h;
      const rj = residuals(shifted);
      return rj.map((v, i) => (v - r[i]) / h);
    });
    const jtj = Array.from({ length: k }, (_, a) => Array.from({ length: k }, (__, b) => dot(jacobian[a], jacobian[b])));
    const jtr = jacobian.map((column) => dot(column, r));
    let improved = false;
    for (let attempt = 0; attempt < 8 && !improved; attempt++) {
      const system = jtj.map((row, a) => row.map((v, b) => (a === b ? v * (1 + damping) + 1e-12 : v)));
      const delta = solve(system, jtr.map((v) => -v));
      const candidate = x.map((v, j) => v + delta[j]);
      const rc = residuals(candidate);
      const c = sumSquares(rc);
      if (c < cost) {
        improved = true;
        const gain = (cost - c) / cost;
        x = candidate;
        r = rc;
        cost = c;
        damping = Math.max(damping / 3, 1e-9);
        if (gain < 1e-9) return x;
      } else {
        damping *= 10;
      }
    }
    if (!improved) break;
  }
  return x;
}

function solve(a: number[][], b: number[]): number[] {
  // Gaussian elimination with partial pivoting on a small dense system.
  const n = b.length;
  const m = a.map((row, i) => [...row, b[i]]);
  for (let c = 0; c < n; c++) {
    let pivot = c;
    for (let r = c + 1; r < n; r++) if (Math.abs(m[r][c]) > Math.abs(m[pivot][c])) pivot = r;
    [m[c], m[pivot]] = [m[pivot], m[c]];
    for (let r = c + 1; r < n; r++) {
      const f = m[r][c] / m[c][c];
      for (let k = c; k <= n; k++) m[r][k] -= f * m[c][k];
    }
  }
  const x = new Array<number>(n).fill(0);
  for (let r = n - 1; r >= 0; r--) {
    let s = m[r][n];
    for (let k = r + 1; k < n; k++) s -= m[r][k] * x[k];
    x[r] = s / m[r][r];
  }
  return x;
}

function dot(a: Float64Array, b: Float64Array): number {
  let s = 0;
  for (let i = 0; i < a.length; i++) s += a[i] * b[i];
  return s;
}

function sumSquares(r: Float64Array): number {
  return dot(r, r);
}

function rootsOf(h: Hairstyle): Float32Array {
  const n = h.offsets.length - 1;
  const roots = new Float32Array(3 * n);
  for (let s = 0; s < n; s++) roots.set(h.points.subarray(3 * h.offsets[s], 3 * h.offsets[s] + 3), 3 * s);
  return roots;
}

function nonRootPoints(h: Hairstyle): Float32Array {
  const n = h.offsets.length - 1;
  const out = new Float32Array(h.points.length - 3 * n);
  let k = 0;
  for (let s = 0; s < n; s++) {
    const from = 3 * (h.offsets[s] + 1);
    const to = 3 * h.offsets[s + 1];
    out.set(h.points.subarray(from, to), k);
    k += to - from;
  }
  return out;
}

/** Every ceil(M / most)-th of M rows (3 values each): deterministic. */
function stride(points: Float32Array | Float64Array, most: number): Float64Array {
  const m = points.length / 3;
  const every = Math.max(1, Math.ceil(m / most));
  const out = new Float64Array(3 * Math.ceil(m / every));
  for (let i = 0, k = 0; i < m; i += every, k++) out.set(points.subarray(3 * i, 3 * i + 3), 3 * k);
  return out;
}

function quantile(values: Float64Array, q: number): number {
  if (values.length === 0) return 0;
  const sorted = Float64Array.from(values).sort();
  // numpy's default (linear) percentile.
  const at = q * (sorted.length - 1);
  const i = Math.floor(at);
  return i + 1 < sorted.length ? sorted[i] + (at - i) * (sorted[i + 1] - sorted[i]) : sorted[i];
}
