// The browser's generation path (web/src/worker/pipeline.ts on onnxruntime-web, WASM, in Node)
// against what Python's `tress generate` wrote in tests/vectors/onnx.json for the shipped
// package; the UV table, recipes and share links; the nearest-guide copy baseline. Everything is
// read from the package and the vectors as they are, so a newly exported model needs no edit here.
import { readFileSync } from 'node:fs';
import * as ort from 'onnxruntime-web';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { compose, LOW_POINTS, N_POINTS } from '../../web/src/hair/compose';
import {
  makeRecipe, RecipeError, recipeFromHash, recipeFromJson, recipeToHash, recipeToJson, type Recipe,
} from '../../web/src/hair/recipe';
import { HeadGrid } from '../../web/src/hair/headGrid';
import { MAX_SEED, PCG32, roots, STREAM_DENSE_ROOTS, STREAM_GUIDE_ROOTS } from '../../web/src/hair/sampler';
import { StylePrior } from '../../web/src/hair/styles';
import { UVTable } from '../../web/src/hair/uvtable';
import { OrtRunner } from '../../web/src/worker/ortRunner';
import {
  generate, generationClosest, nearestGuideCopy, parseManifest, recompose, recurlGeneration, type Float32Tensor, type Generation, type GraphRunner,
} from '../../web/src/worker/pipeline';
import { decode, maxAbsDiff, readVectors, ROOT, type Encoded } from './vectors';

interface Golden {
  model_id: string;
  tolerance: number;
  recipe: Record<string, unknown>;
  graphs: Record<string, { inputs: Record<string, Encoded>; outputs: Record<string, Encoded> }>;
  strands: Encoded;
  guide_uv: Encoded;
  dense_uv: Encoded;
  closest_guides: Encoded;
  closest_weights: Encoded;
}

ort.env.wasm.numThreads = 1;

const MODELS = `${ROOT}web/public/models/`;
const golden = readVectors<Golden>('onnx.json');
const manifest = parseManifest(JSON.parse(readFileSync(`${MODELS}manifest.json`, 'utf8')));
const tableBytes = new Uint8Array(readFileSync(`${MODELS}${manifest.uv_map.file}`));
const table = new UVTable(tableBytes, manifest.uv_map.size);
const headGrid = new HeadGrid(new Uint8Array(readFileSync(`${MODELS}${manifest.head_grid.file}`)), manifest.head_grid);
const styleSpec = manifest.styles;
if (styleSpec === undefined) throw new Error('The shipped package has no style prior');
const styles = new StylePrior(new Uint8Array(readFileSync(`${MODELS}${styleSpec.file}`)), styleSpec,
  manifest.model.latent, manifest.model.curl_latent);
const runner = new OrtRunner(ort, manifest.graphs, async (file) => new Uint8Array(readFileSync(`${MODELS}${file}`)), ['wasm']);
const goldenRecipe = recipeFromJson(golden.recipe);
const f32 = (entry: Encoded): Float32Array => decode(entry) as Float32Array;

/** Bit-for-bit equality of two float32 arrays (NaN-safe, -0 distinct from 0). */
function sameBits(a: Float32Array, b: Float32Array): boolean {
  return Buffer.from(a.buffer, a.byteOffset, a.byteLength).equals(Buffer.from(b.buffer, b.byteOffset, b.byteLength));
}

afterAll(() => runner.release());

describe('UVTable', () => {
  // The table as plain float32 and a bilinear written the textbook way (four corner weights),
  // independent of UVTable's and Python's bottom/top formulation.
  const S = manifest.uv_map.size;
  const raw = new Float32Array(tableBytes.buffer.slice(tableBytes.byteOffset, tableBytes.byteOffset + tableBytes.byteLength));
  const reference = (u: number, v: number, axis: number): number => {
    const x = Math.min(Math.max(u, 0), 1) * (S - 1);
    const y = Math.min(Math.max(v, 0), 1) * (S - 1);
    const i = x >= S - 1 ? S - 2 : Math.floor(x);
    const j = y >= S - 1 ? S - 2 : Math.floor(y);
    const fx = x - i;
    const fy = y - j;
    const at = (jj: number, ii: number): number => raw[(jj * S + ii) * 3 + axis];
    return at(j, i) * (1 - fx) * (1 - fy) + at(j, i + 1) * fx * (1 - fy)
      + at(j + 1, i) * (1 - fx) * fy + at(j + 1, i + 1) * fx * fy;
  };

  it('matches a float64 bilinear on 1,000 uv, grid points, edges and outside [0, 1] included', () => {
    const uv = new Float32Array(2000);
    const edges = [0, 1, 0, 0, 1, 1, 1, 0, -0.2, 1.3, 0.5, 0.5, 3 / (S - 1), 17 / (S - 1), 1 - 1e-7, 1e-7];
    uv.set(edges);
    const uniforms = new PCG32(9, 7).uniforms(uv.length - edges.length);
    for (let k = 0; k < uniforms.length; k++) uv[edges.length + k] = uniforms[k] * 1.1 - 0.05;
    const ours = table.lookup(uv);
    const expected = new Float64Array(ours.length);
    for (let k = 0; k < 1000; k++) {
      for (let a = 0; a < 3; a++) expected[3 * k + a] = reference(uv[2 * k], uv[2 * k + 1], a);
    }
    // Both are float64 bilinears rounded once to float32: within float32 rounding of each other.
    expect(maxAbsDiff(ours, expected)).toBeLessThanOrEqual(2 ** -22);
    expect(Array.from(ours)).toEqual(Array.from(Float32Array.from(expected)));
    // Grid points are the table's own points.
    expect(Array.from(table.lookup(new Float32Array([0, 0, 1, 1])))).toEqual([...raw.subarray(0, 3), ...raw.subarray(raw.length - 3)]);
  });

  it('gives the roots Python gave for the golden recipe, bit for bit, from the uv Python drew', () => {
    const density = f32(golden.graphs.guide_field.outputs.density);
    const [, , H, W] = golden.graphs.guide_field.outputs.density.shape;
    const guideUv = roots(density.subarray(0, H * W), H, W, goldenRecipe.seed, goldenRecipe.guides, STREAM_GUIDE_ROOTS);
    const denseUv = roots(density.subarray(H * W), H, W, goldenRecipe.seed, goldenRecipe.strands, STREAM_DENSE_ROOTS);
    expect(sameBits(guideUv, f32(golden.guide_uv))).toBe(true);
    expect(sameBits(denseUv, f32(golden.dense_uv))).toBe(true);
    expect(sameBits(table.lookup(f32(golden.guide_uv)), f32(golden.graphs.guide_curves.inputs.guide_root))).toBe(true);
    expect(sameBits(table.lookup(f32(golden.dense_uv)), f32(golden.graphs.densify.inputs.dense_root))).toBe(true);
  });

  it('refuses a table of the wrong size', () => {
    expect(() => new UVTable(new Uint8Array(100), 4)).toThrow('Expected 192 bytes for a 4 x 4 UV table, found 100');
  });
});

describe('generate (shipped models, onnxruntime-web wasm)', () => {
  let gen: Generation;
  const progress: [string, number][] = [];
  // What each graph was fed (one chunk: the golden recipe has fewer strands than a chunk).
  const fed: Record<string, Record<string, Float32Tensor>> = {};
  const recording: GraphRunner = {
    run: (graph, feeds) => {
      fed[graph] = feeds;
      return runner.run(graph, feeds);
    },
  };
  beforeAll(async () => {
    gen = await generate(recording, manifest, table, headGrid, styles, goldenRecipe, { onProgress: (stage, f) => progress.push([stage, f]) });
  });

  it('the vectors were written for the shipped models', () => {
    expect(golden.model_id).toBe(manifest.model_id);
    expect(gen.recipe).toEqual({ ...goldenRecipe, model_id: manifest.model_id });
  });

  it('draws the uv and roots Python drew, bit for bit', () => {
    expect(sameBits(gen.guideUv, f32(golden.guide_uv))).toBe(true);
    expect(sameBits(gen.denseUv, f32(golden.dense_uv))).toBe(true);
    expect(sameBits(gen.guideRoot, f32(golden.graphs.guide_curves.inputs.guide_root))).toBe(true);
    expect(sameBits(gen.denseRoot, f32(golden.graphs.densify.inputs.dense_root))).toBe(true);
  });

  it('feeds every graph what Python fed it', () => {
    for (const [graph, { inputs }] of Object.entries(golden.graphs)) {
      expect(Object.keys(fed[graph]).sort(), graph).toEqual(Object.keys(inputs).sort());
      for (const [name, entry] of Object.entries(inputs)) {
        expect(fed[graph][name].dims, `${graph}.${name}`).toEqual(entry.shape);
        // Latents exactly (docs/sampler.md); model outputs within the vectors' tolerance.
        if (name === 'z' || name === 'z_curl') {
          expect(sameBits(fed[graph][name].data as Float32Array, f32(entry)), `${graph}.${name}`).toBe(true);
        } else {
          expect(maxAbsDiff(fed[graph][name].data, f32(entry)), `${graph}.${name}`).toBeLessThanOrEqual(golden.tolerance);
        }
      }
    }
  });

  it(`gives Python's curves and strands within ${golden.tolerance} m`, () => {
    const tol = golden.tolerance;
    expect(maxAbsDiff(gen.guideLow, f32(golden.graphs.guide_curves.outputs.guide_low))).toBeLessThanOrEqual(tol);
    expect(maxAbsDiff(gen.denseLow, f32(golden.graphs.densify.outputs.dense_low))).toBeLessThanOrEqual(tol);
    expect(maxAbsDiff(gen.denseHigh, f32(golden.graphs.curl_curves.outputs.dense_high))).toBeLessThanOrEqual(tol);
    expect(golden.strands.shape).toEqual([goldenRecipe.strands, N_POINTS, 3]);
    expect(maxAbsDiff(gen.strands, f32(golden.strands))).toBeLessThanOrEqual(tol);
  });

  it("takes each strand's closest guides from the blend as Python does", () => {
    const closest = generationClosest(gen);
    expect(Array.from(closest.strand)).toEqual(Array.from({ length: goldenRecipe.strands }, (_, s) => s));
    expect(Array.from(closest.guides)).toEqual(Array.from(decode(golden.closest_guides)));
    expect(maxAbsDiff(closest.weights, f32(golden.closest_weights))).toBeLessThanOrEqual(golden.tolerance);
  });

  it('reports every stage, and times it', () => {
    expect(progress.map(([stage]) => stage)).toEqual(['guide_field', 'roots', 'guide_curves', 'curl_field', 'strands', 'compose', 'keep_out']);
    expect(Object.keys(gen.timings).sort()).toEqual(['compose', 'curl_curves', 'curl_field', 'densify', 'guide_curves', 'guide_field', 'keep_out', 'roots', 'strands', 'total']);
    for (const ms of Object.values(gen.timings)) expect(ms).toBeGreaterThanOrEqual(0);
  });

  it('gives the same strands in chunks, with progress per chunk', async () => {
    const steps: [string, number][] = [];
    const chunked = await generate(runner, manifest, table, headGrid, styles, goldenRecipe, { chunk: 4, onProgress: (s, f) => steps.push([s, f]) });
    expect(steps.filter(([s]) => s === 'strands').map(([, f]) => f)).toEqual([4 / goldenRecipe.strands, 1]);
    expect(maxAbsDiff(chunked.strands, gen.strands)).toBeLessThanOrEqual(1e-6);
  });

  it("composes from curl_curves' curl band, and from the coefficients for a package whose curl_curves gives none", async () => {
    const gaveBands: boolean[] = [];
    const bandless: GraphRunner = {
      run: async (graph, feeds) => {
        const out = await runner.run(graph, feeds);
        if (graph !== 'curl_curves') return out;
        gaveBands.push(out.band_curl !== undefined);
        const { band_curl: _band, ...coefficients } = out;
        return coefficients;
      },
    };
    const recipe = makeRecipe({ ...goldenRecipe, strands: 40 });
    const fromBands = await generate(runner, manifest, table, headGrid, styles, recipe);
    const composedHere = await generate(bandless, manifest, table, headGrid, styles, recipe);
    expect(gaveBands).toEqual([true]);
    expect(sameBits(fromBands.denseHigh, composedHere.denseHigh)).toBe(true);
    // The low band is composed here either way; the curls' float32 product in the graph against
    // float64 sums here: an ulp or two of a point 1.8 m from the origin (1.2e-7 m each).
    expect(sameBits(recompose(fromBands, 0, headGrid).strands, recompose(composedHere, 0, headGrid).strands)).toBe(true);
    expect(maxAbsDiff(fromBands.strands, composedHere.strands)).toBeLessThanOrEqual(5e-7);
    expect(maxAbsDiff(fromBands.strands, composedHere.strands)).toBeGreaterThan(0);
  });

  it('gives the same strands when chunks run in lanes side by side', async () => {
    // A runner of three lanes (StrandLanes in the browser): every lane gets chunks, and the
    // strands do not depend on which lane ran which chunk.
    const used = new Set<number>();
    const laned: GraphRunner = {
      lanes: 3,
      run: (graph, feeds, lane) => {
        if (lane !== undefined) used.add(lane);
        return runner.run(graph, feeds);
      },
    };
    const recipe = makeRecipe({ ...goldenRecipe, strands: 40 });
    const sideBySide = await generate(laned, manifest, table, headGrid, styles, recipe);
    const inTurn = await generate(runner, manifest, table, headGrid, styles, recipe);
    expect([...used].sort()).toEqual([0, 1, 2]);
    expect(sameBits(sideBySide.strands, inTurn.strands)).toBe(true);
  });

  it('keeps the first strands when asked for more', async () => {
    const more = await generate(runner, manifest, table, headGrid, styles, makeRecipe({ ...goldenRecipe, strands: 40 }), { chunk: 16 });
    const n = goldenRecipe.strands;
    expect(sameBits(more.guideUv, gen.guideUv)).toBe(true);
    expect(sameBits(more.denseUv.subarray(0, 2 * n), gen.denseUv)).toBe(true);
    expect(sameBits(more.denseRoot.subarray(0, 3 * n), gen.denseRoot)).toBe(true);
    expect(maxAbsDiff(more.strands.subarray(0, n * N_POINTS * 3), gen.strands)).toBeLessThanOrEqual(golden.tolerance);
  });

  it('curliness moves points but never roots, and recompose equals a fresh generation', async () => {
    const flat = await generate(runner, manifest, table, headGrid, styles, makeRecipe({ ...goldenRecipe, curliness: 0 }));
    let moved = 0;
    for (let s = 0; s < goldenRecipe.strands; s++) {
      const o = s * N_POINTS * 3;
      expect(Array.from(flat.strands.subarray(o, o + 3))).toEqual(Array.from(gen.strands.subarray(o, o + 3)));
      moved = Math.max(moved, maxAbsDiff(flat.strands.subarray(o + 3, o + N_POINTS * 3), gen.strands.subarray(o + 3, o + N_POINTS * 3)));
    }
    expect(moved).toBeGreaterThan(1e-5);
    // The same bands composed: the slider moved to a curliness gives that recipe's strands, bit for bit.
    const again = recompose(gen, 0, headGrid);
    expect(again.recipe.curliness).toBe(0);
    expect(sameBits(again.strands, flat.strands)).toBe(true);
    const curly = await generate(runner, manifest, table, headGrid, styles, makeRecipe({ ...goldenRecipe, curliness: 1.7 }));
    expect(sameBits(recompose(flat, 1.7, headGrid).strands, curly.strands)).toBe(true);
    expect(sameBits(recompose(again, goldenRecipe.curliness, headGrid).strands, gen.strands)).toBe(true);
    expect(() => recompose(gen, 4.5, headGrid)).toThrow('curliness must be a number in 0..4, got 4.5');
  });

  it('a new curl seed changes only the curls', async () => {
    const other = await generate(runner, manifest, table, headGrid, styles, makeRecipe({ ...goldenRecipe, curl_seed: goldenRecipe.curl_seed + 1 }));
    expect(sameBits(other.denseLow, gen.denseLow)).toBe(true);
    expect(sameBits(other.denseRoot, gen.denseRoot)).toBe(true);
    expect(maxAbsDiff(other.denseHigh, gen.denseHigh)).toBeGreaterThan(0);
  });

  it('re-rolls the curls with curl_field and curl_curves alone: a fresh generation, bit for bit, on the same roots and low band', async () => {
    const recipe = makeRecipe({ ...goldenRecipe, curl_seed: goldenRecipe.curl_seed + 7, curliness: 1.3 });
    for (const style of ['prior', 'curly']) {
      const before = await generate(runner, manifest, table, headGrid, styles, makeRecipe({ ...goldenRecipe, style }));
      const graphs: string[] = [];
      const counting: GraphRunner = { run: (graph, feeds) => { graphs.push(graph); return runner.run(graph, feeds); } };
      const rerolled = await recurlGeneration(counting, manifest, headGrid, styles, before, { ...recipe, style });
      // A style's curl latent is the sampler's: curl_field does not run for it.
      expect(graphs.sort()).toEqual(style === 'prior' ? ['curl_curves', 'curl_field'] : ['curl_curves']);
      const fresh = await generate(runner, manifest, table, headGrid, styles, makeRecipe({ ...recipe, style }));
      expect(rerolled.recipe).toEqual(fresh.recipe);
      expect(sameBits(rerolled.strands, fresh.strands)).toBe(true);
      expect(sameBits(rerolled.denseHigh, fresh.denseHigh)).toBe(true);
      expect(sameBits(rerolled.denseRoot, before.denseRoot)).toBe(true);
      expect(sameBits(rerolled.denseLow, before.denseLow)).toBe(true);
      expect(sameBits(rerolled.dense.bands.low, before.dense.bands.low)).toBe(true);
      // the same low band, so the same guides blended it: the same closest guides
      expect(generationClosest(rerolled)).toEqual(generationClosest(fresh));
      expect(maxAbsDiff(rerolled.denseHigh, before.denseHigh)).toBeGreaterThan(0);
      expect(sameBits(recompose(rerolled, 0.4, headGrid).strands, recompose(fresh, 0.4, headGrid).strands)).toBe(true);
    }
  });

  it('runs a recipe made with other models with a notice, and refuses too few guides and unknown styles', async () => {
    expect(gen.notice).toBe('');
    const foreign = await generate(runner, manifest, table, headGrid, styles, makeRecipe({ ...goldenRecipe, model_id: 'f'.repeat(64) }));
    expect(foreign.notice).toBe(`The recipe was made with model ffffffffffff..., not the installed ${manifest.model_id.slice(0, 12)}...: `
      + 'this is its hairstyle on the installed models, which differs from the one it was made as');
    expect(sameBits(foreign.strands, gen.strands)).toBe(true);
    expect(foreign.recipe.model_id).toBe(manifest.model_id);
    const linked = await generate(runner, manifest, table, headGrid, styles, makeRecipe({ ...goldenRecipe, model_id: manifest.model_id.slice(0, 16) }));
    expect(linked.recipe.model_id).toBe(manifest.model_id);
    expect(linked.notice).toBe('');
    await expect(generate(runner, manifest, table, headGrid, styles, makeRecipe({ ...goldenRecipe, style: 'mohawk' })))
      .rejects.toThrow(new RecipeError(`Unknown style 'mohawk'; these models have: any, ${manifest.styles?.names.join(', ')}, prior`));
    await expect(generate(runner, manifest, table, headGrid, null, makeRecipe({ ...goldenRecipe, style: 'curly' })))
      .rejects.toThrow("Unknown style 'curly'; these models have no style prior, only 'prior'");
    const fewer = { ...goldenRecipe, guides: manifest.model.min_guides - 1 } as Recipe;
    await expect(generate(runner, manifest, table, headGrid, styles, fewer)).rejects.toThrow('guides must be');
  });

  describe('nearestGuideCopy', () => {
    const strand = (all: Float32Array, s: number): Float32Array => all.subarray(s * N_POINTS * 3, (s + 1) * N_POINTS * 3);
    const low = (g: Generation, k: number): Float32Array => g.guideLow.subarray(k * LOW_POINTS * 3, (k + 1) * LOW_POINTS * 3);

    it("gives a strand on a guide's uv that guide's curve, translated to the strand's root", () => {
      const G = gen.guideUv.length / 2;
      const denseUv = gen.denseUv.slice();
      const picks = [3, G - 1];
      picks.forEach((k, s) => denseUv.set(gen.guideUv.subarray(2 * k, 2 * k + 2), 2 * s));
      const copy = nearestGuideCopy({ ...gen, denseUv });
      picks.forEach((k, s) => {
        const guide = compose(gen.guideRoot.subarray(3 * k, 3 * k + 3), low(gen, k), null, 0);
        const ours = strand(copy, s);
        const shift = (a: Float32Array, root: ArrayLike<number>): number[] => Array.from(a, (x, i) => x - root[i % 3]);
        expect(maxAbsDiff(shift(ours, gen.denseRoot.subarray(3 * s)), shift(guide, gen.guideRoot.subarray(3 * k)))).toBeLessThanOrEqual(1e-6);
        expect(Array.from(ours)).toEqual(Array.from(compose(gen.denseRoot.subarray(3 * s, 3 * s + 3), low(gen, k), null, 0)));
      });
    });

    it('breaks ties to the lower guide index', () => {
      const guideUv = gen.guideUv.slice();
      guideUv.set(guideUv.subarray(2 * 5, 2 * 5 + 2), 2 * 2); // guides 2 and 5 now share a uv
      const denseUv = gen.denseUv.slice();
      denseUv.set(guideUv.subarray(2 * 5, 2 * 5 + 2), 0);
      const copy = nearestGuideCopy({ ...gen, guideUv, denseUv });
      expect(Array.from(strand(copy, 0))).toEqual(Array.from(compose(gen.denseRoot.subarray(0, 3), low(gen, 2), null, 0)));
    });

    it('copies from the nearest guide by uv distance for every strand', () => {
      const copy = nearestGuideCopy(gen);
      const G = gen.guideUv.length / 2;
      for (let s = 0; s < goldenRecipe.strands; s++) {
        let best = 0;
        for (let g = 1; g < G; g++) {
          const d = Math.hypot(gen.denseUv[2 * s] - gen.guideUv[2 * g], gen.denseUv[2 * s + 1] - gen.guideUv[2 * g + 1]);
          const dBest = Math.hypot(gen.denseUv[2 * s] - gen.guideUv[2 * best], gen.denseUv[2 * s + 1] - gen.guideUv[2 * best + 1]);
          if (d < dBest) best = g;
        }
        expect(Array.from(strand(copy, s))).toEqual(Array.from(compose(gen.denseRoot.subarray(3 * s, 3 * s + 3), low(gen, best), null, 0)));
      }
    });
  });
});

describe('recipes', () => {
  const edges: Recipe[] = [
    makeRecipe({ seed: 0, curl_seed: MAX_SEED, curliness: 0.1, temperature: 0.85, strands: 1, guides: 8, style: 'prior' }),
    makeRecipe({ seed: MAX_SEED, curl_seed: 0, curliness: 1.7, temperature: 4, strands: 1_000_000, guides: 4096, style: 'long_straight', model_id: manifest.model_id }),
    makeRecipe({ curliness: 0.1 + 0.2, temperature: Math.fround(0.85) }), // 17 significant digits each
    makeRecipe({ curliness: 0, temperature: 0, model_id: 'any text' }),
  ];

  it('reads the recipe Python wrote and writes it back the same', () => {
    expect(recipeToJson(goldenRecipe)).toEqual(golden.recipe);
    expect(Object.keys(recipeToJson(goldenRecipe))).toEqual(Object.keys(golden.recipe));
  });

  it('round-trips through JSON exactly', () => {
    for (const r of edges) expect(recipeFromJson(JSON.parse(JSON.stringify(recipeToJson(r))))).toEqual(r);
    expect(recipeFromJson({ format: 'tress-recipe', version: 2 })).toEqual(makeRecipe());
    expect(makeRecipe().style).toBe('any');
  });

  it('reads a version 1 recipe (before style priors) as style "prior", what it was made with', () => {
    const v1 = { format: 'tress-recipe', version: 1, seed: 4, strands: 20, curliness: 1, curl_seed: 2, temperature: 1, guides: 64, model_id: 'abc' };
    expect(recipeFromJson(v1)).toEqual(makeRecipe({ ...v1, style: 'prior' }));
    expect(recipeToJson(recipeFromJson(v1))).toMatchObject({ version: 2, style: 'prior' });
  });

  it('round-trips through a share link exactly (the model as its first 16 hex digits)', () => {
    expect(recipeToHash(makeRecipe({ seed: 3 }))).toBe('#seed=3&strands=10000&curliness=1&curl_seed=0&temperature=1&guides=512&style=any');
    expect(recipeToHash(makeRecipe({ style: 'curly', model_id: manifest.model_id })))
      .toBe(`#seed=0&strands=10000&curliness=1&curl_seed=0&temperature=1&guides=512&style=curly&model=${manifest.model_id.slice(0, 16)}`);
    for (const r of edges.slice(0, 3)) {
      const back = recipeFromHash(recipeToHash(r));
      expect(back).toEqual({ ...r, model_id: r.model_id.slice(0, 16) });
      expect(recipeToHash(back)).toBe(recipeToHash(r));
    }
    const uniforms = new PCG32(1, 1).uniforms(1000);
    for (const u of uniforms) {
      const r = makeRecipe({ curliness: u * 4, temperature: Math.fround(u * 4), seed: Math.floor(u * MAX_SEED) });
      expect(recipeFromHash(recipeToHash(r))).toEqual(r);
    }
    expect(recipeFromHash(recipeToHash(edges[1]).slice(1), 1_000_000).seed).toBe(MAX_SEED); // without '#'
  });

  it('reads a link without a style (made before style priors) as style "prior"', () => {
    const old = '#seed=3&strands=10000&curliness=1&curl_seed=0&temperature=1&guides=512&model=0123456789abcdef';
    expect(recipeFromHash(old)).toEqual(makeRecipe({ seed: 3, style: 'prior', model_id: '0123456789abcdef' }));
    expect(recipeToHash(recipeFromHash(old))).toBe(old.replace('&model', '&style=prior&model'));
    expect(recipeFromHash(old.replace('&model', '&style=wavy&model')).style).toBe('wavy');
  });

  it('refuses malformed links, naming the field', () => {
    const good = 'seed=3&strands=10000&curliness=1&curl_seed=0&temperature=1&guides=512';
    const cases: [string, string][] = [
      ['', 'empty hash'],
      ['#', 'empty hash'],
      ['#seed=3', 'The link has no strands'],
      [`#${good}&seed=4`, 'The link gives seed twice'],
      [`#${good}&colour=red`, 'Unknown link fields: colour'],
      [`#${good}&seed`, 'Malformed link field "seed"'],
      // A pasted link's field is quoted in part.
      [`#${'x'.repeat(20_000)}`, `Malformed link field "${'x'.repeat(59)}… (20,002 characters): expected name=value`],
      [`#${good.replace('seed=3', 'seed=abc')}`, 'seed must be an integer in the link, got "abc"'],
      [`#${good.replace('seed=3', 'seed=1.5')}`, 'seed must be an integer in the link'],
      [`#${good.replace('seed=3', 'seed=-1')}`, 'seed must be an integer in the link'],
      [`#${good.replace('seed=3', 'seed=')}`, 'seed must be an integer in the link'],
      [`#${good.replace('seed=3', 'seed=4294967296')}`, 'seed must be an integer in 0..4,294,967,295, got 4294967296'],
      [`#${good.replace('curliness=1', 'curliness=1e')}`, 'curliness must be a number in the link'],
      [`#${good.replace('curliness=1', 'curliness=0x1')}`, 'curliness must be a number in the link'],
      [`#${good.replace('curliness=1', 'curliness=Infinity')}`, 'curliness must be a number in the link'],
      [`#${good.replace('curliness=1', 'curliness= 1')}`, 'curliness must be a number in the link'],
      [`#${good.replace('curliness=1', 'curliness=4.5')}`, 'curliness must be a number in 0..4, got 4.5'],
      [`#${good.replace('temperature=1', 'temperature=-1')}`, 'temperature must be a number in the link'],
      [`#${good.replace('guides=512', 'guides=7')}`, 'guides must be an integer in 8..4,096, got 7'],
      [`#${good.replace('strands=10000', 'strands=0')}`, 'strands must be an integer in 1..200,000, got 0'],
      [`#${good.replace('strands=10000', 'strands=200001')}`, 'strands must be an integer in 1..200,000, got 200001'],
      [`#${good}&model=XYZ`, 'model must be 16 to 64 lowercase hex digits in the link, got "XYZ"'],
      [`#${good}&model=0123456789abcde`, 'model must be 16 to 64 lowercase hex digits'],
      [`#${good}&style=Curly`, 'style must be a style name (lowercase letters, digits and _, at most 32), got "Curly"'],
      [`#${good}&style=`, 'style must be a style name'],
      [`#${good}&style=${'a'.repeat(33)}`, 'style must be a style name'],
      [`#${good}&style=curly&style=wavy`, 'The link gives style twice'],
    ];
    for (const [hash, message] of cases) expect(() => recipeFromHash(hash, 200_000), hash).toThrow(message);
    expect(recipeFromHash(`#${good.replace('strands=10000', 'strands=200000')}`, 200_000).strands).toBe(200_000);
    expect(recipeFromHash(`#${good}&model=${manifest.model_id}`).model_id).toBe(manifest.model_id);
    expect(() => recipeToHash(edges[3])).toThrow('model_id must be "" or a hex model id to go in a link');
  });
});

describe('parseManifest', () => {
  const json = JSON.parse(readFileSync(`${MODELS}manifest.json`, 'utf8'));

  it('reads the shipped manifest', () => {
    expect(manifest.model_id).toBe(json.model_id);
    expect(manifest.graphs.densify.file).toBe('densify.onnx');
  });

  it('refuses other formats, versions and missing fields, naming them', () => {
    expect(() => parseManifest({ ...json, format: 'tress-recipe' })).toThrow('not a Tress model manifest');
    expect(() => parseManifest({ ...json, version: 4 })).toThrow('manifest version 4; this Tress reads version 5');
    expect(() => parseManifest({ ...json, model: { ...json.model, latent: '256' } })).toThrow('model.latent must be a non-negative integer');
    const { densify: _, ...graphs } = json.graphs;
    expect(() => parseManifest({ ...json, graphs })).toThrow('manifest.json has no graph densify');
    expect(() => parseManifest({ ...json, representation: { ...json.representation, n_points: 64 } })).toThrow('representation');
    expect(() => parseManifest('{}')).toThrow('not a Tress model manifest');
    const components = [...json.styles.components, { style: 'mohawk', weight: 1 }];
    expect(() => parseManifest({ ...json, styles: { ...json.styles, components } })).toThrow(`styles.components[${components.length - 1}].style "mohawk" is not in styles.names`);
    expect(() => parseManifest({ ...json, styles: { ...json.styles, components: [{ style: 'bob', weight: -1 }] } })).toThrow('must not be negative');
    expect(() => parseManifest({ ...json, styles: { ...json.styles, fringe: 'bangs' } })).toThrow('styles.fringe');
    const { face: _face, ...grid } = json.head_grid;
    expect(() => parseManifest({ ...json, head_grid: grid })).toThrow('head_grid.face');
    expect(manifest.head_grid.face.turns).toBe(json.head_grid.face.turns);
    const { styles: _styles, ...without } = json;
    expect(parseManifest(without).styles).toBeUndefined();
    expect(manifest.styles?.names).toEqual(json.styles.names);
    expect(() => parseManifest(null)).toThrow('not a Tress model manifest');
  });
});
