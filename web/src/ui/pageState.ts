// What the page is doing, for people (the stats line) and for scripts: `document.body.dataset.state`
// and `window.__tress`, which the end-to-end tests wait on.
import type { Recipe } from '../hair/recipe';
import type { CameraState, FrameState } from '../render/Viewer';
import type { SentCounts } from '../worker/GenerationClient';

/** loading the models, generating, drawing a hairstyle (generated or opened), ready, or failed. */
export type PageState = 'loading' | 'generating' | 'drawing' | 'ready' | 'error';

export interface PageStatus {
  state: PageState;
  /** Strands and points of the hairstyle on screen (0 before the first). */
  strands: number;
  points: number;
  /** 'webgpu' or 'wasm' once the models are loaded, else ''. */
  backend: string;
  /** The recipe on screen; null for a hairstyle opened from a file. */
  recipe: Recipe | null;
  timings: Record<string, number>;
  /** Where the camera is and looks, kept up to date as it moves (null before the viewer starts). */
  camera: CameraState | null;
  /** performance.now() (ms since navigation) when the head mesh was first drawn; null before. */
  headDrawn: number | null;
  /**
   * performance.now() when the guides of the hairstyle being generated were on screen, ahead of
   * its strands (null: not yet, since the last request).
   */
  guidesShown: number | null;
  /** Strands of the hairstyle being generated put on screen ahead of it, chunk by chunk (0 since the last request). */
  strandsShown: number;
  /** performance.now() when the answer to the last request was first on screen (a frame done on the GPU); null before. */
  shownAt: number | null;
  /**
   * Curliness moves put on screen at once from the mesh's curls, ahead of the worker's strands
   * (App.previewCurliness), since the page started.
   */
  curlPreviews: number;
  /** What the last frame drew (null before the first). */
  frame: FrameState | null;
  /** Requests sent to the generation worker so far, by kind. */
  sent: SentCounts;
}

declare global {
  interface Window {
    __tress: PageStatus;
    /**
     * For the benchmark (tests/e2e/bench.mjs) only: draws `frames` frames of what is on screen
     * back to back, each waited for, and returns the mean milliseconds per frame. The viewer
     * sets it; the page itself never calls it.
     */
    __tressFrameTime?: (frames: number) => number;
  }
}

const status: PageStatus = { state: 'loading', strands: 0, points: 0, backend: '', recipe: null, timings: {}, camera: null,
  headDrawn: null, guidesShown: null, strandsShown: 0, shownAt: null, curlPreviews: 0, frame: null, sent: { generate: 0, recompose: 0, edit: 0 } };
window.__tress = status;

export function publish(update: Partial<PageStatus>): void {
  Object.assign(status, update);
  document.body.dataset.state = status.state;
}
