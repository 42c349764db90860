// The page's side of the alignment worker (alignWorker.ts).
import type { Alignment } from '../hair/align';
import type { Hairstyle } from '../io/hairstyle';
import type { AlignReply, AlignRequest } from './alignMessages';
import { WorkerCalls } from './WorkerCalls';

export class AlignClient {
  private readonly calls = new WorkerCalls<AlignRequest, AlignReply>(
    () => new Worker(new URL('./alignWorker.ts', import.meta.url), { type: 'module', name: 'tress-align' }),
    'The alignment worker');

  /** The hairstyle fitted and conformed to the canonical head, or null when its roots are on it already. */
  async align(hairstyle: Hairstyle): Promise<Alignment | null> {
    const reply = await this.calls.call({ hairstyle });
    return reply.type === 'fitted' ? reply.alignment : null;
  }

  dispose(): void {
    this.calls.dispose();
  }
}
