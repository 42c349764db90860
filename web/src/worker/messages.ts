// What the page and the generation worker (worker.ts) say to each other. Requests carry an id
// that grows with every request the page sends: the worker answers only the newest one, so a
// slider dragged through ten values draws the last value, not ten hairstyles in turn.
import type { Recipe } from '../hair/recipe';
import type { ClosestGuides } from '../io/closestGuides';
import type { Hairstyle } from '../io/hairstyle';
import type { Float32Tensor } from './pipeline';

export type Backend = 'webgpu' | 'wasm';
/** 'auto' takes WebGPU when the browser gives an adapter, else WASM. */
export type BackendChoice = Backend | 'auto';

/** What the page asks of onnxruntime-web: a backend, and WASM threads (null: from the cores). */
export interface EngineChoice {
  backend: BackendChoice;
  threads: number | null;
}

// ---------------------------------------------------------------------- page -> worker
export interface InitRequest {
  type: 'init';
  /** Absolute URL of the model package folder (holding manifest.json), ending in '/'. */
  models: string;
  engine: EngineChoice;
}

/** Runs the whole generation path for the recipe. */
export interface GenerateRequest {
  type: 'generate';
  id: number;
  recipe: Recipe;
  /** Also send the nearest-guide copy baseline's strands. */
  copy: boolean;
}

/**
 * The same hairstyle at the recipe's curliness (a slider on its way: the page coalesces these).
 * The worker does as little as its last hairstyle allows, for this and for a generate: another
 * curliness composes its bands anew, another curl seed runs the curl graphs alone (worker.ts).
 */
export interface RecomposeRequest {
  type: 'recompose';
  id: number;
  recipe: Recipe;
  copy: boolean;
}

/** An edit of a hairstyle someone brought (edit.ts, docs/edit.md), with its settings. */
export type Edit =
  | { op: 'densify'; strands: number; seed: number; curlSeed: number; curliness: number }
  | { op: 'recurl'; curlSeed: number | null; curliness: number; style: string }
  | { op: 'vary'; temperature: number; seed: number; strands: number | null; curlSeed: number; curliness: number };

/** Runs `edit` on `hairstyle` (fitted to the head; for densify, its guide curves). */
export interface EditRequest {
  type: 'edit';
  id: number;
  edit: Edit;
  hairstyle: Hairstyle;
}

export type WorkerRequest = InitRequest | GenerateRequest | RecomposeRequest | EditRequest;

// ---------------------------------------------------------------------- worker -> page
/** Model package download: bytes so far of the total the manifest declares. */
export interface DownloadProgress {
  type: 'download';
  loaded: number;
  total: number;
}

export interface Ready {
  type: 'ready';
  backend: Backend;
  /** The WebGPU adapter's vendor and architecture as the browser gives them ('' for WASM). */
  adapter: string;
  /** WASM threads (also used by WebGPU for the operators it leaves on the CPU). */
  threads: number;
  /** Strand lanes (StrandLanes.ts) running densify and curl_curves side by side; 1 without. */
  lanes: number;
  modelId: string;
  /** The style prior's style names, in the manifest's order ([] for a package without one). */
  styles: string[];
  /** Why WebGPU, asked for by name, did not start and WASM runs instead ('' when it did, or was not asked for). */
  fallback: string;
}

/** A stage of request `id` is `fraction` done (a key of Generation.timings). */
export interface StageProgress {
  type: 'stage';
  id: number;
  stage: string;
  fraction: number;
}

/** The guides of request `id`'s hairstyle, ahead of its strands (G * N_POINTS * 3, as Result.guides). */
export interface GuidesPreview {
  type: 'guides';
  id: number;
  guides: Float32Array;
}

/** Request `id`'s strands from `start` on (N_POINTS * 3 values each), final, ahead of the whole hairstyle. */
export interface StrandsPreview {
  type: 'strands';
  id: number;
  start: number;
  strands: Float32Array;
}

/** A hairstyle; its arrays arrive as transferred buffers. */
export interface Result {
  type: 'result';
  id: number;
  /** The recipe as run, with the package's model_id. */
  recipe: Recipe;
  /** N * N_POINTS * 3 metres, strand-major, root first. */
  strands: Float32Array;
  /** N * 2 root uv. */
  rootUv: Float32Array;
  /** G * N_POINTS * 3: the guides' low-pass curves composed at their roots. */
  guides: Float32Array;
  /** G * 2 the guides' root uv. */
  guideUv: Float32Array;
  /** Each strand's three guides of largest blend weight (fromBlend), as indices of the strands
   * followed by the guides (withGuides' layout): a saved .usda's closest guides. */
  closest: ClosestGuides;
  /** N * N_POINTS * 3 nearest-guide copy strands, when the request asked for them. */
  copy: Float32Array | null;
  /** Stage times (ms) of this request alone, with its total. */
  timings: Record<string, number>;
  /** What to tell the user besides (a recipe made with other models): '' for nothing. */
  notice: string;
}

/**
 * The curl band of the hairstyle a Result just brought (CurlBands.curl: N * N_POINTS * 3 offsets
 * at curliness 1, float32, transferred): sent after it whenever its curls are new (not for another
 * curliness), so the page can move the strands on screen to another curliness at once while the
 * worker composes them (HairMesh.setCurls).
 */
export interface CurlsReply {
  type: 'curls';
  /** The Result's recipe: the page matches the curls to the hairstyle on screen by it. */
  recipe: Recipe;
  curl: Float32Array;
}

/** An edit's hairstyle; its arrays arrive as transferred buffers. */
export interface Edited {
  type: 'edited';
  id: number;
  op: Edit['op'];
  /** What to save: the dense strands first, then (densify) the guides as given, flagged. */
  hairstyle: Hairstyle;
  /** How many of its strands are dense ones, drawn as hair; the rest are the guides. */
  dense: number;
  /** G * N_POINTS * 3: the guides' curves to draw (densify's given ones, vary's generated ones; else none). */
  guides: Float32Array;
  timings: Record<string, number>;
}

export interface Failure {
  type: 'error';
  /** The request that failed; null for initialisation. */
  id: number | null;
  message: string;
}

export type WorkerReply = DownloadProgress | Ready | StageProgress | GuidesPreview | StrandsPreview | Result | CurlsReply | Edited | Failure;

// ---------------------------------------------------------------------- worker <-> strand lanes
/** What the generation worker says to a strand lane (strandWorker.ts). */
export type StrandLaneRequest =
  | { type: 'init'; graphs: Record<string, { file: string; bytes: Uint8Array }> }
  | { type: 'run'; id: number; graph: string; feeds: Record<string, Float32Tensor> };

/** 'failed': the lane could not start (onnxruntime-web or a session), and takes no chunks. */
export type StrandLaneReply =
  | { type: 'result'; id: number; outputs: Record<string, Float32Tensor> }
  | { type: 'error'; id: number; message: string }
  | { type: 'failed'; message: string };
