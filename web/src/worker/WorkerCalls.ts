// The page's side of a worker that answers each request with one reply of the same id (the
// alignment and file workers): one promise a request. A reply of type 'error' rejects it; replies
// of type 'progress' before the answer go to the request's progress callback. The
// worker starts with the first request; if it fails (a script that cannot load, a file that
// exhausts its memory) every request waiting on it is rejected and the next one starts a new worker.

interface Pending<Reply> {
  resolve: (reply: Reply) => void;
  reject: (error: Error) => void;
  progress?: (fraction: number) => void;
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
  private worker: Worker | null = null;
  private next = 0;
  private readonly pending = new Map<number, Pending<Reply>>();

  /**
   * @param make starts the worker: bundlers find a worker's script only in `new Worker(new URL(...))`
   *   written where it is made.
   * @param what names the worker in the error when it fails ('The alignment worker').
   */
  constructor(private readonly make: () => Worker, private readonly what: string) {}

  /** Sends the request (its `transfer` buffers moved, not copied) and resolves to the reply;
   * `progress` hears the worker's progress replies until then. */
  call(request: Unnumbered<Request>, transfer: Transferable[] = [],
    progress?: (fraction: number) => void): Promise<Reply> {
    const id = ++this.next;
    const worker = this.worker ?? this.start();
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, progress });
      worker.postMessage({ ...request, id }, { transfer });
    });
  }

  dispose(): void {
    this.worker?.terminate();
    this.worker = null;
    this.pending.clear();
  }

  private start(): Worker {
    const worker = this.make();
    worker.addEventListener('message', (event: MessageEvent<Reply | ErrorReply>) => this.receive(event.data));
    worker.addEventListener('error', (event) => {
      const error = new Error(`${this.what} failed: ${event.message || 'it could not be loaded, or it stopped'}`);
      for (const { reject } of this.pending.values()) reject(error);
      this.pending.clear();
      worker.terminate();
      if (this.worker === worker) this.worker = null;
    });
    this.worker = worker;
    return worker;
  }

  private receive(reply: Reply | ErrorReply): void {
    const waiting = this.pending.get(reply.id);
    if (waiting === undefined) return;
    if (reply.type === 'progress' && 'fraction' in reply) {
      waiting.progress?.(reply.fraction as number);
      return;
    }
    this.pending.delete(reply.id);
    if (reply.type === 'error' && 'message' in reply) waiting.reject(new Error(reply.message));
    else waiting.resolve(reply as Reply);
  }
}
