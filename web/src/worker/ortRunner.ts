// A GraphRunner over onnxruntime-web. Sessions are made on a graph's first run (the encoders are
// never loaded for generation), and runs go one at a time: onnxruntime-web's WASM and WebGPU
// backends do not take concurrent runs on one session, and one run at a time keeps the peak
// memory of a generation to one graph's.
//
// The only module that imports onnxruntime-web. The browser loads one of two builds: the WASM
// build for the wasm backend, and the WebGPU (JSEP) build only for WebGPU. The JSEP build runs
// the same graphs on the CPU about 1.6 times slower (its WASM is instrumented for WebGPU's async
// calls; measured in headless chromium, docs in web/README.md) and is twice the download.
import type * as OrtModule from 'onnxruntime-web';
import type { Backend } from './messages';
import type { Float32Tensor, GraphRunner, GraphSpec } from './pipeline';

/** The onnxruntime-web module (any of its builds: they share one API). */
export type Ort = typeof OrtModule;

/** The build of onnxruntime-web for `backend`. */
export async function loadOrt(backend: Backend): Promise<Ort> {
  // The package root is the JSEP WebGPU build; its '/webgpu' export (the newer WebGPU EP on an
  // asyncify build) was several times slower on SwiftShader.
  return backend === 'webgpu' ? import('onnxruntime-web') : import('onnxruntime-web/wasm');
}

/** Gives the bytes of a package file (a manifest `graphs.*.file` name). */
export type ModelLoader = (file: string) => Promise<Uint8Array>;

export class OrtRunner implements GraphRunner {
  private readonly sessions = new Map<string, OrtModule.InferenceSession>();
  // The end of the last queued job; it never rejects, so one failed run does not block the next.
  private tail: Promise<void> = Promise.resolve();

  /**
   * @param ort the onnxruntime-web module to run on (loadOrt, or the package root in Node).
   * @param graphs manifest.graphs: which file holds each graph.
   * @param load the file loader (fetch in the browser, readFile in Node).
   * @param executionProviders e.g. ['webgpu', 'wasm'] or ['wasm'], in order of preference.
   */
  constructor(
    private readonly ort: Ort,
    private readonly graphs: Record<string, Pick<GraphSpec, 'file'>>,
    private readonly load: ModelLoader,
    private readonly executionProviders: readonly OrtModule.InferenceSession.ExecutionProviderConfig[],
  ) {}

  run(graph: string, feeds: Record<string, Float32Tensor>): Promise<Record<string, Float32Tensor>> {
    return this.enqueue(() => this.runNow(graph, feeds));
  }

  /** Makes the graph's session now (in the queue), so its first run does not wait for it. */
  prepare(graph: string): Promise<void> {
    return this.enqueue(async () => {
      await this.session(graph);
    });
  }

  /** Releases every session once the queued runs are done; a later run makes its session anew. */
  release(): Promise<void> {
    return this.enqueue(async () => {
      const sessions = [...this.sessions.values()];
      this.sessions.clear();
      for (const session of sessions) await session.release();
    });
  }

  private enqueue<T>(job: () => Promise<T>): Promise<T> {
    const result = this.tail.then(job);
    this.tail = result.then(() => undefined, () => undefined);
    return result;
  }

  private async session(graph: string): Promise<OrtModule.InferenceSession> {
    const existing = this.sessions.get(graph);
    if (existing) return existing;
    const spec = this.graphs[graph];
    if (spec === undefined) throw new Error(`The model package has no graph ${graph}`);
    const session = await this.ort.InferenceSession.create(await this.load(spec.file), {
      executionProviders: this.executionProviders,
      // Not 'all': its layout pass makes sessions several times slower to create, and the runs
      // no quicker on WASM (web/README.md has the figures).
      graphOptimizationLevel: 'extended',
    });
    this.sessions.set(graph, session);
    return session;
  }

  private async runNow(graph: string, feeds: Record<string, Float32Tensor>): Promise<Record<string, Float32Tensor>> {
    const session = await this.session(graph);
    const inputs: Record<string, OrtModule.Tensor> = {};
    for (const [name, value] of Object.entries(feeds)) inputs[name] = new this.ort.Tensor('float32', value.data, value.dims);
    const results = await session.run(inputs);
    const outputs: Record<string, Float32Tensor> = {};
    for (const [name, value] of Object.entries(results)) {
      if (value.type !== 'float32') throw new Error(`${graph}.${name} is ${value.type}, expected float32`);
      outputs[name] = { data: value.data as Float32Array, dims: [...value.dims] };
    }
    return outputs;
  }
}
