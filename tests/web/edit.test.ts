// The page's edits (web/src/worker/edit.ts on onnxruntime-web, WASM, in Node) against what
// tress.runtime.edit wrote in tests/vectors/edit.json for the shipped package, held to generation's
// promises (docs/generation.md "What a recipe reproduces"): roots bit for bit, curves within
// 1e-5 m for the strands keep-out leaves alone and 3 mm for those it re-places; and the
// decomposition (web/src/hair/decompose.ts) against Python's spectrum in compose.json.
import { readFileSync } from 'node:fs';
import * as ort from 'onnxruntime-web';
import { afterAll, describe, expect, it } from 'vitest';
import { compose, HIGH_COEFFS, LOW_POINTS, N_POINTS } from '../../web/src/hair/compose';
import { decompose } from '../../web/src/hair/decompose';
import { HeadGrid } from '../../web/src/hair/headGrid';
import { StylePrior } from '../../web/src/hair/styles';
import { UVTable } from '../../web/src/hair/uvtable';
import { fromCounts, fromDense, type Hairstyle, strandCount } from '../../web/src/io/hairstyle';
import { coveredCells, densify, EditError, type EditPackage, recurl, sample, vary } from '../../web/src/worker/edit';
import { OrtRunner } from '../../web/src/worker/ortRunner';
import { parseManifest } from '../../web/src/worker/pipeline';
import { decode, type Encoded, maxAbsDiff, readVectors, ROOT } from './vectors';

interface Hair {
  points: Encoded;
  offsets: number[];
  root_uv: Encoded;
  guide?: boolean[];
}

interface Case {
  name: 'densify' | 'recurl' | 'recurl_own' | 'recurl_style' | 'vary';
  input: 'guides' | 'hair';
  settings: Record<string, number | string | null>;
  z: Encoded;
  output: Hair;
}

interface Vectors {
  model_id: string;
  inputs: Record<'guides' | 'hair', Hair>;
  cases: Case[];
}

ort.env.wasm.numThreads = 1;

const MODELS = `${ROOT}web/public/models/`;
const vectors = readVectors<Vectors>('edit.json');
const manifest = parseManifest(JSON.parse(readFileSync(`${MODELS}manifest.json`, 'utf8')));
const encoded: string[] = [];
const runner = new OrtRunner(ort, manifest.graphs, async (file) => new Uint8Array(readFileSync(`${MODELS}${file}`)), ['wasm']);
const pkg: EditPackage = {
  runner: { run: (graph, feeds) => {
    if (graph === 'guide_encoder') encoded.push(`${feeds.guide_uv.dims[1]} + ${feeds.dense_uv.dims[1]}`);
    return runner.run(graph, feeds);
  } },
  manifest,
  uv: new UVTable(new Uint8Array(readFileSync(`${MODELS}${manifest.uv_map.file}`)), manifest.uv_map.size),
  head: new HeadGrid(new Uint8Array(readFileSync(`${MODELS}${manifest.head_grid.file}`)), manifest.head_grid),
  styles: new StylePrior(new Uint8Array(readFileSync(`${MODELS}${manifest.styles!.file}`)), manifest.styles!,
    manifest.model.latent, manifest.model.curl_latent),
};
const f32 = (entry: Encoded): Float32Array => decode(entry) as Float32Array;

function hairstyle(h: Hair): Hairstyle {
  const counts = h.offsets.slice(1).map((o, i) => o - h.offsets[i]);
  const guide = h.guide === undefined ? undefined : Uint8Array.from(h.guide, Number);
  return fromCounts(f32(h.points), counts, { rootUv: f32(h.root_uv), guide }, false);
}

afterAll(() => runner.release());

/**
 * Per strand: the root bit for bit; the worst point within 1e-5 m where keep-out left the page's
 * strand alone (`placed` false), 3 mm where it re-placed it. Returns the worst of each kind.
 */
function expectLikePython(mine: Hairstyle, theirs: Hairstyle, placed: (s: number) => boolean): { alone: number; placed: number } {
  expect(Array.from(mine.offsets)).toEqual(Array.from(theirs.offsets));
  expect(Array.from(mine.rootUv ?? [])).toEqual(Array.from(theirs.rootUv ?? []));
  expect(Array.from(mine.guide ?? [])).toEqual(Array.from(theirs.guide ?? []));
  const worst = { alone: 0, placed: 0 };
  for (let s = 0; s < strandCount(mine); s++) {
    const root = 3 * mine.offsets[s];
    const end = 3 * mine.offsets[s + 1];
    expect([...mine.points.subarray(root, root + 3)], `root of strand ${s}`).toEqual([...theirs.points.subarray(root, root + 3)]);
    const difference = maxAbsDiff(mine.points.subarray(root, end), theirs.points.subarray(root, end));
    const kind = placed(s) ? 'placed' : 'alone';
    worst[kind] = Math.max(worst[kind], difference);
  }
  expect(worst.alone, 'strands keep-out left alone').toBeLessThanOrEqual(1e-5);
  expect(worst.placed, 'strands keep-out re-placed').toBeLessThanOrEqual(3e-3);
  return worst;
}

/** Whether keep-out moved strand s of `strands` (N * N_POINTS * 3) from its composed form. */
function movedBy(composed: Float32Array, strands: Float32Array): (s: number) => boolean {
  const size = N_POINTS * 3;
  return (s) => maxAbsDiff(composed.subarray(s * size, (s + 1) * size), strands.subarray(s * size, (s + 1) * size)) > 0;
}

describe('edits (shipped models, onnxruntime-web wasm) against tress.runtime.edit', () => {
  const guides = hairstyle(vectors.inputs.guides);
  const hair = hairstyle(vectors.inputs.hair);
  const of = (name: Case['name']): Case => {
    const found = vectors.cases.find((c) => c.name === name);
    if (found === undefined) throw new Error(`edit.json has no case ${name}`);
    return found;
  };

  it('the vectors were written for the shipped models', () => {
    expect(vectors.model_id).toBe(manifest.model_id);
  });

  it('densify: the dense strands Python grew, then the guides as given, flagged', async () => {
    const c = of('densify');
    const { strands, seed, curl_seed: curlSeed, curliness } = c.settings as Record<string, number>;
    const stages: string[] = [];
    const made = await densify(pkg, guides, strands, { seed, curlSeed, curliness }, { onProgress: (stage) => stages.push(stage) });
    const parts = made.parts!;
    const roots = new Float32Array(3 * strands);
    for (let s = 0; s < strands; s++) roots.set(made.hairstyle.points.subarray(s * N_POINTS * 3, s * N_POINTS * 3 + 3), 3 * s);
    const moved = movedBy(compose(roots, parts.low, parts.high, curliness), parts.strands);
    expectLikePython(made.hairstyle, hairstyle(c.output), (s) => s < strands && moved(s));
    // The guides point for point as given.
    const given = made.hairstyle.points.subarray(strands * N_POINTS * 3);
    expect(Buffer.from(given.buffer, given.byteOffset, given.byteLength).equals(Buffer.from(guides.points.buffer))).toBe(true);
    expect(made.guides.length).toBe(strandCount(guides) * N_POINTS * 3);
    expect(stages[0]).toBe('encode');
    expect(stages.slice(-2)).toEqual(['compose', 'keep_out']);
  });

  it('recurl at a curl seed: every root and low band kept, the curls Python drew', async () => {
    const c = of('recurl');
    encoded.length = 0;
    const made = await recurl(pkg, hair, { curlSeed: c.settings.curl_seed as number, curliness: c.settings.curliness as number });
    const parts = made.parts!;
    const spectrum = decompose(hair);
    expect(maxAbsDiff(parts.low, spectrum.low)).toBe(0);
    const moved = movedBy(compose(spectrum.root, spectrum.low, parts.high, c.settings.curliness as number), parts.strands);
    expectLikePython(made.hairstyle, hairstyle(c.output), moved);
    // 100 strands: all of them as guides and as the other strands.
    expect(encoded).toEqual(['100 + 100']);
  });

  it('recurl with the curls of a style: the curls Python drew with it', async () => {
    const c = of('recurl_style');
    const made = await recurl(pkg, hair, { curlSeed: c.settings.curl_seed as number, curliness: c.settings.curliness as number,
      style: c.settings.style as string });
    const parts = made.parts!;
    const spectrum = decompose(hair);
    expect(maxAbsDiff(parts.low, spectrum.low)).toBe(0);
    const moved = movedBy(compose(spectrum.root, spectrum.low, parts.high, c.settings.curliness as number), parts.strands);
    expectLikePython(made.hairstyle, hairstyle(c.output), moved);
    // Not the curls of the hairstyle's own encoding at the same seed.
    const own = await recurl(pkg, hair, { curlSeed: c.settings.curl_seed as number, curliness: c.settings.curliness as number });
    expect(maxAbsDiff(own.hairstyle.points, made.hairstyle.points)).toBeGreaterThan(1e-4);
    await expect(recurl(pkg, hair, { curlSeed: 0, curliness: 1, style: 'mohawk' })).rejects.toThrow("Unknown style 'mohawk'");
  });

  it('recurl with its own curls: the curl band scaled, as Python', async () => {
    const c = of('recurl_own');
    const made = await recurl(pkg, hair, { curlSeed: null, curliness: c.settings.curliness as number });
    expect(made.parts).toBeNull();
    expectLikePython(made.hairstyle, hairstyle(c.output), () => false);
  });

  it('vary: a hairstyle generated from the encoding plus temperature x normals', async () => {
    const c = of('vary');
    const s = c.settings as Record<string, number>;
    const gen = await vary(pkg, hair, { temperature: s.temperature, seed: s.seed, strands: s.strands, curlSeed: s.curl_seed, curliness: s.curliness });
    const mine = fromDense(s.strands, N_POINTS, gen.strands, { rootUv: gen.denseUv });
    const moved = movedBy(compose(gen.denseRoot, gen.denseLow, gen.denseHigh, s.curliness), gen.strands);
    expectLikePython(mine, hairstyle(c.output), moved);
    expect(gen.recipe.style).toBe('prior');
  });

  it('refuses too few or too many guides, strands and settings out of range, in tress.runtime.edit\'s words', async () => {
    const few = fromCounts(guides.points.subarray(0, 3 * guides.offsets[5]), Array.from(guides.offsets.subarray(1, 6), (o, i) => o - guides.offsets[i]), {}, false);
    await expect(densify(pkg, few, 100, { seed: 0, curlSeed: 0, curliness: 1 })).rejects.toThrow(new EditError('Densifying takes 8..4096 guide curves, got 5'));
    await expect(densify(pkg, guides, 0, { seed: 0, curlSeed: 0, curliness: 1 })).rejects.toThrow(/strands must be an integer in 1\.\./);
    await expect(recurl(pkg, hair, { curlSeed: 0, curliness: 5 })).rejects.toThrow(EditError);
    await expect(vary(pkg, few, { temperature: 0.3, seed: 0, strands: 10, curlSeed: 0, curliness: 1 })).rejects.toThrow('A hairstyle of 5 strands is too few to encode (at least 8)');
  });
});

describe('the edits\' pieces', () => {
  it('decompose inverts compose: compose.json\'s spectrum back from its strands', () => {
    interface ComposeVectors { root: Encoded; low: Encoded; high: Encoded; cases: { curliness: number; strands: Encoded }[] }
    const v = readVectors<ComposeVectors>('compose.json');
    const atOne = v.cases.find((c) => c.curliness === 1);
    if (atOne === undefined) throw new Error('compose.json has no curliness 1 case');
    const n = v.root.shape[0];
    const spectrum = decompose(fromDense(n, N_POINTS, f32(atOne.strands), { rootUv: new Float32Array(2 * n) }));
    expect(spectrum.root).toEqual(f32(v.root));
    expect(maxAbsDiff(spectrum.low, f32(v.low))).toBeLessThanOrEqual(1e-6);
    expect(maxAbsDiff(spectrum.high, f32(v.high))).toBeLessThanOrEqual(1e-6);
    expect(spectrum.low.length).toBe(n * LOW_POINTS * 3);
    expect(spectrum.high.length).toBe(n * HIGH_COEFFS * 3);
  });

  it('sample strides evenly: floor(i n / k) as guides, floor((2i + 1) n / 2k) as the others', () => {
    const n = 1500;
    const spectrum = { rootUv: Float32Array.from({ length: 2 * n }, (_, i) => i), root: new Float32Array(3 * n),
      low: new Float32Array(n * LOW_POINTS * 3), high: new Float32Array(n * HIGH_COEFFS * 3) };
    const [g, o] = sample(spectrum);
    const strand = (s: { rootUv: Float32Array }, i: number): number => s.rootUv[2 * i] / 2;
    expect(g.rootUv.length).toBe(1024);
    expect([strand(g, 0), strand(g, 1), strand(g, 511)]).toEqual([0, 2, 1497]);
    expect([strand(o, 0), strand(o, 1), strand(o, 511)]).toEqual([1, 4, 1498]);
  });

  it('coveredCells marks each guide\'s cell and its 8 neighbours, clipped at the edges', () => {
    const cells = coveredCells(Float32Array.from([0.5, 0.5, 0, 0.99]), 4, 4);
    expect(Array.from(cells)).toEqual([0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]);
  });
});
