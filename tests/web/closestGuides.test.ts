// Each dense strand's closest guides and weights (the .usda's groom_closest_guides and
// groom_guide_weights) against Python's tress.core.closest_guides, bit for bit, ties included: the
// rule for hair from a file, and a generated groom's from its blend weights with the .usda
// Python writes with them.
import { describe, expect, it } from 'vitest';
import { closestGuides, fromBlend } from '../../web/src/io/closestGuides';
import { writeHairstyle } from '../../web/src/io/formats';
import { type Hairstyle } from '../../web/src/io/hairstyle';
import { decode, readVectors, type Encoded } from './vectors';

interface Case {
  points: Encoded;
  offsets: number[];
  guide: boolean[];
  root_uv?: Encoded;
  strand: Encoded;
  guides: Encoded;
  weights: Encoded;
}

interface BlendCase {
  points: Encoded;
  offsets: number[];
  guide: boolean[];
  root_uv: Encoded;
  near: Encoded;
  weights: Encoded;
  closest: Encoded;
  closest_weights: Encoded;
  usda: string;
}

const doc = readVectors<{ cases: Case[]; blend: BlendCase }>('closest_guides.json');

describe('closest guides', () => {
  it.each(doc.cases.map((c, i) => [i, c] as const))('case %i matches Python exactly', (_, c) => {
    const h: Hairstyle = {
      points: decode(c.points) as Float32Array,
      offsets: Uint32Array.from(c.offsets),
      guide: Uint8Array.from(c.guide, Number),
      ...(c.root_uv ? { rootUv: decode(c.root_uv) as Float32Array } : {}),
      dropped: 0,
    };
    const near = closestGuides(h);
    expect(near).not.toBeNull();
    expect(Array.from(near?.strand ?? [])).toEqual(Array.from(decode(c.strand)));
    expect(Array.from(near?.guides ?? [])).toEqual(Array.from(decode(c.guides)));
    expect(Array.from(near?.weights ?? [])).toEqual(Array.from(decode(c.weights)));
  });

  it('a hairstyle without guide strands has none', () => {
    const h: Hairstyle = { points: new Float32Array([0, 0, 0, 0, 1, 0]), offsets: Uint32Array.from([0, 2]), dropped: 0 };
    expect(closestGuides(h)).toBeNull();
    expect(closestGuides({ ...h, guide: Uint8Array.from([0]) })).toBeNull();
  });

  describe('from the blend weights', () => {
    const b = doc.blend;
    const h: Hairstyle = {
      points: decode(b.points) as Float32Array, offsets: Uint32Array.from(b.offsets),
      guide: Uint8Array.from(b.guide, Number), rootUv: decode(b.root_uv) as Float32Array, dropped: 0,
    };
    const n = b.guide.filter((g) => !g).length;
    const strand = Uint32Array.from({ length: n }, (_, s) => s);
    const guide = Uint32Array.from({ length: b.guide.length - n }, (_, j) => n + j);
    const near = decode(b.near) as Float32Array;
    const weights = decode(b.weights) as Float32Array;
    const neighbours = b.near.shape[1];

    it('keeps the three largest weights, ties to the nearer, as Python does', () => {
      const closest = fromBlend(near, weights, neighbours, strand, guide);
      expect(Array.from(closest.guides)).toEqual(Array.from(decode(b.closest)));
      expect(Array.from(closest.weights)).toEqual(Array.from(decode(b.closest_weights)));
    });

    it('writes the .usda Python writes with them', () => {
      const closest = fromBlend(near, weights, neighbours, strand, guide);
      expect(new TextDecoder().decode(writeHairstyle('blend.usda', h, { closest }))).toBe(b.usda);
      // and not the rule's: the file says the model's weights
      expect(new TextDecoder().decode(writeHairstyle('blend.usda', h))).not.toBe(b.usda);
    });

    it('rejects neighbours and closest guides that do not fit', () => {
      expect(() => fromBlend(near.subarray(1), weights, neighbours, strand, guide))
        .toThrow(`Expected neighbours and weights of ${n} x (B >= 3) values for ${n} strands, got ${near.length - 1} and ${weights.length} with B = 8`);
      expect(() => fromBlend(near.map((v) => v + 20), weights, neighbours, strand, guide)).toThrow('Expected neighbours to be guide positions in 0..9');
      const closest = fromBlend(near, weights, neighbours, strand, guide);
      expect(() => writeHairstyle('blend.usda', h, { closest: { ...closest, guides: closest.guides.map(() => 0) } }))
        .toThrow('blend.usda: closest guides must be indices of guide strands');
      expect(() => writeHairstyle('blend.usda', { ...h, guide: undefined }, { closest }))
        .toThrow('blend.usda: closest guides were given for a hairstyle without guide strands');
    });
  });
});
