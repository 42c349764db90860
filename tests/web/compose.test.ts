// The TypeScript compose against Python's spectral.compose (tests/vectors/compose.json).
import { describe, expect, it } from 'vitest';
import { compose, HIGH_COEFFS, LOW_POINTS, N_POINTS } from '../../web/src/hair/compose';
import { decode, maxAbsDiff, readVectors, type Encoded } from './vectors';

interface ComposeVectors {
  root: Encoded;
  low: Encoded;
  high: Encoded;
  cases: { curliness: number; strands: Encoded }[];
}

const vectors = readVectors<ComposeVectors>('compose.json');
const root = decode(vectors.root) as Float32Array;
const low = decode(vectors.low) as Float32Array;
const high = decode(vectors.high) as Float32Array;
const n = root.length / 3;

describe('compose', () => {
  for (const c of vectors.cases) {
    it(`matches Python within 1e-6 m at curliness ${c.curliness}`, () => {
      expect(vectors.cases[0].strands.shape).toEqual([n, N_POINTS, 3]);
      expect(maxAbsDiff(compose(root, low, high, c.curliness), decode(c.strands))).toBeLessThanOrEqual(1e-6);
    });
  }

  it('without curls is the low-pass hair, with roots in place', () => {
    const plain = compose(root, low, null, 1);
    expect(Array.from(plain)).toEqual(Array.from(compose(root, low, high, 0)));
    for (let s = 0; s < n; s++) {
      expect(Array.from(plain.subarray(s * N_POINTS * 3, s * N_POINTS * 3 + 3))).toEqual(Array.from(root.subarray(3 * s, 3 * s + 3)));
    }
  });

  it('refuses bad shapes and curliness', () => {
    expect(() => compose(new Float32Array(4), low, high, 1)).toThrow('root of N * 3');
    expect(() => compose(root, new Float32Array((n - 1) * LOW_POINTS * 3), high, 1)).toThrow('Expected low');
    expect(() => compose(root, low, new Float32Array(n * HIGH_COEFFS * 2), 1)).toThrow('Expected high');
    expect(() => compose(root, low, high, Number.NaN)).toThrow('curliness must be finite');
  });
});
