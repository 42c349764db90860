// The TypeScript sampler against the vectors Python wrote (tests/vectors/sampler.json,
// docs/sampler.md): words, uniforms, normals, latents and roots bit for bit.
import { describe, expect, it } from 'vitest';
import {
  latent, MAX_SEED, PCG32, roots, densityRoots, STREAM_GUIDE_ROOTS, STREAM_Z,
} from '../../web/src/hair/sampler';
import { decode, readVectors, type Encoded } from './vectors';

interface SamplerVectors {
  reference: { seed: number; stream: number; words: Encoded };
  density: Encoded;
  cases: {
    seed: number;
    words_stream_1: Encoded;
    uniforms_stream_1: Encoded;
    normals_stream_1: Encoded;
    roots_stream_2: Encoded;
  }[];
}

const vectors = readVectors<SamplerVectors>('sampler.json');
const density = decode(vectors.density) as Float32Array;
const [H, W] = vectors.density.shape;

describe('PCG32', () => {
  it('gives the pcg32_random_r check words of docs/sampler.md', () => {
    const { seed, stream, words } = vectors.reference;
    const ours = new PCG32(seed, stream).words(6);
    expect(Array.from(ours)).toEqual([0xa15c02b7, 0x7b47f409, 0xba1d3330, 0x83d2f293, 0xbfa4784b, 0xcbed606e]);
    expect(Array.from(ours)).toEqual(Array.from(decode(words)));
  });

  it('continues a stream across calls', () => {
    const whole = new PCG32(7, 3).words(10);
    const parts = new PCG32(7, 3);
    expect(Array.from([...parts.words(4), ...parts.words(6)])).toEqual(Array.from(whole));
  });

  for (const c of vectors.cases) {
    describe(`seed ${c.seed}`, () => {
      it('words and uniforms equal Python exactly', () => {
        expect(Array.from(new PCG32(c.seed, STREAM_Z).words(16))).toEqual(Array.from(decode(c.words_stream_1)));
        expect(Array.from(new PCG32(c.seed, STREAM_Z).uniforms(16))).toEqual(Array.from(decode(c.uniforms_stream_1)));
      });

      it('normals and latents equal Python exactly', () => {
        const expected = decode(c.normals_stream_1);
        expect(Array.from(new PCG32(c.seed, STREAM_Z).normals(expected.length))).toEqual(Array.from(expected));
        expect(Array.from(latent(c.seed, expected.length))).toEqual(Array.from(Float32Array.from(expected)));
      });

      it('an odd count of normals is the even count less its last sine', () => {
        const even = new PCG32(c.seed, STREAM_Z).normals(6);
        expect(Array.from(new PCG32(c.seed, STREAM_Z).normals(5))).toEqual(Array.from(even.subarray(0, 5)));
      });

      it('roots equal Python exactly', () => {
        const expected = decode(c.roots_stream_2);
        const ours = roots(density, H, W, c.seed, expected.length / 2, STREAM_GUIDE_ROOTS);
        expect(Array.from(ours)).toEqual(Array.from(expected));
      });
    });
  }

  it('refuses seeds and streams outside 0..2^32-1 and naming the value', () => {
    for (const bad of [-1, 2 ** 32, 1.5, Number.NaN, Infinity]) {
      expect(() => new PCG32(bad, 1)).toThrow(`seed must be an integer in 0..${MAX_SEED}, got ${bad}`);
      expect(() => new PCG32(0, bad)).toThrow(`stream must be an integer`);
    }
    expect(() => new PCG32('3' as unknown as number, 1)).toThrow('got 3');
    expect(() => new PCG32(MAX_SEED, MAX_SEED)).not.toThrow();
    expect(() => new PCG32(0, 1).words(-1)).toThrow('n must be a non-negative integer');
  });
});

describe('densityRoots', () => {
  it('never lands past the last cell of positive weight', () => {
    // u0 = 1 puts the target at the total, past every running sum; the trailing empty cell stays empty.
    expect(Array.from(densityRoots(new Float32Array([1, 0]), 1, 2, new Float64Array([1, 0.5, 0.25])))).toEqual([0.25, 0.25]);
  });

  it('refuses bad maps and uniforms', () => {
    const u = new Float64Array(3);
    expect(() => densityRoots(new Float32Array(5), 2, 3, u)).toThrow('2 x 3');
    expect(() => densityRoots(new Float32Array([1, -1]), 1, 2, u)).toThrow('non-negative');
    expect(() => densityRoots(new Float32Array([1, Number.NaN]), 1, 2, u)).toThrow('finite');
    expect(() => densityRoots(new Float32Array(2), 1, 2, u)).toThrow('positive total');
    expect(() => densityRoots(new Float32Array([1, 1]), 1, 2, new Float64Array(4))).toThrow('3 uniforms per root');
  });
});
