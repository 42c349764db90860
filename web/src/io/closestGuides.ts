// Each dense strand's closest guides and their weights, as Unreal's groom keeps them
// (groom_closest_guides / groom_guide_weights); training/tress/core/closest_guides.py, where both
// sources are explained, computes the same numbers (tests/vectors/closest_guides.json).
//
// fromBlend, for generated hair: of the densifier's blend weights over a strand's 8 nearest
// guides, the K = 3 largest, largest first (ties: the nearer neighbour first), each divided by
// the three's sum (float64, added in that order; stored float32).
//
// closestGuides, for hair from a file (no model weights): the K = 3 guides nearest in root uv (squared float64 distances, ties to the lower strand
// index), w_j = 1 / (d_j + EPS) normalised to sum 1 (float64, stored float32); root positions
// where there is no root uv; with fewer than three guides the last slots repeat the nearest
// guide with weight 0.

import constants from '../constants.json';
import { type Hairstyle, strandCount } from './hairstyle';

/** Unreal's triplet of closest guides (Python's, constants.json). */
export const K = constants.closest_guides.k;
/** The densifier's distance_eps: a strand on a guide gets almost all its weight. */
export const EPS = constants.closest_guides.eps;

/** strand: (M) hairstyle indices of the dense (not guide) strands, in order; guides: (M * K)
 * hairstyle indices of each one's closest guides, nearest first; weights: (M * K) summing to 1
 * per strand. */
export interface ClosestGuides {
  strand: Uint32Array;
  guides: Uint32Array;
  weights: Float32Array;
}

/** The rule above for a hairstyle with guide flags; null when it has no guide strand. */
export function closestGuides(h: Hairstyle): ClosestGuides | null {
  const n = strandCount(h);
  const flags = h.guide;
  if (!flags || !flags.some((g) => g !== 0)) return null;
  const dims = h.rootUv ? 2 : 3;
  const key = (s: number, c: number): number => (h.rootUv ? h.rootUv[2 * s + c] : h.points[3 * h.offsets[s] + c]);
  const guide: number[] = [];
  const strand: number[] = [];
  for (let s = 0; s < n; s++) (flags[s] ? guide : strand).push(s);
  const out: ClosestGuides = {
    strand: Uint32Array.from(strand), guides: new Uint32Array(K * strand.length), weights: new Float32Array(K * strand.length),
  };
  const best = new Float64Array(K);
  const index = new Uint32Array(K);
  strand.forEach((s, m) => {
    best.fill(Infinity);
    index.fill(0);
    guide.forEach((g, j) => {
      let d2 = 0;
      for (let c = 0; c < dims; c++) {
        const diff = key(s, c) - key(g, c);
        d2 += diff * diff;
      }
      let slot = 0; // after every stored one not farther
      while (slot < K && best[slot] <= d2) slot++;
      for (let q = K - 1; q > slot; q--) { best[q] = best[q - 1]; index[q] = index[q - 1]; }
      if (slot < K) { best[slot] = d2; index[slot] = j; }
    });
    const inverse = Array.from(best, (d2) => 1 / (Math.sqrt(d2) + EPS)); // 0 in the empty slots
    let total = inverse[0];
    for (let q = 1; q < K; q++) total += inverse[q];
    for (let q = 0; q < K; q++) {
      out.guides[K * m + q] = guide[best[q] === Infinity ? index[0] : index[q]];
      out.weights[K * m + q] = inverse[q] / total;
    }
  });
  return out;
}

/**
 * The blend's three largest weights (the rule above) as ClosestGuides. near: (M * neighbours)
 * each strand's neighbours as positions in `guide`, nearest first (densify's dense_near, float32);
 * weights: (M * neighbours) their blend weights; strand: (M) the strands' hairstyle indices;
 * guide: (G) the guides' hairstyle indices.
 */
export function fromBlend(near: Float32Array, weights: Float32Array, neighbours: number, strand: Uint32Array,
  guide: Uint32Array): ClosestGuides {
  const m = strand.length;
  if (!Number.isInteger(neighbours) || neighbours < K || near.length !== m * neighbours || weights.length !== near.length) {
    throw new Error(`Expected neighbours and weights of ${m} x (B >= ${K}) values for ${m} strands, got `
      + `${near.length} and ${weights.length} with B = ${neighbours}`);
  }
  const out: ClosestGuides = { strand, guides: new Uint32Array(K * m), weights: new Float32Array(K * m) };
  const top = new Int32Array(K);
  for (let s = 0; s < m; s++) {
    const row = s * neighbours;
    top.fill(-1);
    for (let j = 0; j < neighbours; j++) {
      const w = weights[row + j];
      const position = near[row + j];
      if (!Number.isInteger(position) || position < 0 || position >= guide.length) {
        throw new Error(`Expected neighbours to be guide positions in 0..${guide.length - 1}, got ${position}`);
      }
      if (!Number.isFinite(w) || w < 0) throw new Error(`Expected finite, non-negative blend weights, got ${w}`);
      // strictly larger to go ahead: ties keep the nearer neighbour first, as a stable sort
      let slot = 0;
      while (slot < K && top[slot] >= 0 && weights[row + top[slot]] >= w) slot++;
      for (let q = K - 1; q > slot; q--) top[q] = top[q - 1];
      if (slot < K) top[slot] = j;
    }
    let total = weights[row + top[0]];
    for (let q = 1; q < K; q++) total += weights[row + top[q]];
    if (!(total > 0)) throw new Error('Expected finite, non-negative blend weights with a positive one per strand');
    for (let q = 0; q < K; q++) {
      out.guides[K * s + q] = guide[near[row + top[q]]];
      out.weights[K * s + q] = weights[row + top[q]] / total;
    }
  }
  return out;
}
