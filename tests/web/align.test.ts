// The page's alignment (web/src/hair/align.ts, conform.ts, head.ts, scalp.ts) against
// training/tress/placement/align.py and tress.placement.conform on the hairutil fixtures (CT2Hair scans: millimetres,
// +X up) and a 20-strand swatch of one (tests/vectors/align.json, tress_export.align_vectors).
import { describe, expect, it } from 'vitest';
import { alignToScalp, FIT_THRESHOLD, fitSimilarity, guessAxes, rootDistance } from '../../web/src/hair/align';
import { conform, FIELD_CULL } from '../../web/src/hair/conform';
import { CANONICAL_HEAD } from '../../web/src/hair/head';
import constants from '../../web/src/hair/head.json';
import { decode, type Encoded, maxAbsDiff, readVectors } from './vectors';

interface Case {
  name: string;
  offsets: number[];
  points: Encoded;
  up: string;
  front: string;
  scale: number;
  rotation: number[];
  translation: number[];
  root_median_mm: number;
  root_p95_mm: number;
  moved: Encoded;
  conformed: Encoded;
  root_uv: Encoded;
  coverage: number;
  warnings: string[];
}

const { cases } = readVectors<{ cases: Case[] }>('align.json');
const opened = (c: Case) => ({ points: decode(c.points) as Float32Array, offsets: Uint32Array.from(c.offsets), dropped: 0 });

describe.each(cases)('$name', (c) => {
  it('conforms the similarity-moved strands as tress.placement.conform does, within 1e-9 m', () => {
    // Measured 2e-13 m: the same float64 operations in the same order, on the same analytic head.
    expect(maxAbsDiff(conform(decode(c.moved), c.offsets), decode(c.conformed))).toBeLessThan(1e-9);
  });

  it('fits the similarity tress align fits', () => {
    const h = opened(c);
    expect(guessAxes(h)).toEqual({ up: c.up, front: c.front });
    expect(rootDistance(h)).toBeGreaterThan(FIT_THRESHOLD);
    const fit = fitSimilarity(h);
    expect(fit.rotation).toEqual(c.rotation);
    // Two least-squares solvers stopping on their own tolerances: 1e-7 relative on the whole
    // fixtures, 2e-5 on the swatch, whose few roots leave the scale loosely pinned.
    expect(Math.abs(fit.scale / c.scale - 1)).toBeLessThan(5e-5);
    expect(maxAbsDiff(fit.translation, c.translation)).toBeLessThan(1e-5);
    expect(fit.rootMedianMm).toBeCloseTo(c.root_median_mm, 2);
  });

  it('aligns the file as align(up="auto", front="auto", conform=True) does, within 1e-5 m', () => {
    const fit = alignToScalp(opened(c));
    // Measured: 2e-7 m on the whole fixtures, 7e-6 m on the swatch (the fit's tolerance, above).
    expect(maxAbsDiff(fit.hairstyle.points, decode(c.conformed))).toBeLessThan(1e-5);
    expect(fit.hairstyle.offsets).toEqual(Uint32Array.from(c.offsets));
    // The scalp map's table at every eighth polar knot (head.json): roots within 6e-3 uv of
    // Python's (those past the hairline, where rho^2 climbs fastest, the farthest).
    expect(maxAbsDiff(fit.hairstyle.rootUv!, decode(c.root_uv))).toBeLessThan(6e-3);
    expect(fit.coverage).toBe(c.coverage);
    expect(fit.warnings).toEqual(c.warnings);
  });
});

it('a partial swatch is named as one, a whole fixture is not', () => {
  expect(cases.map((c) => c.warnings.length)).toEqual([0, 0, 1]);
  expect(cases[2].warnings[0]).toMatch(/^the roots cover 8% of the scalp .*partial hairstyle/);
  expect(cases[2].coverage).toBeLessThan(constants.align.min_coverage);
});

it(`push-out may skip the sdf where the field is past ${FIELD_CULL} m: the sdf is past the clearance there`, () => {
  // 200,000 points in and around the head's box (the eye sockets, where sdf and field disagree
  // most, included by a denser cloud around them).
  let seed = 7;
  const random = (): number => ((seed = (Math.imul(seed, 1664525) + 1013904223) >>> 0) / 2 ** 32);
  let closest = Infinity;
  for (let i = 0; i < 200_000; i++) {
    const eye = i % 4 === 0;
    const x = eye ? (random() < 0.5 ? -1 : 1) * 0.035 + 0.03 * (random() - 0.5) : 0.3 * random() - 0.15;
    const y = eye ? 1.722 + 0.03 * (random() - 0.5) : 1.5 + 0.42 * random();
    const z = eye ? 0.104 + 0.03 * (random() - 0.5) : 0.3 * random() - 0.15;
    if (CANONICAL_HEAD.field(x, y, z) > FIELD_CULL) closest = Math.min(closest, CANONICAL_HEAD.sdf(x, y, z));
  }
  expect(closest).toBeGreaterThan(constants.conform.margin);
});

it('refuses an empty hairstyle', () => {
  expect(() => alignToScalp({ points: new Float32Array(0), offsets: new Uint32Array([0]), dropped: 0 }))
    .toThrow('Expected a hairstyle with at least one strand');
});
