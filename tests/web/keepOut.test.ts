// The keep-out stage (web/src/hair/keepOut.ts) and the head grid it reads, against what Python's
// tress.runtime.keepout wrote in tests/vectors/keep_out.json with the shipped package's head_grid.bin.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { N_POINTS } from '../../web/src/hair/compose';
import { HeadGrid } from '../../web/src/hair/headGrid';
import { PCG32 } from '../../web/src/hair/sampler';
import { evenOffsets, keepOut } from '../../web/src/hair/keepOut';
import { parseManifest } from '../../web/src/worker/pipeline';
import { decode, maxAbsDiff, readVectors, ROOT, type Encoded } from './vectors';

interface KeepOutVectors {
  tolerance: number;
  points: Encoded;
  distance: Encoded;
  normal: Encoded;
  strands: Encoded;
  kept_out: Encoded;
  face: { strands: Encoded; entering: number; kept_out: Encoded };
}

const MODELS = `${ROOT}web/public/models/`;
const manifest = parseManifest(JSON.parse(readFileSync(`${MODELS}manifest.json`, 'utf8')));
const grid = new HeadGrid(new Uint8Array(readFileSync(`${MODELS}${manifest.head_grid.file}`)), manifest.head_grid);
const vectors = readVectors<KeepOutVectors>('keep_out.json');
const f32 = (e: Encoded): Float32Array => decode(e) as Float32Array;

describe('HeadGrid', () => {
  it('reads the distances and normals Python reads, past the grid too', () => {
    const points = f32(vectors.points);
    const distance = new Float64Array(points.length / 3);
    const normals = new Float64Array(points.length);
    const normal = new Float64Array(3);
    for (let k = 0; k < distance.length; k++) {
      distance[k] = grid.distance(points[3 * k], points[3 * k + 1], points[3 * k + 2], normal);
      normals.set(normal, 3 * k);
    }
    expect(maxAbsDiff(distance, f32(vectors.distance))).toBeLessThanOrEqual(1e-6);
    expect(maxAbsDiff(normals, f32(vectors.normal))).toBeLessThanOrEqual(1e-4);
  });

  it('finds a point clear only where its distance is positive, and most points away from the skin clear', () => {
    // Points over the grid's box and 3 cm past it, float32 as strands are, and in float64 as
    // keep-out's walk holds them; plus the keep-out vectors' strands, which touch the skin.
    const [nx, ny, nz] = manifest.head_grid.shape;
    const { lo, step } = manifest.head_grid;
    const u = new PCG32(5, 11).uniforms(3 * 300_000);
    const size = [nx, ny, nz].map((n) => (n - 1) * step + 0.06);
    const points = Float64Array.from(u, (v, i) => lo[i % 3] - 0.03 + v * size[i % 3]);
    const strands = f32(vectors.strands);
    let clear = 0;
    let wrong = 0;
    for (const set of [points, Float32Array.from(points), strands]) {
      for (let k = 0; k < set.length; k += 3) {
        if (!grid.clear(set[k], set[k + 1], set[k + 2])) continue;
        clear++;
        if (!(grid.distance(set[k], set[k + 1], set[k + 2]) > 0)) wrong++;
      }
    }
    expect(wrong).toBe(0);
    expect(clear).toBeGreaterThan(0.5 * (2 * points.length + strands.length) / 3);
    expect(grid.clear(Number.NaN, 0, 0)).toBe(false);
  });

  it('refuses a file of the wrong size, naming the sizes', () => {
    expect(() => new HeadGrid(new Uint8Array(10), { ...manifest.head_grid, shape: [2, 2, 2] }))
      .toThrow('Expected 32 bytes for a 2 x 2 x 2 head grid, found 10');
  });
});

describe('keepOut', () => {
  const strands = f32(vectors.strands);
  const kept = keepOut(strands, evenOffsets(strands.length / (3 * N_POINTS), N_POINTS), grid);
  const size = N_POINTS * 3;

  it('gives the strands Python gives', () => {
    expect(maxAbsDiff(kept, f32(vectors.kept_out))).toBeLessThanOrEqual(vectors.tolerance);
  });

  it('keeps roots and segment lengths, leaves strands outside the head alone, and takes points out', () => {
    let inside = 0;
    let insideBefore = 0;
    for (let s = 0; s < strands.length / size; s++) {
      const o = s * size;
      expect([kept[o], kept[o + 1], kept[o + 2]]).toEqual([strands[o], strands[o + 1], strands[o + 2]]);
      for (let i = 1; i < N_POINTS; i++) {
        const a = o + 3 * i;
        const length = (p: Float32Array): number => Math.hypot(p[a] - p[a - 3], p[a + 1] - p[a - 2], p[a + 2] - p[a - 1]);
        expect(Math.abs(length(kept) - length(strands))).toBeLessThan(1e-6);
        if (grid.distance(strands[a], strands[a + 1], strands[a + 2]) < 0) insideBefore++;
        if (grid.distance(kept[a], kept[a + 1], kept[a + 2]) < 0) inside++;
      }
    }
    // Enough points inside for the test to mean something (the vector's deepest strands of one
    // sample: 800-1,500 points on the models so far).
    expect(insideBefore).toBeGreaterThan(500);
    expect(inside).toBeLessThan(insideBefore / 10);
    // The vector's last strands never reach into the head: untouched, bit for bit.
    const last = strands.length - size;
    expect(kept.subarray(last)).toEqual(strands.subarray(last));
  });

  it('takes ragged strands, and refuses offsets that do not cover the points', () => {
    // Two strands of 60 and 40 points: each is kept out as the same points in a 100-point strand would be.
    const first = strands.subarray(0, 60 * 3);
    const ragged = keepOut(Float32Array.from([...first, ...strands.subarray(size, size + 40 * 3)]), [0, 60, 100], grid);
    expect(ragged.subarray(0, 180)).toEqual(keepOut(first, [0, 60], grid));
    expect(() => keepOut(new Float32Array(9), [0, 2], grid)).toThrow('keepOut needs offsets from 0 to the 3 points, got 2 offsets ending at 2');
  });
});

describe('keepOut with the face', () => {
  const strands = f32(vectors.face.strands);
  const n = strands.length / (3 * N_POINTS);
  const kept = keepOut(strands, evenOffsets(n, N_POINTS), grid, true);
  const { lo, hi } = manifest.head_grid.face;
  const crossing = (p: Float32Array, s: number): boolean => {
    for (let i = 1; i < N_POINTS; i++) {
      const a = 3 * (s * N_POINTS + i);
      if ([0, 1, 2].every((c) => p[a + c] > lo[c] && p[a + c] < hi[c])) return true;
    }
    return false;
  };

  it('gives the strands Python gives', () => {
    expect(maxAbsDiff(kept, f32(vectors.face.kept_out))).toBeLessThanOrEqual(vectors.tolerance);
  });

  it('takes every strand out of the face, roots kept, and leaves it alone without the face', () => {
    const entering = vectors.face.entering;
    expect(entering).toBeGreaterThanOrEqual(8);
    expect(Array.from({ length: entering }, (_, s) => crossing(keepOut(strands, evenOffsets(n, N_POINTS), grid), s))
      .filter(Boolean).length).toBeGreaterThanOrEqual(entering / 2);
    for (let s = 0; s < n; s++) {
      expect(crossing(kept, s)).toBe(false);
      const o = 3 * s * N_POINTS;
      expect([kept[o], kept[o + 1], kept[o + 2]]).toEqual([strands[o], strands[o + 1], strands[o + 2]]);
    }
  });
});
