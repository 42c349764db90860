// The page's side of the alignment worker (alignWorker.ts): one promise a request.
import type { Alignment } from '../hair/align';
import type { Hairstyle } from '../io/hairstyle';
import type { AlignReply, AlignRequest } from './alignMessages';

interface Pending {
  resolve: (alignment: Alignment | null) => void;
  reject: (error: Error) => void;
}

export class AlignClient {
  private readonly worker: Worker;
  private next = 0;
  private readonly pending = new Map<number, Pending>();

  constructor() {
    this.worker = new Worker(new URL('./alignWorker.ts', import.meta.url), { type: 'module', name: 'tress-align' });
    this.worker.addEventListener('message', (event: MessageEvent<AlignReply>) => this.receive(event.data));
    this.worker.addEventListener('error', (event) => {
      const error = new Error(`The alignment worker failed: ${event.message || 'it could not be loaded'}`);
      for (const { reject } of this.pending.values()) reject(error);
      this.pending.clear();
    });
  }

  /** The hairstyle fitted and conformed to the canonical head, or null when its roots are on it already. */
  align(hairstyle: Hairstyle): Promise<Alignment | null> {
    const request: AlignRequest = { id: ++this.next, hairstyle };
    return new Promise((resolve, reject) => {
      this.pending.set(request.id, { resolve, reject });
      this.worker.postMessage(request);
    });
  }

  dispose(): void {
    this.worker.terminate();
    this.pending.clear();
  }

  private receive(reply: AlignReply): void {
    const waiting = this.pending.get(reply.id);
    if (waiting === undefined) return;
    this.pending.delete(reply.id);
    if (reply.type === 'error') waiting.reject(new Error(reply.message));
    else waiting.resolve(reply.type === 'fitted' ? reply.alignment : null);
  }
}
