// Strands into (root, l^L, l~^H): training/tress/core/spectral.py `decompose`, the inverse of
// compose.ts, for the edits of a hairstyle someone opens (worker/edit.ts). As in Python the recipe
// (derivative, DCT, low band integrated and spline-sampled to LOW_POINTS, nudged so compose
// gives the band back exactly; the curl band as it is) runs once on unit strands to give two
// operator matrices, and decomposing is one small matrix product per strand.
import { type Hairstyle, strandCount } from '../io/hairstyle';
import { resampleStrands } from '../io/resample';
import { bandPoint, dctMatrix, HIGH_COEFFS, HIGH_CUT, LOW_CUT, LOW_POINTS, N_POINTS, solveInPlace, splineOperator } from './compose';
import { toUv } from './scalp';

const N_DERIVATIVE = N_POINTS - 1;

/** N strands as the models read them. */
export interface Spectrum {
  rootUv: Float32Array; // N * 2
  root: Float32Array; // N * 3
  low: Float32Array; // N * LOW_POINTS * 3, root-centred
  high: Float32Array; // N * HIGH_COEFFS * 3, DCT coefficients of the derivative
}

interface Operators {
  low: Float64Array; // (LOW_POINTS x N_POINTS) row-major: strand -> low-pass curve
  high: Float64Array; // (HIGH_COEFFS x N_POINTS): strand -> curl coefficients
}

let cached: Operators | undefined;

function operators(): Operators {
  if (cached) return cached;
  const dct = dctMatrix(N_DERIVATIVE);
  const down = splineOperator(N_POINTS, LOW_POINTS);
  const correct = bandCorrection(dct);
  const low = new Float64Array(LOW_POINTS * N_POINTS);
  const high = new Float64Array(HIGH_COEFFS * N_POINTS);
  const coeffs = new Float64Array(HIGH_CUT);
  const full = new Float64Array(N_POINTS);
  const sampled = new Float64Array(LOW_POINTS);
  for (let i = 0; i < N_POINTS; i++) {
    // The unit strand e_i: its derivative is +1 at step i - 1 and -1 at step i.
    for (let k = 0; k < HIGH_CUT; k++) {
      coeffs[k] = (i > 0 ? dct[k * N_DERIVATIVE + i - 1] : 0) - (i < N_DERIVATIVE ? dct[k * N_DERIVATIVE + i] : 0);
    }
    // The low band back to a curve from the origin, then LOW_POINTS spline samples of it.
    let position = 0;
    for (let p = 1; p < N_POINTS; p++) {
      let d = 0;
      for (let k = 0; k < LOW_CUT; k++) d += dct[k * N_DERIVATIVE + p - 1] * coeffs[k];
      position += d;
      full[p] = position;
    }
    for (let j = 0; j < LOW_POINTS; j++) {
      let sum = 0;
      for (let p = 0; p < N_POINTS; p++) sum += down[j * N_POINTS + p] * full[p];
      sampled[j] = sum;
    }
    correct(sampled, coeffs);
    for (let j = 0; j < LOW_POINTS; j++) low[j * N_POINTS + i] = sampled[j];
    for (let k = 0; k < HIGH_COEFFS; k++) high[k * N_POINTS + i] = coeffs[LOW_CUT + k];
  }
  cached = { low, high };
  return cached;
}

/**
 * spectral._exact_band: a function that nudges LOW_POINTS samples (root fixed) by the
 * minimum-norm change that makes compose's low band of them exactly `band` (the first LOW_CUT
 * values of its second argument). B (LOW_CUT x LOW_POINTS - 1) maps the non-root samples to the
 * band; its pseudo-inverse is B^T (B B^T)^-1, B having full row rank.
 */
function bandCorrection(dct: Float64Array): (samples: Float64Array, band: Float64Array) => void {
  const up = splineOperator(LOW_POINTS, N_POINTS);
  const cols = LOW_POINTS - 1;
  const b = new Float64Array(LOW_CUT * cols);
  for (let q = 0; q < cols; q++) {
    for (let k = 0; k < LOW_CUT; k++) {
      let sum = 0;
      for (let t = 0; t < N_DERIVATIVE; t++) {
        sum += dct[k * N_DERIVATIVE + t] * (up[(t + 1) * LOW_POINTS + q + 1] - up[t * LOW_POINTS + q + 1]);
      }
      b[k * cols + q] = sum;
    }
  }
  const system = new Float64Array(LOW_CUT * 2 * LOW_CUT); // [B B^T | I]
  for (let r = 0; r < LOW_CUT; r++) {
    for (let c = 0; c < LOW_CUT; c++) {
      let sum = 0;
      for (let q = 0; q < cols; q++) sum += b[r * cols + q] * b[c * cols + q];
      system[r * 2 * LOW_CUT + c] = sum;
    }
    system[r * 2 * LOW_CUT + LOW_CUT + r] = 1;
  }
  const inverse = solveInPlace(system, LOW_CUT);
  const pinv = new Float64Array(cols * LOW_CUT);
  for (let q = 0; q < cols; q++) {
    for (let c = 0; c < LOW_CUT; c++) {
      let sum = 0;
      for (let r = 0; r < LOW_CUT; r++) sum += b[r * cols + q] * inverse[r * LOW_CUT + c];
      pinv[q * LOW_CUT + c] = sum;
    }
  }
  const residual = new Float64Array(LOW_CUT);
  return (samples, band) => {
    for (let k = 0; k < LOW_CUT; k++) {
      let sum = 0;
      for (let q = 0; q < cols; q++) sum += b[k * cols + q] * samples[q + 1];
      residual[k] = band[k] - sum;
    }
    for (let q = 0; q < cols; q++) {
      let sum = 0;
      for (let k = 0; k < LOW_CUT; k++) sum += pinv[q * LOW_CUT + k] * residual[k];
      samples[q + 1] += sum;
    }
  };
}

/**
 * spectral.as_dense: the N * N_POINTS * 3 strands decompose reads, resampled by arc length
 * unless every strand has N_POINTS points already.
 */
export function denseStrands(h: Hairstyle): Float32Array {
  const n = strandCount(h);
  for (let s = 0; s < n; s++) if (h.offsets[s + 1] - h.offsets[s] !== N_POINTS) return resampleStrands(h, N_POINTS);
  return h.points;
}

/**
 * The hairstyle's spectrum (spectral.decompose): roots and the curves of denseStrands(h), root uv
 * from the hairstyle, else the canonical scalp's projection of the roots.
 */
export function decompose(h: Hairstyle): Spectrum {
  const strands = denseStrands(h);
  const n = strandCount(h);
  const root = new Float32Array(3 * n);
  for (let s = 0; s < n; s++) root.set(strands.subarray(s * N_POINTS * 3, s * N_POINTS * 3 + 3), 3 * s);
  let rootUv = h.rootUv;
  if (rootUv === undefined) {
    rootUv = new Float32Array(2 * n);
    for (let s = 0; s < n; s++) rootUv.set(toUv(root[3 * s], root[3 * s + 1], root[3 * s + 2]), 2 * s);
  }
  const ops = operators();
  return { rootUv, root, low: apply(ops.low, LOW_POINTS, strands, n), high: apply(ops.high, HIGH_COEFFS, strands, n) };
}

/** (rows x N_POINTS) operator on each of n strands: n * rows * 3 float32. */
function apply(operator: Float64Array, rows: number, strands: Float32Array, n: number): Float32Array {
  const out = new Float32Array(n * rows * 3);
  for (let s = 0; s < n; s++) {
    for (let r = 0; r < rows; r++) bandPoint(operator, N_POINTS, strands, s * N_POINTS * 3, r, out, (s * rows + r) * 3);
  }
  return out;
}
