// Fitting an opened hairstyle onto the canonical scalp: training/tress/placement/align.py (align(...,
// conform=True), up and front guessed, no yaw) in the page. Hairstyles from other frames and
// units (CT2Hair scans in millimetres with +X up, TressFX grooms) are moved by a uniform scale, a
// rotation of the guessed axes and a translation fitted so the roots lie on the head, then
// conformed to it without reshaping (conform.ts). The residuals, weights and thresholds are
// align.py's (head.json) on the same analytic head (head.ts); Python fits them with scipy's
// least_squares, here a damped Gauss-Newton on the same four parameters (log scale,
// translation) does. Past MAX_ROOTS roots and max_points hair points the fit looks at an evenly
// strided sample where Python uses every root and a seeded random sample of the points.
//
// A file that does not look like a whole hairstyle (its roots cover little of the scalp, or the
// fit gives strands no human has) is still aligned, with align.py's warnings: the page asks
// before showing it.
import constants from './head.json';
import { conform } from './conform';
import { CANONICAL_HEAD, type Vec3 } from './head';
import { coverage, toUv } from './scalp';
import type { Hairstyle } from '../io/hairstyle';

/** Roots this far from the skin (median, metres) mean the hairstyle is in another frame. */
export const FIT_THRESHOLD = 0.005;
const A = constants.align;
const SCALP_MIN = constants.scalp.box_min;
const SCALP_MAX = constants.scalp.box_max;
const MAX_ROOTS = 4000; // roots the fit looks at, at most: each costs an sdf per residual
const ITERATIONS = 50;

type Axis = '+x' | '-x' | '+y' | '-y' | '+z' | '-z';

export interface Alignment {
  /** The fitted and conformed strands (metres, canonical frame), rootUv on the canonical scalp. */
  hairstyle: Hairstyle;
  up: Axis;
  front: Axis;
  /** p' = scale * rotation p + translation before conforming; rotation row-major 3 x 3. */
  scale: number;
  rotation: number[];
  translation: Vec3;
  /** Distance of the fitted roots from the skin before conforming, mm. */
  rootMedianMm: number;
  rootP95Mm: number;
  /** Share of the scalp's uv cells (align.py COVERAGE_GRID a side) holding a root. */
  coverage: number;
  /** Why the file may not be a whole hairstyle (align.py _doubts); empty when it looks like one. */
  warnings: string[];
}

/** Median distance of the roots from the skin, metres. */
export function rootDistance(h: Hairstyle): number {
  const roots = rootsOf(h);
  const d = new Float64Array(roots.length / 3);
  for (let i = 0; i < d.length; i++) d[i] = Math.abs(CANONICAL_HEAD.sdf(roots[3 * i], roots[3 * i + 1], roots[3 * i + 2]));
  return quantile(d, 0.5);
}

/** Guesses the axes (align.py guess_axes), fits the similarity and conforms the hair to the head. */
export function alignToScalp(h: Hairstyle): Alignment {
  const fit = fitSimilarity(h);
  const moved = transformAll(h.points, fit.rotation, fit.translation, fit.scale);
  const points = Float32Array.from(conform(Float32Array.from(moved), h.offsets));
  const n = h.offsets.length - 1;
  const rootUv = new Float32Array(2 * n);
  const lengths = new Float64Array(n);
  for (let s = 0; s < n; s++) {
    const r = 3 * h.offsets[s];
    rootUv.set(toUv(points[r], points[r + 1], points[r + 2]), 2 * s);
    for (let i = h.offsets[s] + 1; i < h.offsets[s + 1]; i++) {
      lengths[s] += Math.hypot(points[3 * i] - points[3 * i - 3], points[3 * i + 1] - points[3 * i - 2], points[3 * i + 2] - points[3 * i - 1]);
    }
  }
  const covered = coverage(rootUv);
  const width = h.width === undefined ? undefined : h.width.map((w) => w * fit.scale);
  return {
    ...fit,
    hairstyle: { points, offsets: h.offsets, rootUv, guide: h.guide, width, dropped: h.dropped },
    coverage: covered,
    warnings: doubts(covered, quantile(lengths, 0.5)),
  };
}

/** align.py's fit: guessed axes, then log scale and translation by least squares. */
export function fitSimilarity(h: Hairstyle): Omit<Alignment, 'hairstyle' | 'coverage' | 'warnings'> {
  const n = h.offsets.length - 1;
  if (n === 0) throw new Error('Expected a hairstyle with at least one strand');
  const head = CANONICAL_HEAD;
  const { up, front } = guessAxes(h);
  const basis = axesBasis(up, front);
  const roots = transformAll(rootsOf(h), basis, [0, 0, 0], 1);
  const sampleRoots = stride(roots, MAX_ROOTS);
  const samplePoints = transformAll(stride(nonRootPoints(h), A.max_points), basis, [0, 0, 0], 1);

  // Initial guess (align.py): horizontal extents give the scale, the roots' box centre and top
  // meet the scalp's.
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  const centre: Vec3 = [0, 0, 0];
  for (let i = 0; i < roots.length; i++) {
    const a = i % 3;
    lo[a] = Math.min(lo[a], roots[i]);
    hi[a] = Math.max(hi[a], roots[i]);
    centre[a] += roots[i];
  }
  for (let a = 0; a < 3; a++) centre[a] /= n;
  const extent = (a: number): number => Math.max(hi[a] - lo[a], 1e-12);
  const scale0 = Math.sqrt(((SCALP_MAX[0] - SCALP_MIN[0]) / extent(0)) * ((SCALP_MAX[2] - SCALP_MIN[2]) / extent(2)));
  const target = [(SCALP_MIN[0] + SCALP_MAX[0]) / 2, SCALP_MAX[1], (SCALP_MIN[2] + SCALP_MAX[2]) / 2];
  const source = [(lo[0] + hi[0]) / 2, hi[1], (lo[2] + hi[2]) / 2];
  let x = [Math.log(scale0), ...[0, 1, 2].map((a) => target[a] - scale0 * (source[a] - centre[a]))];

  const m = sampleRoots.length / 3;
  const k = samplePoints.length / 3;
  const insideWeight = A.inside_weight * Math.sqrt(m / Math.max(k, 1));
  const residuals = (p: number[]): Float64Array => {
    const s = Math.exp(p[0]);
    const r = new Float64Array(2 * m + k);
    for (let i = 0; i < m; i++) {
      const [px, py, pz] = moved(sampleRoots, i, centre, s, p);
      r[i] = head.sdf(px, py, pz);
      r[m + i] = A.cap_weight * Math.min(py - A.root_y_min, 0);
    }
    for (let i = 0; i < k; i++) {
      const [px, py, pz] = moved(samplePoints, i, centre, s, p);
      r[2 * m + i] = insideWeight * Math.min(head.field(px, py, pz), 0);
    }
    return r;
  };
  x = gaussNewton(residuals, x, [1e-7, 1e-8, 1e-8, 1e-8]);

  const scale = Math.exp(x[0]);
  const translation: Vec3 = [0, 1, 2].map((a) => x[1 + a] - scale * centre[a]) as Vec3;
  const distances = new Float64Array(n);
  for (let s = 0; s < n; s++) {
    const [px, py, pz] = moved(roots, s, centre, scale, x);
    distances[s] = Math.abs(head.sdf(px, py, pz)) * 1e3;
  }
  return {
    up, front, scale, rotation: basis, translation,
    rootMedianMm: quantile(distances, 0.5), rootP95Mm: quantile(distances, 0.95),
  };
}

/** Python's '{:.0%}': halves round to even. */
function percent(v: number): string {
  const p = 100 * v;
  const r = p - Math.floor(p) === 0.5 ? 2 * Math.round(p / 2) : Math.round(p);
  return `${r}%`;
}

/** align.py _doubts, in its words. */
function doubts(covered: number, medianLength: number): string[] {
  const out: string[] = [];
  if (covered < A.min_coverage) {
    out.push(`the roots cover ${percent(covered)} of the scalp (a whole hairstyle covers `
      + `${percent(A.min_coverage)} or more): a partial hairstyle is scaled to fill the scalp`);
  }
  const [lo, hi] = A.length_range;
  if (!(lo <= medianLength && medianLength <= hi)) {
    out.push(`the fit gives strands a median length of ${Number(medianLength.toPrecision(3))} m (human `
      + `hair: ${lo} to ${hi} m): the scale is implausible`);
  }
  return out;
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
    if (along <= -A.hang_fraction * lengths[s]) hanging++;
  }
  if (hanging / n < A.hang_share) {
    up = '+y';
    u = AXES[up];
  }
  const height = new Float64Array(n);
  for (let s = 0; s < n; s++) height[s] = roots[3 * s] * u[0] + roots[3 * s + 1] * u[1] + roots[3 * s + 2] * u[2];
  const cut = quantile(height, A.nape_quantile);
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
