// The generation worker: owns onnxruntime-web (through ortRunner.ts, the only module that
// imports it), downloads the model package, and runs the recipes and edits the page sends, one
// at a time, answering only the newest (messages.ts).
import { compose, N_POINTS } from '../hair/compose';
import type { CurlBands } from '../hair/curlBands';
import { sameHairstyle } from '../hair/recipe';
import { HeadGrid } from '../hair/headGrid';
import { StylePrior } from '../hair/styles';
import { UVTable } from '../hair/uvtable';
import { fromDense } from '../io/hairstyle';
import { CHUNK, MAX_THREADS } from '../settings';
import { densify, type Edited as EditedHair, guideCurves, recurl, vary } from './edit';
import type { Backend, BackendChoice, Edited, EditRequest, InitRequest, Result, WorkerReply, WorkerRequest } from './messages';
import { loadOrt, type Ort, OrtRunner } from './ortRunner';
import { declaredSize, download, fetchOk, verify } from './packageFiles';
import { LANE_GRAPHS, StrandLanes } from './StrandLanes';
import {
  GENERATION_GRAPHS, generate, generationClosest, modelNotice, nearestGuideCopy, parseManifest, recompose, recurlGeneration, type GenerateOptions, type Generation, type GraphRunner, type Manifest,
} from './pipeline';

interface Package {
  manifest: Manifest;
  uv: UVTable;
  head: HeadGrid;
  styles: StylePrior | null;
  runner: GraphRunner;
}

/** Thrown from a generation's progress callback once a newer request has arrived. */
class Superseded extends Error {}

let pkg: Package | null = null;
/** Why init failed, repeated to every request after it (the page shows the latest error only). */
let initFailure: string | null = null;
let newest = 0; // id of the newest generate / recompose request received
// Every request waits for the one before (and for init): the models run one job at a time anyway,
// and a recompose must see the hairstyle of the generate sent before it.
let queue: Promise<void> = Promise.resolve();
// The last finished hairstyle, for the next request's shortcuts (produce). Its strands went to the
// page (transferred, so detached here); recompose rebuilds strands from the parts it keeps.
let current: Generation | null = null;
// The bands whose curls the page was last sent (CurlsReply): another curliness needs none.
let curlsSent: CurlBands | null = null;

// onnxruntime-web starts its WASM threads as module workers on the script that holds it, which is
// this one; they are named em-pthread and must not answer the page's requests.
if (!self.name.startsWith('em-pthread')) {
  self.addEventListener('message', (event: MessageEvent<WorkerRequest>) => {
    const request = event.data;
    if (request.type === 'init') {
      queue = queue.then(() => init(request)).catch((error: unknown) => {
        initFailure = describe(error);
        reply({ type: 'error', id: null, message: initFailure });
      });
      return;
    }
    newest = Math.max(newest, request.id);
    queue = queue.then(() => serve(request));
  });
}

function reply(message: WorkerReply, transfer: Transferable[] = []): void {
  self.postMessage(message, { transfer });
}

function describe(error: unknown): string {
  return error instanceof Error ? error.message : String(error);
}

// ---------------------------------------------------------------------- init
async function init(request: InitRequest): Promise<void> {
  if (pkg !== null) throw new Error('The generation worker is already initialised');
  // Threads need SharedArrayBuffer, which only a cross-origin isolated page has.
  // One core is left to the page and the browser's GPU process: on a 2-core machine a second
  // WASM thread made generation slower, not faster (web/README.md has the figures).
  const threads = !self.crossOriginIsolated ? 1
    : request.engine.threads ?? Math.max(1, Math.min((navigator.hardwareConcurrency || 1) - 1, MAX_THREADS));
  // onnxruntime-web's WASM (15 MB) is fetched and compiled while the models download: the two
  // took about as long each, one after the other.
  const builds = new Map<Backend, Promise<Ort>>();
  const ortFor = (chosen: Backend): Promise<Ort> => {
    let build = builds.get(chosen);
    if (build === undefined) {
      build = loadOrt(chosen).then((ort) => {
        ort.env.wasm.numThreads = threads;
        return ort;
      });
      builds.set(chosen, build);
    }
    return build;
  };
  const picked = pickBackend(request.engine.backend);
  void picked.then(({ backend }) => ortFor(backend)).catch(() => {}); // its failure is met where it is awaited
  const manifest = parseManifest(await (await fetchOk(new URL('manifest.json', request.models))).json());
  const files = [manifest.uv_map.file, manifest.head_grid.file, ...GENERATION_GRAPHS.map((graph) => manifest.graphs[graph].file)];
  if (manifest.styles !== undefined) files.push(manifest.styles.file);
  const total = files.reduce((sum, file) => sum + declaredSize(manifest, file), 0);
  let loaded = 0;
  reply({ type: 'download', loaded, total });
  // Each file is used as soon as it is in (checked), not once all are: the strand lanes start on
  // their two small graphs while guide_field is still coming.
  const bytes = new Map<string, Promise<Uint8Array>>(files.map((file) => [file, download(new URL(file, request.models), (chunk) => {
    loaded += chunk;
    reply({ type: 'download', loaded, total });
  }).then(async (got) => {
    await verify(manifest, file, got);
    return got;
  })]));
  for (const pending of bytes.values()) pending.catch(() => {}); // reported where awaited
  // The other graphs (the guide encoder, for the edits) come on their first run, so start-up
  // downloads what generation needs alone.
  const load = (file: string): Promise<Uint8Array> => {
    let known = bytes.get(file);
    if (known === undefined) {
      if (!Object.values(manifest.graphs).some((graph) => graph.file === file)) throw new Error(`${file} is not a graph of the model package`);
      const size = declaredSize(manifest, file);
      let got = 0;
      known = download(new URL(file, request.models), (chunk) => {
        got += chunk;
        reply({ type: 'download', loaded: got, total: size });
      }).then(async (fetched) => {
        await verify(manifest, file, fetched);
        return fetched;
      });
      // A failed download is tried again on the next run that needs it.
      known.catch(() => bytes.delete(file));
      bytes.set(file, known);
    }
    return known;
  };
  let { backend, adapter, fallback } = await picked;
  const [uvBytes, headBytes] = await Promise.all([load(manifest.uv_map.file), load(manifest.head_grid.file)]);
  const uv = new UVTable(uvBytes, manifest.uv_map.size);
  const head = new HeadGrid(headBytes, manifest.head_grid);
  const { latent, curl_latent: curlLatent } = manifest.model;
  const styles = manifest.styles === undefined ? null
    : new StylePrior(await load(manifest.styles.file), manifest.styles, latent, curlLatent);

  const runnerFor = async (chosen: Backend): Promise<OrtRunner> => new OrtRunner(await ortFor(chosen), manifest.graphs, load, [chosen]);
  let runner = await runnerFor(backend);
  try {
    // WebGPU runs a graph before it is trusted; WASM only makes the first session.
    await (backend === 'webgpu' ? warmUp(runner, manifest) : runner.prepare('guide_field'));
  } catch (error) {
    // An adapter that cannot run the graphs (a driver or browser short of a kernel they need): WASM can.
    if (backend !== 'webgpu') throw error;
    await runner.release();
    if (request.engine.backend === 'webgpu') fallback = `WebGPU could not start here (${describe(error)})`;
    backend = 'wasm';
    adapter = '';
    runner = await runnerFor(backend);
    await runner.prepare('guide_field');
  }
  // The lanes start once guide_field's session is made: on two cores, starting them beside it
  // made it longer, and it comes first. They start, and make their sessions, while the guides are
  // generated.
  const strandRunner: GraphRunner = backend !== 'wasm' ? runner : await startLanes(manifest, load, runner);
  pkg = { manifest, uv, head, styles, runner: strandRunner };
  reply({ type: 'ready', backend, adapter, threads, lanes: strandRunner.lanes ?? 1, modelId: manifest.model_id,
    styles: styles === null ? [] : [...styles.names],
    fallback: fallback === '' ? '' : `${fallback}: running on WASM instead` });
}

/**
 * On WASM, densify and curl_curves run in strand lanes, one a core (up to MAX_THREADS): on the
 * 2-core machine this took 10,000 strands from 2.1 s to 1.1 s and 100,000 from 20.6 s to 9.4 s
 * (headless chromium, web/README.md). Each lane makes its sessions as it starts, not on its first
 * chunk. `main` runs the other graphs; it alone where there is one core.
 */
async function startLanes(manifest: Manifest, load: (file: string) => Promise<Uint8Array>, main: GraphRunner): Promise<GraphRunner> {
  const count = Math.min(navigator.hardwareConcurrency || 1, MAX_THREADS);
  if (count < 2) return main;
  const graph = async (name: (typeof LANE_GRAPHS)[number]) => {
    const file = manifest.graphs[name].file;
    return { file, bytes: await load(file) };
  };
  const [densifyGraph, curlGraph] = await Promise.all([graph('densify'), graph('curl_curves')]);
  return new StrandLanes(main, count, { densify: densifyGraph, curl_curves: curlGraph });
}

/** What the worker needs of a WebGPU adapter; WebGPU's types are not in TypeScript's DOM library. */
interface Adapter {
  info?: { isFallbackAdapter?: boolean; vendor?: string; architecture?: string };
}

/**
 * The backend to run on. `fallback` says why WebGPU, asked for by name, is not it ('' when it is,
 * or when 'auto' chose WASM: that is no surprise to tell the user of).
 */
async function pickBackend(choice: BackendChoice): Promise<{ backend: Backend; adapter: string; fallback: string }> {
  const wasm = (fallback = '') => ({ backend: 'wasm' as const, adapter: '', fallback: choice === 'webgpu' ? fallback : '' });
  if (choice === 'wasm') return wasm();
  const gpu = (navigator as { gpu?: { requestAdapter(): Promise<Adapter | null> } }).gpu;
  if (gpu === undefined) return wasm('WebGPU could not start here (this browser has no WebGPU)');
  let adapter: Adapter | null;
  try {
    adapter = await gpu.requestAdapter();
  } catch {
    adapter = null;
  }
  if (adapter === null) return wasm('WebGPU could not start here (no adapter)');
  // A fallback adapter is the CPU standing in for a GPU (SwiftShader): measured here about 100
  // times slower than WASM on the same cores, so 'auto' leaves it alone.
  if (choice === 'auto' && adapter.info?.isFallbackAdapter === true) return wasm();
  const { vendor = '', architecture = '' } = adapter.info ?? {};
  return { backend: 'webgpu', adapter: `${vendor} ${architecture}`.trim(), fallback: '' };
}

/** Makes guide_field's session (the first every generation needs) on a zero latent. */
async function warmUp(runner: OrtRunner, manifest: Manifest): Promise<void> {
  const size = manifest.model.latent;
  await runner.run('guide_field', { z: { data: new Float32Array(size), dims: [1, size] } });
}

// ---------------------------------------------------------------------- requests
async function serve(request: Exclude<WorkerRequest, InitRequest>): Promise<void> {
  if (request.id !== newest) return;
  try {
    if (pkg === null) throw new Error(`The models did not load: ${initFailure ?? 'the page never asked for them'}`);
    if (request.type === 'edit') {
      const made = await edit(pkg, request);
      if (request.id === newest) sendEdited(request, made);
      return;
    }
    const gen = await produce(pkg, request);
    current = gen;
    if (request.id !== newest) return;
    send(request.id, gen, request.copy);
    if (gen.dense.bands !== curlsSent) {
      curlsSent = gen.dense.bands;
      // A copy: the bands stay here for the next curliness.
      const curl = gen.dense.bands.curl.slice();
      reply({ type: 'curls', recipe: gen.recipe, curl }, [curl.buffer]);
    }
  } catch (error) {
    if (error instanceof Superseded || request.id !== newest) return;
    reply({ type: 'error', id: request.id, message: describe(error) });
  }
}

/**
 * The request's hairstyle, from as little work as the last one allows: another curliness only
 * composes the last one's bands anew, another curl seed runs the curl graphs alone; anything else
 * generates. Each gives what a full generation of the recipe gives (tests/web/generate.test.ts).
 */
async function produce(p: Package, request: Exclude<WorkerRequest, InitRequest | EditRequest>): Promise<Generation> {
  const { recipe } = request;
  if (current !== null && sameHairstyle(current.recipe, recipe)) {
    if (current.recipe.curl_seed === recipe.curl_seed) {
      return { ...recompose(current, recipe.curliness, p.head), notice: modelNotice(recipe, p.manifest) };
    }
    return recurlGeneration(p.runner, p.manifest, p.head, p.styles, current, recipe, progress(request.id));
  }
  return generate(p.runner, p.manifest, p.uv, p.head, p.styles, recipe, progress(request.id));
}

/**
 * Stage progress for request `id`, which stops the work once a newer request has arrived, and
 * its guides and first strands for the page to show while the rest are made.
 */
function progress(id: number): Required<Pick<GenerateOptions, 'onProgress' | 'onGuides' | 'onStrands'>> {
  let previews = 0;
  return {
    onProgress: (stage, fraction) => {
      if (id !== newest) throw new Superseded();
      reply({ type: 'stage', id, stage, fraction });
    },
    onGuides: (guideRoot, guideLow) => {
      const guides = compose(guideRoot, guideLow, null, 0);
      reply({ type: 'guides', id, guides }, [guides.buffer]);
    },
    onStrands: (start, chunk, total) => {
      // The first chunks only, one a lane, and only where more are to come after them (a round
      // of chunks that is the whole hairstyle comes with it): on two cores with a software
      // renderer each preview's mesh work and frame come out of the generation's time
      // (web/README.md measures it).
      const lanes = pkg?.runner.lanes ?? 1;
      if (total <= lanes * CHUNK || previews++ >= lanes) return;
      // A copy: the whole hairstyle goes at the end, transferred.
      const strands = chunk.slice();
      reply({ type: 'strands', id, start, strands }, [strands.buffer]);
    },
  };
}

async function edit(p: Package, request: EditRequest): Promise<EditedHair> {
  const { edit: e, hairstyle } = request;
  const options = progress(request.id);
  if (e.op === 'densify') return densify(p, guideCurves(hairstyle), e.strands, e, options);
  if (e.op === 'recurl') return recurl(p, hairstyle, e, options);
  // A variation is a generation: its dense strands are saved, its guides drawn.
  const gen = await vary(p, hairstyle, e, options);
  const n = gen.recipe.strands;
  return { hairstyle: fromDense(n, N_POINTS, gen.strands, { rootUv: gen.denseUv }), dense: n,
    guides: compose(gen.guideRoot, gen.guideLow, null, 0), parts: null, timings: gen.timings };
}

function sendEdited(request: EditRequest, made: EditedHair): void {
  const { hairstyle, dense, guides, timings } = made;
  const message: Edited = { type: 'edited', id: request.id, op: request.edit.op, hairstyle, dense, guides, timings };
  const buffers = [hairstyle.points, hairstyle.offsets, hairstyle.rootUv, hairstyle.guide, guides].map((a) => a?.buffer);
  // The guides as given may share the request's buffers with the saved hairstyle: each buffer once.
  reply(message, [...new Set(buffers.filter((b): b is ArrayBuffer => b instanceof ArrayBuffer))]);
}

function send(id: number, gen: Generation, withCopy: boolean): void {
  const timings = { ...gen.timings };
  let copy: Float32Array | null = null;
  if (withCopy) {
    const start = performance.now();
    copy = nearestGuideCopy(gen);
    timings.copy = performance.now() - start;
    timings.total += timings.copy;
  }
  const guides = compose(gen.guideRoot, gen.guideLow, null, 0);
  const closest = generationClosest(gen);
  // The uv are copied, not transferred: recompose and the copy baseline still need them.
  const message: Result = {
    type: 'result', id, recipe: gen.recipe, strands: gen.strands, rootUv: gen.denseUv.slice(), guides,
    guideUv: gen.guideUv.slice(), closest, copy, timings, notice: gen.notice,
  };
  const transfer: Transferable[] = [gen.strands.buffer, message.rootUv.buffer, guides.buffer, message.guideUv.buffer,
    closest.strand.buffer, closest.guides.buffer, closest.weights.buffer];
  if (copy !== null) transfer.push(copy.buffer);
  reply(message, transfer);
}
