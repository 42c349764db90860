// Strands from (root, l^L, l~^H, curliness): training/tress/core/spectral.py `compose`, step for step
// as docs/representation.md "Compose" states it. Every step is linear in the strand, so as in
// Python the recipe runs once on identity inputs to give two operator matrices, and composing is
// then one small matrix product per strand.
import constants from '../constants.json';

// Python's representation (tress.core.spectral.DEFAULT, through constants.json).
export const N_POINTS = constants.representation.n_points; // points per composed strand
export const LOW_CUT = constants.representation.low_cut; // DCT coefficients [0, LOW_CUT) come from the low-pass curve
export const HIGH_CUT = constants.representation.high_cut; // [LOW_CUT, HIGH_CUT) are the curl coefficients; above is zero
export const LOW_POINTS = 2 * LOW_CUT; // points of the stored low-pass curve
export const HIGH_COEFFS = HIGH_CUT - LOW_CUT;

const N_DERIVATIVE = N_POINTS - 1;

// ---------------------------------------------------------------------- the recipe, one curve
/** (tOut x tIn) row-major matrix of the not-a-knot cubic spline through tIn uniform knots in
 * [0, 1], evaluated at tOut uniform points (scipy's CubicSpline(...)(linspace(0, 1, tOut))). */
export function splineOperator(tIn: number, tOut: number): Float64Array {
  if (tIn < 4) throw new Error(`not-a-knot needs at least 4 knots, got ${tIn}`);
  const h = 1 / (tIn - 1);
  // Second derivatives M of the spline of each unit input: A M = B y, with the interior
  // continuity rows and not-a-knot end rows (third derivative continuous at the 2nd and the
  // next-to-last knot). A is tIn x tIn, so plain Gauss-Jordan on [A | B] is exact enough.
  const width = 2 * tIn;
  const system = new Float64Array(tIn * width);
  const set = (row: number, col: number, value: number): void => {
    system[row * width + col] = value;
  };
  set(0, 0, 1); set(0, 1, -2); set(0, 2, 1);
  const last = tIn - 1;
  set(last, last - 2, 1); set(last, last - 1, -2); set(last, last, 1);
  for (let i = 1; i < last; i++) {
    set(i, i - 1, 1); set(i, i, 4); set(i, i + 1, 1);
    const scale = 6 / (h * h);
    set(i, tIn + i - 1, scale); set(i, tIn + i, -2 * scale); set(i, tIn + i + 1, scale);
  }
  const m = solveInPlace(system, tIn); // (tIn x tIn): M = m y
  const out = new Float64Array(tOut * tIn);
  for (let p = 0; p < tOut; p++) {
    const x = p / (tOut - 1);
    const i = Math.min(Math.floor(x / h), tIn - 2); // the interval; t = 1 uses the last one
    const s = x / h - i;
    const r = 1 - s;
    const cLeft = (h * h / 6) * (r * r * r - r);
    const cRight = (h * h / 6) * (s * s * s - s);
    const row = out.subarray(p * tIn, (p + 1) * tIn);
    row[i] += r;
    row[i + 1] += s;
    for (let j = 0; j < tIn; j++) row[j] += cLeft * m[i * tIn + j] + cRight * m[(i + 1) * tIn + j];
  }
  return out;
}

/** Gauss-Jordan with partial pivoting on an n x 2n row-major [A | B]; returns A^-1 B (n x n). */
export function solveInPlace(system: Float64Array, n: number): Float64Array {
  const width = 2 * n;
  for (let col = 0; col < n; col++) {
    let pivot = col;
    for (let row = col + 1; row < n; row++) {
      if (Math.abs(system[row * width + col]) > Math.abs(system[pivot * width + col])) pivot = row;
    }
    if (pivot !== col) {
      for (let k = 0; k < width; k++) {
        const tmp = system[col * width + k];
        system[col * width + k] = system[pivot * width + k];
        system[pivot * width + k] = tmp;
      }
    }
    const inverse = 1 / system[col * width + col];
    for (let k = 0; k < width; k++) system[col * width + k] *= inverse;
    for (let row = 0; row < n; row++) {
      const factor = system[row * width + col];
      if (row === col || factor === 0) continue;
      for (let k = 0; k < width; k++) system[row * width + k] -= factor * system[col * width + k];
    }
  }
  const out = new Float64Array(n * n);
  for (let row = 0; row < n; row++) out.set(system.subarray(row * width + n, (row + 1) * width), row * n);
  return out;
}

/** (n x n) row-major orthonormal DCT-II matrix (scipy.fft.dct type 2, norm "ortho"); its
 * transpose is the inverse, the orthonormal DCT-III. */
export function dctMatrix(n: number): Float64Array {
  const out = new Float64Array(n * n);
  for (let k = 0; k < n; k++) {
    const scale = Math.sqrt((k === 0 ? 1 : 2) / n);
    for (let i = 0; i < n; i++) out[k * n + i] = scale * Math.cos((Math.PI * k * (2 * i + 1)) / (2 * n));
  }
  return out;
}

interface Operators {
  fromLow: Float64Array; // (N_POINTS x LOW_POINTS) row-major: low-pass curve -> root-centred strand
  fromHigh: Float64Array; // (N_POINTS x HIGH_COEFFS) row-major: curl coefficients -> offsets
}

let cached: Operators | undefined;

/** The operators, from the recipe run on each unit low point and each unit curl coefficient. */
function operators(): Operators {
  if (cached) return cached;
  const spline = splineOperator(LOW_POINTS, N_POINTS);
  const dct = dctMatrix(N_DERIVATIVE);

  // Coefficients -> inverse DCT -> cumulative sum from 0: one column of a strand operator.
  const integrateBand = (coeffs: Float64Array, into: Float64Array, col: number, cols: number): void => {
    let position = 0;
    for (let p = 1; p < N_POINTS; p++) {
      let d = 0;
      for (let k = 0; k < N_DERIVATIVE; k++) d += dct[k * N_DERIVATIVE + (p - 1)] * coeffs[k];
      position += d;
      into[p * cols + col] = position;
    }
  };

  const fromLow = new Float64Array(N_POINTS * LOW_POINTS);
  for (let j = 0; j < LOW_POINTS; j++) {
    const coeffs = new Float64Array(N_DERIVATIVE);
    // Spline of the unit input to N_POINTS, derivative, DCT; only the low band is kept (the
    // spline's own leakage above LOW_CUT is discarded).
    for (let k = 0; k < LOW_CUT; k++) {
      let sum = 0;
      for (let t = 0; t < N_DERIVATIVE; t++) {
        sum += dct[k * N_DERIVATIVE + t] * (spline[(t + 1) * LOW_POINTS + j] - spline[t * LOW_POINTS + j]);
      }
      coeffs[k] = sum;
    }
    integrateBand(coeffs, fromLow, j, LOW_POINTS);
  }

  const fromHigh = new Float64Array(N_POINTS * HIGH_COEFFS);
  for (let j = 0; j < HIGH_COEFFS; j++) {
    const coeffs = new Float64Array(N_DERIVATIVE);
    coeffs[LOW_CUT + j] = 1;
    integrateBand(coeffs, fromHigh, j, HIGH_COEFFS);
  }
  cached = { fromLow, fromHigh };
  return cached;
}

// ---------------------------------------------------------------------- compose
/**
 * Rebuild N strands of N_POINTS points from roots, low-pass curves and curl coefficients,
 * computed in float64 and rounded to float32, as spectral.compose in Python.
 *
 * @param root N * 3: each strand's root position (world, m).
 * @param low N * LOW_POINTS * 3: root-centred low-pass curves, strand-major then point then xyz.
 * @param high N * HIGH_COEFFS * 3: DCT coefficients of the derivative, same layout; null gives
 *   the low-pass hair.
 * @param curliness scales the high band: 0 the low-pass hair, 1 the original, 2 double curls.
 * @returns N * N_POINTS * 3 float32: strand-major, root first, xyz interleaved.
 */
export function compose(
  root: Float32Array, low: Float32Array, high: Float32Array | null, curliness: number,
): Float32Array {
  if (root.length % 3 !== 0) throw new Error(`Expected root of N * 3 values, got ${root.length}`);
  const n = root.length / 3;
  if (low.length !== n * LOW_POINTS * 3) {
    throw new Error(`Expected low of N * ${LOW_POINTS} * 3 = ${n * LOW_POINTS * 3} values for N = ${n}, got ${low.length}`);
  }
  if (high !== null && high.length !== n * HIGH_COEFFS * 3) {
    throw new Error(`Expected high of N * ${HIGH_COEFFS} * 3 = ${n * HIGH_COEFFS * 3} values for N = ${n}, got ${high.length}`);
  }
  if (!Number.isFinite(curliness)) throw new Error(`curliness must be finite, got ${curliness}`);
  const { fromLow, fromHigh } = operators();
  const curls = high !== null && curliness !== 0 ? high : null;
  const points = new Float64Array(N_POINTS * 3);
  const scaled = new Float64Array(HIGH_COEFFS * 3);
  const out = new Float32Array(n * N_POINTS * 3);
  for (let s = 0; s < n; s++) {
    points.fill(0);
    expand(fromLow, LOW_POINTS, low, s, 1, scaled, points);
    // curliness times the coefficients first, as Python scales high before the product.
    if (curls !== null) expand(fromHigh, HIGH_COEFFS, curls, s, curliness, scaled, points);
    const rx = root[3 * s];
    const ry = root[3 * s + 1];
    const rz = root[3 * s + 2];
    const o = s * N_POINTS * 3;
    for (let p = 0; p < 3 * N_POINTS; p += 3) {
      out[o + p] = points[p] + rx;
      out[o + p + 1] = points[p + 1] + ry;
      out[o + p + 2] = points[p + 2] + rz;
    }
  }
  return out;
}

/**
 * Strands from..to of `low` (N * LOW_POINTS * 3 low-pass curves) as root-centred points, and of
 * `high` (N * HIGH_COEFFS * 3 curl coefficients) as the offsets their curls add at curliness 1:
 * N * N_POINTS * 3 float32 each, written at the same strands of `lowInto` and `curlInto`
 * (CurlBands). A strand is then its root + low + curliness x curl; null skips that band.
 */
export function bands(
  low: Float32Array | null, high: Float32Array | null, from: number, to: number,
  lowInto: Float32Array, curlInto: Float32Array,
): void {
  const { fromLow, fromHigh } = operators();
  for (let s = from; s < to; s++) {
    for (let p = 0; p < N_POINTS; p++) {
      const o = (s * N_POINTS + p) * 3;
      if (low !== null) bandPoint(fromLow, LOW_POINTS, low, s * LOW_POINTS * 3, p, lowInto, o);
      if (high !== null) bandPoint(fromHigh, HIGH_COEFFS, high, s * HIGH_COEFFS * 3, p, curlInto, o);
    }
  }
}

/**
 * Row p of `operator` (rows of `cols` values) times the cols x 3 values of `input` from `base`: xyz,
 * summed in float64 and rounded once on the way into `into` at `o`.
 */
export function bandPoint(operator: Float64Array, cols: number, input: Float32Array, base: number, p: number, into: Float32Array, o: number): void {
  let x = 0;
  let y = 0;
  let z = 0;
  for (let j = 0; j < cols; j++) {
    const a = operator[p * cols + j];
    x += a * input[base + 3 * j];
    y += a * input[base + 3 * j + 1];
    z += a * input[base + 3 * j + 2];
  }
  into[o] = x;
  into[o + 1] = y;
  into[o + 2] = z;
}

/**
 * Adds `operator` (N_POINTS x cols) times strand s's cols x 3 values of `input`, each first
 * multiplied by `scale`, to `points` (N_POINTS * 3 float64). `scaled` is room for cols x 3 values.
 */
function expand(
  operator: Float64Array, cols: number, input: Float32Array, s: number, scale: number, scaled: Float64Array, points: Float64Array,
): void {
  const base = s * cols * 3;
  for (let q = 0; q < 3 * cols; q++) scaled[q] = scale * input[base + q];
  for (let p = 0; p < N_POINTS; p++) {
    let x = 0;
    let y = 0;
    let z = 0;
    for (let j = 0; j < cols; j++) {
      const a = operator[p * cols + j];
      x += a * scaled[3 * j];
      y += a * scaled[3 * j + 1];
      z += a * scaled[3 * j + 2];
    }
    points[3 * p] += x;
    points[3 * p + 1] += y;
    points[3 * p + 2] += z;
  }
}
