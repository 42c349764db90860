// Strand chunks side by side: a GraphRunner that runs densify and curl_curves in `lanes` workers
// of their own (strandWorker.ts, one onnxruntime-web WASM instance on one thread each) and every
// other graph on the runner it wraps. onnxruntime-web runs one graph at a time per instance, and
// its own threads gained little on small machines (web/README.md), so on WASM this is how the
// strands use several cores, as `tress generate` runs chunks in threads.
import type { StrandLaneReply, StrandLaneRequest } from './messages';
import type { Float32Tensor, GraphRunner } from './pipeline';

/** The graphs the lanes run: the per-strand ones. */
export const LANE_GRAPHS = ['densify', 'curl_curves'] as const;

export class StrandLanes implements GraphRunner {
  readonly lanes: number;
  private readonly workers: Worker[];
  private readonly pending = new Map<number, { resolve: (out: Record<string, Float32Tensor>) => void; reject: (e: Error) => void }>();
  private nextId = 0;

  /**
   * @param main runs every other graph (and all of them when a lane fails to start).
   * @param graphs the lane graphs' file bytes and manifest specs, by name.
   */
  constructor(private readonly main: GraphRunner, lanes: number,
    graphs: Record<(typeof LANE_GRAPHS)[number], { bytes: Uint8Array; file: string }>) {
    this.lanes = lanes;
    this.workers = Array.from({ length: lanes }, (_, i) => {
      const worker = new Worker(new URL('./strandWorker.ts', import.meta.url), { type: 'module', name: `tress-strands-${i}` });
      worker.addEventListener('message', (event: MessageEvent<StrandLaneReply>) => this.receive(event.data));
      worker.addEventListener('error', (event) => this.failAll(`A strand worker failed: ${event.message || 'it could not be loaded'}`));
      // Each lane gets its own copy of the graph bytes (transferred copies, not shared).
      const copies = Object.fromEntries(LANE_GRAPHS.map((name) => [name, { file: graphs[name].file, bytes: graphs[name].bytes.slice() }]));
      const request: StrandLaneRequest = { type: 'init', graphs: copies };
      worker.postMessage(request, LANE_GRAPHS.map((name) => copies[name].bytes.buffer));
      return worker;
    });
  }

  run(graph: string, feeds: Record<string, Float32Tensor>, lane = 0): Promise<Record<string, Float32Tensor>> {
    if (!(LANE_GRAPHS as readonly string[]).includes(graph)) return this.main.run(graph, feeds);
    const id = this.nextId++;
    const worker = this.workers[lane % this.lanes];
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      // Copies: the caller keeps its tensors (the guide inputs go to every chunk).
      const request: StrandLaneRequest = { type: 'run', id, graph, feeds };
      worker.postMessage(request);
    });
  }

  dispose(): void {
    for (const worker of this.workers) worker.terminate();
    this.failAll('The strand workers were stopped');
  }

  private receive(reply: StrandLaneReply): void {
    const job = this.pending.get(reply.id);
    if (job === undefined) return;
    this.pending.delete(reply.id);
    if (reply.type === 'error') job.reject(new Error(reply.message));
    else job.resolve(reply.outputs);
  }

  private failAll(message: string): void {
    for (const job of this.pending.values()) job.reject(new Error(message));
    this.pending.clear();
  }
}
