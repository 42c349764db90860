// What the page and the alignment worker (alignWorker.ts) say to each other.
import type { Alignment } from '../hair/align';
import type { Hairstyle } from '../io/hairstyle';

export interface AlignRequest {
  id: number;
  hairstyle: Hairstyle;
}

export type AlignReply =
  /** Its roots are on the canonical scalp already: drawn as it is. */
  | { id: number; type: 'in frame' }
  | { id: number; type: 'fitted'; alignment: Alignment }
  | { id: number; type: 'error'; message: string };
