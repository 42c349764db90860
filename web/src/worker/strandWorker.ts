// A strand lane (StrandLanes.ts): one onnxruntime-web WASM instance on one thread, running
// densify and curl_curves for the chunks the generation worker sends it.
import type { StrandLaneReply, StrandLaneRequest } from './messages';
import { loadOrt, OrtRunner } from './ortRunner';

let runner: Promise<OrtRunner> | null = null;

self.addEventListener('message', (event: MessageEvent<StrandLaneRequest>) => {
  const request = event.data;
  if (request.type === 'init') {
    runner = startOrFail(request.graphs);
    return;
  }
  void serve(request.id, request.graph, request.feeds);
});

async function start(graphs: Extract<StrandLaneRequest, { type: 'init' }>['graphs']): Promise<OrtRunner> {
  const ort = await loadOrt('wasm');
  ort.env.wasm.numThreads = 1;
  const specs = Object.fromEntries(Object.entries(graphs).map(([name, g]) => [name, { file: g.file }]));
  const bytes = new Map(Object.values(graphs).map((g) => [g.file, g.bytes]));
  const lane = new OrtRunner(ort, specs, async (file) => {
    const found = bytes.get(file);
    if (found === undefined) throw new Error(`${file} is not a strand lane graph`);
    return found;
  }, ['wasm']);
  // The sessions now, while the generation worker makes the guides, not on the first chunk.
  await Promise.all(Object.keys(graphs).map((name) => lane.prepare(name)));
  return lane;
}

/** Starts the lane; one that cannot says so, and StrandLanes sends its chunks elsewhere. */
function startOrFail(graphs: Extract<StrandLaneRequest, { type: 'init' }>['graphs']): Promise<OrtRunner> {
  const started = start(graphs);
  started.catch((error: unknown) => {
    const reply: StrandLaneReply = { type: 'failed', message: `a strand lane could not start: ${error instanceof Error ? error.message : String(error)}` };
    self.postMessage(reply);
  });
  return started;
}

async function serve(id: number, graph: string, feeds: Extract<StrandLaneRequest, { type: 'run' }>['feeds']): Promise<void> {
  try {
    if (runner === null) throw new Error('The strand lane was not initialised');
    const outputs = await (await runner).run(graph, feeds);
    const reply: StrandLaneReply = { type: 'result', id, outputs };
    self.postMessage(reply, { transfer: [...new Set(Object.values(outputs).map((t) => t.data.buffer))] });
  } catch (error) {
    const reply: StrandLaneReply = { type: 'error', id, message: error instanceof Error ? error.message : String(error) };
    self.postMessage(reply);
  }
}
