// Equal-arc-length resampling of ragged strands: training/tress/core/resample.py (Hairstyle.resample)
// in the page, a strand at a time. Each strand, its repeated points dropped, is a not-a-knot
// cubic spline against chord length (scipy's CubicSpline); the spline is evaluated at FINE x n
// even chord steps, and the n output points are placed at even arc length along that polyline.
// Python solves all strands of a point count as one banded system; a strand's own tridiagonal
// solve here gives the same splines to rounding (tests/web/resample.test.ts, 1e-6 m).
import { HairstyleError, type Hairstyle, strandCount } from './hairstyle';

const FINE = 8; // evaluation points per output point when measuring the spline's arc length
const DUPLICATE = 1e-9; // a segment shorter than this fraction of its strand repeats a point: dropped

/**
 * @returns (N * n * 3) float32: every strand of `h` resampled to n points, strand after strand.
 */
export function resampleStrands(h: Hairstyle, n: number): Float32Array {
  if (!Number.isInteger(n) || n < 2) throw new HairstyleError(`Cannot resample to ${n} points; at least 2 are needed`);
  const count = strandCount(h);
  const out = new Float32Array(count * n * 3);
  for (let s = 0; s < count; s++) {
    const kept = withoutRepeats(h.points, h.offsets[s], h.offsets[s + 1]);
    if (kept.length < 6) throw new HairstyleError(`Strand ${s} has zero length (all its points coincide)`);
    out.set(kept.length === 6 ? line(kept, n) : spline(kept, n), s * n * 3);
  }
  return out;
}

/** The strand's points [start, end) as float64, without those repeating the one before. */
function withoutRepeats(points: Float32Array, start: number, end: number): Float64Array {
  const seg = new Float64Array(end - start);
  let total = 0;
  for (let i = start + 1; i < end; i++) {
    const dx = points[3 * i] - points[3 * i - 3];
    const dy = points[3 * i + 1] - points[3 * i - 2];
    const dz = points[3 * i + 2] - points[3 * i - 1];
    seg[i - start] = Math.sqrt(dx * dx + dy * dy + dz * dz);
    total += seg[i - start];
  }
  const kept: number[] = [points[3 * start], points[3 * start + 1], points[3 * start + 2]];
  for (let i = start + 1; i < end; i++) {
    if (seg[i - start] > DUPLICATE * total) kept.push(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
  }
  return Float64Array.from(kept);
}

/** Two points: n evenly along the segment. */
function line(y: Float64Array, n: number): Float64Array {
  const out = new Float64Array(3 * n);
  for (let i = 0; i < n; i++) {
    const t = i === n - 1 ? 1 : i * (1 / (n - 1)); // np.linspace's
    for (let c = 0; c < 3; c++) out[3 * i + c] = (1 - t) * y[c] + t * y[3 + c];
  }
  return out;
}

/** m >= 3 points (3m values): n points at even arc length along their spline. */
function spline(y: Float64Array, n: number): Float64Array {
  const m = y.length / 3;
  const { chord, coeffs } = fit(y);
  // The piece of chord parameter s: chord[k] <= s < chord[k + 1], the end in the last piece.
  // Both passes below ask for growing s, so the search goes on from the last piece found.
  let k = 0;
  const evaluate = (s: number, into: Float64Array, at: number): void => {
    if (s < chord[k]) k = 0;
    while (k < m - 2 && chord[k + 1] <= s) k++;
    const z = s - chord[k];
    for (let c = 0; c < 3; c++) {
      const q = 12 * k + 4 * c;
      into[at + c] = ((coeffs[q] * z + coeffs[q + 1]) * z + coeffs[q + 2]) * z + coeffs[q + 3];
    }
  };
  // The fine polyline at f even chord steps, and its running arc length.
  const f = FINE * n;
  const length = chord[m - 1];
  const step = length / (f - 1);
  const s = new Float64Array(f);
  const arc = new Float64Array(f);
  const here = new Float64Array(3);
  const before = new Float64Array(3);
  for (let j = 0; j < f; j++) {
    s[j] = j * step; // the last one too, as Python takes them (within rounding of the length)
    evaluate(s[j], here, 0);
    if (j > 0) arc[j] = arc[j - 1] + Math.hypot(here[0] - before[0], here[1] - before[1], here[2] - before[2]);
    before.set(here);
  }
  // n even arc steps, each mapped back to its chord parameter (np.interp) and evaluated.
  const out = new Float64Array(3 * n);
  const total = arc[f - 1];
  let j = 0;
  for (let i = 0; i < n; i++) {
    const target = i === n - 1 ? total : i * (total / (n - 1));
    while (j < f - 2 && arc[j + 1] <= target) j++;
    const span = arc[j + 1] - arc[j];
    const param = span > 0 ? s[j] + ((s[j + 1] - s[j]) / span) * (target - arc[j]) : s[j];
    evaluate(param, out, 3 * i);
  }
  return out;
}

/**
 * The not-a-knot cubic spline through m points (3m values) against chord length, as
 * scipy.interpolate.CubicSpline builds it: the knots, and each piece's cubic in the offset from
 * its knot, 4 coefficients (highest first) per axis, 12 per piece.
 */
function fit(y: Float64Array): { chord: Float64Array; coeffs: Float64Array } {
  const m = y.length / 3;
  const chord = new Float64Array(m);
  for (let k = 1; k < m; k++) {
    chord[k] = chord[k - 1] + Math.hypot(y[3 * k] - y[3 * k - 3], y[3 * k + 1] - y[3 * k - 2], y[3 * k + 2] - y[3 * k - 1]);
  }
  const dx = new Float64Array(m - 1);
  const slope = new Float64Array(3 * (m - 1));
  for (let k = 0; k < m - 1; k++) {
    dx[k] = chord[k + 1] - chord[k];
    for (let c = 0; c < 3; c++) slope[3 * k + c] = (y[3 * k + 3 + c] - y[3 * k + c]) / dx[k];
  }
  // The tridiagonal system for the knot derivatives: lower[k] is row k's entry in column k - 1,
  // upper[k] its entry in column k + 1.
  const lower = new Float64Array(m);
  const diag = new Float64Array(m);
  const upper = new Float64Array(m);
  const rhs = new Float64Array(3 * m);
  if (m === 3) { // both not-a-knot ends coincide: CubicSpline's parabola through the points
    diag[0] = 1; upper[0] = 1;
    lower[1] = dx[1]; diag[1] = 2 * (dx[0] + dx[1]); upper[1] = dx[0];
    lower[2] = 1; diag[2] = 1;
    for (let c = 0; c < 3; c++) {
      rhs[c] = 2 * slope[c];
      rhs[3 + c] = 3 * (dx[0] * slope[3 + c] + dx[1] * slope[c]);
      rhs[6 + c] = 2 * slope[3 + c];
    }
  } else {
    for (let k = 1; k < m - 1; k++) {
      lower[k] = dx[k];
      diag[k] = 2 * (dx[k - 1] + dx[k]);
      upper[k] = dx[k - 1];
      for (let c = 0; c < 3; c++) rhs[3 * k + c] = 3 * (dx[k] * slope[3 * (k - 1) + c] + dx[k - 1] * slope[3 * k + c]);
    }
    let d = chord[2] - chord[0];
    diag[0] = dx[1];
    upper[0] = d;
    for (let c = 0; c < 3; c++) rhs[c] = ((dx[0] + 2 * d) * dx[1] * slope[c] + dx[0] * dx[0] * slope[3 + c]) / d;
    d = chord[m - 1] - chord[m - 3];
    diag[m - 1] = dx[m - 3];
    lower[m - 1] = d;
    const last = dx[m - 2];
    for (let c = 0; c < 3; c++) {
      rhs[3 * (m - 1) + c] = (last * last * slope[3 * (m - 3) + c] + (2 * d + last) * dx[m - 3] * slope[3 * (m - 2) + c]) / d;
    }
  }
  const ds = solveTridiagonal(lower, diag, upper, rhs);
  // CubicHermiteSpline's pieces from the knot values and derivatives.
  const coeffs = new Float64Array(12 * (m - 1));
  for (let k = 0; k < m - 1; k++) {
    for (let c = 0; c < 3; c++) {
      const a = ds[3 * k + c];
      const b = ds[3 * k + 3 + c];
      const t = (a + b - 2 * slope[3 * k + c]) / dx[k];
      const q = 12 * k + 4 * c;
      coeffs[q] = t / dx[k];
      coeffs[q + 1] = (slope[3 * k + c] - a) / dx[k] - t;
      coeffs[q + 2] = a;
      coeffs[q + 3] = y[3 * k + c];
    }
  }
  return { chord, coeffs };
}

/**
 * Tridiagonal solve with partial pivoting (LAPACK's gtsv), three right-hand sides: the
 * not-a-knot end rows are not diagonally dominant. Overwrites its arguments; returns the 3m
 * solution.
 */
function solveTridiagonal(lower: Float64Array, diag: Float64Array, upper: Float64Array, rhs: Float64Array): Float64Array {
  const m = diag.length;
  const second = new Float64Array(m); // fill-in two columns right of the diagonal after a swap
  for (let k = 0; k < m - 1; k++) {
    if (Math.abs(diag[k]) >= Math.abs(lower[k + 1])) {
      const factor = lower[k + 1] / diag[k];
      diag[k + 1] -= factor * upper[k];
      for (let c = 0; c < 3; c++) rhs[3 * (k + 1) + c] -= factor * rhs[3 * k + c];
    } else { // swap rows k and k + 1
      const factor = diag[k] / lower[k + 1];
      diag[k] = lower[k + 1];
      const u = diag[k + 1];
      diag[k + 1] = upper[k] - factor * u;
      if (k < m - 2) {
        second[k] = upper[k + 1];
        upper[k + 1] = -factor * second[k];
      }
      upper[k] = u;
      for (let c = 0; c < 3; c++) {
        const r = rhs[3 * k + c];
        rhs[3 * k + c] = rhs[3 * (k + 1) + c];
        rhs[3 * (k + 1) + c] = r - factor * rhs[3 * k + c];
      }
    }
  }
  for (let k = m - 1; k >= 0; k--) {
    for (let c = 0; c < 3; c++) {
      let v = rhs[3 * k + c];
      if (k + 1 < m) v -= upper[k] * rhs[3 * (k + 1) + c];
      if (k + 2 < m) v -= second[k] * rhs[3 * (k + 2) + c];
      rhs[3 * k + c] = v / diag[k];
    }
  }
  return rhs;
}
