// The seeded sampler the browser shares with Python (docs/sampler.md is the specification,
// training/tress/runtime/sampler.py the other implementation; tests/vectors/sampler.json checks both).
//
// The 64-bit LCG state is kept as two uint32 halves: BigInt would be exact too, but allocates on
// every step and is tens of times slower, and a hairstyle draws hundreds of thousands of words.

import constants from '../constants.json';

/** Streams of a hairstyle's draws (docs/sampler.md "Streams"). */
export const STREAM_Z = constants.streams.z;
export const STREAM_GUIDE_ROOTS = constants.streams.guide_roots;
export const STREAM_DENSE_ROOTS = constants.streams.dense_roots;
export const STREAM_CURL = constants.streams.curl;
export const STREAM_CURL_CODES = constants.streams.curl_codes;
export const STREAM_STYLE = constants.streams.style;

/** Seeds are 32-bit so a URL or JSON number carries them exactly (Python's, constants.json). */
export const MAX_SEED = constants.recipe.max_seed;

// 6364136223846793005 = 0x5851f42d_4c957f2d, split for 32-bit arithmetic.
const MUL_HI = 0x5851f42d;
const MUL_LO = 0x4c957f2d;
const MUL_LO_HI16 = MUL_LO >>> 16;
const MUL_LO_LO16 = MUL_LO & 0xffff;
const TWO_32 = 2 ** 32;
const TWO_NEG_24 = 2 ** -24;

// Box-Muller's log, cos and sin by fixed sequences of + - * / (never Math.log/cos/sin, whose last
// bits are the engine's own), with the constants and series of sampler.py, so the normals equal
// Python's bit for bit on every machine (docs/sampler.md "Uniforms and normals").
const LN2 = 0.6931471805599453;
const SQRT2 = 1.4142135623730951;
const HALF_PI = 1.5707963267948966;
const LOG_TERMS = 12;
const TRIG_TERMS = 10;
const ATANH_SERIES = Array.from({ length: LOG_TERMS }, (_, i) => 1 / (2 * i + 1));
const SIN_SERIES = [1];
const COS_SERIES = [1];
for (let i = 1; i < TRIG_TERMS; i++) {
  SIN_SERIES.push(SIN_SERIES[i - 1] / -((2 * i) * (2 * i + 1)));
  COS_SERIES.push(COS_SERIES[i - 1] / -((2 * i - 1) * (2 * i)));
}

/** ln(k 2^-24) for an integer k in 1..2^24: k = m 2^e, m in [0.707, 1.414], ln m = 2 atanh(s). */
export function logOfU1(k: number): number {
  let e = 31 - Math.clz32(k); // k = m 2^e with m in [1, 2); the division below is exact
  let m = k / 2 ** e;
  if (m > SQRT2) {
    m *= 0.5;
    e += 1;
  }
  const s = (m - 1) / (m + 1);
  const s2 = s * s;
  let series = ATANH_SERIES[LOG_TERMS - 1];
  for (let i = LOG_TERMS - 2; i >= 0; i--) series = series * s2 + ATANH_SERIES[i];
  return (e - 24) * LN2 + (2 * s) * series;
}

/** [cos(2 pi t), sin(2 pi t)] for t in [0, 1) a multiple of 2^-24: quadrant, fold, Taylor. */
export function cosSinTurns(t: number): [number, number] {
  const x = t * 4;
  const q = Math.floor(x);
  const f = x - q;
  const swap = f > 0.5;
  const a = (swap ? 1 - f : f) * HALF_PI;
  const a2 = a * a;
  let sinSeries = SIN_SERIES[TRIG_TERMS - 1];
  let cosSeries = COS_SERIES[TRIG_TERMS - 1];
  for (let i = TRIG_TERMS - 2; i >= 0; i--) {
    sinSeries = sinSeries * a2 + SIN_SERIES[i];
    cosSeries = cosSeries * a2 + COS_SERIES[i];
  }
  const sinA = a * sinSeries;
  const cosF = swap ? sinA : cosSeries;
  const sinF = swap ? cosSeries : sinA;
  if (q === 0) return [cosF, sinF];
  if (q === 1) return [-sinF, cosF];
  if (q === 2) return [-cosF, -sinF];
  return [sinF, -cosF];
}

/** Throws unless `value` is an integer in 0..MAX_SEED; returns it. */
export function checkSeed(value: number, name = 'seed'): number {
  if (typeof value !== 'number' || !Number.isInteger(value) || value < 0 || value > MAX_SEED) {
    throw new Error(`${name} must be an integer in 0..${MAX_SEED}, got ${String(value)}`);
  }
  return value;
}

function checkCount(n: number): number {
  if (!Number.isInteger(n) || n < 0) throw new Error(`n must be a non-negative integer, got ${n}`);
  return n;
}

/** O'Neill's pcg32_random_r (XSH-RR), seeded as pcg32_srandom_r(seed, stream). */
export class PCG32 {
  private hi: number;
  private lo: number;
  private readonly incHi: number;
  private readonly incLo: number;

  constructor(seed: number, stream: number) {
    checkSeed(seed);
    checkSeed(stream, 'stream');
    // inc = (stream << 1) | 1 as a 64-bit value: bit 31 of the stream moves into the high half.
    this.incHi = stream >>> 31;
    this.incLo = ((stream << 1) | 1) >>> 0;
    this.hi = this.incHi; // state = 0 * MUL + inc
    this.lo = this.incLo;
    const lo = this.lo + seed;
    this.lo = lo >>> 0;
    this.hi = (this.hi + (lo >= TWO_32 ? 1 : 0)) >>> 0;
    this.step();
  }

  /** state = state * MUL + inc (mod 2^64). */
  private step(): void {
    const hi = this.hi;
    const lo = this.lo;
    // lo * MUL_LO needs its high 32 bits too: 16-bit pieces keep every product exact in a double.
    const a1 = lo >>> 16;
    const a0 = lo & 0xffff;
    const p00 = a0 * MUL_LO_LO16;
    const p10 = a1 * MUL_LO_LO16;
    const p01 = a0 * MUL_LO_HI16;
    const mid = (p00 >>> 16) + (p10 & 0xffff) + (p01 & 0xffff);
    const carryHi = a1 * MUL_LO_HI16 + (p10 >>> 16) + (p01 >>> 16) + (mid >>> 16);
    const prodLo = (((mid & 0xffff) << 16) | (p00 & 0xffff)) >>> 0;
    const prodHi = (carryHi + Math.imul(hi, MUL_LO) + Math.imul(lo, MUL_HI)) >>> 0;
    const sumLo = prodLo + this.incLo;
    this.lo = sumLo >>> 0;
    this.hi = (prodHi + this.incHi + (sumLo >= TWO_32 ? 1 : 0)) >>> 0;
  }

  /** The next output word (uint32). */
  next(): number {
    const hi = this.hi;
    const lo = this.lo;
    this.step();
    // Bits 27..58 of ((old >> 18) ^ old), then a rotate by the top 5 bits of old.
    const xHi = hi ^ (hi >>> 18);
    const xLo = lo ^ ((lo >>> 18) | (hi << 14));
    const xorshifted = ((xLo >>> 27) | (xHi << 5)) >>> 0;
    const rot = hi >>> 27;
    return ((xorshifted >>> rot) | (xorshifted << ((32 - rot) & 31))) >>> 0;
  }

  /** The next n words, (n,) uint32. */
  words(n: number): Uint32Array {
    const out = new Uint32Array(checkCount(n));
    for (let i = 0; i < n; i++) out[i] = this.next();
    return out;
  }

  /** (n,) float64 in [0, 1): (w >> 8) * 2^-24, exact in float32 and float64. */
  uniforms(n: number): Float64Array {
    const out = new Float64Array(checkCount(n));
    for (let i = 0; i < n; i++) out[i] = (this.next() >>> 8) * TWO_NEG_24;
    return out;
  }

  /**
   * (n,) float64 standard normals: Box-Muller on word pairs (u1 in (0, 1], u2 in [0, 1)), cos
   * then sin of each pair; an odd n still consumes the pair and drops the last sine.
   */
  normals(n: number): Float64Array {
    const out = new Float64Array(checkCount(n));
    for (let i = 0; i < n; i += 2) {
      const k = (this.next() >>> 8) + 1; // u1 = k 2^-24
      const t = (this.next() >>> 8) * TWO_NEG_24; // u2
      const r = Math.sqrt(-2 * logOfU1(k));
      const [cos, sin] = cosSinTurns(t);
      out[i] = r * cos;
      if (i + 1 < n) out[i + 1] = r * sin;
    }
    return out;
  }
}

/**
 * Roots drawn from an H x W density map (docs/sampler.md "Roots from a density map").
 *
 * @param weights H * W non-negative cell weights, row-major (cell v * W + u).
 * @param uniforms 3 * n uniforms, interleaved (u0, u1, u2) per root.
 * @returns 2 * n float32, interleaved (u, v) per root.
 */
export function densityRoots(
  weights: Float32Array | Float64Array, h: number, w: number, uniforms: Float64Array,
): Float32Array {
  if (!Number.isInteger(h) || !Number.isInteger(w) || h < 1 || w < 1 || weights.length !== h * w) {
    throw new Error(`Expected an (H, W) map of ${h} x ${w} weights, got ${weights.length} weights`);
  }
  if (uniforms.length % 3 !== 0) {
    throw new Error(`Expected 3 uniforms per root, got ${uniforms.length} uniforms`);
  }
  const pick = picker(weights, 'Density', 'cell');
  const n = uniforms.length / 3;
  const out = new Float32Array(2 * n);
  for (let k = 0; k < n; k++) {
    const cell = pick(uniforms[3 * k]);
    const col = cell % w;
    const row = (cell - col) / w;
    out[2 * k] = (col + uniforms[3 * k + 1]) / w;
    out[2 * k + 1] = (row + uniforms[3 * k + 2]) / h;
  }
  return out;
}

/**
 * Draws indices by weight, as a root picks its cell (docs/sampler.md): the running sums of the
 * weights in float64 and in order, as numpy's cumsum, so both languages pick the same index; a
 * uniform u picks the first index whose running sum exceeds u * total, never one past the last
 * positive weight.
 *
 * @param what names the weights in errors ('Density').
 * @param item names an index in errors ('cell').
 */
export function picker(weights: ArrayLike<number>, what: string, item: string): (u: number) => number {
  const cdf = new Float64Array(weights.length);
  let total = 0;
  let lastPositive = -1;
  for (let i = 0; i < weights.length; i++) {
    const weight = weights[i];
    if (!Number.isFinite(weight) || weight < 0) {
      throw new Error(`${what} weights must be finite and non-negative, got ${weight} at ${item} ${i}`);
    }
    if (weight > 0) lastPositive = i;
    total += weight;
    cdf[i] = total;
  }
  if (!(total > 0)) throw new Error(`${what} weights must have a positive total`);
  return (u) => {
    const target = u * total;
    let low = 0; // first index whose running sum exceeds the target (searchsorted side="right")
    let high = cdf.length;
    while (low < high) {
      const middle = (low + high) >>> 1;
      if (cdf[middle] > target) high = middle;
      else low = middle + 1;
    }
    // Only a target rounded up to the total gets past the last positive weight.
    return Math.min(low, lastPositive);
  };
}

/** (size,) float32 latent draw of a seed: its stream's normals rounded to float32. */
export function latent(seed: number, size: number, stream: number = STREAM_Z): Float32Array {
  return Float32Array.from(new PCG32(seed, stream).normals(size));
}

/**
 * The first n roots of `stream` (3 uniforms each) from an H x W row-major density map.
 *
 * @returns 2 * n float32, interleaved (u, v) per root.
 */
export function roots(
  weights: Float32Array | Float64Array, h: number, w: number, seed: number, n: number, stream: number,
): Float32Array {
  return densityRoots(weights, h, w, new PCG32(seed, stream).uniforms(3 * checkCount(n)));
}

/** The guides' curl codes of a curl seed (stream 5): guides * size float32, guide after guide. */
export function guideCurlCodes(seed: number, guides: number, size: number): Float32Array {
  return latent(seed, checkCount(guides) * checkCount(size), STREAM_CURL_CODES);
}
