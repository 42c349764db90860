// The TypeScript style prior against the vectors Python wrote (tests/vectors/sampler.json
// "styles", docs/sampler.md "Style priors"): z and the style's curl g bit for bit, the style
// drawn and whether its hairstyle gets the face's keep-out.
import { describe, expect, it } from 'vitest';
import { latent, STREAM_CURL } from '../../web/src/hair/sampler';
import { StylePrior, styleLatents, type StyleSpec } from '../../web/src/hair/styles';
import { decode, readVectors, type Encoded } from './vectors';

interface StyleVectors {
  styles: {
    prior: { manifest: StyleSpec; rows: Encoded };
    cases: {
      seed: number; curl_seed: number; style: string; temperature: number; z: Encoded; curl: Encoded | null;
      drawn: string | null; clears_face: boolean;
    }[];
  };
}

const { prior: example, cases } = readVectors<StyleVectors>('sampler.json').styles;
const [components, width] = example.rows.shape;
const CURL = 3; // the example prior's curl_latent (Python's vectors.py)
const LATENT = (width - 2 * CURL) / 2;
const rows = decode(example.rows) as Float32Array;
const prior = new StylePrior(new Uint8Array(rows.buffer, rows.byteOffset, rows.byteLength), example.manifest, LATENT, CURL);

/** The prior draw e of docs/sampler.md: the float32 normals times the float32 temperature. */
function draw(seed: number, temperature: number): Float32Array {
  const e = latent(seed, LATENT);
  for (let i = 0; i < e.length; i++) e[i] = Math.fround(e[i] * Math.fround(temperature));
  return e;
}

describe('styleLatents', () => {
  it('reads the example prior Python wrote', () => {
    expect(components).toBe(example.manifest.components.length);
    expect(prior.choices()).toEqual(['any', ...example.manifest.names, 'prior']);
  });

  for (const c of cases) {
    it(`seed ${c.seed}, style ${c.style}, temperature ${c.temperature}: z, the curl and the style drawn equal Python's`, () => {
      const { z, curl, drawn } = styleLatents(prior, c.style, c.seed, draw(c.seed, c.temperature), latent(c.curl_seed, CURL, STREAM_CURL));
      expect(drawn).toBe(c.drawn);
      expect(prior.clearsFace(drawn)).toBe(c.clears_face);
      expect(Array.from(z)).toEqual(Array.from(decode(c.z)));
      expect(curl === null ? null : Array.from(curl)).toEqual(c.curl === null ? null : Array.from(decode(c.curl)));
    });
  }

  it('never picks a component of weight 0', () => {
    const empty = example.manifest.components.findIndex((component) => component.weight === 0);
    expect(empty).toBeGreaterThanOrEqual(0);
    const { style } = example.manifest.components[empty];
    const emptyCurl = Array.from(prior.component(empty).curlMean);
    for (let seed = 0; seed < 200; seed++) {
      expect(Array.from(styleLatents(prior, style, seed, draw(seed, 1), new Float32Array(CURL)).curl ?? [])).not.toEqual(emptyCurl);
    }
  });

  it('runs "prior" as N(0, I) with the curl left to p(g | z), and "any" so without a prior', () => {
    const e = draw(5, 1);
    for (const [p, style] of [[prior, 'prior'], [null, 'prior'], [null, 'any']] as const) {
      const { z, curl } = styleLatents(p, style, 5, e, new Float32Array(CURL));
      expect(z).toEqual(e);
      expect(curl).toBeNull();
    }
  });

  it('refuses unknown styles, naming the ones the models have', () => {
    const e = draw(0, 1);
    expect(() => styleLatents(prior, 'mohawk', 0, e, new Float32Array(CURL)))
      .toThrow(`Unknown style 'mohawk'; these models have: any, ${example.manifest.names.join(', ')}, prior`);
    expect(() => styleLatents(null, 'curly', 0, e, new Float32Array(CURL)))
      .toThrow("Unknown style 'curly'; these models have no style prior, only 'prior'");
    expect(() => new StylePrior(new Uint8Array(8), example.manifest, LATENT, CURL)).toThrow('expected 5 components x 22');
  });
});
