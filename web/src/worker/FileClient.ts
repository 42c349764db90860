// The page's side of the file worker (fileWorker.ts): reading and writing hairstyle files off the
// page's thread.
import type { Hairstyle } from '../io/hairstyle';
import type { FileReply, FileRequest, Guides } from './fileMessages';
import { WorkerCalls } from './WorkerCalls';

export class FileClient {
  private readonly calls = new WorkerCalls<FileRequest, FileReply>(
    () => new Worker(new URL('./fileWorker.ts', import.meta.url), { type: 'module', name: 'tress-files' }),
    'The file worker');

  /** The validated hairstyle in a file's bytes (which go to the worker: `bytes` is left empty).
   * Rejects with a message that names the file. */
  async read(name: string, bytes: Uint8Array): Promise<Hairstyle> {
    const reply = await this.calls.call({ type: 'read', name, bytes }, [bytes.buffer]);
    if (reply.type !== 'read') throw new Error(`The file worker answered ${reply.type} to a read`);
    return reply.hairstyle;
  }

  /** The bytes of `name`'s format for the hairstyle (copied to the worker, so it stays as it is),
   * its guides after it when given; `progress` hears the share written as it goes. */
  async write(name: string, hairstyle: Hairstyle, guides: Guides | null,
    progress?: (fraction: number) => void): Promise<Uint8Array> {
    const reply = await this.calls.call({ type: 'write', name, hairstyle, guides }, [], progress);
    if (reply.type !== 'written') throw new Error(`The file worker answered ${reply.type} to a write`);
    return reply.bytes;
  }

  dispose(): void {
    this.calls.dispose();
  }
}
