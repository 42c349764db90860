// Strand chunks side by side: a GraphRunner that runs densify and curl_curves in `lanes` workers
// of their own (strandWorker.ts, one onnxruntime-web WASM instance on one thread each) and every
// other graph on the runner it wraps. onnxruntime-web runs one graph at a time per instance, and
// its own threads gained little on small machines (web/README.md), so on WASM this is how the
// strands use several cores, as `tress generate` runs chunks in threads.
//
// A lane that cannot start (its script, onnxruntime-web or a session fails) or that dies later is
// closed, and its chunks, waiting or sent later, go to the next live lane, or to the wrapped
// runner when none is left: the hair is the same whichever instance runs a chunk, so a failed
// lane costs speed, never a hairstyle.
import type { StrandLaneReply, StrandLaneRequest } from './messages';
import type { Float32Tensor, GraphRunner } from './pipeline';

/** The graphs the lanes run: the per-strand ones. */
export const LANE_GRAPHS = ['densify', 'curl_curves'] as const;

type Outputs = Record<string, Float32Tensor>;

interface Job {
  graph: string;
  feeds: Outputs;
  resolve: (out: Outputs) => void;
  reject: (e: Error) => void;
}

interface Lane {
  worker: Worker;
  live: boolean;
  jobs: Map<number, Job>;
}

export class StrandLanes implements GraphRunner {
  readonly lanes: number;
  /** Why each closed lane closed, in order. */
  readonly closed: string[] = [];
  private readonly all: Lane[];
  private nextId = 0;

  /**
   * @param main runs every other graph, and the lane graphs of lanes that failed.
   * @param graphs the lane graphs' file bytes and manifest specs, by name.
   * @param make starts lane `i`'s worker: bundlers find a worker's script only in
   *   `new Worker(new URL(...))` written where it is made; tests pass stand-ins.
   */
  constructor(private readonly main: GraphRunner, lanes: number,
    graphs: Record<(typeof LANE_GRAPHS)[number], { bytes: Uint8Array; file: string }>,
    make: (i: number) => Worker = startLaneWorker) {
    this.lanes = lanes;
    this.all = Array.from({ length: lanes }, (_, i) => {
      const lane: Lane = { worker: make(i), live: true, jobs: new Map() };
      lane.worker.addEventListener('message', (event: MessageEvent<StrandLaneReply>) => this.receive(lane, event.data));
      lane.worker.addEventListener('error', (event) => this.close(lane, `lane ${i} failed: ${(event as ErrorEvent).message || 'its script could not be loaded'}`));
      // Each lane gets its own copy of the graph bytes (transferred copies, not shared).
      const copies = Object.fromEntries(LANE_GRAPHS.map((name) => [name, { file: graphs[name].file, bytes: graphs[name].bytes.slice() }]));
      const request: StrandLaneRequest = { type: 'init', graphs: copies };
      lane.worker.postMessage(request, LANE_GRAPHS.map((name) => copies[name].bytes.buffer));
      return lane;
    });
  }

  run(graph: string, feeds: Outputs, lane = 0): Promise<Outputs> {
    if (!(LANE_GRAPHS as readonly string[]).includes(graph)) return this.main.run(graph, feeds);
    return new Promise((resolve, reject) => this.send({ graph, feeds, resolve, reject }, lane));
  }

  dispose(): void {
    for (const lane of this.all) {
      lane.live = false;
      lane.worker.terminate();
      for (const job of lane.jobs.values()) job.reject(new Error('The strand workers were stopped'));
      lane.jobs.clear();
    }
  }

  /** To lane `index`, or the next live one after it, or the main runner when none is live. */
  private send(job: Job, index: number): void {
    const n = this.all.length;
    const lane = Array.from({ length: n }, (_, k) => this.all[(index + k) % n]).find((l) => l.live);
    if (lane === undefined) {
      this.main.run(job.graph, job.feeds).then(job.resolve, job.reject);
      return;
    }
    const id = this.nextId++;
    lane.jobs.set(id, job);
    // Copies: the caller keeps its tensors (the guide inputs go to every chunk, and a chunk of a
    // lane that fails is sent again from them).
    const request: StrandLaneRequest = { type: 'run', id, graph: job.graph, feeds: job.feeds };
    lane.worker.postMessage(request);
  }

  private receive(lane: Lane, reply: StrandLaneReply): void {
    if (reply.type === 'failed') {
      this.close(lane, reply.message);
      return;
    }
    const job = lane.jobs.get(reply.id);
    if (job === undefined) return;
    lane.jobs.delete(reply.id);
    if (reply.type === 'error') job.reject(new Error(reply.message));
    else job.resolve(reply.outputs);
  }

  /** Closes a lane that failed and sends its waiting chunks on. */
  private close(lane: Lane, why: string): void {
    if (!lane.live) return;
    lane.live = false;
    lane.worker.terminate();
    this.closed.push(why);
    const jobs = [...lane.jobs.values()];
    lane.jobs.clear();
    const index = this.all.indexOf(lane);
    for (const job of jobs) this.send(job, index + 1);
  }
}

function startLaneWorker(i: number): Worker {
  return new Worker(new URL('./strandWorker.ts', import.meta.url), { type: 'module', name: `tress-strands-${i}` });
}
