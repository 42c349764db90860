// What the page and the file worker (fileWorker.ts) say to each other.
import type { ClosestGuides } from '../io/closestGuides';
import type { Hairstyle } from '../io/hairstyle';
import type { ErrorReply } from './WorkerCalls';

/** A generated hairstyle's guides, saved after its dense strands in the formats that flag guides. */
export interface Guides {
  /** (G * pointsPerGuide * 3) */
  points: Float32Array;
  /** (G * 2) root uv */
  uv: Float32Array;
  pointsPerGuide: number;
  /** The strands' closest guides from the blend weights (Result.closest), in the saved layout. */
  closest: ClosestGuides;
}

export type FileRequest =
  /** A file's bytes to read by its name's extension. */
  | { id: number; type: 'read'; name: string; bytes: Uint8Array }
  | { id: number; type: 'write'; name: string; hairstyle: Hairstyle; guides: Guides | null };

export type FileReply =
  | { id: number; type: 'read'; hairstyle: Hairstyle }
  /** A save on its way: the share written (0..1); the request's answer is still to come. */
  | { id: number; type: 'progress'; fraction: number }
  | { id: number; type: 'written'; bytes: Uint8Array }
  | ErrorReply;
