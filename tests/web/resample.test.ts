// The page's arc-length resampling (web/src/io/resample.ts) against Python's per-strand scipy
// splines, stored in tests/fixtures/resample/expected.json (tests/python/test_resample.py holds
// tress.core.resample to the same file).
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { readHairstyle } from '../../web/src/io/formats';
import { fromCounts, type Hairstyle } from '../../web/src/io/hairstyle';
import { resampleStrands } from '../../web/src/io/resample';
import { decode, type Encoded, maxAbsDiff, ROOT } from './vectors';

interface Case {
  name: string;
  n: number;
  points?: Encoded;
  counts?: Encoded;
  expected: Encoded;
}

const FIXTURES = `${ROOT}tests/fixtures/`;
const cases = (JSON.parse(readFileSync(`${FIXTURES}resample/expected.json`, 'utf8')) as { cases: Case[] }).cases;
const METRE: Record<string, number> = { edge: 1, 'Curly_100.ply': 1e-3, 'Bangs_100.data': 1e-3 }; // file units

function input(c: Case): Hairstyle {
  if (c.points !== undefined && c.counts !== undefined) {
    return fromCounts(Float32Array.from(decode(c.points)), Array.from(decode(c.counts)), {}, false);
  }
  return readHairstyle(c.name, new Uint8Array(readFileSync(`${FIXTURES}hairutil/${c.name}`)));
}

describe('resampleStrands', () => {
  for (const c of cases) {
    it(`${c.name}: Python's per-strand splines within 1e-6 m`, () => {
      const got = resampleStrands(input(c), c.n);
      const expected = decode(c.expected);
      expect(got.length).toBe(expected.length);
      expect(maxAbsDiff(got, expected) * METRE[c.name]).toBeLessThanOrEqual(1e-6);
    });
  }

  it('keeps every root and tip where it was', () => {
    const h = input(cases[1]);
    const got = resampleStrands(h, 30);
    for (let s = 0; s + 1 < h.offsets.length; s++) {
      const root = 3 * h.offsets[s];
      const tip = 3 * (h.offsets[s + 1] - 1);
      expect([...got.subarray(90 * s, 90 * s + 3)]).toEqual([...h.points.subarray(root, root + 3)]);
      expect(maxAbsDiff(got.subarray(90 * s + 87, 90 * s + 90), h.points.subarray(tip, tip + 3))).toBeLessThanOrEqual(1e-9);
    }
  });

  it('refuses fewer than 2 points', () => {
    expect(() => resampleStrands(input(cases[1]), 1)).toThrow('Cannot resample to 1 points; at least 2 are needed');
  });
});
