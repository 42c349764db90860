// Hair placed by the similarity fit, conformed to the canonical head without reshaping it:
// training/tress/placement/conform.py in the page, on the same analytic head (head.ts) and constants
// (head.json), in float64 and in Python's order of operations, so the strands are Python's to
// rounding (tests/web/conform.test.ts against tests/vectors/align.json). The three steps:
//
// 1. warp: space moves along the rays from the cranium centre by the roots' distance from the
//    skin, smoothed over directions and fading with height above the skin;
// 2. roots: each root onto the skin by a translation fading along the strand (points lying low
//    on the head move with it);
// 3. push-out: points still closer to the skin than the clearance move along averaged normals by
//    a smooth raised-cosine envelope per strand, so the strand bends over centimetres.
//
// One difference: past WARP_ROOTS strands the warp looks at an evenly strided sample of the roots
// where Python draws a seeded random one (numpy's generator is not reproduced here).
import constants from './head.json';
import { CANONICAL_HEAD, type Head, length } from './head';

const C = constants.conform;
const [WARP_ROWS, WARP_COLS] = C.warp_grid;
/**
 * Metres of field past which push-out skips a point's sdf (ten field evaluations): there the sdf
 * is past the clearance too, so the point needs no push, as in Python. The closest call on 4M
 * points around the head is in the eye sockets (field 12 mm, sdf negative: head/sdf.py's line
 * distance misses the carved sockets); tests/web/align.test.ts checks the bound.
 */
export const FIELD_CULL = 0.02;

/**
 * @param points xyz of every strand's points back to back, root first, canonical frame (metres).
 * @param offsets (N + 1) strand i is points offsets[i] .. offsets[i + 1] - 1.
 * @returns the conformed points, a new float64 array.
 */
export function conform(points: ArrayLike<number>, offsets: ArrayLike<number>, head: Head = CANONICAL_HEAD): Float64Array {
  const n = offsets.length - 1;
  if (n < 1 || offsets[0] !== 0 || 3 * offsets[n] !== points.length) {
    throw new Error(`conform needs offsets from 0 to the ${points.length / 3} points, got ${offsets.length} offsets ending at ${offsets[n]}`);
  }
  const p = Float64Array.from(points);
  warp(p, offsets, head);
  placeRoots(p, offsets, head);
  pushOut(p, offsets, head);
  return p;
}

/** 1 at t <= 0 to 0 at t >= 1, with zero first and second derivatives at both ends. */
function fade(t: number): number {
  const c = Math.min(Math.max(t, 0), 1);
  return 1 - c * c * c * (c * (6 * c - 15) + 10);
}

/** Arc length of every point from its strand's root (conform.py _arc: one running sum, as numpy). */
function arcLengths(p: Float64Array, offsets: ArrayLike<number>): Float64Array {
  const m = p.length / 3;
  const total = new Float64Array(m);
  for (let i = 1; i < m; i++) {
    const dx = p[3 * i] - p[3 * i - 3];
    const dy = p[3 * i + 1] - p[3 * i - 2];
    const dz = p[3 * i + 2] - p[3 * i - 1];
    total[i] = total[i - 1] + Math.sqrt(dx * dx + dy * dy + dz * dz);
  }
  const arc = new Float64Array(m);
  for (let s = 0; s + 1 < offsets.length; s++) {
    for (let i = offsets[s]; i < offsets[s + 1]; i++) arc[i] = total[i] - total[offsets[s]];
  }
  return arc;
}

/** Step 1, in place: points moved along the rays so the roots' smoothed distance vanishes. */
function warp(p: Float64Array, offsets: ArrayLike<number>, head: Head): void {
  const [cx, cy, cz] = head.crownCentre;
  const n = offsets.length - 1;
  const every = Math.max(1, Math.ceil(n / C.warp_roots));
  const k = Math.ceil(n / every);
  const rays = new Float64Array(3 * k);
  const distance = new Float64Array(k);
  for (let r = 0; r < k; r++) {
    const i = 3 * offsets[r * every];
    rays[3 * r] = p[i] - cx;
    rays[3 * r + 1] = p[i + 1] - cy;
    rays[3 * r + 2] = p[i + 2] - cz;
    distance[r] = head.sdf(p[i], p[i + 1], p[i + 2]);
  }
  const table = smoothedDistance(rays, distance);
  const d = new Float64Array(3);
  for (let i = 0; i < p.length; i += 3) {
    d[0] = p[i] - cx;
    d[1] = p[i + 1] - cy;
    d[2] = p[i + 2] - cz;
    const radius = Math.max(length(d), 1e-9); // a point at the centre stays
    const height = Math.max(head.field(p[i], p[i + 1], p[i + 2]), 0);
    for (let a = 0; a < 3; a++) d[a] /= radius;
    const move = -lookup(table, d) * fade(height / C.warp_height);
    for (let a = 0; a < 3; a++) p[i + a] += (move / radius) * (p[i + a] - head.crownCentre[a]);
  }
}

/**
 * (WARP_ROWS * WARP_COLS) Gaussian-kernel average of the roots' signed distances over directions,
 * falling to 0 away from the roots (a prior weight of a tenth of the kernel mass roots see).
 */
function smoothedDistance(rays: Float64Array, distance: Float64Array): Float64Array {
  const k = distance.length;
  const d = new Float64Array(3 * k);
  for (let r = 0; r < k; r++) {
    const norm = length(rays.subarray(3 * r, 3 * r + 3));
    for (let a = 0; a < 3; a++) d[3 * r + a] = rays[3 * r + a] / norm;
  }
  const width = (C.warp_degrees * Math.PI) / 180;
  const w2 = width * width;
  const cells = WARP_ROWS * WARP_COLS;
  const mass = new Float64Array(cells);
  const sum = new Float64Array(cells);
  for (let t = 0; t < WARP_ROWS; t++) {
    const theta = ((t + 0.5) * Math.PI) / WARP_ROWS;
    for (let a = 0; a < WARP_COLS; a++) {
      const phi = (a * 2 * Math.PI) / WARP_COLS;
      const gx = Math.sin(theta) * Math.sin(phi);
      const gy = Math.cos(theta);
      const gz = Math.sin(theta) * Math.cos(phi);
      let m = 0;
      let s = 0;
      for (let r = 0; r < k; r++) {
        const weight = Math.exp((gx * d[3 * r] + gy * d[3 * r + 1] + gz * d[3 * r + 2] - 1) / w2);
        m += weight;
        s += weight * distance[r];
      }
      mass[t * WARP_COLS + a] = m;
      sum[t * WARP_COLS + a] = s;
    }
  }
  const seen = new Float64Array(k);
  for (let r = 0; r < k; r++) seen[r] = lookup(mass, d.subarray(3 * r, 3 * r + 3));
  const prior = 0.1 * median(seen);
  for (let c = 0; c < cells; c++) sum[c] /= mass[c] + prior;
  return sum;
}

/** Bilinear value of a polar (from +Y) x azimuth (atan2(x, z)) table at a unit direction. */
function lookup(table: Float64Array, d: ArrayLike<number>): number {
  const rows = WARP_ROWS;
  const cols = WARP_COLS;
  const theta = (Math.acos(Math.min(Math.max(d[1], -1), 1)) * rows) / Math.PI - 0.5;
  const tau = 2 * Math.PI;
  const phi = ((((Math.atan2(d[0], d[2]) % tau) + tau) % tau) * cols) / tau;
  const t0 = Math.min(Math.max(Math.floor(theta), 0), rows - 2);
  const ft = Math.min(Math.max(theta - t0, 0), 1);
  const p0 = ((Math.floor(phi) % cols) + cols) % cols;
  const fp = phi - Math.floor(phi);
  const p1 = (p0 + 1) % cols;
  const at = (r: number, c: number): number => table[r * cols + c];
  const top = (1 - fp) * at(t0, p0) + fp * at(t0, p1);
  const bottom = (1 - fp) * at(t0 + 1, p0) + fp * at(t0 + 1, p1);
  return (1 - ft) * top + ft * bottom;
}

/** Step 2, in place: each root onto the skin, the move fading along its strand. */
function placeRoots(p: Float64Array, offsets: ArrayLike<number>, head: Head): void {
  const arc = arcLengths(p, offsets);
  for (let s = 0; s + 1 < offsets.length; s++) {
    const first = offsets[s];
    const last = offsets[s + 1] - 1;
    const r = 3 * first;
    const onSkin = head.project(p[r], p[r + 1], p[r + 2]);
    const move = [onSkin[0] - p[r], onSkin[1] - p[r + 1], onSkin[2] - p[r + 2]];
    const reach = Math.max(Math.min(C.root_fade, arc[last]), 1e-12); // a collapsed fit: no NaN
    for (let i = first; i <= last; i++) {
      const low = fade(Math.max(head.field(p[3 * i], p[3 * i + 1], p[3 * i + 2]), 0) / C.root_height);
      const weight = Math.max(fade(arc[i] / reach), low);
      for (let a = 0; a < 3; a++) p[3 * i + a] += move[a] * weight;
    }
  }
}

/** Step 3, in place: points out to the clearance along the normal by a smooth envelope per strand. */
function pushOut(p: Float64Array, offsets: ArrayLike<number>, head: Head): void {
  const m = p.length / 3;
  const need = new Float64Array(m);
  const normal = new Float64Array(3);
  // A strand no round pushes stays as it is, so it needs nothing in the next round either.
  const active = new Uint8Array(offsets.length - 1).fill(1);
  for (let round = 0; round < C.push_rounds; round++) {
    const arc = arcLengths(p, offsets);
    let any = false;
    for (let s = 0; s + 1 < offsets.length; s++) {
      if (active[s] === 0) continue;
      const a = offsets[s];
      const b = offsets[s + 1];
      let total = 0;
      for (let i = a + 1; i < b; i++) {
        const [x, y, z] = [p[3 * i], p[3 * i + 1], p[3 * i + 2]];
        const clearance = C.margin * (1 - fade(arc[i] / C.margin_ramp));
        need[i] = head.field(x, y, z) > FIELD_CULL ? 0 : Math.max(clearance - head.sdf(x, y, z), 0);
        total += need[i];
      }
      need[a] = 0;
      if (!(total > 0)) {
        active[s] = 0;
        continue;
      }
      any = true;
      const count = b - a;
      const width = new Float64Array(count);
      const normals = new Float64Array(3 * count);
      for (let j = 0; j < count; j++) {
        // A bump of height h and half width w rises at most h pi / (2 w).
        width[j] = Math.max(C.push_width, (need[a + j] * Math.PI) / (2 * C.push_slope));
        head.normal(p[3 * (a + j)], p[3 * (a + j) + 1], p[3 * (a + j) + 2], normal);
        normals.set(normal, 3 * j);
      }
      const lift = new Float64Array(count);
      const direction = new Float64Array(3 * count);
      for (let i = 0; i < count; i++) {
        let highest = 0;
        for (let j = 0; j < count; j++) {
          const x = Math.min(Math.max(Math.abs(arc[a + i] - arc[a + j]) / width[j], 0), 1);
          const weight = need[a + j] * (0.5 * (1 + Math.cos(Math.PI * x))); // raised cosine
          highest = Math.max(highest, weight);
          // Along the normals where the points need it, averaged by the same bumps: per-point
          // normals turn fast around the ears and would shear the strand.
          for (let c = 0; c < 3; c++) direction[3 * i + c] += weight * normals[3 * j + c];
        }
        // The root stays on the skin: the push grows from it over the first MARGIN_RAMP.
        lift[i] = Math.max(highest * (1 - fade(arc[a + i] / C.margin_ramp)), need[a + i]);
      }
      for (let i = 0; i < count; i++) {
        const norm = Math.max(length(direction.subarray(3 * i, 3 * i + 3)), 1e-12);
        for (let c = 0; c < 3; c++) p[3 * (a + i) + c] += lift[i] * (direction[3 * i + c] / norm);
      }
    }
    if (!any) break;
  }
}

/** numpy.median. */
function median(values: Float64Array): number {
  const sorted = Float64Array.from(values).sort();
  const h = sorted.length >> 1;
  return sorted.length % 2 === 1 ? sorted[h] : 0.5 * (sorted[h - 1] + sorted[h]);
}
