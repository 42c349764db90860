// Each dense strand's closest guides and weights (the .usda's groom_closest_guides and
// groom_guide_weights) against Python's tress.core.closest_guides, bit for bit, ties included.
import { describe, expect, it } from 'vitest';
import { closestGuides } from '../../web/src/io/closestGuides';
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

const doc = readVectors<{ cases: Case[] }>('closest_guides.json');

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
});
