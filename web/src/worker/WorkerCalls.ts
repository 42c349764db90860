// The page's side of a worker that answers each request with one reply of the same id (the
// alignment and file workers): one promise a request. A reply of type 'error' rejects it, and so
// does the worker failing to load or run.

interface Pending<Reply> {
  resolve: (reply: Reply) => void;
  reject: (error: Error) => void;
}

/** What every such worker may answer instead of its result. */
export interface ErrorReply {
  id: number;
  type: 'error';
  message: string;
}

/** A request as the caller gives it: the id is WorkerCalls'. */
export type Unnumbered<T> = T extends unknown ? Omit<T, 'id'> : never;

export class WorkerCalls<Request extends { id: number }, Reply extends { id: number; type: string }> {
  private next = 0;
  private readonly pending = new Map<number, Pending<Reply>>();

  /**
   * @param worker made by the caller: bundlers find a worker's script only in `new Worker(new URL(...))`.
   * @param what names the worker in the error when it fails ('The alignment worker').
   */
  constructor(private readonly worker: Worker, what: string) {
    worker.addEventListener('message', (event: MessageEvent<Reply | ErrorReply>) => this.receive(event.data));
    worker.addEventListener('error', (event) => {
      const error = new Error(`${what} failed: ${event.message || 'it could not be loaded'}`);
      for (const { reject } of this.pending.values()) reject(error);
      this.pending.clear();
    });
  }

  /** Sends the request (its `transfer` buffers moved, not copied) and resolves to the reply. */
  call(request: Unnumbered<Request>, transfer: Transferable[] = []): Promise<Reply> {
    const id = ++this.next;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      this.worker.postMessage({ ...request, id }, { transfer });
    });
  }

  dispose(): void {
    this.worker.terminate();
    this.pending.clear();
  }

  private receive(reply: Reply | ErrorReply): void {
    const waiting = this.pending.get(reply.id);
    if (waiting === undefined) return;
    this.pending.delete(reply.id);
    if (reply.type === 'error' && 'message' in reply) waiting.reject(new Error(reply.message));
    else waiting.resolve(reply as Reply);
  }
}
