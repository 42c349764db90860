// The generation path of docs/generation.md, stage by stage as training/tress/runtime/generate.py
// `generate` runs it, so a recipe gives the same hairstyle here as in `tress generate`. The graphs
// run behind GraphRunner, so the same code drives onnxruntime-web in a Worker and in Node tests.
import { compose, HIGH_COEFFS, LOW_POINTS, N_POINTS } from '../hair/compose';
import { LINK_MODEL_DIGITS, makeRecipe, RecipeError, type Recipe } from '../hair/recipe';
import { guideCurlCodes, latent, roots, STREAM_CURL, STREAM_DENSE_ROOTS, STREAM_GUIDE_ROOTS } from '../hair/sampler';
import { StyleError, styleLatents, type StylePrior, type StyleSpec } from '../hair/styles';
import type { FaceSpec, HeadGrid, HeadGridSpec } from '../hair/headGrid';
import { CurlBands } from '../hair/curlBands';
import { KeepOut } from '../hair/keepOut';
import type { UVTable } from '../hair/uvtable';
import { type ClosestGuides, fromBlend } from '../io/closestGuides';
import { CHUNK } from '../settings';

export const MANIFEST_FORMAT = 'tress-models';
export const MANIFEST_VERSION = 5;

/** A float32 tensor: row-major data and its shape. */
export interface Float32Tensor {
  data: Float32Array;
  dims: number[];
}

/** Runs one graph of the package on named float32 inputs; returns its outputs by name. */
export interface GraphRunner {
  /** `lane`: which of the `lanes` strand chunks running side by side asks (densify, curl_curves). */
  run(graph: string, feeds: Record<string, Float32Tensor>, lane?: number): Promise<Record<string, Float32Tensor>>;
  /** How many strand chunks it runs at once (default 1). */
  readonly lanes?: number;
}

// ---------------------------------------------------------------------- the manifest
export interface TensorSpec {
  name: string;
  shape: (number | string)[]; // strings are the dynamic axes B, G, N
  dtype: string;
}

export interface GraphSpec {
  file: string;
  inputs: TensorSpec[];
  outputs: TensorSpec[];
}

/** The parts of manifest.json (docs/export.md) the browser uses. */
export interface Manifest {
  format: typeof MANIFEST_FORMAT;
  version: typeof MANIFEST_VERSION;
  model_id: string;
  representation: { n_points: number; low_points: number; high_coeffs: number };
  model: { latent: number; curl_latent: number; curl_code: number; guides: number; min_guides: number };
  uv_map: { file: string; size: number };
  head: { file: string };
  head_grid: HeadGridSpec;
  /** The style prior (docs/sampler.md "Style priors"); absent in a package without one. */
  styles?: StyleSpec;
  graphs: Record<string, GraphSpec>;
  files: Record<string, { sha256: string; bytes: number }>;
}

/** The graphs a generation runs, in order. */
export const GENERATION_GRAPHS = ['guide_field', 'guide_curves', 'densify', 'curl_field', 'curl_curves'];

/** manifest.json, checked: its format, version and every field the browser reads. */
export function parseManifest(json: unknown): Manifest {
  const m = json as Record<string, unknown>;
  if (typeof json !== 'object' || json === null || m.format !== MANIFEST_FORMAT) {
    throw new Error(`manifest.json is not a Tress model manifest (expected "format": "${MANIFEST_FORMAT}")`);
  }
  if (m.version !== MANIFEST_VERSION) {
    throw new Error(`manifest.json has manifest version ${String(m.version)}; this Tress reads version ${MANIFEST_VERSION}`);
  }
  const representation = object(m.representation, 'representation');
  const model = object(m.model, 'model');
  const uvMap = object(m.uv_map, 'uv_map');
  const head = object(m.head, 'head');
  const headGrid = object(m.head_grid, 'head_grid');
  const graphs: Record<string, GraphSpec> = {};
  for (const [name, value] of Object.entries(object(m.graphs, 'graphs'))) {
    const graph = object(value, `graphs.${name}`);
    const tensors = (key: string): TensorSpec[] => array(graph[key], `graphs.${name}.${key}`).map((t, i) => {
      const where = `graphs.${name}.${key}[${i}]`;
      const spec = object(t, where);
      return { name: string(spec.name, `${where}.name`), shape: array(spec.shape, `${where}.shape`) as (number | string)[], dtype: string(spec.dtype, `${where}.dtype`) };
    });
    graphs[name] = { file: string(graph.file, `graphs.${name}.file`), inputs: tensors('inputs'), outputs: tensors('outputs') };
  }
  for (const name of GENERATION_GRAPHS) {
    if (!(name in graphs)) throw new Error(`manifest.json has no graph ${name}`);
  }
  const files: Manifest['files'] = {};
  for (const [name, value] of Object.entries(object(m.files, 'files'))) {
    const entry = object(value, `files.${name}`);
    files[name] = { sha256: string(entry.sha256, `files.${name}.sha256`), bytes: count(entry.bytes, `files.${name}.bytes`) };
  }
  const parsed: Manifest = {
    format: MANIFEST_FORMAT,
    version: MANIFEST_VERSION,
    model_id: string(m.model_id, 'model_id'),
    representation: {
      n_points: count(representation.n_points, 'representation.n_points'),
      low_points: count(representation.low_points, 'representation.low_points'),
      high_coeffs: count(representation.high_coeffs, 'representation.high_coeffs'),
    },
    model: {
      latent: count(model.latent, 'model.latent'),
      curl_latent: count(model.curl_latent, 'model.curl_latent'),
      curl_code: count(model.curl_code, 'model.curl_code'),
      guides: count(model.guides, 'model.guides'),
      min_guides: count(model.min_guides, 'model.min_guides'),
    },
    uv_map: { file: string(uvMap.file, 'uv_map.file'), size: count(uvMap.size, 'uv_map.size') },
    head: { file: string(head.file, 'head.file') },
    head_grid: {
      file: string(headGrid.file, 'head_grid.file'),
      shape: triple(headGrid.shape, 'head_grid.shape', count),
      lo: triple(headGrid.lo, 'head_grid.lo', finite),
      step: finite(headGrid.step, 'head_grid.step'),
      margin: finite(headGrid.margin, 'head_grid.margin'),
      ramp: finite(headGrid.ramp, 'head_grid.ramp'),
      rounds: count(headGrid.rounds, 'head_grid.rounds'),
      face: faceSpec(headGrid.face),
    },
    graphs,
    files,
  };
  if (m.styles !== undefined) parsed.styles = styleSpec(m.styles);
  // compose.ts builds its operators for one strand representation; another would compose garbage.
  const { n_points, low_points, high_coeffs } = parsed.representation;
  if (n_points !== N_POINTS || low_points !== LOW_POINTS || high_coeffs !== HIGH_COEFFS) {
    throw new Error(`manifest.json: representation (${n_points} points, ${low_points} low points, ${high_coeffs} curl `
      + `coefficients) is not the ${N_POINTS}, ${LOW_POINTS}, ${HIGH_COEFFS} this Tress composes`);
  }
  return parsed;
}

/** The manifest's `styles`: names, and components each of a named style with a weight. */
function styleSpec(value: unknown): StyleSpec {
  const styles = object(value, 'styles');
  const names = array(styles.names, 'styles.names').map((name, i) => string(name, `styles.names[${i}]`));
  const components = array(styles.components, 'styles.components').map((entry, i) => {
    const where = `styles.components[${i}]`;
    const component = object(entry, where);
    const style = string(component.style, `${where}.style`);
    if (!names.includes(style)) throw new Error(`manifest.json: ${where}.style ${JSON.stringify(style)} is not in styles.names`);
    const weight = finite(component.weight, `${where}.weight`);
    if (weight < 0) throw new Error(`manifest.json: ${where}.weight must not be negative, got ${weight}`);
    return { style, weight };
  });
  const fringe = array(styles.fringe, 'styles.fringe').map((name, i) => string(name, `styles.fringe[${i}]`));
  return { file: string(styles.file, 'styles.file'), names, components, fringe };
}

/** The manifest's head_grid.face: the box in front of the face and the turns of its keep-out. */
function faceSpec(value: unknown): FaceSpec {
  const face = object(value, 'head_grid.face');
  return {
    lo: triple(face.lo, 'head_grid.face.lo', finite), hi: triple(face.hi, 'head_grid.face.hi', finite),
    margin: finite(face.margin, 'head_grid.face.margin'), turn_step: finite(face.turn_step, 'head_grid.face.turn_step'),
    turns: count(face.turns, 'head_grid.face.turns'),
  };
}

function object(value: unknown, where: string): Record<string, unknown> {
  if (typeof value !== 'object' || value === null || Array.isArray(value)) {
    throw new Error(`manifest.json: ${where} must be an object`);
  }
  return value as Record<string, unknown>;
}

function array(value: unknown, where: string): unknown[] {
  if (!Array.isArray(value)) throw new Error(`manifest.json: ${where} must be an array`);
  return value;
}

function string(value: unknown, where: string): string {
  if (typeof value !== 'string') throw new Error(`manifest.json: ${where} must be a string, got ${JSON.stringify(value)}`);
  return value;
}

function finite(value: unknown, where: string): number {
  if (typeof value !== 'number' || !Number.isFinite(value)) {
    throw new Error(`manifest.json: ${where} must be a number, got ${JSON.stringify(value)}`);
  }
  return value;
}

function triple(value: unknown, where: string, item: (v: unknown, where: string) => number): [number, number, number] {
  const values = array(value, where);
  if (values.length !== 3) throw new Error(`manifest.json: ${where} must have 3 values, got ${values.length}`);
  return [item(values[0], `${where}[0]`), item(values[1], `${where}[1]`), item(values[2], `${where}[2]`)];
}

function count(value: unknown, where: string): number {
  if (typeof value !== 'number' || !Number.isInteger(value) || value < 0) {
    throw new Error(`manifest.json: ${where} must be a non-negative integer, got ${JSON.stringify(value)}`);
  }
  return value;
}

/**
 * '' when the recipe runs on the models it was made with, else what to tell the user (as Python's
 * model_notice): it still runs, but its hairstyle is not the one it was made as. A link carries
 * only the first LINK_MODEL_DIGITS hex digits of the id, so a prefix that long matches too.
 */
export function modelNotice(recipe: Recipe, manifest: Manifest): string {
  const id = recipe.model_id;
  if (id === '' || id === manifest.model_id || (id.length >= LINK_MODEL_DIGITS && manifest.model_id.startsWith(id))) return '';
  return `The recipe was made with model ${id.slice(0, 12)}..., not the installed ${manifest.model_id.slice(0, 12)}...: `
    + 'this is its hairstyle on the installed models, which differs from the one it was made as';
}

// ---------------------------------------------------------------------- generation
/** A generated hairstyle, its parts, and how long each stage took (ms). */
export interface Generation {
  recipe: Recipe; // with the model_id of the package that ran it
  guideUv: Float32Array; // G * 2
  guideRoot: Float32Array; // G * 3, metres
  guideLow: Float32Array; // G * LOW_POINTS * 3, root-centred
  denseUv: Float32Array; // N * 2
  denseRoot: Float32Array; // N * 3
  denseLow: Float32Array; // N * LOW_POINTS * 3, root-centred
  denseHigh: Float32Array; // N * HIGH_COEFFS * 3, curl DCT coefficients
  strands: Float32Array; // N * N_POINTS * 3, composed at the recipe's curliness, kept out of the head
  /** The strand stages' parts: what recompose and recurlGeneration start from. */
  dense: Strands;
  timings: Record<string, number>;
  /** What the page should tell the user (modelNotice): '' for a recipe made with these models. */
  notice: string;
}

export interface GenerateOptions {
  /** Strands per densify / curl_curves run (default CHUNK). */
  chunk?: number;
  /** Called after each stage with its name (a key of `timings`) and the share of it done. */
  onProgress?: (stage: string, fraction: number) => void;
  /** Called with the guides (G * 3 roots, G * LOW_POINTS * 3 curves) once they exist, before the strands. */
  onGuides?: (guideRoot: Float32Array, guideLow: Float32Array) => void;
  /** Called with each chunk's strands (from `start`, N_POINTS * 3 values each, of `total`) once they are final. */
  onStrands?: (start: number, strands: Float32Array, total: number) => void;
}

/**
 * Run `recipe` on the package (docs/generation.md "The path").
 *
 * @param styles the package's style prior (null for a package without one).
 * @returns guides G = recipe.guides and strands N = recipe.strands; layouts as in Generation.
 */
export async function generate(
  runner: GraphRunner, manifest: Manifest, uv: UVTable, head: HeadGrid, styles: StylePrior | null, recipe: Recipe,
  options: GenerateOptions = {},
): Promise<Generation> {
  const checked = makeRecipe(recipe);
  const { z, curl, clearFace } = recipeLatents(manifest, styles, checked);
  return generateFrom(runner, manifest, uv, head, checked, z, curl, options, clearFace);
}

/**
 * The recipe's guide latent z, for a style its curl latent (else null: curl_field draws it), and
 * whether its hairstyle gets the face's keep-out (drawn as a style without a fringe).
 */
function recipeLatents(manifest: Manifest, styles: StylePrior | null, recipe: Recipe,
): { z: Float32Array; curl: Float32Array | null; clearFace: boolean } {
  const { latent: latentSize, curl_latent: curlLatentSize } = manifest.model;
  // float32 latent times float32 temperature, rounded to float32: numpy's float32 product.
  const e = latent(recipe.seed, latentSize);
  const temperature = Math.fround(recipe.temperature);
  for (let i = 0; i < e.length; i++) e[i] = Math.fround(e[i] * temperature);
  const zCurl = latent(recipe.curl_seed, curlLatentSize, STREAM_CURL);
  const { z, curl, drawn } = asRecipeError(() => styleLatents(styles, recipe.style, recipe.seed, e, zCurl));
  return { z, curl, clearFace: styles !== null && styles.clearsFace(drawn) };
}

/**
 * `gen` with the recipe's curl seed and curliness, the recipe otherwise gen's: new curls on the
 * same roots and low band (bit for bit), what a full generation of the recipe gives, with only
 * curl_field and curl_curves run.
 */
export async function recurlGeneration(
  runner: GraphRunner, manifest: Manifest, head: HeadGrid, styles: StylePrior | null, gen: Generation, recipe: Recipe,
  options: GenerateOptions = {},
): Promise<Generation> {
  const checked = makeRecipe(recipe);
  const start = performance.now();
  const { z, curl: styleCurl } = recipeLatents(manifest, styles, checked);
  const { curl, guideCodes } = await curls(runner, manifest, checked, tensor(z, [1, manifest.model.latent]), styleCurl);
  const curlField = performance.now() - start;
  options.onProgress?.('curl_field', 1);
  const dense = await recurlStages(runner, head, gen.dense, {
    denseUv: gen.denseUv, denseRoot: gen.denseRoot, curl, guideCodes, curliness: checked.curliness,
    clearFace: gen.dense.clearFace,
  }, options);
  return {
    ...gen, recipe: makeRecipe({ ...checked, model_id: manifest.model_id }), denseHigh: dense.high, strands: dense.strands, dense,
    timings: { curl_field: curlField, ...dense.timings, total: curlField + dense.timings.strands }, notice: modelNotice(checked, manifest),
  };
}

/** The curl latent (a style's, else curl_field's draw from p(g | z)) and a curl phase a guide. */
async function curls(runner: GraphRunner, manifest: Manifest, recipe: Recipe, z: Float32Tensor, styleCurl: Float32Array | null,
): Promise<{ curl: Float32Tensor; guideCodes: Float32Tensor }> {
  const { curl_latent: curlLatentSize, curl_code: curlCode } = manifest.model;
  const zCurl = latent(recipe.curl_seed, curlLatentSize, STREAM_CURL);
  const curl = styleCurl !== null ? tensor(styleCurl, [1, curlLatentSize])
    : output(await runner.run('curl_field', { z_curl: tensor(zCurl, [1, curlLatentSize]), z }), 'curl_field', 'curl');
  // Each strand curls with its nearest guide's phase (docs/model.md "Curls").
  const G = recipe.guides;
  return { curl, guideCodes: tensor(guideCurlCodes(recipe.curl_seed, G, curlCode), [1, G, curlCode]) };
}

/**
 * The recipe's hairstyle from a given guide latent z (Z values), as Python's generate_from: roots,
 * curls and curliness as the recipe says; `curl` (curl_latent values, a style's) replaces
 * curl_field's draw from p(g | z); clearFace: the face's keep-out too (a style without a fringe).
 */
export async function generateFrom(
  runner: GraphRunner, manifest: Manifest, uv: UVTable, head: HeadGrid, recipe: Recipe, z: Float32Array,
  styleCurl: Float32Array | null, options: GenerateOptions = {}, clearFace = false,
): Promise<Generation> {
  const checked = makeRecipe(recipe);
  const { latent: latentSize, min_guides: minGuides } = manifest.model;
  if (checked.guides < minGuides) {
    throw new RecipeError(`guides must be at least ${minGuides} for these models, got ${checked.guides}`);
  }
  const G = checked.guides;
  const N = checked.strands;
  const timings: Record<string, number> = {};
  let clock = performance.now();
  const lap = (stage: string, fraction = 1): void => {
    const now = performance.now();
    timings[stage] = (timings[stage] ?? 0) + now - clock;
    clock = now;
    options.onProgress?.(stage, fraction);
  };

  const zTensor = tensor(z, [1, latentSize]);
  const field = await runner.run('guide_field', { z: zTensor });
  const grid = output(field, 'guide_field', 'grid');
  const context = output(field, 'guide_field', 'context');
  const density = densityMaps(field);
  lap('guide_field');

  const guideUv = roots(density.guide, density.H, density.W, checked.seed, G, STREAM_GUIDE_ROOTS);
  const guideRoot = uv.lookup(guideUv);
  const denseUv = roots(density.dense, density.H, density.W, checked.seed, N, STREAM_DENSE_ROOTS);
  const denseRoot = uv.lookup(denseUv);
  lap('roots');

  const guides = await runner.run('guide_curves', {
    grid, context, guide_uv: tensor(guideUv, [1, G, 2]), guide_root: tensor(guideRoot, [1, G, 3]),
  });
  const guideFeatures = output(guides, 'guide_curves', 'guide_features');
  const guideLowTensor = output(guides, 'guide_curves', 'guide_low');
  const guideLow = sized(guideLowTensor, 'guide_curves', 'guide_low', G * LOW_POINTS * 3);
  lap('guide_curves');
  options.onGuides?.(guideRoot, guideLow);

  const { curl, guideCodes } = await curls(runner, manifest, checked, zTensor, styleCurl);
  lap('curl_field');

  const dense = await strandStages(runner, head, {
    grid, guideUv, guideFeatures, guideLow: guideLowTensor, denseUv, denseRoot, curl, guideCodes, curliness: checked.curliness,
    clearFace,
  }, options);
  // The chunks are composed and kept out of the head within the strands' wall time.
  timings.total = Object.values(timings).reduce((a, b) => a + b, 0) + dense.timings.strands;
  Object.assign(timings, dense.timings);
  return {
    recipe: makeRecipe({ ...checked, model_id: manifest.model_id }),
    guideUv, guideRoot, guideLow, denseUv, denseRoot, denseLow: dense.low, denseHigh: dense.high, strands: dense.strands, dense, timings,
    notice: modelNotice(checked, manifest),
  };
}

/** guide_field's density maps, checked: the guide and the dense one, H x W each. */
export function densityMaps(field: Record<string, Float32Tensor>): { guide: Float32Array; dense: Float32Array; H: number; W: number } {
  const density = output(field, 'guide_field', 'density');
  if (density.dims.length !== 4 || density.dims[0] !== 1 || density.dims[1] !== 2) {
    throw new Error(`guide_field.density has shape [${density.dims}], expected [1, 2, H, W]`);
  }
  const [, , H, W] = density.dims;
  return { guide: density.data.subarray(0, H * W), dense: density.data.subarray(H * W, 2 * H * W), H, W };
}

// ---------------------------------------------------------------------- the strand stages
/** What the per-strand stages start from: guide_curves' outputs (or a user's guides) and the dense roots. */
export interface StrandInputs {
  grid: Float32Tensor;
  guideUv: Float32Array; // G * 2
  guideFeatures: Float32Tensor; // (1, G, F)
  guideLow: Float32Tensor; // (1, G, LOW_POINTS, 3): guide_curves', or a user's curves
  denseUv: Float32Array; // N * 2
  denseRoot: Float32Array; // N * 3
  curl: Float32Tensor; // (1, curl_latent)
  guideCodes: Float32Tensor; // (1, G, curl_code)
  curliness: number;
  /** N * LOW_POINTS * 3: the strands' own low curves, kept in place of densify's (re-curling). */
  low?: Float32Array;
  /** The guide curves are a user's, exact: the dense curves are their blend (densify's dense_blend). */
  exact?: boolean;
  /** Keep the strands out of the face too (a style without a fringe). */
  clearFace?: boolean;
}

/**
 * Each dense strand's nearest guides (N * neighbours positions among the guides, nearest first:
 * densify's dense_near) and the weights densify blended its low curve with (dense_low_weights, or
 * dense_blend_weights for exact guides): what a .usda's closest guides come from (fromBlend).
 */
export interface Blend {
  near: Float32Array;
  weights: Float32Array;
  neighbours: number;
}

/** densify's outputs for one chunk that its curls take: (1, n, F) features, (1, n, K) nearest guides. */
export interface Densified {
  features: Float32Tensor;
  near: Float32Tensor;
}

/**
 * What strandStages made, and its timings (ms): strands (the wall time of the chunks, each
 * composed and kept out of the head as it comes), and the busy densify, curl_curves, compose and
 * keep_out summed over the chunks.
 */
export interface Strands {
  low: Float32Array; // N * LOW_POINTS * 3
  /** Which guides blended the low curves (null where they were given: `low`). */
  blend: Blend | null;
  high: Float32Array; // N * HIGH_COEFFS * 3
  strands: Float32Array; // N * N_POINTS * 3, composed at the curliness, kept out of the head
  /** What another curliness composes from (recompose). */
  bands: CurlBands;
  /** densify's outputs the curls take, chunk by chunk: what new curls are drawn from (recurlStages). */
  densified: Densified[];
  /** Strands a chunk. */
  chunk: number;
  /** Whether the strands are kept out of the face too (and so at another curliness). */
  clearFace: boolean;
  timings: Record<string, number>;
}

/**
 * The per-strand stages of docs/generation.md, as Python's strand_stages, shared by generation
 * and the edits: densify and curl_curves in chunks (chunk k on lane k mod lanes), each chunk
 * composed at the curliness and kept out of the head as soon as its curls come, while the lanes
 * run the next. Progress: 'strands' per chunk, then 'compose' and 'keep_out'.
 */
export async function strandStages(runner: GraphRunner, head: HeadGrid, inputs: StrandInputs, options: GenerateOptions = {}): Promise<Strands> {
  const { grid, guideUv, guideFeatures, guideLow, denseUv, denseRoot, low, exact = false } = inputs;
  const G = guideUv.length / 2;
  const N = denseUv.length / 2;
  if (low !== undefined && low.length !== N * LOW_POINTS * 3) {
    throw new Error(`Expected ${N} x ${LOW_POINTS} x 3 own low curves, got ${low.length} values`);
  }
  const guideUvTensor = tensor(guideUv, [1, G, 2]);
  const denseLow = low ?? new Float32Array(N * LOW_POINTS * 3);
  const curves = exact ? 'dense_blend' : 'dense_low';
  const blendWeights = exact ? 'dense_blend_weights' : 'dense_low_weights';
  const densified: Densified[] = [];
  let blend: Blend | null = null;
  const made = await inChunks(runner, head, inputs, new CurlBands(denseRoot), denseLow, densified, options, async (part, busy) => {
    const dense = await runner.run('densify', {
      grid, guide_uv: guideUvTensor, guide_features: guideFeatures, guide_low: guideLow, dense_uv: part.uv, dense_root: part.root,
    }, part.lane);
    if (low === undefined) {
      denseLow.set(sized(output(dense, 'densify', curves), 'densify', curves, part.n * LOW_POINTS * 3), part.start * LOW_POINTS * 3);
      const near = output(dense, 'densify', 'dense_near');
      const neighbours = near.dims[2];
      blend ??= { near: new Float32Array(N * neighbours), weights: new Float32Array(N * neighbours), neighbours };
      blend.near.set(sized(near, 'densify', 'dense_near', part.n * blend.neighbours), part.start * blend.neighbours);
      blend.weights.set(sized(output(dense, 'densify', blendWeights), 'densify', blendWeights, part.n * blend.neighbours),
        part.start * blend.neighbours);
    }
    densified[part.index] = { features: output(dense, 'densify', 'dense_features'), near: output(dense, 'densify', 'dense_near') };
    busy.densify += performance.now() - part.began;
    return true;
  });
  return { ...made, blend };
}

/**
 * strandStages' strands with new curls (another curl seed: `inputs`' curl and guideCodes): the
 * same roots and low band, bit for bit, and only curl_curves run, on the features densify gave
 * `before` (inputs as before otherwise).
 */
export async function recurlStages(runner: GraphRunner, head: HeadGrid, before: Strands, inputs: CurlInputs,
  options: GenerateOptions = {}): Promise<Strands> {
  // The low band is the one before, so are the guides that blended it.
  const made = await inChunks(runner, head, inputs, before.bands.recurled(), before.low, before.densified,
    { ...options, chunk: before.chunk }, async () => false);
  return { ...made, blend: before.blend };
}

/** What curl_curves and compose take besides a chunk's own inputs. */
type CurlInputs = Pick<StrandInputs, 'denseUv' | 'denseRoot' | 'curl' | 'guideCodes' | 'curliness' | 'clearFace'>;

/** One chunk of the strands, as its lane runs it. */
interface Chunk {
  index: number;
  start: number;
  n: number;
  lane: number;
  uv: Float32Tensor; // (1, n, 2)
  root: Float32Tensor; // (1, n, 3)
  began: number;
}

/**
 * The chunks of strandStages and recurlStages: `first` runs what comes before the curls and says
 * whether the chunk's low band is new (or shared with the hairstyle before), then curl_curves, then
 * the chunk is composed and kept out of the head.
 */
async function inChunks(
  runner: GraphRunner, head: HeadGrid, inputs: CurlInputs, bands: CurlBands, denseLow: Float32Array, densified: Densified[],
  options: GenerateOptions, first: (part: Chunk, busy: Record<string, number>) => Promise<boolean>,
): Promise<Omit<Strands, 'blend'>> {
  const { denseUv, denseRoot, curl, guideCodes, curliness, clearFace = false } = inputs;
  const N = denseUv.length / 2;
  const lanes = Math.max(1, runner.lanes ?? 1);
  // At least one chunk a lane, as tress generate gives each worker thread its part.
  const chunk = options.chunk ?? Math.min(CHUNK, Math.ceil(N / lanes));
  if (!Number.isInteger(chunk) || chunk < 1) throw new Error(`chunk must be a positive integer, got ${chunk}`);
  const denseHigh = new Float32Array(N * HIGH_COEFFS * 3);
  const strands = new Float32Array(N * N_POINTS * 3);
  const stage = new KeepOut(head, N_POINTS, clearFace);
  const timings = { strands: 0, compose: 0, keep_out: 0, densify: 0, curl_curves: 0 };
  let done = 0;
  const began = performance.now();
  /** A chunk's graphs: its curls, whether its low band is new, and its curl band if curl_curves gives it. */
  const graphs = async (start: number, index: number): Promise<{ part: Chunk; high: Float32Array; madeLow: boolean; band: Float32Array | null }> => {
    const end = Math.min(start + chunk, N);
    const n = end - start;
    const part: Chunk = {
      index: start / chunk, start, n, lane: index, began: performance.now(),
      uv: tensor(denseUv.subarray(2 * start, 2 * end), [1, n, 2]), root: tensor(denseRoot.subarray(3 * start, 3 * end), [1, n, 3]),
    };
    const madeLow = await first(part, timings);
    const own = denseLow.subarray(start * LOW_POINTS * 3, end * LOW_POINTS * 3);
    const middle = performance.now();
    const curls = await runner.run('curl_curves', {
      curl, dense_root: part.root, dense_low: tensor(own, [1, n, LOW_POINTS, 3]),
      dense_features: densified[part.index].features, dense_near: densified[part.index].near, guide_codes: guideCodes,
    }, index);
    timings.curl_curves += performance.now() - middle;
    const high = sized(output(curls, 'curl_curves', 'dense_high'), 'curl_curves', 'dense_high', n * HIGH_COEFFS * 3);
    // The curl band at the points, where curl_curves gives it (a package from before gives none).
    const band = curls.band_curl === undefined ? null : sized(curls.band_curl, 'curl_curves', 'band_curl', n * N_POINTS * 3);
    return { part, high, madeLow, band };
  };
  const lane = async (index: number): Promise<void> => {
    let next = index * chunk < N ? graphs(index * chunk, index) : null;
    while (next !== null) {
      const { part, high, madeLow, band } = await next;
      const { start, n } = part;
      const end = start + n;
      // The lane's next chunk goes before this one is composed, so the lane never waits for it.
      next = start + lanes * chunk < N ? graphs(start + lanes * chunk, index) : null;
      // Handled here as well as where it is awaited: a generation abandoned meanwhile never awaits it.
      next?.catch(() => {});
      denseHigh.set(high, start * HIGH_COEFFS * 3);
      const composing = performance.now();
      bands.set(start, n, madeLow ? denseLow.subarray(start * LOW_POINTS * 3, end * LOW_POINTS * 3) : null, band === null ? high : null);
      if (band !== null) bands.putCurl(start, band);
      timings.compose += performance.now() - composing;
      bands.compose(curliness, stage, strands, start, end, timings);
      options.onStrands?.(start, strands.subarray(start * N_POINTS * 3, end * N_POINTS * 3), N);
      done += n;
      options.onProgress?.('strands', done / N);
    }
  };
  await Promise.all(Array.from({ length: lanes }, (_, index) => lane(index)));
  timings.strands = performance.now() - began;
  options.onProgress?.('compose', 1);
  options.onProgress?.('keep_out', 1);
  return { low: denseLow, high: denseHigh, strands, bands, densified, chunk, clearFace, timings };
}

/**
 * Each dense strand's three guides of largest blend weight (fromBlend), as indices of the strands
 * followed by the guides (withGuides' layout): Python's Generation.closest_guides.
 */
export function generationClosest(gen: Generation): ClosestGuides {
  const { blend } = gen.dense;
  if (blend === null) throw new Error('generationClosest(): the generation has no blend weights');
  const n = gen.denseUv.length / 2;
  const g = gen.guideUv.length / 2;
  return fromBlend(blend.near, blend.weights, blend.neighbours, Uint32Array.from({ length: n }, (_, s) => s),
    Uint32Array.from({ length: g }, (_, j) => n + j));
}

/**
 * The same hairstyle at another curliness, without running the models again: its bands composed
 * and kept out of the head. Its timings are those of this recomposition alone.
 */
export function recompose(gen: Generation, curliness: number, head: HeadGrid): Generation {
  const recipe = makeRecipe({ ...gen.recipe, curliness });
  const start = performance.now();
  const strands = new Float32Array(gen.dense.bands.count * N_POINTS * 3);
  const times = { compose: 0, keep_out: 0 };
  gen.dense.bands.compose(curliness, new KeepOut(head, N_POINTS, gen.dense.clearFace), strands, 0, gen.dense.bands.count, times);
  return { ...gen, recipe, strands, timings: { ...times, total: performance.now() - start } };
}

/**
 * The paper's Fig. 7 baseline (training/tress/models/densify.py nearest_guide_copy): every dense
 * strand takes the low-pass curve of its nearest guide in uv (ties to the lower guide index),
 * composed at its own root without curls. A brute-force N x G search, as densify's own.
 *
 * @returns N * N_POINTS * 3 float32, strand-major, root first.
 */
export function nearestGuideCopy(gen: Generation): Float32Array {
  const G = gen.guideUv.length / 2;
  const N = gen.denseUv.length / 2;
  const size = LOW_POINTS * 3;
  const low = new Float32Array(N * size);
  for (let s = 0; s < N; s++) {
    const u = gen.denseUv[2 * s];
    const v = gen.denseUv[2 * s + 1];
    let best = 0;
    let bestDistance = Infinity;
    for (let g = 0; g < G; g++) {
      // Squared distance in float32 as torch computes it, so near-ties rank the same way.
      const du = Math.fround(u - gen.guideUv[2 * g]);
      const dv = Math.fround(v - gen.guideUv[2 * g + 1]);
      const d = Math.fround(Math.fround(du * du) + Math.fround(dv * dv));
      if (d < bestDistance) {
        bestDistance = d;
        best = g;
      }
    }
    low.set(gen.guideLow.subarray(best * size, (best + 1) * size), s * size);
  }
  return compose(gen.denseRoot, low, null, 0);
}

// ---------------------------------------------------------------------- helpers
/** A style the package lacks is the recipe's fault, as tress generate reports it. */
function asRecipeError<T>(run: () => T): T {
  try {
    return run();
  } catch (error) {
    if (error instanceof StyleError) throw new RecipeError(error.message);
    throw error;
  }
}

export function tensor(data: Float32Array, dims: number[]): Float32Tensor {
  return { data, dims };
}

/** The graph's output `name`, which a wrong model may lack. */
export function output(outputs: Record<string, Float32Tensor>, graph: string, name: string): Float32Tensor {
  const value = outputs[name];
  if (value === undefined) throw new Error(`${graph} gave no output ${name}`);
  return value;
}

/** The output's data, after checking it holds `length` values (a wrong model would misalign every strand). */
function sized(value: Float32Tensor, graph: string, name: string, length: number): Float32Array {
  if (value.data.length !== length) {
    throw new Error(`${graph}.${name} has ${value.data.length} values (shape [${value.dims}]), expected ${length}`);
  }
  return value.data;
}
