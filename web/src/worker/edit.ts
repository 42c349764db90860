// Hair someone brings, through the model package: densify an artist's guides, re-curl a
// hairstyle, vary one. training/tress/runtime/edit.py (docs/edit.md) stage for stage, with its seeded
// streams, on the pipeline's shared pieces (strandStages, generateFrom), so the page gives what
// `tress densify / recurl / vary` give for the same fitted input (tests/web/edit.test.ts).
//
// Every edit encodes what it is given with the guide_encoder graph (the guides, and for a whole
// hairstyle an evenly strided sample of its strands) to the posterior mean z, and runs the
// generation graphs from there with the given curves standing in for what the model would draw.
import constants from '../constants.json';
import { compose, HIGH_COEFFS, LOW_POINTS, N_POINTS } from '../hair/compose';
import { decompose, denseStrands, type Spectrum } from '../hair/decompose';
import type { HeadGrid } from '../hair/headGrid';
import { makeRecipe, MAX_GUIDES, MIN_GUIDES, RecipeError, type Recipe } from '../hair/recipe';
import { guideCurlCodes, latent, roots, STREAM_CURL, STREAM_DENSE_ROOTS } from '../hair/sampler';
import { PRIOR, styleLatents, type StylePrior } from '../hair/styles';
import type { UVTable } from '../hair/uvtable';
import { fromCounts, type Hairstyle, strandCount } from '../io/hairstyle';
import {
  densityMaps, type Float32Tensor, type GenerateOptions, generateFrom, type Generation, type GraphRunner,
  type Manifest, output, type Strands, strandStages, tensor,
} from './pipeline';

/** Guides and other strands the encoder reads of a whole hairstyle, as in training (Python's, constants.json). */
export const ENCODED = constants.edit.encoded;

/** Hair or settings an edit cannot take (tress.runtime.edit's EditError, with its messages). */
export class EditError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'EditError';
  }
}

/** What the edits run on: the package's graphs, manifest, UV table, head grid and style prior. */
export interface EditPackage {
  runner: GraphRunner;
  manifest: Manifest;
  uv: UVTable;
  head: HeadGrid;
  styles: StylePrior | null;
}

/** What an edit made: the hairstyle and, for the page, its parts. */
export interface Edited {
  hairstyle: Hairstyle;
  /** Strands that are not guides (the first ones) and the guides' 100-point curves to draw. */
  dense: number;
  guides: Float32Array; // G * N_POINTS * 3 ([] for none)
  /** The strand stages' curves (null for own curls, which run no model). */
  parts: Strands | null;
  timings: Record<string, number>;
}

interface Encoded {
  guides: Spectrum;
  z: Float32Tensor;
  grid: Float32Tensor;
  density: ReturnType<typeof densityMaps>;
  guideFeatures: Float32Tensor;
}

/** The guide encoder's posterior mean for `guides` and `dense` strands, decoded (edit.encode). */
async function encode(p: EditPackage, guides: Spectrum, dense: Spectrum = guides): Promise<Encoded> {
  const G = guides.root.length / 3;
  const N = dense.root.length / 3;
  const guideUv = tensor(guides.rootUv, [1, G, 2]);
  const guideRoot = tensor(guides.root, [1, G, 3]);
  const encoded = await p.runner.run('guide_encoder', {
    guide_uv: guideUv, guide_root: guideRoot, guide_low: tensor(guides.low, [1, G, LOW_POINTS, 3]),
    dense_uv: tensor(dense.rootUv, [1, N, 2]), dense_low: tensor(dense.low, [1, N, LOW_POINTS, 3]),
  });
  const z = output(encoded, 'guide_encoder', 'mu');
  const field = await p.runner.run('guide_field', { z });
  const grid = output(field, 'guide_field', 'grid');
  const curves = await p.runner.run('guide_curves', { grid, context: output(field, 'guide_field', 'context'), guide_uv: guideUv, guide_root: guideRoot });
  return { guides, z, grid, density: densityMaps(field), guideFeatures: output(curves, 'guide_curves', 'guide_features') };
}

/**
 * A full hairstyle of `strands` dense strands grown from an artist's guide curves (edit.densify):
 * the dense strands, then the guides point for point as given, flagged.
 */
export async function densify(p: EditPackage, guides: Hairstyle, strands: number,
  settings: { seed: number; curlSeed: number; curliness: number }, options: GenerateOptions = {}): Promise<Edited> {
  const n = strandCount(guides);
  if (n < MIN_GUIDES || n > MAX_GUIDES) {
    throw new EditError(`Densifying takes ${MIN_GUIDES}..${MAX_GUIDES} guide curves, got ${n}`
      + (n > MAX_GUIDES ? ' (a whole groom? `tress guides` picks guides from it)' : ''));
  }
  checked({ strands, seed: settings.seed, curl_seed: settings.curlSeed, curliness: settings.curliness });
  const start = performance.now();
  const given = decompose(guides);
  const enc = await encode(p, given);
  const encoded = performance.now() - start;
  options.onProgress?.('encode', 1);
  const { dense, H, W } = enc.density;
  const weights = Float32Array.from(dense);
  const covered = coveredCells(given.rootUv, H, W);
  for (let i = 0; i < weights.length; i++) weights[i] *= covered[i];
  const denseUv = roots(weights, H, W, settings.seed, strands, STREAM_DENSE_ROOTS);
  const made = await strandsFrom(p, enc, denseUv, p.uv.lookup(denseUv), settings.curlSeed, settings.curliness, null, options);
  return {
    hairstyle: withGuides(made.strands, denseUv, guides, given.rootUv), dense: strands,
    guides: denseStrands(guides), parts: made, timings: { encode: encoded, ...made.timings, total: performance.now() - start },
  };
}

/**
 * The curves densify grows hair from, as `tress densify` takes them: a groom's flagged guides
 * when it has any, else every curve.
 */
export function guideCurves(h: Hairstyle): Hairstyle {
  const flagged: number[] = [];
  for (let s = 0; s < strandCount(h); s++) if (h.guide?.[s]) flagged.push(s);
  if (flagged.length === 0) return h;
  const counts = flagged.map((s) => h.offsets[s + 1] - h.offsets[s]);
  const points = new Float32Array(3 * counts.reduce((a, b) => a + b, 0));
  let at = 0;
  for (const s of flagged) {
    points.set(h.points.subarray(3 * h.offsets[s], 3 * h.offsets[s + 1]), at);
    at += 3 * (h.offsets[s + 1] - h.offsets[s]);
  }
  const uv = h.rootUv;
  const rootUv = uv === undefined ? undefined : Float32Array.from(flagged.flatMap((s) => [uv[2 * s], uv[2 * s + 1]]));
  return fromCounts(points, counts, { rootUv }, false);
}

/**
 * `hair` with every strand's root and low band kept and its curls drawn anew at `curlSeed` (null:
 * its own curls), times `curliness`; the hairstyle's curl from its encoding's p(g | z), or from
 * `style` of the style prior (edit.recurl).
 */
export async function recurl(p: EditPackage, hair: Hairstyle,
  settings: { curlSeed: number | null; curliness: number; style?: string }, options: GenerateOptions = {}): Promise<Edited> {
  const { curlSeed, curliness, style = PRIOR } = settings;
  checked({ curl_seed: curlSeed ?? 0, curliness, style });
  const start = performance.now();
  const spectrum = decompose(hair);
  const n = spectrum.root.length / 3;
  let strands: Float32Array;
  let parts: Strands | null = null;
  const timings: Record<string, number> = {};
  if (curlSeed === null) { // the curl band scaled, what lies above it (kinks, frizz) kept
    const points = denseStrands(hair);
    const withCurls = compose(spectrum.root, spectrum.low, spectrum.high, 1);
    const without = compose(spectrum.root, spectrum.low, null, 0);
    const scale = Math.fround(curliness - 1);
    strands = new Float32Array(points.length);
    for (let i = 0; i < points.length; i++) {
      strands[i] = points[i] + Math.fround(scale * Math.fround(withCurls[i] - without[i]));
    }
  } else {
    const enc = await encode(p, ...sample(spectrum));
    timings.encode = performance.now() - start;
    options.onProgress?.('encode', 1);
    parts = await strandsFrom(p, enc, spectrum.rootUv, spectrum.root, curlSeed, curliness, spectrum.low, options, style);
    strands = parts.strands;
  }
  const offsets = new Uint32Array(n + 1);
  for (let s = 0; s <= n; s++) offsets[s] = s * N_POINTS;
  return {
    hairstyle: { points: strands, offsets, rootUv: spectrum.rootUv, dropped: 0 }, dense: n, guides: new Float32Array(0),
    parts, timings: { ...timings, ...parts?.timings, total: performance.now() - start },
  };
}

/**
 * A new hairstyle near `hair` (edit.vary): z = its encoding + temperature x normals(seed), generated
 * with `strands` strands (null: as many as `hair` has besides guides).
 */
export async function vary(p: EditPackage, hair: Hairstyle,
  settings: { temperature: number; seed: number; strands: number | null; curlSeed: number; curliness: number },
  options: GenerateOptions = {}): Promise<Generation> {
  let own = strandCount(hair);
  if (hair.guide !== undefined) for (const g of hair.guide) own -= g;
  const recipe = checked({
    seed: settings.seed, strands: settings.strands ?? own, curliness: settings.curliness, curl_seed: settings.curlSeed,
    temperature: settings.temperature, style: 'prior',
  });
  const start = performance.now();
  const enc = await encode(p, ...sample(decompose(hair)));
  const encoded = performance.now() - start;
  options.onProgress?.('encode', 1);
  const e = latent(recipe.seed, p.manifest.model.latent);
  const temperature = Math.fround(recipe.temperature);
  const z = Float32Array.from(enc.z.data, (mu, i) => Math.fround(mu + Math.fround(temperature * e[i])));
  const gen = await generateFrom(p.runner, p.manifest, p.uv, p.head, recipe, z, null, options);
  return { ...gen, timings: { encode: encoded, ...gen.timings, total: gen.timings.total + encoded } };
}

/** strandStages from the encoded guides' own curves, with curls from p(g | z) (edit._strands). */
async function strandsFrom(p: EditPackage, enc: Encoded, denseUv: Float32Array, denseRoot: Float32Array, curlSeed: number,
  curliness: number, low: Float32Array | null, options: GenerateOptions, style = PRIOR): Promise<Strands> {
  const { curl_latent: curlLatent, curl_code: curlCode } = p.manifest.model;
  const zCurl = latent(curlSeed, curlLatent, STREAM_CURL);
  // A style's curl in place of p(g | z)'s: edit._strands.
  const styled = styleLatents(p.styles, style, curlSeed, enc.z.data, zCurl).curl;
  const curl = styled !== null ? tensor(styled, [1, styled.length])
    : output(await p.runner.run('curl_field', { z_curl: tensor(zCurl, [1, curlLatent]), z: enc.z }), 'curl_field', 'curl');
  const G = enc.guides.root.length / 3;
  return strandStages(p.runner, p.head, {
    grid: enc.grid, guideUv: enc.guides.rootUv, guideFeatures: enc.guideFeatures,
    guideLow: tensor(enc.guides.low, [1, G, LOW_POINTS, 3]), denseUv, denseRoot, curl,
    guideCodes: tensor(guideCurlCodes(curlSeed, G, curlCode), [1, G, curlCode]), curliness,
    low: low ?? undefined, exact: true,
  }, options);
}

/**
 * ENCODED guides and ENCODED other strands of a whole hairstyle, evenly strided through its
 * strands (edit._sample: files list strands in scalp order, so a stride spreads over the scalp).
 */
export function sample(spectrum: Spectrum): [Spectrum, Spectrum] {
  const n = spectrum.root.length / 3;
  if (n < MIN_GUIDES) throw new EditError(`A hairstyle of ${n} strands is too few to encode (at least ${MIN_GUIDES})`);
  const k = Math.min(ENCODED, n);
  const guides = Array.from({ length: k }, (_, i) => Math.floor((i * n) / k));
  // halfway between, the guides themselves if n < 2k
  const others = Array.from({ length: k }, (_, i) => Math.floor(((2 * i + 1) * n) / (2 * k)));
  return [subset(spectrum, guides), subset(spectrum, others)];
}

function subset(s: Spectrum, index: number[]): Spectrum {
  const take = (values: Float32Array, per: number): Float32Array => {
    const out = new Float32Array(index.length * per);
    index.forEach((i, j) => out.set(values.subarray(i * per, (i + 1) * per), j * per));
    return out;
  };
  return { rootUv: take(s.rootUv, 2), root: take(s.root, 3), low: take(s.low, LOW_POINTS * 3), high: take(s.high, HIGH_COEFFS * 3) };
}

/**
 * (H x W) 1 on the uv cells holding a guide root and their 8 neighbours, else 0 (edit._covered_cells):
 * dense roots only where the guides are, so a swatch stays a swatch.
 */
export function coveredCells(uv: Float32Array, H: number, W: number): Float32Array {
  const cells = new Float32Array(H * W);
  for (let g = 0; g < uv.length / 2; g++) {
    const col = Math.min(Math.max(Math.floor(uv[2 * g] * W), 0), W - 1);
    const row = Math.min(Math.max(Math.floor(uv[2 * g + 1] * H), 0), H - 1);
    for (let r = Math.max(row - 1, 0); r <= Math.min(row + 1, H - 1); r++) {
      for (let c = Math.max(col - 1, 0); c <= Math.min(col + 1, W - 1); c++) cells[r * W + c] = 1;
    }
  }
  return cells;
}

/** The N * N_POINTS * 3 dense strands at their uv, then the guides point for point as given, flagged. */
function withGuides(strands: Float32Array, denseUv: Float32Array, guides: Hairstyle, guideUv: Float32Array): Hairstyle {
  const n = denseUv.length / 2;
  const g = strandCount(guides);
  const points = new Float32Array(strands.length + guides.points.length);
  points.set(strands);
  points.set(guides.points, strands.length);
  const offsets = new Uint32Array(n + g + 1);
  for (let s = 0; s <= n; s++) offsets[s] = s * N_POINTS;
  for (let s = 1; s <= g; s++) offsets[n + s] = n * N_POINTS + guides.offsets[s];
  const rootUv = new Float32Array(2 * (n + g));
  rootUv.set(denseUv);
  rootUv.set(guideUv, 2 * n);
  return { points, offsets, rootUv, guide: new Uint8Array(n + g).fill(1, n), dropped: 0 };
}

/** The settings checked as a recipe's (the same ranges and messages), as an EditError. */
function checked(fields: Partial<Recipe>): Recipe {
  try {
    return makeRecipe(fields);
  } catch (error) {
    if (error instanceof RecipeError) throw new EditError(error.message);
    throw error;
  }
}
