// Style priors: the distribution a recipe's `style` draws the guide latent z from, and the curl
// input it gives curl_field (docs/sampler.md "Style priors"; training/tress/runtime/style_prior.py is the
// other implementation, tests/vectors/sampler.json checks both).
import constants from '../constants.json';
import { PCG32, picker, STREAM_STYLE } from './sampler';

export const ANY = constants.recipe.any;
export const PRIOR = constants.recipe.prior;

/** The manifest's `styles` entry (the parts the browser reads). */
export interface StyleSpec {
  file: string;
  names: string[];
  components: { style: string; weight: number }[];
  /** The styles with hair over the face; a hairstyle of any other gets the face's keep-out. */
  fringe: string[];
}

/** A style's error: the package has no such style. */
export class StyleError extends Error {
  override name = 'StyleError';
}

/** The package's style_prior.bin with its manifest entry. */
export class StylePrior {
  readonly names: readonly string[];
  private readonly rows: Float32Array;
  private readonly width: number;

  /** @param bytes style_prior.bin: float32 little-endian, component after component. */
  constructor(bytes: Uint8Array, private readonly spec: StyleSpec, readonly latent: number, readonly curlLatent: number) {
    this.names = spec.names;
    this.width = 2 * latent + 2 * curlLatent;
    const expected = spec.components.length * this.width;
    if (bytes.byteLength !== 4 * expected) {
      throw new Error(`${spec.file}: ${bytes.byteLength / 4} float32 values, expected ${spec.components.length} components x ${this.width}`);
    }
    // A copy: the bytes may sit at an offset a Float32Array cannot start at.
    this.rows = new Float32Array(bytes.slice().buffer);
  }

  /** What a recipe's style may be, in the order Python lists them. */
  choices(): string[] {
    return [ANY, ...this.names, PRIOR];
  }

  /** Indices of the components `style` draws from (every component for `any`), in file order. */
  candidates(style: string): number[] {
    const all = this.spec.components.map((_, i) => i);
    if (style === ANY) return all;
    if (!this.names.includes(style)) {
      throw new StyleError(`Unknown style '${style}'; these models have: ${this.choices().join(', ')}`);
    }
    return all.filter((i) => this.spec.components[i].style === style);
  }

  componentStyle(component: number): string {
    return this.spec.components[component].style;
  }

  weight(component: number): number {
    return this.spec.components[component].weight;
  }

  /** Whether a hairstyle drawn as `style` (null: from N(0, I)) gets the face's keep-out: every style but a fringe's. */
  clearsFace(style: string | null): boolean {
    return style !== null && !this.spec.fringe.includes(style);
  }

  /** Component c's z_mean, z_scale, curl_mean and curl_scale (views of the file). */
  component(c: number): { zMean: Float32Array; zScale: Float32Array; curlMean: Float32Array; curlScale: Float32Array } {
    const row = this.rows.subarray(c * this.width, (c + 1) * this.width);
    const z = this.latent;
    const k = this.curlLatent;
    return {
      zMean: row.subarray(0, z), zScale: row.subarray(z, 2 * z),
      curlMean: row.subarray(2 * z, 2 * z + k), curlScale: row.subarray(2 * z + k, 2 * z + 2 * k),
    };
  }
}

/**
 * The guide latent z, the hairstyle's curl g and the style drawn (`any`'s component's) of `seed`
 * under `style`, from the prior draw `e` (normals x temperature, float32) and the curl latent
 * `zCurl`; g and the style are null for `prior`, whose curl comes from p(g | z) (curl_field). As
 * Python's style_prior.latents: a package without a prior runs `any` as `prior`.
 */
export function styleLatents(
  prior: StylePrior | null, style: string, seed: number, e: Float32Array, zCurl: Float32Array,
): { z: Float32Array; curl: Float32Array | null; drawn: string | null } {
  if (style === PRIOR || (prior === null && style === ANY)) return { z: e, curl: null, drawn: null };
  if (prior === null) {
    throw new StyleError(`Unknown style '${style}'; these models have no style prior, only '${PRIOR}'`);
  }
  if (e.length !== prior.latent) throw new Error(`Expected a latent of ${prior.latent} values, got ${e.length}`);
  const candidates = prior.candidates(style);
  const pick = picker(candidates.map((c) => prior.weight(c)), 'Style', 'candidate');
  const c = candidates[pick(new PCG32(seed, STREAM_STYLE).uniforms(1)[0])];
  const { zMean, zScale, curlMean, curlScale } = prior.component(c);
  // Two float32 operations, each rounded once: numpy's float32 mean + scale * draw.
  const affine = (mean: Float32Array, scale: Float32Array, x: Float32Array): Float32Array =>
    Float32Array.from(x, (value, i) => Math.fround(mean[i] + Math.fround(scale[i] * value)));
  return { z: affine(zMean, zScale, e), curl: affine(curlMean, curlScale, zCurl), drawn: prior.componentStyle(c) };
}
